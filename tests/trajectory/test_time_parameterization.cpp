// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The path-following time law: every trajectory is sampled at 1 kHz and checked against the limits, its end points,
// C1 continuity and the blend tolerance; known answers on straight lines; switches mid-motion; stopping; speed
// scaling; degenerate and bad input.
#include "TestUtils.h"
#include "ompl_replan/Exception.h"
#include "ompl_replan/trajectory/PathFollowingTrajectory.h"
#include "ompl_replan/trajectory/TimeParameterization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::trajectory;
using testing::HasSubstr;

namespace
{
constexpr double DT = 1e-3;  // 1 kHz
constexpr double LIMIT_TOLERANCE = 1e-6;

Eigen::VectorXd vec(std::initializer_list<double> values)
{
    Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
    Eigen::Index i = 0;
    for (double x : values)
        v[i++] = x;
    return v;
}

JointLimits makeLimits(const Eigen::VectorXd &vmax, const Eigen::VectorXd &amax)
{
    JointLimits l;
    l.maxVelocity = vmax;
    l.maxAcceleration = amax;
    return l;
}

TimeParameterizationOptions makeOptions(double tolerance, double reserve)
{
    TimeParameterizationOptions o;
    o.blendTolerance = tolerance;
    o.scalingReserve = reserve;
    return o;
}

using ompl_replan::test::errorOf;

using Sampler =
    std::function<void(double, Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>)>;

/** Worst ratios found by checkMotion(); each must stay below 1 (+ LIMIT_TOLERANCE). */
struct MotionReport
{
    double velocity{0.0};      // |qd_j| / vmax_j
    double acceleration{0.0};  // |qdd_j| / amax_j
    double step{0.0};          // |q(t+h) - q(t)|_j / (vmax_j h)
    double taylor{0.0};        // |q(t+h) - q(t) - qd(t) h|_j / (amax_j h^2 / 2): C1 with bounded acceleration
    double velocityStep{0.0};  // |qd(t+h) - qd(t)|_j / (amax_j h): velocity continuity
    double deviation{0.0};     // largest distance to the path
};

/** Samples [0, duration] at 1 kHz (and the end itself) and measures the ratios of MotionReport. Scalar loops: no
    allocation per sample, so that it stays quick under the sanitizers. */
MotionReport checkMotion(const Sampler &sample, double duration, std::size_t n, const JointLimits &limits,
                         const Path *path = nullptr)
{
    MotionReport r;
    const auto dim = static_cast<Eigen::Index>(n);
    Eigen::VectorXd q(dim), qd(dim), qdd(dim), pq(dim), pqd(dim);
    const double slack = 1e-13;  // round-off of the positions themselves
    const auto steps = static_cast<long>(std::ceil(duration / DT));
    double previousT = 0.0;
    for (long i = 0; i <= steps + 1; ++i)
    {
        const double t = std::min(i * DT, duration);
        sample(t, q, qd, qdd);
        const double h = t - previousT;
        for (Eigen::Index j = 0; j < dim; ++j)
        {
            const double vmax = limits.maxVelocity[j];
            const double amax = limits.maxAcceleration[j];
            r.velocity = std::max(r.velocity, std::abs(qd[j]) / vmax);
            r.acceleration = std::max(r.acceleration, std::abs(qdd[j]) / amax);
            if (i > 0 && h > 0.0)
            {
                r.step = std::max(r.step, (std::abs(q[j] - pq[j]) - slack) / (vmax * h));
                r.taylor = std::max(r.taylor, (std::abs(q[j] - pq[j] - pqd[j] * h) - slack) / (0.5 * amax * h * h));
                r.velocityStep = std::max(r.velocityStep, (std::abs(qd[j] - pqd[j]) - slack) / (amax * h));
            }
        }
        if (path)
            r.deviation = std::max(r.deviation, path->project(q).distance);
        pq = q;
        pqd = qd;
        previousT = t;
    }
    return r;
}

Sampler samplerOf(const Trajectory &traj)
{
    return [&traj](double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                   Eigen::Ref<Eigen::VectorXd> qdd) { traj.sample(t, q, qd, qdd); };
}

/** Trajectory \e a until \e tSwitch, then \e b (from its time 0). */
Sampler switched(const Trajectory &a, double tSwitch, const Trajectory &b)
{
    return [&a, &b, tSwitch](double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                             Eigen::Ref<Eigen::VectorXd> qdd) {
        if (t < tSwitch)
            a.sample(t, q, qd, qdd);
        else
            b.sample(t - tSwitch, q, qd, qdd);
    };
}

void expectWithinLimits(const MotionReport &r, const std::string &what)
{
    const double bound = 1.0 + LIMIT_TOLERANCE;
    EXPECT_LE(r.velocity, bound) << what;
    EXPECT_LE(r.acceleration, bound) << what;
    EXPECT_LE(r.step, bound) << what;
    EXPECT_LE(r.taylor, bound) << what;
    EXPECT_LE(r.velocityStep, bound) << what;
}

/** Limits, continuity and the deviation bound of a whole trajectory. */
MotionReport expectValidTrajectory(const Trajectory &traj, const JointLimits &limits, const std::string &what,
                                   double deviationBound = -1.0)
{
    const Path *path = deviationBound >= 0.0 ? &traj.path() : nullptr;
    const MotionReport r = checkMotion(samplerOf(traj), traj.duration(), traj.dimension(), limits, path);
    expectWithinLimits(r, what);
    if (path)
    {
        EXPECT_LE(r.deviation, deviationBound * (1.0 + 1e-9) + 1e-12) << what;
    }
    return r;
}

/** Starts in \e start, ends at rest at \e end (and stays there after the end). */
void expectEndpoints(const Trajectory &traj, const JointState &start, const Eigen::VectorXd &end,
                     const std::string &what)
{
    const JointState s = traj.stateAt(0.0);
    EXPECT_LT((s.position - start.position).norm(), 1e-12) << what;
    EXPECT_LT((s.velocity - start.velocity).norm(), 1e-9 * (1.0 + start.velocity.norm())) << what;
    for (double t : {traj.duration(), traj.duration() + 1.0})
    {
        const JointState e = traj.stateAt(t);
        EXPECT_LT((e.position - end).norm(), 1e-12) << what;
        EXPECT_EQ(e.velocity.norm(), 0.0) << what;
        EXPECT_EQ(e.acceleration.norm(), 0.0) << what;
    }
    if (traj.duration() > 1e-6)
    {
        // Arrives: the position just before the end is close to it and slow.
        const JointState e = traj.stateAt(traj.duration() - 1e-6);
        EXPECT_LT((e.position - end).norm(), 1e-5) << what;
        EXPECT_LT(e.velocity.norm(), 1e-4) << what;
    }
}

Eigen::VectorXd randomVector(std::mt19937 &rng, int dim, double lo, double hi)
{
    std::uniform_real_distribution<double> u(lo, hi);
    Eigen::VectorXd v(dim);
    for (int j = 0; j < dim; ++j)
        v[j] = u(rng);
    return v;
}

Path randomPath(std::mt19937 &rng, int dim, int count, const Eigen::VectorXd *start = nullptr)
{
    std::vector<Eigen::VectorXd> w;
    if (start)
        w.push_back(*start);
    while (static_cast<int>(w.size()) < count)
        w.push_back(randomVector(rng, dim, -1.0, 1.0));
    return Path(w);
}

JointLimits randomLimits(std::mt19937 &rng, int dim)
{
    return makeLimits(randomVector(rng, dim, 0.3, 3.0), randomVector(rng, dim, 0.5, 10.0));
}

/** A 3-D path with corners of several angles. */
Path cornerPath()
{
    return Path({vec({0, 0, 0}), vec({2, 0.5, 0}), vec({2, 2, 1}), vec({0, 2, 1}), vec({0.3, 0.2, 1.5})});
}

JointLimits cornerLimits()
{
    return makeLimits(vec({1.0, 1.5, 0.8}), vec({2.0, 3.0, 1.5}));
}
}  // namespace

