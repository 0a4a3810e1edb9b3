// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ReplanStep.h"

#include "PathCheck.h"

#include "ompl_replan/planners/FromScratch.h"
#include "ompl_replan/robot/StateSpace.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <limits>
#include <atomic>
#include <ctime>  // clock_gettime (POSIX)

namespace ob = ompl::base;

namespace ompl_replan::manager::detail
{
namespace
{
/** CPU time of the calling thread (s). */
double threadCpuTime()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

CheckBudget::CheckBudget(collision::FCLStateValidityChecker &checker, std::size_t checks)
  : checker_(checker)
  , checks_(checks)
  , evaluations_(std::make_shared<std::atomic<std::size_t>>(0))
  , condition_(ob::plannerNonTerminatingCondition())
{
    checker.setCheckBudget(checks);
    const std::size_t most = std::numeric_limits<std::size_t>::max();
    const std::size_t guard = checks > most / EVALUATIONS_PER_CHECK ? most : EVALUATIONS_PER_CHECK * checks;
    condition_ = ob::PlannerTerminationCondition([&checker, evaluations = evaluations_, guard]
                                                 { return checker.checkBudgetSpent() || ++*evaluations > guard; });
}

double CheckBudget::used() const
{
    const double budget = static_cast<double>(checks_);
    const double checks = static_cast<double>(checker_.getCheckCount()) / budget;
    const double evaluations = static_cast<double>(evaluations_->load()) / (EVALUATIONS_PER_CHECK * budget);
    return std::min(1.0, std::max(checks, evaluations));
}

ReplanStep::ReplanStep(const ManagerSettings &settings, const Validation &validation, planners::Replanner &replanner,
                       PlanExchange &plans, const RobotStateChannel &robotState, const collision::Scene &scene,
                       Reporter &reporter, RunControl &run)
  : settings_(settings)
  , validation_(validation)
  , replanner_(replanner)
  , plans_(plans)
  , robotState_(robotState)
  , scene_(scene)
  , reporter_(reporter)
  , run_(run)
{
}

double ReplanStep::replanAbscissa(const CheckResult &check, const Plan &plan, double tauAhead,
                                  double &polylineBlocked) const
{
    const trajectory::Path &path = *check.path;
    // Latency compensation: replan from where the robot will be after the look-ahead, on the checked path, never
    // behind the robot and never at or past the obstruction.
    double s = plan.trajectory->pathAbscissa(tauAhead - plan.switchTime);
    // And no nearer than where the robot would stop braking from there: the new path may turn sharply at the
    // replanning configuration, and a robot that cannot slow down for the corner in time could not follow it.
    s = std::max(s, plan.trajectory->stoppingAbscissa(tauAhead - plan.switchTime));
    s = std::clamp(s, check.robot.abscissa, path.length());
    if (check.blocked())
        s = std::min(s, std::max(check.robot.abscissa, check.blockedAbscissa - settings_.stopMargin));
    // The check follows the commanded states, which a transition onto a new path takes off the polyline (their
    // abscissae only interpolated): the polyline up to s may be blocked where the trajectory is not, or before
    // the abscissa the check found blocked. Replanning from a configuration in collision cannot succeed.
    polylineBlocked = validation_.firstBlockedOnPath(path, check.robot.abscissa, s, *check.snapshot);
    if (polylineBlocked < INF)
        s = std::max(check.robot.abscissa, polylineBlocked - settings_.stopMargin);
    return s;
}

std::optional<PreparedReplan> ReplanStep::prepareEscape(const CheckResultPtr &check, const Plan &plan) const
{
    const ExecutionState state = robotState_.copy();
    // From where the brake takes the robot after the look-ahead (a brake runs at scaling 1).
    const double tauAhead = state.tau + settings_.effectiveLookahead();
    const Eigen::VectorXd from = plan.trajectory->stateAt(tauAhead - plan.switchTime).position;
    if (!validation_.isValid(from, *check->snapshot))
        return std::nullopt;
    std::optional<Eigen::VectorXd> goal =
        validation_.escapeConfiguration(from, check->snapshot, check->timing.time, escapeRng_);
    if (!goal)
        return std::nullopt;  // nowhere clear within reach: the robot stays stopped
    PreparedReplan prepared;
    prepared.check = check;
    prepared.abscissa = -INF;  // joined straight to the robot's own trajectory
    prepared.configuration = from;
    prepared.escapeGoal = goal;
    prepared.request.path = validation_.toPath({from, *goal});
    prepared.request.edgeCosts = {INF};
    prepared.request.snapshotRevision = check->revision;
    return prepared;
}

std::optional<PreparedReplan> ReplanStep::prepare(const CheckResultPtr &check, const Plan &plan) const
{
    if (!check || check->pathVersion != plan.pathVersion)
        return std::nullopt;  // the replanner reads only what was checked on the current path
    if (settings_.escape && check->threatened && plan.kind == Plan::Kind::BRAKE)
        return prepareEscape(check, plan);
    // An escape's path ends where the robot escaped to: from there the way to the goal is still to be found.
    const bool toGoal = (check->path->back() - validation_.goal()).norm() <= settings_.goalTolerance;
    if (replanner_.getTrigger() == planners::ReplanTrigger::ON_OBSTRUCTION && !check->blocked() && toGoal)
        return std::nullopt;

    const ExecutionState state = robotState_.copy();
    const trajectory::Path &path = *check->path;
    const double tauAhead = state.tau + settings_.effectiveLookahead() * state.scaling;
    double polylineBlocked = INF;
    const double s = replanAbscissa(*check, plan, tauAhead, polylineBlocked);
    PreparedReplan prepared;
    prepared.check = check;
    prepared.abscissa = s;
    prepared.configuration = path.pointAt(s);
    // The request's path: from the configuration, along the polyline from abscissa `along` (in its segment) on.
    double along = s;
    std::size_t segment = path.segmentAt(s);
    // Blocked right at the robot's projection (the robot is off the polyline): replan from the state the robot's
    // own trajectory will be in, and join the new path straight to it (no polyline waypoints in between).
    const bool offPath = polylineBlocked <= s;
    if (offPath)
    {
        const Eigen::VectorXd ahead = plan.trajectory->stateAt(tauAhead - plan.switchTime).position;
        if (!validation_.isValid(ahead, *check->snapshot))
            return std::nullopt;  // nowhere free to replan from; the scene check brakes if it must
        prepared.configuration = ahead;
        prepared.abscissa = -INF;
        const trajectory::Projection projection = path.project(ahead);
        along = projection.abscissa;
        segment = projection.segment;
    }

    std::vector<Eigen::VectorXd> waypoints{prepared.configuration};
    std::vector<double> &costs = prepared.request.edgeCosts;
    std::size_t k = segment;
    if (offPath)
    {
        // The edge onto the polyline is no segment the check saw: check it here.
        const Eigen::VectorXd &next = path.waypoint(k + 1);
        const double length = (next - prepared.configuration).norm();
        if (length > trajectory::Path::DUPLICATE_TOLERANCE)
        {
            waypoints.push_back(next);
            costs.push_back(validation_.checkMotion(prepared.configuration, next, *check->snapshot) ? length : INF);
        }
        ++k;
    }
    const std::size_t blockedSegment = polylineBlocked < INF
                                           ? std::min(path.segmentAt(polylineBlocked), path.segmentCount() - 1)
                                           : path.segmentCount();  // none
    for (; k < path.segmentCount(); ++k)
    {
        if (path.abscissa(k + 1) - along <= trajectory::Path::DUPLICATE_TOLERANCE)
            continue;
        waypoints.push_back(path.waypoint(k + 1));
        const bool blocked = check->edgeCosts[k] == INF || k == blockedSegment;
        costs.push_back(blocked ? INF : path.abscissa(k + 1) - std::max(along, path.abscissa(k)));
    }
    if (!toGoal)
    {
        costs.push_back(INF);
        waypoints.push_back(validation_.goal());
    }
    if (waypoints.size() < 2)
        return std::nullopt;  // at the goal already
    prepared.request.path = validation_.toPath(waypoints);
    prepared.request.snapshotRevision = check->revision;
    return prepared;
}

bool ReplanStep::runReplanner(planners::Replanner &planner, const planners::ReplanRequest &request,
                              const ob::PlannerTerminationCondition &ptc, planners::ReplanResult &result)
{
    try
    {
        result = planner.replan(request, ptc);
        return true;
    }
    catch (const std::exception &e)
    {
        OMPL_WARN("ReplanManager: replanner %s threw: %s", planner.getName().c_str(), e.what());
    }
    catch (...)
    {
    }
    result = {};
    result.status = planners::ReplanStatus::FAILED;
    return false;
}

planners::Replanner &ReplanStep::escapePlanner(const Eigen::VectorXd &from, const Eigen::VectorXd &goal)
{
    const ob::SpaceInformationPtr &si = validation_.space().si;
    if (!escapePlanner_)
    {
        escapePlanner_ = std::make_shared<planners::FromScratch>(si);
        escapePlanner_->setName("escape");
    }
    auto problem = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si), target(si);
    robot::fromEigen(*si->getStateSpace(), from, start.get());
    robot::fromEigen(*si->getStateSpace(), goal, target.get());
    problem->setStartAndGoalStates(start, target, settings_.goalTolerance);
    escapePlanner_->setProblemDefinition(problem);
    return *escapePlanner_;
}

PendingReplan ReplanStep::call(PreparedReplan prepared, double time)
{
    PendingReplan pending;
    pending.startTime = time;
    pending.prepared = std::move(prepared);
    pending.bestLength = pending.prepared.request.cost();
    const CheckResult &check = *pending.prepared.check;
    const std::optional<Eigen::VectorXd> &escape = pending.prepared.escapeGoal;
    const Eigen::VectorXd &goal = escape ? *escape : validation_.goal();
    const collision::SceneSnapshotPtr planning =
        validation_.planningSnapshot(check.snapshot, pending.prepared.configuration, goal, check.timing.time);
    collision::FCLStateValidityChecker &checker = *validation_.space().checker;
    checker.setSnapshot(planning);
    // With the goal in collision there is no path: the replanner is not called (OMPL's planners would spend the
    // whole budget waiting for a valid goal sample, 10 ms per termination check).
    const bool goalBlocked = !validation_.isValid(goal, *planning);
    // An escape plans to its temporary goal with a planner of its own (FromScratch over RRTConnect, on the same space,
    // made at the first escape): the replanner's goal, tree or graph stay as they are.
    planners::Replanner &planner = escape ? escapePlanner(pending.prepared.configuration, goal) : replanner_;
    reporter_.emit({EventType::REPLAN_STARTED, time, 0.0, check.revision, check.pathVersion});
    const auto wallStart = Clock::now();
    const double cpuStart = threadCpuTime();
    std::optional<CheckBudget> work;
    ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
    if (settings_.budget == BudgetMode::WORK)
        ptc = work.emplace(checker, settings_.workBudget).condition();
    else
    {
        // The checker refuses checks past the deadline and ends a motion check running past it, so that the call
        // returns soon after its budget even when one motion takes longer than the time left.
        const auto deadline = wallStart + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(settings_.effectiveReplanBudget()));
        checker.resetCheckCount();
        checker.setCheckDeadline(deadline);
        ptc = ob::PlannerTerminationCondition([deadline] { return Clock::now() >= deadline; });
    }
    const CheckBudget *budget = work ? &*work : nullptr;
    const ob::ProblemDefinitionPtr &problem = planner.getProblemDefinition();
    problem->setIntermediateSolutionCallback(
        [this, &pending, budget, wallStart](const ob::Planner *, const std::vector<const ob::State *> &states,
                                            const ob::Cost)
        { takeReport(pending, states, elapsedInCall(budget, wallStart)); });
    run_.setRunningCondition(&ptc);
    const bool fault = !goalBlocked && !runReplanner(planner, pending.prepared.request, ptc, pending.result);
    run_.setRunningCondition(nullptr);  // with the goal blocked the result stays FAILED, its default
    problem->setIntermediateSolutionCallback(nullptr);
    const double wall = std::chrono::duration<double>(Clock::now() - wallStart).count();
    const double cpu = threadCpuTime() - cpuStart;
    pending.duration = settings_.clock == ClockMode::SIMULATED ? elapsedInCall(budget, wallStart) : wall;
    pending.checks = checker.getCheckCount();
    const std::size_t refused = checker.getRefusedCheckCount();
    checker.resetCheckCount();  // no budget outside the call
    reporter_.update([&](ManagerStatistics &stats) { stats.refusedChecks += refused; });
    countCall(pending, wall, cpu, fault, time);
    return pending;
}

