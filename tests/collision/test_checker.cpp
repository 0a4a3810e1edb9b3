// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// FCLStateValidityChecker: known answers on primitive obstacles (point robot, planar arm), self-collision,
// disabled and reference-contact pairs, clearance against analytic distances, the broadphase path against brute
// force, explicit and switched snapshots, bad input.
#include "TestUtils.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/robot/StateSpace.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/RandomNumbers.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::collision;
using robot::Shape;
using testing::HasSubstr;
namespace ob = ompl::base;

namespace
{
Eigen::Isometry3d at(double x, double y, double z, double yaw = 0.0)
{
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, z);
    pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return pose;
}

robot::RobotModelPtr pointRobot(double radius = 0.1)
{
    return robot::RobotModel::makePointRobot(3, radius, {-2.0}, {2.0});
}

Eigen::VectorXd vec(std::initializer_list<double> values)
{
    Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
    Eigen::Index i = 0;
    for (double x : values)
        v[i++] = x;
    return v;
}

/** A three-link arm in URDF (boxes along x, revolute about z), for the disabled-pair and reference-pair tests. */
const char *THREE_LINK_URDF = R"(<?xml version="1.0"?>
<robot name="three_link">
  <link name="base"/>
  <link name="link1"><collision><origin xyz="0.15 0 0"/>
    <geometry><box size="0.3 0.04 0.04"/></geometry></collision></link>
  <link name="link2"><collision><origin xyz="0.15 0 0"/>
    <geometry><box size="0.3 0.04 0.04"/></geometry></collision></link>
  <link name="link3"><collision><origin xyz="0.15 0 0"/>
    <geometry><box size="0.3 0.04 0.04"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1" effort="1"/></joint>
  <joint name="jtip" type="fixed"><parent link="link3"/><child link="tip"/><origin xyz="0.3 0 0"/></joint>
</robot>)";

robot::RobotModelPtr threeLinkArm(const robot::RobotModelOptions &options = {})
{
    return robot::RobotModel::fromUrdfString(THREE_LINK_URDF, options);
}

/** Folds link3 back across link1 (see the planar-arm test for the geometry). */
const Eigen::VectorXd FOLDED3 = vec({0.0, 2.8, 2.8});

/** Distance from point p to the axis-aligned box (centre c, half extents h). */
double pointBoxDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &c, const Eigen::Vector3d &h)
{
    return ((p - c).cwiseAbs() - h).cwiseMax(0.0).norm();
}
}  // namespace

TEST(Checker, PointRobotAgainstBox)
{
    auto snapshot = SceneSnapshot::create({{"box", Shape::box(1.0, 1.0, 1.0), at(0, 0, 0)}});
    auto cs = makeSpaceInformation(pointRobot(0.1), snapshot);
    const auto &checker = *cs.checker;
    EXPECT_FALSE(checker.isValid(vec({0.0, 0.0, 0.0})));
    EXPECT_FALSE(checker.isValid(vec({0.55, 0.0, 0.0}))) << "0.05 into the face";
    EXPECT_TRUE(checker.isValid(vec({0.65, 0.0, 0.0}))) << "0.05 away from the face";
    // Near the vertical edge: the world boxes overlap but the sphere misses the edge (0.0414 away) or not.
    EXPECT_TRUE(checker.isValid(vec({0.6, 0.6, 0.0})));
    EXPECT_FALSE(checker.isValid(vec({0.56, 0.56, 0.0})));
    EXPECT_NEAR(checker.clearance(vec({0.65, 0.0, 0.0})), 0.05, 1e-6);
    EXPECT_NEAR(checker.clearance(vec({0.6, 0.6, 0.0})), std::sqrt(0.02) - 0.1, 1e-6);
    EXPECT_NEAR(checker.clearance(vec({0.0, -1.5, 0.0})), 0.9, 1e-6);
    EXPECT_DOUBLE_EQ(checker.clearance(vec({0.0, 0.0, 0.0})), 0.0) << "overlap";
}

TEST(Checker, PointRobotAgainstRotatedBox)
{
    // A unit cube turned 45 degrees about z: its edge points along x (0.7071 from the centre).
    auto snapshot = SceneSnapshot::create({{"box", Shape::box(1.0, 1.0, 1.0), at(0, 0, 0, M_PI / 4)}});
    auto cs = makeSpaceInformation(pointRobot(0.1), snapshot);
    EXPECT_FALSE(cs.checker->isValid(vec({0.75, 0.0, 0.0})));
    EXPECT_TRUE(cs.checker->isValid(vec({0.85, 0.0, 0.0})));
    EXPECT_TRUE(cs.checker->isValid(vec({0.55, 0.55, 0.0}))) << "in front of a face now, 0.278 away";
    EXPECT_NEAR(cs.checker->clearance(vec({0.85, 0.0, 0.0})), 0.85 - std::sqrt(0.5) - 0.1, 1e-6);
    EXPECT_NEAR(cs.checker->clearance(vec({0.55, 0.55, 0.0})), 0.55 * std::sqrt(2.0) - 0.5 - 0.1, 1e-6);
}

