// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/SpaceInformation.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/ContinuousMotionValidator.h"
#include "ompl_replan/collision/DiscreteMotionValidator.h"
#include "ompl_replan/robot/StateSpace.h"

#include <algorithm>

namespace ob = ompl::base;

namespace ompl_replan::collision
{
CollisionSpaceInformation makeSpaceInformation(robot::RobotModelConstPtr model, SceneSnapshotPtr snapshot,
                                               const SpaceInformationOptions &options)
{
    if (!model)
        throw Exception("makeSpaceInformation: no robot model given");
    CollisionSpaceInformation result;
    result.si = std::make_shared<ob::SpaceInformation>(robot::makeStateSpace(*model));
    double resolution = options.resolution > 0.0 ? options.resolution : result.si->getStateValidityCheckingResolution();
    const double extent = result.si->getMaximumExtent();
    if (options.maxStep > 0.0 && extent > 0.0)
        resolution = std::min(resolution, options.maxStep / extent);
    result.si->setStateValidityCheckingResolution(resolution);
    result.checker =
        std::make_shared<FCLStateValidityChecker>(result.si, std::move(model), std::move(snapshot), options.checker);
    if (options.motionCheck == MotionCheck::CONTINUOUS)
        result.motionValidator = std::make_shared<ContinuousMotionValidator>(result.si, result.checker);
    else
        result.motionValidator = std::make_shared<DiscreteMotionValidator>(result.si, result.checker);
    result.si->setStateValidityChecker(result.checker);
    result.si->setMotionValidator(result.motionValidator);
    result.si->setup();
    return result;
}

CollisionSpaceInformation makeSpaceInformation(robot::RobotModelConstPtr model, const Scene &scene,
                                               const SpaceInformationOptions &options)
{
    return makeSpaceInformation(std::move(model), scene.snapshot(), options);
}

FCLStateValidityCheckerPtr getFCLStateValidityChecker(const ob::SpaceInformation &si)
{
    auto checker = std::dynamic_pointer_cast<FCLStateValidityChecker>(si.getStateValidityChecker());
    if (!checker)
        throw Exception("getFCLStateValidityChecker: the SpaceInformation has no FCLStateValidityChecker");
    return checker;
}
}  // namespace ompl_replan::collision
