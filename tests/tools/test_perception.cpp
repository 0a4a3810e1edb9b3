// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Perception with motion: the perceived scene's poses carry the time they show (t - delay) and the velocity of the
// motion law then (given), the scene's estimate (estimated, also through noise) or none; a person flag reaches both
// scenes; waypoint pauses; the separation measures of EpisodeMonitor on hand-made commands.
#include <ompl_replan/Exception.h>
#include <ompl_replan/tools/EpisodeMonitor.h>
#include <ompl_replan/tools/SimulatedWorld.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace ompl_replan;
using tools::DynamicObstacleSpec;
using tools::SimulatedWorld;
using tools::VelocitySource;

namespace
{
robot::RobotModelPtr pointRobot()
{
    return robot::RobotModel::makePointRobot(3, 0.05, {0.0}, {4.0}, 1.0, 2.0);
}

collision::Obstacle perceived(const SimulatedWorld &world, const std::string &id)
{
    const auto o = world.getPerceivedScene()->getObstacle(id);
    EXPECT_TRUE(o.has_value()) << id;
    return o.value_or(collision::Obstacle{});
}

collision::Obstacle truth(const SimulatedWorld &world, const std::string &id)
{
    const auto o = world.getTrueScene()->getObstacle(id);
    EXPECT_TRUE(o.has_value()) << id;
    return o.value_or(collision::Obstacle{});
}

/** A sphere from (1, 1, 1) to (3, 1, 1) at 0.5 m/s, back and forth. */
DynamicObstacleSpec line()
{
    return DynamicObstacleSpec::linear(robot::Shape::sphere(0.1), {1, 1, 1}, {3, 1, 1}, 0.5, 0.0, true, "line");
}
}  // namespace

TEST(PerceivedMotion, GivenVelocitiesAreTheLawsAtTheStampOfThePose)
{
    tools::SimulatedWorldOptions options;
    options.perceptionDelay = 0.05;
    options.velocities = VelocitySource::GIVEN;
    SimulatedWorld world(pointRobot(), {}, {line()}, options);
    // From the start: the pose of time 0 with its velocity.
    EXPECT_TRUE(perceived(world, "line").linearVelocity.isApprox(Eigen::Vector3d(0.5, 0, 0), 1e-12));
    EXPECT_EQ(perceived(world, "line").stamp, 0.0);
    for (int i = 1; i <= 500; ++i)
    {
        const double t = 0.01 * i;
        world.update(t);
        const auto seen = perceived(world, "line");
        const auto real = truth(world, "line");
        const double shown = std::max(0.0, t - 0.05);
        EXPECT_NEAR(seen.stamp, shown, 1e-12) << "t = " << t;
        EXPECT_NEAR(real.stamp, t, 1e-12);
        // Out for 4 s, back for 4 s: +0.5 along x, then -0.5 (the turn at 4 s).
        const double vx = shown < 4.0 - 1e-9 ? 0.5 : -0.5;
        EXPECT_NEAR((seen.linearVelocity - Eigen::Vector3d(vx, 0, 0)).norm(), 0.0, 1e-12) << "t = " << t;
        EXPECT_NEAR((real.linearVelocity - Eigen::Vector3d(t < 4.0 - 1e-9 ? 0.5 : -0.5, 0, 0)).norm(), 0.0, 1e-12);
        EXPECT_EQ(seen.angularVelocity.norm(), 0.0);
        // The pose shown is that of its stamp.
        const double x = shown <= 4.0 ? 1.0 + 0.5 * shown : 3.0 - 0.5 * (shown - 4.0);
        EXPECT_NEAR(seen.pose.translation().x(), x, 1e-9) << "t = " << t;
    }
}

TEST(PerceivedMotion, GivenVelocityIsZeroBeforeTheStartAndAfterTheEnd)
{
    auto spec = DynamicObstacleSpec::linear(robot::Shape::sphere(0.1), {1, 1, 1}, {2, 1, 1}, 0.5, 1.0, false, "l");
    SimulatedWorld world(pointRobot(), {}, {spec});
    world.update(0.5);
    EXPECT_FALSE(perceived(world, "l").isMoving());
    world.update(1.0);
    EXPECT_TRUE(perceived(world, "l").linearVelocity.isApprox(Eigen::Vector3d(0.5, 0, 0)));
    world.update(2.9);
    EXPECT_TRUE(perceived(world, "l").isMoving());
    world.update(3.1);  // at (2, 1, 1) since t = 3
    EXPECT_FALSE(perceived(world, "l").isMoving());
    EXPECT_FALSE(truth(world, "l").isMoving());
}

