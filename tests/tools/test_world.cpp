// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The true and the perceived scene: the perceived pose at t is the true pose at t - delay, late obstacles appear
// late, dynamic obstacles are seen padded (static ones as they are); obstacles spawned on the robot's remaining
// path (point robot and planar arm), clear of the stretch it brakes through.
#include <ompl_replan/Exception.h>
#include <ompl_replan/trajectory/Path.h>
#include <ompl_replan/tools/SimulatedWorld.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

using namespace ompl_replan;
using tools::DynamicObstacleSpec;
using tools::SimulatedWorld;

namespace
{
robot::RobotModelPtr pointRobot()
{
    return robot::RobotModel::makePointRobot(3, 0.05, {0.0}, {4.0});
}

std::optional<Eigen::Vector3d> position(const collision::Scene &scene, const std::string &id)
{
    const auto o = scene.getObstacle(id);
    if (!o)
        return std::nullopt;
    return Eigen::Vector3d(o->pose.translation());
}
}  // namespace

TEST(PerceptionDelay, PerceivedPoseIsTheTruePoseDelayAgo)
{
    const double delay = 0.2, dt = 0.01;
    tools::SimulatedWorldOptions options;
    options.perceptionDelay = delay;
    options.seed = 11;
    auto late = DynamicObstacleSpec::linear(robot::Shape::sphere(0.1), {1, 3, 1}, {3, 3, 1}, 0.4, 0.0, true, "late");
    late.appearTime = 1.0;
    const Eigen::AlignedBox3d region(Eigen::Vector3d(1, 1, 2), Eigen::Vector3d(3, 3, 3));
    SimulatedWorld world(
        pointRobot(), {{"wall", robot::Shape::box(0.1, 1, 1), Eigen::Isometry3d(Eigen::Translation3d(3.5, 1, 1))}},
        {DynamicObstacleSpec::linear(robot::Shape::sphere(0.1), {1, 1, 1}, {3, 1, 1}, 0.5, 0.0, true, "line"),
         DynamicObstacleSpec::randomWalk(robot::Shape::sphere(0.1), 2, region, 1.0, 0.25, "walk"), late},
        options);
    const auto &perceived = *world.getPerceivedScene();
    const auto &truth = *world.getTrueScene();
    const std::vector<std::string> ids{"line", "walk_0", "walk_1", "late"};
    // Present from time 0: the perceived scene shows them from the start, where they were at time 0.
    EXPECT_TRUE(perceived.hasObstacle("wall"));
    EXPECT_TRUE(truth.hasObstacle("wall"));
    EXPECT_EQ(*position(perceived, "line"), *position(truth, "line"));
    EXPECT_FALSE(perceived.hasObstacle("late"));

    std::map<long, std::map<std::string, Eigen::Vector3d>> history;  // true positions by update index
    for (const auto &id : ids)
        if (auto p = position(truth, id))
            history[0][id] = *p;
    const long lag = std::lround(delay / dt);
    std::size_t compared = 0;
    for (long i = 1; i <= 300; ++i)
    {
        const double t = static_cast<double>(i) * dt;
        world.update(t);
        for (const auto &id : ids)
            if (auto p = position(truth, id))
                history[i][id] = *p;
        // The late obstacle: in the true scene from t = 1, in the perceived one from t = 1 + delay.
        EXPECT_EQ(truth.hasObstacle("late"), i >= 100) << "t = " << t;
        EXPECT_EQ(perceived.hasObstacle("late"), i >= 100 + lag) << "t = " << t;
        for (const auto &id : ids)
        {
            const auto seen = position(perceived, id);
            if (!seen)
                continue;
            const auto &past = history[std::max(0L, i - lag)];
            ASSERT_TRUE(past.count(id)) << id << " perceived at t = " << t << " before it existed";
            EXPECT_NEAR((*seen - past.at(id)).norm(), 0.0, 1e-9) << id << " at t = " << t;
            ++compared;
        }
        // Moving obstacles are really seen late: the perceived line is behind the true one once it moves.
        if (i == 150)
        {
            EXPECT_GT((*position(truth, "line") - *position(perceived, "line")).norm(), 0.5 * 0.5 * delay);
        }
    }
    EXPECT_GT(compared, 900u);
}

