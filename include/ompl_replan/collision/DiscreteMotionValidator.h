// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_DISCRETE_MOTION_VALIDATOR_
#define OMPL_REPLAN_COLLISION_DISCRETE_MOTION_VALIDATOR_

#include "ompl_replan/collision/SnapshotMotionValidator.h"

namespace ompl_replan::collision
{
/** \brief OMPL's DiscreteMotionValidator, made safe for concurrent use: the segment is cut into
    ompl::base::StateSpace::validSegmentCount() pieces (the space's longest valid segment, i.e. the
    SpaceInformation's state validity checking resolution), the end state is checked first, then the interior
    states in bisection order (coarse to fine, so collisions are found early); the lastValid form walks from
    \e s1 and reports the last valid sample, as OMPL's does. Each state is one CheckerCore::isValid() (the sphere
    filter, then the exact confirmation of what touched) and one counted check, and the check ends at the first
    invalid state: a segment counts the same states, and gives the same answer, with the filter on or off, so a
    work budget (FCLStateValidityChecker::setCheckBudget()) means the same either way.
    Thread-safe counters and one snapshot per call: see
    SnapshotMotionValidator. No allocation per call for models of up to 32 joints. */
class DiscreteMotionValidator : public SnapshotMotionValidator
{
public:
    DiscreteMotionValidator(const ompl::base::SpaceInformationPtr &si, FCLStateValidityCheckerConstPtr checker);
    ~DiscreteMotionValidator() override;

    /** \brief Number of states the segment \e a -> \e b is checked at, besides \e a. */
    unsigned int segmentCount(const double *a, const double *b) const;

protected:
    bool checkSegment(const double *a, const double *b, const SceneSnapshot &snapshot, double *lastValidTime,
                      std::size_t &posed, FCLStateValidityChecker::MotionCount *budget) const override;
};
}  // namespace ompl_replan::collision

#endif
