// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The checker's sphere filter: the same answers as the exact check on 10^4 random Panda states in each scene
// (spheres, boxes, meshes, and cylinders and capsules), with both kernels; most states answered by the spheres
// alone; spheres_only conservative; the filter's shape tests against FCL; counted checks unchanged.
#include "TestUtils.h"

#include "collision/CheckerCore.h"
#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/robot/StateSpace.h"

#include <ompl/base/ScopedState.h>

#include <ompl/util/RandomNumbers.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::collision;
namespace cd = ompl_replan::collision::detail;
using robot::Shape;
namespace ob = ompl::base;

namespace
{
#ifdef NDEBUG
constexpr int STATES = 10000;
#else
constexpr int STATES = 1000;
#endif

Eigen::Isometry3d randomPose(ompl::RNG &rng, double extent, double zMin, double zMax)
{
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(rng.uniformReal(-extent, extent), rng.uniformReal(-extent, extent),
                                         rng.uniformReal(zMin, zMax));
    double q[4];
    rng.quaternion(q);
    pose.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
    return pose;
}

enum class TestScene
{
    SPHERES,
    BOXES,
    MESHES,
    ROUND
};

const char *name(TestScene s)
{
    switch (s)
    {
        case TestScene::SPHERES:
            return "spheres";
        case TestScene::BOXES:
            return "boxes";
        case TestScene::MESHES:
            return "meshes";
        case TestScene::ROUND:
            return "cylinders and capsules";
    }
    return "";
}

std::vector<Obstacle> makeScene(TestScene s, std::uint_fast32_t seed)
{
    ompl::RNG rng(seed);
    std::vector<Obstacle> obstacles;
    for (int i = 0; i < 10; ++i)
    {
        const Eigen::Isometry3d pose = randomPose(rng, 0.7, 0.0, 1.1);
        const std::string id = "o" + std::to_string(i);
        switch (s)
        {
            case TestScene::SPHERES:
                obstacles.push_back({id, Shape::sphere(rng.uniformReal(0.02, 0.1)), pose});
                break;
            case TestScene::BOXES:
                obstacles.push_back(
                    {id, Shape::box(rng.uniformReal(0.05, 0.3), rng.uniformReal(0.05, 0.3), rng.uniformReal(0.05, 0.3)),
                     pose});
                break;
            case TestScene::MESHES:
                if (i < 6)
                    obstacles.push_back({id,
                                         Shape::fromMesh(robot::loadMesh(test::robotsDir() + "/panda/meshes/link" +
                                                                         std::to_string(i + 1) + ".stl")),
                                         pose});
                else
                    obstacles.push_back({id, Shape::sphere(0.05), pose});
                break;
            case TestScene::ROUND:
                if (i % 2)
                    obstacles.push_back(
                        {id, Shape::cylinder(rng.uniformReal(0.01, 0.04), rng.uniformReal(0.02, 0.2)), pose});
                else
                    obstacles.push_back(
                        {id, Shape::capsule(rng.uniformReal(0.01, 0.04), rng.uniformReal(0.02, 0.2)), pose});
                break;
        }
    }
    return obstacles;
}

/** The Panda with a reference configuration that keeps panda_link5-panda_link7 among the checked pairs (the
    default one, joints at 0, folds link7 onto link5 and drops the pair). */
robot::RobotModelPtr pandaCheckingLink5And7()
{
    robot::RobotModelOptions options;
    options.baseLink = "panda_link0";
    options.tipLink = "panda_link8";
    options.referenceConfiguration = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
    return robot::RobotModel::fromUrdfFile(test::robotsDir() + "/panda/panda.urdf", options);
}

CollisionSpaceInformation checkerFor(const robot::RobotModelPtr &model, const SceneSnapshotPtr &snapshot, bool filter,
                                     bool vectorize = true, bool spheresOnly = false)
{
    SpaceInformationOptions options;
    options.checker.sphereFilter = filter;
    options.checker.vectorize = vectorize;
    options.checker.spheresOnly = spheresOnly;
    return makeSpaceInformation(model, snapshot, options);
}

Eigen::VectorXd randomState(const robot::RobotModel &model, ompl::RNG &rng)
{
    const Eigen::VectorXd lo = model.getLowerLimits(), hi = model.getUpperLimits();
    Eigen::VectorXd q(model.getDimension());
    for (Eigen::Index i = 0; i < q.size(); ++i)
        q[i] = rng.uniformReal(lo[i], hi[i]);
    return q;
}

/** Compares the filtered check with the exact one on STATES random states; returns how many free states the
    spheres answered alone. */
void expectAgreement(const robot::RobotModelPtr &model, TestScene scene, std::uint_fast32_t seed)
{
    const auto snapshot = SceneSnapshot::create(makeScene(scene, seed));
    const auto exact = checkerFor(model, snapshot, false);
    const auto fast = checkerFor(model, snapshot, true);
    const auto scalar = checkerFor(model, snapshot, true, false);
    const auto &core = fast.checker->getCore();
    const auto &scalarCore = scalar.checker->getCore();
    ASSERT_TRUE(core.sphereFilterOn());
    ompl::RNG rng(seed + 1);
    int disagreements = 0, valid = 0, sphereFree = 0;
    cd::CheckerCore::Lease c(core), d(scalarCore);
    for (int k = 0; k < STATES; ++k)
    {
        const Eigen::VectorXd q = randomState(*model, rng);
        const bool expected = exact.checker->isValid(q, *snapshot);
        const bool got = fast.checker->isValid(q, *snapshot);
        if (got != expected)
            ++disagreements;
        EXPECT_EQ(got, expected) << name(scene) << ": at " << q.transpose();
        EXPECT_EQ(scalar.checker->isValid(q, *snapshot), expected) << name(scene) << " scalar kernels";
        valid += expected;
        // Both kernels find the same hits.
        const bool touched = core.sphereStage(q.data(), *c, snapshot->getData());
        EXPECT_EQ(scalarCore.sphereStage(q.data(), *d, snapshot->getData()), touched);
        EXPECT_EQ(c->hits.size(), d->hits.size());
        if (!touched)
        {
            ++sphereFree;
            EXPECT_TRUE(expected) << name(scene) << ": the spheres cleared a state in collision at " << q.transpose();
        }
    }
    EXPECT_EQ(disagreements, 0) << name(scene);
    // Not a trivial scene: collisions and free states both, and the spheres answer a good share alone.
    EXPECT_GT(valid, STATES / 10) << name(scene);
    EXPECT_LT(valid, STATES * 9 / 10) << name(scene);
    EXPECT_GT(sphereFree, STATES / 10) << name(scene);
}
}  // namespace

