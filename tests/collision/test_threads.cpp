// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The checker under concurrency: one checker hammered from several threads must give exactly the serial answers;
// snapshots switched (and old ones freed) while other threads check; scene updates published while checking.
// These tests are what ThreadSanitizer watches in CI.
#include "TestUtils.h"

#include "ompl_replan/collision/SpaceInformation.h"

#include <ompl/base/ScopedState.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::collision;
using robot::Shape;
namespace ob = ompl::base;

namespace
{
constexpr int THREADS = 4;

Eigen::Isometry3d at(double x, double y, double z)
{
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, z);
    return pose;
}

std::vector<Eigen::VectorXd> randomStates(const robot::RobotModel &model, int n, std::uint_fast32_t seed)
{
    ompl::RNG rng(seed);
    const Eigen::VectorXd lo = model.getLowerLimits(), hi = model.getUpperLimits();
    std::vector<Eigen::VectorXd> states(n, Eigen::VectorXd(model.getDimension()));
    for (auto &q : states)
        for (Eigen::Index i = 0; i < q.size(); ++i)
            q[i] = rng.uniformReal(lo[i], hi[i]);
    return states;
}

std::vector<Obstacle> randomSpheres(int n, double extent, double zMin, double zMax, std::uint_fast32_t seed)
{
    ompl::RNG rng(seed);
    std::vector<Obstacle> obstacles;
    for (int i = 0; i < n; ++i)
        obstacles.push_back({"s" + std::to_string(i), Shape::sphere(rng.uniformReal(0.03, 0.08)),
                             at(rng.uniformReal(-extent, extent), rng.uniformReal(-extent, extent),
                                rng.uniformReal(zMin, zMax))});
    return obstacles;
}

struct Answers
{
    std::vector<char> valid;
    std::vector<double> clearance;
};

/** Checks states[i] for every i (in an order that depends on \e offset, so threads collide on different states),
    through OMPL states or Eigen vectors. Clearance for every \e clearanceEvery-th state. */
Answers run(const CollisionSpaceInformation &cs, const std::vector<Eigen::VectorXd> &states, int offset,
            bool throughOmpl, int clearanceEvery)
{
    Answers a;
    const int n = static_cast<int>(states.size());
    a.valid.assign(n, 0);
    a.clearance.assign(n, -1.0);
    ob::ScopedState<> s(cs.si->getStateSpace());
    for (int k = 0; k < n; ++k)
    {
        const int i = (k * 7 + offset) % n;
        if (throughOmpl)
        {
            for (Eigen::Index j = 0; j < states[i].size(); ++j)
                s[j] = states[i][j];
            a.valid[i] = cs.si->isValid(s.get());
            if (i % clearanceEvery == 0)
                a.clearance[i] = cs.checker->clearance(s.get());
        }
        else
        {
            a.valid[i] = cs.checker->isValid(states[i]);
            if (i % clearanceEvery == 0)
                a.clearance[i] = cs.checker->clearance(states[i]);
        }
    }
    return a;
}

void hammer(const CollisionSpaceInformation &cs, const std::vector<Eigen::VectorXd> &states, int clearanceEvery)
{
    const Answers serial = run(cs, states, 0, false, clearanceEvery);
    int valid = 0;
    for (char v : serial.valid)
        valid += v;
    EXPECT_GT(valid, 0);
    EXPECT_LT(valid, static_cast<int>(states.size())) << "the scene should give both answers";

    std::vector<Answers> answers(THREADS);
    std::vector<std::thread> threads;
    for (int t = 0; t < THREADS; ++t)
        threads.emplace_back([&, t] { answers[t] = run(cs, states, 13 * t + 1, t % 2 == 1, clearanceEvery); });
    for (auto &th : threads)
        th.join();
    for (int t = 0; t < THREADS; ++t)
    {
        int mismatches = 0;
        for (std::size_t i = 0; i < states.size(); ++i)
            mismatches += answers[t].valid[i] != serial.valid[i] || answers[t].clearance[i] != serial.clearance[i];
        EXPECT_EQ(mismatches, 0) << "thread " << t;
    }
}
}  // namespace