TEST(TimeParameterization, RejectsBadLimitsAndOptions)
{
    const Eigen::VectorXd one = vec({1, 1});
    EXPECT_THAT(errorOf([&] { PathFollowingParameterization p(makeLimits(Eigen::VectorXd(), Eigen::VectorXd())); }),
                HasSubstr("no velocity limits"));
    EXPECT_THAT(errorOf([&] { PathFollowingParameterization p(makeLimits(one, vec({1}))); }),
                HasSubstr("2 velocity limits but 1 acceleration"));
    EXPECT_THAT(errorOf([&] {
                    PathFollowingParameterization p(makeLimits(vec({1, 0}), one));
                }),
                HasSubstr("velocity limit of joint 1"));
    EXPECT_THAT(errorOf([&] {
                    PathFollowingParameterization p(makeLimits(one, vec({1, -2})));
                }),
                HasSubstr("acceleration limit of joint 1"));
    EXPECT_THAT(errorOf([&] {
                    PathFollowingParameterization p(makeLimits(vec({std::numeric_limits<double>::infinity(), 1}), one));
                }),
                HasSubstr("velocity limit of joint 0"));
    EXPECT_THAT(errorOf([&] {
                    PathFollowingParameterization p(makeLimits(one, vec({1, std::nan("")})));
                }),
                HasSubstr("acceleration limit of joint 1"));
    EXPECT_THAT(errorOf([&] { PathFollowingParameterization p(makeLimits(one, one), makeOptions(-1.0, 0.1)); }),
                HasSubstr("blendTolerance"));
    EXPECT_THAT(errorOf([&] { PathFollowingParameterization p(makeLimits(one, one), makeOptions(0.01, 1.0)); }),
                HasSubstr("scalingReserve"));
    TimeParameterizationOptions o;
    o.blendAccelerationShare = 1.0;
    EXPECT_THAT(errorOf([&] { PathFollowingParameterization p(makeLimits(one, one), o); }),
                HasSubstr("blendAccelerationShare"));
}

