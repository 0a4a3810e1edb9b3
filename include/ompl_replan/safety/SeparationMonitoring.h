// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_SAFETY_SEPARATION_MONITORING_
#define OMPL_REPLAN_SAFETY_SEPARATION_MONITORING_

#include <Eigen/Core>

#include <optional>
#include <string>

/** \brief Speed and separation monitoring (SSM) after ISO/TS 15066:2016, clause 5.5.4: the protective separation
    distance and the largest speed scaling that keeps to it. Plain functions on plain structs; see
    \ref speed_separation_monitoring "Speed and separation monitoring".

    @par External documentation
    J. A. Marvel and R. Norcross, Implementing speed and separation monitoring in collaborative robot workcells,
    Robotics and Computer-Integrated Manufacturing 44 (2017) 144-155,
    <a href="https://doi.org/10.1016/j.rcim.2016.08.001">DOI: 10.1016/j.rcim.2016.08.001</a> */
namespace ompl_replan::safety
{
/** \brief The fixed quantities of the protective separation distance (ISO/TS 15066, 5.5.4.2.3), in SI units
    (m, s, m/s). The defaults are a starting point, not a risk assessment: the integrator of the cell takes them from
    the sensor's and the robot's data and from ISO 13855. validate() says what is wrong. */
struct SeparationParameters
{
    /** \brief v_h (m/s): the speed of the person toward the robot. Default 1.6 m/s, the walking speed K of
        ISO 13855 (1600 mm/s where the minimum distance exceeds 500 mm, 2000 mm/s below).

        Used when no speed is measured, and otherwise as a floor (effectiveHumanSpeed()): a measured speed above it
        is used as measured, one below it only when useMeasuredHumanSpeed is set. Must be positive. */
    double humanSpeed{1.6};
    /** \brief Allow a measured speed of the person below humanSpeed (down to 0 for a person standing still or
        walking away). Default false: a measured speed can only raise v_h. Set it only when the sensing system's
        speed measurement is part of the safety function (ISO/TS 15066, 5.5.4.2.3 allows v_h from the measured
        speed); otherwise a tracking error would shrink the separation the robot keeps. */
    bool useMeasuredHumanSpeed{false};
    /** \brief T_r (s): the robot system's reaction time, from the person's position being sensed to the robot
        starting to brake (sensor latency, processing, the controller's reaction). Negative (the default): derived
        from the manager's rates, which the caller passes to effectiveReactionTime(). */
    double reactionTime{-1.0};
    /** \brief C (m): the intrusion distance of ISO 13855, how far a body part can reach past the sensed boundary of
        the person toward the robot before it is detected. Default 0.1 m: ISO 13855 gives C = 8 (d - 14) mm for an
        electro-sensitive protective device of detection capability d <= 40 mm, and 0.1 m is that value for
        d = 26.5 mm, i.e. a sensor that resolves a hand. A sensor that detects only the body (d > 40 mm) needs
        C = 0.85 m (the reach of an arm) and a horizontal field at height H needs C = 1.2 m - 0.4 H (at least
        0.85 m): set it from the sensor actually used. Zero or positive. */
    double intrusionDistance{0.1};
    /** \brief Z_d (m): the position uncertainty of the person, the measurement error of the sensing system (from its
        data sheet). Default 0.05 m, typical of depth cameras and laser scanners at a few metres. Zero or
        positive. */
    double humanPositionUncertainty{0.05};
    /** \brief Z_r (m): the position uncertainty of the robot, the error of its measured position (encoders and
        kinematic calibration) plus how far its collision model may be inside the real robot. Default 0.01 m. Zero
        or positive. */
    double robotPositionUncertainty{0.01};
    /** \brief Resume hysteresis (m, not a term of the standard): once the speed limit has fallen to 0 (the robot
        holds, ISO/TS 15066 5.5.4.1), the motion resumes only when the separation exceeds the minimum
        v_h T_r + C + Z_d + Z_r by this much, so that sensor noise at that boundary does not make the robot start
        and stop repeatedly. Default 0.05 m (the default Z_d). Zero or positive. */
    double resumeHysteresis{0.05};
    /** \brief Resume speed share (not a term of the standard): a robot that stopped for a person resumes at most at
        this share of the speed scaling the separation allows, so that the limit can fall a little (the person coming
        closer) before the robot has to stop again; at the limit itself the next check would stop it at once. Default
        0.8. In (0, 1]. */
    double resumeSpeedShare{0.8};

