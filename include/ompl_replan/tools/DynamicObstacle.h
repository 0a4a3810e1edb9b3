// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_DYNAMIC_OBSTACLE_
#define OMPL_REPLAN_TOOLS_DYNAMIC_OBSTACLE_

#include "ompl_replan/detail/EnumNames.h"
#include "ompl_replan/robot/Geometry.h"

#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief How a simulated obstacle moves (design.md section 5). */
enum class MotionType
{
    /** Appears at given times at a random point of the robot's remaining path; optionally drifts at \e speed in
        a random direction, redrawn every \e directionChangeInterval. */
    SPAWN_ON_PATH,
    /** From \e from to \e to at \e speed, starting at \e startTime; stops at \e to, or bounces back and forth. */
    LINEAR,
    /** Along \e points at \e speed, starting at \e startTime; stops at the last one, or loops back to the first. */
    WAYPOINTS,
    /** \e count obstacles whose centres move inside \e region at \e speed, each in a random direction redrawn
        every \e directionChangeInterval, reflecting at the walls. */
    RANDOM_WALK
};

constexpr const char *toString(MotionType m)
{
    constexpr const char *names[] = {"spawn_on_path", "linear", "waypoints", "random_walk"};
    return ompl_replan::detail::enumName<MotionType::RANDOM_WALK>(m, names);
}

/** \brief The motion named \e name ("spawn_on_path", "linear", "waypoints", "random_walk", as toString()
    writes them). Throws ompl_replan::Exception, listing the known names, for any other. */
MotionType motionTypeFromString(const std::string &name);

/** \brief A dynamic obstacle of a simulated world, or a group of them (several spawns, several random walkers).

    Positions are those of the shape's centre in the world frame (the robot's base frame); the shape keeps the
    orientation \e orientation. Only the fields of the chosen motion are read; the factory functions fill them.
    Times are seconds of manager time. validate() throws ompl_replan::Exception for a bad value. */
struct DynamicObstacleSpec
{
    MotionType motion{MotionType::LINEAR};
    /** Name of the obstacle, or the prefix of the names of a group ("<id>_<k>"). Empty: a name is made from the
        motion and the spec's index in the world. */
    std::string id;
    robot::Shape shape{robot::Shape::sphere(0.05)};
    Eigen::Matrix3d orientation{Eigen::Matrix3d::Identity()};
    /** A person (collision::Obstacle::human): speed and separation monitoring applies to it. Carried to the
        obstacles of both scenes (every obstacle of a group). */
    bool human{false};
    /** m/s. Positive for LINEAR, WAYPOINTS and RANDOM_WALK; zero (static) or positive for SPAWN_ON_PATH. */
    double speed{0.0};
    /** LINEAR, WAYPOINTS, RANDOM_WALK: the obstacle is in the world from this time on (at its position then). */
    double appearTime{0.0};
    /** LINEAR, WAYPOINTS: the motion starts at this time (before it, the obstacle waits at its first point). */
    double startTime{0.0};

    /** SPAWN_ON_PATH: one obstacle appears at each of these times (strictly positive). */
    std::vector<double> spawnTimes;
    /** SPAWN_ON_PATH: the configuration is drawn at an abscissa uniform in [min, max] x the remaining length, past
        the robot's projection on its current path (0 <= min <= max <= 1). */
    double pathFractionMin{0.2};
    double pathFractionMax{0.8};
    /** SPAWN_ON_PATH: the obstacle's centre stays at least this far (m) from the robot's tool tip now and at the
        goal. Negative: twice the radius of the shape's bounding sphere. For a fair benchmark make it larger than
        what the robot travels while it brakes and while the perception delay runs. */
    double minDistance{-1.0};
    /** SPAWN_ON_PATH: the obstacle's surface (with the perception padding) stays at least this far (m, FCL
        distance) from every link of the robot now, so that no link is about to run into it (it never touches the
        robot at the goal either). Negative: the radius of the shape's bounding sphere. */
    double minClearance{-1.0};
    /** SPAWN_ON_PATH: the obstacle is placed further along the path (joint space) than this many times the robot's
        stopping distance at its current velocity, and touches none of the path's states up to there, so that the
        robot can still stop before it (>= 0; 0: no such limit). */
    double stoppingDistanceFactor{2.0};

    /** LINEAR: the segment. */
    Eigen::Vector3d from{Eigen::Vector3d::Zero()};
    Eigen::Vector3d to{Eigen::Vector3d::Zero()};
    /** LINEAR: go back and forth between \e from and \e to instead of stopping at \e to. */
    bool bounce{false};

    /** WAYPOINTS: at least two points. */
    std::vector<Eigen::Vector3d> points;
    /** WAYPOINTS: after the last point, go on to the first one and around again. */
    bool loop{false};
    /** WAYPOINTS: seconds waited on reaching each point (one per point; the first point's wait starts at
        \e startTime, a loop waits at the first point again each round); empty: no waits. */
    std::vector<double> pauses;

    /** RANDOM_WALK: number of obstacles (at least one). */
    std::size_t count{1};
    /** RANDOM_WALK: the box the centres move in (lower <= upper in every coordinate). SPAWN_ON_PATH with a speed:
        the box the centres are reflected in, or an empty box (the default) for none. */
    Eigen::AlignedBox3d region;
    /** RANDOM_WALK, moving SPAWN_ON_PATH: seconds between direction changes (a new direction uniform on the
        sphere); 0 keeps the first direction (only for SPAWN_ON_PATH). */
    double directionChangeInterval{0.75};

    /** \brief Obstacles appearing on the remaining path at \e times; \e speed > 0 makes them drift. */
    static DynamicObstacleSpec spawnOnPath(const robot::Shape &shape, std::vector<double> times, double speed = 0.0,
                                           const std::string &id = "");
    static DynamicObstacleSpec linear(const robot::Shape &shape, const Eigen::Vector3d &from, const Eigen::Vector3d &to,
                                      double speed, double startTime = 0.0, bool bounce = false,
                                      const std::string &id = "");
    static DynamicObstacleSpec waypoints(const robot::Shape &shape, std::vector<Eigen::Vector3d> points, double speed,
                                         bool loop = false, double startTime = 0.0, const std::string &id = "");
    static DynamicObstacleSpec randomWalk(const robot::Shape &shape, std::size_t count,
                                          const Eigen::AlignedBox3d &region, double speed,
                                          double directionChangeInterval = 0.75, const std::string &id = "");

    /** \brief Throws ompl_replan::Exception naming \e context and the field for a bad shape, a negative, zero or
        non-finite speed where a motion needs one, negative or non-finite times, unsorted or non-positive spawn
        times, path fractions outside [0, 1] or reversed, non-finite spawn distances, fewer than two waypoints,
        pauses that are negative or not one per waypoint, a region whose lower corner exceeds its upper one, a zero
       count, or a non-rotation orientation. */
    void validate(const std::string &context) const;
};
}  // namespace ompl_replan::tools

#endif
