// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// safety: the protective separation distance of ISO/TS 15066 (5.5.4.2.3) term by term on cases worked by hand, the
// speed-limit root (plugged back, against the textbook quadratic formula, the degenerate cases v1 = 0 and T1 = 0,
// the limits 0 and 1, monotonicity, the resume hysteresis), the speed toward the person, the human speed and reaction
// time rules, and bad input naming what is wrong. SeparationMonitor: the robot's speed toward the person (a link
// passing the person, moving straight at it, moving away, turning), worked by hand.
#include "TestUtils.h"
#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/robot/RobotModel.h"
#include "ompl_replan/safety/SeparationMonitor.h"
#include "ompl_replan/safety/SeparationMonitoring.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::safety;
using testing::HasSubstr;

namespace
{
const double NAN_VALUE = std::numeric_limits<double>::quiet_NaN();
const double INF_VALUE = std::numeric_limits<double>::infinity();

using ompl_replan::test::errorOf;

/** C = 0.1, Z_d = Z_r = 0.05 (C + Z_d + Z_r = 0.2), no hysteresis. */
SeparationParameters params()
{
    SeparationParameters p;
    p.intrusionDistance = 0.1;
    p.humanPositionUncertainty = 0.05;
    p.robotPositionUncertainty = 0.05;
    p.resumeHysteresis = 0.0;
    return p;
}

/** S_p at scaling s of a motion with speed v1 toward the person and braking time T1 at scaling 1, braking at constant
    deceleration (speed s v1, stopping time s T1, stopping distance s v1 s T1 / 2), through the public formula. */
double separationAtScaling(const SeparationParameters &p, double s, double vh, double v1, double tr, double t1)
{
    return protectiveSeparationDistance(p, vh, s * v1, tr, s * t1, 0.5 * (s * v1) * (s * t1));
}
}  // namespace

TEST(SeparationMonitoring, TermsOfAMovingRobot)
{
    // v_h = 1.6, v_r = 1.0, T_r = 0.1, T_s = 0.3, S_s = v_r T_s / 2 = 0.15, C = 0.1, Z_d = Z_r = 0.05:
    // S_h = 1.6 (0.1 + 0.3) = 0.64, S_r = 1.0 x 0.1 = 0.1,
    // S_p = 0.64 + 0.1 + 0.15 + 0.1 + 0.05 + 0.05 = 1.09.
    const SeparationTerms t = separationTerms(params(), 1.6, 1.0, 0.1, 0.3, 0.15);
    EXPECT_NEAR(t.humanTravel, 0.64, 1e-12);
    EXPECT_NEAR(t.robotReactionTravel, 0.1, 1e-12);
    EXPECT_NEAR(t.robotStoppingDistance, 0.15, 1e-12);
    EXPECT_NEAR(t.intrusionDistance, 0.1, 1e-12);
    EXPECT_NEAR(t.humanPositionUncertainty, 0.05, 1e-12);
    EXPECT_NEAR(t.robotPositionUncertainty, 0.05, 1e-12);
    EXPECT_NEAR(t.total, 1.09, 1e-12);
    EXPECT_DOUBLE_EQ(protectiveSeparationDistance(params(), 1.6, 1.0, 0.1, 0.3, 0.15), t.total);
}

TEST(SeparationMonitoring, TermsOfAStandingRobot)
{
    // The robot stands still (v_r = 0, T_s = 0, S_s = 0), a person walks at v_h = 1.6, T_r = 0.2, C = 0.1,
    // Z_d = 0.05, Z_r = 0.01: S_h = 1.6 x 0.2 = 0.32, S_r = 0, S_p = 0.32 + 0.1 + 0.05 + 0.01 = 0.48.
    SeparationParameters p;
    p.intrusionDistance = 0.1;
    p.humanPositionUncertainty = 0.05;
    p.robotPositionUncertainty = 0.01;
    const SeparationTerms t = separationTerms(p, 1.6, 0.0, 0.2, 0.0, 0.0);
    EXPECT_NEAR(t.humanTravel, 0.32, 1e-12);
    EXPECT_EQ(t.robotReactionTravel, 0.0);
    EXPECT_EQ(t.robotStoppingDistance, 0.0);
    EXPECT_NEAR(t.total, 0.48, 1e-12);
}

TEST(SeparationMonitoring, TermsOfARobotMovingAway)
{
    // The robot moves away (v_r = 0 toward the person, so S_r = S_s = 0) but needs T_s = 0.4 to stop, during which
    // the person still walks: v_h = 1.6, T_r = 0.1: S_h = 1.6 (0.1 + 0.4) = 0.8, S_p = 0.8 + 0.1 + 0.05 + 0.05 = 1.0.
    const double vr = speedToward(Eigen::Vector3d(-1.0, 0.0, 0.0), Eigen::Vector3d(2.0, 0.0, 0.0));
    EXPECT_EQ(vr, 0.0);
    const SeparationTerms t = separationTerms(params(), 1.6, vr, 0.1, 0.4, 0.5 * vr * 0.4);
    EXPECT_NEAR(t.humanTravel, 0.8, 1e-12);
    EXPECT_EQ(t.robotReactionTravel, 0.0);
    EXPECT_EQ(t.robotStoppingDistance, 0.0);
    EXPECT_NEAR(t.total, 1.0, 1e-12);
}

