// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The replanners in OMPL's own benchmark (docs/omplTools.md): every registered replanner (or those named) solves one
// problem in ompl::tools::Benchmark, which writes an OMPL log for ompl_benchmark_statistics and Planner Arena.
// Also built against the installed package by CI's consumer stage.
//
//   demo_ompl_benchmark --robot panda --runs 10 --time 1 --log panda.log
//   ompl_benchmark_statistics panda.log -d panda.db
#include "CommandLine.h"

#include <ompl_replan/Exception.h>
#include <ompl_replan/collision/Scene.h>
#include <ompl_replan/collision/SpaceInformation.h>
#include <ompl_replan/planners/GeometricPlanners.h>
#include <ompl_replan/planners/PlannerParameters.h>
#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/planners/ReplannerRegistry.h>
#include <ompl_replan/robot/RobotModel.h>
#include <ompl_replan/robot/StateSpace.h>
#include <ompl_replan/tools/EpisodeMetrics.h>
#include <ompl_replan/tools/Scenario.h>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#ifndef OMPL_REPLAN_DEFAULT_ROBOTS_DIR
#define OMPL_REPLAN_DEFAULT_ROBOTS_DIR "../shared/robots"  // built outside the tree (CI's consumer)
#endif

using namespace ompl_replan;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
struct Options
{
    bool help{false};
    std::string robot{"arm"};
    std::vector<std::string> replanners;    // NAME or NAME:param=value,...; empty: every registered one
    std::vector<std::string> omplPlanners;  // OMPL's own planners beside them, for reference
    std::vector<std::string> plugins;
    bool overrun{false};
    unsigned int runs{10};
    double time{1.0};
    unsigned long seed{1};
    std::string log{"demo_ompl_benchmark.log"};
};

constexpr const char *PROGRAM = "demo_ompl_benchmark";
constexpr const char *DESCRIPTION =
    "Each replanner solves the robot's problem N times for at most SECONDS in ompl::tools::Benchmark;\n"
    "the OMPL log is for ompl_benchmark_statistics LOG -d LOG.db and Planner Arena (docs/omplTools.md).";
/** The most runs per planner, and the longest run (s). */
constexpr std::uint64_t MAX_RUNS = 100000;
constexpr double MAX_TIME = 3600.0;

Options parse(int argc, char **argv)
{
    Options o;
    CLI::App app(DESCRIPTION, PROGRAM);
    demos::useConventions(app, o.help, &o.robot, OMPL_REPLAN_DEFAULT_ROBOTS_DIR);
    app.add_option("--replanner", o.replanners, "a replanner, with parameters; repeatable (default: all registered)")
        ->type_name("NAME[:param=value,...]")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false);
    app.add_option("--plugin", o.plugins, "load the replanners of a plugin first; repeatable")
        ->type_name("FILE.so")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false)
        ->check(demos::notEmpty());
    app.add_option("--ompl-planner", o.omplPlanners, "one of OMPL's planners beside them, for reference; repeatable")
        ->type_name("NAME")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false)
        ->check(demos::oneOf(planners::geometricPlannerNames()));
    app.add_option("--runs", o.runs, "runs per planner, " + demos::rangeText(1, MAX_RUNS) + " (default 10)")
        ->type_name("N")
        ->transform(demos::wholeNumberIn(1, MAX_RUNS));
    app.add_option("--time", o.time, "time limit of a run in seconds, " + demos::rangeText(1e-3, MAX_TIME) +
                                         " (default 1)")
        ->type_name("SECONDS")
        ->check(demos::numberIn(1e-3, MAX_TIME));
    app.add_option("--seed", o.seed, "OMPL's seed, " + demos::rangeText(1, demos::MAX_SEED) + " (default 1)")
        ->type_name("N")
        ->transform(demos::wholeNumberIn(1, demos::MAX_SEED));
    app.add_option("--log", o.log, "the OMPL log (default demo_ompl_benchmark.log)")
        ->type_name("FILE")
        ->check(demos::notEmpty());
    app.add_flag("--overrun", o.overrun,
                 "also time each solve() against a time limit evaluated in the planner's thread (Benchmark's is "
                 "evaluated every 0.1 s by a helper thread)");
    demos::parseOrRefuse(app, argc, argv);

    demos::loadPluginsOrRefuse(PROGRAM, o.plugins);
    if (o.help)
        demos::printHelpWithReplanners(app);
    for (const auto &spec : o.replanners)
    {
        try
        {
            tools::parseReplannerEntry(spec);
        }
        catch (const std::exception &e)
        {
            demos::refuse(PROGRAM, std::string("--replanner: ") + e.what());
        }
    }
    return o;
}