TEST(PerceptionDelay, BetweenUpdatesThePoseIsInterpolated)
{
    // Updates every 0.01 s, delay 0.015 s: for a linear motion the interpolated pose is the law's exactly.
    tools::SimulatedWorldOptions options;
    options.perceptionDelay = 0.015;
    SimulatedWorld world(pointRobot(), {},
                         {DynamicObstacleSpec::linear(robot::Shape::sphere(0.1), {1, 1, 1}, {3, 1, 1}, 0.5, 0.0,
                                                      false, "line")},
                         options);
    for (int i = 1; i <= 100; ++i)
    {
        const double t = i * 0.01;
        world.update(t);
        const double x = 1.0 + 0.5 * std::max(0.0, t - 0.015);
        EXPECT_NEAR(position(*world.getPerceivedScene(), "line")->x(), x, 1e-9) << "t = " << t;
        EXPECT_NEAR(position(*world.getTrueScene(), "line")->x(), 1.0 + 0.5 * t, 1e-12);
    }
}

TEST(PerceptionDelay, ZeroDelayShowsTheTrueScene)
{
    SimulatedWorld world(pointRobot(), {},
                         {DynamicObstacleSpec::randomWalk(robot::Shape::sphere(0.1), 3,
                                                          {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(3, 3, 3)}, 1.0)});
    for (int i = 1; i <= 50; ++i)
    {
        world.update(i * 0.02);
        const auto truth = world.getTrueScene()->snapshot()->getObstacles();
        const auto seen = world.getPerceivedScene()->snapshot()->getObstacles();
        ASSERT_EQ(truth.size(), seen.size());
        for (std::size_t k = 0; k < truth.size(); ++k)
            EXPECT_TRUE(truth[k].pose.isApprox(seen[k].pose, 1e-15));
    }
}

TEST(PerceptionPadding, DynamicObstaclesAreSeenPaddedStaticOnesAsTheyAre)
{
    tools::SimulatedWorldOptions options;
    options.perceptionPadding = 0.02;
    SimulatedWorld world(pointRobot(), {{"table", robot::Shape::box(1.0, 1.0, 0.1), Eigen::Isometry3d::Identity()}},
                         {DynamicObstacleSpec::linear(robot::Shape::cylinder(0.1, 0.4), Eigen::Vector3d(1, 1, 1),
                                                      Eigen::Vector3d(3, 1, 1), 1.0)},
                         options);
    world.update(0.1);
    const auto truth = world.getTrueScene()->snapshot()->getObstacles();
    const auto seen = world.getPerceivedScene()->snapshot()->getObstacles();
    ASSERT_EQ(truth.size(), 2u);
    ASSERT_EQ(seen.size(), 2u);
    for (std::size_t k = 0; k < truth.size(); ++k)
    {
        ASSERT_EQ(truth[k].id, seen[k].id);
        if (truth[k].id == "table")
        {
            EXPECT_TRUE(seen[k].shape.size.isApprox(Eigen::Vector3d(1.0, 1.0, 0.1))) << "static: as it is";
            continue;
        }
        // Shape::padded: a cylinder gains the padding in radius and twice it in length.
        EXPECT_DOUBLE_EQ(truth[k].shape.radius, 0.1);
        EXPECT_DOUBLE_EQ(seen[k].shape.radius, 0.12);
        EXPECT_DOUBLE_EQ(seen[k].shape.length, 0.44);
    }
}

