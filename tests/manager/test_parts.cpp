// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The manager's parts driven alone, without threads or a ReplanManager: the plan exchange's claims, the path check
// on a hand-made plan and snapshot, the execution step on a hand-made plan; and the time-law seam of ManagerSetup.
#include "MallocCounter.h"
#include "manager/ManagerTestUtils.h"

#include "ExecutionStep.h"
#include "PathCheck.h"
#include "PlanExchange.h"
#include "Reporter.h"
#include "RunControl.h"
#include "Validation.h"

#include <ompl_replan/Exception.h>
#include <ompl_replan/robot/Geometry.h>
#include <ompl_replan/trajectory/TimeParameterization.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace ompl_replan;
using namespace ompl_replan::test;
using manager::detail::Plan;
using manager::detail::PlanPtr;

namespace
{
/** The parts' common pieces on the test world: its planning space, the default time laws, the settings. */
struct Parts
{
    World world;
    manager::ManagerSettings settings;
    std::unique_ptr<manager::detail::Validation> validation;
    manager::detail::PlanExchange plans;
    manager::detail::Reporter reporter;
    manager::detail::RunControl run;
    manager::detail::RobotStateChannel robotState;
    manager::detail::SafetyLimit safety;

    Parts()
    {
        const trajectory::JointLimits limits{world.model->getVelocityLimits(), world.model->getAccelerationLimits()};
        trajectory::TimeParameterizationOptions options;
        options.scalingReserve = settings.speedScalingReserve;
        auto blended =
            trajectory::makeTimeParameterization(trajectory::TimeParameterizationType::PATH_FOLLOWING, limits, options);
        options.blendTolerance = 0.0;
        auto exact =
            trajectory::makeTimeParameterization(trajectory::TimeParameterizationType::PATH_FOLLOWING, limits, options);
        validation = std::make_unique<manager::detail::Validation>(world.model, world.space, blended, exact, settings,
                                                                   world.goal);
        robotState.reset(world.start);
    }

    /** The straight path from start to goal, timed from rest, as plan \e version. */
    std::shared_ptr<Plan> straightPlan(std::uint64_t version = 1) const
    {
        auto plan = std::make_shared<Plan>();
        plan->version = version;
        plan->pathVersion = version;
        const trajectory::Path path({world.start, world.goal});
        plan->trajectory = validation->retime(path, trajectory::JointState::atRest(world.start),
                                              *validation->predict(collision::SceneSnapshot::empty(), 0.0), {});
        plan->path = std::make_shared<trajectory::Path>(plan->trajectory->path());
        return plan;
    }

    /** The straight plan braking from its instant \e tau at scaling 1, as plan 2, begun as the active plan. */
    std::shared_ptr<Plan> brakeAt(double tau)
    {
        const auto cruise = straightPlan();
        auto brake = std::make_shared<Plan>();
        brake->version = 2;
        brake->pathVersion = cruise->pathVersion;
        brake->kind = Plan::Kind::BRAKE;
        brake->switchTime = tau;
        brake->trajectory = cruise->trajectory->stoppingTrajectory(tau, 1.0);
        brake->path = cruise->path;
        plans.begin(brake);
        return brake;
    }
};

collision::SceneSnapshotPtr ballAt(double x, double radius = 0.1)
{
    return collision::SceneSnapshot::create({{"ball", robot::Shape::sphere(radius), at(x, 2.0, 2.0)}}, 7);
}
}  // namespace

TEST(ManagerParts, PlanExchangeDecidesBetweenSwitchAndWithdrawal)
{
    manager::detail::PlanExchange plans;
    auto first = std::make_shared<Plan>();
    first->version = 1;
    plans.begin(first);
    auto next = std::make_shared<Plan>();
    next->version = 2;
    next->baseVersion = 1;
    plans.publish(next);
    ASSERT_EQ(plans.pending(), next);
    EXPECT_TRUE(next->follows(*first));

    Plan::Claim seen;
    ASSERT_TRUE(next->tryClaim(Plan::Claim::SWITCHED, seen));  // the execution step took it
    plans.switchTo(next);
    EXPECT_FALSE(plans.withdraw(next, seen));  // so the check cannot withdraw it
    EXPECT_EQ(seen, Plan::Claim::SWITCHED);
    EXPECT_EQ(plans.active(), next);

    auto third = std::make_shared<Plan>();
    third->version = 3;
    third->baseVersion = 2;
    plans.publish(third);
    ASSERT_TRUE(plans.withdraw(third, seen));
    EXPECT_EQ(plans.pending(), nullptr);
    EXPECT_FALSE(third->tryClaim(Plan::Claim::SWITCHED, seen));  // and then the execution step cannot take it
    EXPECT_EQ(seen, Plan::Claim::WITHDRAWN);
}