TEST(SphereFilter, AgreesWithTheExactCheckOnSpheres)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    expectAgreement(test::loadPanda(), TestScene::SPHERES, 3);
}

TEST(SphereFilter, AgreesWithTheExactCheckOnBoxes)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    expectAgreement(test::loadPanda(), TestScene::BOXES, 4);
}

TEST(SphereFilter, AgreesWithTheExactCheckOnMeshes)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    expectAgreement(test::loadPanda(), TestScene::MESHES, 5);
}

TEST(SphereFilter, AgreesWithTheExactCheckOnCylindersAndCapsules)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    expectAgreement(test::loadPanda(), TestScene::ROUND, 6);
}

TEST(SphereFilter, AgreesWithTheExactCheckWithLink5And7Checked)
{
    // The pair whose table proves the most (see PairTablesProveOnlyPairsApart).
    OMPL_REPLAN_REQUIRE_ROBOTS();
    expectAgreement(pandaCheckingLink5And7(), TestScene::SPHERES, 7);
}

TEST(SphereFilter, AgreesOnRobotsOfPrimitives)
{
    // The default arm (boxes, cylinders, spheres) and a capsule arm, whose covers are solids.
    for (const auto &model : {robot::RobotModel::makeDefaultArm(), robot::RobotModel::makePlanarArm(5)})
        for (TestScene scene : {TestScene::SPHERES, TestScene::BOXES, TestScene::ROUND})
        {
            const auto snapshot = SceneSnapshot::create(makeScene(scene, 9));
            const auto exact = checkerFor(model, snapshot, false);
            const auto fast = checkerFor(model, snapshot, true);
            ASSERT_TRUE(fast.checker->getCore().sphereFilterOn());
            ompl::RNG rng(10);
            int disagreements = 0;
            for (int k = 0; k < STATES / 4; ++k)
            {
                const Eigen::VectorXd q = randomState(*model, rng);
                disagreements += exact.checker->isValid(q, *snapshot) != fast.checker->isValid(q, *snapshot);
            }
            EXPECT_EQ(disagreements, 0) << model->getName() << " in " << name(scene);
        }
}

