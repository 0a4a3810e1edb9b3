// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// stop() and the destructor preempting a replan() that runs until its termination condition, the CPU time of a call,
// and replanners that throw or return paths the manager must reject; no replanning towards a goal in collision; no
// switch to a plan blocked before its switch; braking in time for an obstacle on a transition.
#include "manager/ManagerTestUtils.h"

#include <ompl_replan/robot/Geometry.h>
#include <ompl_replan/trajectory/Path.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <future>
#include <thread>

using namespace ompl_replan;
using namespace ompl_replan::test;
using manager::EventType;
using manager::ManagerState;
using Mode = ScriptedReplanner::Mode;

namespace
{
/** Longer than any stop() or join takes on any machine, so that only a hang reaches it: the tests below assert
    what happened, never how long it took. */
constexpr std::chrono::seconds HANG_GUARD{120};

/** A real-time manager whose replanner loops in replan() until its termination condition, with a budget (2^64
    checks) and a time limit that nothing reaches: only the manager's preemption can end the call. */
std::unique_ptr<manager::ReplanManager> longReplanManager(World &world, std::shared_ptr<ScriptedReplanner> &replanner)
{
    auto setup = world.setupWith(keepIn(replanner, Mode::LOOP_UNTIL_PTC, planners::ReplanTrigger::CONTINUOUS));
    setup.settings.clock = manager::ClockMode::REAL_TIME;
    setup.settings.budget = manager::BudgetMode::WORK;
    setup.settings.workBudget = std::numeric_limits<std::size_t>::max();
    setup.settings.replanPeriod = 2.0;
    setup.settings.lookahead = 0.2;
    setup.settings.timeLimit = 1e4;
    return std::make_unique<manager::ReplanManager>(setup);
}

/** Waits (polling, up to the hang guard) until the replanner is inside replan(). */
bool waitInside(const ScriptedReplanner &replanner)
{
    const auto deadline = std::chrono::steady_clock::now() + HANG_GUARD;
    while (!replanner.inside && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return replanner.inside;
}

/** Runs \e action in another thread; true when it returned before the hang guard. */
bool returns(std::function<void()> action)
{
    auto done = std::async(std::launch::async, std::move(action));
    const bool returned = done.wait_for(HANG_GUARD) == std::future_status::ready;
    if (returned)
        done.get();
    return returned;
}
}  // namespace

// stop() in the middle of a replan() that would loop for ever: the manager's preemption ends the call, and stop()
// returns once every thread is joined.
TEST(ManagerStop, StopDuringLongReplanPreemptsTheCall)
{
    World world;
    std::shared_ptr<ScriptedReplanner> replanner;
    auto mgr = longReplanManager(world, replanner);
    mgr->start();
    ASSERT_TRUE(waitInside(*replanner)) << "replan() never called";
    ASSERT_TRUE(returns([&] { mgr->stop(); })) << "stop() did not preempt the replan() call";
    EXPECT_FALSE(replanner->inside);
    EXPECT_EQ(replanner->returned, replanner->calls);
    EXPECT_EQ(mgr->getState(), ManagerState::STOPPED);
    // Idempotent, and waitForCompletion() does not block once stopped.
    mgr->stop();
    EXPECT_TRUE(mgr->waitForCompletion(1.0));
    EXPECT_EQ(mgr->getState(), ManagerState::STOPPED);
}

TEST(ManagerStop, DestructorPreemptsALongReplan)
{
    World world;
    std::shared_ptr<ScriptedReplanner> replanner;
    auto mgr = longReplanManager(world, replanner);
    mgr->start();
    ASSERT_TRUE(waitInside(*replanner)) << "replan() never called";
    ASSERT_TRUE(returns([&] { mgr.reset(); })) << "the destructor did not preempt the replan() call";
    EXPECT_FALSE(replanner->inside);
    EXPECT_EQ(replanner->returned, replanner->calls);
}

// A simulated episode with a time limit of 1e9 s that never reaches its goal: the destructor stops it.
TEST(ManagerStop, DestructorStopsARunningSimulatedEpisode)
{
    World world;
    std::shared_ptr<ScriptedReplanner> replanner;
    auto setup = world.setupWith(keepIn(replanner, Mode::LOOP_UNTIL_PTC, planners::ReplanTrigger::CONTINUOUS));
    setup.settings.timeLimit = 1e9;
    auto mgr = std::make_unique<manager::ReplanManager>(setup);
    mgr->setSpeedScaling(0.0);  // never reaches the goal: runs until stopped
    mgr->start();
    EXPECT_FALSE(mgr->waitForCompletion(0.2));
    EXPECT_TRUE(returns([&] { mgr.reset(); })) << "the destructor did not stop the episode";
}

TEST(ManagerStatistics, ReplanCpuTimeIsTheCallingThreads)
{
    // A replanner that sleeps through its 50 ms budgets: each call lasts the budget, on almost no CPU. The
    // statistics keep both, call by call, so that a long call can be told from a thread that waited for a core.
    World world;
    std::shared_ptr<ScriptedReplanner> replanner;
    auto setup = world.setupWith(keepIn(replanner, Mode::SLEEP_UNTIL_PTC, planners::ReplanTrigger::CONTINUOUS));
    setup.settings.budget = manager::BudgetMode::MEASURED;
    setup.settings.replanBudget = 0.05;
    manager::ReplanManager mgr(setup);
    EXPECT_EQ(mgr.run(), ManagerState::GOAL_REACHED);
    const auto stats = mgr.getStatistics();
    ASSERT_GE(stats.replanTimes.size(), 5u);
    ASSERT_EQ(stats.replanCpuTimes.size(), stats.replanTimes.size());
    // No margins on the machine's speed: a call lasts at least its budget, a thread gets no more CPU than wall time,
    // and a thread that sleeps gets less (the process's other threads plan and check meanwhile).
    double wall = 0.0, cpu = 0.0;
    for (std::size_t i = 0; i < stats.replanTimes.size(); ++i)
    {
        EXPECT_GE(stats.replanTimes[i], 0.05) << "call " << i;
        EXPECT_GE(stats.replanCpuTimes[i], 0.0) << "call " << i;
        EXPECT_LE(stats.replanCpuTimes[i], stats.replanTimes[i] + 1e-3) << "call " << i;
        wall += stats.replanTimes[i];
        cpu += stats.replanCpuTimes[i];
    }
    EXPECT_LT(cpu, wall);
}

// ---------------------------------------------------------------------------------------------------------------
namespace
{
struct FaultEpisode
{
    ManagerState state{ManagerState::IDLE};
    manager::ManagerStatistics stats;
    collision::SceneSnapshotPtr ballSnapshot;
};

/** A ball appears on the straight path at t = 0.5 and goes at t = 3; the replanner misbehaves meanwhile. */
FaultEpisode runFaultEpisode(World &world, Mode mode, Recorder &recorder)
{
    std::shared_ptr<ScriptedReplanner> replanner;
    auto setup = world.setupWith(keepIn(replanner, mode));
    manager::ReplanManager mgr(setup);
    recorder.attach(mgr);
    FaultEpisode episode;
    bool added = false, removed = false;
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!added && t >= 0.5)
            {
                world.scene->addObstacle("ball", robot::Shape::sphere(0.3), at(2.3, 2.0, 2.0));
                episode.ballSnapshot = world.scene->snapshot();
                added = true;
            }
            if (added && !removed && t >= 3.0)
            {
                world.scene->removeObstacle("ball");
                removed = true;
            }
        });
    episode.state = mgr.run();
    episode.stats = mgr.getStatistics();
    EXPECT_GE(replanner->calls, 1u);
    return episode;
}

