// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Paths a replanner reports during its call (planners::IntermediatePaths): the manager checks them, publishes each
// one shorter than the one before by the switch margin at its point of the call (in the simulated clock: its share of
// the work budget), ignores the rest and drops invalid ones; and the work budget counts collision checks.
#include "manager/ManagerTestUtils.h"

#include <ompl_replan/planners/IntermediatePaths.h>
#include <ompl_replan/robot/Geometry.h>
#include <ompl_replan/robot/StateSpace.h>

#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace ompl_replan;
using namespace ompl_replan::test;
using manager::EventType;
using manager::ManagerState;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
constexpr std::size_t WORK_BUDGET = 5000;

/** Over an obstruction, spends checks on the replanning configuration and reports detours over the box at the
    given heights, one after each batch of \e checksPerReport checks; returns the detour of returnHeight (or
    nothing when it is negative). A height of 0 is the straight path, through the box. */
class ReportingReplanner : public ScriptedReplanner
{
public:
    ReportingReplanner(const ob::SpaceInformationPtr &si, std::vector<double> heights, double returnHeight)
      : ScriptedReplanner(si, Mode::STRAIGHT), heights_(std::move(heights)), returnHeight_(returnHeight)
    {
    }

    planners::ReplanResult replan(const planners::ReplanRequest &request,
                                  const ob::PlannerTerminationCondition &ptc) override
    {
        planners::IntermediatePaths reports(*this);
        const auto checker = collision::getFCLStateValidityChecker(*si_);
        for (double height : heights_)
        {
            for (std::size_t i = 0; i < checksPerReport && !ptc; ++i)
                si_->isValid(request.configuration());
            const auto path = detour(request, height);
            checksAtReport.push_back(checker->getCheckCount());
            reportedLengths.push_back(path->length());
            reports.report(*path);
        }
        planners::ReplanResult result;
        if (returnHeight_ < 0.0)
            return result;
        result.path = detour(request, returnHeight_);
        result.status = planners::ReplanStatus::NEW_PATH;
        return result;
    }

    std::size_t checksPerReport{1000};
    /** Read once the run is over. */
    std::vector<std::size_t> checksAtReport;
    std::vector<double> reportedLengths;

private:
    std::shared_ptr<og::PathGeometric> detour(const planners::ReplanRequest &request, double height) const
    {
        const auto &space = *si_->getStateSpace();
        const ob::State *goal = pdef_->getGoal()->as<ob::GoalState>()->getState();
        auto path = std::make_shared<og::PathGeometric>(si_, request.configuration());
        if (height > 0.0)
        {
            Eigen::VectorXd corner = robot::toEigen(space, request.configuration());
            corner[0] = 2.0;
            corner[1] += height;
            ob::State *state = si_->allocState();
            robot::fromEigen(space, corner, state);
            path->append(state);
            si_->freeState(state);
        }
        path->append(goal);
        return path;
    }

    std::vector<double> heights_;
    double returnHeight_;
};

struct ReportsRun
{
    World world;
    std::shared_ptr<ReportingReplanner> replanner;
    Recorder recorder;
    collision::SceneSnapshotPtr blocked;
    ManagerState state{ManagerState::IDLE};
    manager::ManagerStatistics stats;

    /** A box on the straight path from t = 0.5 s; \e clock's schedule. */
    void go(std::vector<double> heights, double returnHeight, manager::ClockMode clock = manager::ClockMode::SIMULATED)
    {
        auto setup = world.setupWith(keepIn(replanner, std::move(heights), returnHeight));
        setup.settings.workBudget = WORK_BUDGET;
        setup.settings.clock = clock;
        manager::ReplanManager mgr(setup);
        recorder.attach(mgr);
        mgr.setWorldUpdate(
            [&](double t)
            {
                if (!blocked && t >= 0.5)
                {
                    world.scene->addObstacle("box", robot::Shape::box(0.3, 0.3, 0.3), at(2.0, 2.0, 2.0));
                    blocked = world.scene->snapshot();
                }
            });
        state = mgr.run();
        stats = mgr.getStatistics();
    }

    std::vector<manager::Event> events(EventType type)
    {
        std::vector<manager::Event> out;
        for (const auto &e : recorder.events)
            if (e.type == type)
                out.push_back(e);
        return out;
    }
};
}  // namespace