TEST(CheckerThreads, HammerPlanarArmMatchesSerial)
{
    auto arm = robot::RobotModel::makePlanarArm(6, 0.2, 0.02);
    // 40 obstacles: more than the linear-scan threshold, so the broadphase tree is in use.
    auto cs = makeSpaceInformation(arm, SceneSnapshot::create(randomSpheres(40, 1.1, -0.05, 0.05, 3)));
    hammer(cs, randomStates(*arm, 3000, 11), 3);
}

TEST(CheckerThreads, HammerPandaMatchesSerial)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    auto panda = test::loadPanda();
    auto cs = makeSpaceInformation(panda, SceneSnapshot::create(randomSpheres(10, 0.7, 0.0, 1.0, 5)));
    hammer(cs, randomStates(*panda, 600, 12), 10);
}

TEST(CheckerThreads, TinyContextPoolStillCorrect)
{
    // One preallocated context for four threads: the others take temporary ones.
    auto arm = robot::RobotModel::makePlanarArm(5, 0.2, 0.02);
    SpaceInformationOptions options;
    options.checker.contextPoolSize = 1;
    auto cs = makeSpaceInformation(arm, SceneSnapshot::create(randomSpheres(8, 1.0, -0.05, 0.05, 4)), options);
    hammer(cs, randomStates(*arm, 1500, 13), 5);
}

TEST(CheckerThreads, SnapshotSwitchingWhileChecking)
{
    // A point robot at the origin; snapshot A has a ball 0.2 away, B one 0.5 away, C one overlapping it. Each call
    // must see exactly one snapshot: (valid, dist) is (true, 0.2), (true, 0.5) or (false, 0), never a mix.
    auto robot = robot::RobotModel::makePointRobot(3, 0.1, {-2.0}, {2.0});
    auto make = [](char which, std::uint64_t revision)
    {
        const double x = which == 'A' ? 0.4 : which == 'B' ? 0.7 : 0.1;
        return SceneSnapshot::create({{"ball", Shape::sphere(0.1), at(x, 0, 0)}}, revision);
    };
    auto cs = makeSpaceInformation(robot, make('A', 0));
    std::atomic<bool> stop{false};
    std::atomic<int> bad{0}, started{0}, seen[3] = {0, 0, 0};
    std::vector<std::thread> readers;
    for (int t = 0; t < THREADS - 1; ++t)
        readers.emplace_back(
            [&]
            {
                ob::ScopedState<> s(cs.si->getStateSpace());
                s = std::vector<double>{0.0, 0.0, 0.0};
                ++started;
                while (!stop.load())
                {
                    double dist = -1.0;
                    const bool valid = cs.checker->isValid(s.get(), dist);
                    if (valid && std::abs(dist - 0.2) < 1e-9)
                        ++seen[0];
                    else if (valid && std::abs(dist - 0.5) < 1e-9)
                        ++seen[1];
                    else if (!valid && dist == 0.0)
                        ++seen[2];
                    else
                        ++bad;
                }
            });
    while (started.load() < THREADS - 1)
        std::this_thread::yield();
    // Fresh snapshots every time, so the previous one is freed while readers may still hold it.
    for (int i = 1; i <= 3000 || seen[0].load() + seen[1].load() + seen[2].load() < 3000; ++i)
        cs.checker->setSnapshot(make("ABC"[i % 3], i));
    stop = true;
    for (auto &r : readers)
        r.join();
    EXPECT_EQ(bad.load(), 0);
    EXPECT_GT(seen[0].load() + seen[1].load() + seen[2].load(), 0);
}