TEST(TimeParameterization, RejectsBadInput)
{
    const PathFollowingParameterization tp(makeLimits(vec({1, 1}), vec({1, 1})));
    const Path path({vec({0, 0}), vec({1, 0})});
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THAT(errorOf([&] {
                    tp.computeFromRest(Path({vec({0, 0, 0}), vec({1, 0, 0})}));
                }),
                HasSubstr("path of dimension 3 for limits of dimension 2"));
    EXPECT_THAT(errorOf([&] {
                    tp.compute(path, JointState::atRest(vec({0, 0, 0})));
                }),
                HasSubstr("start position has dimension 3"));
    EXPECT_THAT(errorOf([&] {
                    tp.compute(path, JointState::atRest(vec({nan, 0})));
                }),
                HasSubstr("start position has a non-finite"));
    EXPECT_THAT(errorOf([&] {
                    tp.compute(path, JointState(vec({0, 0}), vec({1}), vec({0, 0})));
                }),
                HasSubstr("start velocity has dimension 1"));
    EXPECT_THAT(errorOf([&] {
                    tp.compute(path, JointState(vec({0, 0}), vec({0, nan}), vec({0, 0})));
                }),
                HasSubstr("start velocity has a non-finite"));
    EXPECT_THAT(errorOf([&] {
                    tp.compute(path, JointState(vec({0, 0}), vec({1.01, 0}), vec({0, 0})));
                }),
                HasSubstr("exceeds its limit"));
    // Within the tolerance the velocity is clamped, not refused.
    const TrajectoryPtr t = tp.compute(path, JointState(vec({0, 0}), vec({1 + 1e-7, 0}), vec({0, 0})));
    EXPECT_NEAR(t->stateAt(0.0).velocity[0], 1.0, 1e-15);

    const TrajectoryPtr r = tp.computeFromRest(path);
    Eigen::VectorXd q(2), qd(3), qdd(2);
    EXPECT_THAT(errorOf([&] { r->sample(0.1, q, qd, qdd); }), HasSubstr("must have dimension 2"));
}

TEST(TimeParameterization, FactoryBuildsPathFollowing)
{
    const TimeParameterizationPtr tp =
        makeTimeParameterization(TimeParameterizationType::PATH_FOLLOWING, makeLimits(vec({1, 2}), vec({3, 4})));
    ASSERT_TRUE(tp);
    EXPECT_EQ(tp->getName(), "PathFollowing");
    EXPECT_EQ(tp->getLimits().maxAcceleration, vec({3, 4}));
    EXPECT_NE(std::dynamic_pointer_cast<PathFollowingParameterization>(tp), nullptr);
    EXPECT_STREQ(toString(TimeParameterizationType::PATH_FOLLOWING), "path_following");
    EXPECT_THROW(makeTimeParameterization(TimeParameterizationType::PATH_FOLLOWING, makeLimits(vec({1}), vec({0}))),
                 Exception);
}

TEST(PathFollowing, StraightLinesAreTrapezoids)
{
    const JointLimits limits = makeLimits(vec({1.0, 0.5}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.01, 0.0));
    // Along joint 0: accelerate 0.5 s to 1, cruise 0.5 s, decelerate 0.5 s.
    const TrajectoryPtr a = tp.computeFromRest(Path({vec({0, 0}), vec({1, 0})}));
    EXPECT_NEAR(a->duration(), 1.5, 1e-12);
    JointState s = a->stateAt(0.25);
    EXPECT_NEAR(s.position[0], 0.0625, 1e-12);
    EXPECT_NEAR(s.velocity[0], 0.5, 1e-12);
    EXPECT_NEAR(s.acceleration[0], 2.0, 1e-12);
    s = a->stateAt(0.75);
    EXPECT_NEAR(s.velocity[0], 1.0, 1e-12);
    EXPECT_NEAR(s.acceleration[0], 0.0, 1e-12);
    expectValidTrajectory(*a, limits, "along joint 0", 0.0);

    // Too short to cruise: a triangle with a peak of sqrt(a L) = sqrt(0.5).
    const TrajectoryPtr b = tp.computeFromRest(Path({vec({0, 0}), vec({0.25, 0})}));
    EXPECT_NEAR(b->duration(), 2.0 * std::sqrt(0.5) / 2.0, 1e-12);

    // Diagonal: joint 1 (limit 0.5) bounds the speed; at cruise it moves at exactly its limit.
    const TrajectoryPtr c = tp.computeFromRest(Path({vec({0, 0}), vec({2, 2})}));
    const JointState mid = c->stateAt(c->duration() / 2.0);
    EXPECT_NEAR(mid.velocity[1], 0.5, 1e-12);
    EXPECT_NEAR(mid.velocity[0], 0.5, 1e-12);
    expectValidTrajectory(*c, limits, "diagonal", 0.0);

    // The scaling reserve is taken off the acceleration: with half of it, 1 s up and 1 s down.
    const PathFollowingParameterization half(limits, makeOptions(0.01, 0.5));
    EXPECT_NEAR(half.computeFromRest(Path({vec({0, 0}), vec({1, 0})}))->duration(), 2.0, 1e-12);
}

TEST(PathFollowing, ZeroToleranceStopsAtEveryCorner)
{
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.0, 0.0));
    const Path path({vec({0, 0}), vec({1, 0}), vec({1, 1})});
    const TrajectoryPtr t = tp.computeFromRest(path);
    EXPECT_NEAR(t->duration(), 3.0, 1e-12);  // two 1.5 s trapezoids
    const JointState corner = t->stateAt(1.5);
    EXPECT_LT((corner.position - vec({1, 0})).norm(), 1e-12);
    EXPECT_LT(corner.velocity.norm(), 1e-12);
    expectValidTrajectory(*t, limits, "sharp corner", 0.0);
    expectEndpoints(*t, JointState::atRest(path.front()), path.back(), "sharp corner");
}

TEST(PathFollowing, ReversalStopsAndGoesBack)
{
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.05, 0.0));
    const Path path({vec({0, 0}), vec({1, 0}), vec({0.25, 0})});
    const TrajectoryPtr t = tp.computeFromRest(path);
    EXPECT_NEAR(t->duration(), 1.5 + 0.5 + 0.25 + 0.5, 1e-12);  // 1 m trapezoid, then 0.75 m trapezoid
    expectValidTrajectory(*t, limits, "reversal", 0.0);
    expectEndpoints(*t, JointState::atRest(path.front()), path.back(), "reversal");
}

