// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/EpisodeRunner.h"

#include "ompl_replan/Exception.h"

#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>

namespace ompl_replan::tools
{
namespace
{
void fillMetrics(EpisodeMetrics &m, const manager::ManagerStatistics &stats)
{
    m.initialPathLength = stats.initialPathLength;
    const SampleSummary replans = summarize(stats.replanTimes);
    m.replanCalls = stats.replanCalls;
    m.replanTimeMean = replans.mean;
    m.replanTimeStd = replans.std;
    m.replanTimeP50 = replans.p50;
    m.replanTimeP95 = replans.p95;
    m.replanTimeMax = replans.max;
    if (!stats.replanTimes.empty() && stats.replanCpuTimes.size() == stats.replanTimes.size())
    {
        const auto longest = std::max_element(stats.replanTimes.begin(), stats.replanTimes.end());
        m.replanTimeMaxCpu = stats.replanCpuTimes[static_cast<std::size_t>(longest - stats.replanTimes.begin())];
    }
    if (!stats.replanChecks.empty())
    {
        const std::vector<double> checks(stats.replanChecks.begin(), stats.replanChecks.end());
        m.replanChecksP50 = percentile(checks, 50.0);
        m.replanChecksMax = *std::max_element(stats.replanChecks.begin(), stats.replanChecks.end());
    }
    m.refusedChecks = stats.refusedChecks;
    m.reportedPaths = stats.reportedPaths;
    const SampleSummary obstructed = summarize(stats.obstructedReplanTimes);
    m.obstructedReplanCalls = stats.obstructedReplanCalls;
    m.obstructedReplanTimeP50 = obstructed.p50;
    m.obstructedReplanTimeP95 = obstructed.p95;
    m.obstructedReplanTimeMax = obstructed.max;
    const SampleSummary toPath = summarize(stats.obstructionToPathTimes);
    m.resolvedObstructions = toPath.count;
    m.obstructionToPathMean = toPath.mean;
    m.obstructionToPathMax = toPath.max;
    m.pathSwitches = stats.pathSwitches;
    m.stops = stats.stops;
    m.escapes = stats.escapes;
    m.separationStops = stats.separationStops;
    m.replannerFaults = stats.replannerFaults;
    m.missedSwitches = stats.missedSwitches;
}
}  // namespace

EpisodeMetrics runEpisode(const EpisodeConfig &config, const std::vector<EpisodeObserver *> &observers)
{
    if (!config.robot)
        throw Exception("runEpisode: no robot model");
    if (!std::isfinite(config.completionMargin) || config.completionMargin < 0.0)
        throw Exception("runEpisode: completionMargin must be finite and non-negative");
    for (const auto *o : observers)
        if (!o)
            throw Exception("runEpisode: null observer");
    config.robot->checkConfiguration(config.start, "runEpisode: start configuration");
    config.robot->checkConfiguration(config.goal, "runEpisode: goal configuration");
    config.settings.validate();

    SimulatedWorldOptions worldOptions;
    worldOptions.perceptionDelay = config.perceptionDelay;
    worldOptions.perceptionPadding = config.perceptionPadding;
    worldOptions.velocities = config.velocities;
    worldOptions.positionNoise = config.positionNoise;
    worldOptions.seed = config.seed;
    worldOptions.keepFree = {config.start, config.goal};
    SimulatedWorld world(config.robot, config.staticObstacles, config.dynamicObstacles, worldOptions);

    EpisodeMonitorOptions monitorOptions = config.monitor;
    monitorOptions.separation = config.settings.separation;
    monitorOptions.separationReactionTime = config.settings.separationReactionTime();
    EpisodeMonitor monitor(config.robot, world.getTrueScene(), monitorOptions);

    manager::ManagerSetup setup;
    setup.robot = config.robot;
    setup.scene = world.getPerceivedScene();
    setup.space = config.spaceOptions;
    setup.replanner = manager::ReplannerFactory(config.replanner, config.replannerParameters);
    setup.start = config.start;
    setup.goal = config.goal;
    setup.settings = config.settings;
    setup.initialPlanningTime = config.initialPlanningTime;
    manager::ReplanManager mgr(setup);

    world.attach(mgr);
    world.setSpawnCallback(
        [&observers](const SpawnEvent &e)
        {
            for (auto *o : observers)
                o->onSpawn(e);
        });
    mgr.setCommandSink(monitor.sink());
    mgr.setWorldUpdate(
        [&](double t)
        {
            // The commands since the last update ran in the world as it is now: check them before it moves.
            monitor.update();
            world.update(t);
            for (auto *o : observers)
                o->onWorldUpdate(t);
        });
    for (auto *o : observers)
        mgr.addObserver([o](const manager::Event &e) { o->onEvent(e); });

    const EpisodeContext context{config, mgr, world, monitor};
    for (auto *o : observers)
        o->onStart(context);

    EpisodeMetrics m;
    m.replanner = config.replanner;
    m.seed = config.seed;
    m.episode = config.episode;
    m.startGoalDistance = (config.goal - config.start).norm();
    m.initialPathFound = true;
    try
    {
        mgr.start();
    }
    catch (const Exception &e)
    {
        // The only way start() fails after a successful construction: no first path.
        m.initialPathFound = false;
        m.finalState = "no initial path";
        OMPL_WARN("%s, seed %llu: %s", config.replanner.c_str(), static_cast<unsigned long long>(config.seed),
                  e.what());
    }
    if (m.initialPathFound)
    {
        const double timeout = config.settings.clock == manager::ClockMode::REAL_TIME
                                   ? config.settings.timeLimit + config.completionMargin
                                   : -1.0;
        mgr.waitForCompletion(timeout);
        mgr.stop();
        monitor.finish();
        const auto state = mgr.getState();
        m.finalState = manager::toString(state);
        m.goalReached = state == manager::ManagerState::GOAL_REACHED;
        const auto stats = mgr.getStatistics();
        fillMetrics(m, stats);
        m.executionTime = stats.executionTime > 0.0 ? stats.executionTime : monitor.getLastTime();
    }
    m.collisions = monitor.getCollisions();
    m.collisionsStopped = monitor.getCollisionsStopped();
    m.obstaclesSpawned = world.getNumDynamicObstacles();
    m.jointLength = monitor.getJointLength();
    m.toolLength = monitor.getToolLength();
    m.minimumClearance = monitor.getMinimumClearance();
    m.minSeparation = monitor.getMinimumSeparation();
    m.ssmViolationTime = monitor.getSsmViolationTime();
    m.maxSpeedNearHuman = monitor.getMaxSpeedNearHuman();
    m.commandsChecked = monitor.getNumCommands();
    m.commandsDropped = monitor.getNumDropped();
    m.success = m.goalReached && m.collisions == 0;
    for (auto *o : observers)
        o->onFinish(m);
    return m;
}
}  // namespace ompl_replan::tools
