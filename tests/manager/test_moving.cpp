// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Episodes of the manager among moving obstacles and people, with a 3D point robot: a ball on a collision course is
// braked for before it reaches the path, a person walking up to the robot at 1.6 m/s stops it before the separation
// falls below the protective separation distance (ISO/TS 15066), and a robot standing before a wall steps aside
// from a ball that comes from behind; and a first path is found when what a ball sweeps closes the only way for a
// while.
#include "manager/ManagerTestUtils.h"

#include <ompl_replan/robot/Geometry.h>
#include <ompl_replan/safety/SeparationMonitor.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace ompl_replan;
using namespace ompl_replan::test;
using manager::EventType;
using manager::ManagerState;

namespace
{
/** The robot's speed (joint space = Cartesian for the point robot). */
double speed(const Sample &s)
{
    return s.qd.norm();
}
}  // namespace

TEST(ManagerMovingWorld, BrakesForABallOnACollisionCourseBeforeItReachesThePath)
{
    // The robot runs along y = z = 2 from x = 0.5 to 3.5 (accelerating at 1.4 m/s^2 to 1 m/s) and is at x = 2 at
    // t = 1.857. A ball (radius 0.1) comes toward that point from beside the path at 0.8 m/s, timed to be there
    // then: it touches the robot's way (|y - 2| < 0.15) for t in [1.67, 2.04] and goes on to y = 0.5, where it
    // stops. Unchecked, they collide. Its velocity is given to the scene.
    World world;
    // A replanner that finds nothing: the robot can only brake and resume.
    std::shared_ptr<ScriptedReplanner> replanner;
    auto setup = world.setupWith(keepIn(replanner, ScriptedReplanner::Mode::LOOP_UNTIL_PTC));
    const double v = 0.8, y0 = 2.0 + v * 1.857, yEnd = 0.5;
    auto ballY = [&](double t) { return std::max(yEnd, y0 - v * t); };
    world.scene->addObstacle({"ball", robot::Shape::sphere(0.1), at(2.0, y0, 2.0), Eigen::Vector3d(0, -v, 0)});
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.setWorldUpdate(
        [&](double t)
        {
            const bool moving = ballY(t) > yEnd;
            world.scene->moveObstacle("ball", at(2.0, ballY(t), 2.0), t, Eigen::Vector3d(0, moving ? -v : 0.0, 0),
                                      Eigen::Vector3d::Zero());
        });
    const auto state = mgr.run();
    EXPECT_EQ(state, ManagerState::GOAL_REACHED);

    const double enters = (y0 - 2.15) / v;  // 1.67 s: the ball reaches the robot's way
    const double stopping = recorder.firstTime(EventType::STOPPING);
    ASSERT_GE(stopping, 0.0) << "the robot never braked";
    EXPECT_LT(stopping, enters) << "braked only once the ball was on the path";
    for (const Sample &s : recorder.samples)
    {
        const Eigen::Vector3d ball(2.0, ballY(s.t), 2.0);
        const double gap = (s.q - ball).norm() - 0.1 - RADIUS;
        ASSERT_GT(gap, 0.0) << "contact at t = " << s.t << " at speed " << speed(s);
    }
}

TEST(ManagerMovingWorld, StopsForAPersonWalkingUpAt1600mmPerSecondBeforeTheSeparationIsTooSmall)
{
    // A person (a sphere of radius 0.25 standing for the torso) walks along the path toward the robot at 1.6 m/s,
    // from x = 5 to x = 3.0, stays there for 2 s, then walks away sideways (to y = 5.5) and the robot goes on.
    World world;
    auto setup = world.fromScratchSetup(3000);
    const double speedOfPerson = 1.6, xStop = 3.0, arrive = (5.0 - xStop) / speedOfPerson, leave = arrive + 2.0;
    auto personAt = [&](double t) -> Eigen::Vector3d
    {
        if (t < arrive)
            return {5.0 - speedOfPerson * t, 2.0, 2.0};
        return {xStop, std::min(5.5, 2.0 + speedOfPerson * std::max(0.0, t - leave)), 2.0};
    };
    auto personVelocity = [&](double t) -> Eigen::Vector3d
    {
        if (t < arrive)
            return {-speedOfPerson, 0.0, 0.0};
        return {0.0, t > leave && personAt(t).y() < 5.5 ? speedOfPerson : 0.0, 0.0};
    };
    collision::Obstacle person{"person", robot::Shape::sphere(0.25), at(5.0, 2.0, 2.0), personVelocity(0.0)};
    person.human = true;
    world.scene->addObstacle(person);
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.setWorldUpdate(
        [&](double t)
        {
            const Eigen::Vector3d p = personAt(t);
            world.scene->moveObstacle("person", at(p.x(), p.y(), p.z()), t, personVelocity(t), Eigen::Vector3d::Zero());
        });
    const auto state = mgr.run();
    EXPECT_EQ(state, ManagerState::GOAL_REACHED);
    EXPECT_GE(mgr.getStatistics().separationStops + mgr.getStatistics().stops, 1u);

    // Judge every command with the same definition of S_p, on the true position of the person at that instant:
    // the robot may only move while the separation is at least S_p at its speed, braking at its limits.
    const manager::ManagerSettings &settings = setup.settings;
    safety::SeparationMonitor monitor(world.space.checker, settings.separation, settings.separationReactionTime());
    double closest = 1e9;
    for (const Sample &s : recorder.samples)
    {
        if (speed(s) <= 1e-6)
            continue;
        const Eigen::Vector3d p = personAt(s.t);
        collision::Obstacle truth{"person", robot::Shape::sphere(0.25), at(p.x(), p.y(), p.z())};
        truth.human = true;
        truth.stamp = s.t;
        const auto snapshot = collision::SceneSnapshot::create({truth});
        // Velocity s.qd at scaling 1, and its braking time: a brake stops every joint together, as fast as the most
        // loaded one can (max_i |qd_i| / a_max).
        const double stopTime = s.qd.cwiseAbs().maxCoeff() / AMAX;
        const safety::SeparationAssessment a = monitor.assess(s.q, s.qd, 1.0, stopTime, *snapshot, s.t, false);
        closest = std::min(closest, a.separation);
        ASSERT_FALSE(a.violated) << "t = " << s.t << ": moving at " << speed(s) << " m/s " << a.separation
                                 << " m from the person, S_p = " << a.required << " m";
    }
    EXPECT_LT(closest, 1.5) << "the robot never came near the person: the test shows nothing";
}