TEST(PathFollowing, FromRestRespectsLimitsAndEndpoints)
{
    const JointLimits limits = cornerLimits();
    const double tol = 0.02;
    const PathFollowingParameterization tp(limits, makeOptions(tol, 0.1));
    const Path path = cornerPath();
    const PathFollowingTrajectoryPtr t = tp.computePathFollowing(path, JointState::atRest(path.front()));
    EXPECT_EQ(t->transitionDuration(), 0.0);
    EXPECT_GT(t->duration(), 0.0);
    const MotionReport r = expectValidTrajectory(*t, limits, "corner path", tol);
    EXPECT_GT(r.deviation, tol / 2.0);  // it does cut the corners
    // The bounds are reached: the law is not needlessly slow.
    EXPECT_GT(r.velocity, 0.99);
    EXPECT_GT(r.acceleration, 0.89);
    expectEndpoints(*t, JointState::atRest(path.front()), path.back(), "corner path");
    // The abscissa on the path grows from 0 to the length.
    double previous = 0.0;
    for (double time = 0.0; time <= t->duration(); time += 0.01)
    {
        const double s = t->pathAbscissa(time);
        EXPECT_GE(s, previous - 1e-12);
        previous = s;
    }
    EXPECT_DOUBLE_EQ(t->pathAbscissa(t->duration()), path.length());
}

TEST(PathFollowing, RandomPolylinesRespectLimits)
{
    std::mt19937 rng(2024);
    for (int trial = 0; trial < 30; ++trial)
    {
        const int dim = 2 + trial % 6;
        const JointLimits limits = randomLimits(rng, dim);
        const double tol = trial % 4 == 0 ? 0.0 : 0.05 * (1 + trial % 3);
        const PathFollowingParameterization tp(limits, makeOptions(tol, 0.1 * (trial % 3)));
        const Path path = randomPath(rng, dim, 2 + trial % 6);
        const TrajectoryPtr t = tp.computeFromRest(path);
        std::ostringstream what;
        what << "trial " << trial << " (" << dim << " joints, " << path.waypointCount() << " waypoints)";
        expectValidTrajectory(*t, limits, what.str(), tol);
        expectEndpoints(*t, JointState::atRest(path.front()), path.back(), what.str());
    }
}

TEST(PathFollowing, SwitchWhileMovingIsContinuous)
{
    const JointLimits limits = cornerLimits();
    const PathFollowingParameterization tp(limits, makeOptions(0.02, 0.1));
    const TrajectoryPtr a = tp.computeFromRest(cornerPath());
    const double tSwitch = 1.2;
    ASSERT_GT(a->duration(), tSwitch + 1.0);
    const JointState state = a->stateAt(tSwitch);
    ASSERT_GT(state.velocity.norm(), 0.5);  // moving at speed

    // A new path that leaves in another direction.
    const Path path2({state.position, vec({1, -1, 1}), vec({3, -1, 0})});
    const PathFollowingTrajectoryPtr b = tp.computePathFollowing(path2, state);
    const JointState b0 = b->stateAt(0.0);
    EXPECT_LT((b0.position - state.position).norm(), 1e-12);
    EXPECT_LT((b0.velocity - state.velocity).norm(), 1e-12);
    EXPECT_GT(b->transitionDuration(), 0.0);
    EXPECT_GT(b->transitionDeviation(), 0.0);
    expectValidTrajectory(*b, limits, "after the switch");
    expectEndpoints(*b, state, path2.back(), "after the switch");
    // Across the switch: limits and C1 continuity of A then B.
    const MotionReport r = checkMotion(switched(*a, tSwitch, *b), tSwitch + b->duration(), 3, limits);
    expectWithinLimits(r, "A then B");
}

TEST(PathFollowing, RandomSwitchesAreContinuous)
{
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> share(0.05, 0.95);
    for (int trial = 0; trial < 30; ++trial)
    {
        const int dim = 2 + trial % 6;
        const JointLimits limits = randomLimits(rng, dim);
        const double tol = 0.05;
        const PathFollowingParameterization tp(limits, makeOptions(tol, 0.1));
        const Path path1 = randomPath(rng, dim, 4);
        const TrajectoryPtr a = tp.computeFromRest(path1);
        const double tSwitch = share(rng) * a->duration();
        const JointState state = a->stateAt(tSwitch);
        // Three kinds of new path: anywhere from the robot, the rest of the same path, another path joined with
        // startFrom() (a connecting edge).
        Path path2 = path1;
        switch (trial % 3)
        {
            case 0:
                path2 = randomPath(rng, dim, 3, &state.position);
                break;
            case 1:
                path2 = path1.startFrom(state.position);
                break;
            default:
                path2 = randomPath(rng, dim, 3).startFrom(state.position);
                break;
        }
        const PathFollowingTrajectoryPtr b = tp.computePathFollowing(path2, state);
        std::ostringstream what;
        what << "trial " << trial << " (" << dim << " joints, switch at " << tSwitch << " s, transition "
             << b->transitionDuration() << " s)";
        expectEndpoints(*b, state, path2.back(), what.str());
        expectValidTrajectory(*b, limits, what.str());
        expectWithinLimits(checkMotion(switched(*a, tSwitch, *b), tSwitch + b->duration(), dim, limits),
                           what.str() + ", A then B");
        EXPECT_TRUE(std::isfinite(b->transitionDeviation())) << what.str();
    }
}