double ReplanStep::elapsedInCall(const CheckBudget *work, Clock::time_point wallStart) const
{
    if (work && settings_.clock == ClockMode::SIMULATED)
        return settings_.effectiveReplanBudget() * work->used();
    return std::chrono::duration<double>(Clock::now() - wallStart).count();
}

bool ReplanStep::shorter(double length, double best) const
{
    return best == INF || length < (1.0 - settings_.switchMargin) * best;
}

void ReplanStep::takeReport(PendingReplan &pending, const std::vector<const ob::State *> &states, double elapsed)
{
    if (states.size() < 2)
        return;
    const ob::SpaceInformationPtr &si = validation_.space().si;
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si);
    for (const ob::State *state : states)
        path->append(state);
    const std::lock_guard<std::mutex> lock(reportMutex_);
    const double length = path->length();
    const double time = pending.startTime + elapsed;
    if (!shorter(length, pending.bestLength) || !validPath(pending, *path, time))
        return;
    pending.bestLength = length;
    pending.reported.push_back({elapsed, path});
    if (settings_.clock != ClockMode::REAL_TIME)
        return;  // deliver() publishes it when it is due
    pending.delivered = pending.reported.size();
    publish(pending, *path, time, &pending.reported.back());
}

void ReplanStep::countCall(const PendingReplan &pending, double wall, double cpu, bool fault, double time)
{
    const CheckResult &check = *pending.prepared.check;
    const bool obstructed = check.blocked();
    const bool overrun = wall > 1.1 * settings_.effectiveReplanBudget() + 0.005;
    reporter_.update(
        [&](ManagerStatistics &stats)
        {
            ++stats.replanCalls;
            stats.replanTimes.push_back(wall);
            stats.replanCpuTimes.push_back(cpu);
            stats.replanChecks.push_back(pending.checks);
            if (obstructed)
            {
                ++stats.obstructedReplanCalls;
                stats.obstructedReplanTimes.push_back(wall);
            }
            if (fault)
                ++stats.replannerFaults;
            if (overrun)
                ++stats.replanOverruns;
        });
    if (fault)
        reporter_.emit({EventType::REPLANNER_FAULT, time, wall, check.revision, check.pathVersion});
    if (overrun)
    {
        // Whether the replanner kept working past its budget or its thread waited for a core meanwhile.
        OMPL_WARN(
            "ReplanManager: replan() of %s took %.1f ms (budget %.1f ms), %.1f ms of them on the CPU of the "
            "calling thread",
            replanner_.getName().c_str(), 1e3 * wall, 1e3 * settings_.effectiveReplanBudget(), 1e3 * cpu);
        reporter_.emit(
            {EventType::REPLAN_OVERRUN, time, wall, check.revision, check.pathVersion, pending.result.status});
    }
}

