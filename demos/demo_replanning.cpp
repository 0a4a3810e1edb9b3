// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The main demo: an arm moves from a start to a goal while obstacles appear on its path and another one crosses
// its workspace. The world is simulated (tools::SimulatedWorld: a true scene, and the perceived one the manager
// sees); collisions are counted against the true scene with every link. Prints a line per event and a summary,
// and writes a replay of the episode (commands, obstacle poses, paths, events) to a CSV file. With the work budget
// (the default) and the simulated clock, the same command line prints the same lines: every time printed is
// manager time, and what only the wall clock knows (replanning times, overruns) is printed with --budget measured.
#include <ompl_replan/Exception.h>
#include <ompl_replan/collision/SpaceInformation.h>
#include <ompl_replan/planners/PlannerParameters.h>
#include <ompl_replan/planners/ReplannerRegistry.h>
#include <ompl_replan/robot/RobotModel.h>
#include <ompl_replan/robot/StateSpace.h>
#include <ompl_replan/tools/EpisodeRecorder.h>
#include <ompl_replan/tools/EpisodeRunner.h>
#include <ompl_replan/tools/Scenario.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "CommandLine.h"

#include <sys/stat.h>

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
    tools::ReplannerEntry replanner;
    std::vector<std::string> plugins;
    std::string record{"demo_replanning.csv"};
    unsigned int seed{1};
    manager::BudgetMode budget{manager::BudgetMode::WORK};
    bool realTime{false};
    bool verbose{false};
    double delay{0.0};
};

constexpr const char *DESCRIPTION =
    "The main demo: an arm moves to a goal while obstacles appear on its path (and, for the arm\n"
    "and the Panda, another one crosses its workspace); prints a line per event and writes a\n"
    "replay of the episode.\n"
    "With the work budget and the simulated clock (the defaults) a run is reproducible: the same\n"
    "command line prints the same lines.";

/** The longest perception delay (s): the episode's time limit. */
constexpr double MAX_DELAY = 30.0;