TEST(SphereFilter, SpheresOnlyIsConservative)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    const auto snapshot = SceneSnapshot::create(makeScene(TestScene::BOXES, 4));
    const auto exact = checkerFor(panda, snapshot, false);
    const auto only = checkerFor(panda, snapshot, true, true, true);
    ompl::RNG rng(7);
    int missed = 0, extra = 0, free = 0;
    for (int k = 0; k < STATES / 2; ++k)
    {
        const Eigen::VectorXd q = randomState(*panda, rng);
        const bool expected = exact.checker->isValid(q, *snapshot), got = only.checker->isValid(q, *snapshot);
        missed += got && !expected;
        extra += !got && expected;
        free += got;
    }
    EXPECT_EQ(missed, 0) << "spheres_only cleared states that collide";
    EXPECT_GT(extra, 0) << "the spheres stand out of the meshes somewhere";
    EXPECT_GT(free, 0);
}

TEST(SphereFilter, ShapeTestsMatchFclDistances)
{
    // Robot spheres against each filter shape: a touch exactly when FCL's sphere-shape distance is <= 0.
    ompl::RNG rng(21);
    int compared = 0, touching = 0;
    for (int k = 0; k < 4000; ++k)
    {
        cd::FilterShape f;
        std::shared_ptr<fcl::CollisionGeometryd> g;
        const Eigen::Isometry3d pose = randomPose(rng, 0.1, -0.1, 0.1);
        const double a = rng.uniformReal(0.02, 0.2), b = rng.uniformReal(0.02, 0.2), c = rng.uniformReal(0.02, 0.2);
        switch (k % 4)
        {
            case 0:
                f.kind = cd::FilterShape::SPHERE;
                f.radius = a;
                g = std::make_shared<fcl::Sphered>(a);
                break;
            case 1:
                f.kind = cd::FilterShape::BOX;
                f.half[0] = 0.5 * a;
                f.half[1] = 0.5 * b;
                f.half[2] = 0.5 * c;
                g = std::make_shared<fcl::Boxd>(a, b, c);
                break;
            case 2:
                f.kind = cd::FilterShape::CYLINDER;
                f.radius = a;
                f.half[2] = 0.5 * b;
                g = std::make_shared<fcl::Cylinderd>(a, b);
                break;
            default:
                f.kind = cd::FilterShape::CAPSULE;
                f.radius = a;
                f.half[2] = 0.5 * b;
                g = std::make_shared<fcl::Capsuled>(a, b);
                break;
        }
        for (int i = 0; i < 3; ++i)
        {
            f.center[i] = pose.translation()[i];
            for (int j = 0; j < 3; ++j)
                f.axes[i][j] = pose.linear()(j, i);
        }
        // One sphere, padded to a whole batch with copies.
        const Eigen::Vector3d p(rng.uniformReal(-0.3, 0.3), rng.uniformReal(-0.3, 0.3), rng.uniformReal(-0.3, 0.3));
        const double r = rng.uniformReal(0.005, 0.1);
        std::vector<double> x(cd::SPHERE_PADDING, p.x()), y(cd::SPHERE_PADDING, p.y()), z(cd::SPHERE_PADDING, p.z()),
            rr(cd::SPHERE_PADDING, r);
        const cd::SphereArrays s{x.data(), y.data(), z.data(), rr.data()};
        fcl::DistanceRequestd request;
        request.enable_signed_distance = true;
        fcl::DistanceResultd result;
        fcl::Sphered ball(r);
        Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
        at.translation() = p;
        const double d = fcl::distance(&ball, at, g.get(), pose, request, result);
        if (std::abs(d) < 1e-6)
            continue;  // FCL's own tolerance
        ++compared;
        touching += d < 0.0;
        for (const cd::SphereKernelTable *kernels : cd::availableSphereKernels())
            EXPECT_EQ(kernels->spheresTouchShape(s, 0, cd::SPHERE_PADDING, f), d < 0.0)
                << "shape kind " << f.kind << " distance " << d << " (" << kernels->name << " kernels)";
    }
    EXPECT_GT(compared, 3000);
    EXPECT_GT(touching, 300);
    EXPECT_LT(touching, compared - 300);
}