TEST(ManagerParts, PathCheckFindsTheBlockedAbscissaOnAHandMadePlan)
{
    Parts parts;
    manager::detail::PathCheck check(parts.settings, *parts.validation, parts.plans, parts.reporter, parts.safety);
    const auto plan = parts.straightPlan();
    const manager::detail::ExecutionState atStart = parts.robotState.copy();

    const auto free = check.inspect(*plan, collision::SceneSnapshot::empty(), atStart);
    EXPECT_FALSE(free->blocked());
    ASSERT_EQ(free->edgeCosts.size(), 1u);
    EXPECT_NEAR(free->edgeCosts[0], 3.0, 1e-9);

    // A ball of radius 0.1 at x = 2 on the path (x from 0.5): the robot (radius 0.05) touches it from x = 1.85 on.
    const auto blocked = check.inspect(*plan, ballAt(2.0), atStart);
    ASSERT_TRUE(blocked->blocked());
    EXPECT_EQ(blocked->revision, 7u);
    EXPECT_LE(blocked->blockedAbscissa, 1.35 + 1e-9);
    EXPECT_GT(blocked->blockedAbscissa, 1.35 - 0.05);
    EXPECT_EQ(blocked->edgeCosts[0], manager::detail::INF);
}

TEST(ManagerParts, PathCheckBrakesOnlyWhenBrakingLaterWouldNotStopInTime)
{
    Parts parts;
    manager::detail::PathCheck check(parts.settings, *parts.validation, parts.plans, parts.reporter, parts.safety);
    const auto plan = parts.straightPlan();
    // Cruising at 1 m/s, the robot brakes (with the whole 2 m/s^2) in 0.25 m, plus what it travels until the next
    // check. Take it at t = 1.5 s of the plan's time law, 1.15 m along the path.
    manager::detail::ExecutionState state = parts.robotState.copy();
    state.tau = 1.5;
    state.q = plan->trajectory->stateAt(state.tau).position;
    const double tauSwitch = state.tau + parts.settings.spliceLead();

    const auto near = check.inspect(*plan, ballAt(state.q.x() + 0.35), state);
    ASSERT_TRUE(near->blocked());
    EXPECT_TRUE(check.mustBrake(*plan, *near, tauSwitch, 1.0));
    const auto far = check.inspect(*plan, ballAt(state.q.x() + 1.3), state);
    ASSERT_TRUE(far->blocked());
    EXPECT_FALSE(check.mustBrake(*plan, *far, tauSwitch, 1.0));
}

TEST(ManagerParts, PathCheckFindsAMovingObstacleWhereTheRobotWillMeetIt)
{
    Parts parts;
    manager::detail::PathCheck check(parts.settings, *parts.validation, parts.plans, parts.reporter, parts.safety);
    const auto plan = parts.straightPlan();
    // At t = tau = 1 the robot cruises at 1 m/s (it accelerates at 2 x (1 - reserve) = 1.4 m/s^2, up to x = 0.857):
    // x = 1.143, at x = 2 at t = 1.857. A ball (radius 0.1) beside the path at x = 2 comes toward it at 0.8 m/s
    // and is on it at that time.
    manager::detail::ExecutionState state = parts.robotState.copy();
    state.time = state.tau = 1.0;
    state.q = plan->trajectory->stateAt(state.tau).position;
    const double meet = state.tau + (2.0 - state.q.x()) / 1.0;
    ASSERT_NEAR(meet, 1.857, 1e-3);
    collision::Obstacle ball{"ball", robot::Shape::sphere(0.1), at(2.0, 2.0 + 0.8 * (meet - 1.0), 2.0)};
    ball.stamp = 1.0;
    const auto still = check.inspect(*plan, collision::SceneSnapshot::create({ball}, 1), state);
    EXPECT_FALSE(still->blocked()) << "where the ball is now, it is 0.5 m clear of the robot's way";
    ball.linearVelocity = Eigen::Vector3d(0.0, -0.8, 0.0);
    const auto moving = check.inspect(*plan, collision::SceneSnapshot::create({ball}, 2), state);
    ASSERT_TRUE(moving->blocked());
    // Contact from x = 1.85 (abscissa 1.35) at the latest; the sweep and the margin make it a little earlier.
    EXPECT_LE(moving->blockedAbscissa, 1.35 + 1e-9);
    EXPECT_GT(moving->blockedAbscissa, state.q.x() - 0.5);
}

