// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Whole episodes of the manager with a 3D point robot and FromScratch: a free path within the limits, exact
// reproducibility of a seeded simulated episode (in two forked children), a real-time episode with an obstacle,
// stopping before an impassable wall and resuming when it goes, and speed scaling.
#include "ChildProcess.h"
#include "manager/ManagerTestUtils.h"

#include <ompl_replan/robot/Geometry.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

using namespace ompl_replan;
using namespace ompl_replan::test;
using manager::EventType;
using manager::ManagerState;

namespace
{
/** Every command within the limits (relative 1e-6), continuous in position and velocity. */
void expectWithinLimits(const std::vector<Sample> &samples, double dt)
{
    const double tol = 1.0 + 1e-6;
    std::size_t bad = 0;
    for (std::size_t k = 0; k < samples.size() && bad < 5; ++k)
    {
        const auto &s = samples[k];
        for (Eigen::Index i = 0; i < s.q.size(); ++i)
        {
            if (!(std::abs(s.qd[i]) <= VMAX * tol) || !(std::abs(s.qdd[i]) <= AMAX * tol) || !s.q.allFinite())
            {
                ADD_FAILURE() << "t = " << s.t << ": joint " << i << " qd " << s.qd[i] << " qdd " << s.qdd[i];
                ++bad;
            }
        }
        if (k == 0)
            continue;
        const auto &p = samples[k - 1];
        EXPECT_NEAR(s.t - p.t, dt, 1e-9);
        const double dq = (s.q - p.q).cwiseAbs().maxCoeff();
        const double dqd = (s.qd - p.qd).cwiseAbs().maxCoeff();
        if (!(dq <= VMAX * dt * tol) || !(dqd <= AMAX * dt * tol + 1e-9))
        {
            ADD_FAILURE() << "t = " << s.t << ": position step " << dq << " (max " << VMAX * dt << "), velocity step "
                          << dqd << " (max " << AMAX * dt << ")";
            ++bad;
        }
    }
}

struct EpisodeResult
{
    ManagerState state;
    manager::ManagerStatistics stats;
};

EpisodeResult runFree(World &world, double scaling, Recorder &recorder)
{
    auto setup = world.fromScratchSetup();
    manager::ReplanManager mgr(setup);
    recorder.attach(mgr);
    mgr.setSpeedScaling(scaling);
    const auto state = mgr.run();
    return {state, mgr.getStatistics()};
}
}  // namespace

TEST(ManagerEpisode, FreePathWithinLimits)
{
    World world;
    Recorder recorder;
    const auto result = runFree(world, 1.0, recorder);
    ASSERT_EQ(result.state, ManagerState::GOAL_REACHED);
    EXPECT_EQ(recorder.count(EventType::GOAL_REACHED), 1u);
    EXPECT_EQ(recorder.count(EventType::FAILED), 0u);
    ASSERT_GT(recorder.samples.size(), 100u);
    expectWithinLimits(recorder.samples, 1.0 / 500.0);
    // The first command is the state one cycle after the start, at rest.
    EXPECT_LE((recorder.samples.front().q - world.start).norm(), AMAX / (500.0 * 500.0));
    EXPECT_LE(recorder.samples.front().qd.norm(), AMAX / 500.0 + 1e-12);
    EXPECT_LE((recorder.samples.back().q - world.goal).norm(), 1e-3);
    // A 3-unit straight line at 1 unit/s with 0.5 s ramps: about 3.5 s.
    EXPECT_GT(result.stats.executionTime, 3.0);
    EXPECT_LT(result.stats.executionTime, 6.0);
    EXPECT_NEAR(result.stats.executionTime, recorder.samples.back().t, 1e-9);
    EXPECT_GE(result.stats.initialPathLength, 3.0 - 1e-6);
    EXPECT_EQ(result.stats.replannerFaults, 0u);
    EXPECT_EQ(result.stats.stops, 0u);
}

