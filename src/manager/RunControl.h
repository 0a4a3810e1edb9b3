// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_RUN_CONTROL_
#define OMPL_REPLAN_MANAGER_RUN_CONTROL_

#include "ompl_replan/manager/ReplanManager.h"

#include <ompl/base/PlannerTerminationCondition.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace ompl_replan::manager::detail
{
using Clock = std::chrono::steady_clock;

/** The state of a run and how it ends: the manager state, the stop request that wakes sleeping loops, the
    termination condition of the replan() call in flight (terminated on stop or at the end of the episode), and
    the wait for completion. */
class RunControl
{
public:
    ManagerState state() const
    {
        return state_.load();
    }
    bool running() const
    {
        return state_.load(std::memory_order_relaxed) == ManagerState::RUNNING;
    }
    /** IDLE to RUNNING; false if the manager was started before. */
    bool begin();
    /** RUNNING to \e state (GOAL_REACHED, FAILED): stops the loops and the replan() call in flight. */
    void finish(ManagerState state);
    /** Stops the loops and the call in flight; RUNNING becomes STOPPED once the caller has joined the loops
        (markStopped()). */
    void requestStop();
    void markStopped();
    bool stopRequested() const
    {
        return stopRequested_.load();
    }

    /** Sleeps until \e until or a stop request. */
    void sleepUntil(Clock::time_point until);
    /** Blocks until the state is no longer RUNNING; false on \e timeout (s; negative: none). */
    bool waitWhileRunning(double timeout);
    void notifyDone();

    /** Registers the termination condition of the replan() call about to start (terminated at once if a stop was
        requested), or null when it returned. */
    void setRunningCondition(ompl::base::PlannerTerminationCondition *ptc);

private:
    void terminateRunningCondition();

    std::atomic<ManagerState> state_{ManagerState::IDLE};
    std::atomic<bool> stopRequested_{false};
    /** stopRequested_ is set under sleepMutex_, so that no loop misses the wake-up. */
    std::mutex sleepMutex_;
    std::condition_variable sleepCondition_;
    std::mutex doneMutex_;
    std::condition_variable doneCondition_;
    std::mutex ptcMutex_;
    ompl::base::PlannerTerminationCondition *runningPtc_{nullptr};
};
}  // namespace ompl_replan::manager::detail

#endif