TEST(Checker, PointRobotAgainstEveryShape)
{
    auto tetra = std::make_shared<robot::TriangleMesh>();
    tetra->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    tetra->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    auto snapshot = SceneSnapshot::create({
        {"ball", Shape::sphere(0.3), at(1.0, 1.0, 1.0)},
        {"can", Shape::cylinder(0.2, 1.0), at(-1.0, 1.0, 0.0)},
        {"pill", Shape::capsule(0.2, 1.0), at(1.0, -1.0, 0.0)},
        {"tetra", Shape::fromMesh(tetra), at(-1.0, -1.0, 0.0)},
    });
    auto cs = makeSpaceInformation(pointRobot(0.1), snapshot);
    const auto &c = *cs.checker;
    // Sphere: centre distance minus both radii.
    EXPECT_NEAR(c.clearance(vec({1.0, 1.0, 1.6})), 0.2, 1e-6);
    EXPECT_FALSE(c.isValid(vec({1.0, 1.0, 1.35})));
    // Cylinder (along z, half length 0.5): side and cap.
    EXPECT_NEAR(c.clearance(vec({-1.0, 1.5, 0.2})), 0.2, 1e-6);
    EXPECT_NEAR(c.clearance(vec({-1.0, 1.0, 0.75})), 0.15, 1e-6);
    EXPECT_FALSE(c.isValid(vec({-1.0, 1.25, 0.0})));
    // Capsule: side, and the spherical end 0.5 above the centre.
    EXPECT_NEAR(c.clearance(vec({1.5, -1.0, 0.3})), 0.2, 1e-6);
    EXPECT_NEAR(c.clearance(vec({1.0, -1.0, 0.95})), 0.15, 1e-6);
    EXPECT_FALSE(c.isValid(vec({1.0, -1.0, 0.75})));
    // Mesh: 0.15 in front of the face x = 0 of the tetrahedron.
    EXPECT_NEAR(c.clearance(vec({-1.25, -0.8, 0.2})), 0.15, 1e-6);
    EXPECT_FALSE(c.isValid(vec({-0.95, -0.8, 0.2}))) << "through the face";
    EXPECT_TRUE(c.isValid(vec({-1.25, -0.8, 0.2})));
}

TEST(Checker, BoundsAndNonFiniteStates)
{
    auto cs = makeSpaceInformation(pointRobot(0.1), SceneSnapshot::empty());
    EXPECT_TRUE(cs.checker->isValid(vec({1.9, -1.9, 0.0})));
    EXPECT_FALSE(cs.checker->isValid(vec({2.1, 0.0, 0.0})));
    EXPECT_FALSE(cs.checker->isValid(vec({std::nan(""), 0.0, 0.0})));
    EXPECT_EQ(cs.checker->clearance(vec({0.0, 0.0, 0.0})), std::numeric_limits<double>::infinity());

    // Through OMPL states too.
    ob::ScopedState<> s(cs.si->getStateSpace());
    s[0] = 0.0;
    s[1] = std::nan("");
    s[2] = 0.0;
    EXPECT_FALSE(cs.si->isValid(s.get()));
    s[1] = 0.5;
    EXPECT_TRUE(cs.si->isValid(s.get()));
    double dist = -1.0;
    EXPECT_TRUE(cs.checker->isValid(s.get(), dist));
    EXPECT_EQ(dist, std::numeric_limits<double>::infinity());
}

TEST(Checker, PlanarArmAgainstBox)
{
    auto arm = robot::RobotModel::makePlanarArm(3, 0.3, 0.03);
    auto snapshot = SceneSnapshot::create({{"box", Shape::box(0.06, 0.06, 0.06), at(0.1, 0.1, 0.0)}});
    auto cs = makeSpaceInformation(arm, snapshot);
    EXPECT_TRUE(cs.checker->isValid(vec({0.0, 0.0, 0.0})));
    EXPECT_FALSE(cs.checker->isValid(vec({M_PI / 4, 0.0, 0.0}))) << "link1 along the diagonal goes through the box";
    EXPECT_TRUE(cs.checker->isValid(vec({-M_PI / 4, 0.0, 0.0})));
    // Straight arm: link1's capsule top (y = 0.03) is 0.04 below the box (y = 0.07).
    EXPECT_NEAR(cs.checker->clearance(vec({0.0, 0.0, 0.0})), 0.04, 1e-6);
    const CollisionReport report = cs.checker->check(vec({M_PI / 4, 0.0, 0.0}), *snapshot);
    ASSERT_EQ(report.contacts.size(), 1u);
    EXPECT_EQ(report.contacts[0].obstacle, "box");
    EXPECT_EQ(arm->getLinks()[report.contacts[0].link].name, "link1");
}

TEST(Checker, PlanarArmSelfCollision)
{
    auto arm = robot::RobotModel::makePlanarArm(4, 0.3, 0.03);
    auto cs = makeSpaceInformation(arm, SceneSnapshot::empty());
    const auto &checker = *cs.checker;
    EXPECT_TRUE(checker.isValid(arm->getReferenceConfiguration())) << "the reference configuration is valid";
    EXPECT_TRUE(checker.getReferenceContactPairs().empty());
    // Non-adjacent pairs of 4 links: (1,3), (1,4), (2,4).
    EXPECT_EQ(checker.getSelfCollisionPairs().size(), 3u);

    // link2 turns back by 2.8 rad, link3 by another 2.8 rad: link3 crosses link1 near x = 0.14.
    const Eigen::VectorXd folded = vec({0.0, 2.8, 2.8, 0.0});
    EXPECT_FALSE(checker.isValid(folded));
    const CollisionReport report = checker.check(folded, *checker.getSnapshot());
    ASSERT_FALSE(report.contacts.empty());
    EXPECT_EQ(arm->getLinks()[report.contacts[0].link].name, "link1");
    EXPECT_EQ(arm->getLinks()[report.contacts[0].otherLink].name, "link3");
    EXPECT_TRUE(report.contacts[0].obstacle.empty());
    // Adjacent links overlap at every joint, but are never checked.
    EXPECT_TRUE(checker.isValid(vec({0.0, 2.8, 0.0, 0.0})));

    SpaceInformationOptions noSelf;
    noSelf.checker.selfCollision = false;
    auto cs2 = makeSpaceInformation(arm, SceneSnapshot::empty(), noSelf);
    EXPECT_TRUE(cs2.checker->isValid(folded));
    EXPECT_TRUE(cs2.checker->getSelfCollisionPairs().empty());
}