// ---------------------------------------------------------------------------------------------------------------
namespace
{
struct Digest
{
    std::uint64_t hash{0};
    std::uint64_t samples{0};
    std::uint64_t events{0};
    std::uint64_t replans{0};
    /** Paths taken from the calls' results, and from what the replanner reported during its calls. */
    std::uint64_t newPaths{0};
    std::uint64_t reportedPaths{0};
    std::uint64_t switches{0};
    int state{-1};
};

/** A seeded simulated WORK episode with a ball spawned on the initial path at t = 1; runs in a forked child. */
Digest seededEpisode()
{
    Digest d;
    World world;
    auto setup = world.fromScratchSetup(5000);
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    bool spawned = false;
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!spawned && t >= 1.0)
            {
                const Eigen::VectorXd c = pointAlong(mgr.getInitialPath(), 0.6);
                world.scene->addObstacle("ball", robot::Shape::sphere(0.3), at(c[0], c[1], c[2]));
                spawned = true;
            }
        });
    d.state = static_cast<int>(mgr.run());
    Hash h;
    for (const auto &s : recorder.samples)
    {
        h.add(s.t);
        h.add(s.q);
        h.add(s.qd);
        h.add(s.qdd);
    }
    for (const auto &e : recorder.events)
    {
        // Overruns and fault durations are wall-clock measurements: not part of the simulated episode.
        if (e.type == EventType::REPLAN_OVERRUN || e.type == EventType::CYCLE_OVERRUN)
            continue;
        ++d.events;
        h.add(static_cast<double>(e.type));
        h.add(e.time);
        h.add(e.status ? static_cast<double>(*e.status) : -1.0);
        h.add(static_cast<double>(e.revision));
        h.add(static_cast<double>(e.pathVersion));
        if (e.type != EventType::REPLANNER_FAULT)
            h.add(e.value);
    }
    const auto stats = mgr.getStatistics();
    d.hash = h.value();
    d.samples = recorder.samples.size();
    d.replans = stats.replanCalls;
    d.newPaths = stats.newPaths;
    d.reportedPaths = stats.reportedPaths;
    d.switches = stats.pathSwitches;
    return d;
}

Digest runInChild()
{
    return valueFromChild<Digest>(seededEpisode).value_or(Digest{});
}
}  // namespace

// OMPL's RNGs cannot be re-seeded inside a process: each episode runs in a child forked before any OMPL object
// or thread exists here (the test main only called ompl::RNG::setSeed(42)), so both start from the same seed.
TEST(ManagerEpisode, SeededSimulatedEpisodeIsReproducible)
{
    const Digest a = runInChild();
    const Digest b = runInChild();
    ASSERT_EQ(a.state, static_cast<int>(ManagerState::GOAL_REACHED));
    ASSERT_EQ(b.state, static_cast<int>(ManagerState::GOAL_REACHED));
    // Not trivial: the ball made the manager replan and switch paths.
    EXPECT_GE(a.replans, 1u);
    EXPECT_GE(a.newPaths + a.reportedPaths, 1u);
    EXPECT_GE(a.switches, 1u);
    EXPECT_GT(a.samples, 1000u);
    EXPECT_EQ(a.samples, b.samples);
    EXPECT_EQ(a.events, b.events);
    EXPECT_EQ(a.replans, b.replans);
    EXPECT_EQ(a.newPaths, b.newPaths);
    EXPECT_EQ(a.reportedPaths, b.reportedPaths);
    EXPECT_EQ(a.switches, b.switches);
    EXPECT_EQ(a.hash, b.hash);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(ManagerEpisode, RealTimeEpisodeAvoidsSpawnedObstacle)
{
    World world;
    auto setup = world.fromScratchSetup();
    setup.settings.clock = manager::ClockMode::REAL_TIME;
    setup.settings.budget = manager::BudgetMode::MEASURED;
    setup.settings.timeLimit = 30.0;
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    std::atomic<bool> spawned{false};
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!spawned && t >= 0.8)
            {
                const Eigen::VectorXd c = pointAlong(mgr.getInitialPath(), 0.65);
                world.scene->addObstacle("ball", robot::Shape::sphere(0.3), at(c[0], c[1], c[2]));
                spawned = true;
            }
        });
    mgr.start();
    ASSERT_TRUE(mgr.waitForCompletion(90.0)) << "no outcome in 90 s";
    mgr.stop();
    EXPECT_EQ(mgr.getState(), ManagerState::GOAL_REACHED);
    ASSERT_TRUE(spawned);
    ASSERT_FALSE(recorder.samples.empty());
    EXPECT_LE((recorder.samples.back().q - world.goal).norm(), 1e-3);
    // The ball is ahead of everything commanded before it appeared: no command may touch it.
    const auto snapshot = world.scene->snapshot();
    const auto colliding = collidingTimes(world, recorder.samples, *snapshot, -1.0, 1e9);
    EXPECT_TRUE(colliding.empty()) << colliding.size() << " commands in collision, first at t = " << colliding[0];
    EXPECT_GE(recorder.count(EventType::OBSTRUCTION), 1u);
    const auto stats = mgr.getStatistics();
    EXPECT_GE(stats.replanCalls, 1u);
    for (const auto &s : recorder.samples)
        ASSERT_TRUE(s.q.allFinite() && s.qd.allFinite() && s.qdd.allFinite()) << "t = " << s.t;
}

