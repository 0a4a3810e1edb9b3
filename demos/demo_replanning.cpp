// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The main demo: an arm moves from a start to a goal while obstacles appear on its path and another one crosses
// its workspace. The world is simulated (tools::SimulatedWorld: a true scene, and the perceived one the manager
// sees); collisions are counted against the true scene with every link. Prints a line per event and a summary,
// and writes a replay of the episode (commands, obstacle poses, paths, events) to a CSV file.
#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/planners/ReplannerRegistry.h>
#include <ompl_replan/robot/RobotModel.h>
#include <ompl_replan/robot/StateSpace.h>
#include <ompl_replan/tools/EpisodeRecorder.h>
#include <ompl_replan/tools/EpisodeRunner.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace ompl_replan;

namespace
{
struct Options
{
    std::string robot{"arm"};
    std::string replanner{"FromScratch"};
    std::string record{"demo_replanning.csv"};
    unsigned int seed{1};
    bool realTime{false};
    double delay{0.0};
};

void usage()
{
    std::printf("usage: demo_replanning [--robot arm|panda] [--replanner NAME] [--plugin FILE.so]... [--seed N] "
                "[--real-time] [--delay SECONDS] [--record FILE]\n  --plugin loads the replanners of a plugin "
                "(docs/newReplanner.md) before --replanner is resolved\n  replanners:");
    for (const auto &name : planners::registeredReplanners())
        std::printf(" %s", name.c_str());
    std::printf("\n  The Panda is read from $OMPL_REPLAN_ROBOTS_DIR (default %s).\n", OMPL_REPLAN_DEFAULT_ROBOTS_DIR);
}

Options parse(int argc, char **argv)
{
    Options o;
    std::vector<std::string> plugins;
    const char *unknown = nullptr;
    for (int i = 1; i < argc && !unknown; ++i)
    {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc)
            {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--robot")
            o.robot = value();
        else if (a == "--replanner")
            o.replanner = value();
        else if (a == "--plugin")
            plugins.push_back(value());
        else if (a == "--seed")
            o.seed = static_cast<unsigned int>(std::stoul(value()));
        else if (a == "--record")
            o.record = value();
        else if (a == "--delay")
            o.delay = std::stod(value());
        else if (a == "--real-time")
            o.realTime = true;
        else
            unknown = argv[i];
    }
    try
    {
        for (const auto &plugin : plugins)
            planners::loadReplannerPlugin(plugin);
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "demo_replanning: %s\n", e.what());
        std::exit(2);
    }
    if (unknown)
    {
        usage();  // with the plugins' replanners
        std::exit(std::string(unknown) == "--help" || std::string(unknown) == "-h" ? 0 : 2);
    }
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
        {
            usage();
            return 2;
        }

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