TEST(PathFollowing, SwitchingToTheSamePathChangesNothing)
{
    // Long segments, so that cutting the path where the robot is on a line leaves every blend as it was.
    const JointLimits limits = cornerLimits();
    const PathFollowingParameterization tp(limits, makeOptions(0.01, 0.1));
    const Path path({vec({0, 0, 0}), vec({4, 0, 0}), vec({4, 3, 1}), vec({0, 3, 2})});
    const PathFollowingTrajectoryPtr a = tp.computePathFollowing(path, JointState::atRest(path.front()));
    const auto &pieces = a->blendedPath().pieces();
    ASSERT_EQ(pieces.size(), 5u);  // line, arc, line, arc, line
    // Accelerating on the first line, then the middle of each line.
    std::vector<double> switchTimes = {0.3};
    for (std::size_t k : {0u, 2u, 4u})
    {
        ASSERT_EQ(pieces[k].type, PieceType::LINE);
        double t = 0.0;
        while (a->blendedAbscissa(t) < pieces[k].start + pieces[k].length / 2.0)
            t += 1e-3;
        switchTimes.push_back(t);
    }
    for (double tSwitch : switchTimes)
    {
        const JointState state = a->stateAt(tSwitch);
        const PathFollowingTrajectoryPtr b = tp.computePathFollowing(path.startFrom(state.position), state);
        const std::string what = "switch at " + std::to_string(tSwitch);
        EXPECT_EQ(b->transitionDuration(), 0.0) << what;
        EXPECT_NEAR(b->duration(), a->duration() - tSwitch, 1e-9) << what;
        for (double tau : {0.0, 0.3, 1.7, b->duration() * 0.8})
        {
            const JointState sa = a->stateAt(tSwitch + tau);
            const JointState sb = b->stateAt(tau);
            EXPECT_LT((sa.position - sb.position).norm(), 1e-9) << what << " tau " << tau;
            EXPECT_LT((sa.velocity - sb.velocity).norm(), 1e-9) << what << " tau " << tau;
        }
    }
}

TEST(PathFollowing, SwitchOnABlendStaysNearThePath)
{
    const double tol = 0.02;
    const JointLimits limits = cornerLimits();
    const PathFollowingParameterization tp(limits, makeOptions(tol, 0.1));
    const Path path = cornerPath();
    const PathFollowingTrajectoryPtr a = tp.computePathFollowing(path, JointState::atRest(path.front()));
    // The middle of the first blend.
    const BlendedPiece &arc = a->blendedPath().pieces()[1];
    ASSERT_EQ(arc.type, PieceType::ARC);
    double tSwitch = 0.0;
    while (a->blendedAbscissa(tSwitch) < arc.start + arc.length / 2.0)
        tSwitch += 1e-4;
    const JointState state = a->stateAt(tSwitch);
    const PathFollowingTrajectoryPtr b = tp.computePathFollowing(path.startFrom(state.position), state);
    expectValidTrajectory(*b, limits, "switch on a blend");
    expectEndpoints(*b, state, path.back(), "switch on a blend");
    // The robot is within tol of the path; joining it again costs little more.
    EXPECT_LE(b->transitionDeviation(), 3.0 * tol);
    const MotionReport r = checkMotion(samplerOf(*b), b->duration(), 3, limits, &path);
    EXPECT_LE(r.deviation, 3.0 * tol);
}

TEST(PathFollowing, NonTangentStartVelocities)
{
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.01, 0.0));
    const Path path({vec({0, 0}), vec({2, 0}), vec({2, 2})});
    // Across the path, against it, obliquely, and at the limit of a joint the path does not use.
    for (const Eigen::VectorXd &v : {vec({0, 1}), vec({-1, 0}), vec({0.7, -0.7}), vec({1, 1}), vec({0.001, 0.5})})
    {
        const JointState start(path.front(), v, vec({0.5, -0.5}));
        const PathFollowingTrajectoryPtr t = tp.computePathFollowing(path, start);
        std::ostringstream what;
        what << "start velocity " << v.transpose();
        EXPECT_GT(t->transitionDuration(), 0.0) << what.str();
        expectValidTrajectory(*t, limits, what.str());
        expectEndpoints(*t, start, path.back(), what.str());
        // The transition leaves the path by about the braking distance of the velocity across it: v^2 / (2 a),
        // 0.25 here; the fallback (back to the start at rest) goes 4/27 * 4 v^2 / a = 0.3 away.
        EXPECT_LE(t->transitionDeviation(), 0.31) << what.str();
        // After the transition only the blends leave the path.
        const MotionReport r = checkMotion(samplerOf(*t), t->duration(), 2, limits, &path);
        EXPECT_LE(r.deviation, std::max(1.05 * t->transitionDeviation() + 1e-3, 0.01)) << what.str();
    }
}

TEST(PathFollowing, TooFastForTheRestOfThePath)
{
    // Tangent, but at full speed 0.1 before the end: it cannot stop in time, so it overshoots and comes back.
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.01, 0.0));
    const Path path({vec({0, 0}), vec({0.1, 0})});
    const JointState start(path.front(), vec({1, 0}), vec({0, 0}));
    const PathFollowingTrajectoryPtr t = tp.computePathFollowing(path, start);
    EXPECT_GT(t->transitionDuration(), 0.0);
    expectValidTrajectory(*t, limits, "too fast");
    expectEndpoints(*t, start, path.back(), "too fast");
}

