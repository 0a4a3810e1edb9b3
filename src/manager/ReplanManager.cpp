// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The assembly of the manager's parts (docs/architecture.md, "The manager's parts"): it validates the setup, builds
// the planning space and the replanner on it, plans the first path and hands the steps to a schedule.
#include "ompl_replan/manager/ReplanManager.h"

#include "ExecutionStep.h"
#include "ompl_replan/collision/Inflation.h"
#include "PathCheck.h"
#include "PlanExchange.h"
#include "ReplanStep.h"
#include "Reporter.h"
#include "RunControl.h"
#include "Schedules.h"
#include "SharedBlock.h"
#include "Validation.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/Scene.h"
#include "ompl_replan/robot/StateSpace.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>

#include <atomic>
#include <memory>
#include <thread>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::manager
{
namespace
{
void checkInBounds(const robot::RobotModel &robot, const Eigen::VectorXd &q, const char *what)
{
    for (unsigned int i = 0; i < robot.getDimension(); ++i)
    {
        const auto &j = robot.getVariableJoint(i);
        if (q[i] < j.lower || q[i] > j.upper)
            throw Exception(std::string("ReplanManager: ") + what + " is out of bounds: joint '" + j.name +
                            "' = " + std::to_string(q[i]) + " outside [" + std::to_string(j.lower) + ", " +
                            std::to_string(j.upper) + "]");
    }
}

void checkFree(const collision::FCLStateValidityChecker &checker, const robot::RobotModel &robot,
               const Eigen::VectorXd &q, const collision::SceneSnapshot &snapshot, const char *what)
{
    const auto report = checker.check(q, snapshot);
    if (report.valid())
        return;
    std::string detail;
    for (const auto &c : report.contacts)
        detail += " " + robot.getLinks()[c.link].name + "/" +
                  (c.obstacle.empty() ? robot.getLinks()[c.otherLink].name : "obstacle '" + c.obstacle + "'");
    throw Exception(std::string("ReplanManager: the ") + what + " configuration is in collision:" + detail);
}

/** The time law \e factory makes (path following when it is empty) with \e blendTolerance: the manager asks for one
    with its blends and one without. */
trajectory::TimeParameterizationPtr makeTimeLaw(const TimeLawFactory &factory, const robot::RobotModel &robot,
                                                const ManagerSettings &settings, double blendTolerance)
{
    const trajectory::JointLimits limits{robot.getVelocityLimits(), robot.getAccelerationLimits()};
    trajectory::TimeParameterizationOptions options;
    options.blendTolerance = blendTolerance;
    options.scalingReserve = settings.speedScalingReserve;
    trajectory::TimeParameterizationPtr law =
        factory ? factory(limits, options)
                : trajectory::makeTimeParameterization(trajectory::TimeParameterizationType::PATH_FOLLOWING, limits,
                                                       options);
    if (!law)
        throw Exception("ReplanManager: the time law factory returned no time parameterization");
    return law;
}
}  // namespace

class ReplanManager::Impl final : public detail::Steps
{
public:
    explicit Impl(ManagerSetup setup);
    ~Impl() override
    {
        stop();
    }

    void start();
    void stop() noexcept;
    bool waitForCompletion(double timeout);
    void setSpeedScaling(double scaling);

    // The steps, as the schedules run them.
    void execute(double time, double dt) override
    {
        execution_->step(time, dt);
    }
    void check(double time) override
    {
        if (worldUpdate_)
            worldUpdate_(time);
        checkOnly(time);
    }
    void checkOnly(double time)
    {
        if (run_.running())
            pathCheck_->step(time, *scene_, robotState_);
    }
    void deliverEvents() override
    {
        reporter_.deliver(observers_);
    }
    std::optional<detail::PendingReplan> replan(double time) override;
    bool deliver(detail::PendingReplan &pending, double time, bool all) override
    {
        return replanStep_->deliver(pending, time, all);
    }

    /** Plans the first path with solve() and times it. */
    detail::PlanPtr planFirstPath();

    robot::RobotModelConstPtr robot_;
    std::shared_ptr<collision::Scene> scene_;
    Eigen::VectorXd start_, goal_;
    ManagerSettings settings_;
    double initialPlanningTime_;
    collision::CollisionSpaceInformation space_;
    planners::ReplannerPtr replanner_;

    detail::RunControl run_;
    detail::Reporter reporter_;
    detail::PlanExchange plans_;
    detail::RobotStateChannel robotState_;
    detail::SafetyLimit safetyLimit_;
    std::unique_ptr<detail::Validation> validation_;
    std::unique_ptr<detail::ExecutionStep> execution_;
    std::unique_ptr<detail::PathCheck> pathCheck_;
    std::unique_ptr<detail::ReplanStep> replanStep_;

    std::vector<EventObserver> observers_;
    WorldUpdate worldUpdate_;
    std::vector<std::thread> threads_;
    std::vector<Eigen::VectorXd> initialPath_;
};

ReplanManager::Impl::Impl(ManagerSetup setup)
  : robot_(std::move(setup.robot))
  , scene_(std::move(setup.scene))
  , start_(std::move(setup.start))
  , goal_(std::move(setup.goal))
  , settings_(setup.settings)
  , initialPlanningTime_(setup.initialPlanningTime)
{
    settings_.validate();
    if (!robot_)
        throw Exception("ReplanManager: no robot model");
    if (!scene_)
        throw Exception("ReplanManager: no scene");
    if (!setup.replanner)
        throw Exception("ReplanManager: no replanner");
    const auto &robot = *robot_;
    robot.checkConfiguration(start_, "ReplanManager: start configuration");
    robot.checkConfiguration(goal_, "ReplanManager: goal configuration");
    checkInBounds(robot, start_, "start configuration");
    checkInBounds(robot, goal_, "goal configuration");

    const auto snapshot = scene_->snapshot();
    space_ = collision::makeSpaceInformation(robot_, snapshot, setup.space);
    replanner_ = setup.replanner.make(space_.si);
    checkFree(*space_.checker, robot, start_, *snapshot, "start");
    checkFree(*space_.checker, robot, goal_, *snapshot, "goal");

    validation_ = std::make_unique<detail::Validation>(
        robot_, space_, makeTimeLaw(setup.timeLaw, robot, settings_, settings_.blendTolerance),
        makeTimeLaw(setup.timeLaw, robot, settings_, 0.0), settings_, goal_);
    robotState_.reset(start_);
    execution_ =
        std::make_unique<detail::ExecutionStep>(settings_, goal_, plans_, robotState_, safetyLimit_, reporter_, run_);
    pathCheck_ = std::make_unique<detail::PathCheck>(settings_, *validation_, plans_, reporter_, safetyLimit_);
    pathCheck_->enableSeparationMonitoring(space_.checker);
    replanStep_ = std::make_unique<detail::ReplanStep>(settings_, *validation_, *replanner_, plans_, robotState_,
                                                       *scene_, reporter_, run_);
}

detail::PlanPtr ReplanManager::Impl::planFirstPath()
{
    const auto &si = space_.si;
    const auto planned = scene_->snapshot();
    space_.checker->setSnapshot(validation_->planningSnapshot(planned, start_, 0.0));
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
    robot::fromEigen(*si->getStateSpace(), start_, start.get());
    robot::fromEigen(*si->getStateSpace(), goal_, goal.get());
    pdef->setStartAndGoalStates(start, goal, settings_.goalTolerance);
    replanner_->setProblemDefinition(pdef);
    if (!replanner_->isSetup())
        replanner_->setup();

    ob::PlannerStatus status;
    auto solve = [&]
    {
        status = settings_.budget == BudgetMode::WORK
                     ? replanner_->solve(detail::CheckBudget(*space_.checker, 10 * settings_.workBudget).condition())
                     : replanner_->solve(initialPlanningTime_);
        space_.checker->resetCheckCount();  // no budget outside a call
        return status == ob::PlannerStatus::EXACT_SOLUTION && pdef->getSolutionPath();
    };
    bool solved = solve();
    if (!solved && planned->hasMovingObstacles())
    {
        // What the moving obstacles sweep may cut the start off from the goal for a while. Then plan around where
        // they are now: the robot stands at the start until the path check finds the path's timed motion free (it
        // brakes at once otherwise, and the replanner looks again).
        const auto still = collision::sweptSnapshot(planned, 0.0, 0.0, *space_.checker, {start_, goal_});
        space_.checker->setSnapshot(validation_->planningSnapshot(still, start_, 0.0));
        replanner_->clear();
        pdef->clearSolutionPaths();
        replanner_->setProblemDefinition(pdef);
        if (!replanner_->isSetup())
            replanner_->setup();
        solved = solve();
    }
    if (!solved)
        throw Exception("ReplanManager: no path from start to goal found by " + replanner_->getName() + " (" +
                        status.asString() + ")");
    initialPath_ = validation_->toWaypoints(*pdef->getSolutionPath()->as<og::PathGeometric>());
    const trajectory::Path path(initialPath_);
    auto plan = std::make_shared<detail::Plan>();
    plan->version = plans_.nextPlanVersion();
    plan->pathVersion = plans_.nextPathVersion();
    plan->kind = detail::Plan::Kind::INITIAL;
    // Timed where the obstacles are predicted to be; failing that, where they are now, as the planner saw them (the
    // path check then brakes or replans for what is predicted before the robot gets there).
    const auto snapshot = scene_->snapshot();
    const auto atRest = trajectory::JointState::atRest(path.front());
    detail::Timing timing;
    plan->trajectory = validation_->retime(path, atRest, *validation_->predict(snapshot, 0.0), timing);
    if (!plan->trajectory && snapshot->hasMovingObstacles())
    {
        const auto still = collision::sweptSnapshot(snapshot, 0.0, 0.0, *space_.checker, {start_, goal_});
        plan->trajectory = validation_->retime(path, atRest, *validation_->predict(still, 0.0), timing);
    }
    if (!plan->trajectory)
        throw Exception("ReplanManager: the first path of " + replanner_->getName() +
                        " cannot be followed without collision");
    plan->path = std::make_shared<trajectory::Path>(plan->trajectory->path());
    return plan;
}

void ReplanManager::Impl::start()
{
    if (run_.state() != ManagerState::IDLE)
        throw Exception("ReplanManager: start() called twice");
    const detail::PlanPtr plan = planFirstPath();
    reporter_.update([&](ManagerStatistics &stats) { stats.initialPathLength = plan->path->length(); });
    plans_.begin(plan);
    execution_->begin(plan);
    run_.begin();
    if (settings_.clock == ClockMode::REAL_TIME)
        detail::startRealTime(*this, settings_, run_, threads_);
    else if (settings_.clock == ClockMode::SIMULATED)
        threads_.emplace_back([this] { detail::runSimulated(*this, settings_, run_); });
}

void ReplanManager::Impl::stop() noexcept
{
    run_.requestStop();
    for (auto &t : threads_)
        if (t.joinable())
            t.join();
    threads_.clear();
    run_.markStopped();
    try
    {
        deliverEvents();
    }
    catch (...)
    {
        // an observer threw while stopping: nothing sensible to do with it here
    }
    run_.notifyDone();
}

bool ReplanManager::Impl::waitForCompletion(double timeout)
{
    if (!run_.waitWhileRunning(timeout))
        return false;
    for (auto &t : threads_)
        if (t.joinable())
            t.join();
    threads_.clear();
    deliverEvents();
    return true;
}

void ReplanManager::Impl::setSpeedScaling(double scaling)
{
    if (!execution_->requestScaling(scaling))
        return;
    reporter_.update([](ManagerStatistics &stats) { ++stats.speedScalingClamps; });
    reporter_.emit({EventType::SPEED_SCALING_CLAMPED, execution_->time(), scaling});
}

std::optional<detail::PendingReplan> ReplanManager::Impl::replan(double time)
{
    if (!run_.running())
        return std::nullopt;
    const detail::CheckResultPtr check = pathCheck_->latest();
    const detail::PlanPtr plan = plans_.active();
    auto prepared = replanStep_->prepare(check, *plan);
    if (!prepared)
        return std::nullopt;
    return replanStep_->call(std::move(*prepared), time);
}

// ---------------------------------------------------------------------------------------------------------------
ReplanManager::ReplanManager(ManagerSetup setup) : impl_(std::make_unique<Impl>(std::move(setup)))
{
}

ReplanManager::~ReplanManager()
{
    stop();
}

void ReplanManager::setCommandSink(CommandSink sink)
{
    impl_->execution_->setSink(std::move(sink));
}

void ReplanManager::addObserver(EventObserver observer)
{
    impl_->observers_.push_back(std::move(observer));
}

void ReplanManager::setWorldUpdate(WorldUpdate update)
{
    impl_->worldUpdate_ = std::move(update);
}

void ReplanManager::start()
{
    impl_->start();
}

void ReplanManager::stop() noexcept
{
    impl_->stop();
}

bool ReplanManager::waitForCompletion(double timeout)
{
    return impl_->waitForCompletion(timeout);
}

ManagerState ReplanManager::run()
{
    start();
    waitForCompletion();
    stop();
    return getState();
}

ManagerState ReplanManager::getState() const
{
    return impl_->run_.state();
}

void ReplanManager::setSpeedScaling(double scaling)
{
    impl_->setSpeedScaling(scaling);
}

Command ReplanManager::getLatestCommand() const
{
    const detail::ExecutionState state = impl_->robotState_.copy();
    return Command{state.time, state.q, state.qd, state.qdd};
}

double ReplanManager::getSpeedScaling() const
{
    return impl_->robotState_.scaling();
}

double ReplanManager::getTime() const
{
    return impl_->execution_->time();
}

ManagerStatistics ReplanManager::getStatistics() const
{
    return impl_->reporter_.statistics();
}

std::vector<Eigen::VectorXd> ReplanManager::getCurrentPath() const
{
    const auto plan = impl_->plans_.active();
    return plan ? plan->path->waypoints() : std::vector<Eigen::VectorXd>{};
}

std::vector<Eigen::VectorXd> ReplanManager::getInitialPath() const
{
    return impl_->initialPath_;
}

const ManagerSettings &ReplanManager::getSettings() const
{
    return impl_->settings_;
}

planners::ReplannerPtr ReplanManager::getReplanner() const
{
    return impl_->replanner_;
}

const collision::CollisionSpaceInformation &ReplanManager::getSpaceInformation() const
{
    return impl_->space_;
}

void ReplanManager::executionStep(double time, double dt)
{
    impl_->execute(time, dt);
}

void ReplanManager::checkStep(double time)
{
    impl_->checkOnly(time);
}

void ReplanManager::replanStep(double time)
{
    if (auto pending = impl_->replan(time))
        impl_->deliver(*pending, time, true);
}
}  // namespace ompl_replan::manager