TEST(Checker, DisabledPairsAreRespected)
{
    auto cs = makeSpaceInformation(threeLinkArm(), SceneSnapshot::empty());
    EXPECT_FALSE(cs.checker->isValid(FOLDED3));
    ASSERT_EQ(cs.checker->getSelfCollisionPairs().size(), 1u);

    robot::RobotModelOptions options;
    options.disabledCollisions = {{"link3", "link1"}};
    auto disabled = makeSpaceInformation(threeLinkArm(options), SceneSnapshot::empty());
    EXPECT_TRUE(disabled.checker->isValid(FOLDED3));
    EXPECT_TRUE(disabled.checker->getSelfCollisionPairs().empty());
}

TEST(Checker, ReferenceContactsAreAllowed)
{
    robot::RobotModelOptions options;
    options.referenceConfiguration = {0.0, 2.8, 2.8};
    auto model = threeLinkArm(options);
    auto cs = makeSpaceInformation(model, SceneSnapshot::empty());
    ASSERT_EQ(cs.checker->getReferenceContactPairs().size(), 1u);
    const auto [a, b] = cs.checker->getReferenceContactPairs()[0];
    EXPECT_EQ(model->getLinks()[a].name, "link1");
    EXPECT_EQ(model->getLinks()[b].name, "link3");
    EXPECT_TRUE(cs.checker->getSelfCollisionPairs().empty());
    EXPECT_TRUE(cs.checker->isValid(FOLDED3));
}

TEST(Checker, ClearanceModes)
{
    auto arm = robot::RobotModel::makePlanarArm(3, 0.3, 0.03);
    auto snapshot = SceneSnapshot::create({{"ball", Shape::sphere(0.05), at(0.45, 0.3, 0.0)}});
    SpaceInformationOptions exact, approximate;
    approximate.checker.clearance = ob::StateValidityCheckerSpecs::APPROXIMATE;
    auto e = makeSpaceInformation(arm, snapshot, exact);
    auto a = makeSpaceInformation(arm, snapshot, approximate);
    EXPECT_EQ(e.checker->getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::EXACT);
    EXPECT_EQ(a.checker->getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::APPROXIMATE);
    // Straight arm: the ball is 0.3 above the segment of link2 (y = 0), minus both radii.
    const Eigen::VectorXd q = vec({0.0, 0.0, 0.0});
    EXPECT_NEAR(e.checker->clearance(q), 0.3 - 0.05 - 0.03, 1e-6);
    EXPECT_NEAR(a.checker->clearance(q), 0.3 - 0.05 - 0.03, 0.1 * 0.22 + 1e-6);
    double dist = 0.0;
    ob::ScopedState<> s(e.si->getStateSpace());
    s = std::vector<double>{0.0, 0.0, 0.0};
    EXPECT_TRUE(e.checker->isValid(s.get(), dist));
    EXPECT_NEAR(dist, 0.22, 1e-6);
    s = std::vector<double>{1.0, -0.3, 0.0};  // link1 at 57 degrees passes (0.16, 0.25); link2 reaches the ball
    const bool valid = e.checker->isValid(s.get(), dist);
    EXPECT_EQ(valid, e.checker->isValid(s.get()));
    if (!valid)
    {
        EXPECT_EQ(dist, 0.0);
    }
}

TEST(Checker, BroadphaseMatchesBruteForce)
{
    // Many obstacles (so the checker prunes through the snapshot's AABB tree), checked against the analytic
    // sphere-sphere and sphere-box distances.
    ompl::RNG rng(7);
    std::vector<Obstacle> obstacles;
    std::vector<Eigen::Vector3d> centres, halves;
    std::vector<double> radii;
    for (int i = 0; i < 150; ++i)
    {
        const Eigen::Vector3d c(rng.uniformReal(-1.8, 1.8), rng.uniformReal(-1.8, 1.8), rng.uniformReal(-1.8, 1.8));
        if (i % 2 == 0)
        {
            const double r = rng.uniformReal(0.02, 0.15);
            obstacles.push_back({"s" + std::to_string(i), Shape::sphere(r), at(c.x(), c.y(), c.z())});
            centres.push_back(c);
            radii.push_back(r);
            halves.push_back(Eigen::Vector3d::Zero());
        }
        else
        {
            const Eigen::Vector3d h(rng.uniformReal(0.02, 0.15), rng.uniformReal(0.02, 0.15),
                                    rng.uniformReal(0.02, 0.15));
            obstacles.push_back({"b" + std::to_string(i), Shape::box(2 * h.x(), 2 * h.y(), 2 * h.z()),
                                 at(c.x(), c.y(), c.z())});
            centres.push_back(c);
            radii.push_back(0.0);
            halves.push_back(h);
        }
    }
    auto snapshot = SceneSnapshot::create(obstacles);
    const double robotRadius = 0.05;
    auto cs = makeSpaceInformation(pointRobot(robotRadius), snapshot);
    int collisions = 0;
    for (int k = 0; k < 400; ++k)
    {
        const Eigen::Vector3d p(rng.uniformReal(-1.9, 1.9), rng.uniformReal(-1.9, 1.9), rng.uniformReal(-1.9, 1.9));
        double truth = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < centres.size(); ++i)
        {
            const double d = radii[i] > 0.0 ? (p - centres[i]).norm() - radii[i] :
                                              pointBoxDistance(p, centres[i], halves[i]);
            truth = std::min(truth, d - robotRadius);
        }
        if (std::abs(truth) < 1e-6)
            continue;  // too close to call
        const bool valid = cs.checker->isValid(Eigen::VectorXd(p));
        EXPECT_EQ(valid, truth > 0.0) << "at " << p.transpose() << ", true distance " << truth;
        collisions += valid ? 0 : 1;
        if (truth > 0.0)
        {
            EXPECT_NEAR(cs.checker->clearance(Eigen::VectorXd(p)), truth, 1e-6) << "at " << p.transpose();
        }
    }
    EXPECT_GT(collisions, 5) << "the scene should be dense enough to test both answers";
}