TEST(SphereFilter, EveryKernelTableAnswersAsTheScalarOne)
{
    // The checker uses one table (the widest): each of the others is compared here.
    const auto tables = cd::availableSphereKernels();
    ASSERT_FALSE(tables.empty());
    EXPECT_STREQ(tables.front()->name, "scalar");
    EXPECT_EQ(&cd::vectorSphereKernels(), tables.back());
    const cd::SphereKernelTable &scalar = cd::scalarSphereKernels();
    ompl::RNG rng(33);
    constexpr std::size_t N = 3 * cd::SPHERE_PADDING;
    std::vector<double> x(N), y(N), z(N), r(N), wx(N), wy(N), wz(N), refX(N), refY(N), refZ(N);
    std::vector<double> ox(N), oy(N), oz(N), orad(N), lo[3], hi[3];
    for (auto &v : lo)
        v.resize(N);
    for (auto &v : hi)
        v.resize(N);
    std::vector<cd::FilterShape> shapes(N);
    std::vector<const cd::FilterShape *> shapePointers(N);
    int touches = 0, rounds = 0;
    for (int round = 0; round < 300; ++round)
    {
        for (std::size_t i = 0; i < N; ++i)
        {
            x[i] = rng.uniformReal(-0.5, 0.5);
            y[i] = rng.uniformReal(-0.5, 0.5);
            z[i] = rng.uniformReal(-0.5, 0.5);
            r[i] = rng.uniformReal(0.0, 0.08);
            cd::FilterShape &f = shapes[i];
            f.kind = static_cast<cd::FilterShape::Kind>(i % 4);
            const Eigen::Isometry3d pose = randomPose(rng, 0.5, -0.5, 0.5);
            for (int a = 0; a < 3; ++a)
            {
                f.center[a] = pose.translation()[a];
                f.half[a] = rng.uniformReal(0.01, 0.1);
                for (int b = 0; b < 3; ++b)
                    f.axes[a][b] = pose.linear()(b, a);
            }
            f.radius = rng.uniformReal(0.01, 0.1);
            shapePointers[i] = &f;
            // The obstacle's bounding ball and box, as a snapshot would hold them.
            ox[i] = f.center[0];
            oy[i] = f.center[1];
            oz[i] = f.center[2];
            orad[i] = 0.2;
            for (int a = 0; a < 3; ++a)
            {
                lo[a][i] = f.center[a] - 0.2;
                hi[a][i] = f.center[a] + 0.2;
            }
        }
        const cd::SphereArrays spheres{x.data(), y.data(), z.data(), r.data()};
        const cd::SceneArrays scene{{ox.data(), oy.data(), oz.data(), orad.data()},
                                    {lo[0].data(), lo[1].data(), lo[2].data()},
                                    {hi[0].data(), hi[1].data(), hi[2].data()},
                                    N,
                                    shapePointers.data()};
        const Eigen::Isometry3d placement = randomPose(rng, 0.3, -0.3, 0.3);
        double pose[12];
        for (int a = 0; a < 3; ++a)
        {
            for (int b = 0; b < 3; ++b)
                pose[3 * a + b] = placement.linear()(a, b);
            pose[9 + a] = placement.translation()[a];
        }
        const double ball[4] = {rng.uniformReal(-0.5, 0.5), rng.uniformReal(-0.5, 0.5), rng.uniformReal(-0.5, 0.5),
                                rng.uniformReal(0.0, 0.3)};
        // The spheres of [begin, end) a few, small and inside the ball, so that a scan finds none, some or many.
        const std::size_t begin = cd::SPHERE_PADDING, end = N;
        for (std::size_t i = begin; i < end; ++i)
        {
            const Eigen::Vector3d d =
                Eigen::Vector3d(rng.gaussian01(), rng.gaussian01(), rng.gaussian01()).normalized() *
                rng.uniformReal(0.0, 0.5 * ball[3]);
            x[i] = ball[0] + d.x();
            y[i] = ball[1] + d.y();
            z[i] = ball[2] + d.z();
            r[i] = rng.uniformReal(0.0, 0.5 * ball[3]);
        }
        // Hits recorded in order; the scan stops at the third.
        struct Hits
        {
            std::vector<std::size_t> list;
        };
        const cd::SphereHitCallback record = [](void *h, std::size_t i)
        {
            auto &hits = *static_cast<Hits *>(h);
            hits.list.push_back(i);
            return hits.list.size() == 3;
        };
        scalar.placeSpheres(pose, x.data(), y.data(), z.data(), 0, N, refX.data(), refY.data(), refZ.data());
        Hits expected;
        const bool expectedStop = scalar.sceneTouches(scene, spheres, begin, end, ball, record, &expected);
        touches += !expected.list.empty();
        ++rounds;
        for (const cd::SphereKernelTable *k : tables)
        {
            SCOPED_TRACE(k->name);
            k->placeSpheres(pose, x.data(), y.data(), z.data(), 0, N, wx.data(), wy.data(), wz.data());
            for (std::size_t i = 0; i < N; ++i)
            {
                // Fused multiply-adds may round differently: within a few ulps of metres.
                EXPECT_NEAR(wx[i], refX[i], 1e-14);
                EXPECT_NEAR(wy[i], refY[i], 1e-14);
                EXPECT_NEAR(wz[i], refZ[i], 1e-14);
            }
            EXPECT_EQ(k->spheresTouchBall(spheres, begin, end, ball),
                      scalar.spheresTouchBall(spheres, begin, end, ball));
            EXPECT_EQ(k->spheresTouchSpheres(spheres, 0, cd::SPHERE_PADDING, begin, end, ball),
                      scalar.spheresTouchSpheres(spheres, 0, cd::SPHERE_PADDING, begin, end, ball));
            for (const cd::FilterShape &f : shapes)
                EXPECT_EQ(k->spheresTouchShape(spheres, begin, end, f),
                          scalar.spheresTouchShape(spheres, begin, end, f));
            Hits got;
            EXPECT_EQ(k->sceneTouches(scene, spheres, begin, end, ball, record, &got), expectedStop);
            EXPECT_EQ(got.list, expected.list);
        }
    }
    // Both outcomes occurred.
    EXPECT_GT(touches, 30);
    EXPECT_LT(touches, rounds - 30);
}

