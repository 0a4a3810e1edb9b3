// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// collision::inflatedSnapshot: each obstacle grown by the padding, halved until the kept-free configurations are
// free of it, left as it is when even the smallest padding touches them; the input itself when nothing changes.
#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/Inflation.h"
#include "ompl_replan/collision/SpaceInformation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::collision;
using robot::Shape;

namespace
{
Eigen::Isometry3d at(double x, double y, double z)
{
    return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

/** A point robot: a sphere of radius 0.1 centred at q (3 dof, bounds [-2, 2]). */
CollisionSpaceInformation pointRobot()
{
    return makeSpaceInformation(robot::RobotModel::makePointRobot(3, 0.1, {-2.0}, {2.0}), SceneSnapshot::empty());
}

Eigen::VectorXd point(double x, double y, double z)
{
    return Eigen::Vector3d(x, y, z);
}

const Obstacle &obstacle(const SceneSnapshotPtr &snapshot, const std::string &id)
{
    const Obstacle *o = snapshot->findObstacle(id);
    if (!o)
        throw Exception("no obstacle " + id);
    return *o;
}
}  // namespace

TEST(Inflation, FreeObstaclesGetTheWholePadding)
{
    auto cs = pointRobot();
    auto mesh = std::make_shared<robot::TriangleMesh>();
    mesh->vertices = {{-0.1, -0.1, -0.1}, {0.1, -0.1, -0.1}, {-0.1, 0.1, -0.1}, {0.1, 0.1, -0.1},
                      {-0.1, -0.1, 0.1},  {0.1, -0.1, 0.1},  {-0.1, 0.1, 0.1},  {0.1, 0.1, 0.1}};
    mesh->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                       {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    const auto stamp = SceneSnapshot::Clock::time_point(std::chrono::seconds(42));
    const auto snapshot = SceneSnapshot::create({{"ball", Shape::sphere(0.3), at(1.0, 1.0, 0.0)},
                                                 {"box", Shape::box(0.2, 0.4, 0.6), at(-1.0, 1.0, 0.0)},
                                                 {"can", Shape::cylinder(0.2, 0.5), at(1.0, -1.0, 0.0)},
                                                 {"mesh", Shape::fromMesh(mesh), at(-1.0, -1.0, 0.0)}},
                                                7, stamp);
    const std::vector<Eigen::VectorXd> keepFree{point(0.0, 0.0, 0.0), point(0.0, 0.0, 1.5)};
    const auto inflated = inflatedSnapshot(snapshot, 0.05, *cs.checker, keepFree);
    ASSERT_NE(inflated, snapshot);
    EXPECT_EQ(inflated->getRevision(), 7u);
    EXPECT_EQ(inflated->getTimestamp(), stamp);
    ASSERT_EQ(inflated->getNumObstacles(), 4u);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "ball").shape.radius, 0.35);
    EXPECT_TRUE(obstacle(inflated, "box").shape.size.isApprox(Eigen::Vector3d(0.3, 0.5, 0.7)));
    EXPECT_DOUBLE_EQ(obstacle(inflated, "can").shape.radius, 0.25);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "can").shape.length, 0.6);
    // Meshes are padded too, by the same rule as Shape::padded (here a box mesh grows to 0.3 on a side).
    const Eigen::AlignedBox3d meshBounds = obstacle(inflated, "mesh").shape.localBounds();
    EXPECT_TRUE(meshBounds.sizes().isApprox(Eigen::Vector3d::Constant(0.3))) << meshBounds.sizes().transpose();
    EXPECT_TRUE(obstacle(inflated, "ball").pose.isApprox(at(1.0, 1.0, 0.0)));
    // The input is untouched.
    EXPECT_DOUBLE_EQ(obstacle(snapshot, "ball").shape.radius, 0.3);
}

TEST(Inflation, PaddingIsHalvedNearAKeptFreeConfiguration)
{
    auto cs = pointRobot();
    // The robot's surface at x = 0.45 (centre 0.55, radius 0.1): 0.4 and 0.2 of padding reach it, 0.1 does not.
    // The other ball is far from everything and gets all 0.4.
    const auto snapshot = SceneSnapshot::create(
        {{"near", Shape::sphere(0.3), at(0.0, 0.0, 0.0)}, {"far", Shape::sphere(0.2), at(-1.5, -1.5, -1.5)}}, 3);
    const auto inflated = inflatedSnapshot(snapshot, 0.4, *cs.checker, {point(1.5, 1.5, 1.5), point(0.55, 0.0, 0.0)});
    ASSERT_NE(inflated, snapshot);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "near").shape.radius, 0.4);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "far").shape.radius, 0.6);
    EXPECT_EQ(inflated->getRevision(), 3u);
    EXPECT_TRUE(cs.checker->isValid(point(0.55, 0.0, 0.0), *inflated));
}