TEST(ManagerParts, PathCheckLimitsTheSpeedForAPersonAndStopsForOneTooClose)
{
    Parts parts;
    manager::detail::PathCheck check(parts.settings, *parts.validation, parts.plans, parts.reporter, parts.safety);
    check.enableSeparationMonitoring(parts.world.space.checker);
    const auto plan = parts.straightPlan();
    parts.plans.begin(plan);
    // Cruising at 1 m/s at t = tau = 1.5 (x = 1.64). S_p at full speed (braking in 0.5 s): 1.6 (T_r + 0.5) + T_r +
    // 0.25 + C + Z_d + Z_r = 1.27 m; at rest 1.6 T_r + 0.16 = 0.195 m (T_r = 0.022 s).
    const double tau = 1.5;
    const trajectory::JointState at15 = plan->trajectory->stateAt(tau);
    parts.robotState.write(tau, tau, 1.0, 1.0, plan->version, at15.position, at15.velocity, at15.acceleration);
    auto personAt = [&](double gap)
    {
        collision::Scene scene;
        collision::Obstacle person{"person", robot::Shape::sphere(0.2),
                                   at(at15.position.x() + RADIUS + 0.2 + gap, 2.0, 2.0)};
        person.human = true;
        person.stamp = tau;
        scene.addObstacle(person);
        check.step(tau, scene, parts.robotState);
        return parts.safety.scaling.load();
    };
    EXPECT_EQ(personAt(3.0), 1.0) << "far away: full speed";
    EXPECT_EQ(parts.plans.pending(), nullptr);
    const double limited = personAt(0.9);
    EXPECT_GT(limited, 0.0);
    EXPECT_LT(limited, 1.0) << "between S_p at rest and at full speed: slower";
    // At full speed the robot is already inside S_p: a protective stop, built from the motion at scaling 1.
    ASSERT_NE(parts.plans.pending(), nullptr);
    EXPECT_EQ(parts.plans.pending()->kind, Plan::Kind::BRAKE);
    EXPECT_EQ(parts.plans.pending()->brakeScaling, 1.0);
    EXPECT_EQ(personAt(0.15), 0.0) << "closer than S_p at rest: no speed at all";
}