TEST(SphereFilter, CountsOneCheckPerState)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    const auto snapshot = SceneSnapshot::create(makeScene(TestScene::SPHERES, 3));
    const auto fast = checkerFor(panda, snapshot, true);
    ompl::RNG rng(8);
    fast.checker->resetCheckCount();
    int sphereFree = 0;
    cd::CheckerCore::Lease c(fast.checker->getCore());
    for (int k = 0; k < 200; ++k)
    {
        const Eigen::VectorXd q = randomState(*panda, rng);
        fast.checker->isValid(q);  // counted: the current snapshot
        EXPECT_EQ(fast.checker->getCheckCount(), static_cast<std::size_t>(k + 1));
        const std::size_t before = c->posed;
        sphereFree += !fast.checker->getCore().sphereStage(q.data(), *c, snapshot->getData());
        EXPECT_EQ(c->posed, before + 1);
    }
    EXPECT_GT(sphereFree, 0) << "some states answered by the spheres alone";
    // A state the filter confirms is still posed once.
    const std::size_t before = c->posed;
    for (int k = 0; k < 50; ++k)
        fast.checker->getCore().isValid(randomState(*panda, rng).data(), *c, snapshot->getData());
    EXPECT_EQ(c->posed, before + 50);
}

TEST(SphereFilter, MotionChecksAgreeWithTheExactCheck)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    const auto snapshot = SceneSnapshot::create(makeScene(TestScene::SPHERES, 3));
    const auto exact = checkerFor(panda, snapshot, false);
    const auto fast = checkerFor(panda, snapshot, true);
    const auto only = checkerFor(panda, snapshot, true, true, true);
    ompl::RNG rng(12);
    int blocked = 0, free = 0;
    for (int k = 0; k < STATES / 20; ++k)
    {
        const Eigen::VectorXd q1 = randomState(*panda, rng);
        Eigen::VectorXd q2 = q1;
        for (Eigen::Index i = 0; i < q2.size(); ++i)
            q2[i] =
                std::clamp(q1[i] + rng.uniformReal(-0.5, 0.5), panda->getLowerLimits()[i], panda->getUpperLimits()[i]);
        const bool expected = exact.motionValidator->checkMotion(q1, q2, *snapshot);
        EXPECT_EQ(fast.motionValidator->checkMotion(q1, q2, *snapshot), expected);
        if (expected)
            ++free;
        else
        {
            ++blocked;
            EXPECT_FALSE(only.motionValidator->checkMotion(q1, q2, *snapshot)) << "spheres_only is conservative";
        }
        // The last valid sample, walked in order, is the same.
        ob::ScopedState<> s1(exact.si), s2(exact.si);
        robot::fromEigen(*exact.si->getStateSpace(), q1, s1.get());
        robot::fromEigen(*exact.si->getStateSpace(), q2, s2.get());
        std::pair<ob::State *, double> a{nullptr, -1.0}, b{nullptr, -1.0};
        exact.checker->setSnapshot(snapshot);
        fast.checker->setSnapshot(snapshot);
        EXPECT_EQ(exact.si->checkMotion(s1.get(), s2.get(), a), fast.si->checkMotion(s1.get(), s2.get(), b));
        EXPECT_EQ(a.second, b.second);
    }
    EXPECT_GT(blocked, 0);
    EXPECT_GT(free, 0);
}