TEST(Checker, MovedMeshObstacle)
{
    // A moved mesh obstacle gets a copy of its BVH; old and new snapshots each see their own pose.
    auto tetra = std::make_shared<robot::TriangleMesh>();
    tetra->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    tetra->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    Scene scene;
    scene.addObstacle("tetra", Shape::fromMesh(tetra), at(0, 0, 0));
    auto before = scene.snapshot();
    scene.moveObstacle("tetra", at(1.0, 0, 0, M_PI / 2));
    auto after = scene.snapshot();
    auto cs = makeSpaceInformation(pointRobot(0.1), before);
    const Eigen::VectorXd nearOld = vec({-0.05, 0.2, 0.2});  // 0.05 into the robot's radius from the old x = 0 face
    EXPECT_FALSE(cs.checker->isValid(nearOld, *before));
    EXPECT_TRUE(cs.checker->isValid(nearOld, *after));
    // Turned a quarter about z and put at x = 1, the old face x = 0 becomes the triangle y = 0, 0 <= z <= x <= 1.
    EXPECT_FALSE(cs.checker->isValid(vec({0.8, 0.05, 0.5}), *after));
    EXPECT_TRUE(cs.checker->isValid(vec({0.8, 0.05, 0.5}), *before));
    EXPECT_NEAR(cs.checker->clearance(vec({0.8, -0.25, 0.2}), *after), 0.15, 1e-6);
}

TEST(Checker, CapsuleClosedFormAgreesWithFclDistance)
{
    // Capsule links against capsule obstacles go through the checker's closed-form test; FCL's capsule-capsule
    // distance (its own closed form) must agree on every state that is not a near-touch.
    auto arm = robot::RobotModel::makePlanarArm(4, 0.25, 0.03);
    ompl::RNG rng(17);
    std::vector<Obstacle> obstacles;
    for (int i = 0; i < 30; ++i)
    {
        Eigen::Isometry3d pose = at(rng.uniformReal(-0.9, 0.9), rng.uniformReal(-0.9, 0.9), rng.uniformReal(-0.1, 0.1));
        pose.linear() = Eigen::Quaterniond(rng.gaussian01(), rng.gaussian01(), rng.gaussian01(), rng.gaussian01())
                            .normalized()
                            .toRotationMatrix();
        const Shape capsule = Shape::capsule(rng.uniformReal(0.01, 0.05), rng.uniformReal(0.0, 0.3));
        obstacles.push_back({"c" + std::to_string(i), capsule, pose});
    }
    SpaceInformationOptions options;
    options.checker.selfCollision = false;
    auto cs = makeSpaceInformation(arm, SceneSnapshot::create(obstacles), options);
    int invalid = 0, compared = 0;
    for (int k = 0; k < 600; ++k)
    {
        const Eigen::VectorXd q = vec({rng.uniformReal(-2.8, 2.8), rng.uniformReal(-2.8, 2.8),
                                       rng.uniformReal(-2.8, 2.8), rng.uniformReal(-2.8, 2.8)});
        const double d = cs.checker->clearance(q);
        const bool valid = cs.checker->isValid(q);
        if (d > 0.0 && d < 1e-6)
            continue;
        ++compared;
        invalid += valid ? 0 : 1;
        EXPECT_EQ(valid, d > 0.0) << q.transpose() << ": clearance " << d;
    }
    EXPECT_GT(invalid, 20);
    EXPECT_GT(compared - invalid, 20);
}

TEST(Checker, ExplicitAndSwitchedSnapshots)
{
    auto free = SceneSnapshot::create({{"far", Shape::sphere(0.1), at(1.5, 1.5, 1.5)}}, 1);
    auto blocked = SceneSnapshot::create({{"here", Shape::sphere(0.1), at(0.0, 0.0, 0.0)}}, 2);
    auto cs = makeSpaceInformation(pointRobot(0.1), free);
    const Eigen::VectorXd q = vec({0.05, 0.0, 0.0});
    EXPECT_TRUE(cs.checker->isValid(q));
    EXPECT_FALSE(cs.checker->isValid(q, *blocked));
    EXPECT_TRUE(cs.checker->isValid(q, *free));
    EXPECT_EQ(cs.checker->getSnapshot().get(), free.get());

    cs.checker->setSnapshot(blocked);
    EXPECT_EQ(cs.checker->getSnapshot()->getRevision(), 2u);
    EXPECT_FALSE(cs.checker->isValid(q));
    ob::ScopedState<> s(cs.si->getStateSpace());
    s = std::vector<double>{0.05, 0.0, 0.0};
    EXPECT_FALSE(cs.si->isValid(s.get()));
    EXPECT_TRUE(cs.checker->isValid(s.get(), *free));

    cs.checker->setSnapshot(nullptr);
    EXPECT_NE(cs.checker->getSnapshot(), nullptr);
    EXPECT_EQ(cs.checker->getSnapshot()->getNumObstacles(), 0u);
    EXPECT_TRUE(cs.checker->isValid(q));

    // From a Scene, and back from the SpaceInformation.
    Scene scene;
    scene.addObstacle("here", Shape::sphere(0.1), at(0, 0, 0));
    auto fromScene = makeSpaceInformation(pointRobot(0.1), scene);
    EXPECT_FALSE(fromScene.checker->isValid(q));
    EXPECT_EQ(getFCLStateValidityChecker(*fromScene.si).get(), fromScene.checker.get());
    EXPECT_EQ(fromScene.si->getMotionValidator().get(), fromScene.motionValidator.get());
    scene.moveObstacle("here", at(1, 1, 1));
    EXPECT_FALSE(fromScene.checker->isValid(q)) << "the checker keeps its snapshot until told";
    fromScene.checker->setSnapshot(scene.snapshot());
    EXPECT_TRUE(fromScene.checker->isValid(q));
}