TEST(ManagerParts, PathCheckKeepsTheSeparationFromAMovingObstacleThatMayTurn)
{
    // A ball beside the path moving away from it at 0.5 m/s: the constant-velocity prediction never meets the robot,
    // but the ball could turn (or bounce off a wall) and come back. Kept apart as an object: v = 0.5 + the margin
    // rate 0.2 = 0.7 m/s, C = 0, Z_d = the prediction margin 0, Z_r = 0.01. The robot moves along the path, across
    // the line to the ball: its speed toward it is 0, so S_p at full speed (braking in 0.5 s) is
    // 0.7 (T_r + 0.5) + 0.01 = 0.3754 m (with its whole 1 m/s, the fastest-point rule: 0.7 (T_r + 0.5) + T_r + 0.25
    // + 0.01 = 0.647 m); at rest 0.7 T_r + 0.01 = 0.025 m (T_r = 0.022 s). The limit still keeps the margin of the
    // whole speed for the time until the next check can act.
    const double tau = 1.5;
    auto scalingFor = [&](double gap, double speed, bool separationFromMovingObstacles, bool *blocked = nullptr,
                          double *required = nullptr, double *requiredFastest = nullptr)
    {
        Parts parts;
        parts.settings.separationFromMovingObstacles = separationFromMovingObstacles;
        manager::detail::PathCheck check(parts.settings, *parts.validation, parts.plans, parts.reporter,
                                         parts.safety);
        check.enableSeparationMonitoring(parts.world.space.checker);
        const auto plan = parts.straightPlan();
        parts.plans.begin(plan);
        const trajectory::JointState now = plan->trajectory->stateAt(tau);
        parts.robotState.write(tau, tau, 1.0, 1.0, plan->version, now.position, now.velocity, now.acceleration);
        collision::Scene scene;
        collision::Obstacle ball{"ball", robot::Shape::sphere(0.1),
                                 at(now.position.x(), 2.0 + RADIUS + 0.1 + gap, 2.0)};
        ball.stamp = tau;
        ball.linearVelocity = Eigen::Vector3d(0.0, speed, 0.0);
        scene.addObstacle(ball);
        check.step(tau, scene, parts.robotState);
        if (blocked)
            *blocked = check.latest()->blocked();
        if (required)
        {
            const safety::SeparationMonitor monitor(parts.world.space.checker, parts.settings.separation,
                                                    parts.settings.separationReactionTime(), 0.0,
                                                    safety::SeparationScope::PEOPLE_AND_MOVING_OBSTACLES);
            *required = monitor.assess(now.position, now.velocity, 1.0, 0.5, *scene.snapshot(), tau, false).required;
            if (requiredFastest)
                *requiredFastest = monitor
                                       .assess(now.position, now.velocity, 1.0, 0.5, *scene.snapshot(), tau, false,
                                               safety::RobotSpeedRule::FASTEST_POINT)
                                       .required;
        }
        return parts.safety.scaling.load();
    };
    bool blocked = true;
    double required = 0.0, requiredFastest = 0.0;
    EXPECT_EQ(scalingFor(0.4, 0.5, false, &blocked, &required, &requiredFastest), 1.0)
        << "people only: the ball does not count";
    EXPECT_FALSE(blocked) << "the prediction has the ball leave the robot's way";
    const double reaction = manager::ManagerSettings().separationReactionTime();
    EXPECT_NEAR(required, 0.7 * (reaction + 0.5) + 0.01, 1e-9);
    EXPECT_NEAR(requiredFastest, 0.7 * (reaction + 0.5) + reaction + 0.25 + 0.01, 1e-9);
    const double limited = scalingFor(0.4, 0.5, true);
    EXPECT_GT(limited, 0.0);
    EXPECT_LT(limited, 1.0) << "inside S_p and the margin to the next check at full speed: slower";
    EXPECT_EQ(scalingFor(3.0, 0.5, true), 1.0) << "far away: full speed";
    EXPECT_EQ(scalingFor(0.4, 0.0, true), 1.0) << "a ball that stands still is the path check's business";
    EXPECT_EQ(scalingFor(0.01, 0.5, true), 0.0) << "closer than S_p at rest: no speed at all";
}

TEST(ManagerParts, PathCheckResumesABrakeAtTheAllowedScalingWithoutAJump)
{
    // Braking from 1 m/s at 2 m/s^2 (the brake runs at scaling 1) while the user asks for scaling 0.5: the resume
    // must run at 0.5 from its switch, its trajectory starting at the braking velocity / 0.5 so that the commanded
    // velocity is continuous; at 0.8 m/s the robot is too fast for that and keeps braking.
    auto resumeAt = [](double brakeLocal)
    {
        Parts parts;
        manager::detail::PathCheck check(parts.settings, *parts.validation, parts.plans, parts.reporter,
                                         parts.safety);
        const auto brake = parts.brakeAt(1.5);
        const double tau = brake->switchTime + brakeLocal;
        const trajectory::JointState now = brake->trajectory->stateAt(brakeLocal);
        parts.robotState.write(tau, tau, 1.0, 0.5, brake->version, now.position, now.velocity, now.acceleration);
        collision::Scene empty;
        check.step(tau, empty, parts.robotState);
        return std::make_pair(parts.plans.pending(), brake);
    };
    const auto [tooFast, brake1] = resumeAt(0.1);
    EXPECT_NEAR(brake1->trajectory->stateAt(0.1).velocity.norm(), 0.8, 1e-6);
    EXPECT_EQ(tooFast, nullptr) << "0.8 m/s is above what scaling 0.5 allows: no resume yet";
    const auto [resume, brake2] = resumeAt(0.35);
    ASSERT_NE(resume, nullptr);
    EXPECT_EQ(resume->kind, Plan::Kind::RESUME);
    EXPECT_EQ(resume->switchScaling, 0.5);
    const Eigen::VectorXd atSwitch = brake2->trajectory->stateAt(resume->switchTime - brake2->switchTime).velocity;
    EXPECT_NEAR((0.5 * resume->trajectory->stateAt(0.0).velocity - atSwitch).norm(), 0.0, 1e-9)
        << "the commanded velocity at the switch is the brake's";
}

