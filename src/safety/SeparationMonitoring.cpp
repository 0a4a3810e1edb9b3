// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/safety/SeparationMonitoring.h"

#include "ompl_replan/Exception.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ompl_replan::safety
{
namespace
{
std::string number(double value)
{
    std::ostringstream out;
    out << value;
    return out.str();
}

/** A field of SeparationParameters or an argument of the functions below: finite and >= 0 (> 0 with \e positive). */
void require(double value, bool positive, const std::string &context, const char *name, const char *symbol,
             const char *unit)
{
    if (std::isfinite(value) && (positive ? value > 0.0 : value >= 0.0))
        return;
    throw Exception(context + ": " + name + " (" + symbol + ") must be " +
                    (positive ? "in (0, inf) " : "in [0, inf) ") + unit + " (got " + number(value) + ")");
}

/** The arguments both the distance and the scaling take (\e robot and \e stop: the symbols of the robot's speed and
    stopping time in that function). */
void requireArguments(const char *function, double humanSpeed, double robotSpeed, double reactionTime,
                      double stoppingTime, const char *robot, const char *stop)
{
    require(humanSpeed, false, function, "humanSpeed", "v_h", "m/s");
    require(robotSpeed, false, function, "robotSpeed", robot, "m/s");
    require(reactionTime, false, function, "reactionTime", "T_r", "s");
    require(stoppingTime, false, function, "stoppingTime", stop, "s");
}

/** Refuses C, Z_d or Z_r when one is negative or not finite (parameters that were not validated). */
void requireConstantTerms(const SeparationParameters &p, const char *function)
{
    const std::string context = std::string(function) + ": SeparationParameters";
    require(p.intrusionDistance, false, context, "intrusionDistance", "C", "m");
    require(p.humanPositionUncertainty, false, context, "humanPositionUncertainty", "Z_d", "m");
    require(p.robotPositionUncertainty, false, context, "robotPositionUncertainty", "Z_r", "m");
}

/** The terms, unchecked. maxSpeedScaling() evaluates S_p through this too, so that its answer keeps to
    protectiveSeparationDistance() to the last bit. */
SeparationTerms terms(const SeparationParameters &p, double humanSpeed, double robotSpeed, double reactionTime,
                      double stoppingTime, double stoppingDistance)
{
    SeparationTerms t;
    t.humanTravel = humanSpeed * (reactionTime + stoppingTime);
    t.robotReactionTravel = robotSpeed * reactionTime;
    t.robotStoppingDistance = stoppingDistance;
    t.intrusionDistance = p.intrusionDistance;
    t.humanPositionUncertainty = p.humanPositionUncertainty;
    t.robotPositionUncertainty = p.robotPositionUncertainty;
    t.total = t.humanTravel + t.robotReactionTravel + t.robotStoppingDistance + t.intrusionDistance +
              t.humanPositionUncertainty + t.robotPositionUncertainty;
    return t;
}
}  // namespace

double SeparationParameters::effectiveHumanSpeed(std::optional<double> measured) const
{
    if (!measured)
        return humanSpeed;
    if (!std::isfinite(*measured))
        throw Exception("SeparationParameters::effectiveHumanSpeed: the measured speed must be finite (got " +
                        number(*measured) + ")");
    return useMeasuredHumanSpeed ? std::max(*measured, 0.0) : std::max(*measured, humanSpeed);
}

void SeparationParameters::validate(const std::string &context) const
{
    const std::string prefix = context + ": SeparationParameters";
    require(humanSpeed, true, prefix, "humanSpeed", "v_h", "m/s");
    if (!std::isfinite(reactionTime))
        throw Exception(prefix +
                        ": reactionTime (T_r) must be finite, in [0, inf) s or negative for the derived "
                        "reaction time (got " +
                        number(reactionTime) + ")");
    require(intrusionDistance, false, prefix, "intrusionDistance", "C", "m");
    require(humanPositionUncertainty, false, prefix, "humanPositionUncertainty", "Z_d", "m");
    require(robotPositionUncertainty, false, prefix, "robotPositionUncertainty", "Z_r", "m");
    require(resumeHysteresis, false, prefix, "resumeHysteresis", "resume hysteresis", "m");
    if (!(resumeSpeedShare > 0.0 && resumeSpeedShare <= 1.0))
        throw Exception(prefix + ": resumeSpeedShare (resume speed share) must be in (0, 1] (got " +
                        number(resumeSpeedShare) + ")");
}

SeparationTerms separationTerms(const SeparationParameters &p, double humanSpeed, double robotSpeed,
                                double reactionTime, double stoppingTime, double stoppingDistance)
{
    const char *function = "safety::protectiveSeparationDistance";
    requireArguments(function, humanSpeed, robotSpeed, reactionTime, stoppingTime, "v_r", "T_s");
    require(stoppingDistance, false, function, "stoppingDistance", "S_s", "m");
    requireConstantTerms(p, function);
    return terms(p, humanSpeed, robotSpeed, reactionTime, stoppingTime, stoppingDistance);
}

double protectiveSeparationDistance(const SeparationParameters &p, double humanSpeed, double robotSpeed,
                                    double reactionTime, double stoppingTime, double stoppingDistance)
{
    return separationTerms(p, humanSpeed, robotSpeed, reactionTime, stoppingTime, stoppingDistance).total;
}

double resumeSeparation(const SeparationParameters &p, double humanSpeed, double reactionTime)
{
    require(p.resumeHysteresis, false, "safety::resumeSeparation: SeparationParameters", "resumeHysteresis",
            "resume hysteresis", "m");
    return protectiveSeparationDistance(p, humanSpeed, 0.0, reactionTime, 0.0, 0.0) + p.resumeHysteresis;
}

double maxSpeedScaling(const SeparationParameters &p, double separation, double humanSpeed, double robotSpeed,
                       double reactionTime, double stoppingTime, bool stopped)
{
    const char *function = "safety::maxSpeedScaling";
    require(separation, false, function, "separation", "d", "m");
    requireArguments(function, humanSpeed, robotSpeed, reactionTime, stoppingTime, "v1", "T1");
    requireConstantTerms(p, function);
    require(p.resumeHysteresis, false, std::string(function) + ": SeparationParameters", "resumeHysteresis",
            "resume hysteresis", "m");

    // S_p(s) at scaling s: speed s v1, stopping time s T1, stopping distance s v1 s T1 / 2 (constant deceleration).
    const auto sp = [&](double s)
    {
        const double v = s * robotSpeed;
        const double t = s * stoppingTime;
        return terms(p, humanSpeed, v, reactionTime, t, 0.5 * v * t).total;
    };
    const double minimum = sp(0.0);  // v_h T_r + C + Z_d + Z_r
    if (separation < minimum)
        return 0.0;  // even holding still (s = 0) is too close
    if (stopped && separation < resumeSeparation(p, humanSpeed, reactionTime))
        return 0.0;
    if (sp(1.0) <= separation)
        return 1.0;
    // Here S_p(0) <= d < S_p(1). S_p(s) - d = a s^2 + b s - m with a, b >= 0 (so S_p grows with s) and a + b > 0
    // (S_p(1) > S_p(0)); m = d - S_p(0) >= 0. The positive root in the form 2m / (b + sqrt(b^2 + 4am)) has no
    // cancellation and no division by a (a = 0, i.e. v1 = 0 or T1 = 0: s = m / b), and its denominator is positive.
    const double a = 0.5 * robotSpeed * stoppingTime;
    const double b = humanSpeed * stoppingTime + robotSpeed * reactionTime;
    const double m = separation - minimum;
    if (!(m > 0.0))
        return 0.0;  // at S_p(0) exactly: s = 0 is the only one that keeps to it
    double s = std::min(1.0, 2.0 * m / (b + std::sqrt(b * b + 4.0 * a * m)));
    // Rounding may put S_p(s) an ulp or two of d above d (the ulps of the constant terms, far larger than those of
    // s): step back by twice the excess over the slope b + 2as (> 0), until it keeps to d.
    for (int i = 0; i < 32 && s > 0.0 && sp(s) > separation; ++i)
        s = std::max(0.0, std::min(std::nextafter(s, 0.0), s - 2.0 * (sp(s) - separation) / (b + 2.0 * a * s)));
    return sp(s) <= separation ? s : 0.0;
}

double speedToward(const Eigen::Vector3d &velocity, const Eigen::Vector3d &towardPerson)
{
    const double length = towardPerson.norm();
    // Below this the direction is lost in rounding (1 nm): count the whole speed, the worst case.
    if (!(length > 1e-9))
        return length >= 0.0 ? velocity.norm() : length;  // length is NaN when towardPerson is not finite
    return std::max(velocity.dot(towardPerson) / length, 0.0);
}
}  // namespace ompl_replan::safety