Options parse(int argc, char **argv)
{
    Options o;
    CLI::App app(DESCRIPTION, PROGRAM);
    demos::useConventions(app, o.help, &o.robot, OMPL_REPLAN_DEFAULT_ROBOTS_DIR, {"arm", "panda", "ur5e", "iiwa"});
    std::string replanner = "FromScratch", budget;
    app.add_option("--replanner", replanner,
                   "the replanner and its parameters, as in ompl_replan_benchmark --replanners\n"
                   "(',' also separates parameters here; default FromScratch)")
        ->type_name("NAME[:param=value;...]");
    app.add_option("--plugin", o.plugins,
                   "load the replanners of a plugin (docs/newReplanner.md) before --replanner is resolved; repeatable")
        ->type_name("FILE.so")
        ->allow_extra_args(false)
        ->check(demos::notEmpty());
    app.add_option("--seed", o.seed, "OMPL's and the world's seed, " + demos::rangeText(1, demos::MAX_SEED) +
                                         " (default 1)")
        ->type_name("N")
        ->transform(demos::wholeNumberIn(1, demos::MAX_SEED));
    demos::addBudgetOption(app, budget, "default work (measured with --real-time)");
    app.add_flag("--real-time", o.realTime,
                 "run on the real-time clock (default: simulated); the loops then run in threads of\n"
                 "their own on the wall clock, and no run is like another, whatever --budget says");
    app.add_flag("--verbose", o.verbose,
                 "OMPL's and the manager's warnings (shown with --budget measured or --real-time;\n"
                 "some report wall-clock times, which differ between runs)");
    app.add_option("--delay", o.delay, "perception delay in seconds, " + demos::rangeText(0.0, MAX_DELAY) +
                                           " (default 0)")
        ->type_name("SECONDS")
        ->check(demos::numberIn(0.0, MAX_DELAY));
    app.add_option("--record", o.record,
                   "the replay file (default demo_replanning.csv; it also holds the wall-clock\n"
                   "replanning times and overruns, which differ between runs)")
        ->type_name("FILE")
        ->check(demos::notEmpty());
    demos::parseOrRefuse(app, argc, argv);

    demos::loadPluginsOrRefuse(PROGRAM, o.plugins);
    if (o.help)
        demos::printHelpWithReplanners(app);
    if (!budget.empty())
        o.budget = demos::budgetMode(budget);
    else if (o.realTime)
        o.budget = manager::BudgetMode::MEASURED;
    try
    {
        o.replanner = tools::parseReplannerEntry(demos::replannerEntryText(replanner));
    }
    catch (const std::exception &e)
    {
        demos::refuse(PROGRAM, std::string("--replanner: ") + e.what());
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

/** The robot of --robot with its start and goal (those of scenarios/<robot>_spawn_on_path.yaml). */
void loadRobot(const std::string &which, tools::EpisodeConfig &config)
{
    const char *dir = std::getenv("OMPL_REPLAN_ROBOTS_DIR");
    const std::string robots = dir ? dir : OMPL_REPLAN_DEFAULT_ROBOTS_DIR;
    robot::RobotModelOptions ro;
    ro.baseLink = "base_link";
    ro.tipLink = "tool0";
    if (which == "arm")
    {
        config.robot = robot::RobotModel::makeDefaultArm();
        config.start = (Eigen::VectorXd(6) << -1.2, -1.6, 1.4, -1.4, -1.57, 0.0).finished();
        config.goal = (Eigen::VectorXd(6) << 1.2, -1.2, 1.0, -1.4, -1.57, 0.0).finished();
    }
    else if (which == "panda")
    {
        ro.baseLink = "panda_link0";
        ro.tipLink = "panda_link8";
        config.robot = robot::RobotModel::fromUrdfFile(robots + "/panda/panda.urdf", ro);
        config.start = (Eigen::VectorXd(7) << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785).finished();
        config.goal = (Eigen::VectorXd(7) << 1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0).finished();
    }
    else if (which == "ur5e")
    {
        config.robot = robot::RobotModel::fromUrdfFile(robots + "/ur5e/ur5e.urdf", ro);
        config.start = (Eigen::VectorXd(6) << 0.0, -1.57, 1.57, -1.57, -1.57, 0.0).finished();
        config.goal = (Eigen::VectorXd(6) << 1.8, -1.2, 1.2, -1.57, -1.57, 0.0).finished();
    }
    else if (which == "iiwa")
    {
        config.robot = robot::RobotModel::fromUrdfFile(robots + "/iiwa14/iiwa14.urdf", ro);
        config.start = (Eigen::VectorXd(7) << 0.0, 0.5, 0.0, -1.2, 0.0, 1.0, 0.0).finished();
        config.goal = (Eigen::VectorXd(7) << 1.5, 0.3, 0.5, -1.0, 0.3, 1.2, 0.0).finished();
    }
    else
        throw Exception("unknown robot '" + which + "'");  // parse() checked it
}

/** Refuses a replanner parameter the replanner does not know or a value it rejects, before the episode (the
    message names the parameter and lists the replanner's). */
void checkParametersOrRefuse(const tools::EpisodeConfig &config)
{
    try
    {
        const auto space = collision::makeSpaceInformation(
            config.robot, collision::SceneSnapshot::create(config.staticObstacles), config.spaceOptions);
        planners::applyPlannerParameters(*planners::allocateReplanner(config.replanner, space.si),
                                         config.replannerParameters);
    }
    catch (const std::exception &e)
    {
        demos::refuse(PROGRAM, std::string("--replanner: ") + e.what());
    }
}

/** Prints a line per event, per obstacle spawned and per collision with the true scene. Replanning times and
    overruns only with \e measured: they are wall-clock times (with the work budget a call lasts its budget in
    manager time). */
class Printer : public tools::EpisodeObserver
{
public:
    explicit Printer(bool measured) : measured_(measured)
    {
    }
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
        using manager::EventType;
        if (e.type == EventType::REPLAN_STARTED || (!measured_ && e.type == EventType::REPLAN_OVERRUN))
            return;
        if (e.type == EventType::REPLAN_FINISHED)
        {
            const char *status = planners::toString(e.status.value_or(planners::ReplanStatus::FAILED));
            if (measured_)
                std::printf("%7.3f s  replan finished: %s in %.1f ms\n", e.time, status, 1e3 * e.value);
            else
                std::printf("%7.3f s  replan finished: %s\n", e.time, status);
        }
        else
            std::printf("%7.3f s  %s\n", e.time, manager::toString(e.type));
    }
    void onSpawn(const tools::SpawnEvent &s) override
    {
        std::printf("%7.3f s  obstacle %s appears at (%.2f, %.2f, %.2f)\n", s.time, s.id.c_str(), s.position.x(),
                    s.position.y(), s.position.z());
    }

private:
    const bool measured_;
    const tools::EpisodeContext *context_{nullptr};
    std::size_t printed_{0};
};
}  // namespace

