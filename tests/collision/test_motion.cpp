// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Motion validators: counters (atomic, mirrored into OMPL's), last valid state, the coarse-to-fine order, the
// continuous check catching a thin wall that a coarse discrete check misses, and the continuous check never
// missing a contact that a fine discrete check finds.
#include "TestUtils.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/ContinuousMotionValidator.h"
#include "ompl_replan/collision/DiscreteMotionValidator.h"
#include "ompl_replan/collision/SpaceInformation.h"

#include <ompl/base/ScopedState.h>
#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <algorithm>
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
Eigen::Isometry3d at(double x, double y, double z)
{
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, z);
    return pose;
}

Eigen::VectorXd vec(std::initializer_list<double> values)
{
    Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
    Eigen::Index i = 0;
    for (double x : values)
        v[i++] = x;
    return v;
}

void setState(ob::ScopedState<> &s, const Eigen::VectorXd &q)
{
    for (Eigen::Index i = 0; i < q.size(); ++i)
        s[static_cast<unsigned int>(i)] = q[i];
}

/** A point robot (radius 0.02) in [-2, 2]^3 and a wall 1 cm thick at x = 0.13 (the plane y, z in [-1, 1]). */
CollisionSpaceInformation thinWall(MotionCheck check, double resolution)
{
    auto robot = robot::RobotModel::makePointRobot(3, 0.02, {-2.0}, {2.0});
    auto snapshot = SceneSnapshot::create({{"wall", Shape::box(0.01, 2.0, 2.0), at(0.13, 0.0, 0.0)}});
    SpaceInformationOptions options;
    options.motionCheck = check;
    options.resolution = resolution;
    options.maxStep = 0.0;  // the resolution as given
    return makeSpaceInformation(robot, snapshot, options);
}
}  // namespace

TEST(MotionValidator, CountersAreAtomicAndMirrored)
{
    auto cs = thinWall(MotionCheck::DISCRETE, 0.001);
    ob::ScopedState<> a(cs.si->getStateSpace()), b(cs.si->getStateSpace()), c(cs.si->getStateSpace());
    setState(a, vec({-1.0, 0.0, 0.0}));
    setState(b, vec({-0.5, 0.5, 0.0}));
    setState(c, vec({1.0, 0.0, 0.0}));
    EXPECT_TRUE(cs.si->checkMotion(a.get(), b.get()));
    EXPECT_FALSE(cs.si->checkMotion(a.get(), c.get()));
    EXPECT_FALSE(cs.si->checkMotion(b.get(), c.get()));
    const auto &mv = *cs.motionValidator;
    EXPECT_EQ(mv.getValidMotionCount(), 1u);
    EXPECT_EQ(mv.getInvalidMotionCount(), 2u);
    EXPECT_EQ(mv.getCheckedMotionCount(), 3u);
    EXPECT_DOUBLE_EQ(mv.getValidMotionFraction(), 1.0 / 3.0);
    // What OMPL's Benchmark reads through the base class.
    const ob::MotionValidator &base = *cs.si->getMotionValidator();
    EXPECT_EQ(base.getValidMotionCount(), 1u);
    EXPECT_EQ(base.getInvalidMotionCount(), 2u);

    // Many threads at once: every motion counted exactly once.
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back(
            [&]
            {
                for (int i = 0; i < 200; ++i)
                    cs.si->checkMotion(a.get(), i % 2 ? b.get() : c.get());
            });
    for (auto &th : threads)
        th.join();
    EXPECT_EQ(mv.getValidMotionCount(), 1u + 400u);
    EXPECT_EQ(mv.getInvalidMotionCount(), 2u + 400u);
    EXPECT_EQ(base.getCheckedMotionCount(), 803u);

    cs.motionValidator->resetMotionCounter();
    EXPECT_EQ(mv.getCheckedMotionCount(), 0u);
    EXPECT_EQ(base.getCheckedMotionCount(), 0u);
    EXPECT_DOUBLE_EQ(mv.getValidMotionFraction(), 0.0);
}

TEST(MotionValidator, DiscreteLastValid)
{
    auto cs = thinWall(MotionCheck::DISCRETE, 0.001);
    ob::ScopedState<> a(cs.si->getStateSpace()), c(cs.si->getStateSpace()), last(cs.si->getStateSpace());
    setState(a, vec({-1.0, 0.0, 0.0}));
    setState(c, vec({1.0, 0.0, 0.0}));
    std::pair<ob::State *, double> lastValid{last.get(), -1.0};
    EXPECT_FALSE(cs.si->checkMotion(a.get(), c.get(), lastValid));
    // Contact starts at x = 0.125 - 0.02 = 0.105, i.e. t = 1.105 / 2; samples are ~0.007 apart.
    EXPECT_LT(lastValid.second, 1.105 / 2.0);
    EXPECT_GT(lastValid.second, 1.105 / 2.0 - 0.01);
    EXPECT_TRUE(cs.si->isValid(last.get()));
    EXPECT_NEAR(last[0], -1.0 + 2.0 * lastValid.second, 1e-12);

    // Explicit snapshots: without the wall the same motion is fine.
    auto empty = SceneSnapshot::empty();
    EXPECT_TRUE(cs.motionValidator->checkMotion(a.get(), c.get(), *empty));
    double t = -1.0;
    EXPECT_FALSE(cs.motionValidator->checkMotion(vec({-1.0, 0.0, 0.0}), vec({1.0, 0.0, 0.0}),
                                                 *cs.checker->getSnapshot(), &t));
    EXPECT_NEAR(t, lastValid.second, 1e-12);
    EXPECT_THROW(cs.motionValidator->checkMotion(vec({0.0}), vec({1.0, 0.0, 0.0}), *empty), Exception);
    // The end state out of bounds.
    EXPECT_FALSE(cs.motionValidator->checkMotion(vec({-1.0, 0.5, 0.0}), vec({-1.0, 2.5, 0.0}), *empty));
}