void expectSafeAndNeverSwitched(const World &world, Recorder &recorder, const FaultEpisode &episode)
{
    EXPECT_EQ(episode.state, ManagerState::GOAL_REACHED) << "the manager must keep running through faults";
    EXPECT_GE(episode.stats.replannerFaults, 1u);
    EXPECT_GE(recorder.count(EventType::REPLANNER_FAULT), 1u);
    EXPECT_EQ(episode.stats.pathSwitches, 0u);
    EXPECT_EQ(episode.stats.newPaths, 0u);
    EXPECT_EQ(recorder.count(EventType::PATH_SWITCHED), 0u);
    ASSERT_TRUE(episode.ballSnapshot);
    const auto colliding = collidingTimes(world, recorder.samples, *episode.ballSnapshot, 0.5, 3.0);
    EXPECT_TRUE(colliding.empty()) << colliding.size() << " commands in collision, first at t = " << colliding[0];
    const double stopped = recorder.firstTime(EventType::STOPPED);
    EXPECT_GT(stopped, 0.5);
    EXPECT_LT(stopped, 3.0);
    EXPECT_GE(recorder.firstTime(EventType::RESUMED, 3.0), 3.0);
    // Only the straight path was ever executed.
    for (const auto &s : recorder.samples)
    {
        ASSERT_NEAR(s.q[1], 2.0, 1e-9) << "t = " << s.t;
        ASSERT_NEAR(s.q[2], 2.0, 1e-9) << "t = " << s.t;
    }
    ASSERT_FALSE(recorder.samples.empty());
    EXPECT_LE((recorder.samples.back().q - world.goal).norm(), 1e-3);
}
}  // namespace