TEST(ManagerParts, PathCheckAssessesAStoppedRobotWithTheMotionItWouldResumeOn)
{
    // The robot has braked to a stop on its way along +x and is held there for a person (the limit was 0),
    // who now stands 0.34 m from it. Resuming, it would move along +x at 1 m/s, so the margin to the next check
    // takes (v_h + 1)(period + T_r) = 0.083 m and the separation left, 0.257 m, is above S_p at rest with the
    // hysteresis, 1.6 T_r + 0.16 + 0.05 = 0.245 m: it may resume, slowly. Assessed at the joints' limits in every
    // direction instead (|(1, 1, 1)| = 1.73 m/s, a margin of 0.107 m), it would stay held. Behind the robot the
    // person is passed by nothing: toward it the motion has no speed; diagonally ahead the motion goes 0.71 m/s
    // toward them, which allows less.
    auto resumeScaling = [](const Eigen::Vector3d &direction, double share = 0.8)
    {
        Parts parts;
        parts.settings.separation.resumeSpeedShare = share;
        manager::detail::PathCheck check(parts.settings, *parts.validation, parts.plans, parts.reporter, parts.safety);
        check.enableSeparationMonitoring(parts.world.space.checker);
        const auto brake = parts.brakeAt(1.5);
        const double tau = brake->switchTime + brake->trajectory->duration() + 0.2;
        const trajectory::JointState now = brake->trajectory->stateAt(brake->trajectory->duration());
        EXPECT_EQ(now.velocity.norm(), 0.0);
        parts.robotState.write(tau, tau, 1.0, 1.0, brake->version, now.position, now.velocity, now.acceleration);
        parts.safety.scaling.store(0.0);
        collision::Scene scene;
        const Eigen::Vector3d centre = now.position + (RADIUS + 0.2 + 0.34) * direction.normalized();
        collision::Obstacle person{"person", robot::Shape::sphere(0.2), at(centre.x(), centre.y(), centre.z())};
        person.human = true;
        person.stamp = tau;
        scene.addObstacle(person);
        check.step(tau, scene, parts.robotState);
        EXPECT_FALSE(check.latest()->blocked()) << "the person is off the path";
        const PlanPtr resume = parts.plans.pending();
        if (!resume)
            return 0.0;
        EXPECT_EQ(resume->kind, Plan::Kind::RESUME);
        // At a share of the limit, so that the limit can fall a little before the robot has to stop again.
        EXPECT_GT(*resume->switchScaling, 0.5 * share * parts.safety.scaling.load());
        EXPECT_LE(*resume->switchScaling, share * parts.safety.scaling.load() * (1.0 + 1e-12));
        return *resume->switchScaling;
    };
    const double behind = resumeScaling(-Eigen::Vector3d::UnitX());
    const double aside = resumeScaling(Eigen::Vector3d(1.0, 1.0, 0.0));
    EXPECT_GT(behind, 0.0) << "held by speed the resumed motion does not have";
    EXPECT_GT(aside, 0.0);
    EXPECT_LT(aside, behind) << "the speed toward the person counts";
    const double behindAtHalf = resumeScaling(-Eigen::Vector3d::UnitX(), 0.5);
    EXPECT_GT(behindAtHalf, 0.0);
    EXPECT_LT(behindAtHalf, behind) << "a smaller resumeSpeedShare resumes slower";
}

TEST(ManagerParts, ExecutionStepSwitchesOnTimeAndReportsALateSwitchMissed)
{
    Parts parts;
    manager::detail::ExecutionStep execution(parts.settings, parts.world.goal, parts.plans, parts.robotState,
                                             parts.safety, parts.reporter, parts.run);
    const auto first = parts.straightPlan(1);
    parts.plans.begin(first);
    execution.begin(first);
    ASSERT_TRUE(parts.run.begin());
    const double dt = 1.0 / parts.settings.executionRate;
    for (int k = 0; k < 10; ++k)
        execution.step(k * dt, dt);
    EXPECT_GT(parts.robotState.copy().q.x(), parts.world.start.x());
    EXPECT_EQ(parts.robotState.copy().planVersion, 1u);

    // A plan due 5 cycles ago is too late to be spliced in continuously: missed, and the robot keeps its plan.
    auto late = parts.straightPlan(2);
    late->baseVersion = 1;
    late->switchTime = parts.robotState.copy().tau - 5 * dt;
    parts.plans.publish(late);
    execution.step(10 * dt, dt);
    EXPECT_EQ(late->claim.load(), Plan::Claim::MISSED);
    EXPECT_EQ(parts.plans.active(), first);

    // One due at the next cycle is taken.
    auto onTime = parts.straightPlan(3);
    onTime->baseVersion = 1;
    onTime->switchTime = parts.robotState.copy().tau + 0.5 * dt;
    parts.plans.publish(onTime);
    execution.step(11 * dt, dt);
    EXPECT_EQ(onTime->claim.load(), Plan::Claim::SWITCHED);
    EXPECT_EQ(parts.plans.active(), onTime);
    EXPECT_EQ(parts.robotState.copy().planVersion, 3u);
}

