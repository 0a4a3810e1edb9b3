// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_SCENARIO_
#define OMPL_REPLAN_TOOLS_SCENARIO_

#include "ompl_replan/tools/EpisodeRunner.h"

#include <map>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief A replanner of a scenario: its registry name and the parameters to set on it (by declareParam name). */
struct ReplannerEntry
{
    std::string name;
    std::map<std::string, std::string> parameters;
    /** How results name it: the name, plus the parameters in brackets when there are any
        ("FromScratch[planner=RRTstar]"). */
    std::string label;
};

/** \brief A start and a goal. */
struct Query
{
    Eigen::VectorXd start;
    Eigen::VectorXd goal;
};

/** \brief A benchmark scenario, as read from a YAML file (docs/scenarios.md). */
struct Scenario
{
    std::string name;
    /** The file it was read from. */
    std::string file;
    /** Episode i uses seed + i. */
    std::uint64_t seed{1};
    std::size_t episodes{50};
    robot::RobotModelConstPtr robot;
    /** Episodes cycle through the queries. */
    std::vector<Query> queries;
    std::vector<collision::Obstacle> staticObstacles;
    std::vector<DynamicObstacleSpec> dynamicObstacles;
    manager::ManagerSettings settings;
    double initialPlanningTime{5.0};
    /** manager.perception_delay (s), perception_padding (m), velocities, position_noise (m): the simulated
        perception (SimulatedWorldOptions). */
    double perceptionDelay{0.0};
    double perceptionPadding{0.0};
    VelocitySource velocities{VelocitySource::GIVEN};
    double positionNoise{0.0};
    collision::SpaceInformationOptions spaceOptions;
    /** The plugin files of 'plugins' (relative ones resolved against the scenario file's folder), loaded by
        loadScenario() before the replanners were read. */
    std::vector<std::string> plugins;
    /** 'replanners'; empty when the file has none (the command line names them: ompl_replan_benchmark
        --replanners). */
    std::vector<ReplannerEntry> replanners;

    /** \brief The configuration of episode \e episode (0-based) with replanner \e entry. */
    EpisodeConfig episodeConfig(std::size_t episode, const ReplannerEntry &entry) const;
};

/** \brief Reads and checks a scenario file. Every mistake (unknown key, wrong type, a key given twice or that is not
    a name, a number out of its documented range (docs/scenarios.md, "Limits"; integers are read as integers), a
    key without effect, two obstacles of the same name, wrong dimension of a start or goal, a start or goal out of
    bounds or in collision, an unknown replanner, OMPL planner or parameter, a missing robot file, a plugin that
    cannot be loaded) throws ompl_replan::Exception naming the file, the line and what was expected.
    The plugins of 'plugins' are loaded (planners::loadReplannerPlugin()) before the replanners are resolved, so
    that 'replanners' can name theirs.
    Robot files are looked up as given (absolute), relative to the scenario file, then relative to
    \e robotsDir ($OMPL_REPLAN_ROBOTS_DIR, or the default passed by the caller). */
Scenario loadScenario(const std::string &file, const std::string &robotsDir = "");

/** \brief Parses one replanner entry written as on the command line: "NAME" or "NAME:param=value,param=value". */
ReplannerEntry parseReplannerEntry(const std::string &text);
}  // namespace ompl_replan::tools

#endif