TEST(MotionValidator, DiscreteUsesTheResolution)
{
    auto cs = thinWall(MotionCheck::DISCRETE, 0.01);
    auto mv = std::dynamic_pointer_cast<DiscreteMotionValidator>(cs.motionValidator);
    ASSERT_TRUE(mv);
    const Eigen::VectorXd a = vec({-1.0, 0.0, 0.0}), b = vec({1.0, 0.0, 0.0});
    // Longest valid segment: 1 % of the maximum extent (the diagonal of [-2, 2]^3, 6.93).
    const double segment = 0.01 * std::sqrt(48.0);
    EXPECT_EQ(mv->segmentCount(a.data(), b.data()), static_cast<unsigned int>(std::ceil(2.0 / segment)));
    EXPECT_EQ(mv->segmentCount(a.data(), a.data()), 0u);
}

TEST(MotionValidator, TheStepIsAtMostMaxStep)
{
    // A UR5e-like arm: six joints of +-2 pi, so OMPL's 1 % of the extent would be a 0.31 rad step.
    auto arm = robot::RobotModel::makePlanarArm(6, 0.2, 0.03, 2.0 * M_PI);
    auto empty = SceneSnapshot::empty();
    const auto step = [&](const SpaceInformationOptions &options)
    {
        auto cs = makeSpaceInformation(arm, empty, options);
        return cs.si->getStateValidityCheckingResolution() * cs.si->getMaximumExtent();
    };
    SpaceInformationOptions options;
    EXPECT_NEAR(step(options), 0.05, 1e-12);  // the default limit
    options.maxStep = 0.0;
    EXPECT_NEAR(step(options), 0.01 * std::sqrt(6.0) * 4.0 * M_PI, 1e-9);  // OMPL's default
    options.maxStep = 0.2;
    options.resolution = 0.001;
    EXPECT_NEAR(step(options), 0.001 * std::sqrt(6.0) * 4.0 * M_PI, 1e-9);  // a finer resolution stays
}

TEST(MotionValidator, ContinuousCatchesThinWallThatCoarseDiscreteMisses)
{
    // Resolution 0.125 of the extent (0.87 per segment): the motion x = -1 -> 1 is checked at x = -1/3, 1/3 and 1
    // only, all clear of the wall at 0.125 .. 0.135.
    auto discrete = thinWall(MotionCheck::DISCRETE, 0.125);
    auto continuous = thinWall(MotionCheck::CONTINUOUS, 0.125);
    ob::ScopedState<> a(discrete.si->getStateSpace()), b(discrete.si->getStateSpace());
    setState(a, vec({-1.0, 0.0, 0.0}));
    setState(b, vec({1.0, 0.0, 0.0}));
    EXPECT_TRUE(discrete.si->checkMotion(a.get(), b.get())) << "the coarse discrete check misses the wall";
    EXPECT_FALSE(continuous.si->checkMotion(a.get(), b.get()));

    ob::ScopedState<> last(continuous.si->getStateSpace());
    std::pair<ob::State *, double> lastValid{last.get(), -1.0};
    EXPECT_FALSE(continuous.si->checkMotion(a.get(), b.get(), lastValid));
    EXPECT_LE(lastValid.second, 1.105 / 2.0);
    EXPECT_GT(lastValid.second, 1.105 / 2.0 - 0.001) << "conservative advancement stops right at the wall";
    EXPECT_TRUE(continuous.si->isValid(last.get()));

    // Parallel to the wall, 1 cm away: valid, and found so in few steps.
    setState(a, vec({0.095, -1.0, -1.0}));
    setState(b, vec({0.095, 1.0, 1.0}));
    EXPECT_TRUE(continuous.si->checkMotion(a.get(), b.get()));
    // Passing beside the wall (it ends at y = 1).
    setState(a, vec({-1.0, 1.1, 0.0}));
    setState(b, vec({1.0, 1.1, 0.0}));
    EXPECT_TRUE(continuous.si->checkMotion(a.get(), b.get()));
    // Leaving the bounds: invalid, last valid state at the boundary.
    setState(a, vec({-1.0, 1.5, 0.0}));
    setState(b, vec({-1.0, 2.5, 0.0}));
    EXPECT_FALSE(continuous.si->checkMotion(a.get(), b.get(), lastValid));
    EXPECT_NEAR(lastValid.second, 0.5, 1e-9);

    // A step limit of 0 would report every segment invalid: refused, the limit kept.
    auto &validator = dynamic_cast<ContinuousMotionValidator &>(*continuous.motionValidator);
    EXPECT_THROW(validator.setMaxSteps(0), Exception);
    EXPECT_EQ(validator.getMaxSteps(), 10000u);
}