int main(int argc, char **argv)
{
    const Options options = parse(argc, argv);
    ompl::RNG::setSeed(options.seed);  // before any OMPL object exists
    const bool measured = options.realTime || options.budget == manager::BudgetMode::MEASURED;
    ompl::msg::setLogLevel(measured || options.verbose ? ompl::msg::LOG_WARN : ompl::msg::LOG_ERROR);
    try
    {
        tools::EpisodeConfig config;
        loadRobot(options.robot, config);
        // The world: a floor; three spheres that appear on the robot's remaining path (at the tool tip of a
        // configuration on it), as in scenarios/<robot>_spawn_on_path.yaml; for the arm and the Panda, a box that
        // crosses the workspace once (the robot waits for it or goes round it).
        config.staticObstacles.push_back({"floor", robot::Shape::box(2.0, 2.0, 0.05),
                                          Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.03))});
        auto spawned = tools::DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(0.08), {0.4, 0.9, 1.4}, 0.0,
                                                               "spawned");
        spawned.minDistance = 0.12;  // from the tool tip now and at the goal (m)
        config.dynamicObstacles.push_back(spawned);
        if (options.robot == "arm" || options.robot == "panda")
            config.dynamicObstacles.push_back(tools::DynamicObstacleSpec::linear(
                robot::Shape::box(0.1, 0.1, 0.3), {0.45, -0.8, 0.6}, {0.45, 0.8, 0.6}, 0.4, 0.5, false, "crossing"));
        config.replanner = options.replanner.name;
        config.replannerParameters = options.replanner.parameters;
        config.seed = options.seed;
        config.perceptionDelay = options.delay;
        config.perceptionPadding = 0.01;
        config.monitor.clearanceIgnored = {"floor"};  // the arm stands on it
        // Motion checks every ~0.02 rad (OMPL's default, 1 % of the joint space's extent, is 0.15 rad for the arm:
        // a link 0.8 m from the base could pass through a small obstacle between two checks).
        config.spaceOptions.resolution = 0.02 / robot::makeStateSpace(*config.robot)->getMaximumExtent();
        config.settings.clock = options.realTime ? manager::ClockMode::REAL_TIME : manager::ClockMode::SIMULATED;
        config.settings.budget = options.budget;
        config.settings.timeLimit = 30.0;
        checkParametersOrRefuse(config);

        const std::string budget =
            options.budget == manager::BudgetMode::WORK
                ? "work budget " + std::to_string(config.settings.workBudget) + " checks per call"
                : "measured budget";
        std::printf("robot %s (%u joints), replanner %s, %s clock, %s, perception delay %.3f s%s\n",
                    config.robot->getName().c_str(), config.robot->getDimension(), options.replanner.label.c_str(),
                    toString(config.settings.clock), budget.c_str(), config.perceptionDelay,
                    measured ? " (times measured: not reproducible)" : "");

        Printer printer(measured);
        tools::EpisodeRecorder recorder(50.0);
        const tools::EpisodeMetrics m = tools::runEpisode(config, {&printer, &recorder});
        recorder.write(options.record);

        std::printf("\nresult: %s after %.2f s; initial path length %.2f rad; %zu replans", m.finalState.c_str(),
                    m.executionTime, m.initialPathLength, m.replanCalls);
        if (measured)
            std::printf(" (median %.1f ms)", 1e3 * m.replanTimeP50);
        std::printf(", %zu path switches, %zu stops, %zu replanner faults\n", m.pathSwitches, m.stops,
                    m.replannerFaults);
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
