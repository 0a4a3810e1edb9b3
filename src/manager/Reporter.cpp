// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "Reporter.h"

#include <algorithm>
#include <utility>

namespace ompl_replan::manager::detail
{
bool EventRing::push(const Event &e)
{
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) % buffer_.size();
    if (next == tail_.load(std::memory_order_acquire))
        return false;
    buffer_[head] = e;
    head_.store(next, std::memory_order_release);
    return true;
}

bool EventRing::pop(Event &e)
{
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire))
        return false;
    e = buffer_[tail];
    tail_.store((tail + 1) % buffer_.size(), std::memory_order_release);
    return true;
}

void Reporter::emit(const Event &e)
{
    std::scoped_lock lock(eventMutex_);
    events_.push_back(e);
}

void Reporter::deliver(const std::vector<EventObserver> &observers)
{
    std::vector<Event> batch;
    {
        std::scoped_lock lock(eventMutex_);
        batch.swap(events_);
    }
    Event e;
    while (executionEvents_.pop(e))
        batch.push_back(e);
    std::stable_sort(batch.begin(), batch.end(), [](const Event &a, const Event &b) { return a.time < b.time; });
    for (const Event &event : batch)
    {
        count(event);
        for (const auto &observer : observers)
            observer(event);
    }
}

void Reporter::count(const Event &event)
{
    // Events that only count.
    static constexpr std::pair<EventType, std::size_t ManagerStatistics::*> COUNTERS[] = {
        {EventType::STOPPING, &ManagerStatistics::stops},
        {EventType::CYCLE_OVERRUN, &ManagerStatistics::cycleOverruns},
        {EventType::SWITCH_MISSED, &ManagerStatistics::missedSwitches},
        {EventType::ESCAPE_STARTED, &ManagerStatistics::escapes},
        {EventType::SEPARATION_STOP, &ManagerStatistics::separationStops},
        {EventType::REPORTED_PATH, &ManagerStatistics::reportedPaths}};
    std::scoped_lock lock(statsMutex_);
    for (const auto &[type, counter] : COUNTERS)
        if (event.type == type)
            ++(stats_.*counter);
    if (event.type == EventType::OBSTRUCTION && obstructionStart_ < 0.0)
        obstructionStart_ = event.time;
    if (event.type == EventType::PATH_SWITCHED || event.type == EventType::PATH_CLEARED)
    {
        if (obstructionStart_ >= 0.0)
            stats_.obstructionToPathTimes.push_back(event.time - obstructionStart_);
        obstructionStart_ = -1.0;
        if (event.type == EventType::PATH_SWITCHED)
            ++stats_.pathSwitches;
    }
}
}  // namespace ompl_replan::manager::detail