TEST(SeparationMonitoring, SpeedToward)
{
    const Eigen::Vector3d x(1.0, 0.0, 0.0);
    EXPECT_DOUBLE_EQ(speedToward(Eigen::Vector3d(1.0, 0.0, 0.0), 2.0 * x), 1.0);  // the direction's length is ignored
    EXPECT_DOUBLE_EQ(speedToward(Eigen::Vector3d(1.0, 1.0, 0.0), x), 1.0);        // the component along it
    EXPECT_DOUBLE_EQ(speedToward(Eigen::Vector3d(3.0, 4.0, 0.0), Eigen::Vector3d(3.0, 4.0, 0.0)), 5.0);
    EXPECT_EQ(speedToward(Eigen::Vector3d(0.0, 1.0, 0.0), x), 0.0);                               // across
    EXPECT_EQ(speedToward(Eigen::Vector3d(-1.0, 0.5, 0.0), x), 0.0);                              // away: clamped to 0
    EXPECT_DOUBLE_EQ(speedToward(Eigen::Vector3d(3.0, 4.0, 0.0), Eigen::Vector3d::Zero()), 5.0);  // no direction
    EXPECT_TRUE(std::isnan(speedToward(Eigen::Vector3d(NAN_VALUE, 0.0, 0.0), x)));
    EXPECT_TRUE(std::isnan(speedToward(x, Eigen::Vector3d(NAN_VALUE, 0.0, 0.0))));
}

TEST(SeparationMonitoring, HumanSpeedRule)
{
    SeparationParameters p;
    EXPECT_EQ(p.humanSpeed, 1.6);  // ISO 13855's K
    EXPECT_EQ(p.effectiveHumanSpeed(), 1.6);
    EXPECT_EQ(p.effectiveHumanSpeed(1.0), 1.6);  // a floor by default
    EXPECT_EQ(p.effectiveHumanSpeed(2.0), 2.0);  // a faster person counts as measured
    p.useMeasuredHumanSpeed = true;
    EXPECT_EQ(p.effectiveHumanSpeed(), 1.6);
    EXPECT_EQ(p.effectiveHumanSpeed(1.0), 1.0);
    EXPECT_EQ(p.effectiveHumanSpeed(-0.5), 0.0);  // walking away counts as standing
    EXPECT_EQ(p.effectiveHumanSpeed(2.0), 2.0);
    EXPECT_THAT(errorOf([&] { p.effectiveHumanSpeed(NAN_VALUE); }), HasSubstr("measured speed"));
}

TEST(SeparationMonitoring, ReactionTimeRule)
{
    SeparationParameters p;
    EXPECT_LT(p.reactionTime, 0.0);  // derived by default
    EXPECT_EQ(p.effectiveReactionTime(0.03), 0.03);
    p.reactionTime = 0.2;
    EXPECT_EQ(p.effectiveReactionTime(0.03), 0.2);
    p.reactionTime = 0.0;
    EXPECT_EQ(p.effectiveReactionTime(0.03), 0.0);
}

TEST(SeparationMonitoring, ScalingAgainstTheQuadraticSolvedByHand)
{
    // v_h = 1.6, T_r = 0.1, v1 = 1.0, T1 = 0.3, C + Z_d + Z_r = 0.2:
    // S_p(s) = 1.6 (0.1 + 0.3 s) + 0.1 s + 0.15 s^2 + 0.2 = 0.15 s^2 + 0.58 s + 0.36,
    // so S_p(0) = 0.36 and S_p(1) = 1.09 (the moving robot above).
    const SeparationParameters p = params();
    // d = 0.6875 = 0.36 + 0.58 x 0.5 + 0.15 x 0.25: s = 0.5.
    EXPECT_NEAR(maxSpeedScaling(p, 0.6875, 1.6, 1.0, 0.1, 0.3), 0.5, 1e-12);
    // d = 0.8: 0.15 s^2 + 0.58 s - 0.44 = 0, discriminant 0.58^2 + 4 x 0.15 x 0.44 = 0.6004,
    // s = (-0.58 + sqrt(0.6004)) / (2 x 0.15) = (-0.58 + 0.774855) / 0.3 = 0.649516
    const double s = maxSpeedScaling(p, 0.8, 1.6, 1.0, 0.1, 0.3);
    EXPECT_NEAR(s, (-0.58 + std::sqrt(0.6004)) / 0.3, 1e-12);
    EXPECT_NEAR(s, 0.649516, 1e-6);
    EXPECT_NEAR(separationAtScaling(p, s, 1.6, 1.0, 0.1, 0.3), 0.8, 1e-9);
}