TEST(Checker, WrongDimensionIsAnError)
{
    auto model = pointRobot();
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    space->setBounds(-1, 1);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    try
    {
        FCLStateValidityChecker checker(si, model, nullptr);
        ADD_FAILURE() << "no exception";
    }
    catch (const Exception &e)
    {
        EXPECT_THAT(e.what(), HasSubstr("dimension 2"));
        EXPECT_THAT(e.what(), HasSubstr(model->getName()));
    }
    EXPECT_THROW(FCLStateValidityChecker(si, nullptr, nullptr), Exception);

    auto cs = makeSpaceInformation(model, SceneSnapshot::empty());
    try
    {
        cs.checker->isValid(vec({0.0, 0.0}));
        ADD_FAILURE() << "no exception";
    }
    catch (const Exception &e)
    {
        EXPECT_THAT(e.what(), HasSubstr("size 2"));
        EXPECT_THAT(e.what(), HasSubstr("3 planning joints"));
    }
    EXPECT_THROW(cs.checker->clearance(vec({0.0, 0.0, 0.0, 0.0})), Exception);
    EXPECT_THROW(cs.checker->check(vec({0.0}), *cs.checker->getSnapshot()), Exception);
    EXPECT_THROW(getFCLStateValidityChecker(ob::SpaceInformation(space)), Exception);
}

TEST(Checker, PandaMeshes)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    auto panda = test::loadPanda();
    auto cs = makeSpaceInformation(panda, SceneSnapshot::empty());
    const Eigen::VectorXd ready = vec({0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785});
    EXPECT_TRUE(cs.checker->isValid(ready));
    EXPECT_TRUE(cs.checker->isValid(panda->getReferenceConfiguration()));
    EXPECT_FALSE(cs.checker->getSelfCollisionPairs().empty());
    for (const auto &[a, b] : cs.checker->getSelfCollisionPairs())
        EXPECT_FALSE(panda->isCollisionDisabled(a, b));

    // A ball at the flange collides; moved 0.5 m further up it is clear, and the clearance agrees.
    const Eigen::Vector3d flange = panda->computeLinkTransform(ready, panda->getTipLink()).translation();
    auto hit = SceneSnapshot::create({{"ball", Shape::sphere(0.05), at(flange.x(), flange.y(), flange.z())}});
    EXPECT_FALSE(cs.checker->isValid(ready, *hit));
    const CollisionReport report = cs.checker->check(ready, *hit);
    ASSERT_FALSE(report.contacts.empty());
    EXPECT_EQ(report.contacts[0].obstacle, "ball");
    auto clear = SceneSnapshot::create({{"ball", Shape::sphere(0.05), at(flange.x(), flange.y(), flange.z() + 0.5)}});
    EXPECT_TRUE(cs.checker->isValid(ready, *clear));
    const double d = cs.checker->clearance(ready.data(), *clear);
    EXPECT_GT(d, 0.2);
    EXPECT_LT(d, 0.5);

    // Against a mesh obstacle (mesh-mesh distance), APPROXIMATE stays within its relative error of EXACT.
    auto plate = std::make_shared<robot::TriangleMesh>();
    plate->vertices = {{-0.3, -0.3, 0}, {0.3, -0.3, 0}, {0.3, 0.3, 0}, {-0.3, 0.3, 0}, {0, 0, 0.05}};
    plate->triangles = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
    auto meshScene =
        SceneSnapshot::create({{"plate", Shape::fromMesh(plate), at(flange.x(), flange.y(), flange.z() - 0.15)}});
    SpaceInformationOptions approximate;
    approximate.checker.clearance = ob::StateValidityCheckerSpecs::APPROXIMATE;
    auto ca = makeSpaceInformation(panda, meshScene, approximate);
    const double exact = cs.checker->clearance(ready, *meshScene);
    const double approx = ca.checker->clearance(ready);
    EXPECT_GT(exact, 0.01);
    EXPECT_GE(approx, exact - 1e-9);
    EXPECT_LE(approx, exact * (1.0 + approximate.checker.approximateRelativeError) + 1e-9);
}

