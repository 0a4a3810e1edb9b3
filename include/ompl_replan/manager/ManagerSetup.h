// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_MANAGER_SETUP_
#define OMPL_REPLAN_MANAGER_MANAGER_SETUP_

#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/manager/ManagerSettings.h"
#include "ompl_replan/planners/Replanner.h"
#include "ompl_replan/robot/RobotModel.h"
#include "ompl_replan/trajectory/TimeParameterization.h"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>

namespace ompl_replan::collision
{
class Scene;
}

namespace ompl_replan::manager
{
/** \brief How a ReplanManager makes its replanner on the planning space it builds: a name of the replanner
    registry with parameters (set with the planner's params(), as in OMPL's configuration files), or any callable
    from the SpaceInformationPtr to a ReplannerPtr. The replanner must plan on the space it is given. */
class ReplannerFactory
{
public:
    using Allocator = std::function<planners::ReplannerPtr(const ompl::base::SpaceInformationPtr &)>;

    ReplannerFactory() = default;
    /** \brief planners::allocateReplanner(\e name), then \e parameters applied. */
    ReplannerFactory(std::string name, std::map<std::string, std::string> parameters = {});
    ReplannerFactory(const char *name) : ReplannerFactory(std::string(name))
    {
    }
    /** \brief Any callable from a SpaceInformationPtr to a ReplannerPtr. */
    template <typename F, typename = std::enable_if_t<std::is_invocable_r_v<planners::ReplannerPtr, F,
                                                                            const ompl::base::SpaceInformationPtr &>>>
    ReplannerFactory(F allocate) : allocate_(std::move(allocate))
    {
    }

    explicit operator bool() const
    {
        return static_cast<bool>(allocate_);
    }
    /** \brief The replanner on \e si. Throws ompl_replan::Exception when it cannot be made, is null, or plans on
        another space. */
    planners::ReplannerPtr make(const ompl::base::SpaceInformationPtr &si) const;

private:
    Allocator allocate_;
};

/** \brief Makes the time law (the time parameterization) the manager retimes every path with, from the robot's
    limits and the options the manager derives from its settings (blendTolerance, speedScalingReserve; it also asks
    for one with blendTolerance 0, which must follow the polyline exactly). Empty: the path-following law
    (trajectory::TimeParameterizationType::PATH_FOLLOWING). */
using TimeLawFactory = std::function<trajectory::TimeParameterizationPtr(
    const trajectory::JointLimits &limits, const trajectory::TimeParameterizationOptions &options)>;

/** \brief What a ReplanManager runs: a robot, the scene it perceives, a replanner, a query and its settings.

    The manager builds the one planning space, collision::makeSpaceInformation(robot, scene, space), makes the
    replanner on it, and checks everything it commands with that space's checker and motion validator against
    explicit snapshots. */
struct ManagerSetup
{
    robot::RobotModelConstPtr robot;
    /** The perceived scene: the manager checks the path against its snapshots. */
    std::shared_ptr<collision::Scene> scene;
    /** How the planning space checks states and motions (resolution, longest step, motion validator). */
    collision::SpaceInformationOptions space;
    /** The replanner, made on the planning space (see ReplannerFactory). */
    ReplannerFactory replanner;
    Eigen::VectorXd start;
    Eigen::VectorXd goal;
    ManagerSettings settings;
    /** Time for the first solve() (s of wall time; with BudgetMode::WORK, 10 x workBudget checks of work). */
    double initialPlanningTime{5.0};
    /** The time law (empty: path following). */
    TimeLawFactory timeLaw;
};
}  // namespace ompl_replan::manager

#endif
