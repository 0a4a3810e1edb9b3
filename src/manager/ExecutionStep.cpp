// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ExecutionStep.h"

#include <algorithm>
#include <cmath>

namespace ompl_replan::manager::detail
{
ExecutionStep::ExecutionStep(const ManagerSettings &settings, Eigen::VectorXd goal, PlanExchange &plans,
                             RobotStateChannel &robotState, const SafetyLimit &safety, Reporter &reporter,
                             RunControl &run)
  : settings_(settings)
  , goal_(std::move(goal))
  , plans_(plans)
  , robotState_(robotState)
  , safety_(safety)
  , reporter_(reporter)
  , run_(run)
{
    const Eigen::Index n = goal_.size();
    q_ = Eigen::VectorXd::Zero(n);
    qd_ = Eigen::VectorXd::Zero(n);
    qdd_ = Eigen::VectorXd::Zero(n);
}

void ExecutionStep::begin(PlanPtr plan)
{
    plan_ = std::move(plan);
    // The robot is at rest at the start: the applied scaling may start at the requested one without a jump in
    // the commanded velocity (a request made before start() then applies from the first cycle).
    scaling_ = targetScaling(plans_.pending());
    robotState_.setPlan(plan_->version, scaling_);
}

bool ExecutionStep::requestScaling(double scaling)
{
    double clamped = scaling;
    if (std::isnan(clamped))
        clamped = 0.0;  // the safe choice for a broken monitor
    clamped = std::clamp(clamped, 0.0, 1.0);
    requestedScaling_ = clamped;
    return clamped != scaling;
}

void ExecutionStep::step(double time, double dt)
{
    if (!run_.running())
        return;
    const auto cycleStart = Clock::now();
    now_.store(time, std::memory_order_relaxed);

    // Speed scaling follows the request smoothly, within what the trajectory's reserve allows; a brake runs at
    // scaling 1 (it was built from the scaled motion, Plan::brakeScaling).
    const double maxRate = std::min(settings_.speedScalingRate, plan_->trajectory->maxScalingRate());
    // The pending plan, loaded once per cycle: it sets the scaling (a brake holds the one it was built at) and may be
    // switched to.
    const PlanPtr pending = plans_.pending();
    const double target = targetScaling(pending);
    // At the end of its trajectory (a brake that has stopped) the robot is at rest whatever the scaling: it takes the
    // target at once, so that it resumes at the speed it is allowed.
    const bool atRest = tau_ - plan_->switchTime >= plan_->trajectory->duration();
    const bool braking = plan_->kind == Plan::Kind::BRAKE && !atRest;
    const double change = atRest    ? target - scaling_
                          : braking ? 0.0
                                    : std::clamp(target - scaling_, -maxRate * dt, maxRate * dt);
    scaling_ += change;
    const double scalingRate = atRest ? 0.0 : change / dt;
    tau_ += scaling_ * dt;
    claimPending(pending, time, dt);

    const auto &trajectory = *plan_->trajectory;
    const double local = tau_ - plan_->switchTime;
    trajectory.sampleScaled(local, scaling_, scalingRate, q_, qd_, qdd_, &hint_);
    if (sink_)
        sink_(time, q_, qd_, qdd_);
    robotState_.write(time, tau_, scaling_, target, plan_->version, q_, qd_, qdd_);

    if (!reportProgress(time, local >= trajectory.duration()))
        return;
    const double cycle = std::chrono::duration<double>(Clock::now() - cycleStart).count();
    if (settings_.clock == ClockMode::REAL_TIME && cycle > 1.0 / settings_.executionRate)
        reporter_.emitFromExecution({EventType::CYCLE_OVERRUN, time, cycle});
}

double ExecutionStep::targetScaling(const PlanPtr &pending) const
{
    // A brake about to be switched to was built from the scaling it found: hold that one until the switch.
    if (pending && pending->kind == Plan::Kind::BRAKE && plan_ && pending->follows(*plan_) && pending->open())
        return pending->brakeScaling;
    return std::min(requestedScaling_.load(std::memory_order_relaxed), safety_.scaling.load(std::memory_order_relaxed));
}

void ExecutionStep::claimPending(const PlanPtr &pending, double time, double dt)
{
    if (!pending || pending->version <= plan_->version || !pending->open() || tau_ < pending->switchTime)
        return;
    Plan::Claim seen;
    if (pending->baseVersion != plan_->version || tau_ - pending->switchTime > 2.0 * dt + 1e-12)
    {
        if (pending->tryClaim(Plan::Claim::MISSED, seen))
            reporter_.emitFromExecution({EventType::SWITCH_MISSED, time, 0.0, 0, pending->pathVersion});
        return;
    }
    if (!pending->tryClaim(Plan::Claim::SWITCHED, seen))
        return;  // the scene check withdrew it just now
    const bool newPath = pending->pathVersion != plan_->pathVersion;
    const bool wasBraking = plan_->kind == Plan::Kind::BRAKE;
    plan_ = pending;  // the exchange still holds the old one: not freed here
    plans_.switchTo(plan_);
    if (plan_->switchScaling)
        scaling_ = *plan_->switchScaling;
    hint_ = {};
    reportedStopped_ = false;
    if (newPath)
        reporter_.emitFromExecution({EventType::PATH_SWITCHED, time, plan_->path->length(), 0, plan_->pathVersion});
    if (wasBraking && plan_->kind != Plan::Kind::BRAKE)
        reporter_.emitFromExecution({EventType::RESUMED, time, 0.0, 0, plan_->pathVersion});
}

bool ExecutionStep::reportProgress(double time, bool atEnd)
{
    if (plan_->kind == Plan::Kind::BRAKE && atEnd && !reportedStopped_)
    {
        reportedStopped_ = true;
        reporter_.emitFromExecution({EventType::STOPPED, time, 0.0, 0, plan_->pathVersion});
    }
    const bool goalReached =
        plan_->kind != Plan::Kind::BRAKE && atEnd && (q_ - goal_).norm() <= settings_.goalTolerance;
    if (!goalReached && time < settings_.timeLimit)
        return true;
    reporter_.emitFromExecution({goalReached ? EventType::GOAL_REACHED : EventType::FAILED, time,
                                 goalReached ? 0.0 : time, 0, plan_->pathVersion});
    reporter_.update([time](ManagerStatistics &stats) { stats.executionTime = time; });
    run_.finish(goalReached ? ManagerState::GOAL_REACHED : ManagerState::FAILED);
    return false;
}
}  // namespace ompl_replan::manager::detail
