// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_REPORTER_
#define OMPL_REPLAN_MANAGER_REPORTER_

#include "ompl_replan/manager/Events.h"
#include "ompl_replan/manager/ReplanManager.h"

#include <array>
#include <atomic>
#include <mutex>
#include <vector>

namespace ompl_replan::manager::detail
{
/** Single-producer single-consumer ring of events: the execution step pushes without locks or allocation. */
class EventRing
{
public:
    /** False when the ring is full: the event is dropped. */
    bool push(const Event &e);
    bool pop(Event &e);

private:
    std::array<Event, 1024> buffer_{};
    std::atomic<std::size_t> head_{0};
    std::atomic<std::size_t> tail_{0};
};

/** Events and statistics: the parts report events here (the execution step through its own lock-free ring), and
    deliver() hands them to the observers in time order and counts what the statistics count. Statistics that are
    not events are updated under a short lock with update(). */
class Reporter
{
public:
    /** Any thread but the execution step's. */
    void emit(const Event &e);
    /** The execution step only: never waits, never allocates. */
    void emitFromExecution(const Event &e)
    {
        executionEvents_.push(e);
    }
    /** Hands the events reported so far to \e observers, in time order (the thread that runs observers). */
    void deliver(const std::vector<EventObserver> &observers);

    template <typename F>
    void update(F &&change)
    {
        std::scoped_lock lock(statsMutex_);
        change(stats_);
    }
    ManagerStatistics statistics() const
    {
        std::scoped_lock lock(statsMutex_);
        return stats_;
    }

private:
    void count(const Event &event);

    std::mutex eventMutex_;
    std::vector<Event> events_;
    EventRing executionEvents_;
    mutable std::mutex statsMutex_;
    ManagerStatistics stats_;
    /** Time of the first obstruction not yet resolved, or -1 (delivering thread only). */
    double obstructionStart_{-1.0};
};
}  // namespace ompl_replan::manager::detail

#endif
