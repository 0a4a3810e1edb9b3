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
    /** Whether the snapshot holds a person (Obstacle::human). Without one every other field keeps its default. */
    bool peoplePresent{false};
    /** Smallest distance between a robot link and a person (m), less how far the person may have walked since
        the pose was taken; +inf without people. */
    double separation{std::numeric_limits<double>::infinity()};
    /** The protective separation distance S_p of the link and person that limit the speed most, at the current
        speed (m). */
    double required{0.0};
    /** The largest speed scaling in [0, 1] at which every link keeps S_p from every person (maxSpeedScaling()). */
    double speedScaling{1.0};
    /** Whether some link is closer to some person than S_p at the current speed. */
    bool violated{false};
    /** Whether some link would be closer than S_p before a stop decided at the next assessment could begin (the
        person and the link closing in at their speeds for one period and the reaction time): the robot must start
        its protective stop now. */
    bool mustStop{false};
    /** The person and the link that limit the speed most (empty and -1 without people). */
    std::string person;
    int link{-1};
};

/** \brief Speed and separation monitoring for a robot among people (ISO/TS 15066, 5.5.4; docs/safety.md).

    For every link and every person of a snapshot it takes the distance between the link's collision geometry and
    the person's shape (FCL), the speed of the link's fastest point (|v| + |w| r, a bound on its speed toward the
    person in any direction), the person's speed (SeparationParameters::effectiveHumanSpeed() of the obstacle's
    measured speed, when it moves) and the robot's braking time, and applies protectiveSeparationDistance() and
    maxSpeedScaling() to them. The distance is shortened by v_h times the age of the person's pose (the time since
    its stamp), since the person may have come closer meanwhile.

    Thread-safe (const); each call allocates a little (one snapshot per person): for check cycles, not for the
    execution step. */
class SeparationMonitor
{
public:
    /** \brief \e checker gives the robot's link geometry; \e reactionTime is T_r (s), with the parameters' own
        value taking precedence (SeparationParameters::effectiveReactionTime()); \e period is the time between two
        assessments (s, >= 0), for SeparationAssessment::mustStop. Throws ompl_replan::Exception for
        bad parameters or a negative or non-finite reaction time. */
    SeparationMonitor(collision::FCLStateValidityCheckerConstPtr checker, const SeparationParameters &parameters,
                      double reactionTime, double period = 0.0);

    /** \brief The robot at \e q moves with joint velocity \e unitVelocity times \e scaling (\e unitVelocity: the
        velocity of its trajectory at speed scaling 1) and, braking from scaling 1, stops in \e unitStoppingTime
        (s). The people are the obstacles of \e snapshot marked human, at their pose there, aged by
        \e time - their stamp. \e stopped: the robot is held stopped for people (the resume hysteresis applies). */
    SeparationAssessment assess(const Eigen::VectorXd &q, const Eigen::VectorXd &unitVelocity, double scaling,
                                double unitStoppingTime, const collision::SceneSnapshot &snapshot, double time,
                                bool stopped) const;

    const SeparationParameters &getParameters() const
    {
        return parameters_;
    }
    /** \brief T_r (s). */
    double getReactionTime() const
    {
        return reactionTime_;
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
};
}  // namespace ompl_replan::safety

#endif