TEST(ManagerParts, ExecutionStepDoesNotAllocate)
{
#ifndef OMPL_REPLAN_COUNT_MALLOC
    GTEST_SKIP() << "malloc cannot be counted in this build (sanitizers, or not glibc)";
#else
    Parts parts;
    manager::detail::ExecutionStep execution(parts.settings, parts.world.goal, parts.plans, parts.robotState,
                                             parts.safety, parts.reporter, parts.run);
    Eigen::VectorXd last(3);
    execution.setSink(
        [&last](double, const Eigen::VectorXd &q, const Eigen::VectorXd &, const Eigen::VectorXd &)
        {
            last = q;  // preallocated: a copy, no allocation
        });
    const auto first = parts.straightPlan(1);
    parts.plans.begin(first);
    execution.begin(first);
    ASSERT_TRUE(parts.run.begin());
    auto next = parts.straightPlan(2);
    next->baseVersion = 1;
    next->switchTime = 0.5;  // a switch on the way, and events (path switched) queued from the step
    parts.plans.publish(next);
    execution.requestScaling(0.5);  // and a changing scaling

    void *(*volatile allocate)(std::size_t) = &malloc;
    long before = mallocCount;
    free(allocate(16));
    ASSERT_GT(mallocCount, before);  // the counter does count

    const double dt = 1.0 / parts.settings.executionRate;
    before = mallocCount;
    for (int k = 0; k < 1000; ++k)
        execution.step(k * dt, dt);
    EXPECT_EQ(mallocCount - before, 0);
    EXPECT_EQ(next->claim.load(), Plan::Claim::SWITCHED);
    EXPECT_GT(last.x(), parts.world.start.x());
#endif
}

TEST(ManagerTimeLaw, TheManagerFollowsTheTimeLawOfItsSetup)
{
    // A deliberately slower law: the path-following law with half the velocity limits. Every command must keep to
    // them, and the episode takes longer than with the default law.
    World world;
    Recorder fast, slow;
    auto setup = world.fromScratchSetup();
    {
        manager::ReplanManager mgr(setup);
        fast.attach(mgr);
        ASSERT_EQ(mgr.run(), manager::ManagerState::GOAL_REACHED);
    }
    setup.timeLaw = [](const trajectory::JointLimits &limits, const trajectory::TimeParameterizationOptions &options)
    {
        trajectory::JointLimits halved = limits;
        halved.maxVelocity *= 0.5;
        return trajectory::makeTimeParameterization(trajectory::TimeParameterizationType::PATH_FOLLOWING, halved,
                                                    options);
    };
    {
        manager::ReplanManager mgr(setup);
        slow.attach(mgr);
        ASSERT_EQ(mgr.run(), manager::ManagerState::GOAL_REACHED);
    }
    ASSERT_FALSE(slow.samples.empty());
    double fastest = 0.0;
    for (const Sample &s : slow.samples)
        fastest = std::max(fastest, s.qd.cwiseAbs().maxCoeff());
    EXPECT_LE(fastest, 0.5 * VMAX * (1.0 + 1e-6));
    EXPECT_GT(fastest, 0.4 * VMAX);  // it does move at the slower law's speed
    EXPECT_GT(slow.samples.back().t, fast.samples.back().t + 1.0);

    setup.timeLaw = [](const trajectory::JointLimits &, const trajectory::TimeParameterizationOptions &)
    { return trajectory::TimeParameterizationPtr(); };
    EXPECT_THROW(manager::ReplanManager{setup}, ompl_replan::Exception);
}
