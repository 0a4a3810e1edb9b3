// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_REPLAN_STEP_
#define OMPL_REPLAN_MANAGER_REPLAN_STEP_

#include "PlanExchange.h"
#include "Reporter.h"
#include "RunControl.h"
#include "SharedBlock.h"
#include "Validation.h"

#include "ompl_replan/collision/Scene.h"
#include "ompl_replan/manager/ManagerSettings.h"
#include "ompl_replan/planners/Replanner.h"

#include <optional>
#include <random>

namespace ompl_replan::manager::detail
{
/** A request to the replanner, with what the manager needs to use its answer. */
struct PreparedReplan
{
    planners::ReplanRequest request;
    /** The check the request was built from (its snapshot is the one the request cites). */
    CheckResultPtr check;
    /** Where the request starts, and its abscissa on the checked path (-inf when it is off the path: the robot's
        own future state). */
    Eigen::VectorXd configuration;
    double abscissa{0.0};
    /** An escape (ManagerSettings::escape): the temporary goal the request plans to. */
    std::optional<Eigen::VectorXd> escapeGoal;
};

/** A replan() outcome waiting to be joined to the robot's trajectory. */
struct PendingReplan
{
    PreparedReplan prepared;
    planners::ReplanResult result;
    double startTime{0.0};
    /** How long the call counts as having taken (s): its wall time, or the budget with BudgetMode::WORK in the
        simulated clock. */
    double duration{0.0};
};

/** The replan step (every replanning period): builds the request from the latest check (the replanning
    configuration a look-ahead ahead of the robot, the rest of the path with its edge costs), switches the
    planning space's checker to the inflated snapshot the request cites and calls the replanner within its budget;
    later re-checks what it returned, joins it to the robot's trajectory, re-times it and publishes it. */
class ReplanStep
{
public:
    ReplanStep(const ManagerSettings &settings, const Validation &validation, planners::Replanner &replanner,
               PlanExchange &plans, const RobotStateChannel &robotState, Reporter &reporter, RunControl &run);

    /** The request for \e check (the latest check of the active plan \e plan), or nothing when the replanner has
        nothing to do (another path version, a free path for an ON_OBSTRUCTION replanner, no free configuration,
        at the goal). */
    std::optional<PreparedReplan> prepare(const CheckResultPtr &check, const Plan &plan) const;
    /** Calls the replanner on \e prepared (this thread, within the budget) and counts the call. */
    PendingReplan call(PreparedReplan prepared, double time);
    /** Publishes a plan onto the path in \e pending if it passes the checks, re-timed on the newest snapshot of
        \e scene (it may have changed while the replanner ran). */
    void deliver(const PendingReplan &pending, double time, const collision::Scene &scene);

private:
    /** The request for an escape from \e check's threat (the robot on the brake \e plan), or nothing when there is
        nowhere to go. */
    std::optional<PreparedReplan> prepareEscape(const CheckResultPtr &check, const Plan &plan) const;
    /** The abscissa of the replanning configuration on the checked path, and whether the polyline up to it is
        blocked (then where). */
    double replanAbscissa(const CheckResult &check, const Plan &plan, double tauAhead, double &polylineBlocked) const;
    /** Runs \e planner's replan() under \e ptc; false when it threw (then \e result is FAILED). */
    bool runReplanner(planners::Replanner &planner, const planners::ReplanRequest &request,
                      const ompl::base::PlannerTerminationCondition &ptc, planners::ReplanResult &result);
    /** The planner of escapes, set to plan from \e from to \e goal. */
    planners::Replanner &escapePlanner(const Eigen::VectorXd &from, const Eigen::VectorXd &goal);
    void countCall(const PendingReplan &pending, double wall, double cpu, bool fault, double time);
    /** The new path joined to the robot at its state \e from (on plan \e base): the rest of the checked path up to
        the replanning configuration when the robot is still before it, then the new path. */
    trajectory::Path join(const PendingReplan &pending, const Plan &base, const trajectory::JointState &from) const;

    const ManagerSettings &settings_;
    const Validation &validation_;
    planners::Replanner &replanner_;
    PlanExchange &plans_;
    const RobotStateChannel &robotState_;
    Reporter &reporter_;
    RunControl &run_;
    /** Plans escapes (made at the first one: making it earlier would draw from OMPL's seeds and change the episodes
        of scenes that never need one). */
    planners::ReplannerPtr escapePlanner_;
    /** Draws escape configurations; seeded once, so that a seeded episode stays reproducible. */
    mutable std::mt19937_64 escapeRng_{0x5eed};
};
}  // namespace ompl_replan::manager::detail

#endif
