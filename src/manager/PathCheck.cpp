// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "PathCheck.h"

#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>

namespace ompl_replan::manager::detail
{
PathCheck::PathCheck(const ManagerSettings &settings, const Validation &validation, PlanExchange &plans,
                     Reporter &reporter, SafetyLimit &safety)
  : settings_(settings)
  , validation_(validation)
  , plans_(plans)
  , reporter_(reporter)
  , safety_(safety)
  , fullSpeed_(validation.getRobot().getVelocityLimits())
  , accelerationTime_((fullSpeed_.array() / validation.getRobot().getAccelerationLimits().array()).maxCoeff())
{
}

void PathCheck::enableSeparationMonitoring(collision::FCLStateValidityCheckerConstPtr checker)
{
    const double reactionTime = settings_.separationReactionTime();
    monitor_.emplace(std::move(checker), settings_.separation, reactionTime, 1.0 / settings_.checkRate,
                     settings_.separationFromMovingObstacles ? safety::SeparationScope::PEOPLE_AND_MOVING_OBSTACLES
                                                             : safety::SeparationScope::PEOPLE);
}

void PathCheck::step(double time, const collision::Scene &scene, const RobotStateChannel &robotState)
{
    PlanPtr plan = plans_.active();
    const auto snapshot = scene.snapshot();
    const ExecutionState state = robotState.copy();
    plan = withdrawBlockedPending(plan, *predicted(snapshot, state.time), Timing::of(state, 0.0), time);

    const std::shared_ptr<CheckResult> result = inspect(*plan, snapshot, state);
    std::atomic_store(&latest_, CheckResultPtr(result));
    if (result->blocked() && !wasBlocked_)
        reporter_.emit({EventType::OBSTRUCTION, time, result->blockedAbscissa, result->revision, plan->pathVersion});
    if (!result->blocked() && wasBlocked_)
        reporter_.emit({EventType::PATH_CLEARED, time, 0.0, result->revision, plan->pathVersion});
    wasBlocked_ = result->blocked();
    const std::optional<double> separationStop = monitorSeparation(plan, *result, state);
    actOn(time, plan, *result, state, separationStop);
}

std::shared_ptr<const collision::PredictedScene> PathCheck::predicted(const collision::SceneSnapshotPtr &snapshot,
                                                                      double time)
{
    // The slabs are anchored at the prediction's start: it serves the checks of one slab of time on one snapshot.
    if (!prediction_ || prediction_->getSnapshot() != snapshot || time < prediction_->getStart() ||
        time >= prediction_->getStart() + settings_.predictionSlab)
        prediction_ = validation_.predict(snapshot, time);
    return prediction_;
}

PlanPtr PathCheck::withdrawBlockedPending(PlanPtr plan, const collision::PredictedScene &scene, const Timing &now,
                                          double time)
{
    // A plan published but not switched to yet may have been timed on an older snapshot: check it on this one and
    // withdraw it if it is blocked now (a path the robot is about to take is as much its path as the one it
    // follows). If the execution step took it meanwhile, it is the plan to check.
    const PlanPtr pending = plans_.pending();
    const collision::SceneSnapshot &snapshot = *scene.getSnapshot();
    if (!pending || pending->kind == Plan::Kind::BRAKE || !pending->follows(*plan) || !pending->open() ||
        pending->checkedRevision == snapshot.getRevision() ||
        validation_.firstCollision(*pending->trajectory, 0.0, scene, now.startingAt(pending->switchTime)) == INF)
        return plan;
    Plan::Claim seen;
    if (plans_.withdraw(pending, seen))
    {
        OMPL_DEBUG("ReplanManager: withdrew plan %llu: it collides on snapshot %llu",
                   static_cast<unsigned long long>(pending->version),
                   static_cast<unsigned long long>(snapshot.getRevision()));
        reporter_.emit({EventType::SWITCH_MISSED, time, 0.0, snapshot.getRevision(), pending->pathVersion});
    }
    else if (seen == Plan::Claim::SWITCHED)
        return pending;
    return plan;
}

std::shared_ptr<CheckResult> PathCheck::inspect(const Plan &plan, const collision::SceneSnapshotPtr &snapshot,
                                                const ExecutionState &state)
{
    const trajectory::Path &path = *plan.path;
    auto result = std::make_shared<CheckResult>();
    result->pathVersion = plan.pathVersion;
    result->revision = snapshot->getRevision();
    result->snapshot = snapshot;
    result->predicted = predicted(snapshot, state.time);
    result->timing = Timing::of(state, 0.0);
    result->path = plan.path;
    result->robot =
        checkedPathVersion_ == plan.pathVersion ? path.projectFrom(state.q, lastProjection_) : path.project(state.q);
    checkedPathVersion_ = plan.pathVersion;
    lastProjection_ = result->robot;
    const collision::PredictedScene &scene = *result->predicted;
    // The polyline (what a resume or a replan would follow) is checked where the obstacles are now.
    const collision::SceneSnapshot &now = scene.at(state.time);

    result->edgeCosts.resize(path.segmentCount());
    for (std::size_t k = 0; k < path.segmentCount(); ++k)
        result->edgeCosts[k] = path.abscissa(k + 1) - path.abscissa(k);
    Eigen::VectorXd from = path.pointAt(result->robot.abscissa);
    if (!validation_.isValid(state.q, now) || !validation_.isValid(from, now))
        result->blockedAbscissa = result->robot.abscissa;
    // While following a trajectory, check exactly the states it will command (its corner blends and its initial
    // transition leave the polyline), each where the obstacles will be when the robot gets there; the edge holding
    // the first colliding one is the obstructed edge. While braking, check the rest of the polyline, which is what
    // a resume would follow.
    const bool braking = plan.kind == Plan::Kind::BRAKE;
    if (!braking && !result->blocked())
    {
        const double local = state.tau - plan.switchTime;
        const double t = validation_.firstCollision(*plan.trajectory, std::max(0.0, local), scene,
                                                    result->timing.startingAt(plan.switchTime));
        if (t < INF)
        {
            result->blockedAbscissa = std::max(result->robot.abscissa, plan.trajectory->pathAbscissa(t));
            result->edgeCosts[std::min(path.segmentAt(result->blockedAbscissa), path.segmentCount() - 1)] = INF;
        }
    }
    // Braking or standing, the robot is threatened when a moving obstacle comes to where its brake takes it.
    if (braking && scene.isTimed())
    {
        const double local = std::max(0.0, state.tau - plan.switchTime);
        result->threatened = validation_.firstCollision(*plan.trajectory, local, scene,
                                                        result->timing.unscaled().startingAt(plan.switchTime)) < INF;
    }
    for (std::size_t k = result->robot.segment; braking && k < path.segmentCount(); ++k)
    {
        const double s0 = k == result->robot.segment ? result->robot.abscissa : path.abscissa(k);
        double lastValid = 1.0;
        if (k != result->robot.segment)
            from = path.waypoint(k);
        if (!validation_.checkMotion(from, path.waypoint(k + 1), now, &lastValid))
        {
            result->edgeCosts[k] = INF;
            if (!result->blocked())
                result->blockedAbscissa = s0 + lastValid * (path.abscissa(k + 1) - s0);
        }
    }
    if (result->blocked() && result->robot.segment < result->edgeCosts.size())
        result->edgeCosts[std::min(path.segmentAt(result->blockedAbscissa), path.segmentCount() - 1)] = INF;
    return result;
}

bool PathCheck::mustBrake(const Plan &plan, const CheckResult &check, double tauSwitch, double scaling) const
{
    const double limit = check.blockedAbscissa - settings_.stopMargin;
    const double latestLocal = tauSwitch + scaling / settings_.checkRate - plan.switchTime;
    if (plan.trajectory->stoppingAbscissa(latestLocal, scaling) >= limit)
        return true;
    // Abscissae alone can mislead: a transition onto a new path (from a robot moving elsewhere) runs off the path,
    // where the abscissa it is given is only interpolated; and a moving obstacle may come to where the robot stops.
    // So the states that braking later would command are checked too, each at the time the robot is there.
    return validation_.firstCollision(*plan.trajectory->stoppingTrajectory(latestLocal, scaling), 0.0, *check.predicted,
                                      check.timing.unscaled().startingAt(plan.switchTime + latestLocal)) < INF;
}

namespace
{
/** Samples the unit-scaling velocities of \e trajectory from \e start over \e window of its time, every 0.1 s and at
    \e reaction, \e rate trajectory seconds to a second, into \e velocities; returns the longest braking time from
    them. Between samples the velocity changes little: the joints' accelerations are bounded. */
double sampleAhead(const trajectory::Trajectory &trajectory, double start, double window, double reaction, double rate,
                   std::vector<Eigen::VectorXd> &velocities)
{
    const auto steps = static_cast<std::size_t>(std::ceil(window / 0.1 - 1e-9));
    velocities.resize(steps + 2);
    double stoppingTime = 0.0;
    for (std::size_t k = 0; k <= steps + 1; ++k)
    {
        const double dt = k <= steps ? std::min(window, 0.1 * static_cast<double>(k)) : reaction;
        const double at = start + dt * rate;
        velocities[k] = trajectory.stateAt(at).velocity;
        stoppingTime = std::max(stoppingTime, trajectory.stoppingTrajectory(at)->duration());
    }
    return stoppingTime;
}
}  // namespace

void PathCheck::motionAhead(const Plan &plan, const ExecutionState &state, double &stoppingTime)
{
    const double reaction = monitor_->getReactionTime() + 1.0 / settings_.checkRate;
    const double local = std::max(0.0, state.tau - plan.switchTime);
    if (plan.kind != Plan::Kind::BRAKE)
    {
        // The next half second of the robot's own trajectory, at the pace the applied scaling gives it.
        stoppingTime = sampleAhead(*plan.trajectory, local, LOOK_AHEAD, reaction, state.scaling, velocities_);
        return;
    }
    // A brake says nothing of the motion that will follow it. Its stand-in: the rest of its path timed from rest
    // where it stops, at unit scaling, over the time it takes to reach full speed and the look-ahead beyond (so
    // that the motion once resumed reaches no velocity the assessment before did not count; a resume runs at the
    // separation's limit, which only slows it). Kept per brake; with it, the brake's own present velocity.
    if (resumeStandInPlan_ != plan.version)
    {
        const Eigen::VectorXd stop = plan.trajectory->stateAt(plan.trajectory->duration()).position;
        const trajectory::Path &path = *plan.path;
        const trajectory::TrajectoryConstPtr standIn =
            validation_.timed(path.startFrom(stop, path.project(stop)), trajectory::JointState::atRest(stop));
        standInStoppingTime_ =
            sampleAhead(*standIn, 0.0, accelerationTime_ + LOOK_AHEAD, reaction, 1.0, standInVelocities_);
        resumeStandInPlan_ = plan.version;
    }
    velocities_.resize(standInVelocities_.size() + 1);
    std::copy(standInVelocities_.begin(), standInVelocities_.end(), velocities_.begin());
    velocities_.back() = plan.trajectory->stateAt(local).velocity;
    stoppingTime = std::max(standInStoppingTime_, plan.trajectory->duration() - local);
}

std::optional<double> PathCheck::monitorSeparation(const PlanPtr &plan, const CheckResult &check,
                                                   const ExecutionState &state)
{
    if (!monitor_ || !monitor_->monitors(*check.snapshot))
    {
        safety_.scaling.store(1.0, std::memory_order_relaxed);
        return std::nullopt;
    }
    // The motion at speed scaling 1 from the robot's instant of its trajectory: the velocities it reaches before a
    // stop decided now or at the next checks could take effect (it may be accelerating, or turning toward the
    // person), and its braking time.
    double unitStoppingTime = 0.0;
    motionAhead(*plan, state, unitStoppingTime);
    const bool held = safety_.scaling.load(std::memory_order_relaxed) <= 0.0;
    const safety::SeparationAssessment assessment =
        monitor_->assess(state.q, velocities_, state.scaling, unitStoppingTime, *check.snapshot, state.time, held);
    safety_.scaling.store(assessment.speedScaling, std::memory_order_relaxed);
    const bool moving = state.qd.norm() > 1e-9 && plan->kind != Plan::Kind::BRAKE;
    if (assessment.mustStop && moving)
        return assessment.separation;
    return std::nullopt;
}

void PathCheck::actOn(double time, const PlanPtr &plan, const CheckResult &check, const ExecutionState &state,
                      std::optional<double> separationStop)
{
    // Braking is prepared here, spliced in by the execution step a little ahead of the robot.
    const double tauSwitch = state.tau + settings_.spliceLead() * state.scaling;
    const PlanPtr pending = plans_.pending();
    const bool pendingFromActive = pending && pending->follows(*plan);
    const bool brakingAlready =
        plan->kind == Plan::Kind::BRAKE || (pendingFromActive && pending->kind == Plan::Kind::BRAKE);
    if (separationStop && !brakingAlready)
    {
        reporter_.emit({EventType::SEPARATION_STOP, time, *separationStop, check.revision, plan->pathVersion});
        brake(time, plan, check, tauSwitch);
    }
    else if (check.blocked())
    {
        // A braking plan already decelerates as hard as the limits allow: braking again from it changes nothing.
        if (!brakingAlready && mustBrake(*plan, check, tauSwitch, state.scaling))
            brake(time, plan, check, tauSwitch);
    }
    else if (plan->kind == Plan::Kind::BRAKE && !pendingFromActive)
        resume(plan, check, state, tauSwitch);
}

std::shared_ptr<Plan> PathCheck::followUp(const Plan &plan, Plan::Kind kind, double tauSwitch)
{
    auto next = std::make_shared<Plan>();
    next->version = plans_.nextPlanVersion();
    next->pathVersion = plan.pathVersion;
    next->baseVersion = plan.version;
    next->kind = kind;
    next->switchTime = tauSwitch;
    next->path = plan.path;
    return next;
}

void PathCheck::brake(double time, const PlanPtr &plan, const CheckResult &check, double tauSwitch)
{
    const std::shared_ptr<Plan> brake = followUp(*plan, Plan::Kind::BRAKE, tauSwitch);
    brake->brakeScaling = check.timing.scaling;
    brake->switchScaling = 1.0;
    brake->trajectory = plan->trajectory->stoppingTrajectory(tauSwitch - plan->switchTime, brake->brakeScaling);
    plans_.publish(brake);
    reporter_.emit({EventType::STOPPING, time, check.blockedAbscissa, check.revision, plan->pathVersion});
}

void PathCheck::resume(const PlanPtr &plan, const CheckResult &check, const ExecutionState &state, double tauSwitch)
{
    // The path is free again: resume on it from the braking trajectory's state, at the scaling the robot may have.
    // A brake runs at scaling 1; resuming at 1 and letting the scaling come down to a separation limit at its
    // bounded rate would take the robot inside S_p and stop it again at once (a stop-and-go every check). So the
    // resume runs within the limit from its switch, its trajectory starting at the braking velocity divided by its
    // scaling, which the limits allow once the brake has slowed the robot that far. Among people it runs a little
    // below the limit (SeparationParameters::resumeSpeedShare), which falls as they come closer.
    const double limit = safety_.scaling.load(std::memory_order_relaxed);
    const bool monitored = monitor_ && monitor_->monitors(*check.snapshot);
    double scaling = std::min(state.targetScaling, monitored ? settings_.separation.resumeSpeedShare * limit : limit);
    // The brake's stand-in for the motion that follows is not that motion: the resume's own trajectory (from the
    // brake's state at its switch, corner blends included) may go faster toward a person. So the resume is
    // assessed as the next checks will assess it, and built again, once, at the scaling its own trajectory allows
    // when that is lower.
    for (int attempt = 0; attempt < 2; ++attempt)
    {
        const std::shared_ptr<Plan> resume = resumePlan(*plan, check, tauSwitch, scaling);
        if (!resume)
            return;
        const double allowed = monitored ? resumeAllowance(*resume, check, state.time) : scaling;
        if (scaling <= allowed)
        {
            plans_.publish(resume);
            return;
        }
        scaling = allowed;
    }
}

std::shared_ptr<Plan> PathCheck::resumePlan(const Plan &plan, const CheckResult &check, double tauSwitch,
                                            double scaling)
{
    trajectory::JointState resumeFrom = plan.trajectory->stateAt(tauSwitch - plan.switchTime);
    if (scaling <= 0.0 || (resumeFrom.velocity.cwiseAbs().array() > scaling * fullSpeed_.array() * (1.0 + 1e-9)).any())
        return nullptr;
    resumeFrom.velocity /= scaling;
    resumeFrom.acceleration /= scaling * scaling;
    const trajectory::Path &path = *plan.path;
    const std::shared_ptr<Plan> resume = followUp(plan, Plan::Kind::RESUME, tauSwitch);
    const trajectory::Path rest =
        path.startFrom(resumeFrom.position, path.projectFrom(resumeFrom.position, check.robot));
    resume->switchScaling = scaling;
    // Until the switch the robot brakes at scaling 1, then runs at the resume's: the window covers both.
    Timing timing = check.timing.startingAt(tauSwitch);
    timing.targetScaling = std::min(timing.targetScaling, scaling);
    resume->trajectory = validation_.retime(rest, resumeFrom, *check.predicted, timing);
    resume->checkedRevision = check.revision;
    return resume->trajectory ? resume : nullptr;
}

double PathCheck::resumeAllowance(const Plan &resume, const CheckResult &check, double time)
{
    // 0 when the next checks would stop it at once; else the headroom's share of the limit they would give it.
    const double scaling = *resume.switchScaling;
    ExecutionState at;
    at.tau = resume.switchTime;
    at.scaling = scaling;
    double unitStoppingTime = 0.0;
    motionAhead(resume, at, unitStoppingTime);
    const safety::SeparationAssessment assessment = monitor_->assess(
        resume.trajectory->stateAt(0.0).position, velocities_, scaling, unitStoppingTime, *check.snapshot, time, false);
    return assessment.mustStop ? 0.0 : settings_.separation.resumeSpeedShare * assessment.speedScaling;
}
}  // namespace ompl_replan::manager::detail