trajectory::Path ReplanStep::join(const PendingReplan &pending, const ompl::geometric::PathGeometric &path,
                                  const Plan &base, const trajectory::JointState &from) const
{
    const PreparedReplan &prepared = pending.prepared;
    const trajectory::Path &checked = *prepared.check->path;
    std::vector<Eigen::VectorXd> joined;
    if (base.pathVersion == prepared.check->pathVersion || base.pathVersion == pending.publishedPathVersion)
    {
        const auto projection = checked.project(from.position);
        if (projection.abscissa <= prepared.abscissa)
            for (std::size_t k = projection.segment + 1; k < checked.waypointCount(); ++k)
                if (checked.abscissa(k) < prepared.abscissa - trajectory::Path::DUPLICATE_TOLERANCE)
                    joined.push_back(checked.waypoint(k));
    }
    const std::vector<Eigen::VectorXd> waypoints = validation_.toWaypoints(path);
    joined.insert(joined.end(), waypoints.begin(), waypoints.end());
    return trajectory::Path(std::move(joined)).startFrom(from.position);
}

bool ReplanStep::validPath(const PendingReplan &pending, const ompl::geometric::PathGeometric &path, double time) const
{
    const CheckResult &check = *pending.prepared.check;
    const std::optional<Eigen::VectorXd> &escape = pending.prepared.escapeGoal;
    std::string why;
    if (validation_.validateReplannedPath(path, pending.prepared.configuration, escape ? *escape : validation_.goal(),
                                          *check.snapshot, why))
        return true;
    OMPL_WARN("ReplanManager: dropped the path of %s: %s", replanner_.getName().c_str(), why.c_str());
    reporter_.update([](ManagerStatistics &stats) { ++stats.replannerFaults; });
    reporter_.emit({EventType::REPLANNER_FAULT, time, 0.0, check.revision, check.pathVersion});
    return false;
}