TEST(PerceivedMotion, EstimatedVelocityConvergesToTheTrueOne)
{
    tools::SimulatedWorldOptions options;
    options.perceptionDelay = 0.02;
    options.velocities = VelocitySource::ESTIMATED;
    SimulatedWorld world(pointRobot(), {}, {line()}, options);
    // Nothing known at first sight.
    EXPECT_FALSE(perceived(world, "line").isMoving());
    for (int i = 1; i <= 30; ++i)
        world.update(0.01 * i);
    // Time constant 0.05 s: after 0.28 s of updates the estimate is the true velocity.
    EXPECT_NEAR((perceived(world, "line").linearVelocity - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 0.01);
    EXPECT_NEAR(perceived(world, "line").stamp, 0.30 - 0.02, 1e-12);
}

TEST(PerceivedMotion, EstimatedVelocityThroughNoiseAveragesToTheTrueOne)
{
    tools::SimulatedWorldOptions options;
    options.velocities = VelocitySource::ESTIMATED;
    options.positionNoise = 0.002;
    options.seed = 5;
    SimulatedWorld world(pointRobot(), {}, {line()}, options);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double squaredError = 0.0, squaredNoise = 0.0;
    int n = 0;
    for (int i = 1; i <= 350; ++i)
    {
        const double t = 0.01 * i;
        world.update(t);
        const auto seen = perceived(world, "line");
        squaredNoise += (seen.pose.translation() - truth(world, "line").pose.translation()).squaredNorm() / 3.0;
        if (i <= 50)
            continue;  // converging
        sum += seen.linearVelocity;
        squaredError += (seen.linearVelocity - Eigen::Vector3d(0.5, 0, 0)).squaredNorm();
        ++n;
    }
    // The noise is there, with its standard deviation...
    EXPECT_NEAR(std::sqrt(squaredNoise / 350.0), 0.002, 0.0004);
    // ... and the filter keeps the velocity close: noise of n / dt sqrt(dt / (2 tau)) = 0.063 m/s per axis.
    EXPECT_NEAR((sum / n - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 0.02);
    EXPECT_LT(std::sqrt(squaredError / n), 0.2);
    EXPECT_GT(std::sqrt(squaredError / n), 0.01);  // it is noisy: the noise reached the estimator
}

TEST(PerceivedMotion, EstimateOfAnObstacleThatStopsComesDownToZero)
{
    tools::SimulatedWorldOptions options;
    options.velocities = VelocitySource::ESTIMATED;
    auto spec = DynamicObstacleSpec::linear(robot::Shape::sphere(0.1), {1, 1, 1}, {1.5, 1, 1}, 0.5, 0.0, false, "l");
    SimulatedWorld world(pointRobot(), {}, {spec}, options);
    for (int i = 1; i <= 90; ++i)
        world.update(0.01 * i);
    EXPECT_TRUE(perceived(world, "l").isMoving());
    // At its end from t = 1: its pose no longer changes, but the world goes on telling the scene so.
    for (int i = 91; i <= 200; ++i)
        world.update(0.01 * i);
    EXPECT_FALSE(perceived(world, "l").isMoving());
}

TEST(PerceivedMotion, NoVelocitiesGivesUntimedStillObstacles)
{
    tools::SimulatedWorldOptions options;
    options.velocities = VelocitySource::NONE;
    SimulatedWorld world(pointRobot(), {}, {line()}, options);
    for (int i = 1; i <= 50; ++i)
    {
        world.update(0.01 * i);
        EXPECT_FALSE(perceived(world, "line").isMoving());
        EXPECT_EQ(perceived(world, "line").stamp, 0.0);
    }
    EXPECT_NEAR(perceived(world, "line").pose.translation().x(), 1.25, 1e-9);
    EXPECT_TRUE(truth(world, "line").isMoving());  // the truth still moves
}

TEST(PerceivedMotion, PersonFlagReachesBothScenesStaticObstaclesHaveNoVelocity)
{
    auto person = line();
    person.id = "person";
    person.human = true;
    auto group = DynamicObstacleSpec::randomWalk(
        robot::Shape::sphere(0.1), 2, {Eigen::Vector3d(1, 2, 1), Eigen::Vector3d(3, 3, 3)}, 0.5, 0.5, "crowd");
    group.human = true;
    // Standing (its walk starts at 100 s).
    auto standing = DynamicObstacleSpec::linear(robot::Shape::capsule(0.2, 1.0), {1, 3, 1}, {2, 3, 1}, 0.5, 100.0,
                                                false, "standing");
    standing.human = true;
    auto thing = line();
    thing.id = "thing";
    thing.from.y() = thing.to.y() = 3.5;
    tools::SimulatedWorldOptions options;
    options.perceptionDelay = 0.03;
    SimulatedWorld world(pointRobot(),
                         {{"table", robot::Shape::box(1, 1, 0.1), Eigen::Isometry3d(Eigen::Translation3d(2, 2, 0.2))}},
                         {person, group, standing, thing}, options);
    for (int i = 0; i <= 20; ++i)
    {
        if (i > 0)
            world.update(0.01 * i);
        for (const auto &id : {"person", "crowd_0", "crowd_1", "standing"})
        {
            EXPECT_TRUE(perceived(world, id).human) << id;
            EXPECT_TRUE(truth(world, id).human) << id;
        }
        EXPECT_FALSE(perceived(world, "thing").human);
        EXPECT_FALSE(truth(world, "thing").human);
        EXPECT_FALSE(perceived(world, "table").isMoving());
        EXPECT_FALSE(perceived(world, "table").human);
    }
    // A person's stamp stays fresh even while it would not move (the separation monitor ages old poses).
    EXPECT_NEAR(perceived(world, "standing").stamp, 0.2 - 0.03, 1e-12);
    EXPECT_NEAR(truth(world, "standing").stamp, 0.2, 1e-12);
    EXPECT_FALSE(perceived(world, "standing").isMoving());
}

TEST(PerceivedMotion, WaypointPausesHoldThePositionWithZeroVelocity)
{
    // 1 m at 1 m/s to (2, 1, 1), 2 s there, then on to (2, 2, 1).
    auto spec = DynamicObstacleSpec::waypoints(robot::Shape::sphere(0.1), {{1, 1, 1}, {2, 1, 1}, {2, 2, 1}}, 1.0, false,
                                               0.0, "w");
    spec.pauses = {0.0, 2.0, 0.0};
    SimulatedWorld world(pointRobot(), {}, {spec});
    world.update(0.5);
    EXPECT_NEAR(truth(world, "w").pose.translation().x(), 1.5, 1e-12);
    EXPECT_TRUE(truth(world, "w").linearVelocity.isApprox(Eigen::Vector3d(1, 0, 0)));
    for (const double t : {1.2, 2.0, 2.9})
    {
        world.update(t);
        EXPECT_TRUE(truth(world, "w").pose.translation().isApprox(Eigen::Vector3d(2, 1, 1), 1e-12)) << t;
        EXPECT_FALSE(truth(world, "w").isMoving()) << t;
    }
    world.update(3.5);
    EXPECT_TRUE(truth(world, "w").pose.translation().isApprox(Eigen::Vector3d(2, 1.5, 1), 1e-12));
    EXPECT_TRUE(truth(world, "w").linearVelocity.isApprox(Eigen::Vector3d(0, 1, 0)));
    world.update(5.0);
    EXPECT_FALSE(truth(world, "w").isMoving());

    spec.pauses = {1.0, 2.0};
    EXPECT_THROW(spec.validate("pauses"), Exception);
    spec.pauses = {1.0, -2.0, 0.0};
    EXPECT_THROW(spec.validate("pauses"), Exception);
}

TEST(PerceivedMotion, BadOptionsThrow)
{
    tools::SimulatedWorldOptions options;
    options.positionNoise = -0.1;
    EXPECT_THROW(SimulatedWorld(pointRobot(), {}, {line()}, options), Exception);
    EXPECT_EQ(tools::velocitySourceFromString("estimated"), VelocitySource::ESTIMATED);
    EXPECT_THROW(tools::velocitySourceFromString("sometimes"), Exception);
}

// ---- separation measures of the episode monitor ----
namespace
{
/** A scene with a person: a sphere of radius 0.2 at (x, 2, 2). */
std::shared_ptr<collision::Scene> personAt(double x)
{
    auto scene = std::make_shared<collision::Scene>();
    collision::Obstacle person;
    person.id = "person";
    person.shape = robot::Shape::sphere(0.2);
    person.pose = Eigen::Isometry3d(Eigen::Translation3d(x, 2, 2));
    person.human = true;
    scene->addObstacle(person);
    return scene;
}

/** Commands the point robot at (x0 + v t, 2, 2) with velocity (v, 0, 0) for \e duration at 500 Hz. */
void drive(tools::EpisodeMonitor &monitor, double x0, double v, double duration)
{
    const int n = static_cast<int>(std::lround(duration * 500.0));
    for (int i = 0; i <= n; ++i)
    {
        const double t = i / 500.0;
        monitor.record(t, Eigen::Vector3d(x0 + v * t, 2, 2), Eigen::Vector3d(v, 0, 0));
        if (i % 5 == 4)
            monitor.update();
    }
    monitor.finish();
}
}  // namespace

TEST(SeparationMetrics, MinimumSeparationIsTheDistanceToThePerson)
{
    // Robot radius 0.05 at x = 1, person radius 0.2 at x = 2: 0.75 m apart.
    tools::EpisodeMonitor still(pointRobot(), personAt(2.0));
    drive(still, 1.0, 0.0, 0.2);
    EXPECT_NEAR(still.getMinimumSeparation(), 0.75, 1e-6);
    EXPECT_EQ(still.getSsmViolationTime(), 0.0);  // closer than S_p, but stopped
    EXPECT_EQ(still.getMaxSpeedNearHuman(), 0.0);

    // No person: infinite separation, nothing else.
    auto scene = std::make_shared<collision::Scene>();
    scene->addObstacle("box", robot::Shape::box(0.2, 0.2, 0.2), Eigen::Isometry3d(Eigen::Translation3d(1.3, 2, 2)));
    tools::EpisodeMonitor none(pointRobot(), scene);
    drive(none, 1.0, 0.5, 0.2);
    EXPECT_EQ(none.getMinimumSeparation(), std::numeric_limits<double>::infinity());
    EXPECT_EQ(none.getSsmViolationTime(), 0.0);
    EXPECT_EQ(none.getMaxSpeedNearHuman(), 0.0);
}

TEST(SeparationMetrics, MovingCloserThanTheProtectiveDistanceIsAViolation)
{
    // At 0.5 m/s toward the person from 0.75 m: S_p >= v_h (T_r + T_s) = 1.6 (0.022 + 0.25) = 0.435 m plus
    // v_r T_r + S_s + C + Z_d + Z_r = 0.011 + 0.0625 + 0.1 + 0.05 + 0.01, i.e. 0.67 m: violated from about
    // 0.67 m on; the robot runs from 0.75 m to 0.60 m in 0.3 s.
    const auto settings = manager::ManagerSettings{};
    const double tr = settings.separationReactionTime();
    const double sp = 1.6 * (tr + 0.25) + 0.5 * tr + 0.5 * 0.5 * 0.25 + 0.1 + 0.05 + 0.01;
    tools::EpisodeMonitor moving(pointRobot(), personAt(2.0));
    drive(moving, 1.0, 0.5, 0.3);
    EXPECT_NEAR(moving.getMinimumSeparation(), 0.60, 1e-3);
    EXPECT_NEAR(moving.getSsmViolationTime(), 0.3 - (0.75 - sp) / 0.5, 0.005);
    EXPECT_GT(moving.getSsmViolationTime(), 0.1);
    EXPECT_EQ(moving.getMaxSpeedNearHuman(), 0.0);  // never within 0.5 m

    // Far away (3 m): no violation at the same speed.
    tools::EpisodeMonitor far(pointRobot(), personAt(4.0));
    drive(far, 0.5, 0.5, 0.2);
    EXPECT_EQ(far.getSsmViolationTime(), 0.0);
}

TEST(SeparationMetrics, SpeedNearAPersonIsTheFastestPointWithinTheDistance)
{
    // 0.3 m from the person, moving sideways at 0.8 m/s: near, and the point robot's speed is its own.
    auto scene = personAt(2.0);
    tools::EpisodeMonitorOptions options;
    options.nearHumanDistance = 0.5;
    tools::EpisodeMonitor monitor(pointRobot(), scene, options);
    for (int i = 0; i <= 50; ++i)
        monitor.record(i / 500.0, Eigen::Vector3d(1.45, 2 + 0.8 * i / 500.0, 2), Eigen::Vector3d(0, 0.8, 0));
    monitor.finish();
    EXPECT_NEAR(monitor.getMaxSpeedNearHuman(), 0.8, 1e-6);
    EXPECT_LT(monitor.getMinimumSeparation(), 0.31);
    EXPECT_GT(monitor.getSsmViolationTime(), 0.09);

    options.nearHumanDistance = 0.2;  // not that near
    tools::EpisodeMonitor strict(pointRobot(), scene, options);
    for (int i = 0; i <= 50; ++i)
        strict.record(i / 500.0, Eigen::Vector3d(1.45, 2 + 0.8 * i / 500.0, 2), Eigen::Vector3d(0, 0.8, 0));
    strict.finish();
    EXPECT_EQ(strict.getMaxSpeedNearHuman(), 0.0);
}