TEST(ManagerFaults, ThrowingReplannerIsCountedAndRobotStaysSafe)
{
    World world;
    Recorder recorder;
    const auto episode = runFaultEpisode(world, Mode::THROW, recorder);
    expectSafeAndNeverSwitched(world, recorder, episode);
    EXPECT_EQ(episode.stats.replannerFaults, episode.stats.replanCalls);
}

TEST(ManagerFaults, PathNotStartingAtReplanConfigurationIsRejected)
{
    World world;
    Recorder recorder;
    const auto episode = runFaultEpisode(world, Mode::WRONG_START, recorder);
    expectSafeAndNeverSwitched(world, recorder, episode);
}

TEST(ManagerFaults, PathThroughObstacleIsRejected)
{
    World world;
    Recorder recorder;
    const auto episode = runFaultEpisode(world, Mode::STRAIGHT, recorder);
    expectSafeAndNeverSwitched(world, recorder, episode);
}

TEST(ManagerFaults, ThrowingReplannerInRealTimeKeepsRunning)
{
    World world;
    std::shared_ptr<ScriptedReplanner> replanner;
    auto setup = world.setupWith(keepIn(replanner, Mode::THROW, planners::ReplanTrigger::CONTINUOUS));
    setup.settings.clock = manager::ClockMode::REAL_TIME;
    setup.settings.budget = manager::BudgetMode::MEASURED;
    setup.settings.timeLimit = 30.0;
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.start();
    ASSERT_TRUE(mgr.waitForCompletion(90.0));
    mgr.stop();
    EXPECT_EQ(mgr.getState(), ManagerState::GOAL_REACHED);
    EXPECT_GE(mgr.getStatistics().replannerFaults, 1u);
    EXPECT_EQ(mgr.getStatistics().replannerFaults, mgr.getStatistics().replanCalls);
}

TEST(ManagerFaults, NoReplanWhileTheGoalIsInCollision)
{
    // A ball sits on the goal from t = 0.5 to t = 2: no path can end there, so the replanner is not asked (OMPL's
    // planners would wait out their budget for a valid goal sample); the robot keeps out of it, and goes on to the
    // goal once it leaves.
    World world;
    std::shared_ptr<ScriptedReplanner> replanner;
    manager::ReplanManager mgr(world.setupWith(keepIn(replanner, Mode::STRAIGHT)));
    Recorder recorder;
    recorder.attach(mgr);
    std::size_t callsWhenCovered = 0, callsWhenUncovered = 0;
    collision::SceneSnapshotPtr ballSnapshot;
    bool added = false, removed = false;
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!added && t >= 0.5)
            {
                world.scene->addObstacle("ball", robot::Shape::sphere(0.2), at(world.goal[0], 2.0, 2.0));
                ballSnapshot = world.scene->snapshot();
                callsWhenCovered = replanner->calls;
                added = true;
            }
            if (added && !removed && t >= 2.0)
            {
                callsWhenUncovered = replanner->calls;
                world.scene->removeObstacle("ball");
                removed = true;
            }
        });
    EXPECT_EQ(mgr.run(), ManagerState::GOAL_REACHED);
    ASSERT_TRUE(removed);
    EXPECT_EQ(callsWhenUncovered, callsWhenCovered);
    EXPECT_GE(recorder.count(EventType::REPLAN_STARTED), 5u);  // the manager kept trying meanwhile
    EXPECT_TRUE(collidingTimes(world, recorder.samples, *ballSnapshot, 0.5, 2.0).empty());
}