TEST(SeparationMonitoring, ScalingRootPluggedBack)
{
    const SeparationParameters p = params();
    struct Motion
    {
        double vh, v1, tr, t1;
    };
    // A fast robot, a slow one with a long stop, the defaults with a derived reaction time, a robot that stops
    // at once (T1 = 0: linear in s), one moving away (v1 = 0: linear in s, S_h over the stop still counts).
    for (const Motion &m : {Motion{1.6, 1.0, 0.1, 0.3}, Motion{1.6, 0.25, 0.05, 1.2}, Motion{2.0, 2.5, 0.032, 0.5},
                            Motion{1.6, 1.0, 0.1, 0.0}, Motion{1.6, 0.0, 0.1, 0.4}})
    {
        const double lo = separationAtScaling(p, 0.0, m.vh, m.v1, m.tr, m.t1);
        const double hi = separationAtScaling(p, 1.0, m.vh, m.v1, m.tr, m.t1);
        ASSERT_LT(lo, hi);
        for (int i = 1; i < 100; ++i)
        {
            const double d = lo + (hi - lo) * i / 100.0;
            const double s = maxSpeedScaling(p, d, m.vh, m.v1, m.tr, m.t1);
            SCOPED_TRACE("v1 " + std::to_string(m.v1) + ", T1 " + std::to_string(m.t1) + ", d " + std::to_string(d));
            ASSERT_GT(s, 0.0);
            ASSERT_LT(s, 1.0);
            EXPECT_NEAR(separationAtScaling(p, s, m.vh, m.v1, m.tr, m.t1), d, 1e-9);
            EXPECT_LE(separationAtScaling(p, s, m.vh, m.v1, m.tr, m.t1), d);         // never above, not even by an ulp
            EXPECT_GT(separationAtScaling(p, s + 1e-6, m.vh, m.v1, m.tr, m.t1), d);  // the largest such s
        }
    }
}

TEST(SeparationMonitoring, ScalingWhenOneTermVanishes)
{
    const SeparationParameters p = params();
    // v1 = 0 (moving away), T1 = 0.4: S_p(s) = 1.6 (0.1 + 0.4 s) + 0.2 = 0.36 + 0.64 s; d = 0.68: s = 0.5.
    EXPECT_NEAR(maxSpeedScaling(p, 0.68, 1.6, 0.0, 0.1, 0.4), 0.5, 1e-12);
    // T1 = 0 (stops at once), v1 = 1: S_p(s) = 0.16 + 0.1 s + 0.2 = 0.36 + 0.1 s; d = 0.41: s = 0.5.
    EXPECT_NEAR(maxSpeedScaling(p, 0.41, 1.6, 1.0, 0.1, 0.0), 0.5, 1e-12);
    // v1 = 0 and T1 = 0: S_p = 0.36 whatever s; all of [0, 1] above it, none below.
    EXPECT_EQ(maxSpeedScaling(p, 0.37, 1.6, 0.0, 0.1, 0.0), 1.0);
    EXPECT_EQ(maxSpeedScaling(p, 0.35, 1.6, 0.0, 0.1, 0.0), 0.0);
    // T_r = 0 as well: S_p = C + Z_d + Z_r = 0.2.
    EXPECT_EQ(maxSpeedScaling(p, 0.2, 1.6, 0.0, 0.0, 0.0), 1.0);
    EXPECT_EQ(maxSpeedScaling(p, 0.19, 1.6, 0.0, 0.0, 0.0), 0.0);
}

TEST(SeparationMonitoring, ScalingLimits)
{
    const SeparationParameters p = params();
    // Below S_p(0) = v_h T_r + C + Z_d + Z_r = 0.36 even standing still is too close: 0.
    EXPECT_EQ(maxSpeedScaling(p, 0.0, 1.6, 1.0, 0.1, 0.3), 0.0);
    EXPECT_EQ(maxSpeedScaling(p, 0.35, 1.6, 1.0, 0.1, 0.3), 0.0);
    // At exactly S_p(0) only s = 0 keeps to it.
    const double minimum = separationAtScaling(p, 0.0, 1.6, 1.0, 0.1, 0.3);
    EXPECT_EQ(maxSpeedScaling(p, minimum, 1.6, 1.0, 0.1, 0.3), 0.0);
    EXPECT_GT(maxSpeedScaling(p, minimum + 1e-6, 1.6, 1.0, 0.1, 0.3), 0.0);
    // From S_p(1) = 1.09 on, full speed.
    const double full = separationAtScaling(p, 1.0, 1.6, 1.0, 0.1, 0.3);
    EXPECT_NEAR(full, 1.09, 1e-12);
    EXPECT_EQ(maxSpeedScaling(p, full, 1.6, 1.0, 0.1, 0.3), 1.0);
    EXPECT_LT(maxSpeedScaling(p, full - 1e-6, 1.6, 1.0, 0.1, 0.3), 1.0);
    EXPECT_EQ(maxSpeedScaling(p, 100.0, 1.6, 1.0, 0.1, 0.3), 1.0);
}

