// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/DiscreteMotionValidator.h"

#include "CheckerCore.h"

#include <ompl/base/SpaceInformation.h>

#include <cmath>

namespace ob = ompl::base;

namespace ompl_replan::collision
{
namespace
{
constexpr unsigned int DEADLINE_STRIDE = 8;
}  // namespace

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
                                           double *lastValidTime, std::size_t &posed,
                                           FCLStateValidityChecker::MotionCount *budget) const
{
    const detail::CheckerCore &core = checker_->getCore();
    const detail::SnapshotData &scene = snapshot.getData();
    detail::CheckerCore::Lease c(core);
    const detail::PosedCount count(*c, posed);
    double *q = c->q.data();
    const unsigned int n = segmentCount(a, b);
    auto validAt = [&](unsigned int j)
    {
        const double t = static_cast<double>(j) / n;
        for (unsigned int i = 0; i < dimension_; ++i)
            q[i] = a[i] + (b[i] - a[i]) * t;
        return core.isValid(q, *c, scene);
    };
    // A counted motion takes each state from the budget before it is checked, and looks at the deadline every
    // DEADLINE_STRIDE states: a clock read costs a fraction of one state's check.
    unsigned int sinceLook = 0;
    auto refused = [&]
    {
        return budget != nullptr &&
               ((++sinceLook % DEADLINE_STRIDE == 0 && checker_->stopAtDeadline()) || !budget->nextState());
    };

    if (lastValidTime != nullptr)
    {
        // Walk from a, as OMPL does, to report the last valid sample.
        for (unsigned int j = 1; j <= n; ++j)
            if (refused() || !validAt(j))
            {
                *lastValidTime = static_cast<double>(j - 1) / n;
                return false;
            }
        if (n == 0 && (refused() || !core.isValid(b, *c, scene)))
        {
            *lastValidTime = 0.0;
            return false;
        }
        return true;
    }

    if (refused() || !core.isValid(b, *c, scene))
        return false;
    if (n < 2)
        return true;
    // Interior samples 1 .. n-1 coarse to fine (odd multiples of each power of two), without a queue.
    unsigned int step = 1;
    while (step < n)
        step <<= 1;
    for (step >>= 1; step >= 1; step >>= 1)
        for (unsigned int j = step; j < n; j += 2 * step)
            if (refused() || !validAt(j))
                return false;
    return true;
}
}  // namespace ompl_replan::collision