// ---------------------------------------------------------------------------------------------------------------
TEST(ManagerEpisode, StopsBeforeImpassableWallAndResumes)
{
    World world;
    auto setup = world.fromScratchSetup(3000);
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    collision::SceneSnapshotPtr wallSnapshot;
    bool added = false, removed = false;
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!added && t >= 0.5)
            {
                // x in [1.95, 2.05], the whole y-z cross-section of the box [0, 4]^3.
                world.scene->addObstacle("wall", robot::Shape::box(0.1, 4.4, 4.4), at(2.0, 2.0, 2.0));
                wallSnapshot = world.scene->snapshot();
                added = true;
            }
            if (added && !removed && t >= 3.0)
            {
                world.scene->removeObstacle("wall");
                removed = true;
            }
        });
    const auto state = mgr.run();
    ASSERT_TRUE(added && removed);
    EXPECT_EQ(state, ManagerState::GOAL_REACHED);

    const double stopping = recorder.firstTime(EventType::STOPPING);
    const double stopped = recorder.firstTime(EventType::STOPPED);
    ASSERT_GE(stopping, 0.5);
    ASSERT_GT(stopped, stopping);
    EXPECT_LT(stopped, 3.0);
    EXPECT_GE(mgr.getStatistics().stops, 1u);

    const auto colliding = collidingTimes(world, recorder.samples, *wallSnapshot, 0.5, 3.0);
    EXPECT_TRUE(colliding.empty()) << colliding.size() << " commands in collision, first at t = " << colliding[0];
    double maxX = 0.0;
    for (const auto &s : recorder.samples)
        if (s.t < 3.0)
            maxX = std::max(maxX, s.q[0]);
    EXPECT_LT(maxX, 1.95 - RADIUS);
    // At rest from the STOPPED event until the wall goes (the check may take one period to see it gone).
    for (const auto &s : recorder.samples)
        if (s.t >= stopped && s.t < 3.0)
        {
            ASSERT_LE(s.qd.norm(), 1e-9) << "moving at t = " << s.t;
            ASSERT_LE(s.qdd.norm(), 1e-9) << "accelerating at t = " << s.t;
        }
    const double resumed =
        std::max(recorder.firstTime(EventType::RESUMED, 3.0), recorder.firstTime(EventType::PATH_SWITCHED, 3.0));
    EXPECT_GE(resumed, 3.0) << "neither RESUMED nor PATH_SWITCHED after the wall went";
    EXPECT_EQ(recorder.count(EventType::GOAL_REACHED), 1u);
    EXPECT_LE((recorder.samples.back().q - world.goal).norm(), 1e-3);
    expectWithinLimits(recorder.samples, 1.0 / 500.0);
}