TEST(SpawnOnPath, PointRobotObstaclesLieOnTheRemainingPath)
{
    const double radius = 0.1;
    const std::vector<Eigen::VectorXd> path{Eigen::Vector3d(0.5, 2, 2), Eigen::Vector3d(2, 3, 2),
                                            Eigen::Vector3d(2.5, 1, 1), Eigen::Vector3d(3.5, 2, 2)};
    const trajectory::Path polyline(path);
    std::vector<double> times;
    for (int k = 1; k <= 30; ++k)
        times.push_back(0.1 * k);
    tools::SimulatedWorldOptions options;
    options.seed = 5;
    SimulatedWorld world(pointRobot(), {}, {DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(radius), times)},
                         options);
    // The robot moves along the path between spawns.
    Eigen::VectorXd robot = path.front();
    world.setRobotSource([&] { return path; }, [&] { return robot; });
    std::vector<tools::SpawnEvent> seen;
    world.setSpawnCallback([&](const tools::SpawnEvent &e) { seen.push_back(e); });
    double spread = 0.0;
    for (int k = 1; k <= 30; ++k)
    {
        const double s0 = polyline.length() * 0.6 * (k - 1) / 29.0;
        robot = polyline.pointAt(s0);
        world.update(0.1 * k);
        ASSERT_EQ(world.getNumSpawned(), static_cast<std::size_t>(k)) << "skipped: " << world.getNumSkippedSpawns();
        const tools::SpawnEvent &e = world.getSpawns().back();
        const Eigen::Vector3d p = *position(*world.getTrueScene(), e.id);
        EXPECT_EQ(p, e.position);
        // On the path (within the obstacle's radius of a path point), ahead of the robot, in the middle part of
        // what remains, away from the robot and the goal.
        const auto projection = polyline.project(p);
        EXPECT_LT(projection.distance, radius);
        const double remaining = polyline.length() - s0;
        EXPECT_GE(projection.abscissa, s0 + 0.2 * remaining - 1e-9);
        EXPECT_LE(projection.abscissa, s0 + 0.8 * remaining + 1e-9);
        EXPECT_GE((p - robot).norm(), 2 * radius);
        EXPECT_GE((p - path.back()).norm(), 2 * radius);
        spread = std::max(spread, std::abs(projection.abscissa - (s0 + 0.5 * remaining)));
    }
    EXPECT_GT(spread, 0.1 * polyline.length());  // drawn, not always the same point
    EXPECT_EQ(seen.size(), 30u);
    EXPECT_EQ(world.getNumDynamicObstacles(), 30u);
    EXPECT_EQ(world.getSpawns().front().id, "spawn_on_path0_0");
}

TEST(SpawnOnPath, ArmObstacleIsAtTheToolTipOfAPathConfiguration)
{
    auto arm = robot::RobotModel::makePlanarArm(3);
    const std::vector<Eigen::VectorXd> path{Eigen::Vector3d(-1.5, 0.5, 0.3), Eigen::Vector3d(0.0, 1.0, -0.5),
                                            Eigen::Vector3d(1.5, 0.2, 0.4)};
    const trajectory::Path polyline(path);
    SimulatedWorld world(arm, {}, {DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(0.05), {0.5, 1.0, 1.5})});
    world.setRobotSource([&] { return path; }, [&] { return path.front(); });
    world.update(2.0);  // all three are due: all placed at this update
    ASSERT_EQ(world.getNumSpawned(), 3u);
    for (const auto &e : world.getSpawns())
    {
        EXPECT_EQ(e.time, 2.0);
        EXPECT_LT(polyline.project(e.configuration).distance, 1e-9);
        const Eigen::Vector3d tip = arm->computeLinkTransform(e.configuration, arm->getTipLink()).translation();
        EXPECT_NEAR((tip - e.position).norm(), 0.0, 1e-12);
        EXPECT_NEAR((*position(*world.getTrueScene(), e.id) - tip).norm(), 0.0, 1e-12);
    }
}