TEST(SphereFilter, ABlockedSegmentCountsTheStatesUpToItsCollision)
{
    // A point robot across a box: the check counts the states in its order (the end state, then bisection) up to
    // the first that collides, with the filter as without it.
    auto robotModel = robot::RobotModel::makePointRobot(3, 0.1, {-2.0}, {2.0});
    auto snapshot = SceneSnapshot::create({{"box", Shape::box(0.2, 0.2, 0.2), Eigen::Isometry3d::Identity()}});
    const Eigen::Vector3d a(1.0, 0.0, 0.0), b(-1.0, 0.0, 0.0);
    for (const bool filter : {false, true})
    {
        const auto cs = checkerFor(robotModel, snapshot, filter);
        ob::ScopedState<> s1(cs.si), s2(cs.si);
        robot::fromEigen(*cs.si->getStateSpace(), a, s1.get());
        robot::fromEigen(*cs.si->getStateSpace(), b, s2.get());
        const unsigned int n = cs.si->getStateSpace()->validSegmentCount(s1.get(), s2.get());
        ASSERT_GT(n, 16u);
        std::vector<unsigned int> order{n};
        unsigned int step = 1;
        while (step < n)
            step <<= 1;
        for (step >>= 1; step >= 1; step >>= 1)
            for (unsigned int j = step; j < n; j += 2 * step)
                order.push_back(j);
        std::size_t expected = 0;
        for (const unsigned int j : order)
        {
            ++expected;
            const Eigen::VectorXd q = a + (b - a) * (static_cast<double>(j) / n);
            if (!cs.checker->isValid(q, *snapshot))  // explicit snapshot: not counted
                break;
        }
        ASSERT_LT(expected, order.size()) << "the segment is blocked";
        cs.checker->resetCheckCount();
        EXPECT_FALSE(cs.si->checkMotion(s1.get(), s2.get()));
        EXPECT_EQ(cs.checker->getCheckCount(), expected) << "filter " << filter;
    }
}

// The work budget's unit is the same with the filter as without it: the same calls under the same budget give the
// same answers, counts and refusals, call by call (what keeps --budget work episodes the same either way).
TEST(SphereFilter, TheWorkBudgetMeansTheSameWithTheFilter)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    const auto snapshot = SceneSnapshot::create(makeScene(TestScene::SPHERES, 5));
    const auto exact = checkerFor(panda, snapshot, false);
    const auto fast = checkerFor(panda, snapshot, true);
    constexpr std::size_t BUDGET = 3000;
    exact.checker->setCheckBudget(BUDGET);
    fast.checker->setCheckBudget(BUDGET);
    ompl::RNG rng(21);
    ob::ScopedState<> s1(exact.si), s2(exact.si);
    int blocked = 0, refused = 0;
    for (int k = 0; k < 400; ++k)
    {
        const Eigen::VectorXd q1 = randomState(*panda, rng);
        const Eigen::VectorXd q2 = k % 3 == 0 ? randomState(*panda, rng) : Eigen::VectorXd(q1.array() + 0.2);
        robot::fromEigen(*exact.si->getStateSpace(), q1, s1.get());
        robot::fromEigen(*exact.si->getStateSpace(), q2, s2.get());
        const bool state = exact.checker->isValid(s1.get());
        EXPECT_EQ(fast.checker->isValid(s1.get()), state) << "call " << k;
        std::pair<ob::State *, double> a{nullptr, -1.0}, b{nullptr, -1.0};
        const bool motion =
            k % 2 ? exact.si->checkMotion(s1.get(), s2.get()) : exact.si->checkMotion(s1.get(), s2.get(), a);
        EXPECT_EQ(k % 2 ? fast.si->checkMotion(s1.get(), s2.get()) : fast.si->checkMotion(s1.get(), s2.get(), b),
                  motion)
            << "call " << k;
        EXPECT_EQ(a.second, b.second) << "call " << k;
        ASSERT_EQ(fast.checker->getCheckCount(), exact.checker->getCheckCount()) << "call " << k;
        ASSERT_EQ(fast.checker->getRefusedCheckCount(), exact.checker->getRefusedCheckCount()) << "call " << k;
        blocked += !motion && !exact.checker->checkBudgetSpent();
        refused = static_cast<int>(exact.checker->getRefusedCheckCount());
    }
    EXPECT_GT(blocked, 10) << "blocked motions counted before the budget ran out";
    EXPECT_GT(refused, 10) << "checks refused after it";
}

