// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The main demo: an arm moves from a start to a goal while obstacles appear on its path and another one crosses
// its workspace. The world is simulated (tools::SimulatedWorld: a true scene, and the perceived one the manager
// sees); collisions are counted against the true scene with every link. Prints a line per event and a summary,
// and writes a replay of the episode (commands, obstacle poses, paths, events) to a CSV file.
#include <ompl_replan/Exception.h>
#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/planners/ReplannerRegistry.h>
#include <ompl_replan/robot/RobotModel.h>
#include <ompl_replan/robot/StateSpace.h>
#include <ompl_replan/tools/EpisodeRecorder.h>
#include <ompl_replan/tools/EpisodeRunner.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "CommandLine.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace ompl_replan;

namespace
{
const char *PROGRAM = "demo_replanning";

struct Options
{
    bool help{false};
    std::string robot{"arm"};
    std::string replanner{"FromScratch"};
    std::vector<std::string> plugins;
    std::string record{"demo_replanning.csv"};
    unsigned int seed{1};
    bool realTime{false};
    double delay{0.0};
};

constexpr const char *DESCRIPTION =
    "The main demo: an arm moves to a goal while obstacles appear on its path and another one\n"
    "crosses its workspace; prints a line per event and writes a replay of the episode.";

/** The longest perception delay (s): the episode's time limit. */
constexpr double MAX_DELAY = 30.0;

Options parse(int argc, char **argv)
{
    Options o;
    CLI::App app(DESCRIPTION, PROGRAM);
    demos::useConventions(app, o.help, &o.robot, OMPL_REPLAN_DEFAULT_ROBOTS_DIR);
    app.add_option("--replanner", o.replanner, "the replanner (default FromScratch)")->type_name("NAME");
    app.add_option("--plugin", o.plugins,
                   "load the replanners of a plugin (docs/newReplanner.md) before --replanner is resolved; repeatable")
        ->type_name("FILE.so")
        ->allow_extra_args(false)
        ->check(demos::notEmpty());
    app.add_option("--seed", o.seed, "OMPL's and the world's seed, " + demos::rangeText(1, demos::MAX_SEED) +
                                         " (default 1)")
        ->type_name("N")
        ->check(demos::wholeNumberIn(1, demos::MAX_SEED));
    app.add_flag("--real-time", o.realTime, "run on the real-time clock (default: simulated)");
    app.add_option("--delay", o.delay, "perception delay in seconds, " + demos::rangeText(0.0, MAX_DELAY) +
                                           " (default 0)")
        ->type_name("SECONDS")
        ->check(demos::numberIn(0.0, MAX_DELAY));
    app.add_option("--record", o.record, "the replay file (default demo_replanning.csv)")
        ->type_name("FILE")
        ->check(demos::notEmpty());
    demos::parseOrRefuse(app, argc, argv);

    demos::loadPluginsOrRefuse(PROGRAM, o.plugins);
    const auto names = planners::registeredReplanners();
    if (o.help)
        demos::printHelpWithReplanners(app);
    if (std::find(names.begin(), names.end(), o.replanner) == names.end())
    {
        std::string list;
        for (const auto &name : names)
            list += (list.empty() ? "" : ", ") + name;
        demos::refuse(PROGRAM, "--replanner: unknown replanner '" + o.replanner + "' (registered: " + list + ")");
    }
    // The replay is written after the episode: find out now whether it can be (and leave no file behind).
    struct stat info;
    const bool existed = stat(o.record.c_str(), &info) == 0;
    if (!std::ofstream(o.record, std::ios::app))
        demos::refuse(PROGRAM, "--record: cannot write '" + o.record + "': " + std::strerror(errno));
    if (!existed)
        std::remove(o.record.c_str());
    return o;
}

/** Prints a line per event, per obstacle spawned and per collision with the true scene. */
class Printer : public tools::EpisodeObserver
{
public:
    void onStart(const tools::EpisodeContext &context) override
    {
        context_ = &context;
    }
    void onWorldUpdate(double) override
    {
        const auto &records = context_->monitor.getCollisionRecords();
        for (; printed_ < records.size(); ++printed_)
        {
            const auto &r = records[printed_];
            std::string links;
            for (const auto &l : r.links)
                links += " " + l;
            std::printf("%7.3f s  COLLISION with %s (%s; links:%s)\n", r.time, r.obstacle.c_str(),
                        r.stopped ? "robot standing still" : "robot moving", links.c_str());
        }
    }
    void onFinish(const tools::EpisodeMetrics &) override
    {
        onWorldUpdate(0.0);  // the commands checked after the last update
    }
    void onEvent(const manager::Event &e) override
    {
        if (e.type == manager::EventType::REPLAN_STARTED)
            return;
        if (e.type == manager::EventType::REPLAN_FINISHED)
            std::printf("%7.3f s  replan finished: %s in %.1f ms\n", e.time, planners::toString(e.status.value_or(planners::ReplanStatus::FAILED)),
                        1e3 * e.value);
        else
            std::printf("%7.3f s  %s\n", e.time, manager::toString(e.type));
    }
    void onSpawn(const tools::SpawnEvent &s) override
    {
        std::printf("%7.3f s  obstacle %s appears at (%.2f, %.2f, %.2f)\n", s.time, s.id.c_str(), s.position.x(),
                    s.position.y(), s.position.z());
    }

private:
    const tools::EpisodeContext *context_{nullptr};
    std::size_t printed_{0};
};
}  // namespace