// BudgetMode::WORK's unit: the planner's checks (those on the current snapshot) are counted one per state checked,
// refused once a budget is spent; the checks against an explicit snapshot (the manager's) are neither.
TEST(Checker, CountsThePlannersChecksAndRefusesThoseOverBudget)
{
    auto snapshot = SceneSnapshot::create({{"box", Shape::box(0.2, 0.2, 0.2), at(0, 0, 0)}});
    auto cs = makeSpaceInformation(pointRobot(0.1), snapshot);
    auto &checker = *cs.checker;
    const Eigen::VectorXd free = vec({1.0, 1.0, 1.0});
    ob::ScopedState<> state(cs.si);
    robot::fromEigen(*cs.si->getStateSpace(), free, state.get());

    checker.setCheckBudget(3);
    EXPECT_TRUE(checker.isValid(free, *snapshot)) << "an explicit snapshot: not counted";
    EXPECT_EQ(checker.getCheckCount(), 0u);
    EXPECT_TRUE(checker.isValid(state.get()));
    EXPECT_TRUE(cs.si->isValid(state.get()));
    EXPECT_GT(checker.clearance(state.get()), 0.0);
    EXPECT_EQ(checker.getCheckCount(), 3u);
    EXPECT_TRUE(checker.checkBudgetSpent());
    EXPECT_FALSE(checker.isValid(state.get())) << "refused: reported invalid without being checked";
    EXPECT_EQ(checker.clearance(state.get()), 0.0);
    EXPECT_EQ(checker.getRefusedCheckCount(), 2u);
    EXPECT_EQ(checker.getCheckCount(), 3u);
    EXPECT_TRUE(checker.isValid(free, *snapshot)) << "the manager's checks are never refused";

    // A motion counts the states of it that were checked: a free segment all of them.
    ob::ScopedState<> other(cs.si);
    robot::fromEigen(*cs.si->getStateSpace(), vec({1.0, -1.0, 1.0}), other.get());
    const unsigned int states = cs.si->getStateSpace()->validSegmentCount(state.get(), other.get());
    ASSERT_GT(states, 4u);
    checker.resetCheckCount();
    EXPECT_FALSE(checker.checkBudgetSpent()) << "no budget";
    EXPECT_TRUE(cs.si->checkMotion(state.get(), other.get()));
    EXPECT_EQ(checker.getCheckCount(), states);
    EXPECT_TRUE(cs.motionValidator->checkMotion(state.get(), other.get(), *snapshot)) << "explicit: not counted";
    EXPECT_EQ(checker.getCheckCount(), states);

    // A motion that starts within the budget runs to its end; the next one is refused.
    checker.setCheckBudget(2);
    EXPECT_TRUE(cs.si->checkMotion(state.get(), other.get()));
    EXPECT_EQ(checker.getCheckCount(), states) << "the budget plus at most one motion's states";
    std::pair<ob::State *, double> lastValid{nullptr, 1.0};
    EXPECT_FALSE(cs.si->checkMotion(state.get(), other.get()));
    EXPECT_FALSE(cs.si->checkMotion(state.get(), other.get(), lastValid));
    EXPECT_EQ(lastValid.second, 0.0);
    EXPECT_EQ(checker.getRefusedCheckCount(), 2u);

    // A blocked motion stops at its first collision and counts only what it checked.
    ob::ScopedState<> across(cs.si);
    robot::fromEigen(*cs.si->getStateSpace(), vec({-1.0, 0.0, 0.0}), across.get());
    ob::ScopedState<> before(cs.si);
    robot::fromEigen(*cs.si->getStateSpace(), vec({1.0, 0.0, 0.0}), before.get());
    checker.resetCheckCount();
    EXPECT_FALSE(cs.si->checkMotion(before.get(), across.get()));
    EXPECT_GT(checker.getCheckCount(), 0u);
    EXPECT_LT(checker.getCheckCount(), cs.si->getStateSpace()->validSegmentCount(before.get(), across.get()));
}

// BudgetMode::MEASURED's bound: past the deadline the planner's checks are refused, and a motion check running past
// it ends (invalid, counted as refused) instead of running to its end; the manager's checks are never refused.
TEST(Checker, RefusesChecksPastItsDeadlineAndEndsAMotionRunningPastIt)
{
    auto snapshot = SceneSnapshot::create({{"box", Shape::box(0.2, 0.2, 0.2), at(0, 0, 0)}});
    auto cs = makeSpaceInformation(pointRobot(0.1), snapshot);
    auto &checker = *cs.checker;
    ob::ScopedState<> a(cs.si);
    ob::ScopedState<> b(cs.si);
    robot::fromEigen(*cs.si->getStateSpace(), vec({1.0, 1.0, 1.0}), a.get());
    robot::fromEigen(*cs.si->getStateSpace(), vec({1.0, -1.0, 1.0}), b.get());

    checker.resetCheckCount();
    checker.setCheckDeadline(std::chrono::steady_clock::now() - std::chrono::seconds(1));
    EXPECT_TRUE(checker.checkBudgetSpent());
    EXPECT_FALSE(checker.isValid(a.get())) << "refused";
    EXPECT_FALSE(cs.si->checkMotion(a.get(), b.get())) << "refused";
    EXPECT_EQ(checker.getCheckCount(), 0u);
    EXPECT_EQ(checker.getRefusedCheckCount(), 2u);
    EXPECT_TRUE(cs.motionValidator->checkMotion(a.get(), b.get(), *snapshot)) << "explicit: never refused";
    checker.resetCheckCount();
    EXPECT_FALSE(checker.checkBudgetSpent()) << "no deadline after a reset";
    EXPECT_TRUE(cs.si->checkMotion(a.get(), b.get()));

    // A free motion of about two million states (a second or more of checks on any machine) with a deadline a
    // millisecond away ends long before its last state, whichever of the two ways it is asked.
    cs.si->getStateSpace()->setLongestValidSegmentFraction(1e-6 / cs.si->getStateSpace()->getMaximumExtent());
    cs.si->getStateSpace()->setup();
    const unsigned int states = cs.si->getStateSpace()->validSegmentCount(a.get(), b.get());
    ASSERT_GT(states, 1000000u);
    checker.resetCheckCount();
    checker.setCheckDeadline(std::chrono::steady_clock::now() + std::chrono::milliseconds(1));
    EXPECT_FALSE(cs.si->checkMotion(a.get(), b.get()));
    EXPECT_LT(checker.getCheckCount(), states);
    EXPECT_EQ(checker.getRefusedCheckCount(), 1u);
    checker.resetCheckCount();
    checker.setCheckDeadline(std::chrono::steady_clock::now() + std::chrono::milliseconds(1));
    ob::ScopedState<> last(cs.si);
    std::pair<ob::State *, double> lastValid{last.get(), 1.0};
    EXPECT_FALSE(cs.si->checkMotion(a.get(), b.get(), lastValid));
    EXPECT_LT(checker.getCheckCount(), states);
    EXPECT_LT(lastValid.second, 1.0);
    EXPECT_TRUE(checker.isValid(robot::toEigen(*cs.si->getStateSpace(), lastValid.first), *snapshot));
    checker.resetCheckCount();
}