TEST(SeparationMonitoring, ScalingIsMonotone)
{
    const SeparationParameters p = params();
    // More separation never lowers the limit, and between S_p(0) and S_p(1) it strictly raises it.
    double previous = -1.0;
    for (int i = 0; i <= 2000; ++i)
    {
        const double d = 0.001 * i;
        const double s = maxSpeedScaling(p, d, 1.6, 1.0, 0.1, 0.3);
        ASSERT_GE(s, 0.0);
        ASSERT_LE(s, 1.0);
        if (d > 0.361 && d < 1.089)
            ASSERT_GT(s, previous) << "d " << d;
        else
            ASSERT_GE(s, previous) << "d " << d;
        previous = s;
    }
    // A faster person, a faster robot or a longer reaction time never raise it.
    const double base = maxSpeedScaling(p, 0.8, 1.6, 1.0, 0.1, 0.3);
    EXPECT_LT(maxSpeedScaling(p, 0.8, 2.0, 1.0, 0.1, 0.3), base);
    EXPECT_LT(maxSpeedScaling(p, 0.8, 1.6, 1.5, 0.1, 0.3), base);
    EXPECT_LT(maxSpeedScaling(p, 0.8, 1.6, 1.0, 0.15, 0.3), base);
    EXPECT_LT(maxSpeedScaling(p, 0.8, 1.6, 1.0, 0.1, 0.5), base);
    // The robot moving away (v1 = 0) may go faster than toward the person, but not without limit: S_h counts.
    EXPECT_GT(maxSpeedScaling(p, 0.8, 1.6, 0.0, 0.1, 0.3), base);
    EXPECT_LT(maxSpeedScaling(p, 0.5, 1.6, 0.0, 0.1, 0.3), 1.0);
}

TEST(SeparationMonitoring, ResumeHysteresis)
{
    SeparationParameters p = params();
    p.resumeHysteresis = 0.05;
    // S_p(0) = 0.36: a stopped robot resumes from d = 0.41 on, a moving one keeps moving above 0.36.
    EXPECT_GT(maxSpeedScaling(p, 0.38, 1.6, 1.0, 0.1, 0.3), 0.0);
    EXPECT_EQ(maxSpeedScaling(p, 0.38, 1.6, 1.0, 0.1, 0.3, true), 0.0);
    EXPECT_EQ(maxSpeedScaling(p, 0.409, 1.6, 1.0, 0.1, 0.3, true), 0.0);
    // Once resumed, the limit is the ordinary one (the hysteresis does not lower it).
    EXPECT_EQ(maxSpeedScaling(p, 0.42, 1.6, 1.0, 0.1, 0.3, true), maxSpeedScaling(p, 0.42, 1.6, 1.0, 0.1, 0.3));
    EXPECT_GT(maxSpeedScaling(p, 0.42, 1.6, 1.0, 0.1, 0.3, true), 0.0);
    EXPECT_EQ(maxSpeedScaling(p, 2.0, 1.6, 1.0, 0.1, 0.3, true), 1.0);
    // The resume distance by itself, what the planner keeps people at: S_p(0) + the hysteresis.
    EXPECT_NEAR(resumeSeparation(p, 1.6, 0.1), 0.41, 1e-12);
    EXPECT_GT(maxSpeedScaling(p, resumeSeparation(p, 1.6, 0.1), 1.6, 1.0, 0.1, 0.3, true), 0.0);
    p.resumeHysteresis = -1.0;
    EXPECT_THROW(resumeSeparation(p, 1.6, 0.1), ompl_replan::Exception);
}

TEST(SeparationMonitoring, ValidateNamesTheField)
{
    EXPECT_NO_THROW(SeparationParameters().validate("test"));
    SeparationParameters derived;
    derived.reactionTime = -1.0;  // negative: the derived reaction time, allowed
    EXPECT_NO_THROW(derived.validate("test"));

    const auto failing = [](const std::function<void(SeparationParameters &)> &set)
    {
        SeparationParameters p;
        set(p);
        return errorOf([&] { p.validate("cell 3"); });
    };
    for (double bad : {0.0, -1.0, NAN_VALUE, INF_VALUE})
    {
        const std::string e = failing([&](SeparationParameters &p) { p.humanSpeed = bad; });
        EXPECT_THAT(e, HasSubstr("cell 3"));
        EXPECT_THAT(e, HasSubstr("humanSpeed"));
        EXPECT_THAT(e, HasSubstr("(0, inf)"));
    }
    for (double bad : {NAN_VALUE, INF_VALUE, -INF_VALUE})
        EXPECT_THAT(failing([&](SeparationParameters &p) { p.reactionTime = bad; }), HasSubstr("reactionTime"));
    for (double bad : {-0.01, NAN_VALUE, INF_VALUE})
    {
        EXPECT_THAT(failing([&](SeparationParameters &p) { p.intrusionDistance = bad; }),
                    HasSubstr("intrusionDistance (C) must be in [0, inf) m"));
        EXPECT_THAT(failing([&](SeparationParameters &p) { p.humanPositionUncertainty = bad; }),
                    HasSubstr("humanPositionUncertainty (Z_d)"));
        EXPECT_THAT(failing([&](SeparationParameters &p) { p.robotPositionUncertainty = bad; }),
                    HasSubstr("robotPositionUncertainty (Z_r)"));
        EXPECT_THAT(failing([&](SeparationParameters &p) { p.resumeHysteresis = bad; }), HasSubstr("resumeHysteresis"));
    }
    for (double bad : {0.0, -0.5, 1.01, NAN_VALUE, INF_VALUE})
        EXPECT_THAT(failing([&](SeparationParameters &p) { p.resumeSpeedShare = bad; }),
                    HasSubstr("resumeSpeedShare (resume speed share) must be in (0, 1]"));
    SeparationParameters atTheLimit;
    atTheLimit.resumeSpeedShare = 1.0;
    EXPECT_NO_THROW(atTheLimit.validate("cell 3"));
}

