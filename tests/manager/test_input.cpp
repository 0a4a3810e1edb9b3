// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Bad input: ompl_replan::Exception for a wrong query, bad settings, missing parts, start() twice.
#include "manager/ManagerTestUtils.h"

#include <ompl_replan/Exception.h>
#include <ompl_replan/robot/Geometry.h>

#include <gtest/gtest.h>

#include <functional>
#include <limits>

using namespace ompl_replan;
using namespace ompl_replan::test;

namespace
{
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

void expectRejected(World &world, const std::function<void(manager::ManagerSetup &)> &change, const char *what)
{
    auto setup = world.fromScratchSetup();
    change(setup);
    EXPECT_THROW(manager::ReplanManager{setup}, ompl_replan::Exception) << what;
}
}  // namespace

TEST(ManagerInput, ValidSetupIsAccepted)
{
    World world;
    auto setup = world.fromScratchSetup();
    EXPECT_NO_THROW(manager::ReplanManager{setup});
    EXPECT_NO_THROW(setup.settings.validate());
}

TEST(ManagerInput, BadQueryThrows)
{
    World world;
    expectRejected(
        world, [](auto &s) { s.start = Eigen::Vector2d(0.5, 2.0); }, "start of dimension 2");
    expectRejected(
        world, [](auto &s) { s.goal = Eigen::VectorXd::Constant(4, 2.0); }, "goal of dimension 4");
    expectRejected(
        world, [](auto &s) { s.start = Eigen::VectorXd(); }, "empty start");
    expectRejected(
        world, [](auto &s) { s.start = Eigen::Vector3d(-0.5, 2.0, 2.0); }, "start below the bounds");
    expectRejected(
        world, [](auto &s) { s.goal = Eigen::Vector3d(3.5, 4.5, 2.0); }, "goal above the bounds");
    expectRejected(
        world, [](auto &s) { s.goal = Eigen::Vector3d(NaN, 2.0, 2.0); }, "NaN goal");

    world.scene->addObstacle("on_start", robot::Shape::sphere(0.2), at(0.5, 2.0, 2.0));
    expectRejected(
        world, [](auto &) {}, "start in collision");
    world.scene->removeObstacle("on_start");
    world.scene->addObstacle("on_goal", robot::Shape::box(0.3, 0.3, 0.3), at(3.5, 2.0, 2.05));
    expectRejected(
        world, [](auto &) {}, "goal in collision");
    world.scene->removeObstacle("on_goal");
    auto setup = world.fromScratchSetup();
    EXPECT_NO_THROW(manager::ReplanManager{setup});
}

TEST(ManagerInput, BadSettingsThrow)
{
    World world;
    using S = manager::ManagerSetup;
    expectRejected(
        world, [](S &s) { s.settings.executionRate = 0.0; }, "zero execution rate");
    expectRejected(
        world, [](S &s) { s.settings.executionRate = -500.0; }, "negative execution rate");
    expectRejected(
        world, [](S &s) { s.settings.executionRate = NaN; }, "NaN execution rate");
    expectRejected(
        world, [](S &s) { s.settings.checkRate = 0.0; }, "zero check rate");
    expectRejected(
        world, [](S &s) { s.settings.checkRate = NaN; }, "NaN check rate");
    expectRejected(
        world, [](S &s) { s.settings.replanPeriod = 0.0; }, "zero replan period");
    expectRejected(
        world, [](S &s) { s.settings.replanPeriod = -0.1; }, "negative replan period");
    expectRejected(
        world, [](S &s) { s.settings.replanPeriod = NaN; }, "NaN replan period");
    expectRejected(
        world, [](S &s) { s.settings.replanPeriod = std::numeric_limits<double>::infinity(); },
        "infinite replan period");
    expectRejected(
        world, [](S &s) { s.settings.replanBudget = 0.0; }, "zero budget");
    expectRejected(
        world, [](S &s) { s.settings.replanBudget = NaN; }, "NaN budget");
    expectRejected(
        world, [](S &s) { s.settings.replanBudget = 0.2; }, "budget longer than the period");
    expectRejected(
        world, [](S &s) { s.settings.lookahead = 0.0; }, "zero look-ahead");
    expectRejected(
        world, [](S &s) { s.settings.lookahead = NaN; }, "NaN look-ahead");
    expectRejected(
        world, [](S &s) { s.settings.checkRate = 5.0; }, "check slower than replanning");
    expectRejected(
        world, [](S &s) { s.settings.checkRate = 1000.0; }, "check faster than execution");
    expectRejected(
        world, [](S &s) { s.settings.goalTolerance = 0.0; }, "zero goal tolerance");
    expectRejected(
        world, [](S &s) { s.settings.timeLimit = -1.0; }, "negative time limit");
    expectRejected(
        world, [](S &s) { s.settings.stopMargin = -0.01; }, "negative stop margin");
    expectRejected(
        world, [](S &s) { s.settings.stopMargin = NaN; }, "NaN stop margin");
    expectRejected(
        world, [](S &s) { s.settings.speedScalingRate = 0.0; }, "zero scaling rate");
    expectRejected(
        world, [](S &s) { s.settings.blendTolerance = NaN; }, "NaN blend tolerance");
    expectRejected(
        world, [](S &s) { s.settings.workBudget = 0; }, "zero work budget");
    expectRejected(
        world, [](S &s) { s.settings.switchMargin = 1.0; }, "switch margin of 1");
    expectRejected(
        world, [](S &s) { s.settings.switchMargin = -0.1; }, "negative switch margin");

    manager::ManagerSettings settings;
    settings.replanBudget = 0.2;
    EXPECT_THROW(settings.validate(), ompl_replan::Exception);
    settings.replanBudget = 0.1;  // equal to the period: allowed
    EXPECT_NO_THROW(settings.validate());
    settings.budget = manager::BudgetMode::MEASURED;
    settings.workBudget = 0;  // irrelevant with the measured budget
    EXPECT_NO_THROW(settings.validate());
}