TEST(Checker, LinkProximitiesAreTheClosestPointsOfEveryShapePair)
{
    // Every robot shape (box, sphere, cylinder, mesh in primitives.urdf, whose cylinder link has a second element;
    // the planar arm's capsules; the Panda's meshes when the models are there) against every obstacle shape, both
    // rotated, at random configurations. Each entry's distance is linkClearances()' for its link, and its points
    // are closest points: each on its own shape (a probe there is 0 from it), each at the distance from the other
    // shape, and as far apart as the distance. Every pair of kinds gives its points (no silent fallback).
    std::vector<robot::RobotModelPtr> robots{
        robot::RobotModel::fromUrdfFile(test::resourcesDir() + "/robot/primitives.urdf"),
        robot::RobotModel::makePlanarArm(3, 0.3, 0.04)};
    if (test::haveRealRobots())
        robots.push_back(test::loadPanda());
    auto tetra = std::make_shared<robot::TriangleMesh>();
    tetra->vertices = {{0, 0, 0}, {0.3, 0, 0}, {0, 0.3, 0}, {0, 0, 0.3}};
    tetra->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    const std::vector<Shape> shapes{Shape::sphere(0.12), Shape::box(0.2, 0.1, 0.3), Shape::cylinder(0.08, 0.3),
                                    Shape::capsule(0.1, 0.25), Shape::fromMesh(tetra)};
    // FCL's GJK (libccd, for the pairs without a closed form: cylinders, boxes against capsules or triangles) stops
    // up to a few 1e-4 m from the distance (3.2e-4 m above it seen here, capsule against cylinder).
    const double probeRadius = 1e-6, tolerance = 1e-3, cap = 10.0;
    const auto probe =
        makeSpaceInformation(robot::RobotModel::makePointRobot(3, probeRadius, {-10.0}, {10.0}), SceneSnapshot::empty())
            .checker;
    ompl::RNG rng(20261221);
    for (const auto &model : robots)
    {
        const auto cs = makeSpaceInformation(model, SceneSnapshot::empty());
        const FCLStateValidityChecker &checker = *cs.checker;
        std::vector<int> withGeometry;
        for (std::size_t l = 0; l < model->getLinks().size(); ++l)
            if (!model->getLinks()[l].collision.empty())
                withGeometry.push_back(static_cast<int>(l));
        const Eigen::VectorXd lower = model->getLowerLimits(), upper = model->getUpperLimits();
        std::vector<Eigen::Isometry3d> poses(model->getLinks().size());
        std::vector<LinkProximity> near, probed;
        std::vector<double> clearances;
        for (const Shape &shape : shapes)
        {
            int measured = 0, withPoints = 0;
            for (int trial = 0; trial < 30; ++trial)
            {
                Eigen::VectorXd q(lower.size());
                for (Eigen::Index i = 0; i < q.size(); ++i)
                    q[i] = rng.uniformReal(lower[i], upper[i]);
                model->computeLinkTransforms(q.data(), poses.data());
                const int l = withGeometry[static_cast<std::size_t>(rng.uniformInt(0, int(withGeometry.size()) - 1))];
                const auto &link = model->getLinks()[static_cast<std::size_t>(l)];
                const Eigen::Vector3d centre =
                    poses[static_cast<std::size_t>(l)] * link.collision[0].origin.translation();
                Eigen::Vector3d direction(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
                Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
                pose.translation() = centre + rng.uniformReal(0.1, 0.6) * direction.normalized();
                pose.linear() =
                    Eigen::Quaterniond(rng.gaussian01(), rng.gaussian01(), rng.gaussian01(), rng.gaussian01())
                        .normalized()
                        .toRotationMatrix();
                const auto snapshot = SceneSnapshot::create({{"o", shape, pose}});
                checker.linkProximities(q, *snapshot, 0, cap, near);
                checker.linkClearances(q, *snapshot, 0, cap, clearances);
                std::size_t elements = 0;
                for (const auto &each : model->getLinks())
                    elements += each.collision.size();
                ASSERT_EQ(near.size(), elements);
                std::vector<double> smallest(clearances.size(), cap);
                for (const LinkProximity &n : near)
                    smallest[static_cast<std::size_t>(n.link)] =
                        std::min(smallest[static_cast<std::size_t>(n.link)], n.distance);
                for (std::size_t k = 0; k < clearances.size(); ++k)
                    EXPECT_NEAR(smallest[k], clearances[k], 1e-7) << model->getName() << " link " << k;
                for (std::size_t e = 0; e < near.size(); ++e)
                {
                    const LinkProximity &n = near[e];
                    if (n.distance <= 1e-4 || n.distance >= cap)
                    {
                        EXPECT_FALSE(n.hasPoints && n.distance <= 0.0) << "no direction when touching";
                        continue;
                    }
                    ++measured;
                    if (!n.hasPoints)
                        continue;
                    ++withPoints;
                    const std::string what = model->getName() + " link " + std::to_string(n.link) + " element " +
                                             std::to_string(e) + " against a " + robot::toString(shape.type) +
                                             " at trial " + std::to_string(trial);
                    EXPECT_NEAR((n.onObstacle - n.onLink).norm(), n.distance, tolerance) << what;
                    // On the obstacle, and at the distance from the link's element.
                    EXPECT_LE(probe->clearance(n.onObstacle, *snapshot), tolerance) << what;
                    EXPECT_NEAR(probe->clearance(n.onLink, *snapshot), n.distance - probeRadius, tolerance) << what;
                    // On the link's element, and at the distance from the obstacle.
                    const auto atLink = SceneSnapshot::create(
                        {{"p", Shape::sphere(probeRadius), Eigen::Isometry3d(Eigen::Translation3d(n.onLink))}});
                    checker.linkProximities(q, *atLink, 0, cap, probed);
                    EXPECT_LE(probed[e].distance, tolerance) << what;
                    const auto atObstacle = SceneSnapshot::create(
                        {{"p", Shape::sphere(probeRadius), Eigen::Isometry3d(Eigen::Translation3d(n.onObstacle))}});
                    checker.linkProximities(q, *atObstacle, 0, cap, probed);
                    EXPECT_NEAR(probed[e].distance, n.distance - probeRadius, tolerance) << what;
                }
            }
            EXPECT_GT(measured, 10) << model->getName() << " against a " << robot::toString(shape.type);
            EXPECT_EQ(withPoints, measured)
                << model->getName() << " against a " << robot::toString(shape.type) << ": pairs without points";
        }
    }
    // Bad input names what is wrong.
    const auto cs = makeSpaceInformation(pointRobot(0.1), SceneSnapshot::empty());
    using test::errorOf;
    std::vector<LinkProximity> out;
    const auto one = SceneSnapshot::create({{"ball", Shape::sphere(0.1), at(1, 0, 0)}});
    EXPECT_THAT(errorOf(
                    [&] {
                        cs.checker->linkProximities(vec({0, 0}), *one, 0, 1.0, out);
                    }),
                HasSubstr("linkProximities"));
    EXPECT_THAT(errorOf(
                    [&] {
                        cs.checker->linkProximities(vec({0, 0, 0}), *one, 1, 1.0, out);
                    }),
                HasSubstr("obstacle index 1 out of range"));
    // Touching: distance 0 and no direction; farther than the cap: the cap, no points.
    const auto touching = SceneSnapshot::create({{"ball", Shape::sphere(0.1), at(0.15, 0, 0)}});
    cs.checker->linkProximities(vec({0, 0, 0}), *touching, 0, 1.0, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].distance, 0.0);
    EXPECT_FALSE(out[0].hasPoints);
    cs.checker->linkProximities(vec({0, 0, 0}), *one, 0, 0.5, out);
    EXPECT_EQ(out[0].distance, 0.5);
    EXPECT_FALSE(out[0].hasPoints);
    // The known answer: ball at x = 1 (radius 0.1), robot sphere at the origin (radius 0.1).
    cs.checker->linkProximities(vec({0, 0, 0}), *one, 0, 1.0, out);
    EXPECT_NEAR(out[0].distance, 0.8, 1e-9);
    ASSERT_TRUE(out[0].hasPoints);
    EXPECT_NEAR((out[0].onLink - Eigen::Vector3d(0.1, 0, 0)).norm(), 0.0, 1e-6);
    EXPECT_NEAR((out[0].onObstacle - Eigen::Vector3d(0.9, 0, 0)).norm(), 0.0, 1e-6);
}