TEST(MotionValidator, ContinuousNeverMissesWhatFineDiscreteFinds)
{
    // A planar arm among balls, with self-collision: on random segments, whenever a fine discrete check finds a
    // contact the continuous check must report the segment invalid too, and where the continuous check passes a
    // segment the fine check must as well.
    auto arm = robot::RobotModel::makePlanarArm(4, 0.25, 0.03);
    ompl::RNG rng(21);
    std::vector<Obstacle> balls;
    for (int i = 0; i < 6; ++i)
        balls.push_back({"ball" + std::to_string(i), Shape::sphere(0.05),
                         at(rng.uniformReal(-0.9, 0.9), rng.uniformReal(-0.9, 0.9), 0.0)});
    auto snapshot = SceneSnapshot::create(balls);
    SpaceInformationOptions fine;
    fine.resolution = 0.0005;
    auto discrete = makeSpaceInformation(arm, snapshot, fine);
    fine.motionCheck = MotionCheck::CONTINUOUS;
    auto continuous = makeSpaceInformation(arm, snapshot, fine);

    int tested = 0, invalid = 0, agree = 0;
    for (int k = 0; k < 400 && tested < 60; ++k)
    {
        Eigen::VectorXd q1(4), q2(4);
        for (int i = 0; i < 4; ++i)
        {
            q1[i] = rng.uniformReal(-2.8, 2.8);
            q2[i] = std::clamp(q1[i] + rng.uniformReal(-1.0, 1.0), -2.8, 2.8);
        }
        if (!discrete.checker->isValid(q1) || !discrete.checker->isValid(q2))
            continue;
        ++tested;
        const bool d = discrete.motionValidator->checkMotion(q1, q2, *snapshot);
        const bool c = continuous.motionValidator->checkMotion(q1, q2, *snapshot);
        if (!d)
        {
            EXPECT_FALSE(c) << "continuous check missed a contact: " << q1.transpose() << " -> " << q2.transpose();
        }
        invalid += d ? 0 : 1;
        agree += d == c;
    }
    EXPECT_GE(tested, 40);
    EXPECT_GT(invalid, 0) << "some segments should be blocked";
    // Disagreement only for passes closer than the fine resolution can see.
    EXPECT_GE(agree, tested - 3);
}

TEST(MotionValidator, ContinuousSelfCollisionSweep)
{
    // No obstacles: only the arm folding through itself. On segments whose ends are both valid, a coarse
    // discrete check sees only the end; whenever a fine discrete check finds a self-contact in between, the
    // continuous check must find it too.
    auto arm = robot::RobotModel::makePlanarArm(4, 0.3, 0.03);
    auto empty = SceneSnapshot::empty();
    SpaceInformationOptions coarseOptions, fineOptions, continuousOptions;
    coarseOptions.resolution = 0.5;
    coarseOptions.maxStep = 0.0;
    fineOptions.resolution = 0.002;
    continuousOptions.motionCheck = MotionCheck::CONTINUOUS;
    auto coarse = makeSpaceInformation(arm, empty, coarseOptions);
    auto fine = makeSpaceInformation(arm, empty, fineOptions);
    auto continuous = makeSpaceInformation(arm, empty, continuousOptions);
    ompl::RNG rng(5);
    int missedByCoarse = 0, tested = 0;
    for (int k = 0; k < 600 && missedByCoarse < 3; ++k)
    {
        Eigen::VectorXd q1(4), q2(4);
        for (int i = 0; i < 4; ++i)
        {
            q1[i] = rng.uniformReal(-2.8, 2.8);
            q2[i] = std::clamp(q1[i] + rng.uniformReal(-2.0, 2.0), -2.8, 2.8);
        }
        if (!fine.checker->isValid(q1) || !fine.checker->isValid(q2))
            continue;
        ++tested;
        const bool f = fine.motionValidator->checkMotion(q1, q2, *empty);
        if (f)
            continue;
        EXPECT_FALSE(continuous.motionValidator->checkMotion(q1, q2, *empty))
            << q1.transpose() << " -> " << q2.transpose();
        missedByCoarse += coarse.motionValidator->checkMotion(q1, q2, *empty) ? 1 : 0;
    }
    EXPECT_GT(tested, 0);
    EXPECT_GE(missedByCoarse, 1) << "expected segments that only a fine or continuous check catches";
}
