// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_SPACE_INFORMATION_
#define OMPL_REPLAN_COLLISION_SPACE_INFORMATION_

#include "ompl_replan/collision/FCLStateValidityChecker.h"
#include "ompl_replan/collision/Scene.h"
#include "ompl_replan/collision/SnapshotMotionValidator.h"

#include <ompl/base/SpaceInformation.h>

namespace ompl_replan::collision
{
/** \brief Which motion validator makeSpaceInformation() installs. */
enum class MotionCheck
{
    /** DiscreteMotionValidator at the SpaceInformation's resolution (what planners normally use). */
    DISCRETE,
    /** ContinuousMotionValidator (no contact missed; slower). */
    CONTINUOUS
};

/** \brief Options of makeSpaceInformation(). */
struct SpaceInformationOptions
{
    CheckerOptions checker;
    MotionCheck motionCheck{MotionCheck::DISCRETE};
    /** State validity checking resolution (fraction of the space's maximum extent); <= 0 keeps OMPL's 0.01. */
    double resolution{0.0};
    /** Longest step between checked states, in the space's distance (radians for an arm): the resolution is lowered
        to meet it; <= 0 for no such limit. The default is the reference implementation's checker resolution. OMPL's
        1 % of the extent is 0.31 rad for a UR5e's +-2 pi joints, about 30 cm of tool travel, enough to step over a
        small obstacle. */
    double maxStep{0.05};
};

/** \brief What makeSpaceInformation() builds: the SpaceInformation (set up) and the two objects installed in it,
    typed, so that callers can switch snapshots and check against explicit ones. */
struct CollisionSpaceInformation
{
    ompl::base::SpaceInformationPtr si;
    FCLStateValidityCheckerPtr checker;
    SnapshotMotionValidatorPtr motionValidator;
};

/** \brief One call from a robot and a snapshot to a ready SpaceInformation: robot::makeStateSpace(), an
    FCLStateValidityChecker on \e snapshot (null: no obstacles), the chosen motion validator, setup() done. */
CollisionSpaceInformation makeSpaceInformation(robot::RobotModelConstPtr model, SceneSnapshotPtr snapshot,
                                               const SpaceInformationOptions &options = {});
/** \brief Same, on the scene's current snapshot. The checker does not follow later scene changes by itself:
    call checker->setSnapshot(scene.snapshot()) when it should. */
CollisionSpaceInformation makeSpaceInformation(robot::RobotModelConstPtr model, const Scene &scene,
                                               const SpaceInformationOptions &options = {});

/** \brief The FCLStateValidityChecker installed in \e si; throws ompl_replan::Exception if it has another one. */
FCLStateValidityCheckerPtr getFCLStateValidityChecker(const ompl::base::SpaceInformation &si);
}  // namespace ompl_replan::collision

#endif