namespace
{
/** Drives a MANUAL-clock manager on the schedule of the simulated clock: an execution step every tick, a scene
    check every checkRate, with \e beforeCheck (if any) run just before each check. */
class ManualSchedule
{
public:
    ManualSchedule(manager::ReplanManager &mgr, std::function<void(double)> beforeCheck = {})
      : mgr_(mgr)
      , beforeCheck_(std::move(beforeCheck))
      , dt_(1.0 / mgr.getSettings().executionRate)
      , checkEvery_(
            static_cast<std::size_t>(std::lround(mgr.getSettings().executionRate / mgr.getSettings().checkRate)))
    {
    }
    std::size_t tick() const
    {
        return tick_;
    }
    double time() const
    {
        return static_cast<double>(tick_) * dt_;
    }
    bool running() const
    {
        return mgr_.getState() == ManagerState::RUNNING;
    }
    void step()
    {
        if (tick_ % checkEvery_ == 0)
        {
            if (beforeCheck_)
                beforeCheck_(time());
            mgr_.checkStep(time());
        }
        mgr_.executionStep(time(), dt_);
        ++tick_;
    }

private:
    manager::ReplanManager &mgr_;
    std::function<void(double)> beforeCheck_;
    double dt_;
    std::size_t checkEvery_;
    std::size_t tick_{0};
};

/** A setup on the manual clock around a DETOUR replanner called on every replanning period, made here. */
manager::ManagerSetup manualDetourSetup(World &world, std::shared_ptr<ScriptedReplanner> &replanner)
{
    auto setup = world.setupWith(keepIn(replanner, Mode::DETOUR, planners::ReplanTrigger::CONTINUOUS));
    setup.settings.clock = manager::ClockMode::MANUAL;
    return setup;
}

/** A replan step at \e time whose DETOUR the manager takes though the straight path is free: the manager keeps a
    free path unless the new one is shorter (ManagerSettings::switchMargin), and a detour is longer. A ball on the
    straight path at x = 2.6, past the replanning configuration and clear of the detour, seen by a scene check now
    and gone once the call returns, makes the path obstructed for the call. */
void replanTakingTheDetour(manager::ReplanManager &mgr, World &world, double time)
{
    world.scene->addObstacle("ahead", robot::Shape::sphere(0.05), at(2.6, 2.0, 2.0));
    mgr.checkStep(time);
    mgr.replanStep(time);
    world.scene->removeObstacle("ahead");
}
}  // namespace

TEST(ManagerFaults, APlanBlockedBeforeItsSwitchIsWithdrawn)
{
    // A detour is published (to be spliced in 10 ms later); then a ball appears on the detour, off the straight
    // path the robot follows. The scene check must check the plan the robot is about to take, withdraw it, and
    // keep the robot on the free straight path; switching to it would drive the robot at the ball.
    World world;
    std::shared_ptr<ScriptedReplanner> replanner;
    manager::ReplanManager mgr(manualDetourSetup(world, replanner));
    Recorder recorder;
    recorder.attach(mgr);
    mgr.start();
    ManualSchedule schedule(mgr);
    collision::SceneSnapshotPtr ballSnapshot;
    while (schedule.tick() < 20000 && schedule.running())
    {
        if (schedule.tick() == 250 && replanner->calls == 0)  // t = 0.5 s: the robot is at full speed
        {
            replanTakingTheDetour(mgr, world, schedule.time());
            ASSERT_EQ(replanner->calls, 1u);
            ASSERT_EQ(replanner->detourCorner.size(), 3);
            const Eigen::VectorXd &c = replanner->detourCorner;
            world.scene->addObstacle("ball", robot::Shape::sphere(0.2), at(c[0], c[1], c[2]));
            ballSnapshot = world.scene->snapshot();
        }
        schedule.step();  // its check, due at this tick, comes before the switch
    }
    mgr.stop();
    EXPECT_EQ(mgr.getState(), ManagerState::GOAL_REACHED);
    EXPECT_EQ(mgr.getStatistics().newPaths, 1u);
    EXPECT_EQ(recorder.count(EventType::PATH_SWITCHED), 0u);
    EXPECT_EQ(recorder.count(EventType::SWITCH_MISSED), 1u);
    EXPECT_EQ(recorder.count(EventType::STOPPING), 0u);
    ASSERT_TRUE(ballSnapshot);
    EXPECT_TRUE(collidingTimes(world, recorder.samples, *ballSnapshot, 0.0, 1e9).empty());
    for (const auto &s : recorder.samples)
        ASSERT_NEAR(s.q[1], 2.0, 1e-9) << "the robot left the straight path at t = " << s.t;
}