TEST(SeparationMonitoring, BadArgumentsNameTheArgument)
{
    const SeparationParameters p = params();
    for (double bad : {-0.1, NAN_VALUE, INF_VALUE})
    {
        EXPECT_THAT(errorOf([&] { protectiveSeparationDistance(p, bad, 1.0, 0.1, 0.3, 0.15); }),
                    HasSubstr("humanSpeed (v_h)"));
        EXPECT_THAT(errorOf([&] { protectiveSeparationDistance(p, 1.6, bad, 0.1, 0.3, 0.15); }),
                    HasSubstr("robotSpeed (v_r)"));
        EXPECT_THAT(errorOf([&] { protectiveSeparationDistance(p, 1.6, 1.0, bad, 0.3, 0.15); }),
                    HasSubstr("reactionTime (T_r)"));
        EXPECT_THAT(errorOf([&] { protectiveSeparationDistance(p, 1.6, 1.0, 0.1, bad, 0.15); }),
                    HasSubstr("stoppingTime (T_s)"));
        EXPECT_THAT(errorOf([&] { protectiveSeparationDistance(p, 1.6, 1.0, 0.1, 0.3, bad); }),
                    HasSubstr("stoppingDistance (S_s)"));
        EXPECT_THAT(errorOf([&] { separationTerms(p, bad, 1.0, 0.1, 0.3, 0.15); }), HasSubstr("humanSpeed"));

        EXPECT_THAT(errorOf([&] { maxSpeedScaling(p, bad, 1.6, 1.0, 0.1, 0.3); }), HasSubstr("separation (d)"));
        EXPECT_THAT(errorOf([&] { maxSpeedScaling(p, 1.0, bad, 1.0, 0.1, 0.3); }), HasSubstr("humanSpeed (v_h)"));
        EXPECT_THAT(errorOf([&] { maxSpeedScaling(p, 1.0, 1.6, bad, 0.1, 0.3); }), HasSubstr("robotSpeed (v1)"));
        EXPECT_THAT(errorOf([&] { maxSpeedScaling(p, 1.0, 1.6, 1.0, bad, 0.3); }), HasSubstr("reactionTime (T_r)"));
        EXPECT_THAT(errorOf([&] { maxSpeedScaling(p, 1.0, 1.6, 1.0, 0.1, bad); }), HasSubstr("stoppingTime (T1)"));

        // Parameters that skipped validate() are refused too.
        SeparationParameters q = p;
        q.intrusionDistance = bad;
        EXPECT_THAT(errorOf([&] { protectiveSeparationDistance(q, 1.6, 1.0, 0.1, 0.3, 0.15); }),
                    HasSubstr("intrusionDistance"));
        EXPECT_THAT(errorOf([&] { maxSpeedScaling(q, 1.0, 1.6, 1.0, 0.1, 0.3); }), HasSubstr("intrusionDistance"));
    }
    // The function is named too.
    EXPECT_THAT(errorOf([&] { maxSpeedScaling(p, -1.0, 1.6, 1.0, 0.1, 0.3); }), HasSubstr("maxSpeedScaling"));
    EXPECT_THAT(errorOf([&] { protectiveSeparationDistance(p, -1.0, 1.0, 0.1, 0.3, 0.15); }),
                HasSubstr("protectiveSeparationDistance"));
}

