// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_EVENTS_
#define OMPL_REPLAN_MANAGER_EVENTS_

#include "ompl_replan/detail/EnumNames.h"
#include "ompl_replan/planners/Replanner.h"

#include <cstdint>
#include <functional>
#include <optional>

namespace ompl_replan::manager
{
/** \brief What happened. */
enum class EventType
{
    /** The scene check found the path ahead blocked (value: the blocked path abscissa). */
    OBSTRUCTION,
    /** The path ahead is free again after an obstruction (revision: the snapshot that shows it free). */
    PATH_CLEARED,
    /** A replan() call starts (revision: the snapshot its request cites). */
    REPLAN_STARTED,
    /** value: the call's duration (s, virtual with BudgetMode::WORK in the simulated clock); status: its outcome. */
    REPLAN_FINISHED,
    /** The execution switched to a new path (value: the new path's length). */
    PATH_SWITCHED,
    /** The robot brakes to stop before an obstruction (value: the blocked path abscissa). */
    STOPPING,
    /** The robot has stopped (velocity zero). */
    STOPPED,
    /** The robot moves again after a stop. */
    RESUMED,
    GOAL_REACHED,
    /** The episode failed: time limit, or no way to the goal (value: time). */
    FAILED,
    /** The replanner threw (value: the call's duration), or returned a path the manager rejected (invalid, not
        starting at the replanning configuration, not reaching the goal). */
    REPLANNER_FAULT,
    /** A replan() call ran past its budget (value: its measured duration; status: its outcome). */
    REPLAN_OVERRUN,
    /** An execution cycle took longer than its period (value: the cycle's duration). */
    CYCLE_OVERRUN,
    /** A speed scaling outside [0, 1] or NaN was requested and clamped (value: the requested scaling). */
    SPEED_SCALING_CLAMPED,
    /** A new trajectory was dropped before it was followed: it came too late to be spliced in continuously, it
        was built on a plan no longer active, or the scene check found it blocked on a newer snapshot before its
        switch instant (it is rebuilt). */
    SWITCH_MISSED,
    /** A moving obstacle is predicted to reach the robot where it stands or brakes, and the robot takes a path to
        a nearby configuration clear of it (value: the predicted contact time, manager time). */
    ESCAPE_STARTED,
    /** The robot brakes to a protective stop because a person is closer than the protective separation distance
        (speed and separation monitoring; value: the separation, m). */
    SEPARATION_STOP,
    /** A path the replanner reported during its call was checked, timed and published before the call ended
        (value: how long into the call it was reported, s, virtual with BudgetMode::WORK in the simulated clock;
        pathVersion: the published path). */
    REPORTED_PATH
};

constexpr const char *toString(EventType t)
{
    constexpr const char *names[] = {
        "obstruction",     "path cleared",    "replan started", "replan finished",       "path switched",
        "stopping",        "stopped",         "resumed",        "goal reached",          "failed",
        "replanner fault", "replan overrun",  "cycle overrun",  "speed scaling clamped", "switch missed",
        "escape started",  "separation stop", "reported path"};
    return ompl_replan::detail::enumName<EventType::REPORTED_PATH>(t, names);
}

/** \brief One event, a small value type (events are queued without allocation). Each carries only its own
    payload: \e value, \e revision and \e pathVersion mean what its EventType says (0 where it says nothing), and
    \e status is set only for the outcome of a replan() call (REPLAN_FINISHED, REPLAN_OVERRUN). */
struct Event
{
    Event() = default;
    Event(EventType type, double time, double value = 0.0, std::uint64_t revision = 0, std::uint64_t pathVersion = 0,
          std::optional<planners::ReplanStatus> status = std::nullopt)
      : type(type), time(time), value(value), revision(revision), pathVersion(pathVersion), status(status)
    {
    }

    EventType type{EventType::OBSTRUCTION};
    /** Manager time (s) when it happened. */
    double time{0.0};
    /** Meaning depends on the type (see EventType); 0 for types that name none. */
    double value{0.0};
    /** The scene revision concerned (obstruction, replan, withdrawn switch), or 0. */
    std::uint64_t revision{0};
    /** The path version concerned, or 0. */
    std::uint64_t pathVersion{0};
    /** The outcome of the replan() call, for REPLAN_FINISHED and REPLAN_OVERRUN only. */
    std::optional<planners::ReplanStatus> status;
};

/** \brief Receives events, off the execution step (from the scene-check thread in real time, between steps in
    the simulated clock). */
using EventObserver = std::function<void(const Event &)>;
}  // namespace ompl_replan::manager

#endif