TEST(PathFollowing, DegeneratePaths)
{
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits);
    // A single waypoint (or only duplicates) from rest: nothing to do.
    for (const Path &p : {Path({vec({1, 2})}), Path({vec({1, 2}), vec({1, 2}), vec({1, 2 + 1e-12})})})
    {
        const TrajectoryPtr t = tp.computeFromRest(p);
        EXPECT_EQ(t->duration(), 0.0);
        const JointState s = t->stateAt(0.5);
        EXPECT_EQ(s.position, vec({1, 2}));
        EXPECT_EQ(s.velocity.norm(), 0.0);
        EXPECT_EQ(t->stoppingDistance(0.0), 0.0);
    }
    // A single waypoint while moving: it comes back to it and stops.
    const JointState moving(vec({1, 2}), vec({0.8, -0.3}), vec({0, 0}));
    const TrajectoryPtr back = tp.compute(Path({vec({1, 2})}), moving);
    EXPECT_GT(back->duration(), 0.0);
    expectValidTrajectory(*back, limits, "single waypoint while moving");
    expectEndpoints(*back, moving, vec({1, 2}), "single waypoint while moving");

    // A path that does not start at the robot: an edge to its first waypoint is prepended.
    const Path away({vec({1, 0}), vec({2, 0})});
    const TrajectoryPtr joined = tp.compute(away, JointState::atRest(vec({0, 1})));
    ASSERT_EQ(joined->path().waypointCount(), 3u);
    EXPECT_EQ(joined->path().front(), vec({0, 1}));
    expectEndpoints(*joined, JointState::atRest(vec({0, 1})), away.back(), "prepended");
    expectValidTrajectory(*joined, limits, "prepended", 0.01);
}

TEST(PathFollowing, SampleIsClampedAndHintsChangeNothing)
{
    const JointLimits limits = cornerLimits();
    const PathFollowingParameterization tp(limits);
    const Path path = cornerPath();
    const TrajectoryPtr t = tp.compute(path, JointState(path.front(), vec({0.3, -0.2, 0.1}), vec({0, 0, 0})));
    const JointState before = t->stateAt(-1.0);
    EXPECT_EQ(before.position, t->stateAt(0.0).position);
    EXPECT_EQ(before.velocity, vec({0.3, -0.2, 0.1}));
    const JointState nan = t->stateAt(std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(nan.position, path.back());

    // With a hint kept across calls, in order, backwards and at random: the same samples as without.
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-0.1, t->duration() + 0.1);
    std::vector<double> times;
    for (double time = 0.0; time < t->duration(); time += 0.0137)
        times.push_back(time);
    for (double time = t->duration(); time > 0.0; time -= 0.31)
        times.push_back(time);
    for (int i = 0; i < 300; ++i)
        times.push_back(u(rng));
    SampleHint hint;
    Eigen::VectorXd q1(3), qd1(3), qdd1(3), q2(3), qd2(3), qdd2(3);
    for (double time : times)
    {
        t->sample(time, q1, qd1, qdd1, &hint);
        t->sample(time, q2, qd2, qdd2);
        EXPECT_EQ(q1, q2) << time;
        EXPECT_EQ(qd1, qd2) << time;
        EXPECT_EQ(qdd1, qdd2) << time;
    }
}

TEST(PathFollowing, ConcurrentSamplingMatchesSerial)
{
    // Trajectories are immutable and the hints belong to the callers: threads sampling one trajectory get what a
    // serial loop gets (and the thread sanitizer sees no race).
    const JointLimits limits = cornerLimits();
    const PathFollowingParameterization tp(limits);
    const Path path = cornerPath();
    const TrajectoryPtr t = tp.compute(path, JointState(path.front(), vec({0.3, -0.2, 0.1}), vec({0, 0, 0})));
    const int samples = 2000;
    auto sampleAll = [&](std::vector<double> &out, int offset) {
        SampleHint hint;
        Eigen::VectorXd q(3), qd(3), qdd(3);
        for (int i = 0; i < samples; ++i)
        {
            const int k = (i + offset) % samples;
            t->sample(t->duration() * k / samples, q, qd, qdd, &hint);
            out[static_cast<std::size_t>(k)] = q.sum() + qd.sum() + qdd.sum();
        }
    };
    std::vector<double> serial(samples);
    sampleAll(serial, 0);
    std::vector<std::vector<double>> results(4, std::vector<double>(samples));
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i)
        threads.emplace_back(sampleAll, std::ref(results[static_cast<std::size_t>(i)]), 500 * i);
    for (std::thread &th : threads)
        th.join();
    for (const std::vector<double> &r : results)
        EXPECT_EQ(r, serial);
}

TEST(Stopping, StraightSegmentKnownAnswer)
{
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.01, 0.0));
    const TrajectoryPtr a = tp.computeFromRest(Path({vec({0, 0}), vec({10, 0})}));
    // Cruising at 1 from s = 0.25: at t = 3, s = 2.75; braking at 2 takes 0.5 s and 0.25.
    EXPECT_NEAR(a->pathAbscissa(3.0), 2.75, 1e-12);
    EXPECT_NEAR(a->stoppingDistance(3.0), 0.25, 1e-12);
    EXPECT_NEAR(a->stoppingAbscissa(3.0), 3.0, 1e-12);
    const TrajectoryPtr stop = a->stoppingTrajectory(3.0);
    EXPECT_NEAR(stop->duration(), 0.5, 1e-12);
    EXPECT_LT((stop->stateAt(stop->duration()).position - vec({3.0, 0})).norm(), 1e-12);
    EXPECT_NEAR(stop->stateAt(0.25).acceleration[0], -2.0, 1e-12);
    // Accelerating at t = 0.25 (speed 0.5): 0.0625 to brake.
    EXPECT_NEAR(a->stoppingDistance(0.25), 0.0625, 1e-12);
}