int main(int argc, char **argv)
{
    const Options options = parse(argc, argv);
    ompl::RNG::setSeed(options.seed);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try
    {
        tools::EpisodeConfig config;
        if (options.robot == "panda")
        {
            const char *dir = std::getenv("OMPL_REPLAN_ROBOTS_DIR");
            robot::RobotModelOptions ro;
            ro.baseLink = "panda_link0";
            ro.tipLink = "panda_link8";
            config.robot = robot::RobotModel::fromUrdfFile(
                std::string(dir ? dir : OMPL_REPLAN_DEFAULT_ROBOTS_DIR) + "/panda/panda.urdf", ro);
            config.start.resize(7);
            config.start << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
            config.goal.resize(7);
            config.goal << 1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0;
        }
        else if (options.robot == "arm")
        {
            config.robot = robot::RobotModel::makeDefaultArm();
            config.start.resize(6);
            config.start << -1.2, -1.6, 1.4, -1.4, -1.57, 0.0;
            config.goal.resize(6);
            config.goal << 1.2, -1.2, 1.0, -1.4, -1.57, 0.0;
        }
        else
            throw Exception("unknown robot '" + options.robot + "'");  // parse() checked it

        // The world: a floor; three spheres that appear on the robot's remaining path (at the tool tip of a
        // configuration on it); a box that crosses the workspace back and forth.
        config.staticObstacles.push_back({"floor", robot::Shape::box(2.0, 2.0, 0.05),
                                          Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.03))});
        auto spawned = tools::DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(0.08), {0.4, 0.9, 1.4}, 0.0,
                                                               "spawned");
        spawned.minDistance = 0.12;  // from the tool tip now and at the goal (m)
        config.dynamicObstacles.push_back(spawned);
        config.dynamicObstacles.push_back(tools::DynamicObstacleSpec::linear(
            robot::Shape::box(0.1, 0.1, 0.3), {0.45, -0.8, 0.6}, {0.45, 0.8, 0.6}, 0.2, 0.5, true, "crossing"));
        config.replanner = options.replanner;
        config.seed = options.seed;
        config.perceptionDelay = options.delay;
        config.perceptionPadding = 0.01;
        config.monitor.clearanceIgnored = {"floor"};  // the arm stands on it
        // Motion checks every ~0.02 rad (OMPL's default, 1 % of the joint space's extent, is 0.15 rad for the arm:
        // a link 0.8 m from the base could pass through a small obstacle between two checks).
        config.spaceOptions.resolution = 0.02 / robot::makeStateSpace(*config.robot)->getMaximumExtent();
        config.settings.clock = options.realTime ? manager::ClockMode::REAL_TIME : manager::ClockMode::SIMULATED;
        config.settings.timeLimit = 30.0;
        std::printf("robot %s (%u joints), replanner %s, %s clock, perception delay %.3f s\n",
                    config.robot->getName().c_str(), config.robot->getDimension(), config.replanner.c_str(),
                    toString(config.settings.clock), config.perceptionDelay);

        Printer printer;
        tools::EpisodeRecorder recorder(50.0);
        const tools::EpisodeMetrics m = tools::runEpisode(config, {&printer, &recorder});
        recorder.write(options.record);

        std::printf("\nresult: %s after %.2f s; initial path length %.2f rad; %zu replans (median %.1f ms), "
                    "%zu path switches, %zu stops, %zu replanner faults\n",
                    m.finalState.c_str(), m.executionTime, m.initialPathLength, m.replanCalls,
                    1e3 * m.replanTimeP50, m.pathSwitches, m.stops, m.replannerFaults);
        std::printf("collisions with the true scene: %zu while moving, %zu while stopped; %zu obstacles; minimum "
                    "clearance %.3f m; traversed %.2f rad, tool %.2f m\nrecord: %s\n",
                    m.collisions, m.collisionsStopped, m.obstaclesSpawned, m.minimumClearance, m.jointLength,
                    m.toolLength, options.record.c_str());
        return m.success ? 0 : 1;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "demo_replanning: %s\n", e.what());
        return 1;
    }
}