// The pair tables: panda_link5 and panda_link7 (two joints apart, their covers touching at many configurations)
// have one; the cells it proves apart as the checker runs hold only states where FCL finds the pair apart.
TEST(SphereFilter, PairTablesProveOnlyPairsApart)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = pandaCheckingLink5And7();
    const auto snapshot = SceneSnapshot::create(makeScene(TestScene::SPHERES, 3));
    const auto fast = checkerFor(panda, snapshot, true);
    const auto &core = fast.checker->getCore();
    const auto &links = panda->getLinks();
    int tabled = -1;
    for (std::size_t p = 0; p < core.elementPairs().size(); ++p)
    {
        const auto [a, b] = core.elementPairs()[p];
        const std::string first = links[core.elements()[a].link].name, second = links[core.elements()[b].link].name;
        if (first == "panda_link5" && second == "panda_link7")
            tabled = static_cast<int>(p);
        if (first == "panda_link0" && second == "panda_link7")
        {
            EXPECT_FALSE(core.hasPairTable(static_cast<int>(p))) << "seven joints apart";
        }
    }
    ASSERT_GE(tabled, 0);
    ASSERT_TRUE(core.hasPairTable(tabled));
    ompl::RNG rng(31);
    for (int k = 0; k < STATES; ++k)
        fast.checker->isValid(randomState(*panda, rng), *snapshot);  // proves cells as it goes
    cd::CheckerCore::Lease c(core);
    int known = 0;
    for (int k = 0; k < STATES; ++k)
    {
        const Eigen::VectorXd q = randomState(*panda, rng);
        if (!core.pairKnownApart(tabled, q.data()))
            continue;
        ++known;
        core.computePoses(q.data(), *c);
        EXPECT_GT(core.pairDistance(tabled, *c, 1.0), 0.0) << "state " << k;
    }
    EXPECT_GT(known, STATES / 50) << "cells proven while the checker ran";
    Eigen::VectorXd outside = panda->getUpperLimits();
    outside[5] += 1.0;
    outside[6] += 1.0;
    EXPECT_FALSE(core.pairKnownApart(tabled, outside.data())) << "no cell holds a state outside the bounds";
}

TEST(SphereFilter, SpheresOnlyWithoutTheFilterIsRefused)
{
    SpaceInformationOptions options;
    options.checker.sphereFilter = false;
    options.checker.spheresOnly = true;
    try
    {
        makeSpaceInformation(robot::RobotModel::makePlanarArm(2), SceneSnapshot::empty(), options);
        FAIL() << "no exception";
    }
    catch (const Exception &e)
    {
        EXPECT_NE(std::string(e.what()).find("spheresOnly needs sphereFilter"), std::string::npos) << e.what();
    }
}