    /** \brief T_r with the default applied: reactionTime when it is zero or positive, else \e derived (the reaction
        time the caller derives from its rates, e.g. one perception period plus one check period plus one
        execution cycle). */
    double effectiveReactionTime(double derived) const
    {
        return reactionTime < 0.0 ? derived : reactionTime;
    }
    /** \brief v_h with the rule of humanSpeed applied to \e measured, the person's measured speed toward the robot
        (m/s; negative: walking away): humanSpeed when nothing is measured; max(measured, humanSpeed) by default;
        max(measured, 0) with useMeasuredHumanSpeed. Throws ompl_replan::Exception for a non-finite \e measured. */
    double effectiveHumanSpeed(std::optional<double> measured = std::nullopt) const;
    /** \brief Throws ompl_replan::Exception naming the first field that is negative (where it may not be), zero
        where it must be positive, or not finite, with its allowed range; \e context (e.g. "manager settings")
        starts the message. */
    void validate(const std::string &context) const;
};

/** \brief The terms of the protective separation distance S_p (ISO/TS 15066, 5.5.4.2.3), each in m, so that
    callers and tests can show them. */
struct SeparationTerms
{
    /** \brief S_h = v_h (T_r + T_s): how far the person moves toward the robot while the robot reacts and stops. */
    double humanTravel{0.0};
    /** \brief S_r = v_r T_r: how far the robot moves toward the person during its reaction time. */
    double robotReactionTravel{0.0};
    /** \brief S_s: how far the robot moves toward the person while it brakes to a stop. */
    double robotStoppingDistance{0.0};
    /** \brief C: the intrusion distance. */
    double intrusionDistance{0.0};
    /** \brief Z_d: the position uncertainty of the person. */
    double humanPositionUncertainty{0.0};
    /** \brief Z_r: the position uncertainty of the robot. */
    double robotPositionUncertainty{0.0};
    /** \brief S_p = S_h + S_r + S_s + C + Z_d + Z_r. */
    double total{0.0};
};

/** \brief The terms of the protective separation distance S_p(t0) = S_h + S_r + S_s + C + Z_d + Z_r of
    ISO/TS 15066 (5.5.4.2.3), every term from the arguments and \e p (C, Z_d, Z_r).

    \param p the fixed quantities (C, Z_d, Z_r; validate() them once at setup)
    \param humanSpeed v_h (m/s), the person's speed toward the robot, as SeparationParameters::effectiveHumanSpeed()
           gives it
    \param robotSpeed v_r (m/s), the robot's speed toward the person (speedToward())
    \param reactionTime T_r (s), SeparationParameters::effectiveReactionTime()
    \param stoppingTime T_s (s), the time the robot needs to brake to a stop from robotSpeed
    \param stoppingDistance S_s (m), the distance the robot travels toward the person while it brakes (v_r T_s / 2
           for a constant deceleration)

    Throws ompl_replan::Exception naming the argument when one is negative or not finite. */
SeparationTerms separationTerms(const SeparationParameters &p, double humanSpeed, double robotSpeed,
                                double reactionTime, double stoppingTime, double stoppingDistance);

/** \brief S_p (m), the total of separationTerms() with the same arguments: the distance the robot must keep from the
    person, below which it has to stop (ISO/TS 15066, 5.5.4.2.3). */
double protectiveSeparationDistance(const SeparationParameters &p, double humanSpeed, double robotSpeed,
                                    double reactionTime, double stoppingTime, double stoppingDistance);

/** \brief The separation (m) a robot held for a person needs before it may move again: S_p at rest,
    v_h T_r + C + Z_d + Z_r, plus SeparationParameters::resumeHysteresis (see maxSpeedScaling()'s \e stopped). Throws
    ompl_replan::Exception naming the argument when one is negative or not finite. */
double resumeSeparation(const SeparationParameters &p, double humanSpeed, double reactionTime);

/** \brief The largest speed scaling s in [0, 1] with S_p(s) <= \e separation, for a motion scaled as a whole by s.

    At scaling s the robot's speed toward the person is s v1 and, braking at constant deceleration, its stopping
    time is s T1 and its stopping distance s v1 s T1 / 2, so
    S_p(s) = v_h (T_r + s T1) + s v1 T_r + s^2 v1 T1 / 2 + C + Z_d + Z_r, which grows with s. The result is the
    root of that quadratic (computed without cancellation, and without dividing by zero when v1 or T1 is 0), then
    stepped down where rounding put S_p above \e separation, so that protectiveSeparationDistance() at the returned
    scaling never exceeds \e separation, not even by an ulp. It is 0 when even s = 0 violates it
    (\e separation < v_h T_r + C + Z_d + Z_r: the robot must stop), 1 when s = 1 keeps to it.

    \param p the fixed quantities (C, Z_d, Z_r, the resume hysteresis)
    \param separation d (m), the measured distance between the robot and the person (>= 0)
    \param humanSpeed v_h (m/s), SeparationParameters::effectiveHumanSpeed()
    \param robotSpeed v1 (m/s), the robot's speed toward the person at scaling 1 (speedToward(); 0 when it moves
           away: the person's travel during the robot's stop still counts)
    \param reactionTime T_r (s), SeparationParameters::effectiveReactionTime()
    \param stoppingTime T1 (s), the robot's braking time at scaling 1
    \param stopped true when the previous limit was 0 (the robot holds): then the result stays 0 until
           \e separation >= v_h T_r + C + Z_d + Z_r + SeparationParameters::resumeHysteresis

    Throws ompl_replan::Exception naming the argument when one is negative or not finite. */
double maxSpeedScaling(const SeparationParameters &p, double separation, double humanSpeed, double robotSpeed,
                       double reactionTime, double stoppingTime, bool stopped = false);

/** \brief v_r (m/s), the speed of a robot point toward the person: the component of \e velocity (the point's linear
    velocity) along \e towardPerson (the vector from that point to the person; any length), or 0 when the point
    moves away (a negative component does not count toward S_r and S_s). When \e towardPerson is zero (or too
    short to give a direction) the whole speed |velocity| counts. Allocation-free and without exceptions: a
    non-finite input gives a non-finite result, which the functions above refuse. */
double speedToward(const Eigen::Vector3d &velocity, const Eigen::Vector3d &towardPerson);
}  // namespace ompl_replan::safety

#endif