namespace
{
/** A manual-clock episode with a DETOUR replanner whose one call, at t = 0.6 s (full speed), lasts 0.3 s while the
    robot moves on: the robot passes the replanning configuration, and the new trajectory begins with a transition
    from its velocity along x onto the detour (corner 0.6 aside in y), off the polyline. \e update runs before each
    scene check. With \e secondReplanTick, a second replan starts at that tick; its path is dropped (it starts off
    the replanning configuration), so the robot stays on the detour. The replanning configurations go to
    \e configurations, the path the robot follows at the second replan to \e pathThen. */
std::vector<Sample> runTransitionEpisode(World &world, const std::function<void(double)> &update,
                                         std::size_t secondReplanTick = 0,
                                         std::vector<Eigen::VectorXd> *configurations = nullptr,
                                         std::vector<Eigen::VectorXd> *pathThen = nullptr)
{
    std::shared_ptr<ScriptedReplanner> replanner;
    manager::ReplanManager mgr(manualDetourSetup(world, replanner));
    replanner->detourOffset = Eigen::Vector3d(0.0, 0.6, 0.0);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.start();
    ManualSchedule schedule(mgr, update);
    replanner->duringReplan = [&]
    {
        if (replanner->calls == 1)
            for (int k = 0; k < 150; ++k)  // 0.3 s
                schedule.step();
        else
            replanner->mode = Mode::WRONG_START;
    };
    while (schedule.tick() < 15000 && schedule.running())
    {
        if (schedule.tick() == 300 && replanner->calls == 0)
            replanTakingTheDetour(mgr, world, schedule.time());
        else if (secondReplanTick > 0 && schedule.tick() == secondReplanTick && replanner->calls == 1)
        {
            if (pathThen)
                *pathThen = mgr.getCurrentPath();
            mgr.replanStep(schedule.time());
        }
        else
            schedule.step();
    }
    mgr.stop();
    EXPECT_EQ(replanner->calls, secondReplanTick > 0 ? 2u : 1u);
    if (configurations)
        *configurations = replanner->configurations;
    return recorder.samples;
}
}  // namespace

TEST(ManagerFaults, BrakesInTimeForAnObstacleOnATransition)
{
    // A ball appears at t = 0.96 where the transition would take the robot at t = 1.4. Braking at once still
    // avoids it; braking one check later does not. Judged on path abscissae alone (which a transition only
    // interpolates), that later braking looked in time, and the robot hit the ball; the states braking later
    // would command are checked too now.
    World reference;
    const std::vector<Sample> free = runTransitionEpisode(reference, {});
    Eigen::VectorXd ball;
    for (const Sample &s : free)
        if (std::abs(s.t - 1.4) < 1e-6)
            ball = s.q;
    ASSERT_EQ(ball.size(), 3);
    ASSERT_GT(std::abs(ball[1] - 2.0), 0.05) << "the robot should be off the line y = 2 by then";

    World world;
    collision::SceneSnapshotPtr ballSnapshot;
    const std::vector<Sample> samples = runTransitionEpisode(
        world,
        [&](double t)
        {
            if (!ballSnapshot && t >= 0.96 - 1e-9)
            {
                world.scene->addObstacle("ball", robot::Shape::sphere(0.1), at(ball[0], ball[1], ball[2]));
                ballSnapshot = world.scene->snapshot();
            }
        });
    ASSERT_TRUE(ballSnapshot);
    const auto colliding = collidingTimes(world, samples, *ballSnapshot, 0.0, 1e9);
    EXPECT_TRUE(colliding.empty()) << colliding.size() << " commands in collision, first at t = " << colliding[0];
}