namespace
{
/** A person: a standing sphere of radius 0.25 at \e centre (v_h is then SeparationParameters::humanSpeed, 1.6). */
collision::SceneSnapshotPtr personAt(const Eigen::Vector3d &centre)
{
    collision::Obstacle person{"person", robot::Shape::sphere(0.25), Eigen::Isometry3d(Eigen::Translation3d(centre))};
    person.human = true;
    return collision::SceneSnapshot::create({person});
}

/** The monitor of the cases below: params() (C + Z_d + Z_r = 0.2), v_h = 1.6, T_r = 0.1 s, a period of 0.05 s (the
    margin for the next assessment is (v_h + v1) 0.15 s); the braking time is T1 = 0.3 s. */
SeparationMonitor monitorOf(const robot::RobotModelPtr &model)
{
    return SeparationMonitor(collision::makeSpaceInformation(model, collision::SceneSnapshot::empty()).checker,
                             params(), 0.1, 0.05);
}

const double T1 = 0.3;

/** A point robot: a sphere of radius 0.1 whose configuration is its centre (joint velocity = its velocity). */
robot::RobotModelPtr pointRobot()
{
    return robot::RobotModel::makePointRobot(3, 0.1, {-5.0}, {5.0});
}

/** maxSpeedScaling()'s root worked out by hand: the largest s with a s^2 + b s + S_p(0) <= d, a = v1 T1 / 2,
    b = v_h T1 + v1 T_r, S_p(0) = v_h T_r + 0.2 (v_h = 1.6, T_r = 0.1, T1 = 0.3), capped at 1. */
double scalingByHand(double d, double v1)
{
    const double a = v1 * T1 / 2, b = 1.6 * T1 + v1 * 0.1, rest = 1.6 * 0.1 + 0.2;
    const double s = a > 0.0 ? (-b + std::sqrt(b * b + 4 * a * (d - rest))) / (2 * a) : (d - rest) / b;
    return std::min(1.0, s);
}
}  // namespace

TEST(SeparationMonitor, ALinkPassingThePersonIsNotSlowedForSpeedItDoesNotHaveTowardIt)
{
    // The robot at the origin moves at 1 m/s along y, across the line to the person (on the x axis). Person at
    // x = 1.65: d = 1.65 - 0.25 - 0.1 = 1.30, and the limit is taken at d - (v_h + 1) 0.15 = 0.91.
    const SeparationMonitor monitor = monitorOf(pointRobot());
    const Eigen::VectorXd q = Eigen::Vector3d::Zero(), across = Eigen::Vector3d::UnitY();
    const auto snapshot = personAt({1.65, 0.0, 0.0});
    const SeparationAssessment a = monitor.assess(q, across, 1.0, T1, *snapshot, 0.0, false);
    ASSERT_TRUE(a.monitored);
    EXPECT_NEAR(a.separation, 1.30, 1e-9);
    // Toward the person it does not move: S_p = S_h + C + Z_d + Z_r = 1.6 (0.1 + 0.3) + 0.2 = 0.84 <= 0.91.
    EXPECT_NEAR(a.required, 0.84, 1e-9);
    EXPECT_EQ(a.speedScaling, 1.0);
    EXPECT_FALSE(a.violated);
    EXPECT_FALSE(a.mustStop) << "1.30 >= 0.84 + (1.6 + 1) 0.15";
    // The fastest-point bound (the old rule) took v1 = 1 m/s: S_p(1) = 0.36 + 0.58 + 0.15 = 1.09, and the limit is
    // the root of 0.15 s^2 + 0.58 s + 0.36 = 0.91, s = 0.7878; at full speed it had to stop (1.30 < 1.09 + 0.39).
    const SeparationAssessment old =
        monitor.assess(q, across, 1.0, T1, *snapshot, 0.0, false, RobotSpeedRule::FASTEST_POINT);
    EXPECT_NEAR(old.required, 1.09, 1e-9);
    EXPECT_NEAR(old.speedScaling, scalingByHand(0.91, 1.0), 1e-9);
    EXPECT_NEAR(old.speedScaling, 0.7878, 1e-4);
    EXPECT_TRUE(old.mustStop);
    EXPECT_GT(a.speedScaling, old.speedScaling);

    // Nearer (x = 1.5, d = 1.15): the margin for the next assessment still counts the fastest point (the nearest
    // points may change before then): the limit is taken at 1.15 - (1.6 + 1) 0.15 = 0.76, 0.36 + 0.48 s = 0.76,
    // s = 5/6 (with a margin at the speed toward the person, (1.6 + 0) 0.15, it would be 1).
    const SeparationAssessment nearer = monitor.assess(q, across, 1.0, T1, *personAt({1.5, 0.0, 0.0}), 0.0, false);
    EXPECT_NEAR(nearer.speedScaling, 5.0 / 6.0, 1e-9);
}