TEST(ManagerReports, EachShorterReportIsPublishedAtItsShareOfTheWorkBudget)
{
    ReportsRun run;
    // 1.5 and 0.5 are switched to; 0.495 is shorter than 0.5 by less than the switch margin: ignored. The result,
    // the 0.5 detour again, is no shorter than what was reported: not used.
    run.go({1.5, 0.5, 0.495}, 0.5);
    ASSERT_TRUE(run.blocked);
    EXPECT_EQ(run.state, ManagerState::GOAL_REACHED);
    const auto &lengths = run.replanner->reportedLengths;
    ASSERT_EQ(lengths.size(), 3u);
    ASSERT_LT(lengths[1], 0.98 * lengths[0]);
    ASSERT_GE(lengths[2], 0.98 * lengths[1]) << "the premise: the third is within the margin";

    const auto started = run.events(EventType::REPLAN_STARTED);
    const auto reported = run.events(EventType::REPORTED_PATH);
    const auto finished = run.events(EventType::REPLAN_FINISHED);
    ASSERT_EQ(reported.size(), 2u);
    ASSERT_FALSE(started.empty());
    ASSERT_FALSE(finished.empty());
    EXPECT_EQ(run.stats.reportedPaths, 2u);
    EXPECT_EQ(run.stats.pathsWithinMargin, 1u);
    EXPECT_EQ(run.stats.newPaths, 0u);
    // Each at its share of the budget: 90 ms x the checks made before it / 5000, on the next tick.
    const double budget = 0.09, dt = 1.0 / 500.0;
    for (std::size_t i = 0; i < 2; ++i)
    {
        const double share = static_cast<double>(run.replanner->checksAtReport[i]) / WORK_BUDGET;
        EXPECT_NEAR(reported[i].value, budget * share, 1e-12) << "report " << i;
        EXPECT_GE(reported[i].time, started[0].time + reported[i].value - 1e-9);
        EXPECT_LT(reported[i].time, started[0].time + reported[i].value + dt + 1e-9);
    }
    EXPECT_LT(reported[1].time, finished[0].time) << "published before the call ended";
    EXPECT_GT(run.recorder.firstTime(EventType::PATH_SWITCHED, started[0].time), 0.0);
    EXPECT_LT(run.recorder.firstTime(EventType::PATH_SWITCHED, started[0].time), finished[0].time)
        << "the robot was on a reported path before the call ended";
    // The call counts as lasting its share of the budget: its checks (three batches) of 5000.
    const double callChecks = static_cast<double>(run.stats.replanChecks.at(0));
    EXPECT_NEAR(finished[0].value, budget * callChecks / WORK_BUDGET, 1e-12);

    // The robot took the 0.5 detour (not the 1.5 one, replaced before it got far), and never touched the box.
    double highest = 0.0;
    for (const auto &s : run.recorder.samples)
        highest = std::max(highest, s.q[1]);
    EXPECT_LT(highest, 2.0 + 0.8);
    EXPECT_GT(highest, 2.0 + 0.3);
    const auto colliding = collidingTimes(run.world, run.recorder.samples, *run.blocked, 0.5, 1e9);
    EXPECT_TRUE(colliding.empty()) << colliding.size() << " commands in the box, first at t = " << colliding[0];
}

TEST(ManagerReports, AnInvalidReportIsDroppedAndAShorterResultReplacesTheReports)
{
    ReportsRun run;
    // The 1.5 detour is published; the straight path, shorter, runs through the box: a fault, never published. The
    // result, the 0.5 detour, is shorter than the 1.5 one by more than the margin and replaces it.
    run.go({1.5, 0.0}, 0.5);
    EXPECT_EQ(run.state, ManagerState::GOAL_REACHED);
    EXPECT_GE(run.stats.replannerFaults, 1u);
    EXPECT_EQ(run.events(EventType::REPORTED_PATH).size(), 1u);
    EXPECT_EQ(run.stats.newPaths, 1u);
    EXPECT_EQ(run.stats.pathsWithinMargin, 0u);
    const auto colliding = collidingTimes(run.world, run.recorder.samples, *run.blocked, 0.5, 1e9);
    EXPECT_TRUE(colliding.empty()) << colliding.size() << " commands in the box, first at t = " << colliding[0];
}

TEST(ManagerReports, TheRealTimeClockPublishesAReportFromTheReportingThread)
{
    ReportsRun run;
    // The call then fails: only its report moves the robot past the box.
    run.go({0.5}, -1.0, manager::ClockMode::REAL_TIME);
    EXPECT_EQ(run.state, ManagerState::GOAL_REACHED);
    ASSERT_GE(run.events(EventType::REPORTED_PATH).size(), 1u);
    EXPECT_EQ(run.stats.newPaths, 0u);
    const auto colliding = collidingTimes(run.world, run.recorder.samples, *run.blocked, 0.5, 1e9);
    EXPECT_TRUE(colliding.empty()) << colliding.size() << " commands in the box, first at t = " << colliding[0];
}

TEST(ManagerReports, NoCallMakesMoreChecksThanItsBudgetPlusOneMotion)
{
    World world;
    auto setup = world.fromScratchSetup(300);  // small: RRTConnect often runs out
    manager::ReplanManager mgr(setup);
    collision::SceneSnapshotPtr wall;
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!wall && t >= 0.5)
            {
                world.scene->addObstacle("wall", robot::Shape::box(0.1, 3.0, 3.0), at(2.0, 2.0, 2.0));
                wall = world.scene->snapshot();
            }
        });
    mgr.run();
    const auto stats = mgr.getStatistics();
    ASSERT_FALSE(stats.replanChecks.empty());
    // The longest motion of the space: corner to corner of its bounds.
    const auto &si = *mgr.getSpaceInformation().si;
    ob::State *low = si.allocState(), *high = si.allocState();
    const auto &bounds = si.getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
    for (unsigned int i = 0; i < si.getStateDimension(); ++i)
    {
        low->as<ob::RealVectorStateSpace::StateType>()->values[i] = bounds.low[i];
        high->as<ob::RealVectorStateSpace::StateType>()->values[i] = bounds.high[i];
    }
    const std::size_t longestMotion = si.getStateSpace()->validSegmentCount(low, high);
    si.freeState(low);
    si.freeState(high);
    std::size_t spent = 0;
    for (std::size_t checks : stats.replanChecks)
    {
        EXPECT_LE(checks, 300 + longestMotion);
        spent += checks >= 300 ? 1 : 0;
    }
    EXPECT_GT(spent, 0u) << "the premise: some call spent its budget";
}
