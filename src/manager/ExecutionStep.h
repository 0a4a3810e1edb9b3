// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_EXECUTION_STEP_
#define OMPL_REPLAN_MANAGER_EXECUTION_STEP_

#include "PlanExchange.h"
#include "Reporter.h"
#include "RunControl.h"
#include "SharedBlock.h"

#include "ompl_replan/manager/ManagerSettings.h"
#include "ompl_replan/manager/ReplanManager.h"

#include <atomic>

namespace ompl_replan::manager::detail
{
/** The execution step (500 Hz): advances the time-law clock under the speed scaling, switches to a pending plan
    at its instant, samples the active plan and hands the command to the sink. It allocates nothing, takes no lock
    but the robot state's short one, and never waits on another part. */
class ExecutionStep
{
public:
    ExecutionStep(const ManagerSettings &settings, Eigen::VectorXd goal, PlanExchange &plans,
                  RobotStateChannel &robotState, const SafetyLimit &safety, Reporter &reporter, RunControl &run);

    /** Before the first step: the plan to follow from τ = 0 (also the exchange's active plan). */
    void begin(PlanPtr plan);
    void step(double time, double dt);

    /** The requested speed scaling, clamped to [0, 1] (NaN: 0); returns whether it had to be clamped. Any thread. */
    bool requestScaling(double scaling);
    /** Manager time of the last step (any thread). */
    double time() const
    {
        return now_.load();
    }
    void setSink(CommandSink sink)
    {
        sink_ = std::move(sink);
    }

private:
    /** The scaling the applied one moves toward this cycle, with \e pending the exchange's pending plan. */
    double targetScaling(const PlanPtr &pending) const;
    /** Switches to a pending plan whose instant has come, or reports it missed. */
    void claimPending(const PlanPtr &pending, double time, double dt);
    /** Reports the stop of a brake, the goal, or the time limit (the last two end the run); false when it ended. */
    bool reportProgress(double time, bool atEnd);

    const ManagerSettings &settings_;
    const Eigen::VectorXd goal_;
    PlanExchange &plans_;
    RobotStateChannel &robotState_;
    const SafetyLimit &safety_;
    Reporter &reporter_;
    RunControl &run_;
    CommandSink sink_;

    std::atomic<double> requestedScaling_{1.0};
    std::atomic<double> now_{0.0};
    // The step's own data.
    PlanPtr plan_;
    double tau_{0.0};
    double scaling_{1.0};
    Eigen::VectorXd q_, qd_, qdd_;
    trajectory::SampleHint hint_;
    bool reportedStopped_{false};
};
}  // namespace ompl_replan::manager::detail

#endif
