// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/ContinuousMotionValidator.h"

#include "CheckerCore.h"
#include "ompl_replan/Exception.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ob = ompl::base;

namespace ompl_replan::collision
{
namespace
{
/** A box lower bound is used instead of an FCL distance when its window covers this fraction of what is left of
    the segment (measured on the Panda: 0.02 .. 0.1 all within 25 % of the best). */
constexpr double CHEAP_FRACTION = 0.05;
}  // namespace

ContinuousMotionValidator::ContinuousMotionValidator(const ob::SpaceInformationPtr &si,
                                                     FCLStateValidityCheckerConstPtr checker)
  : SnapshotMotionValidator(si, std::move(checker))
{
}

ContinuousMotionValidator::~ContinuousMotionValidator() = default;

void ContinuousMotionValidator::setTolerance(double tolerance)
{
    if (!(tolerance > 0.0) || !std::isfinite(tolerance))
        throw Exception("ContinuousMotionValidator: the tolerance must be positive and finite");
    tolerance_ = tolerance;
}

void ContinuousMotionValidator::setMaxSteps(unsigned int steps)
{
    if (steps == 0)
        throw Exception("ContinuousMotionValidator: the step limit must be at least 1 (got 0)");
    maxSteps_ = steps;
}

bool ContinuousMotionValidator::checkSegment(const double *a, const double *b, const SceneSnapshot &snapshot,
                                             double *lastValidTime, std::size_t &posed,
                                             FCLStateValidityChecker::MotionCount *budget) const
{
    constexpr double inf = std::numeric_limits<double>::infinity();
    const detail::CheckerCore &core = checker_->getCore();
    const detail::SnapshotData &scene = snapshot.getData();
    detail::CheckerCore::Lease c(core);
    const detail::PosedCount count(*c, posed);
    double *q = c->q.data();
    auto fail = [lastValidTime](double t)
    {
        if (lastValidTime != nullptr)
            *lastValidTime = t;
        return false;
    };

    // The bounds are a box, so the segment is within them up to the first face it crosses.
    const ob::RealVectorBounds &bounds = si_->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
    constexpr double eps = std::numeric_limits<double>::epsilon();  // OMPL's bounds tolerance
    double end = 1.0;
    for (unsigned int i = 0; i < dimension_; ++i)
    {
        const double d = b[i] - a[i];
        if (!std::isfinite(b[i]))
            end = 0.0;
        else if (b[i] - eps > bounds.high[i] && d > 0.0)
            end = std::min(end, std::max(0.0, (bounds.high[i] - a[i]) / d));
        else if (b[i] + eps < bounds.low[i] && d < 0.0)
            end = std::min(end, std::max(0.0, (bounds.low[i] - a[i]) / d));
    }
    if (end < 1.0)
        end *= 1.0 - 1e-9;  // so that the last valid state reported is inside the bounds despite rounding

    const auto &elements = core.elements();
    const std::size_t numElements = elements.size();
    const std::size_t numPairs = core.options().selfCollision ? core.elementPairs().size() : 0;
    for (unsigned int i = 0; i < dimension_; ++i)
        q[i] = std::abs(b[i] - a[i]);
    // Path-length bound over the whole segment of each element's points, then of each pair's relative motion.
    auto &sweep = c->sweep;
    sweep.resize(numElements + numPairs);
    for (std::size_t e = 0; e < numElements; ++e)
        sweep[e] = core.sweptBound(static_cast<int>(e), q);
    for (std::size_t p = 0; p < numPairs; ++p)
        sweep[numElements + p] = core.pairSweptBound(static_cast<int>(p), q);
    auto &safeUntil = c->safeUntil;  // elements first, then pairs: no contact possible before this time
    safeUntil.assign(numElements + numPairs, 0.0);
    if (safeUntil.empty())
        return end >= 1.0 ? true : fail(end);

    double fastest = 0.0;  // largest path-length bound of an element or a pair
    for (std::size_t e = 0; e < numElements; ++e)
        fastest = std::max(fastest, sweep[e]);
    for (std::size_t p = 0; p < numPairs; ++p)
        fastest = std::max(fastest, sweep[numElements + p]);
    // Box distances are lower bounds on the true distances and cost next to nothing: their window is used when it
    // covers a good part of what is left, the exact (FCL) distance only when the boxes are close.
    auto cheapWindow = [this](double cap) { return std::max(2.0 * tolerance_, CHEAP_FRACTION * cap); };
    double t = 0.0;
    double lastChecked = 0.0;
    // A contact found at time t: every safe window reached t, so all of [lastChecked, t) is free; back off from t
    // by the time the fastest element needs to travel the tolerance.
    auto contactAt = [&](double time) { return fail(std::max(lastChecked, time - tolerance_ / fastest)); };
    for (unsigned int step = 0; step < maxSteps_; ++step)
    {
        if (budget != nullptr && (checker_->stopAtDeadline() || !budget->nextState()))
            return fail(lastChecked);  // [0, lastChecked] is free
        for (unsigned int i = 0; i < dimension_; ++i)
            q[i] = a[i] + (b[i] - a[i]) * t;
        core.computePoses(q, *c);
        for (std::size_t e = 0; e < numElements; ++e)
        {
            if (safeUntil[e] > t)
                continue;
            if (sweep[e] <= 0.0 || scene.entries.empty())
            {
                safeUntil[e] = inf;
                continue;
            }
            // Nothing farther than the element can travel in the rest of the segment matters (but keep the cap
            // above the tolerance, so that "nothing within the cap" never reads as a contact).
            const double cap = std::max(sweep[e] * (end - t), 2.0 * tolerance_);
            const double lb = core.elementSceneLowerBound(static_cast<int>(e), *c, scene, cap);
            if (lb >= cheapWindow(cap))
            {
                safeUntil[e] = lb >= cap ? inf : t + lb / sweep[e];
                continue;
            }
            const double d = core.elementSceneDistance(static_cast<int>(e), *c, scene, cap);
            if (d <= tolerance_)
                return contactAt(t);
            safeUntil[e] = d >= cap ? inf : t + d / sweep[e];
        }
        for (std::size_t p = 0; p < numPairs; ++p)
        {
            double &safe = safeUntil[numElements + p];
            if (safe > t)
                continue;
            const double relative = sweep[numElements + p];
            if (relative <= 0.0)
            {
                safe = inf;
                continue;
            }
            const double cap = std::max(relative * (end - t), 2.0 * tolerance_);
            const double lb = core.pairLowerBound(static_cast<int>(p), *c);
            if (lb >= cheapWindow(cap))
            {
                safe = lb >= cap ? inf : t + lb / relative;
                continue;
            }
            const double d = core.pairDistance(static_cast<int>(p), *c, cap);
            if (d <= tolerance_)
                return contactAt(t);
            safe = d >= cap ? inf : t + d / relative;
        }
        lastChecked = t;
        const double next = *std::min_element(safeUntil.begin(), safeUntil.end());
        if (next >= end)
            return end >= 1.0 ? true : fail(end);
        t = next;
    }
    return fail(lastChecked);
}
}  // namespace ompl_replan::collision
