// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_EPISODE_RUNNER_
#define OMPL_REPLAN_TOOLS_EPISODE_RUNNER_

#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/manager/ReplanManager.h"
#include "ompl_replan/tools/DynamicObstacle.h"
#include "ompl_replan/tools/EpisodeMetrics.h"
#include "ompl_replan/tools/EpisodeMonitor.h"
#include "ompl_replan/tools/SimulatedWorld.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief Everything one episode needs (design.md section 5). */
struct EpisodeConfig
{
    robot::RobotModelConstPtr robot;
    Eigen::VectorXd start;
    Eigen::VectorXd goal;
    std::vector<collision::Obstacle> staticObstacles;
    std::vector<DynamicObstacleSpec> dynamicObstacles;
    manager::ManagerSettings settings;
    /** manager::ManagerSetup::initialPlanningTime. */
    double initialPlanningTime{5.0};
    /** A name of planners::registeredReplanners(). */
    std::string replanner{"FromScratch"};
    /** Applied with replanner->params().setParam(name, value); an unknown name or a rejected value throws. */
    std::map<std::string, std::string> replannerParameters;
    /** The SpaceInformation of the replanner. */
    collision::SpaceInformationOptions spaceOptions;
    /** Seconds between the true scene and the perceived one. */
    double perceptionDelay{0.0};
    /** Safety margin (m) around the perceived dynamic obstacles (SimulatedWorldOptions::perceptionPadding). */
    double perceptionPadding{0.0};
    /** Where the perceived velocities come from (SimulatedWorldOptions::velocities). */
    VelocitySource velocities{VelocitySource::GIVEN};
    /** Perception position noise (m, standard deviation; SimulatedWorldOptions::positionNoise). */
    double positionNoise{0.0};
    /** Seeds the simulated world (obstacles). OMPL's own generator is process-wide and is not touched: set it with
        ompl::RNG::setSeed() once per process, before any OMPL object exists. */
    std::uint64_t seed{0};
    /** Copied into the metrics. */
    std::size_t episode{0};
    /** Its separation and separationReactionTime are replaced by those of \e settings. */
    EpisodeMonitorOptions monitor;
    /** Real-time clock only: wall seconds waited beyond settings.timeLimit before the episode is stopped. */
    double completionMargin{10.0};
};

/** \brief What an observer can reach during an episode (valid from EpisodeObserver::onStart() until
    EpisodeObserver::onFinish() returns). */
struct EpisodeContext
{
    const EpisodeConfig &config;
    manager::ReplanManager &manager;
    SimulatedWorld &world;
    const EpisodeMonitor &monitor;
};

/** \brief Hooks into runEpisode(), to print events or record a replay. onStart() and onFinish() run in the caller's
    thread; the others run in the manager's scene-check thread (real time) or its simulation thread, one at a time,
    so an observer needs no lock of its own. None runs in the execution step. */
class EpisodeObserver
{
public:
    virtual ~EpisodeObserver() = default;
    /** \brief The manager and the world are built; the first path is not planned yet. */
    virtual void onStart(const EpisodeContext &context)
    {
        (void)context;
    }
    /** \brief After the world moved to \e t, before the manager checks the scene. */
    virtual void onWorldUpdate(double t)
    {
        (void)t;
    }
    virtual void onEvent(const manager::Event &event)
    {
        (void)event;
    }
    virtual void onSpawn(const SpawnEvent &spawn)
    {
        (void)spawn;
    }
    /** \brief The episode is over (threads joined); \e metrics is final. */
    virtual void onFinish(const EpisodeMetrics &metrics)
    {
        (void)metrics;
    }
};

/** \brief Runs one episode: builds the true and perceived scenes (SimulatedWorld), the replanner's
    SpaceInformation on the perceived scene, the replanner by name (with its parameters), the manager (its world
    update moves the world and feeds the EpisodeMonitor, whose sink takes every command), runs it to completion and
    returns the metrics.

    Bad input (no robot, an unknown replanner or parameter, bad settings or specs, a start or goal in collision)
    throws ompl_replan::Exception. An episode whose first path is not found returns metrics with
    initialPathFound == false instead. */
EpisodeMetrics runEpisode(const EpisodeConfig &config, const std::vector<EpisodeObserver *> &observers = {});

}  // namespace ompl_replan::tools

#endif
