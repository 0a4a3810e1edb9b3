// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_PATH_CHECK_
#define OMPL_REPLAN_MANAGER_PATH_CHECK_

#include "PlanExchange.h"
#include "Reporter.h"
#include "SharedBlock.h"
#include "Validation.h"

#include "ompl_replan/collision/Scene.h"
#include "ompl_replan/manager/ManagerSettings.h"
#include "ompl_replan/safety/SeparationMonitor.h"

#include <optional>

namespace ompl_replan::manager::detail
{
/** The scene check (100 Hz): the rest of the path the robot follows, against the latest snapshot. It withdraws a
    pending plan that a newer snapshot blocks, publishes what it found (projection, per-edge costs, first blocked
    abscissa) for the replan step, and decides when the robot must brake and when it may resume. */
class PathCheck
{
public:
    PathCheck(const ManagerSettings &settings, const Validation &validation, PlanExchange &plans, Reporter &reporter,
              SafetyLimit &safety);

    /** Speed and separation monitoring from now on, with the robot's link geometry from \e checker: each check
        limits the speed scaling so that every link keeps the protective separation distance from every person,
        and brakes to a protective stop when one would be closer than that before the next check could stop the
        robot; a robot stopped for people resumes when some speed keeps it. */
    void enableSeparationMonitoring(collision::FCLStateValidityCheckerConstPtr checker);

    /** One check of the active plan (or of the pending one, if the robot switches to it meanwhile) on the latest
        snapshot of \e scene, the robot where \e robotState says. */
    void step(double time, const collision::Scene &scene, const RobotStateChannel &robotState);

    /** The last check result (any thread), null before the first check. */
    CheckResultPtr latest() const
    {
        return std::atomic_load(&latest_);
    }

    /** What \e plan's path looks like on \e snapshot with the robot in \e state (no side effect but the
        projection hint, kept per path version). */
    std::shared_ptr<CheckResult> inspect(const Plan &plan, const collision::SceneSnapshotPtr &snapshot,
                                         const ExecutionState &state);
    /** Whether the robot on \e plan must brake now for the obstruction in \e check: braking one check period after
        the switch instant \e tauSwitch would not stop before it, or the states that braking would command collide. */
    bool mustBrake(const Plan &plan, const CheckResult &check, double tauSwitch, double scaling) const;

private:
    /** The prediction of \e snapshot for a check at \e time (the previous one while it serves). */
    std::shared_ptr<const collision::PredictedScene> predicted(const collision::SceneSnapshotPtr &snapshot,
                                                               double time);
    /** Withdraws the pending plan when \e scene, newer than the one it was timed on, blocks it; returns the plan
        to check (the pending one if the execution step switched to it meanwhile). */
    PlanPtr withdrawBlockedPending(PlanPtr plan, const collision::PredictedScene &scene, const Timing &now,
                                   double time);
    /** The unit-scaling velocities \e plan has from the robot's instant in \e state over the look-ahead (the longest
        a stop decided now or at the next checks could take to act, and a little more), into velocities_, and the
        longest braking time from them. A brake stands in for the motion that would resume from where it stops. */
    void motionAhead(const Plan &plan, const ExecutionState &state, double &stoppingTime);
    /** Limits the speed for the people (and moving obstacles, ManagerSettings::separationFromMovingObstacles) in
        \e check's snapshot; the separation when the robot must stop for one. */
    std::optional<double> monitorSeparation(const PlanPtr &plan, const CheckResult &check, const ExecutionState &state);
    /** Brakes or resumes as \e check and the separation monitoring require. */
    void actOn(double time, const PlanPtr &plan, const CheckResult &check, const ExecutionState &state,
               std::optional<double> separationStop);
    /** A plan of \e kind on \e plan's path that starts from its state at \e tauSwitch (trajectory still to set). */
    std::shared_ptr<Plan> followUp(const Plan &plan, Plan::Kind kind, double tauSwitch);
    void brake(double time, const PlanPtr &plan, const CheckResult &check, double tauSwitch);
    void resume(const PlanPtr &plan, const CheckResult &check, const ExecutionState &state, double tauSwitch);
    /** A resume of brake \e plan from its state at \e tauSwitch at \e scaling, timed on \e check's prediction; null
        when the robot is still too fast for that scaling or no timing is free. */
    std::shared_ptr<Plan> resumePlan(const Plan &plan, const CheckResult &check, double tauSwitch, double scaling);
    /** The scaling the separation monitoring leaves \e resume on \e check's snapshot at manager time \e time,
        SeparationParameters::resumeSpeedShare of its limit, or 0 when it would stop the resume at once. */
    double resumeAllowance(const Plan &resume, const CheckResult &check, double time);

    const ManagerSettings &settings_;
    const Validation &validation_;
    PlanExchange &plans_;
    Reporter &reporter_;
    SafetyLimit &safety_;
    std::optional<safety::SeparationMonitor> monitor_;
    /** The joint velocity limits, and the longest time a joint takes to reach its limit from rest. */
    Eigen::VectorXd fullSpeed_;
    double accelerationTime_{0.0};
    /** How far ahead on a trajectory (s at unit scaling) the separation monitoring takes its velocities. */
    static constexpr double LOOK_AHEAD = 0.5;

    CheckResultPtr latest_;  // std::atomic_load / std::atomic_store
    // The step's own data.
    std::uint64_t checkedPathVersion_{0};
    trajectory::Projection lastProjection_;
    bool wasBlocked_{false};
    std::shared_ptr<const collision::PredictedScene> prediction_;
    std::vector<Eigen::VectorXd> velocities_;
    /** The samples of the motion that would resume from the brake resumeStandInPlan_, and their braking time. */
    std::vector<Eigen::VectorXd> standInVelocities_;
    double standInStoppingTime_{0.0};
    std::uint64_t resumeStandInPlan_{0};
};
}  // namespace ompl_replan::manager::detail

#endif
