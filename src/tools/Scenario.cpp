// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/Scenario.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/FCLStateValidityChecker.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/planners/ReplannerPlugin.h"
#include "ompl_replan/planners/ReplannerRegistry.h"
#include "ompl_replan/robot/StateSpace.h"
#include "robot/RegularFile.h"
#include "tools/YamlReader.h"

#include <ompl/base/SpaceInformation.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace ompl_replan::tools
{
namespace
{
bool readable(const std::string &path)
{
    return static_cast<bool>(std::ifstream(path));
}

std::string directoryOf(const std::string &path)
{
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// What a scenario may hold (docs/scenarios.md, "Limits"). Beyond these a value is a typing mistake: it would hand FCL
// magnitudes it is not made for (obstacles at 1e200 m or of radius 1e160 have been seen to crash it) or make the
// simulation run for ever.
/** m: |x|, |y|, |z| of a position, a waypoint, a region's corner, a point robot's bounds, a mesh vertex. */
constexpr double MAX_COORDINATE = 1e4;
/** m: a box's side, a radius, a length. */
constexpr double MAX_SIZE = 1e3;
/** m/s: a dynamic obstacle's speed, a point robot's velocity limit. */
constexpr double MAX_SPEED = 100.0;
/** m/s^2 (rad/s^2 for a revolute joint): an acceleration limit. */
constexpr double MAX_ACCELERATION = 1e3;
/** Bytes of a scenario file (the shipped ones have a few kB). */
constexpr std::uintmax_t MAX_FILE_SIZE = 16u << 20;
/** Episodes of a scenario. */
constexpr std::uint64_t MAX_EPISODES = 100000;
/** Episode i is seeded with seed + i, which OMPL's RNG::setSeed() takes as a 32-bit number. */
constexpr std::uint64_t MAX_SEED = 4294967295u;
/** Obstacles of one dynamic obstacle entry: a random walk's count, a spawn_on_path's times. */
constexpr std::uint64_t MAX_GROUP = 1000;
/** Termination-condition checks per replan() call with budget: work. */
constexpr std::uint64_t MAX_WORK_BUDGET = 10000000;
/** s: a time limit, a time of a dynamic obstacle's motion, the initial planning time. */
constexpr double MAX_TIME = 3600.0;
/** s: the shortest interval between repeated events (direction changes, replans). */
constexpr double MIN_INTERVAL = 1e-3;
/** Hz: the fastest execution and scene check rates. */
constexpr double MAX_RATE = 1e4;
/** |component| of an orientation quaternion (written unnormalised at will, but not so large that its norm
    overflows). */
constexpr double MAX_QUATERNION = 1e3;

const Range COORDINATE = closed(-MAX_COORDINATE, MAX_COORDINATE, "m");
const Range SIZE = positive(MAX_SIZE, "m");
const Range SPEED = positive(MAX_SPEED, "m/s");
const Range ACCELERATION = positive(MAX_ACCELERATION, "m/s^2 or rad/s^2");
/** A time of an obstacle's motion (a start, an appearance, a pause). */
const Range TIME = closed(0.0, MAX_TIME, "s");
/** Seconds between two things that repeat (a direction change, a replanning period). */
const Range INTERVAL = closed(MIN_INTERVAL, MAX_TIME, "s");

robot::Shape readShape(const YamlReader &r, const YAML::Node &node, const std::string &context, const std::string &dir)
{
    const std::string type = r.text(r.required(node, "shape", context), "'shape'");
    robot::Shape shape;
    if (type == "box")
    {
        const auto s = r.vector3(r.required(node, "size", context), "box 'size'", SIZE);
        shape = robot::Shape::box(s.x(), s.y(), s.z());
    }
    else if (type == "sphere")
        shape = robot::Shape::sphere(r.number(r.required(node, "radius", context), "'radius'", SIZE));
    else if (type == "cylinder" || type == "capsule")
    {
        // A capsule of no cylindrical part is a sphere; a cylinder needs a length.
        const double radius = r.number(r.required(node, "radius", context), "'radius'", SIZE);
        const double length = r.number(r.required(node, "length", context), "'length'",
                                       type == "cylinder" ? SIZE : closed(0.0, MAX_SIZE, "m"));
        shape = type == "cylinder" ? robot::Shape::cylinder(radius, length) : robot::Shape::capsule(radius, length);
    }
    else if (type == "mesh")
    {
        std::string file = r.text(r.required(node, "file", context), "mesh 'file'");
        if (!file.empty() && file[0] != '/')
            file = dir + "/" + file;
        Eigen::Vector3d scale = node["scale"] ? r.vector3(node["scale"], "mesh 'scale'", closed(-MAX_SIZE, MAX_SIZE))
                                              : Eigen::Vector3d::Ones();
        try
        {
            shape = robot::Shape::fromMesh(robot::loadMesh(file, scale));
        }
        catch (const Exception &e)
        {
            r.fail(node, e.what());
        }
        for (const auto &v : shape.mesh->vertices)
            if (!(v.cwiseAbs().maxCoeff() <= MAX_COORDINATE))
                r.fail(node, context + ": mesh '" + file + "' (scaled) has a vertex beyond " + str(MAX_COORDINATE) +
                                 " m of its origin (|x|, |y|, |z| must be <= " + str(MAX_COORDINATE) + " m)");
    }
    else
        r.fail(node["shape"], "unknown shape '" + type + "' (expected box, sphere, cylinder, capsule or mesh)");
    // Every shape key is allowed in an obstacle's map; those of another shape would be ignored.
    const std::map<std::string, std::vector<std::string>> keysOf = {{"box", {"size"}},
                                                                    {"sphere", {"radius"}},
                                                                    {"cylinder", {"radius", "length"}},
                                                                    {"capsule", {"radius", "length"}},
                                                                    {"mesh", {"file", "scale"}}};
    const auto &own = keysOf.at(type);
    for (const char *key : {"size", "radius", "length", "file", "scale"})
        if (node[key] && std::find(own.begin(), own.end(), key) == own.end())
        {
            std::string list;
            for (const auto &k : own)
                list += (list.empty() ? "'" : "' and '") + k;
            r.fail(node[key],
                   std::string("'") + key + "' is not a key of a " + type + " (a " + type + " takes " + list + "')");
        }
    try
    {
        shape.validate(context);
    }
    catch (const Exception &e)
    {
        r.fail(node, e.what());
    }
    return shape;
}

Eigen::Matrix3d readOrientation(const YamlReader &r, const YAML::Node &node)
{
    if (!node["orientation"])
        return Eigen::Matrix3d::Identity();
    const auto q = r.numbers(node["orientation"], "'orientation' (quaternion x y z w)",
                             closed(-MAX_QUATERNION, MAX_QUATERNION), 4);
    Eigen::Quaterniond quaternion(q[3], q[0], q[1], q[2]);
    if (quaternion.norm() < 1e-9)
        r.fail(node["orientation"], "'orientation' must be a non-zero quaternion x y z w");
    return quaternion.normalized().toRotationMatrix();
}

/** An obstacle's id: not empty (an empty one would be a generated name, or no name, without a word). */
std::string readId(const YamlReader &r, const YAML::Node &node)
{
    std::string id = r.text(node, "'id'");
    if (id.empty())
        r.fail(node, "'id' must not be empty (leave it out for a generated name)");
    return id;
}

const std::set<std::string> SHAPE_KEYS = {"shape", "size", "radius", "length", "file", "scale", "orientation", "id"};

std::set<std::string> withShapeKeys(std::set<std::string> keys)
{
    keys.insert(SHAPE_KEYS.begin(), SHAPE_KEYS.end());
    return keys;
}

/** The keys of a dynamic obstacle of any motion: the shape's and the person flag. */
std::set<std::string> withDynamicKeys(std::set<std::string> keys)
{
    keys.insert("human");
    return withShapeKeys(std::move(keys));
}

/** max_acceleration: one number for every joint, or a list. */
std::vector<double> readAccelerations(const YamlReader &r, const YAML::Node &node)
{
    return node.IsSequence() ? r.numbers(node, "'max_acceleration'", ACCELERATION)
                             : std::vector<double>{r.number(node, "'max_acceleration'", ACCELERATION)};
}

robot::RobotModelConstPtr readRobot(const YamlReader &r, const YAML::Node &node, const std::string &dir,
                                    const std::string &robotsDir)
{
    r.uniqueKeys(node, "robot");
    if (node["point"])
    {
        r.keys(node, {"point"}, "robot");
        const YAML::Node p = node["point"];
        r.keys(p, {"dimension", "radius", "lower", "upper", "max_velocity", "max_acceleration"}, "robot.point");
        const auto dimension = r.integer(r.required(p, "dimension", "robot.point"), "'dimension'", 1, 3);
        try
        {
            return robot::RobotModel::makePointRobot(
                static_cast<unsigned int>(dimension),
                r.number(r.required(p, "radius", "robot.point"), "'radius'", SIZE),
                r.numbers(r.required(p, "lower", "robot.point"), "'lower'", COORDINATE),
                r.numbers(r.required(p, "upper", "robot.point"), "'upper'", COORDINATE),
                r.number(p, "max_velocity", 1.0, positive(MAX_SPEED, "m/s")),
                r.number(p, "max_acceleration", robot::DEFAULT_MAX_ACCELERATION, ACCELERATION));
        }
        catch (const Exception &e)
        {
            r.fail(p, e.what());
        }
    }
    if (node["builtin"])
    {
        r.keys(node, {"builtin", "max_acceleration"}, "robot");
        const std::string which = r.text(node["builtin"], "'builtin'");
        if (which != "arm")
            r.fail(node["builtin"], "unknown built-in robot '" + which + "' (expected arm)");
        robot::RobotModelOptions options;
        if (node["max_acceleration"])
            options.maxAcceleration = readAccelerations(r, node["max_acceleration"]);
        try
        {
            return robot::RobotModel::makeDefaultArm(options);
        }
        catch (const Exception &e)
        {
            r.fail(node, e.what());
        }
    }
    r.keys(node, {"urdf", "base_link", "tip_link", "joints", "max_acceleration", "package_paths"}, "robot");
    const YAML::Node urdfNode = r.required(node, "urdf", "robot (give urdf, point or builtin)");
    const std::string urdf = r.text(urdfNode, "'urdf'");
    std::vector<std::string> candidates;
    if (!urdf.empty() && urdf[0] == '/')
        candidates.push_back(urdf);
    else
    {
        candidates.push_back(dir + "/" + urdf);
        candidates.push_back(robotsDir + "/" + urdf);
    }
    std::string found;
    for (const auto &c : candidates)
        if (readable(c))
        {
            found = c;
            break;
        }
    if (found.empty())
    {
        std::string list;
        for (const auto &c : candidates)
            list += (list.empty() ? "" : ", ") + c;
        r.fail(urdfNode, "robot file '" + urdf + "' not found (tried " + list + ")");
    }
    robot::RobotModelOptions options;
    if (node["base_link"])
        options.baseLink = r.text(node["base_link"], "'base_link'");
    if (node["tip_link"])
        options.tipLink = r.text(node["tip_link"], "'tip_link'");
    if (node["joints"])
    {
        if (!node["joints"].IsSequence() || node["joints"].size() == 0)
            r.fail(node["joints"], "'joints' must be a list of at least one joint name");
        for (const auto &j : node["joints"])
            options.joints.push_back(r.text(j, "a joint name"));
    }
    if (node["package_paths"] && !node["package_paths"].IsSequence())
        r.fail(node["package_paths"], "'package_paths' must be a list of folders");
    if (node["package_paths"])
        for (const auto &p : node["package_paths"])
        {
            std::string path = r.text(p, "a package path");
            options.packagePaths.push_back(!path.empty() && path[0] == '/' ? path : dir + "/" + path);
        }
    if (node["max_acceleration"])
        options.maxAcceleration = readAccelerations(r, node["max_acceleration"]);
    try
    {
        return robot::RobotModel::fromUrdfFile(found, options);
    }
    catch (const Exception &e)
    {
        r.fail(node, e.what());
    }
}

Eigen::VectorXd readConfiguration(const YamlReader &r, const YAML::Node &node, const std::string &what,
                                  const robot::RobotModel &robot)
{
    const auto values = r.numbers(node, what);
    if (values.size() != robot.getDimension())
        r.fail(node, what + " has " + std::to_string(values.size()) + " values but robot '" + robot.getName() +
                         "' has " + std::to_string(robot.getDimension()) + " joints");
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    for (unsigned int i = 0; i < robot.getDimension(); ++i)
    {
        const auto &j = robot.getVariableJoint(i);
        if (q[i] < j.lower || q[i] > j.upper)
            r.fail(node, what + ": joint '" + j.name + "' = " + std::to_string(q[i]) + " is outside its limits [" +
                             std::to_string(j.lower) + ", " + std::to_string(j.upper) + "]");
    }
    return q;
}

/** A region {lower, upper}: a box, so lower <= upper in every coordinate (a reversed one would be an empty box,
    which a spawn_on_path would take for no region at all). */
Eigen::AlignedBox3d readRegion(const YamlReader &r, const YAML::Node &node, const std::string &context)
{
    r.keys(node, {"lower", "upper"}, context + " region");
    const Eigen::Vector3d lower = r.vector3(r.required(node, "lower", "region"), "region 'lower'", COORDINATE);
    const Eigen::Vector3d upper = r.vector3(r.required(node, "upper", "region"), "region 'upper'", COORDINATE);
    for (int i = 0; i < 3; ++i)
        if (lower[i] > upper[i])
            r.fail(node, "'region': 'lower' must not exceed 'upper' in any coordinate (got " + str(lower[i]) + " > " +
                             str(upper[i]) + " in " + "xyz"[i] + ")");
    return {lower, upper};
}

DynamicObstacleSpec readDynamic(const YamlReader &r, const YAML::Node &node, std::size_t index, const std::string &dir)
{
    const std::string context = "dynamic obstacle " + std::to_string(index + 1);
    r.uniqueKeys(node, context);
    const std::string motion = r.text(r.required(node, "motion", context), "'motion'");
    const robot::Shape shape = readShape(r, node, context, dir);
    const std::string id = node["id"] ? readId(r, node["id"]) : "";
    DynamicObstacleSpec spec;
    if (motion == "spawn_on_path")
    {
        r.keys(node,
               withDynamicKeys({"motion", "times", "speed", "path_fraction", "min_distance", "region",
                                "direction_change_interval"}),
               context);
        const YAML::Node times = r.required(node, "times", context);
        if (times.IsSequence() && times.size() > MAX_GROUP)
            r.fail(times, "'times' must list at most " + std::to_string(MAX_GROUP) + " spawn times (got " +
                              std::to_string(times.size()) + ")");
        spec = DynamicObstacleSpec::spawnOnPath(shape, r.numbers(times, "'times'", positive(MAX_TIME, "s")),
                                                r.number(node, "speed", 0.0, closed(0.0, MAX_SPEED, "m/s")), id);
        if (node["path_fraction"])
        {
            const auto f = r.numbers(node["path_fraction"], "'path_fraction' [min, max]", closed(0.0, 1.0), 2);
            spec.pathFractionMin = f[0];
            spec.pathFractionMax = f[1];
        }
        spec.minDistance = r.number(node, "min_distance", spec.minDistance, closed(0.0, MAX_SIZE, "m"));
    }
    else if (motion == "linear")
    {
        r.keys(node, withDynamicKeys({"motion", "from", "to", "speed", "start_time", "appear_time", "bounce"}),
               context);
        spec = DynamicObstacleSpec::linear(shape, r.vector3(r.required(node, "from", context), "'from'", COORDINATE),
                                           r.vector3(r.required(node, "to", context), "'to'", COORDINATE),
                                           r.number(r.required(node, "speed", context), "'speed'", SPEED),
                                           r.number(node, "start_time", 0.0, TIME),
                                           node["bounce"] ? r.boolean(node["bounce"], "'bounce'") : false, id);
        spec.appearTime = r.number(node, "appear_time", 0.0, TIME);
    }
    else if (motion == "waypoints")
    {
        r.keys(node, withDynamicKeys({"motion", "points", "speed", "loop", "start_time", "appear_time", "pauses"}),
               context);
        const YAML::Node points = r.required(node, "points", context);
        if (!points.IsSequence())
            r.fail(points, "'points' must be a list of [x, y, z]");
        std::vector<Eigen::Vector3d> list;
        for (const auto &p : points)
            list.push_back(r.vector3(p, "a waypoint of 'points'", COORDINATE));
        spec = DynamicObstacleSpec::waypoints(
            shape, list, r.number(r.required(node, "speed", context), "'speed'", SPEED),
            node["loop"] ? r.boolean(node["loop"], "'loop'") : false, r.number(node, "start_time", 0.0, TIME), id);
        spec.appearTime = r.number(node, "appear_time", 0.0, TIME);
        if (node["pauses"])  // one number for every waypoint, or one per waypoint
            spec.pauses = node["pauses"].IsSequence()
                              ? r.numbers(node["pauses"], "'pauses'", TIME, list.size())
                              : std::vector<double>(list.size(), r.number(node["pauses"], "'pauses'", TIME));
    }
    else if (motion == "random_walk")
    {
        r.keys(node,
               withDynamicKeys({"motion", "count", "region", "speed", "direction_change_interval", "appear_time"}),
               context);
        const Eigen::AlignedBox3d box = readRegion(r, r.required(node, "region", context), context);
        spec = DynamicObstacleSpec::randomWalk(shape,
                                               node["count"] ? r.integer(node["count"], "'count'", 1, MAX_GROUP) : 1,
                                               box, r.number(r.required(node, "speed", context), "'speed'", SPEED),
                                               r.number(node, "direction_change_interval", 0.75, INTERVAL), id);
        spec.appearTime = r.number(node, "appear_time", 0.0, TIME);
    }
    else
        r.fail(node["motion"],
               "unknown motion '" + motion + "' (expected spawn_on_path, linear, waypoints or random_walk)");
    if (motion == "spawn_on_path")
    {
        // The region and the direction changes are those of a moving spawn; a still one would ignore them.
        for (const char *key : {"region", "direction_change_interval"})
            if (node[key] && spec.speed == 0.0)
                r.fail(node[key],
                       std::string("'") + key + "' applies to moving spawns only: give a 'speed' > 0 or leave it out");
        if (node["region"])
            spec.region = readRegion(r, node["region"], context);
        spec.directionChangeInterval = r.number(node, "direction_change_interval", spec.directionChangeInterval,
                                                orZero(INTERVAL, "keep the first direction"));
    }
    spec.orientation = readOrientation(r, node);
    spec.human = node["human"] ? r.boolean(node["human"], "'human'") : false;
    try
    {
        spec.validate(context);
    }
    catch (const Exception &e)
    {
        r.fail(node, e.what());
    }
    return spec;
}

/** The names SimulatedWorld gives the obstacles of \e spec, the dynamic obstacle of 0-based index \e index: its id,
    or its motion and index ("linear0"), with "_k" (k from 0) for each obstacle of a group (spawns, random walkers). */
std::vector<std::string> worldNames(const DynamicObstacleSpec &spec, std::size_t index)
{
    const std::string base = spec.id.empty() ? std::string(toString(spec.motion)) + std::to_string(index) : spec.id;
    std::size_t group = 0;
    if (spec.motion == MotionType::SPAWN_ON_PATH)
        group = spec.spawnTimes.size();
    else if (spec.motion == MotionType::RANDOM_WALK)
        group = spec.count;
    else
        return {base};
    std::vector<std::string> names;
    for (std::size_t k = 0; k < group; ++k)
        names.push_back(base + "_" + std::to_string(k));
    return names;
}

/** Every obstacle of an episode's scenes needs a name of its own (SceneSnapshot and SimulatedWorld refuse a second
    one, without a line, when an episode starts): the static obstacles' ids and the names of the dynamic obstacles'
    obstacles (worldNames()) are checked here, each at its obstacle's line. */
void checkObstacleNames(const YamlReader &r, const Scenario &scenario, const std::vector<YAML::Node> &staticNodes,
                        const std::vector<YAML::Node> &dynamicNodes)
{
    std::map<std::string, std::pair<std::string, int>> owners;  // name -> (obstacle, line)
    auto claim = [&](const std::string &name, const std::string &owner, const YAML::Node &node, const std::string &how)
    {
        const auto [taken, inserted] = owners.emplace(name, std::pair{owner, node.Mark().line + 1});
        if (!inserted)
            r.fail(node, owner + ": the name '" + name + "'" + how + " is already taken by " + taken->second.first +
                             " (line " + std::to_string(taken->second.second) + "); obstacle ids must be unique");
    };
    for (std::size_t i = 0; i < scenario.staticObstacles.size(); ++i)
        claim(scenario.staticObstacles[i].id, "static obstacle " + std::to_string(i + 1), staticNodes[i],
              staticNodes[i]["id"] ? "" : " (its name, for want of an 'id')");
    for (std::size_t i = 0; i < scenario.dynamicObstacles.size(); ++i)
    {
        const DynamicObstacleSpec &spec = scenario.dynamicObstacles[i];
        for (const auto &name : worldNames(spec, i))
            claim(name, "dynamic obstacle " + std::to_string(i + 1), dynamicNodes[i],
                  name == spec.id   ? ""
                  : spec.id.empty() ? " (made of its motion and its index counted from 0, for want of an 'id')"
                                    : " (made of its 'id' and the obstacle's number in its group, counted from 0)");
    }
}

// ISO/TS 15066's quantities under the names of safety::SeparationParameters (docs/safety.md), with their ranges.
void readSeparation(const YamlReader &r, const YAML::Node &node, safety::SeparationParameters &p)
{
    const Range distance = closed(0.0, 10.0, "m");
    struct Quantity
    {
        const char *key;
        double *value;
        Range range;
    };
    const Quantity quantities[] = {
        {"human_speed", &p.humanSpeed, positive(10.0, "m/s")},
        {"reaction_time", &p.reactionTime, orNegative(closed(0.0, 10.0, "s"), "derived from the manager's rates")},
        {"intrusion_distance", &p.intrusionDistance, distance},
        {"human_position_uncertainty", &p.humanPositionUncertainty, distance},
        {"robot_position_uncertainty", &p.robotPositionUncertainty, distance},
        {"resume_hysteresis", &p.resumeHysteresis, distance},
        {"resume_speed_share", &p.resumeSpeedShare, positive(1.0)}};
    std::set<std::string> allowed{"use_measured_human_speed"};
    for (const auto &q : quantities)
        allowed.insert(q.key);
    r.keys(node, allowed, "manager: separation");
    for (const auto &q : quantities)
        *q.value = r.number(node, q.key, *q.value, q.range);
    if (node["use_measured_human_speed"])
        p.useMeasuredHumanSpeed = r.boolean(node["use_measured_human_speed"], "'use_measured_human_speed'");
    try
    {
        p.validate("manager: separation");
    }
    catch (const Exception &e)
    {
        r.fail(node, e.what());
    }
}

void readManager(const YamlReader &r, const YAML::Node &node, Scenario &scenario)
{
    // clang-format off
    r.keys(node,
           {"execution_rate", "check_rate", "replan_period", "replan_budget", "lookahead", "clock", "budget",
            "work_budget", "switch_margin", "time_limit", "goal_tolerance", "stop_margin", "planning_padding", "speed_scaling_rate",
            "speed_scaling_reserve", "blend_tolerance", "initial_planning_time", "perception_delay",
            "perception_padding", "velocities", "position_noise", "resolution", "max_step", "check_horizon",
            "prediction_slab", "escape", "separation", "separation_from_moving_obstacles", "sphere_filter",
            "spheres_only"},
           "manager");
    // clang-format on
    auto &s = scenario.settings;
    const Range rate = closed(1.0, MAX_RATE, "Hz");
    s.executionRate = r.number(node, "execution_rate", s.executionRate, rate);
    s.checkRate = r.number(node, "check_rate", s.checkRate, rate);
    s.replanPeriod = r.number(node, "replan_period", s.replanPeriod, closed(MIN_INTERVAL, 10.0, "s"));
    // Negative values of these two mean "the default" to ManagerSettings; here they are mistakes.
    if (node["replan_budget"])
        s.replanBudget = r.number(node["replan_budget"], "'replan_budget'", positive(10.0, "s"));
    if (node["lookahead"])  // a factor of the replanning period, as in the paper
        s.lookahead =
            r.number(node["lookahead"], "'lookahead'", positive(100.0, "(a factor of replan_period)")) * s.replanPeriod;
    if (node["clock"])
    {
        const std::string clock = r.text(node["clock"], "'clock'");
        if (clock != "simulated" && clock != "real")
            r.fail(node["clock"], "'clock' must be simulated or real (got '" + clock + "')");
        s.clock = clock == "real" ? manager::ClockMode::REAL_TIME : manager::ClockMode::SIMULATED;
    }
    if (node["budget"])
    {
        const std::string budget = r.text(node["budget"], "'budget'");
        if (budget != "measured" && budget != "work")
            r.fail(node["budget"], "'budget' must be measured or work (got '" + budget + "')");
        s.budget = budget == "work" ? manager::BudgetMode::WORK : manager::BudgetMode::MEASURED;
    }
    if (node["work_budget"])
        s.workBudget = r.integer(node["work_budget"], "'work_budget'", 1, MAX_WORK_BUDGET);
    s.switchMargin = r.number(node, "switch_margin", s.switchMargin, Range{0.0, 1.0, false, true, "(a fraction)"});
    s.timeLimit = r.number(node, "time_limit", s.timeLimit, positive(MAX_TIME, "s"));
    s.goalTolerance = r.number(node, "goal_tolerance", s.goalTolerance, positive(10.0));
    s.stopMargin = r.number(node, "stop_margin", s.stopMargin, closed(0.0, 10.0));
    s.planningPadding = r.number(node, "planning_padding", s.planningPadding, closed(0.0, 1.0, "m"));
    s.speedScalingRate = r.number(node, "speed_scaling_rate", s.speedScalingRate, positive(1000.0, "1/s"));
    s.speedScalingReserve =
        r.number(node, "speed_scaling_reserve", s.speedScalingReserve, Range{0.0, 1.0, false, true, ""});
    s.blendTolerance = r.number(node, "blend_tolerance", s.blendTolerance, positive(1.0));
    scenario.initialPlanningTime =
        r.number(node, "initial_planning_time", scenario.initialPlanningTime, positive(MAX_TIME, "s"));
    scenario.perceptionDelay = r.number(node, "perception_delay", scenario.perceptionDelay, closed(0.0, 10.0, "s"));
    scenario.perceptionPadding =
        r.number(node, "perception_padding", scenario.perceptionPadding, closed(0.0, 1.0, "m"));
    if (node["velocities"])
    {
        const std::string source = r.text(node["velocities"], "'velocities'");
        try
        {
            scenario.velocities = velocitySourceFromString(source);
        }
        catch (const Exception &)
        {
            r.fail(node["velocities"], "'velocities' must be given, estimated or none (got '" + source + "')");
        }
    }
    scenario.positionNoise = r.number(node, "position_noise", scenario.positionNoise, closed(0.0, 1.0, "m"));
    s.checkHorizon = r.number(node, "check_horizon", s.checkHorizon,
                              orNegative(positive(60.0, "s"), "braking time plus one replan period"));
    s.predictionSlab = r.number(node, "prediction_slab", s.predictionSlab, closed(MIN_INTERVAL, 10.0, "s"));
    if (node["escape"])
        s.escape = r.boolean(node["escape"], "'escape'");
    if (node["separation_from_moving_obstacles"])
        s.separationFromMovingObstacles =
            r.boolean(node["separation_from_moving_obstacles"], "'separation_from_moving_obstacles'");
    if (node["separation"])
        readSeparation(r, node["separation"], s.separation);
    // 0 keeps OMPL's resolution and sets no step limit (SpaceInformationOptions); negative values are mistakes.
    scenario.spaceOptions.resolution =
        r.number(node, "resolution", scenario.spaceOptions.resolution, orZero(closed(1e-5, 1.0), "OMPL's 0.01"));
    scenario.spaceOptions.maxStep =
        r.number(node, "max_step", scenario.spaceOptions.maxStep, orZero(closed(1e-4, 100.0), "no limit"));
    collision::CheckerOptions &checker = scenario.spaceOptions.checker;
    if (node["sphere_filter"])
        checker.sphereFilter = r.boolean(node["sphere_filter"], "'sphere_filter'");
    if (node["spheres_only"])
    {
        checker.spheresOnly = r.boolean(node["spheres_only"], "'spheres_only'");
        if (checker.spheresOnly && !checker.sphereFilter)
            r.fail(node["spheres_only"],
                   "'spheres_only: true' needs the sphere filter ('sphere_filter: false' is set)");
    }
    try
    {
        s.validate();
    }
    catch (const Exception &e)
    {
        r.fail(node, e.what());
    }
}
}  // namespace

namespace
{
/** \e entry with its name and OMPL planner checked and its label made. */
ReplannerEntry checkedEntry(ReplannerEntry entry)
{
    const auto names = planners::registeredReplanners();
    if (std::find(names.begin(), names.end(), entry.name) == names.end())
    {
        std::string list;
        for (const auto &n : names)
            list += (list.empty() ? "" : ", ") + n;
        throw Exception("unknown replanner '" + entry.name + "' (registered: " + list + ")");
    }
    if (entry.parameters.count("planner"))
    {
        const auto known = planners::geometricPlannerNames();
        if (std::find(known.begin(), known.end(), entry.parameters["planner"]) == known.end())
        {
            std::string list;
            for (const auto &n : known)
                list += (list.empty() ? "" : ", ") + n;
            throw Exception("unknown OMPL planner '" + entry.parameters["planner"] + "' (known: " + list + ")");
        }
    }
    entry.label = entry.name;
    if (!entry.parameters.empty())
    {
        entry.label += "[";
        bool first = true;
        for (const auto &[k, v] : entry.parameters)
        {
            entry.label += (first ? "" : ",") + k + "=" + v;
            first = false;
        }
        entry.label += "]";
    }
    return entry;
}
}  // namespace

ReplannerEntry parseReplannerEntry(const std::string &text)
{
    ReplannerEntry entry;
    const auto colon = text.find(':');
    entry.name = text.substr(0, colon);
    if (colon != std::string::npos)
    {
        std::stringstream rest(text.substr(colon + 1));
        std::string item;
        while (std::getline(rest, item, ','))
        {
            const auto eq = item.find('=');
            if (eq == std::string::npos || eq == 0)
                throw Exception("replanner '" + text + "': expected NAME:param=value,... (bad item '" + item + "')");
            if (!entry.parameters.emplace(item.substr(0, eq), item.substr(eq + 1)).second)
                throw Exception("replanner '" + text + "': parameter '" + item.substr(0, eq) + "' is given twice");
        }
    }
    return checkedEntry(std::move(entry));
}

namespace
{
/** The scenario's name, which names the folder and the log of its results (ompl_replan_benchmark): a file name. */
std::string readName(const YamlReader &r, const YAML::Node &node)
{
    const std::string name = r.text(node, "'name'");
    const bool control = std::any_of(name.begin(), name.end(), [](unsigned char c) { return c < 0x20 || c == 0x7f; });
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos || control)
        r.fail(node,
               "'name' must be a file name (not empty, '.' or '..', no '/' or control character): it names the "
               "folder and the log of the results (got '" +
                   name + "')");
    return name;
}

Scenario readScenario(const YamlReader &r, const YAML::Node &root, const std::string &robotsDir)
{
    const std::string &file = r.file();
    r.keys(root,
           {"name", "seed", "episodes", "robot", "start", "goal", "queries", "static_obstacles", "dynamic_obstacles",
            "manager", "plugins", "replanners"},
           "the scenario");
    const std::string dir = directoryOf(file);
    Scenario scenario;
    scenario.file = file;
    // Plugins first: the replanners below may come from them.
    if (root["plugins"])
    {
        if (!root["plugins"].IsSequence())
            r.fail(root["plugins"], "'plugins' must be a list of shared library files");
        for (const auto &p : root["plugins"])
        {
            std::string plugin = r.text(p, "a plugin file in 'plugins'");
            if (!plugin.empty() && plugin[0] != '/')
                plugin = dir + "/" + plugin;
            try
            {
                planners::loadReplannerPlugin(plugin);
            }
            catch (const Exception &e)
            {
                r.fail(p, std::string("'plugins': ") + e.what());
            }
            scenario.plugins.push_back(plugin);
        }
    }
    scenario.name = root["name"] ? readName(r, root["name"]) : file.substr(file.find_last_of('/') + 1);
    if (scenario.name.size() > 5 && scenario.name.substr(scenario.name.size() - 5) == ".yaml")
        scenario.name.resize(scenario.name.size() - 5);
    if (root["seed"])
        scenario.seed = r.integer(root["seed"], "'seed'", 1, MAX_SEED);  // OMPL's RNG::setSeed(0) seeds with 1
    if (root["episodes"])
        scenario.episodes = r.integer(root["episodes"], "'episodes'", 1, MAX_EPISODES);
    if (scenario.seed + scenario.episodes - 1 > MAX_SEED)
        r.fail(root["seed"],
               "'seed' + 'episodes' - 1 (the last episode's seed) must be <= " + std::to_string(MAX_SEED) + " (got " +
                   std::to_string(scenario.seed) + " + " + std::to_string(scenario.episodes) + " - 1)");
    scenario.robot = readRobot(r, r.required(root, "robot", "the scenario"), dir, robotsDir);
    const auto &robot = *scenario.robot;

    if (root["queries"])
    {
        if (root["start"] || root["goal"])
            r.fail(root["queries"], "give either 'queries' or 'start' and 'goal', not both");
        if (!root["queries"].IsSequence() || root["queries"].size() == 0)
            r.fail(root["queries"], "'queries' must be a non-empty list of {start, goal}");
        for (const auto &q : root["queries"])
        {
            r.keys(q, {"start", "goal"}, "a query");
            scenario.queries.push_back({readConfiguration(r, r.required(q, "start", "a query"), "'start'", robot),
                                        readConfiguration(r, r.required(q, "goal", "a query"), "'goal'", robot)});
        }
    }
    else
        scenario.queries.push_back(
            {readConfiguration(r, r.required(root, "start", "the scenario (or 'queries')"), "'start'", robot),
             readConfiguration(r, r.required(root, "goal", "the scenario (or 'queries')"), "'goal'", robot)});

    std::vector<YAML::Node> staticNodes;
    std::vector<YAML::Node> dynamicNodes;
    if (root["static_obstacles"])
    {
        std::size_t index = 0;
        for (const auto &o : r.sequence(root["static_obstacles"], "'static_obstacles'"))
        {
            staticNodes.push_back(o);
            const std::string context = "static obstacle " + std::to_string(++index);
            r.keys(o, withShapeKeys({"position"}), context);
            collision::Obstacle obstacle;
            obstacle.id = o["id"] ? readId(r, o["id"]) : "static_" + std::to_string(index);
            obstacle.shape = readShape(r, o, context, dir);
            obstacle.pose.linear() = readOrientation(r, o);
            obstacle.pose.translation() = r.vector3(r.required(o, "position", context), "'position'", COORDINATE);
            scenario.staticObstacles.push_back(obstacle);
        }
    }
    if (root["dynamic_obstacles"])
    {
        std::size_t index = 0;
        for (const auto &o : r.sequence(root["dynamic_obstacles"], "'dynamic_obstacles'"))
        {
            dynamicNodes.push_back(o);
            scenario.dynamicObstacles.push_back(readDynamic(r, o, index++, dir));
        }
    }
    checkObstacleNames(r, scenario, staticNodes, dynamicNodes);
    if (root["manager"])
        readManager(r, root["manager"], scenario);

    // Optional: a command line can name the replanners (ompl_replan_benchmark --replanners).
    const YAML::Node replanners = root["replanners"] ? root["replanners"] : YAML::Node(YAML::NodeType::Sequence);
    if (root["replanners"] && (!replanners.IsSequence() || replanners.size() == 0))
        r.fail(replanners, "'replanners' must be a non-empty list");
    for (const auto &entry : replanners)
    {
        if (!entry.IsScalar() && !entry.IsMap())
            r.fail(entry, "a replanner is a name or a map {name: NAME, param: value, ...}");
        // A map is taken as written, not joined into the command line's form NAME:param=value,..., where a ',' or
        // '=' in a value would make more parameters.
        ReplannerEntry written;
        if (entry.IsMap())
        {
            r.uniqueKeys(entry, "a replanner");
            written.name = r.text(r.required(entry, "name", "a replanner"), "replanner 'name'");
            for (const auto &item : entry)
                if (item.first.Scalar() != "name")
                    written.parameters[item.first.Scalar()] = r.text(item.second, "'" + item.first.Scalar() + "'");
        }
        try
        {
            scenario.replanners.push_back(entry.IsScalar() ? parseReplannerEntry(entry.Scalar())
                                                           : checkedEntry(std::move(written)));
        }
        catch (const Exception &e)
        {
            r.fail(entry, e.what());
        }
    }

    // Start and goal must be free of the static obstacles (dynamic ones come later).
    // No SpaceInformation::setup() here: it samples states, which would start OMPL's process-wide random number
    // generator before the benchmark tool's episode processes get to seed it.
    auto snapshot = collision::SceneSnapshot::create(scenario.staticObstacles);
    auto si = std::make_shared<ompl::base::SpaceInformation>(robot::makeStateSpace(*scenario.robot));
    collision::FCLStateValidityChecker checker(si, scenario.robot, snapshot);
    const YAML::Node where = root["queries"] ? root["queries"] : root["start"];
    for (const auto &query : scenario.queries)
        for (const auto &[q, what] : {std::pair{&query.start, "start"}, std::pair{&query.goal, "goal"}})
        {
            const auto report = checker.check(*q, *snapshot);
            if (!report.valid())
            {
                std::string detail;
                for (const auto &c : report.contacts)
                    detail += " link '" + robot.getLinks()[c.link].name + "' with " +
                              (c.obstacle.empty() ? "link '" + robot.getLinks()[c.otherLink].name + "'"
                                                  : "obstacle '" + c.obstacle + "'") +
                              ";";
                r.fail(where, std::string("the ") + what + " configuration is in collision:" + detail);
            }
        }
    return scenario;
}
}  // namespace

Scenario loadScenario(const std::string &file, const std::string &robotsDir)
{
    // Checked before it is opened: yaml-cpp would read a directory as a file and fail in the C++ library
    // (basic_filebuf::underflow), wait for ever on a pipe nobody writes to and read a device as long as it gives.
    robot::requireRegularFile(file, "scenario file", MAX_FILE_SIZE);
    if (!readable(file))
        throw Exception("cannot read scenario file '" + file + "'");
    const YamlReader r(file);
    YAML::Node root;
    try
    {
        root = YAML::LoadFile(file);  // the first document
        if (const std::optional<int> line = secondDocumentLine(file))
            throw Exception(file + ":" + std::to_string(*line) +
                            ": a second YAML document (after '---'): a scenario file holds one");
    }
    catch (const YAML::ParserException &e)
    {
        throw Exception(file + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
    }
    catch (const YAML::Exception &e)
    {
        throw Exception("cannot read scenario file '" + file + "': " + e.msg);
    }
    try
    {
        return readScenario(r, root, robotsDir);
    }
    catch (const YAML::Exception &e)
    {
        // Every read above checks the node's kind first; this is the net for what slips through, so that no
        // yaml-cpp exception leaves without the file and the line.
        throw Exception(file + (e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1)) +
                        ": unexpected YAML here (" + e.msg + ")");
    }
}

EpisodeConfig Scenario::episodeConfig(std::size_t episode, const ReplannerEntry &entry) const
{
    EpisodeConfig config;
    config.robot = robot;
    const Query &query = queries[episode % queries.size()];
    config.start = query.start;
    config.goal = query.goal;
    config.staticObstacles = staticObstacles;
    config.dynamicObstacles = dynamicObstacles;
    config.settings = settings;
    config.initialPlanningTime = initialPlanningTime;
    config.replanner = entry.name;
    config.replannerParameters = entry.parameters;
    config.spaceOptions = spaceOptions;
    config.perceptionDelay = perceptionDelay;
    config.perceptionPadding = perceptionPadding;
    config.velocities = velocities;
    config.positionNoise = positionNoise;
    config.seed = seed + episode;
    config.episode = episode;
    return config;
}
}  // namespace ompl_replan::tools
