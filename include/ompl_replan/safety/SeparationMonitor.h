// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_SAFETY_SEPARATION_MONITOR_
#define OMPL_REPLAN_SAFETY_SEPARATION_MONITOR_

#include "ompl_replan/collision/FCLStateValidityChecker.h"
#include "ompl_replan/collision/SceneSnapshot.h"
#include "ompl_replan/safety/SeparationMonitoring.h"

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace ompl_replan::safety
{
/** \brief What SeparationMonitor::assess() found for one robot state. */
struct SeparationAssessment
{
    /** Whether the snapshot holds a person (Obstacle::human). */
    bool peoplePresent{false};
    /** Whether any obstacle was monitored (a person, or a moving obstacle when the monitor's scope takes them).
        Without one every field below keeps its default. */
    bool monitored{false};
    /** Smallest distance between a robot link and a monitored obstacle (m), less how far it may have moved since
        its pose was taken; +inf without one. */
    double separation{std::numeric_limits<double>::infinity()};
    /** The protective separation distance S_p of the link and obstacle that limit the speed most, at the current
        speed (m). */
    double required{0.0};
    /** The largest speed scaling in [0, 1] at which every link keeps S_p from every monitored obstacle
        (maxSpeedScaling()). */
    double speedScaling{1.0};
    /** Whether some link is closer to some monitored obstacle than S_p at the current speed. */
    bool violated{false};
    /** Whether some link would be closer than S_p before a stop decided at the next assessment could begin (the
        obstacle and the link closing in at their speeds for one period and the reaction time): the robot must
        start its protective stop now. */
    bool mustStop{false};
    /** The obstacle (a person or a moving obstacle) and the link that limit the speed most (empty and -1 without
        one). */
    std::string obstacle;
    int link{-1};
};

/** \brief Which obstacles a SeparationMonitor keeps the protective separation from. */
enum class SeparationScope
{
    /** Obstacles marked human, with the parameters of ISO/TS 15066 (SeparationParameters). */
    PEOPLE,
    /** People as above, and every other moving obstacle (collision::Obstacle::isMoving()) with the same formula
        for a machine or object: v_h is the obstacle's measured speed (|v| + |w| r, r its bounding radius) plus the
        snapshot's prediction margin rate (collision::PredictionOptions::marginRate), without the walking-speed
        floor; C = 0 (an object has no arm to reach past its sensed shape); Z_d is the prediction margin
        (collision::PredictionOptions::margin). The robot can then always stop before such an obstacle reaches it
        if it keeps to that speed, whichever way it turns or bounces, which a constant-velocity prediction alone
        cannot promise. */
    PEOPLE_AND_MOVING_OBSTACLES
};

/** \brief Which speed of a link SeparationMonitor::assess() takes for v_r, the robot's speed toward an obstacle in
    S_r and S_s. */
enum class RobotSpeedRule
{
    /** The speed toward the obstacle (ISO/TS 15066 5.5.4: in the direction of the operator): the velocity of the
        link's material point nearest to the obstacle, v + w x (p - o), along the vector from that point to the
        obstacle's nearest point (speedToward(): 0 when it moves away). Where there is no direction (the two touch)
        or the checker gives no points (collision::LinkProximity::hasPoints), the fastest point's speed. For a
        velocity that is the robot's own: the one it moves with, or will move with along its trajectory. */
    TOWARD_OBSTACLE,
    /** The speed of the link's fastest point, |v| + |w| r, a bound on its speed toward the obstacle in any
        direction. For a velocity that does not say where the robot will go: a stand-in for a motion not known yet
        (a bound on the joint velocities, say). */
    FASTEST_POINT
};

/** \brief Speed and separation monitoring for a robot among people (ISO/TS 15066, 5.5.4; docs/safety.md), and
    optionally among every moving obstacle (SeparationScope).

    For every collision element of every link and every person of a snapshot it takes the distance between the
    element and the person's shape and their closest points (FCL; collision::FCLStateValidityChecker::
    linkProximities()), the robot's speed toward the person there (RobotSpeedRule::TOWARD_OBSTACLE: the velocity of
    the link's point nearest to the person along the direction to the person's nearest point, 0 when it moves away,
    the fastest point's |v| + |w| r where there is no direction), the person's speed
    (SeparationParameters::effectiveHumanSpeed() of the obstacle's measured speed, when it moves) and the robot's
    braking time, and applies protectiveSeparationDistance() and maxSpeedScaling() to them. The speed toward the
    person counts in S_r and S_s; what the person and the link may close before the next assessment can act
    (SeparationAssessment::mustStop, and the margin the limit keeps for it) counts the fastest point's speed, since
    the nearest points may change meanwhile (docs/safety.md). The distance is shortened by v_h times the age of the
    person's pose (the time since its stamp), since the person may have come closer meanwhile.

    Thread-safe (const). Its buffers are per thread: after the first call in a thread a call allocates nothing of
    its own (the obstacle's id copied into SeparationAssessment::obstacle may allocate when it is longer than the
    string's inline capacity, and FCL's libccd GJK allocates for primitive pairs without a closed form): for check
    cycles, not for the execution step. */
class SeparationMonitor
{
public:
    /** \brief \e checker gives the robot's link geometry; \e reactionTime is T_r (s), with the parameters' own
        value taking precedence (SeparationParameters::effectiveReactionTime()); \e period is the time between two
        assessments (s, >= 0), for SeparationAssessment::mustStop; \e scope says which obstacles are monitored.
        Throws ompl_replan::Exception for bad parameters or a negative or non-finite reaction time. */
    SeparationMonitor(collision::FCLStateValidityCheckerConstPtr checker, const SeparationParameters &parameters,
                      double reactionTime, double period = 0.0, SeparationScope scope = SeparationScope::PEOPLE);

    /** \brief The robot at \e q moves with joint velocity \e unitVelocity times \e scaling (\e unitVelocity: the
        velocity of its trajectory at speed scaling 1) and, braking from scaling 1, stops in \e unitStoppingTime
        (s). The monitored obstacles (the scope's) are those of \e snapshot, at their pose there, aged by
        \e time - their stamp. \e stopped: the robot is held stopped for them (the resume hysteresis applies).
        \e rule: which speed of a link counts toward an obstacle in S_r and S_s (FASTEST_POINT when
        \e unitVelocity is not the direction the robot will move in). */
    SeparationAssessment assess(const Eigen::VectorXd &q, const Eigen::VectorXd &unitVelocity, double scaling,
                                double unitStoppingTime, const collision::SceneSnapshot &snapshot, double time,
                                bool stopped, RobotSpeedRule rule = RobotSpeedRule::TOWARD_OBSTACLE) const;
    /** \brief As above for a robot that may move with any of the joint velocities \e unitVelocities (at speed
        scaling 1; for instance those its trajectory reaches before a stop decided now could take effect, which
        may point elsewhere than the present one): for each collision element and obstacle, v_r is the largest of
        their speeds toward it, and the fastest point's speed the largest of theirs. At least one velocity. */
    SeparationAssessment assess(const Eigen::VectorXd &q, const std::vector<Eigen::VectorXd> &unitVelocities,
                                double scaling, double unitStoppingTime, const collision::SceneSnapshot &snapshot,
                                double time, bool stopped, RobotSpeedRule rule = RobotSpeedRule::TOWARD_OBSTACLE) const;

    const SeparationParameters &getParameters() const
    {
        return parameters_;
    }
    /** \brief T_r (s). */
    double getReactionTime() const
    {
        return reactionTime_;
    }
    /** \brief Whether assess() has anything to monitor in \e snapshot. */
    bool monitors(const collision::SceneSnapshot &snapshot) const
    {
        return snapshot.hasPeople() || (scope_ == SeparationScope::PEOPLE_AND_MOVING_OBSTACLES &&
                                        snapshot.hasMovingObstacles());
    }

    /** \brief Per link of the model, a bound on the speed of its points at \e q when the joints move with
        \e velocity: |v| + |w| r (v, w: the link frame's velocities, r: RobotModel link radius as
        collision::FCLStateValidityChecker::getLinkRadii() gives it). \e out is resized to the number of links;
        after the first call in a thread nothing is allocated. */
    void linkSpeeds(const Eigen::VectorXd &q, const Eigen::VectorXd &velocity, std::vector<double> &out) const;

private:
    collision::FCLStateValidityCheckerConstPtr checker_;
    SeparationParameters parameters_;
    double reactionTime_;
    double period_;
    SeparationScope scope_;
};
}  // namespace ompl_replan::safety

#endif