TEST(ManagerInput, MissingPartsThrow)
{
    World world;
    using S = manager::ManagerSetup;
    expectRejected(
        world, [](S &s) { s.robot = nullptr; }, "no robot");
    expectRejected(
        world, [](S &s) { s.scene = nullptr; }, "no scene");
    expectRejected(
        world, [](S &s) { s.replanner = {}; }, "no replanner");
}

TEST(ManagerInput, ReplannerFactoryErrorsNameTheCause)
{
    // The manager builds the one planning space and makes the replanner on it: a factory that ignores that space
    // (here: a replanner for another robot), returns nothing, or names no registered replanner is refused by name.
    World world;
    auto other = robot::RobotModel::makePointRobot(2, RADIUS, {LO}, {HI}, VMAX, AMAX);
    auto space = collision::makeSpaceInformation(other, *world.scene);
    const auto expectMessage = [&world](manager::ReplannerFactory factory, const std::string &part)
    {
        auto setup = world.fromScratchSetup();
        setup.replanner = std::move(factory);
        try
        {
            manager::ReplanManager mgr(setup);
            ADD_FAILURE() << "accepted; expected an error naming " << part;
        }
        catch (const ompl_replan::Exception &e)
        {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    };
    expectMessage([&space](const ompl::base::SpaceInformationPtr &)
                  { return std::make_shared<ScriptedReplanner>(space.si, ScriptedReplanner::Mode::THROW); },
                  "plans on another SpaceInformation");
    expectMessage([](const ompl::base::SpaceInformationPtr &) { return planners::ReplannerPtr(); },
                  "returned no replanner");
    expectMessage("NoSuchReplanner", "NoSuchReplanner");
    expectMessage(manager::ReplannerFactory("FromScratch", {{"no_such_parameter", "1"}}), "no_such_parameter");
}

TEST(ManagerInput, ReplannerByRegistryNameWithParameters)
{
    World world;
    auto setup = world.fromScratchSetup();
    setup.replanner = manager::ReplannerFactory("FromScratch", {{"planner", "RRT"}});
    manager::ReplanManager mgr(setup);
    const auto replanner = mgr.getReplanner();
    ASSERT_TRUE(replanner);
    EXPECT_EQ(replanner->getSpaceInformation(), mgr.getSpaceInformation().si);
    EXPECT_EQ(replanner->params().getParam("planner")->getValue(), "RRT");
}

TEST(ManagerInput, StartTwiceThrows)
{
    World world;
    auto setup = world.fromScratchSetup();
    manager::ReplanManager mgr(setup);
    mgr.setSpeedScaling(0.0);  // keep it running
    mgr.start();
    EXPECT_THROW(mgr.start(), ompl_replan::Exception);
    mgr.stop();
    EXPECT_EQ(mgr.getState(), manager::ManagerState::STOPPED);
    EXPECT_THROW(mgr.start(), ompl_replan::Exception);  // no restart after a stop either
}
