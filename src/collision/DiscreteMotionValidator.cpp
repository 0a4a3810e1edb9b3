// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/DiscreteMotionValidator.h"

#include "CheckerCore.h"

#include <ompl/base/SpaceInformation.h>

#include <cmath>

namespace ob = ompl::base;

namespace ompl_replan::collision
{
DiscreteMotionValidator::DiscreteMotionValidator(const ob::SpaceInformationPtr &si,
                                                 FCLStateValidityCheckerConstPtr checker)
  : SnapshotMotionValidator(si, std::move(checker))
{
}

DiscreteMotionValidator::~DiscreteMotionValidator() = default;

unsigned int DiscreteMotionValidator::segmentCount(const double *a, const double *b) const
{
    // RealVectorStateSpace::validSegmentCount() without building states: factor * ceil(distance / longest).
    const ob::StateSpace &space = *si_->getStateSpace();
    double squared = 0.0;
    for (unsigned int i = 0; i < dimension_; ++i)
        squared += (b[i] - a[i]) * (b[i] - a[i]);
    return space.getValidSegmentCountFactor() *
           static_cast<unsigned int>(std::ceil(std::sqrt(squared) / space.getLongestValidSegmentLength()));
}

bool DiscreteMotionValidator::checkSegment(const double *a, const double *b, const SceneSnapshot &snapshot,
                                           double *lastValidTime, std::size_t &posed) const
{
    const detail::CheckerCore &core = checker_->getCore();
    const detail::SnapshotData &scene = snapshot.getData();
    detail::CheckerCore::Lease c(core);
    const detail::PosedCount count(*c, posed);
    const unsigned int n = segmentCount(a, b);

    // States go into the context's batch, BATCH_SIZE at a time; the checker filters them all with spheres and then
    // confirms what touched.
    unsigned int samples[detail::BATCH_SIZE];
    unsigned int filled = 0;
    auto put = [&](unsigned int j, bool exactEnd)
    {
        double *q = &c->batchQ[static_cast<std::size_t>(filled) * dimension_];
        const double t = static_cast<double>(j) / n;
        for (unsigned int i = 0; i < dimension_; ++i)
            q[i] = exactEnd && j == n ? b[i] : a[i] + (b[i] - a[i]) * t;
        samples[filled++] = j;
    };
    // The sample found invalid in the batch (the first in order with \e inOrder), or -1.
    auto flush = [&](bool inOrder)
    {
        const int k = filled > 0 ? core.firstInvalid(filled, *c, scene, inOrder) : -1;
        filled = 0;
        return k < 0 ? -1 : static_cast<int>(samples[k]);
    };

    if (lastValidTime != nullptr)
    {
        // Walk from a, as OMPL does, to report the last valid sample: batches in order, the first invalid state of
        // a batch decides.
        for (unsigned int j = 1; j <= n; ++j)
        {
            put(j, false);
            if (filled < detail::BATCH_SIZE && j < n)
                continue;
            const int bad = flush(true);
            if (bad >= 0)
            {
                *lastValidTime = static_cast<double>(bad - 1) / n;
                return false;
            }
        }
        if (n == 0 && !core.isValid(b, *c, scene))
        {
            *lastValidTime = 0.0;
            return false;
        }
        return true;
    }

    // The end state first, then the interior samples 1 .. n-1 coarse to fine (odd multiples of each power of two),
    // without a queue; any invalid state of a batch ends the check.
    put(n, true);
    unsigned int step = 1;
    while (step < n)
        step <<= 1;
    for (step >>= 1; step >= 1 && n >= 2; step >>= 1)
        for (unsigned int j = step; j < n; j += 2 * step)
        {
            put(j, false);
            if (filled == detail::BATCH_SIZE && flush(false) >= 0)
                return false;
        }
    return flush(false) < 0;
}
}  // namespace ompl_replan::collision
