// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "RunControl.h"

namespace ompl_replan::manager::detail
{
bool RunControl::begin()
{
    ManagerState idle = ManagerState::IDLE;
    if (!state_.compare_exchange_strong(idle, ManagerState::RUNNING))
        return false;
    stopRequested_ = false;
    return true;
}

void RunControl::finish(ManagerState state)
{
    ManagerState running = ManagerState::RUNNING;
    if (state_.compare_exchange_strong(running, state))
        requestStop();
    notifyDone();
}

void RunControl::requestStop()
{
    {
        std::scoped_lock lock(sleepMutex_);
        stopRequested_ = true;
    }
    sleepCondition_.notify_all();
    terminateRunningCondition();
}

void RunControl::markStopped()
{
    ManagerState running = ManagerState::RUNNING;
    state_.compare_exchange_strong(running, ManagerState::STOPPED);
}

void RunControl::sleepUntil(Clock::time_point until)
{
    std::unique_lock lock(sleepMutex_);
    sleepCondition_.wait_until(lock, until, [this] { return stopRequested_.load(); });
}

bool RunControl::waitWhileRunning(double timeout)
{
    std::unique_lock lock(doneMutex_);
    auto done = [this] { return state_.load() != ManagerState::RUNNING; };
    if (timeout < 0.0)
        doneCondition_.wait(lock, done);
    else if (!doneCondition_.wait_for(lock, std::chrono::duration<double>(timeout), done))
        return false;
    return true;
}

void RunControl::notifyDone()
{
    std::scoped_lock lock(doneMutex_);
    doneCondition_.notify_all();
}

void RunControl::setRunningCondition(ompl::base::PlannerTerminationCondition *ptc)
{
    std::scoped_lock lock(ptcMutex_);
    runningPtc_ = ptc;
    if (ptc && stopRequested_)
        ptc->terminate();
}

void RunControl::terminateRunningCondition()
{
    std::scoped_lock lock(ptcMutex_);
    if (runningPtc_)
        runningPtc_->terminate();
}
}  // namespace ompl_replan::manager::detail
