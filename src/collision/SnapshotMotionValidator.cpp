// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/SnapshotMotionValidator.h"

#include "ompl_replan/Exception.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

namespace ob = ompl::base;

namespace ompl_replan::collision
{
namespace
{
const double *values(const ob::State *state)
{
    return state->as<ob::RealVectorStateSpace::StateType>()->values;
}
}  // namespace

SnapshotMotionValidator::SnapshotMotionValidator(const ob::SpaceInformationPtr &si,
                                                 FCLStateValidityCheckerConstPtr checker)
  : ob::MotionValidator(si), checker_(std::move(checker))
{
    if (!checker_)
        throw Exception("SnapshotMotionValidator: no state validity checker given");
    dimension_ = checker_->getRobotModel()->getDimension();
    if (!si || si->getStateSpace()->getType() != ob::STATE_SPACE_REAL_VECTOR ||
        si->getStateSpace()->getDimension() != dimension_)
        throw Exception("SnapshotMotionValidator: the space does not match robot '" +
                        checker_->getRobotModel()->getName() + "' (a RealVectorStateSpace of dimension " +
                        std::to_string(dimension_) + " is needed)");
}

SnapshotMotionValidator::~SnapshotMotionValidator() = default;

bool SnapshotMotionValidator::count(bool valid) const
{
    (valid ? validCount_ : invalidCount_).fetch_add(1, std::memory_order_relaxed);
    // Mirror for code that reads the counters through ob::MotionValidator (OMPL's Benchmark).
    std::lock_guard<std::mutex> lock(baseCounterMutex_);
    if (valid)
        ++valid_;
    else
        ++invalid_;
    return valid;
}

void SnapshotMotionValidator::resetMotionCounter()
{
    validCount_.store(0, std::memory_order_relaxed);
    invalidCount_.store(0, std::memory_order_relaxed);
    std::lock_guard<std::mutex> lock(baseCounterMutex_);
    valid_ = invalid_ = 0;
}

bool SnapshotMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2) const
{
    FCLStateValidityChecker::MotionCount budget(*checker_);
    if (!budget.admitted())
        return count(false);
    const SceneSnapshotPtr snapshot = checker_->getSnapshot();
    std::size_t posed = 0;
    const bool valid = checkSegment(values(s1), values(s2), *snapshot, nullptr, posed, &budget);
    budget.settle(posed);
    return count(valid);
}

bool SnapshotMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2,
                                          std::pair<ob::State *, double> &lastValid) const
{
    FCLStateValidityChecker::MotionCount budget(*checker_);
    if (!budget.admitted())
    {
        lastValid.second = 0.0;
        if (lastValid.first != nullptr)
            si_->copyState(lastValid.first, s1);
        return count(false);
    }
    const SceneSnapshotPtr snapshot = checker_->getSnapshot();
    std::size_t posed = 0;
    const bool valid = checkWithLastValid(s1, s2, lastValid, *snapshot, posed, &budget);
    budget.settle(posed);
    return valid;
}

bool SnapshotMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2, const SceneSnapshot &snapshot) const
{
    std::size_t posed = 0;
    return count(checkSegment(values(s1), values(s2), snapshot, nullptr, posed, nullptr));
}

bool SnapshotMotionValidator::checkMotion(const ob::State *s1, const ob::State *s2,
                                          std::pair<ob::State *, double> &lastValid,
                                          const SceneSnapshot &snapshot) const
{
    std::size_t posed = 0;
    return checkWithLastValid(s1, s2, lastValid, snapshot, posed, nullptr);
}

bool SnapshotMotionValidator::checkWithLastValid(const ob::State *s1, const ob::State *s2,
                                                 std::pair<ob::State *, double> &lastValid,
                                                 const SceneSnapshot &snapshot, std::size_t &posed,
                                                 FCLStateValidityChecker::MotionCount *budget) const
{
    double time = 0.0;
    const bool valid = checkSegment(values(s1), values(s2), snapshot, &time, posed, budget);
    if (!valid)
    {
        lastValid.second = time;
        if (lastValid.first != nullptr)
            si_->getStateSpace()->interpolate(s1, s2, time, lastValid.first);
    }
    return count(valid);
}

bool SnapshotMotionValidator::checkMotion(const Eigen::Ref<const Eigen::VectorXd> &q1,
                                          const Eigen::Ref<const Eigen::VectorXd> &q2, const SceneSnapshot &snapshot,
                                          double *lastValidTime) const
{
    if (q1.size() != static_cast<Eigen::Index>(dimension_) || q2.size() != static_cast<Eigen::Index>(dimension_))
        throw Exception("SnapshotMotionValidator::checkMotion: configurations of sizes " + std::to_string(q1.size()) +
                        " and " + std::to_string(q2.size()) + " for robot '" + checker_->getRobotModel()->getName() +
                        "' with " + std::to_string(dimension_) + " planning joints");
    double time = 0.0;
    std::size_t posed = 0;
    const bool valid = checkSegment(q1.data(), q2.data(), snapshot, lastValidTime ? &time : nullptr, posed, nullptr);
    if (!valid && lastValidTime)
        *lastValidTime = time;
    return count(valid);
}
}  // namespace ompl_replan::collision