// Braking uses the whole acceleration limits, not the share the scaling reserve leaves to the time law; the speed
// scaling is then held (maxScalingRate() 0), so the commands stay within the limits.
TEST(Stopping, BrakesWithTheWholeLimitsDespiteTheScalingReserve)
{
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.01, 0.3));
    const TrajectoryPtr a = tp.computeFromRest(Path({vec({0, 0}), vec({10, 0})}));
    EXPECT_GT(a->maxScalingRate(), 0.0);
    // Cruising at 1 from t = 1 / 1.4: braking at 2 takes 0.5 s and 0.25.
    EXPECT_NEAR(a->stoppingDistance(3.0), 0.25, 1e-12);
    const TrajectoryPtr stop = a->stoppingTrajectory(3.0);
    EXPECT_NEAR(stop->duration(), 0.5, 1e-12);
    EXPECT_NEAR(stop->stateAt(0.25).acceleration[0], -2.0, 1e-12);
    EXPECT_EQ(stop->maxScalingRate(), 0.0);
    expectWithinLimits(checkMotion(switched(*a, 3.0, *stop), 3.5, 2, limits), "stop with a reserve");

    // On a blend entered at a speed whose centripetal acceleration leaves more than the planned tangential share
    // (half the limits), braking takes more than that share.
    const PathFollowingParameterization wide(limits, makeOptions(0.5, 0.0));
    const PathFollowingTrajectoryPtr b =
        wide.computePathFollowing(Path({vec({0, 0}), vec({3, 0}), vec({3, 3})}), JointState::atRest(vec({0, 0})));
    double onArc = -1.0;
    for (double t = 0.0; t < b->duration() && onArc < 0.0; t += 1e-3)
    {
        const auto piece = b->blendedPath().pieceAt(b->blendedAbscissa(t));
        if (b->blendedPath().pieces()[piece].type == PieceType::ARC)
            onArc = t + 0.02;
    }
    ASSERT_GT(onArc, 0.0);
    const TrajectoryPtr arcStop = b->stoppingTrajectory(onArc);
    const JointState s0 = arcStop->stateAt(1e-6);
    const double speed = s0.velocity.norm();
    const auto &arc = b->blendedPath().pieces()[b->blendedPath().pieceAt(b->blendedAbscissa(onArc))];
    // Tangential deceleration: the planned share is 0.5 x 2 / c with c = 1 (an axis-aligned quarter arc); braking
    // gets 2 - speed^2 / r.
    const double tangential = -s0.acceleration.dot(s0.velocity) / speed;
    EXPECT_NEAR(tangential, 2.0 - speed * speed / arc.radius, 1e-4) << "radius " << arc.radius << ", speed " << speed;
    EXPECT_GT(tangential, 1.0 + 0.1) << "radius " << arc.radius << ", speed " << speed;
    expectWithinLimits(checkMotion(switched(*b, onArc, *arcStop), onArc + arcStop->duration(), 2, limits),
                       "stop on an arc");
}

TEST(Stopping, StopsWithinTheDistanceAndTheLimits)
{
    const double tol = 0.02;
    const JointLimits limits = cornerLimits();
    const PathFollowingParameterization tp(limits, makeOptions(tol, 0.1));
    const Path path = cornerPath();
    const PathFollowingTrajectoryPtr a = tp.computePathFollowing(path, JointState::atRest(path.front()));
    // The abscissa of a point on a blend is mapped linearly across the blend's stretch of polyline.
    double longestBlend = 0.0;
    for (const BlendedPiece &p : a->blendedPath().pieces())
        if (p.type == PieceType::ARC)
            longestBlend = std::max(longestBlend, p.pathLength);
    for (double share : {0.0, 0.05, 0.2, 0.37, 0.5, 0.71, 0.9, 0.99})
    {
        const double t = share * a->duration();
        const std::string what = "stop at " + std::to_string(t);
        const JointState state = a->stateAt(t);
        const TrajectoryPtr stop = a->stoppingTrajectory(t);
        const JointState s0 = stop->stateAt(0.0);
        EXPECT_LT((s0.position - state.position).norm(), 1e-12) << what;
        EXPECT_LT((s0.velocity - state.velocity).norm(), 1e-12) << what;
        expectWithinLimits(checkMotion(switched(*a, t, *stop), t + stop->duration(), 3, limits), what);
        expectValidTrajectory(*stop, limits, what, tol);
        // It comes to rest where stoppingAbscissa() said, having covered stoppingDistance().
        const JointState end = stop->stateAt(stop->duration());
        EXPECT_EQ(end.velocity.norm(), 0.0) << what;
        const double sStop = a->stoppingAbscissa(t);
        EXPECT_NEAR(stop->pathAbscissa(stop->duration()), sStop, 1e-9) << what;
        const auto *pf = dynamic_cast<const PathFollowingTrajectory *>(stop.get());
        ASSERT_NE(pf, nullptr);
        EXPECT_NEAR(a->blendedPath().toPathAbscissa(pf->blendedAbscissa(pf->duration())), sStop, 1e-9) << what;
        EXPECT_NEAR(a->stoppingDistance(t), sStop - a->pathAbscissa(t), 1e-12) << what;
        EXPECT_GE(a->stoppingDistance(t), 0.0) << what;
        EXPECT_LE(sStop, path.length()) << what;
        const Projection onPath = path.project(end.position);
        EXPECT_LE(onPath.distance, tol * (1 + 1e-9)) << what;
        EXPECT_LE(std::abs(onPath.abscissa - sStop), longestBlend + 1e-9) << what;
        // Never beyond the stopping abscissa on the way.
        for (double tau = 0.0; tau <= stop->duration(); tau += 0.01)
        {
            EXPECT_LE(stop->pathAbscissa(tau), sStop + 1e-9) << what;
            EXPECT_GE(stop->pathAbscissa(tau), a->pathAbscissa(t) - 1e-9) << what;
        }
    }
    // After the end: already stopped.
    const TrajectoryPtr done = a->stoppingTrajectory(a->duration() + 1.0);
    EXPECT_EQ(done->duration(), 0.0);
    EXPECT_EQ(done->stateAt(0.0).position, path.back());
    EXPECT_EQ(a->stoppingDistance(a->duration()), 0.0);
}