bool ReplanStep::deliver(PendingReplan &pending, double time, bool all)
{
    const double elapsed = time - pending.startTime;
    const bool finished = all || elapsed >= pending.duration;
    std::size_t due = pending.delivered;
    while (due < pending.reported.size() && (finished || pending.reported[due].elapsed <= elapsed))
        ++due;
    const planners::ReplanResult &result = pending.result;
    // The result is used when it is a new path shorter by the switch margin than the best the call reported.
    const bool newPath = finished && result.status == planners::ReplanStatus::NEW_PATH && result.path;
    const bool resultShorter = newPath && shorter(result.path->length(), pending.bestLength);
    if (newPath && !resultShorter)
        reporter_.update([](ManagerStatistics &stats) { ++stats.pathsWithinMargin; });
    const bool useResult = resultShorter && run_.running();
    // The latest report due, unless the result, shorter still, replaces it at once.
    if (due > pending.delivered && !useResult && run_.running())
        publish(pending, *pending.reported[due - 1].path, time, &pending.reported[due - 1]);
    pending.delivered = due;
    if (!finished)
        return false;
    const CheckResult &check = *pending.prepared.check;
    reporter_.emit(
        {EventType::REPLAN_FINISHED, time, pending.duration, check.revision, check.pathVersion, result.status});
    if (useResult && validPath(pending, *result.path, time))
    {
        reporter_.update([](ManagerStatistics &stats) { ++stats.newPaths; });
        publish(pending, *result.path, time, nullptr);
    }
    return true;
}