TEST(SpawnOnPath, SkippedAtTheGoalAndMovingWhenAsked)
{
    const std::vector<Eigen::VectorXd> path{Eigen::Vector3d(0.5, 2, 2), Eigen::Vector3d(3.5, 2, 2)};
    auto moving = DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(0.1), {0.5, 1.0}, 0.4, "m");
    moving.directionChangeInterval = 0.0;
    SimulatedWorld world(pointRobot(), {}, {moving});
    Eigen::VectorXd robot = path.front();
    world.setRobotSource([&] { return path; }, [&] { return robot; });
    world.update(0.5);
    ASSERT_EQ(world.getNumSpawned(), 1u);
    const Eigen::Vector3d p0 = world.getSpawns()[0].position;
    robot = path.back();  // nothing remains: the second spawn is skipped
    world.update(1.5);
    EXPECT_EQ(world.getNumSpawned(), 1u);
    EXPECT_EQ(world.getNumSkippedSpawns(), 1u);
    // The first one drifts in a straight line at 0.4 m/s (no direction change, no region).
    EXPECT_NEAR((*position(*world.getTrueScene(), "m_0") - p0).norm(), 0.4, 1e-9);
    EXPECT_FALSE(world.getTrueScene()->hasObstacle("m_1"));
}

TEST(SpawnOnPath, NothingTouchesTheStatesTheRobotBrakesThrough)
{
    // A U-shaped path whose way back runs 0.12 beside the way out. The only candidate drawn lies on the way back,
    // far along the path, but it reaches the stretch the robot needs to brake (1 m at 1 m/s and 1 m/s^2, twice
    // the stopping distance): it must not be placed. At rest there is no braking stretch, and it is placed.
    auto robot = robot::RobotModel::makePointRobot(3, 0.05, {0.0}, {4.0}, 1.0, 1.0);
    const std::vector<Eigen::VectorXd> path{Eigen::Vector3d(0.5, 2, 2), Eigen::Vector3d(2, 2, 2),
                                            Eigen::Vector3d(2, 2.12, 2), Eigen::Vector3d(0.5, 2.12, 2)};
    const trajectory::Path polyline(path);
    auto spec = DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(0.1), {0.5});
    spec.pathFractionMin = spec.pathFractionMax = (1.5 + 0.12 + 0.8) / polyline.length();  // (1.2, 2.12, 2)
    for (const double speed : {1.0, 0.0})
    {
        SimulatedWorld world(robot, {}, {spec});
        world.setRobotSource([&] { return path; }, [&] { return path.front(); });
        world.setVelocitySource([speed] { return Eigen::Vector3d(speed, 0, 0); });
        world.update(0.5);
        if (speed > 0.0)
        {
            EXPECT_EQ(world.getNumSpawned(), 0u);
            EXPECT_EQ(world.getNumSkippedSpawns(), 1u);
        }
        else
        {
            ASSERT_EQ(world.getNumSpawned(), 1u);
            EXPECT_NEAR((world.getSpawns()[0].position - Eigen::Vector3d(1.2, 2.12, 2)).norm(), 0.0, 1e-9);
        }
    }
}

TEST(SpawnOnPath, AMovingSpawnAppearsBeyondItsReachWhileTheRobotBrakes)
{
    // Straight ahead at 1 m/s with 1 m/s^2: the robot brakes in 1 s, through x in [0.5, 1.5] (twice the stopping
    // distance). A sphere (radius 0.1) drawn at x = 2 clears that stretch by 0.35 m when it stands still, but a
    // 0.5 m/s one can cover 0.5 m toward the robot while it brakes: it must not appear there.
    auto robot = robot::RobotModel::makePointRobot(3, 0.05, {0.0}, {4.0}, 1.0, 1.0);
    const std::vector<Eigen::VectorXd> path{Eigen::Vector3d(0.5, 2, 2), Eigen::Vector3d(3.5, 2, 2)};
    for (const double speed : {0.5, 0.2, 0.0})
    {
        auto spec = DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(0.1), {0.5}, speed);
        spec.pathFractionMin = spec.pathFractionMax = 0.5;  // (2, 2, 2)
        spec.directionChangeInterval = 0.0;
        SimulatedWorld world(robot, {}, {spec});
        world.setRobotSource([&] { return path; }, [&] { return path.front(); });
        world.setVelocitySource([] { return Eigen::Vector3d(1.0, 0, 0); });
        world.update(0.5);
        EXPECT_EQ(world.getNumSpawned(), speed > 0.35 ? 0u : 1u) << "speed " << speed;
    }
}