TEST(Stopping, DuringATransition)
{
    const JointLimits limits = makeLimits(vec({1.0, 1.0}), vec({2.0, 2.0}));
    const PathFollowingParameterization tp(limits, makeOptions(0.01, 0.0));
    const Path path({vec({0, 0}), vec({2, 0}), vec({2, 2})});
    const JointState start(path.front(), vec({0.2, 0.9}), vec({0, 0}));
    const PathFollowingTrajectoryPtr a = tp.computePathFollowing(path, start);
    ASSERT_GT(a->transitionDuration(), 0.0);
    const double t = 0.3 * a->transitionDuration();
    const JointState state = a->stateAt(t);
    const TrajectoryPtr stop = a->stoppingTrajectory(t);
    EXPECT_LT((stop->stateAt(0.0).position - state.position).norm(), 1e-12);
    EXPECT_LT((stop->stateAt(0.0).velocity - state.velocity).norm(), 1e-12);
    expectWithinLimits(checkMotion(switched(*a, t, *stop), t + stop->duration(), 2, limits), "transition stop");
    // A straight line along the velocity, as hard as the most loaded joint allows.
    const double brakeTime = (state.velocity.array().abs() / limits.maxAcceleration.array()).maxCoeff();
    EXPECT_NEAR(stop->duration(), brakeTime, 1e-12);
    const Eigen::VectorXd end = state.position + 0.5 * brakeTime * state.velocity;
    EXPECT_LT((stop->stateAt(stop->duration()).position - end).norm(), 1e-12);
    EXPECT_EQ(stop->stateAt(stop->duration()).velocity.norm(), 0.0);
    EXPECT_GE(a->stoppingAbscissa(t), path.project(end).abscissa - 1e-12);
    EXPECT_NEAR(stop->pathAbscissa(stop->duration()), a->stoppingAbscissa(t), 1e-12);
}

TEST(Scaling, SlowlyChangingScalingRespectsTheLimits)
{
    const JointLimits limits = cornerLimits();
    const PathFollowingParameterization tp(limits, makeOptions(0.02, 0.2));
    const Path path = cornerPath();
    const TrajectoryPtr t = tp.computeFromRest(path);
    const double rate = t->maxScalingRate();
    EXPECT_NEAR(rate, 0.2 * (limits.maxAcceleration.array() / limits.maxVelocity.array()).minCoeff(), 1e-15);

    // The scaling goes down to 0.2 and back up, again and again, at exactly the largest allowed rate; the manager
    // advances the scaled time by scaling * dt.
    Eigen::VectorXd q(3), qd(3), qdd(3), pq(3), uq(3), uqd(3), uqdd(3);
    double tau = 0.0;
    double scaling = 1.0;
    double direction = -1.0;
    double worstVelocity = 0.0, worstAcceleration = 0.0, worstStep = 0.0;
    SampleHint hint;
    bool first = true;
    while (tau < t->duration())
    {
        const double scalingRate = direction * rate;
        t->sampleScaled(tau, scaling, scalingRate, q, qd, qdd, &hint);
        t->sample(tau, uq, uqd, uqdd);
        EXPECT_EQ(q, uq);
        EXPECT_LT((qd - scaling * uqd).norm(), 1e-15);
        EXPECT_LT((qdd - (scaling * scaling * uqdd + scalingRate * uqd)).norm(), 1e-12);
        worstVelocity = std::max(worstVelocity, (qd.array().abs() / limits.maxVelocity.array()).maxCoeff());
        worstAcceleration =
            std::max(worstAcceleration, (qdd.array().abs() / limits.maxAcceleration.array()).maxCoeff());
        if (!first)
            worstStep = std::max(worstStep, ((q - pq).array().abs() / (limits.maxVelocity.array() * DT)).maxCoeff());
        first = false;
        pq = q;
        tau += scaling * DT;
        scaling += scalingRate * DT;
        if (scaling <= 0.2 || scaling >= 1.0)
        {
            scaling = std::clamp(scaling, 0.2, 1.0);
            direction = -direction;
        }
    }
    EXPECT_LE(worstVelocity, 1.0 + LIMIT_TOLERANCE);
    EXPECT_LE(worstAcceleration, 1.0 + LIMIT_TOLERANCE);
    EXPECT_LE(worstStep, 1.0 + LIMIT_TOLERANCE);
    EXPECT_GT(worstAcceleration, 0.75);  // the test does push the accelerations

    // Scaling 0: standing still.
    t->sampleScaled(1.0, 0.0, 0.0, q, qd, qdd);
    EXPECT_EQ(qd.norm(), 0.0);
    EXPECT_EQ(qdd.norm(), 0.0);
}
