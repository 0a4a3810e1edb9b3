// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "manager/ManagerTestUtils.h"

#include <ompl_replan/planners/FromScratch.h>
#include <ompl_replan/robot/StateSpace.h>

#include <ompl/base/goals/GoalState.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::test
{
void Recorder::attach(manager::ReplanManager &mgr)
{
    samples.reserve(20000);
    mgr.setCommandSink(
        [this](double t, const Eigen::VectorXd &q, const Eigen::VectorXd &qd, const Eigen::VectorXd &qdd) {
            samples.push_back({t, q, qd, qdd});
        });
    mgr.addObserver(
        [this](const manager::Event &e)
        {
            std::scoped_lock lock(eventMutex);
            events.push_back(e);
        });
}

std::size_t Recorder::count(manager::EventType type)
{
    std::scoped_lock lock(eventMutex);
    std::size_t n = 0;
    for (const auto &e : events)
        n += e.type == type ? 1 : 0;
    return n;
}

double Recorder::firstTime(manager::EventType type, double after)
{
    std::scoped_lock lock(eventMutex);
    for (const auto &e : events)
        if (e.type == type && e.time >= after)
            return e.time;
    return -1.0;
}

World::World(double length)
  : model(robot::RobotModel::makePointRobot(3, RADIUS, {LO, LO, LO}, {length + 1.0, HI, HI}, VMAX, AMAX))
  , scene(std::make_shared<collision::Scene>())
  , start(Eigen::Vector3d(0.5, 2.0, 2.0))
  , goal(Eigen::Vector3d(0.5 + length, 2.0, 2.0))
{
    space = collision::makeSpaceInformation(model, *scene);
}

manager::ManagerSetup World::setupWith(manager::ReplannerFactory replanner)
{
    manager::ManagerSetup setup;
    setup.robot = model;
    setup.scene = scene;
    setup.replanner = std::move(replanner);
    setup.start = start;
    setup.goal = goal;
    setup.settings.clock = manager::ClockMode::SIMULATED;
    setup.settings.budget = manager::BudgetMode::WORK;
    setup.settings.timeLimit = 20.0;
    setup.initialPlanningTime = 5.0;
    return setup;
}

manager::ManagerSetup World::fromScratchSetup(std::size_t workBudget)
{
    auto setup = setupWith([](const ompl::base::SpaceInformationPtr &si)
                           { return std::make_shared<planners::FromScratch>(si, "RRTConnect"); });
    setup.settings.workBudget = workBudget;
    return setup;
}

std::vector<double> collidingTimes(const World &world, const std::vector<Sample> &samples,
                                   const collision::SceneSnapshot &snapshot, double from, double to)
{
    const auto checker = world.space.checker;
    std::vector<double> times;
    for (const auto &s : samples)
        if (s.t >= from && s.t < to && !checker->isValid(s.q, snapshot))
            times.push_back(s.t);
    return times;
}

Eigen::Isometry3d at(double x, double y, double z)
{
    return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

Eigen::VectorXd pointAlong(const std::vector<Eigen::VectorXd> &path, double fraction)
{
    double length = 0.0;
    for (std::size_t k = 1; k < path.size(); ++k)
        length += (path[k] - path[k - 1]).norm();
    double left = fraction * length;
    for (std::size_t k = 1; k < path.size(); ++k)
    {
        const double d = (path[k] - path[k - 1]).norm();
        if (left <= d && d > 0.0)
            return path[k - 1] + (left / d) * (path[k] - path[k - 1]);
        left -= d;
    }
    return path.back();
}

ScriptedReplanner::ScriptedReplanner(const ob::SpaceInformationPtr &si, Mode m, planners::ReplanTrigger trigger)
  : Replanner(si, "Scripted"), mode(m)
{
    setTrigger(trigger);
}

ob::PlannerStatus ScriptedReplanner::solve(const ob::PlannerTerminationCondition &)
{
    checkValidity();
    const ob::State *s = pdef_->getStartState(0);
    const ob::State *g = pdef_->getGoal()->as<ob::GoalState>()->getState();
    auto path = std::make_shared<og::PathGeometric>(si_, s, g);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
}

planners::ReplanResult ScriptedReplanner::replan(const planners::ReplanRequest &request,
                                                 const ob::PlannerTerminationCondition &ptc)
{
    const auto &space = *si_->getStateSpace();
    configurations.push_back(robot::toEigen(space, request.configuration()));
    ++calls;
    if (duringReplan)
        duringReplan();
    planners::ReplanResult result;
    const ob::State *g = pdef_->getGoal()->as<ob::GoalState>()->getState();
    switch (mode)
    {
        case Mode::LOOP_UNTIL_PTC:
            inside = true;
            while (!ptc)
                ;
            inside = false;
            result.status = planners::ReplanStatus::TIMEOUT;
            break;
        case Mode::SLEEP_UNTIL_PTC:
            while (!ptc)
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            result.status = planners::ReplanStatus::TIMEOUT;
            break;
        case Mode::THROW:
            throw std::runtime_error("scripted replanner failure");
        case Mode::WRONG_START:
        {
            Eigen::VectorXd q = robot::toEigen(space, request.configuration());
            q[1] += 0.3;
            ob::State *s = si_->allocState();
            robot::fromEigen(space, q, s);
            result.path = std::make_shared<og::PathGeometric>(si_, s, g);
            si_->freeState(s);
            result.status = planners::ReplanStatus::NEW_PATH;
            break;
        }
        case Mode::STRAIGHT:
            result.path = std::make_shared<og::PathGeometric>(si_, request.configuration(), g);
            result.status = planners::ReplanStatus::NEW_PATH;
            break;
        case Mode::DETOUR:
        {
            detourCorner = robot::toEigen(space, request.configuration());
            detourCorner += detourOffset;
            ob::State *corner = si_->allocState();
            robot::fromEigen(space, detourCorner, corner);
            result.path = std::make_shared<og::PathGeometric>(si_, request.configuration(), corner);
            result.path->append(g);
            si_->freeState(corner);
            result.status = planners::ReplanStatus::NEW_PATH;
            break;
        }
    }
    ++returned;
    return result;
}

void Hash::add(const void *data, std::size_t size)
{
    const auto *bytes = static_cast<const unsigned char *>(data);
    for (std::size_t i = 0; i < size; ++i)
    {
        h_ ^= bytes[i];
        h_ *= 1099511628211ull;
    }
}
}  // namespace ompl_replan::test
