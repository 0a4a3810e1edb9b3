// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_SNAPSHOT_MOTION_VALIDATOR_
#define OMPL_REPLAN_COLLISION_SNAPSHOT_MOTION_VALIDATOR_

#include "ompl_replan/collision/FCLStateValidityChecker.h"

#include <ompl/base/MotionValidator.h>

#include <Eigen/Core>

#include <atomic>
#include <mutex>
#include <utility>

namespace ompl_replan::collision
{
/** \brief Base of the collision layer's motion validators: a straight joint-space segment checked with an
    FCLStateValidityChecker against one snapshot.

    Each checkMotion() without a snapshot argument loads the checker's snapshot once and checks the whole segment
    against it, counted in the checker's check count and refused (invalid) when its check budget is spent
    (FCLStateValidityChecker::setCheckBudget()); the overloads with a snapshot check against that one (the snapshot a
    plan or edge validity cites), uncounted.
    Like OMPL's, these validators assume that \e s1 is valid; \e s2 and the interior are checked.

    @par Counters
    OMPL's MotionValidator counters are plain integers, a data race when planners check motions from several
    threads. Here the counts live in std::atomic members; the hiding getValidMotionCount(),
    getInvalidMotionCount(), getCheckedMotionCount(), getValidMotionFraction() and resetMotionCounter() use them.
    The base class's counters are kept up to date as well, under a mutex, because OMPL's Benchmark reads them
    through an ompl::base::MotionValidator pointer after the run (the base resetMotionCounter() resets only those). */
class SnapshotMotionValidator : public ompl::base::MotionValidator
{
public:
    /** \brief \e checker must check states of \e si's space. */
    SnapshotMotionValidator(const ompl::base::SpaceInformationPtr &si, FCLStateValidityCheckerConstPtr checker);
    ~SnapshotMotionValidator() override;

    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                     std::pair<ompl::base::State *, double> &lastValid) const override;

    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2, const SceneSnapshot &snapshot) const;
    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                     std::pair<ompl::base::State *, double> &lastValid, const SceneSnapshot &snapshot) const;
    /** \brief Eigen form; throws ompl_replan::Exception on a size mismatch. When \e lastValidTime is given and
        the motion is invalid, it receives the time in [0, 1] of the last state known to be valid. */
    bool checkMotion(const Eigen::Ref<const Eigen::VectorXd> &q1, const Eigen::Ref<const Eigen::VectorXd> &q2,
                     const SceneSnapshot &snapshot, double *lastValidTime = nullptr) const;

    unsigned int getValidMotionCount() const
    {
        return validCount_.load(std::memory_order_relaxed);
    }
    unsigned int getInvalidMotionCount() const
    {
        return invalidCount_.load(std::memory_order_relaxed);
    }
    unsigned int getCheckedMotionCount() const
    {
        return getValidMotionCount() + getInvalidMotionCount();
    }
    double getValidMotionFraction() const
    {
        const unsigned int valid = getValidMotionCount();
        return valid == 0 ? 0.0 : static_cast<double>(valid) / static_cast<double>(valid + getInvalidMotionCount());
    }
    void resetMotionCounter();

    const FCLStateValidityCheckerConstPtr &getChecker() const
    {
        return checker_;
    }

protected:
    /** \brief Checks the segment \e a -> \e b (both getDimension() values; \e a assumed valid). When
        \e lastValidTime is not null and the segment is invalid, stores the time of the last valid state. Adds the
        number of states it posed to \e posed. With a \e budget (a check on the checker's current snapshot, counted
        and budgeted), calls FCLStateValidityChecker::MotionCount::nextState() before each state it checks and ends
        as invalid when that refuses it, and when the checker's deadline passes
        (FCLStateValidityChecker::stopAtDeadline(), looked at every few states); \e lastValidTime then gets the last
        state checked valid. The caller settles the budget with \e posed. */
    virtual bool checkSegment(const double *a, const double *b, const SceneSnapshot &snapshot, double *lastValidTime,
                              std::size_t &posed, FCLStateValidityChecker::MotionCount *budget) const = 0;

    FCLStateValidityCheckerConstPtr checker_;
    unsigned int dimension_;

private:
    bool count(bool valid) const;
    bool checkWithLastValid(const ompl::base::State *s1, const ompl::base::State *s2,
                            std::pair<ompl::base::State *, double> &lastValid, const SceneSnapshot &snapshot,
                            std::size_t &posed, FCLStateValidityChecker::MotionCount *budget) const;

    mutable std::atomic<unsigned int> validCount_{0};
    mutable std::atomic<unsigned int> invalidCount_{0};
    mutable std::mutex baseCounterMutex_;
};

using SnapshotMotionValidatorPtr = std::shared_ptr<SnapshotMotionValidator>;
}  // namespace ompl_replan::collision

#endif