// ---------------------------------------------------------------------------------------------------------------
TEST(ManagerEpisode, HalfSpeedScalingDoublesDuration)
{
    World fast(8.0), slow(8.0);
    Recorder fastRecorder, slowRecorder;
    const auto full = runFree(fast, 1.0, fastRecorder);
    const auto half = runFree(slow, 0.5, slowRecorder);
    ASSERT_EQ(full.state, ManagerState::GOAL_REACHED);
    ASSERT_EQ(half.state, ManagerState::GOAL_REACHED);
    const double ratio = half.stats.executionTime / full.stats.executionTime;
    EXPECT_GE(ratio, 1.7) << full.stats.executionTime << " s vs " << half.stats.executionTime << " s";
    EXPECT_LE(ratio, 2.3) << full.stats.executionTime << " s vs " << half.stats.executionTime << " s";
    expectWithinLimits(slowRecorder.samples, 1.0 / 500.0);
    // Requested before start(), with the robot at rest: half speed from the first cycle.
    for (const auto &s : slowRecorder.samples)
        ASSERT_LE(s.qd.cwiseAbs().maxCoeff(), 0.5 * VMAX * (1.0 + 1e-6)) << "t = " << s.t;
    EXPECT_EQ(half.stats.speedScalingClamps, 0u);
}

TEST(ManagerEpisode, ZeroSpeedScalingHoldsTheRobot)
{
    // The applied scaling follows the request at Trajectory::maxScalingRate() (0.2 /s with the default 10 %
    // reserve): 5 s from 1 to 0, so the path is long enough to stop on it.
    World world(8.0);
    auto setup = world.fromScratchSetup();
    setup.settings.timeLimit = 40.0;
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (t >= 1.0 && t < 8.0)
                mgr.setSpeedScaling(0.0);
            else if (t >= 8.0)
                mgr.setSpeedScaling(1.0);
        });
    ASSERT_EQ(mgr.run(), ManagerState::GOAL_REACHED);
    expectWithinLimits(recorder.samples, 1.0 / 500.0);
    // The first sample at rest after the request; then still until the request is lifted.
    const Sample *rest = nullptr;
    for (const auto &s : recorder.samples)
        if (s.t > 1.0 && s.qd.norm() == 0.0)
        {
            rest = &s;
            break;
        }
    ASSERT_NE(rest, nullptr);
    EXPECT_LT(rest->t, 6.5) << "the ramp-down took too long";
    EXPECT_GT(rest->q[0], world.start[0] + 0.1);
    std::size_t held = 0;
    for (const auto &s : recorder.samples)
        if (s.t >= rest->t && s.t < 8.0)
        {
            ASSERT_EQ(s.qd.norm(), 0.0) << "t = " << s.t;
            ASSERT_LE((s.q - rest->q).norm(), 1e-12) << "t = " << s.t;
            ++held;
        }
    EXPECT_GT(held, 500u);
    EXPECT_LT(rest->q[0], world.goal[0] - 1.0);
    EXPECT_EQ(mgr.getStatistics().speedScalingClamps, 0u);
    EXPECT_LE((recorder.samples.back().q - world.goal).norm(), 1e-3);
}

TEST(ManagerEpisode, OutOfRangeSpeedScalingIsClamped)
{
    World world;
    auto setup = world.fromScratchSetup();
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.setSpeedScaling(std::numeric_limits<double>::quiet_NaN());
    mgr.setSpeedScaling(-0.5);
    mgr.setSpeedScaling(1.5);  // clamped to 1: the episode runs at full speed
    mgr.setSpeedScaling(0.7);  // in range: not counted
    mgr.setSpeedScaling(1.0);
    EXPECT_EQ(mgr.getStatistics().speedScalingClamps, 3u);
    bool requested = false;
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!requested && t >= 1.0)
            {
                mgr.setSpeedScaling(std::numeric_limits<double>::infinity());  // clamped to 1
                requested = true;
            }
        });
    ASSERT_EQ(mgr.run(), ManagerState::GOAL_REACHED);
    EXPECT_EQ(mgr.getStatistics().speedScalingClamps, 4u);
    EXPECT_EQ(recorder.count(EventType::SPEED_SCALING_CLAMPED), 4u);
    std::size_t nan = 0;
    for (const auto &e : recorder.events)
        if (e.type == EventType::SPEED_SCALING_CLAMPED && std::isnan(e.value))
            ++nan;
    EXPECT_EQ(nan, 1u) << "the event carries the requested value";
    expectWithinLimits(recorder.samples, 1.0 / 500.0);
}