void ReplanStep::publish(PendingReplan &pending, const ompl::geometric::PathGeometric &path, double time,
                         const ReportedPath *reported)
{
    const CheckResult &check = *pending.prepared.check;
    // Join: from the robot's state a little ahead (where the switch will happen) along the checked path up to the
    // replanning configuration, then the new path; re-timed from that state. The motion the robot will execute is
    // checked on the newest snapshot, not only on the one the request cited (and the scene check checks it again on
    // newer ones until the switch).
    const collision::SceneSnapshotPtr newestSnapshot = scene_.snapshot();
    const collision::SceneSnapshot &newest = *newestSnapshot;
    const PlanPtr base = plans_.active();
    const ExecutionState state = robotState_.copy();
    const auto predicted = validation_.predict(newestSnapshot, state.time);
    const double tauSwitch = state.tau + settings_.spliceLead() * state.scaling;
    const trajectory::JointState from = base->trajectory->stateAt(tauSwitch - base->switchTime);
    const trajectory::Path startingHere = join(pending, path, *base, from);
    // A connecting edge (the robot passed the replanning configuration) must be free too.
    const Eigen::VectorXd &next = startingHere.waypoint(std::min<std::size_t>(1, startingHere.waypointCount() - 1));
    if ((startingHere.waypoint(0) - next).norm() > 0.0 &&
        !validation_.checkMotion(startingHere.waypoint(0), next, predicted->at(state.time)))
    {
        OMPL_DEBUG("ReplanManager: switch missed: the edge from the robot to the new path collides");
        reporter_.emit({EventType::SWITCH_MISSED, time, 0.0, check.revision, check.pathVersion});
        return;
    }
    auto plan = std::make_shared<Plan>();
    plan->version = plans_.nextPlanVersion();
    plan->pathVersion = plans_.nextPathVersion();
    plan->baseVersion = base->version;
    plan->kind = Plan::Kind::NEW_PATH;
    plan->switchTime = tauSwitch;
    plan->trajectory = validation_.retime(startingHere, from, *predicted, Timing::of(state, tauSwitch));
    plan->checkedRevision = newest.getRevision();
    if (!plan->trajectory)
    {
        OMPL_DEBUG("ReplanManager: switch missed: the new trajectory from speed %g collides (snapshot %llu)",
                   from.velocity.norm(), static_cast<unsigned long long>(newest.getRevision()));
        reporter_.emit({EventType::SWITCH_MISSED, time, 0.0, check.revision, check.pathVersion});
        return;
    }
    plan->path = std::make_shared<trajectory::Path>(plan->trajectory->path());
    plans_.publish(plan);
    const bool first = pending.publishedPathVersion == 0;
    pending.publishedPathVersion = plan->pathVersion;
    if (reported)
        reporter_.emit({EventType::REPORTED_PATH, time, reported->elapsed, check.revision, plan->pathVersion});
    if (pending.prepared.escapeGoal && first)
        reporter_.emit({EventType::ESCAPE_STARTED, time, 0.0, check.revision, plan->pathVersion});
}
}  // namespace ompl_replan::manager::detail
