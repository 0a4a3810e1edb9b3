// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/DynamicObstacle.h"

#include "ompl_replan/Exception.h"

#include <cmath>
#include <sstream>

namespace ompl_replan::tools
{
namespace
{
constexpr MotionType ALL_MOTIONS[] = {MotionType::SPAWN_ON_PATH, MotionType::LINEAR, MotionType::WAYPOINTS,
                                      MotionType::RANDOM_WALK};

std::string str(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string str(const Eigen::Vector3d &v)
{
    std::ostringstream s;
    s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
    return s.str();
}

/** The fields every factory sets: the motion, the shape, the speed and the name. */
DynamicObstacleSpec withMotion(MotionType motion, const robot::Shape &shape, double speed, const std::string &id)
{
    DynamicObstacleSpec s;
    s.motion = motion;
    s.id = id;
    s.shape = shape;
    s.speed = speed;
    return s;
}
}  // namespace

MotionType motionTypeFromString(const std::string &name)
{
    std::string known;
    for (MotionType m : ALL_MOTIONS)
    {
        if (name == toString(m))
            return m;
        known += std::string(known.empty() ? "" : ", ") + toString(m);
    }
    throw Exception("unknown obstacle motion '" + name + "'; known motions: " + known);
}

DynamicObstacleSpec DynamicObstacleSpec::spawnOnPath(const robot::Shape &shape, std::vector<double> times, double speed,
                                                     const std::string &id)
{
    DynamicObstacleSpec s = withMotion(MotionType::SPAWN_ON_PATH, shape, speed, id);
    s.spawnTimes = std::move(times);
    return s;
}

DynamicObstacleSpec DynamicObstacleSpec::linear(const robot::Shape &shape, const Eigen::Vector3d &from,
                                                const Eigen::Vector3d &to, double speed, double startTime, bool bounce,
                                                const std::string &id)
{
    DynamicObstacleSpec s = withMotion(MotionType::LINEAR, shape, speed, id);
    s.from = from;
    s.to = to;
    s.startTime = startTime;
    s.bounce = bounce;
    return s;
}

DynamicObstacleSpec DynamicObstacleSpec::waypoints(const robot::Shape &shape, std::vector<Eigen::Vector3d> points,
                                                   double speed, bool loop, double startTime, const std::string &id)
{
    DynamicObstacleSpec s = withMotion(MotionType::WAYPOINTS, shape, speed, id);
    s.points = std::move(points);
    s.loop = loop;
    s.startTime = startTime;
    return s;
}

DynamicObstacleSpec DynamicObstacleSpec::randomWalk(const robot::Shape &shape, std::size_t count,
                                                    const Eigen::AlignedBox3d &region, double speed,
                                                    double directionChangeInterval, const std::string &id)
{
    DynamicObstacleSpec s = withMotion(MotionType::RANDOM_WALK, shape, speed, id);
    s.count = count;
    s.region = region;
    s.directionChangeInterval = directionChangeInterval;
    return s;
}

void DynamicObstacleSpec::validate(const std::string &context) const
{
    const std::string what = context + " (" + toString(motion) + (id.empty() ? "" : " '" + id + "'") + ")";
    auto fail = [&](const std::string &message) { throw Exception(what + ": " + message); };
    bool knownMotion = false;
    for (MotionType m : ALL_MOTIONS)
        knownMotion = knownMotion || m == motion;
    if (!knownMotion)
        fail("unknown motion type " + std::to_string(static_cast<int>(motion)));
    shape.validate(what);
    if (!orientation.allFinite() || !orientation.isUnitary(1e-6) || orientation.determinant() < 0.0)
        fail("the orientation is not a rotation matrix");
    if (!std::isfinite(speed) || speed < 0.0)
        fail("speed " + str(speed) + " must be finite and non-negative");
    if (motion != MotionType::SPAWN_ON_PATH && speed <= 0.0)
        fail("speed must be positive (got " + str(speed) + ")");
    if (!std::isfinite(appearTime) || appearTime < 0.0)
        fail("appear time " + str(appearTime) + " must be finite and non-negative");
    if (!std::isfinite(startTime) || startTime < 0.0)
        fail("start time " + str(startTime) + " must be finite and non-negative");
    auto checkRegion = [&](bool required)
    {
        if (region.isEmpty())
        {
            if (required)
                fail("region lower corner " + str(region.min()) + " exceeds its upper corner " + str(region.max()));
            return;
        }
        if (!region.min().allFinite() || !region.max().allFinite())
            fail("the region is not finite");
    };
    auto checkInterval = [&](bool allowZero)
    {
        if (!std::isfinite(directionChangeInterval) || directionChangeInterval < 0.0 ||
            (!allowZero && directionChangeInterval == 0.0))
            fail("direction change interval " + str(directionChangeInterval) + " must be " +
                 (allowZero ? "non-negative" : "positive") + " and finite");
    };
    switch (motion)
    {
        case MotionType::SPAWN_ON_PATH:
            if (spawnTimes.empty())
                fail("no spawn time");
            for (std::size_t i = 0; i < spawnTimes.size(); ++i)
            {
                if (!std::isfinite(spawnTimes[i]) || spawnTimes[i] <= 0.0)
                    fail("spawn time " + str(spawnTimes[i]) + " must be positive and finite");
                if (i > 0 && spawnTimes[i] < spawnTimes[i - 1])
                    fail("spawn times must be sorted (" + str(spawnTimes[i]) + " after " + str(spawnTimes[i - 1]) +
                         ")");
            }
            if (!(pathFractionMin >= 0.0 && pathFractionMin <= pathFractionMax && pathFractionMax <= 1.0))
                fail("path fractions [" + str(pathFractionMin) + ", " + str(pathFractionMax) +
                     "] must satisfy 0 <= min <= max <= 1");
            if (!std::isfinite(minDistance))
                fail("minimum distance must be finite");
            if (!std::isfinite(minClearance))
                fail("minimum clearance must be finite");
            if (!std::isfinite(stoppingDistanceFactor) || stoppingDistanceFactor < 0.0)
                fail("stopping distance factor " + str(stoppingDistanceFactor) + " must be finite and non-negative");
            if (speed > 0.0)
            {
                checkRegion(false);
                checkInterval(true);
            }
            break;
        case MotionType::LINEAR:
            if (!from.allFinite() || !to.allFinite())
                fail("the segment's ends must be finite");
            break;
        case MotionType::WAYPOINTS:
            if (points.size() < 2)
                fail("needs at least two waypoints (got " + std::to_string(points.size()) + ")");
            for (const auto &p : points)
                if (!p.allFinite())
                    fail("waypoint " + str(p) + " is not finite");
            if (!pauses.empty() && pauses.size() != points.size())
                fail("pauses has " + std::to_string(pauses.size()) + " values but there are " +
                     std::to_string(points.size()) + " waypoints (give one per waypoint, or none)");
            for (double p : pauses)
                if (!std::isfinite(p) || p < 0.0)
                    fail("pause " + str(p) + " must be finite and non-negative");
            break;
        case MotionType::RANDOM_WALK:
            if (count == 0)
                fail("count must be at least 1");
            checkRegion(true);
            checkInterval(false);
            break;
    }
}
}  // namespace ompl_replan::tools
