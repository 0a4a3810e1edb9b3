// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_CONTINUOUS_MOTION_VALIDATOR_
#define OMPL_REPLAN_COLLISION_CONTINUOUS_MOTION_VALIDATOR_

#include "ompl_replan/collision/SnapshotMotionValidator.h"

namespace ompl_replan::collision
{
/** \brief A continuous motion check for safety-critical uses (the execution-time sweep): conservative
    advancement on the articulated robot, so no obstacle or self-contact on the straight joint-space segment
    can be missed, however thin.

    @par Method
    Not FCL's CCDC_CONSERVATIVE_ADVANCEMENT on interpolated link poses: a link's motion under joint
    interpolation is not the screw or linear motion between its two end poses, so that check can miss contacts.
    Instead, for each collision element e a bound B_e on the path length of any of its points over the whole
    segment is computed from the joint motion: B_e = sum_j |dq_j| r_je, where r_je bounds the element's distance
    from joint j's axis (the joint offsets between them plus the element's extent, perpendicular to the axis
    where that is constant) for a revolute joint and is 1 for a prismatic one (mimic joints scale by their
    multiplier). For a link pair only the joints below the two links' common ancestor count (B_ab). At time t, an
    element at distance d from the nearest obstacle cannot touch one before t + d / B_e; a pair at distance d not
    before t + d / B_ab. Every element and pair keeps its own safe time; each round moves to the earliest one,
    recomputes only the expired ones, and stops when all reach 1 (valid) or a distance is at most the tolerance
    (invalid: a contact, or a pass closer than the tolerance). Distances are lower bounds where that is cheap:
    world boxes and oriented boxes against bounding spheres first, FCL's exact distance only when those are
    close (within 5 % of what the element can still travel).

    @par Cost
    On the Panda against 10 spheres, with self-collision, a 0.2 rad-per-joint segment takes about ten times a
    discrete check at OMPL's default resolution (see docs/benchmarks.md). A step limit (setMaxSteps()) makes a
    pathological segment count as invalid rather than run for long. */
class ContinuousMotionValidator : public SnapshotMotionValidator
{
public:
    ContinuousMotionValidator(const ompl::base::SpaceInformationPtr &si, FCLStateValidityCheckerConstPtr checker);
    ~ContinuousMotionValidator() override;

    /** \brief Distances below this (metres) count as contact. Default 1e-4. */
    void setTolerance(double tolerance);
    double getTolerance() const
    {
        return tolerance_;
    }
    /** \brief Most distance recomputation rounds per segment before it is reported invalid (at least 1: with none
        every segment would be). Default 10000. */
    void setMaxSteps(unsigned int steps);
    unsigned int getMaxSteps() const
    {
        return maxSteps_;
    }

protected:
    bool checkSegment(const double *a, const double *b, const SceneSnapshot &snapshot, double *lastValidTime,
                      std::size_t &posed, FCLStateValidityChecker::MotionCount *budget) const override;

private:
    double tolerance_{1e-4};
    unsigned int maxSteps_{10000};
};
}  // namespace ompl_replan::collision

#endif