TEST(Inflation, ObstacleTouchingEvenTheSmallestPaddingStaysAsItIs)
{
    auto cs = pointRobot();
    // The robot's surface 0.005 from the ball: the smallest padding, 0.4 / 64 = 0.00625, reaches it.
    const auto snapshot = SceneSnapshot::create({{"ball", Shape::sphere(0.3), at(0.0, 0.0, 0.0)}});
    const Eigen::VectorXd q = point(0.405, 0.0, 0.0);
    ASSERT_TRUE(cs.checker->isValid(q, *snapshot));
    EXPECT_EQ(inflatedSnapshot(snapshot, 0.4, *cs.checker, {q}), snapshot) << "nothing changed: the input itself";
    // From 0.3 the seventh and last candidate, 0.3 / 64 = 0.0047, stays clear of it.
    const auto padded = inflatedSnapshot(snapshot, 0.3, *cs.checker, {q});
    ASSERT_NE(padded, snapshot);
    EXPECT_DOUBLE_EQ(obstacle(padded, "ball").shape.radius, 0.3 + 0.3 / 64);

    // With another obstacle that can be padded, the touching one is kept as it is in the new snapshot.
    const auto two = SceneSnapshot::create(
        {{"ball", Shape::sphere(0.3), at(0.0, 0.0, 0.0)}, {"box", Shape::box(0.2, 0.2, 0.2), at(-1.5, 0.0, 0.0)}});
    const auto inflated = inflatedSnapshot(two, 0.4, *cs.checker, {q});
    ASSERT_NE(inflated, two);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "ball").shape.radius, 0.3);
    EXPECT_TRUE(obstacle(inflated, "box").shape.size.isApprox(Eigen::Vector3d::Constant(1.0)));
}

TEST(Inflation, SameSnapshotWhenNothingToDo)
{
    auto cs = pointRobot();
    const auto snapshot = SceneSnapshot::create({{"ball", Shape::sphere(0.3), at(0.0, 0.0, 0.0)}});
    const std::vector<Eigen::VectorXd> keepFree{point(1.5, 0.0, 0.0)};
    EXPECT_EQ(inflatedSnapshot(snapshot, 0.0, *cs.checker, keepFree), snapshot);
    EXPECT_EQ(inflatedSnapshot(snapshot, -0.1, *cs.checker, keepFree), snapshot);
    const auto empty = SceneSnapshot::empty(5);
    EXPECT_EQ(inflatedSnapshot(empty, 0.1, *cs.checker, keepFree), empty);
    // A configuration inside the obstacle itself: no padding can free it.
    EXPECT_EQ(inflatedSnapshot(snapshot, 0.1, *cs.checker, {point(0.0, 0.0, 0.0)}), snapshot);
    EXPECT_THROW(inflatedSnapshot(snapshot, std::nan(""), *cs.checker, keepFree), Exception);
}

TEST(Inflation, PeopleGetTheirPaddingOnTop)
{
    auto cs = pointRobot();
    Obstacle person{"person", Shape::sphere(0.2), at(1.0, 1.0, 0.0)};
    person.human = true;
    Obstacle near{"near person", Shape::sphere(0.2), at(0.0, 0.0, 0.0)};
    near.human = true;
    const auto snapshot =
        SceneSnapshot::create({person, near, {"ball", Shape::sphere(0.2), at(-1.0, 1.0, 0.0)}}, 5);
    // The robot stands 0.14 from the near person's surface: 0.05 + 0.25 reaches it, and so does half of it (0.15);
    // a quarter (0.075) does not.
    const auto inflated = inflatedSnapshot(snapshot, 0.05, *cs.checker, {point(0.44, 0.0, 0.0)}, 0.25);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "person").shape.radius, 0.5);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "near person").shape.radius, 0.275);
    EXPECT_DOUBLE_EQ(obstacle(inflated, "ball").shape.radius, 0.25) << "not a person: the padding alone";
    EXPECT_TRUE(obstacle(inflated, "person").human);
    // Without the planning padding, the people's alone.
    const auto peopleOnly = inflatedSnapshot(snapshot, 0.0, *cs.checker, {}, 0.25);
    EXPECT_DOUBLE_EQ(obstacle(peopleOnly, "person").shape.radius, 0.45);
    EXPECT_DOUBLE_EQ(obstacle(peopleOnly, "ball").shape.radius, 0.2);
    EXPECT_THROW(inflatedSnapshot(snapshot, 0.05, *cs.checker, {}, -0.1), Exception);
    EXPECT_THROW(inflatedSnapshot(snapshot, 0.05, *cs.checker, {}, std::nan("")), Exception);
}