namespace
{
/** Half the room a ball centred at \e centre has before it touches the robot at any of \e samples up to time
    \e until. */
double roomAround(const Eigen::VectorXd &centre, const std::vector<Sample> &samples, double until = INFINITY)
{
    double closest = INFINITY;
    for (const Sample &s : samples)
        if (s.t <= until)
            closest = std::min(closest, (s.q - centre).norm());
    return 0.5 * (closest - RADIUS);
}

/** Runs the transition episode with a second replan at \e tick and a ball of \e radius at \e centre from 30 ms
    before it; expects a free replanning configuration and no collision. */
void expectFreeReplanningConfiguration(const Eigen::VectorXd &centre, double radius, std::size_t tick)
{
    World world;
    collision::SceneSnapshotPtr ballSnapshot;
    std::vector<Eigen::VectorXd> configurations;
    const std::vector<Sample> samples = runTransitionEpisode(
        world,
        [&](double t)
        {
            if (!ballSnapshot && t >= static_cast<double>(tick) / 500.0 - 0.03)
            {
                world.scene->addObstacle("ball", robot::Shape::sphere(radius), at(centre[0], centre[1], centre[2]));
                ballSnapshot = world.scene->snapshot();
            }
        },
        tick, &configurations);
    ASSERT_TRUE(ballSnapshot);
    ASSERT_EQ(configurations.size(), 2u);
    EXPECT_TRUE(collidingTimes(world, {Sample{0.0, configurations[1], {}, {}}}, *ballSnapshot, -1.0, 1.0).empty())
        << "replanned from " << configurations[1].transpose() << ", inside the ball at " << centre.transpose();
    EXPECT_TRUE(collidingTimes(world, samples, *ballSnapshot, 0.0, 1e9).empty());
}
}  // namespace

TEST(ManagerFaults, ReplansFromAFreeConfigurationWhenThePolylineIsBlockedBesideATransition)
{
    // During a transition onto a new path the robot is off that path's polyline. A ball on the polyline where the
    // robot would replan from, clear of the robot's own motion: the check finds nothing in the way, and the
    // replanning configuration, taken on the polyline, used to be inside the ball (every replanner then fails at
    // once, call after call). It must be a free configuration: here one further back on the polyline.
    constexpr std::size_t SECOND_REPLAN_TICK = 550;  // t = 1.1 s, during the transition
    World reference;
    std::vector<Eigen::VectorXd> configurations;
    const std::vector<Sample> free = runTransitionEpisode(reference, {}, SECOND_REPLAN_TICK, &configurations);
    ASSERT_EQ(configurations.size(), 2u);
    const double radius = roomAround(configurations[1], free);
    ASSERT_GT(radius, 0.02) << "the robot should pass that configuration off the polyline";
    expectFreeReplanningConfiguration(configurations[1], radius, SECOND_REPLAN_TICK);
}

TEST(ManagerFaults, ReplansFromTheTrajectoryWhenThePolylineIsBlockedAtTheRobot)
{
    // As above, with the ball on the polyline at the robot's projection onto it, when the robot is farthest off
    // the polyline: no free configuration is left on the polyline between the robot and the ball. The robot's own
    // future state is free.
    World reference;
    std::vector<Eigen::VectorXd> configurations, detour;
    const std::vector<Sample> free = runTransitionEpisode(reference, {}, 700, &configurations, &detour);
    ASSERT_GE(detour.size(), 2u);
    const trajectory::Path path(detour);
    std::size_t tick = 0;
    double farthest = 0.0;
    Eigen::VectorXd projection;
    for (const Sample &s : free)
    {
        const auto k = static_cast<std::size_t>(std::lround(s.t * 500.0));
        if (k < 460 || k >= 700 || k % 5 != 0)  // from the switch to the detour (t = 0.91 s), at check ticks
            continue;
        const Eigen::VectorXd p = path.pointAt(path.project(s.q).abscissa);
        if ((p - s.q).norm() > farthest)
        {
            farthest = (p - s.q).norm();
            projection = p;
            tick = k;
        }
    }
    // The robot meets the polyline again later: the ball must only leave it room to brake (the check sees it).
    const double radius = roomAround(projection, free, static_cast<double>(tick) / 500.0 + 0.3);
    ASSERT_GT(radius, 0.02) << "the robot should be off the polyline";
    expectFreeReplanningConfiguration(projection, radius, tick);
}