TEST(ManagerMovingWorld, EscapesFromABallThatApproachesFromBehind)
{
    // A wall across the whole box at x = 2.5, from t = 0.2, stops the robot before it; then a ball (radius 0.2) rolls
    // along the robot's way from behind at 0.5 m/s and on through the wall. Standing still, the robot would be hit at
    // about t = 4.5; it must step aside, and nothing may touch it at any time.
    World world;
    auto setup = world.fromScratchSetup(3000);
    setup.settings.timeLimit = 12.0;
    const double v = 0.5, x0 = -1.0;
    bool wall = false;
    auto ballX = [&](double t) { return x0 + v * t; };
    world.scene->addObstacle({"ball", robot::Shape::sphere(0.2), at(x0, 2.0, 2.0), Eigen::Vector3d(v, 0, 0)});
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.setWorldUpdate(
        [&](double t)
        {
            if (!wall && t >= 0.2)
                world.scene->addObstacle("wall", robot::Shape::box(0.1, 4.4, 4.4), at(2.5, 2.0, 2.0));
            wall = wall || t >= 0.2;
            world.scene->moveObstacle("ball", at(ballX(t), 2.0, 2.0), t, Eigen::Vector3d(v, 0, 0),
                                      Eigen::Vector3d::Zero());
        });
    mgr.run();
    EXPECT_GE(recorder.count(EventType::ESCAPE_STARTED), 1u);
    EXPECT_GE(mgr.getStatistics().escapes, 1u);
    for (const Sample &s : recorder.samples)
    {
        const double gap = (s.q - Eigen::Vector3d(ballX(s.t), 2.0, 2.0)).norm() - 0.2 - RADIUS;
        ASSERT_GT(gap, 0.0) << "the ball touches the robot at t = " << s.t << " (speed " << speed(s) << ")";
        ASSERT_LT(s.q.x(), 2.45 - RADIUS + 1e-9) << "through the wall at t = " << s.t;
    }
    EXPECT_GT(ballX(recorder.samples.back().t), 3.0) << "the ball has not passed the robot: the test shows nothing";
}

TEST(ManagerMovingWorld, StartsWhenWhatAnObstacleSweepsCutsTheStartOffFromTheGoalForAWhile)
{
    // A wall at x = 2 with one opening (y, z in [1.8, 2.2]); a ball of radius 0.25 beside it at t = 0 (y = 2.7) rolls
    // through it at 1 m/s along -y and stops at y = 1. Over the check horizon (1 s) its sweep covers the whole
    // opening, so the first planning finds no path; the manager plans around where the ball is now, holds the robot
    // while the ball passes, and goes through once it has.
    World world;
    auto setup = world.fromScratchSetup(5000);
    setup.settings.timeLimit = 15.0;
    auto addBox = [&](const char *id, double sy, double sz, double y, double z)
    { world.scene->addObstacle(id, robot::Shape::box(0.1, sy, sz), at(2.0, y, z)); };
    addBox("below", 2.0, 4.4, 0.8, 2.0);
    addBox("above", 2.0, 4.4, 3.2, 2.0);
    addBox("under", 0.4, 2.0, 2.0, 0.8);
    addBox("over", 0.4, 2.0, 2.0, 3.2);
    const double v = 1.0, y0 = 2.7, yEnd = 1.0, radius = 0.25;
    auto ballY = [&](double t) { return std::max(yEnd, y0 - v * t); };
    world.scene->addObstacle({"ball", robot::Shape::sphere(radius), at(2.0, y0, 2.0), Eigen::Vector3d(0, -v, 0)});
    manager::ReplanManager mgr(setup);
    Recorder recorder;
    recorder.attach(mgr);
    mgr.setWorldUpdate(
        [&](double t)
        {
            world.scene->moveObstacle("ball", at(2.0, ballY(t), 2.0), t,
                                      Eigen::Vector3d(0, ballY(t) > yEnd ? -v : 0.0, 0), Eigen::Vector3d::Zero());
        });
    EXPECT_EQ(mgr.run(), ManagerState::GOAL_REACHED);
    ASSERT_FALSE(recorder.samples.empty());
    for (const Sample &s : recorder.samples)
    {
        const double gap = (s.q - Eigen::Vector3d(2.0, ballY(s.t), 2.0)).norm() - radius - RADIUS;
        ASSERT_GT(gap, 0.0) << "the ball touches the robot at t = " << s.t << " (speed " << speed(s) << ")";
        if (std::abs(s.q.x() - 2.0) < 0.05 + RADIUS)
        {
            ASSERT_GE(s.q.y(), 1.8 + RADIUS - 1e-9) << "through the wall at t = " << s.t;
            ASSERT_LE(s.q.y(), 2.2 - RADIUS + 1e-9) << "through the wall at t = " << s.t;
        }
    }
}