TEST(SeparationMonitor, ALinkMovingStraightAtThePersonKeepsTheSeparationItKeptBefore)
{
    // At 1 m/s along x, straight at the person at x = 1.65 (d = 1.30): its speed toward the person is its whole
    // speed, and both rules agree. S_p = S_h + S_r + S_s + C + Z_d + Z_r = 1.6 (0.1 + 0.3) + 1 0.1 + 1 0.3 / 2 + 0.2
    // = 0.64 + 0.1 + 0.15 + 0.2 = 1.09; the limit is the root for d = 0.91, as above.
    const SeparationMonitor monitor = monitorOf(pointRobot());
    const Eigen::VectorXd q = Eigen::Vector3d::Zero(), toward = Eigen::Vector3d::UnitX();
    const auto snapshot = personAt({1.65, 0.0, 0.0});
    const SeparationAssessment a = monitor.assess(q, toward, 1.0, T1, *snapshot, 0.0, false);
    const SeparationAssessment old =
        monitor.assess(q, toward, 1.0, T1, *snapshot, 0.0, false, RobotSpeedRule::FASTEST_POINT);
    EXPECT_NEAR(a.required, 1.09, 1e-9);
    EXPECT_NEAR(a.speedScaling, scalingByHand(0.91, 1.0), 1e-9);
    EXPECT_NEAR(a.required, old.required, 1e-9);
    EXPECT_NEAR(a.speedScaling, old.speedScaling, 1e-9);
    EXPECT_TRUE(a.mustStop);
    // At half speed: S_p = 0.16 + 1.6 0.15 + 0.5 0.1 + 0.5 0.15 / 2 + 0.2 = 0.16 + 0.24 + 0.05 + 0.0375 + 0.2.
    EXPECT_NEAR(monitor.assess(q, toward, 0.5, T1, *snapshot, 0.0, false).required, 0.6875, 1e-9);
    // Obliquely, 0.6 of 1 m/s toward it: S_r = 0.06, S_s = 0.6 0.3 / 2 = 0.09, S_p = 0.64 + 0.06 + 0.09 + 0.2.
    EXPECT_NEAR(monitor.assess(q, Eigen::Vector3d(0.6, 0.8, 0.0), 1.0, T1, *snapshot, 0.0, false).required, 0.99, 1e-9);
}

TEST(SeparationMonitor, MovingAwayCountsNothingTowardSrAndSs)
{
    // Away from the person at 1 m/s: S_r = S_s = 0, S_p = S_h + C + Z_d + Z_r = 0.64 + 0.2, limit 1 (0.84 <= 0.91);
    // the person's travel S_h still counts.
    const SeparationMonitor monitor = monitorOf(pointRobot());
    const Eigen::VectorXd q = Eigen::Vector3d::Zero(), away = -Eigen::Vector3d::UnitX();
    const auto snapshot = personAt({1.65, 0.0, 0.0});
    const SeparationAssessment a = monitor.assess(q, away, 1.0, T1, *snapshot, 0.0, false);
    EXPECT_NEAR(a.required, 0.84, 1e-9);
    EXPECT_EQ(a.speedScaling, 1.0);
    const SeparationTerms terms = separationTerms(params(), 1.6, 0.0, 0.1, T1, 0.0);
    EXPECT_NEAR(a.required, terms.total, 1e-12);
    EXPECT_NEAR(monitor.assess(q, away, 1.0, T1, *snapshot, 0.0, false, RobotSpeedRule::FASTEST_POINT).required, 1.09,
                1e-9);
    // The fastest-point bound of the link itself is unchanged: |v| = 1.
    std::vector<double> speeds;
    monitor.linkSpeeds(q, away, speeds);
    ASSERT_EQ(speeds.size(), pointRobot()->getLinks().size());
    EXPECT_NEAR(*std::max_element(speeds.begin(), speeds.end()), 1.0, 1e-6);
    // Touching the person there is no direction: the whole speed counts (and even at rest the robot must stop).
    const SeparationAssessment touching = monitor.assess(q, away, 1.0, T1, *personAt({0.3, 0.0, 0.0}), 0.0, false);
    EXPECT_EQ(touching.separation, 0.0);
    EXPECT_NEAR(touching.required, 1.09, 1e-9);
    EXPECT_EQ(touching.speedScaling, 0.0);
}

TEST(SeparationMonitor, OfSeveralVelocitiesTheFastestTowardThePersonCounts)
{
    // The velocities a trajectory has over its look-ahead: across the line to the person (x = 1.65, d = 1.30) at
    // 1 m/s, then straight at them at 0.6 m/s. v_r is the larger speed toward them, 0.6: S_p = 0.64 + 0.06 + 0.6 0.3 /
    // 2 + 0.2 = 0.99; the margin to the next check counts the fastest point of either, 1 m/s. Away and across: 0.84.
    const SeparationMonitor monitor = monitorOf(pointRobot());
    const Eigen::VectorXd q = Eigen::Vector3d::Zero();
    const auto snapshot = personAt({1.65, 0.0, 0.0});
    const std::vector<Eigen::VectorXd> turning{Eigen::Vector3d::UnitY(), Eigen::Vector3d(0.6, 0.0, 0.0)};
    const SeparationAssessment a = monitor.assess(q, turning, 1.0, T1, *snapshot, 0.0, false);
    EXPECT_NEAR(a.required, 0.99, 1e-9);
    EXPECT_NEAR(a.required, monitor.assess(q, turning[1], 1.0, T1, *snapshot, 0.0, false).required, 1e-12);
    const std::vector<Eigen::VectorXd> leaving{Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX()};
    EXPECT_NEAR(monitor.assess(q, leaving, 1.0, T1, *snapshot, 0.0, false).required, 0.84, 1e-9);
    EXPECT_THAT(errorOf([&] { monitor.assess(q, std::vector<Eigen::VectorXd>{}, 1.0, T1, *snapshot, 0.0, false); }),
                HasSubstr("no robot velocity"));
}