TEST(CheckerThreads, SceneUpdatesWhileChecking)
{
    // A writer moves a ball along x and publishes each snapshot; readers check the robot at the origin against the
    // snapshot they loaded and compare with the analytic answer for that snapshot's ball.
    auto robot = robot::RobotModel::makePointRobot(3, 0.1, {-2.0}, {2.0});
    Scene scene;
    scene.addObstacle("ball", Shape::sphere(0.1), at(1.0, 0, 0));
    auto cs = makeSpaceInformation(robot, scene);
    std::atomic<bool> stop{false};
    std::atomic<int> wrong{0}, checks{0}, started{0};
    std::vector<std::thread> readers;
    for (int t = 0; t < THREADS - 1; ++t)
        readers.emplace_back(
            [&]
            {
                const Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
                ++started;
                while (!stop.load())
                {
                    const SceneSnapshotPtr snapshot = cs.checker->getSnapshot();
                    const double x = snapshot->getObstacles().at(0).pose.translation().x();
                    const bool truth = std::abs(x) > 0.2;
                    if (cs.checker->isValid(q, *snapshot) != truth)
                        ++wrong;
                    if (std::abs(std::abs(x) - 0.2) > 1e-9 && truth &&
                        std::abs(cs.checker->clearance(q, *snapshot) - (std::abs(x) - 0.2)) > 1e-9)
                        ++wrong;
                    ++checks;
                }
            });
    while (started.load() < THREADS - 1)
        std::this_thread::yield();
    int moves = 0;
    for (; moves < 1000 || checks.load() < 3000; ++moves)
    {
        scene.moveObstacle("ball", at(std::cos(moves * 0.05), 0, 0));
        cs.checker->setSnapshot(scene.snapshot());
    }
    stop = true;
    for (auto &r : readers)
        r.join();
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_GE(checks.load(), 3000);
    EXPECT_EQ(cs.checker->getSnapshot()->getRevision(), 1u + static_cast<std::uint64_t>(moves));
}

// BudgetMode::WORK with threads that check at once on one checker (MPRRT's workers): each check takes its share of
// the budget before it is made, so however the threads interleave, the count over all of them stays below the budget
// plus one motion's states (the one motion check that may run past it; every other one ends at its next state, as
// refused). Here every thread starts a motion of many states at once, on a budget smaller than one of them.
TEST(CheckerThreads, ThreadsShareTheCheckBudget)
{
    auto cs = makeSpaceInformation(robot::RobotModel::makePointRobot(3, 0.1, {-2.0}, {2.0}),
                                   SceneSnapshot::create({{"box", Shape::box(0.2, 0.2, 0.2), at(0, 0, 1.5)}}));
    ob::StateSpace &space = *cs.si->getStateSpace();
    space.setLongestValidSegmentFraction(1e-4);
    space.setup();
    std::vector<ob::ScopedState<>> ends;
    for (const double x : {-1.0, 1.0})
    {
        ends.emplace_back(cs.si);
        ends.back()[0] = x;
        ends.back()[1] = 0.5;
        ends.back()[2] = 0.0;
    }
    const unsigned int states = space.validSegmentCount(ends[0].get(), ends[1].get());
    ASSERT_GT(states, 2000u);
    ASSERT_TRUE(cs.motionValidator->checkMotion(ends[0].get(), ends[1].get(), *cs.checker->getSnapshot()));

    constexpr std::size_t BUDGET = 500;
    for (int round = 0; round < 10; ++round)
    {
        cs.checker->setCheckBudget(BUDGET);
        std::atomic<int> ready{0};
        std::vector<std::thread> threads;
        for (int t = 0; t < THREADS; ++t)
            threads.emplace_back(
                [&, t]
                {
                    ob::ScopedState<> last(cs.si);
                    std::pair<ob::State *, double> lastValid{last.get(), 0.0};
                    ++ready;
                    while (ready.load() < THREADS)
                        std::this_thread::yield();
                    // Motions (both ways of asking) and states until one is refused.
                    for (int k = 0;; ++k)
                    {
                        const bool valid =
                            k % 3 == 2 ? cs.si->isValid(ends[1].get())
                                       : (t % 2 == 0 ? cs.si->checkMotion(ends[0].get(), ends[1].get())
                                                     : cs.si->checkMotion(ends[0].get(), ends[1].get(), lastValid));
                        if (!valid)
                            break;
                    }
                });
        for (auto &thread : threads)
            thread.join();
        EXPECT_LT(cs.checker->getCheckCount(), BUDGET + states) << "round " << round;
        EXPECT_GE(cs.checker->getCheckCount(), BUDGET) << "round " << round;
        EXPECT_GE(cs.checker->getRefusedCheckCount(), static_cast<std::size_t>(THREADS)) << "round " << round;
    }
    cs.checker->resetCheckCount();
}