TEST(SphereFilter, KernelSetsAreChosenByName)
{
    const auto arm = robot::RobotModel::makePlanarArm(2);
    const auto snapshot = SceneSnapshot::create(makeScene(TestScene::SPHERES, 3));
    std::string available;
    // Every set this build and CPU have is accepted and gives the default's answers.
    SpaceInformationOptions options;
    const auto reference = makeSpaceInformation(arm, snapshot, options);
    ompl::RNG rng(5);
    std::vector<Eigen::VectorXd> states;
    for (int k = 0; k < 2000; ++k)
        states.push_back(randomState(*arm, rng));
    for (const cd::SphereKernelTable *k : cd::availableSphereKernels())
    {
        available += std::string(available.empty() ? "" : ", ") + "'" + k->name + "'";
        options.checker.sphereKernels = k->name;
        const auto named = makeSpaceInformation(arm, snapshot, options);
        for (const Eigen::VectorXd &q : states)
            EXPECT_EQ(named.checker->isValid(q, *snapshot), reference.checker->isValid(q, *snapshot)) << k->name;
    }
    auto refused = [&](const std::string &name, bool vectorize, const std::string &expected)
    {
        SpaceInformationOptions bad;
        bad.checker.sphereKernels = name;
        bad.checker.vectorize = vectorize;
        try
        {
            makeSpaceInformation(arm, snapshot, bad);
            ADD_FAILURE() << name << ": no exception";
        }
        catch (const Exception &e)
        {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
    };
    refused("avx9", true, "sphereKernels 'avx9' is not available (this build and CPU have " + available + ")");
    if (cd::availableSphereKernels().size() > 1)
        refused(cd::availableSphereKernels().back()->name, false, "is a vector set but vectorize is false");
}

// A Panda on its table in a fenced cell, with spheres: the base touches the table's box and the first links turn
// near the walls at every state, which the obstacle tables prove apart cell by cell.
std::vector<Obstacle> cellScene()
{
    std::vector<Obstacle> obstacles = makeScene(TestScene::SPHERES, 4);
    auto place = [](double x, double y, double z)
    {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.translation() = Eigen::Vector3d(x, y, z);
        return pose;
    };
    obstacles.push_back({"table", Shape::box(1.2, 1.2, 0.05), place(0.2, 0.0, -0.03)});
    obstacles.push_back({"wall", Shape::box(0.02, 1.2, 1.0), place(-0.2, 0.0, 0.5)});
    obstacles.push_back({"post", Shape::cylinder(0.03, 1.0), place(0.12, 0.12, 0.5)});
    return obstacles;
}

TEST(SphereFilter, ObstacleTablesProveOnlyElementsApart)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    const auto snapshot = SceneSnapshot::create(cellScene());
    const auto fast = checkerFor(panda, snapshot, true);
    const auto exact = checkerFor(panda, snapshot, false);
    const auto &core = fast.checker->getCore();
    const auto &links = panda->getLinks();
    // The base and the first two links have tables, the others move with more joints.
    int tabled = 0;
    for (std::size_t e = 0; e < core.elements().size(); ++e)
    {
        const std::string &link = links[core.elements()[e].link].name;
        tabled += core.hasElementTable(static_cast<int>(e));
        if (link == "panda_link0" || link == "panda_link1" || link == "panda_link2")
        {
            EXPECT_TRUE(core.hasElementTable(static_cast<int>(e))) << link;
        }
        if (link == "panda_link4" || link == "panda_link7")
        {
            EXPECT_FALSE(core.hasElementTable(static_cast<int>(e))) << link;
        }
    }
    EXPECT_EQ(tabled, 3);
    ompl::RNG rng(41);
    int disagreements = 0;
    for (int k = 0; k < STATES; ++k)
    {
        const Eigen::VectorXd q = randomState(*panda, rng);
        disagreements += fast.checker->isValid(q, *snapshot) != exact.checker->isValid(q, *snapshot);
    }
    EXPECT_EQ(disagreements, 0);
    // Every cell proven apart holds only states where the element is apart from the obstacle.
    cd::CheckerCore::Lease c(core);
    const auto &entries = snapshot->getData().entries;
    int known = 0;
    for (int k = 0; k < STATES / 4; ++k)
    {
        const Eigen::VectorXd q = randomState(*panda, rng);
        core.computePoses(q.data(), *c);
        for (std::size_t e = 0; e < core.elements().size(); ++e)
            for (const auto &entry : entries)
            {
                if (!core.obstacleKnownApart(static_cast<int>(e), entry, q.data()))
                    continue;
                ++known;
                EXPECT_GT(core.elementEntryDistance(static_cast<int>(e), *entry, *c, 1.0), 0.0)
                    << links[core.elements()[e].link].name << " and " << entry->obstacle.id << ", state " << k;
            }
    }
    EXPECT_GT(known, STATES / 4) << "cells proven while the checker ran";
}

TEST(SphereFilter, ObstacleTablesDoNotOutliveTheirObstacle)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    Scene scene;
    for (const Obstacle &o : cellScene())
        scene.addObstacle(o);
    auto before = scene.snapshot();
    const auto fast = checkerFor(panda, before, true);
    const auto exact = checkerFor(panda, before, false);
    ompl::RNG rng(43);
    std::vector<Eigen::VectorXd> states;
    int freeBefore = 0;
    for (int k = 0; k < 2000; ++k)
    {
        states.push_back(randomState(*panda, rng));
        freeBefore += fast.checker->isValid(states.back(), *before);
    }
    // The wall moves into the base: its first entry dies (nothing holds the first snapshot any more), and the entry
    // made after the next move may take its address. The tables proven against the old entry must not apply.
    fast.checker->setSnapshot(SceneSnapshot::empty());
    exact.checker->setSnapshot(SceneSnapshot::empty());
    before.reset();
    Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
    moved.translation() = Eigen::Vector3d(-0.05, 0.0, 0.5);
    scene.moveObstacle("wall", moved);
    scene.moveObstacle("wall", moved);
    const auto after = scene.snapshot();
    int freeAfter = 0, disagreements = 0;
    for (const Eigen::VectorXd &q : states)
    {
        const bool now = exact.checker->isValid(q, *after);
        freeAfter += now;
        disagreements += fast.checker->isValid(q, *after) != now;
    }
    EXPECT_GT(freeBefore, 50);
    EXPECT_EQ(freeAfter, 0) << "the wall cuts the base";
    EXPECT_EQ(disagreements, 0);
}