TEST(Checker, ACapsuleAgainstAMeshLinkIsAsFarAsItsAxisSampledDensely)
{
    // The closed form of a capsule obstacle against a mesh link (a person's body against the Panda) checked against
    // an independent answer: spheres of the capsule's radius every h along its axis, each against the mesh (the
    // sphere's closed form, which the test above checks against the shapes). The nearest axis point lies within
    // h / 2 of a sample, so the capsule's distance is at most the samples' smallest and at least that less h / 2.
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    const auto cs = makeSpaceInformation(panda, SceneSnapshot::empty());
    const double h = 1e-3, cap = 10.0;
    ompl::RNG rng(20261221);
    const Eigen::VectorXd lower = panda->getLowerLimits(), upper = panda->getUpperLimits();
    std::vector<double> capsule, spheres, sampled;
    for (int trial = 0; trial < 20; ++trial)
    {
        Eigen::VectorXd q(lower.size());
        for (Eigen::Index i = 0; i < q.size(); ++i)
            q[i] = rng.uniformReal(lower[i], upper[i]);
        const double radius = rng.uniformReal(0.05, 0.25), length = rng.uniformReal(0.1, 1.2);
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.translation() =
            Eigen::Vector3d(rng.uniformReal(-0.8, 0.8), rng.uniformReal(-0.8, 0.8), rng.uniformReal(0.0, 1.2));
        pose.linear() = Eigen::Quaterniond(rng.gaussian01(), rng.gaussian01(), rng.gaussian01(), rng.gaussian01())
                            .normalized()
                            .toRotationMatrix();
        cs.checker->linkClearances(q, *SceneSnapshot::create({{"capsule", Shape::capsule(radius, length), pose}}), 0,
                                   cap, capsule);
        sampled.assign(capsule.size(), cap);
        const auto samples = static_cast<int>(std::ceil(length / h));
        for (int k = 0; k <= samples; ++k)
        {
            const Eigen::Vector3d at = pose * Eigen::Vector3d(0.0, 0.0, length * (double(k) / samples - 0.5));
            cs.checker->linkClearances(
                q,
                *SceneSnapshot::create({{"ball", Shape::sphere(radius), Eigen::Isometry3d(Eigen::Translation3d(at))}}),
                0, cap, spheres);
            for (std::size_t l = 0; l < spheres.size(); ++l)
                sampled[l] = std::min(sampled[l], spheres[l]);
        }
        for (std::size_t l = 0; l < capsule.size(); ++l)
        {
            if (panda->getLinks()[l].collision.empty() || sampled[l] <= 0.0)
                continue;
            EXPECT_LE(capsule[l], sampled[l] + 1e-9) << "trial " << trial << " link " << l;
            EXPECT_GE(capsule[l], sampled[l] - h / 2 - 1e-9) << "trial " << trial << " link " << l;
        }
    }
}