/** The robot of --robot, with its start and goal: the demos' problem (demo_planning). */
robot::RobotModelPtr loadRobot(const std::string &which, Eigen::VectorXd &start, Eigen::VectorXd &goal)
{
    if (which == "panda")
    {
        const char *dir = std::getenv("OMPL_REPLAN_ROBOTS_DIR");
        robot::RobotModelOptions options;
        options.baseLink = "panda_link0";
        options.tipLink = "panda_link8";
        start.resize(7);
        start << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
        goal.resize(7);
        goal << 1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0;
        return robot::RobotModel::fromUrdfFile(
            std::string(dir ? dir : OMPL_REPLAN_DEFAULT_ROBOTS_DIR) + "/panda/panda.urdf", options);
    }
    start.resize(6);
    start << -1.2, -1.6, 1.4, -1.4, -1.57, 0.0;
    goal.resize(6);
    goal << 1.2, -1.2, 1.0, -1.4, -1.57, 0.0;
    return robot::RobotModel::makeDefaultArm();
}
/** How long after a time limit of \e seconds each of \e runs solve() calls returns, when the limit is evaluated in
    the planner's thread at every check (ompl::base::timedPlannerTerminationCondition(seconds)). */
std::vector<double> overruns(const ob::PlannerPtr &planner, og::SimpleSetup &setup, unsigned int runs, double seconds)
{
    std::vector<double> late;
    planner->setProblemDefinition(setup.getProblemDefinition());
    for (unsigned int r = 0; r < runs; ++r)
    {
        planner->clear();
        setup.getProblemDefinition()->clearSolutionPaths();
        const auto start = std::chrono::steady_clock::now();
        planner->solve(ob::timedPlannerTerminationCondition(seconds));
        late.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - seconds);
    }
    return late;
}
}  // namespace

int main(int argc, char **argv)
{
    const Options options = parse(argc, argv);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(options.seed);
    try
    {
        Eigen::VectorXd start, goal;
        const robot::RobotModelPtr model = loadRobot(options.robot, start, goal);
        collision::Scene scene;
        const auto at = [](double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); };
        scene.addObstacle("table", robot::Shape::box(1.2, 1.2, 0.05), at(0.4, 0.0, -0.03));
        scene.addObstacle("ball_1", robot::Shape::sphere(0.1), at(0.5, 0.2, 0.6));
        scene.addObstacle("ball_2", robot::Shape::sphere(0.1), at(0.45, -0.25, 0.45));
        scene.addObstacle("post", robot::Shape::cylinder(0.05, 0.5), at(0.3, -0.4, 0.25));

        // The space of any OMPL program: state space, validity checker and motion validator in one call.
        const collision::CollisionSpaceInformation space = collision::makeSpaceInformation(model, scene);
        og::SimpleSetup setup(space.si);
        ob::ScopedState<> s(space.si->getStateSpace()), g(space.si->getStateSpace());
        robot::fromEigen(*space.si->getStateSpace(), start, s.get());
        robot::fromEigen(*space.si->getStateSpace(), goal, g.get());
        setup.setStartAndGoalStates(s, g);

        ompl::tools::Benchmark benchmark(setup, "ompl_replan_" + options.robot);
        std::vector<ob::PlannerPtr> all;
        std::vector<std::string> specs = options.replanners;
        if (specs.empty())
            specs = planners::registeredReplanners();
        for (const auto &spec : specs)
        {
            const tools::ReplannerEntry entry = tools::parseReplannerEntry(spec);
            const planners::ReplannerPtr replanner = planners::allocateReplanner(entry.name, space.si);
            planners::applyPlannerParameters(*replanner, entry.parameters);
            replanner->setName(entry.label);
            all.push_back(replanner);
        }
        for (const auto &name : options.omplPlanners)
            all.push_back(planners::allocateGeometricPlanner(name, space.si));
        for (const auto &planner : all)
            benchmark.addPlanner(planner);
        // Benchmark's simplification and progress sampling as OMPL's own demos use them.
        ompl::tools::Benchmark::Request request(options.time, 4096.0, options.runs, 0.05, false, false, true);
        benchmark.benchmark(request);
        if (!benchmark.saveResultsToFile(options.log.c_str()))
            throw Exception("cannot write the OMPL log '" + options.log + "'");

        const ompl::tools::Benchmark::CompleteExperiment &experiment = benchmark.getRecordedExperimentData();
        std::printf("%s: %zu replanners x %u runs of at most %.3f s -> %s\n", experiment.name.c_str(),
                    experiment.planners.size(), options.runs, options.time, options.log.c_str());
        for (const auto &planner : experiment.planners)
        {
            std::vector<double> times;
            unsigned int solved = 0;
            for (const auto &run : planner.runs)
            {
                times.push_back(std::stod(run.at("time REAL")));
                solved += run.at("solved BOOLEAN") == "1" ? 1 : 0;
            }
            std::printf("  %-40s solved %u/%zu, solve() median %.4f s, max %.4f s\n", planner.name.c_str(), solved,
                        planner.runs.size(), tools::percentile(times, 50.0),
                        times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()));
        }
        if (options.overrun)
        {
            std::printf(
                "solve() past a %.3f s limit evaluated in the planner's thread (%u runs; a planner that "
                "solves sooner shows a negative time):\n",
                options.time, options.runs);
            for (const auto &planner : all)
            {
                const std::vector<double> late = overruns(planner, setup, options.runs, options.time);
                std::printf("  %-40s median %+.2f ms, max %+.2f ms\n", planner->getName().c_str(), 1e3 * tools::percentile(late, 50.0),
                            1e3 * *std::max_element(late.begin(), late.end()));
            }
        }
        return 0;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "demo_ompl_benchmark: %s\n", e.what());
        return 1;
    }
}
