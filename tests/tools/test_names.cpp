// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The name of every enumerator of the public enums, as toString() writes it: the events, the results files and the
// scenario files show (and read back) these strings, so each one is pinned here.
#include "ompl_replan/manager/Events.h"
#include "ompl_replan/manager/ManagerSettings.h"
#include "ompl_replan/manager/ReplanManager.h"
#include "ompl_replan/planners/Replanner.h"
#include "ompl_replan/robot/Geometry.h"
#include "ompl_replan/tools/DynamicObstacle.h"
#include "ompl_replan/tools/SimulatedWorld.h"
#include "ompl_replan/trajectory/TimeParameterization.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

using namespace ompl_replan;

namespace
{
/** Each enumerator with its name, in the enum's order, and the name of a value past the last one. */
template <typename Enum>
void expectNames(const std::vector<std::pair<Enum, const char *>> &names, const char *unknown = "unknown")
{
    for (std::size_t i = 0; i < names.size(); ++i)
    {
        EXPECT_EQ(static_cast<std::size_t>(names[i].first), i) << names[i].second;
        EXPECT_STREQ(toString(names[i].first), names[i].second);
    }
    EXPECT_STREQ(toString(static_cast<Enum>(names.size())), unknown);
    EXPECT_STREQ(toString(static_cast<Enum>(-1)), unknown);
}

// toString() stays usable in constant expressions.
static_assert(toString(manager::EventType::SEPARATION_STOP)[0] == 's');
static_assert(toString(static_cast<robot::ShapeType>(7))[0] == 'u');
}  // namespace

TEST(Names, ManagerEnums)
{
    using manager::ManagerState;
    expectNames<ManagerState>({{ManagerState::IDLE, "idle"},
                               {ManagerState::RUNNING, "running"},
                               {ManagerState::GOAL_REACHED, "goal reached"},
                               {ManagerState::FAILED, "failed"},
                               {ManagerState::STOPPED, "stopped"}});
    using manager::ClockMode;
    expectNames<ClockMode>(
        {{ClockMode::REAL_TIME, "real"}, {ClockMode::SIMULATED, "simulated"}, {ClockMode::MANUAL, "manual"}});
    using manager::EventType;
    expectNames<EventType>({{EventType::OBSTRUCTION, "obstruction"},
                            {EventType::PATH_CLEARED, "path cleared"},
                            {EventType::REPLAN_STARTED, "replan started"},
                            {EventType::REPLAN_FINISHED, "replan finished"},
                            {EventType::PATH_SWITCHED, "path switched"},
                            {EventType::STOPPING, "stopping"},
                            {EventType::STOPPED, "stopped"},
                            {EventType::RESUMED, "resumed"},
                            {EventType::GOAL_REACHED, "goal reached"},
                            {EventType::FAILED, "failed"},
                            {EventType::REPLANNER_FAULT, "replanner fault"},
                            {EventType::REPLAN_OVERRUN, "replan overrun"},
                            {EventType::CYCLE_OVERRUN, "cycle overrun"},
                            {EventType::SPEED_SCALING_CLAMPED, "speed scaling clamped"},
                            {EventType::SWITCH_MISSED, "switch missed"},
                            {EventType::ESCAPE_STARTED, "escape started"},
                            {EventType::SEPARATION_STOP, "separation stop"},
                            {EventType::REPORTED_PATH, "reported path"}});
}

TEST(Names, ReplannerEnums)
{
    using planners::ReplanStatus;
    expectNames<ReplanStatus>({{ReplanStatus::NEW_PATH, "NEW_PATH"},
                               {ReplanStatus::KEPT_PATH, "KEPT_PATH"},
                               {ReplanStatus::FAILED, "FAILED"},
                               {ReplanStatus::TIMEOUT, "TIMEOUT"}},
                              "UNKNOWN");
    using planners::ReplanTrigger;
    expectNames<ReplanTrigger>(
        {{ReplanTrigger::ON_OBSTRUCTION, "ON_OBSTRUCTION"}, {ReplanTrigger::CONTINUOUS, "CONTINUOUS"}}, "UNKNOWN");
}

TEST(Names, WorldEnums)
{
    using robot::ShapeType;
    expectNames<ShapeType>({{ShapeType::SPHERE, "sphere"},
                            {ShapeType::BOX, "box"},
                            {ShapeType::CYLINDER, "cylinder"},
                            {ShapeType::CAPSULE, "capsule"},
                            {ShapeType::MESH, "mesh"}});
    using tools::MotionType;
    expectNames<MotionType>({{MotionType::SPAWN_ON_PATH, "spawn_on_path"},
                             {MotionType::LINEAR, "linear"},
                             {MotionType::WAYPOINTS, "waypoints"},
                             {MotionType::RANDOM_WALK, "random_walk"}});
    using tools::VelocitySource;
    expectNames<VelocitySource>(
        {{VelocitySource::GIVEN, "given"}, {VelocitySource::ESTIMATED, "estimated"}, {VelocitySource::NONE, "none"}});
    using trajectory::TimeParameterizationType;
    expectNames<TimeParameterizationType>({{TimeParameterizationType::PATH_FOLLOWING, "path_following"}});
}
