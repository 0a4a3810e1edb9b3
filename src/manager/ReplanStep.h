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

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <vector>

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

/** A path the replanner reported during its call (planners::IntermediatePaths), checked on the snapshot the
    request cites and shorter than the ones before by the switch margin. */
struct ReportedPath
{
    /** How far into the call it was reported (s; virtual with BudgetMode::WORK in the simulated clock). */
    double elapsed{0.0};
    std::shared_ptr<ompl::geometric::PathGeometric> path;
};

/** A replan() call and what came of it, waiting to be joined to the robot's trajectory: the paths it reported on
    the way, then its result. */
struct PendingReplan
{
    PreparedReplan prepared;
    planners::ReplanResult result;
    double startTime{0.0};
    /** How long the call counts as having taken (s): its wall time, or its share of the budget with
        BudgetMode::WORK in the simulated clock. */
    double duration{0.0};
    /** Collision checks the call made. */
    std::size_t checks{0};
    /** Accepted reports, in order; those before \e delivered are published (or superseded). */
    std::vector<ReportedPath> reported;
    std::size_t delivered{0};
    /** The length of the shortest path of the call so far: the request's cost, then each accepted report's. */
    double bestLength{INF};
    /** The path version of the plan last published from this call (0: none), which follows the checked path up to
        the replanning configuration as the checked path itself does. */
    std::uint64_t publishedPathVersion{0};
};

/** BudgetMode::WORK for one call: a budget of collision checks on the planning space's checker (set when made,
    counting from zero), with a guard for a planner that stops checking: 100 evaluations of the termination
    condition per check of budget. */
class CheckBudget
{
public:
    CheckBudget(collision::FCLStateValidityChecker &checker, std::size_t checks);
    /** True once the checks are spent, or the guard's evaluations. */
    const ompl::base::PlannerTerminationCondition &condition() const
    {
        return condition_;
    }
    /** The share of the budget used so far, in [0, 1]: of the checks, or of the guard's evaluations when more. */
    double used() const;

private:
    static constexpr std::size_t EVALUATIONS_PER_CHECK = 100;
    const collision::FCLStateValidityChecker &checker_;
    std::size_t checks_;
    std::shared_ptr<std::atomic<std::size_t>> evaluations_;
    ompl::base::PlannerTerminationCondition condition_;
};

/** The replan step (every replanning period): builds the request from the latest check (the replanning
    configuration a look-ahead ahead of the robot, the rest of the path with its edge costs), switches the
    planning space's checker to the inflated snapshot the request cites and calls the replanner within its budget;
    later re-checks what it returned, joins it to the robot's trajectory, re-times it and publishes it. */
class ReplanStep
{
public:
    ReplanStep(const ManagerSettings &settings, const Validation &validation, planners::Replanner &replanner,
               PlanExchange &plans, const RobotStateChannel &robotState, const collision::Scene &scene,
               Reporter &reporter, RunControl &run);

    /** The request for \e check (the latest check of the active plan \e plan), or nothing when the replanner has
        nothing to do (another path version, a free path for an ON_OBSTRUCTION replanner, no free configuration,
        at the goal). */
    std::optional<PreparedReplan> prepare(const CheckResultPtr &check, const Plan &plan) const;
    /** Calls the replanner on \e prepared (this thread, within the budget) and counts the call. The paths it
        reports on the way are checked at once; in the real-time clock they are also published at once (from the
        reporting thread), otherwise deliver() publishes them when they are due. */
    PendingReplan call(PreparedReplan prepared, double time);
    /** Publishes what of \e pending is due at manager time \e time (everything when \e all): the latest report
        due, then, once the call's duration has passed, its result, when it is a new path shorter by the switch
        margin than what the call reported. A published path is joined to the robot's trajectory and re-timed on the
        newest snapshot of the scene (it may have changed while the replanner ran). Returns whether the call is
        done with (its result handled). */
    bool deliver(PendingReplan &pending, double time, bool all);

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
    /** A path reported during the call of \e pending, \e elapsed into it: kept when shorter by the switch margin
        and valid on the cited snapshot; published at once in the real-time clock. Any thread, one at a time. */
    void takeReport(PendingReplan &pending, const std::vector<const ompl::base::State *> &states, double elapsed);
    /** How far into a call it is (s): in the simulated clock with a \e work budget, its share used times the replan
        budget; else the wall time since \e wallStart. */
    double elapsedInCall(const CheckBudget *work, Clock::time_point wallStart) const;
    /** Whether \e length is shorter than \e best by the switch margin. */
    bool shorter(double length, double best) const;
    /** Whether \e path can be used for \e pending (Validation::validateReplannedPath()); counts a fault if not. */
    bool validPath(const PendingReplan &pending, const ompl::geometric::PathGeometric &path, double time) const;
    /** Joins \e path (checked, from the replanning configuration of \e pending) to the robot's trajectory,
        re-times it and publishes it; \e reported is the report it comes from (null: the call's result). */
    void publish(PendingReplan &pending, const ompl::geometric::PathGeometric &path, double time,
                 const ReportedPath *reported);
    /** \e path joined to the robot at its state \e from (on plan \e base): the rest of the checked path up to the
        replanning configuration when the robot is still before it, then \e path. */
    trajectory::Path join(const PendingReplan &pending, const ompl::geometric::PathGeometric &path, const Plan &base,
                          const trajectory::JointState &from) const;

    const ManagerSettings &settings_;
    const Validation &validation_;
    planners::Replanner &replanner_;
    PlanExchange &plans_;
    const RobotStateChannel &robotState_;
    const collision::Scene &scene_;
    Reporter &reporter_;
    RunControl &run_;
    /** Plans escapes (made at the first one: making it earlier would draw from OMPL's seeds and change the episodes
        of scenes that never need one). */
    planners::ReplannerPtr escapePlanner_;
    /** Draws escape configurations; seeded once, so that a seeded episode stays reproducible. */
    mutable std::mt19937_64 escapeRng_{0x5eed};
    /** Serialises the reports of a call (a multi-threaded replanner reports from its threads). */
    std::mutex reportMutex_;
};
}  // namespace ompl_replan::manager::detail

#endif
