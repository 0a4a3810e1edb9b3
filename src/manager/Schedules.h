// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_SCHEDULES_
#define OMPL_REPLAN_MANAGER_SCHEDULES_

#include "ReplanStep.h"
#include "RunControl.h"

#include "ompl_replan/manager/ManagerSettings.h"

#include <optional>
#include <thread>
#include <vector>

namespace ompl_replan::manager::detail
{
/** What a schedule runs: the manager's steps. ClockMode::MANUAL has no schedule: the caller calls them. */
class Steps
{
public:
    virtual ~Steps() = default;
    virtual void execute(double time, double dt) = 0;
    /** The world update, then the scene check. */
    virtual void check(double time) = 0;
    virtual void deliverEvents() = 0;
    /** Prepares and makes a replan() call; nothing when there is nothing to replan. */
    virtual std::optional<PendingReplan> replan(double time) = 0;
    /** Delivers what of a call made by replan() is due at \e time (everything when \e all): ReplanStep::deliver().
        Returns whether the call is done with. */
    virtual bool deliver(PendingReplan &pending, double time, bool all) = 0;
};

/** ClockMode::REAL_TIME: one thread per loop on the wall clock, each at its own rate, appended to \e threads (the
    caller joins them once \e run has a stop request). */
void startRealTime(Steps &steps, const ManagerSettings &settings, RunControl &run, std::vector<std::thread> &threads);

/** ClockMode::SIMULATED: the same steps in this thread on a virtual clock, in a fixed order per execution tick
    (deliver what a replan has due, world update + check, start a replan, execute, deliver events). A path a
    replanner reported is delivered after the time into the call it was reported, the result after the call's
    PendingReplan::duration. Returns when \e run has a stop request; an exception from a step
    ends the run as FAILED. */
void runSimulated(Steps &steps, const ManagerSettings &settings, RunControl &run);
}  // namespace ompl_replan::manager::detail

#endif