TEST(SeparationMonitor, ATurningLinkCountsTheVelocityOfItsPointNearestThePerson)
{
    // One link of a planar arm, a capsule of radius 0.03 along x from the joint at the origin to x = 0.3, turning
    // about z at 1 rad/s; the person at (0.15, 0.6, 0). The nearest points are (0.15, 0.03, 0) on the link and
    // (0.15, 0.35, 0) on the person (d = 0.32); that point of the link moves with w x p = (-0.03, 0.15, 0), 0.15 m/s
    // toward the person (along y). S_p = 0.64 + 0.15 0.1 + 0.15 0.3 / 2 + 0.2 = 0.8775. The link's fastest point
    // (its far end, 0.33 from the joint) moves at 0.33 m/s, which |w| r bounds: the old rule's S_p is
    // 0.84 + |w| r (0.1 + 0.15).
    const auto arm = robot::RobotModel::makePlanarArm(1, 0.3, 0.03);
    const SeparationMonitor monitor = monitorOf(arm);
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(1), turning = Eigen::VectorXd::Ones(1);
    const auto snapshot = personAt({0.15, 0.6, 0.0});
    const SeparationAssessment a = monitor.assess(q, turning, 1.0, T1, *snapshot, 0.0, false);
    EXPECT_NEAR(a.separation, 0.32, 1e-6);
    EXPECT_EQ(arm->getLinks()[static_cast<std::size_t>(a.link)].name, "link1");
    EXPECT_NEAR(a.required, 0.8775, 1e-4);
    std::vector<double> speeds;
    monitor.linkSpeeds(q, turning, speeds);
    const double fastest = speeds[static_cast<std::size_t>(a.link)];
    EXPECT_GE(fastest, 0.33 - 1e-6) << "|w| r bounds the far end's speed";
    EXPECT_NEAR(monitor.assess(q, turning, 1.0, T1, *snapshot, 0.0, false, RobotSpeedRule::FASTEST_POINT).required,
                0.84 + fastest * (0.1 + T1 / 2), 1e-9);
    // Turning the other way it moves away from the person: S_p = 0.64 + 0.2.
    EXPECT_NEAR(monitor.assess(q, -turning, 1.0, T1, *snapshot, 0.0, false).required, 0.84, 1e-4);
}

TEST(SeparationMonitor, EachCollisionElementOfALinkCountsItsOwnSpeedTowardThePerson)
{
    // One link, moved by three prismatic joints (its velocity is the joint velocity), with two spheres of radius
    // 0.1: A at (0.4, 0, 0) and B at (2, -1.75, 0). The person at (2, 0, 0). Moving at 1 m/s along y, A passes
    // the person (d = 1.6 - 0.35 = 1.25, toward it 0: limit 1, as 0.84 <= 1.25 - 0.39) while B, farther
    // (d = 1.75 - 0.35 = 1.40), comes straight at it: S_p = 1.09 and the limit is the root of
    // 0.15 s^2 + 0.58 s + 0.36 = 1.40 - 0.39. Taking the link's nearest element alone would have given 1.
    const char *urdf = R"(<?xml version="1.0"?>
<robot name="two_spheres">
  <link name="base"/><link name="x"/><link name="y"/>
  <link name="body">
    <collision><origin xyz="0.4 0 0"/><geometry><sphere radius="0.1"/></geometry></collision>
    <collision><origin xyz="2 -1.75 0"/><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <joint name="jx" type="prismatic"><parent link="base"/><child link="x"/><axis xyz="1 0 0"/>
    <limit lower="-5" upper="5" velocity="1" effort="1"/></joint>
  <joint name="jy" type="prismatic"><parent link="x"/><child link="y"/><axis xyz="0 1 0"/>
    <limit lower="-5" upper="5" velocity="1" effort="1"/></joint>
  <joint name="jz" type="prismatic"><parent link="y"/><child link="body"/><axis xyz="0 0 1"/>
    <limit lower="-5" upper="5" velocity="1" effort="1"/></joint>
</robot>)";
    const SeparationMonitor monitor = monitorOf(robot::RobotModel::fromUrdfString(urdf));
    const Eigen::VectorXd q = Eigen::Vector3d::Zero(), along = Eigen::Vector3d::UnitY();
    const SeparationAssessment a = monitor.assess(q, along, 1.0, T1, *personAt({2.0, 0.0, 0.0}), 0.0, false);
    EXPECT_NEAR(a.separation, 1.25, 1e-9) << "the nearer sphere";
    EXPECT_NEAR(a.required, 1.09, 1e-9) << "the sphere that limits the speed";
    EXPECT_NEAR(a.speedScaling, scalingByHand(1.40 - 0.39, 1.0), 1e-9);
    EXPECT_NEAR(a.speedScaling, 0.9076, 1e-4);
}
