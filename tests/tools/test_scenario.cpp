// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Scenario files: every file shipped in scenarios/ loads; the perception keys (velocities, position_noise,
// perception_padding) and the obstacle keys human and pauses parse, and bad values are errors naming the file,
// the line and the key.
#include "TestUtils.h"

#include <ompl_replan/Exception.h>
#include <ompl_replan/tools/Scenario.h>

#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

using namespace ompl_replan;

namespace
{
std::vector<std::string> shippedScenarios()
{
    const std::string dir = std::string(OMPL_REPLAN_SOURCE_DIR) + "/scenarios";
    std::vector<std::string> files;
    if (DIR *d = opendir(dir.c_str()))
    {
        while (const dirent *e = readdir(d))
        {
            const std::string name = e->d_name;
            if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml")
                files.push_back(dir + "/" + name);
        }
        closedir(d);
    }
    std::sort(files.begin(), files.end());
    return files;
}

/** A point-robot scenario with \e manager as its manager map and \e obstacle as its one dynamic obstacle. */
std::string writeScenario(const std::string &name, const std::string &manager, const std::string &obstacle)
{
    const std::string file = testing::TempDir() + "/" + name + ".yaml";
    std::ofstream out(file);
    out << "name: " << name << "\n"
        << "robot: {point: {dimension: 3, radius: 0.05, lower: [0, 0, 0], upper: [2, 2, 2]}}\n"
        << "start: [0.1, 0.1, 0.1]\n"
        << "goal: [1.9, 1.9, 1.9]\n"
        << "dynamic_obstacles:\n"
        << "  - " << obstacle << "\n"
        << "manager: " << manager << "\n"
        << "replanners: [FromScratch]\n";
    return file;
}

const std::string PERSON =
    "{id: p, motion: waypoints, shape: capsule, radius: 0.2, length: 1.0, human: true, "
    "speed: 1.0, points: [[1, 0.5, 1], [1, 1.5, 1]], pauses: [0.5, 2.0]}";

/** The message of the exception loading \e file throws, or "" when it loads. */
std::string loadError(const std::string &file)
{
    try
    {
        tools::loadScenario(file, test::robotsDir());
    }
    catch (const Exception &e)
    {
        return e.what();
    }
    return "";
}

const std::string POINT_ROBOT = "robot: {point: {dimension: 3, radius: 0.05, lower: [0, 0, 0], upper: [2, 2, 2]}}";

/** A point-robot scenario: name, \e robot, start and goal on lines 1 to 4, then \e lines (from line 5 on), then
    "replanners: [FromScratch]" unless \e lines give the replanners. */
std::string writeLines(const std::string &name, const std::string &lines, const std::string &robot = POINT_ROBOT)
{
    const std::string file = testing::TempDir() + "/" + name + ".yaml";
    std::ofstream out(file);
    out << "name: " << name << "\n"
        << robot << "\n"
        << "start: [0.1, 0.1, 0.1]\n"
        << "goal: [1.9, 1.9, 1.9]\n"
        << lines;
    if (lines.find("replanners:") == std::string::npos)
        out << "replanners: [FromScratch]\n";
    return file;
}

/** A mistake in a scenario and what its error must say. */
struct BadScenario
{
    std::string name;
    std::string lines;
    int line;
    std::vector<std::string> parts;
    std::string robot{POINT_ROBOT};
};

/** Loading \e file throws an ompl_replan::Exception, nothing else, whose message starts with "FILE:LINE: " and
    holds each of \e parts and none of yaml-cpp's own texts. */
void expectLoadError(const std::string &file, int line, const std::vector<std::string> &parts)
{
    std::string message;
    try
    {
        tools::loadScenario(file, test::robotsDir());
        ADD_FAILURE() << file << " loads";
        return;
    }
    catch (const Exception &e)
    {
        message = e.what();
    }
    catch (const std::exception &e)
    {
        ADD_FAILURE() << "not an ompl_replan::Exception: " << e.what();
        return;
    }
    const std::string where = file + ":" + std::to_string(line) + ": ";
    EXPECT_EQ(message.rfind(where, 0), 0u) << "expected " << where << "...; got: " << message;
    for (const auto &p : parts)
        EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' missing from: " << message;
    for (const char *raw : {"operator[]", "bad conversion", "basic_filebuf", "SceneSnapshot"})
        EXPECT_EQ(message.find(raw), std::string::npos) << message;
}

void expectLoadErrors(const std::vector<BadScenario> &cases)
{
    for (const auto &c : cases)
    {
        SCOPED_TRACE(c.name);
        expectLoadError(writeLines(c.name, c.lines, c.robot), c.line, c.parts);
    }
}
}  // namespace

TEST(Scenarios, EveryShippedScenarioLoads)
{
    const auto files = shippedScenarios();
    ASSERT_GE(files.size(), 10u);
    for (const auto &name : {"point3d_crossing.yaml", "panda_person_visit.yaml", "arm_person_walkthrough.yaml"})
        EXPECT_TRUE(std::any_of(files.begin(), files.end(),
                                [&](const std::string &f) {
                                    return f.size() >= std::string(name).size() &&
                                           f.substr(f.size() - std::string(name).size()) == name;
                                }))
            << name;
    for (const auto &file : files)
    {
        if (file.find("panda") != std::string::npos || file.find("ur5e") != std::string::npos ||
            file.find("iiwa") != std::string::npos)
        {
            if (!test::haveRealRobots())
                continue;
        }
        const std::string error = loadError(file);
        EXPECT_EQ(error, "") << file;
    }
}

TEST(Scenarios, PeopleAreMarkedInTheShippedPersonScenes)
{
    const std::string dir = std::string(OMPL_REPLAN_SOURCE_DIR) + "/scenarios/";
    const auto walk = tools::loadScenario(dir + "arm_person_walkthrough.yaml", test::robotsDir());
    ASSERT_FALSE(walk.dynamicObstacles.empty());
    for (const auto &o : walk.dynamicObstacles)
        EXPECT_TRUE(o.human) << o.id;
    const auto crossing = tools::loadScenario(dir + "point3d_crossing.yaml", test::robotsDir());
    for (const auto &o : crossing.dynamicObstacles)
    {
        EXPECT_FALSE(o.human) << o.id;
        EXPECT_GE(o.speed, 0.5) << o.id;
        EXPECT_LE(o.speed, 0.8) << o.id;
    }
    if (!test::haveRealRobots())
        GTEST_SKIP() << "no Panda model";
    const auto visit = tools::loadScenario(dir + "panda_person_visit.yaml", test::robotsDir());
    ASSERT_FALSE(visit.dynamicObstacles.empty());
    for (const auto &o : visit.dynamicObstacles)
    {
        EXPECT_TRUE(o.human) << o.id;
        ASSERT_EQ(o.pauses.size(), o.points.size());
        EXPECT_GT(*std::max_element(o.pauses.begin(), o.pauses.end()), 2.0);  // it stands for a while
    }
}

TEST(Scenarios, PerceptionAndPersonKeysParse)
{
    const auto s =
        tools::loadScenario(writeScenario("keys",
                                          "{velocities: estimated, position_noise: 0.01, perception_delay: 0.05, "
                                          "perception_padding: 0.02}",
                                          PERSON));
    EXPECT_EQ(s.velocities, tools::VelocitySource::ESTIMATED);
    EXPECT_DOUBLE_EQ(s.positionNoise, 0.01);
    EXPECT_DOUBLE_EQ(s.perceptionPadding, 0.02);
    ASSERT_EQ(s.dynamicObstacles.size(), 1u);
    EXPECT_TRUE(s.dynamicObstacles[0].human);
    EXPECT_EQ(s.dynamicObstacles[0].pauses, (std::vector<double>{0.5, 2.0}));
    const auto config = s.episodeConfig(0, s.replanners.front());
    EXPECT_EQ(config.velocities, tools::VelocitySource::ESTIMATED);
    EXPECT_DOUBLE_EQ(config.positionNoise, 0.01);
    EXPECT_DOUBLE_EQ(config.perceptionPadding, 0.02);
    EXPECT_TRUE(config.dynamicObstacles[0].human);

    // Defaults: given velocities, no noise, not a person; one pause for every waypoint.
    const auto d = tools::loadScenario(
        writeScenario("defaults", "{clock: simulated}",
                      "{motion: waypoints, shape: sphere, radius: 0.1, speed: 1, points: [[1, 1, 1], [1, 1.5, 1]], "
                      "pauses: 1.5}"));
    EXPECT_EQ(d.velocities, tools::VelocitySource::GIVEN);
    EXPECT_EQ(d.positionNoise, 0.0);
    EXPECT_FALSE(d.dynamicObstacles[0].human);
    EXPECT_EQ(d.dynamicObstacles[0].pauses, (std::vector<double>{1.5, 1.5}));
    EXPECT_EQ(tools::loadScenario(writeScenario("none", "{velocities: none}", PERSON)).velocities,
              tools::VelocitySource::NONE);
}

TEST(Scenarios, MovingWorldAndSeparationKeysParse)
{
    const auto s = tools::loadScenario(writeScenario(
        "separation",
        "{check_horizon: 0.8, prediction_slab: 0.02, escape: false, separation_from_moving_obstacles: true, "
        "separation: {human_speed: 2.0, use_measured_human_speed: true, reaction_time: 0.1, intrusion_distance: 0.85, "
        "human_position_uncertainty: 0.08, robot_position_uncertainty: 0.02, resume_hysteresis: 0.1, "
        "resume_speed_share: 0.6}}",
        PERSON));
    EXPECT_DOUBLE_EQ(s.settings.checkHorizon, 0.8);
    EXPECT_DOUBLE_EQ(s.settings.predictionSlab, 0.02);
    EXPECT_FALSE(s.settings.escape);
    EXPECT_TRUE(s.settings.separationFromMovingObstacles);
    const safety::SeparationParameters &p = s.settings.separation;
    EXPECT_DOUBLE_EQ(p.humanSpeed, 2.0);
    EXPECT_TRUE(p.useMeasuredHumanSpeed);
    EXPECT_DOUBLE_EQ(p.reactionTime, 0.1);
    EXPECT_DOUBLE_EQ(p.intrusionDistance, 0.85);
    EXPECT_DOUBLE_EQ(p.humanPositionUncertainty, 0.08);
    EXPECT_DOUBLE_EQ(p.robotPositionUncertainty, 0.02);
    EXPECT_DOUBLE_EQ(p.resumeHysteresis, 0.1);
    EXPECT_DOUBLE_EQ(p.resumeSpeedShare, 0.6);
    // Defaults: ISO 13855's walking speed, the derived reaction time, people only.
    const auto d = tools::loadScenario(writeScenario("separation_defaults", "{clock: simulated}", PERSON));
    EXPECT_DOUBLE_EQ(d.settings.separation.humanSpeed, 1.6);
    EXPECT_LT(d.settings.separation.reactionTime, 0.0);
    EXPECT_FALSE(d.settings.separationFromMovingObstacles);
    EXPECT_TRUE(d.settings.escape);
    EXPECT_DOUBLE_EQ(d.settings.separation.resumeSpeedShare, 0.8);

    for (const auto &[manager, expected] : std::vector<std::pair<std::string, std::string>>{
             {"{separation: {human_speed: -1}}", "'human_speed' must be in (0, 10] m/s"},
             {"{separation: {resume_speed_share: 0}}", "'resume_speed_share' must be in (0, 1]"},
             {"{separation: {human_sped: 1}}", "unknown key 'human_sped' in manager: separation"},
             {"{separation_from_moving_obstacles: maybe}", "'separation_from_moving_obstacles' must be true or false"},
             {"{prediction_slab: 0}", "'prediction_slab' must be in [0.001, 10] s"}})
    {
        const std::string file = writeScenario("bad_separation", manager, PERSON);
        const std::string error = loadError(file);
        EXPECT_NE(error.find(expected), std::string::npos) << manager << ": " << error;
        EXPECT_NE(error.find(file + ":"), std::string::npos) << manager << ": " << error;  // FILE:LINE
    }
}

TEST(Scenarios, SphereFilterKeysReachTheChecker)
{
    const auto d = tools::loadScenario(writeScenario("filter_default", "{clock: simulated}", PERSON));
    EXPECT_TRUE(d.spaceOptions.checker.sphereFilter);
    EXPECT_FALSE(d.spaceOptions.checker.spheresOnly);
    const auto off = tools::loadScenario(writeScenario("filter_off", "{sphere_filter: false}", PERSON));
    EXPECT_FALSE(off.spaceOptions.checker.sphereFilter);
    const auto only = tools::loadScenario(writeScenario("spheres_only", "{spheres_only: true}", PERSON));
    EXPECT_TRUE(only.spaceOptions.checker.sphereFilter);
    EXPECT_TRUE(only.spaceOptions.checker.spheresOnly);
    for (const auto &[manager, expected] : std::vector<std::pair<std::string, std::string>>{
             {"{sphere_filter: false, spheres_only: true}", "'spheres_only: true' needs the sphere filter"},
             {"{sphere_filter: 2}", "'sphere_filter' must be true or false"}})
    {
        const std::string file = writeScenario("bad_filter", manager, PERSON);
        const std::string error = loadError(file);
        EXPECT_NE(error.find(expected), std::string::npos) << manager << ": " << error;
        EXPECT_NE(error.find(file + ":"), std::string::npos) << manager << ": " << error;
    }
}

TEST(Scenarios, BadPerceptionAndPersonValuesNameTheKey)
{
    struct Case
    {
        std::string name, manager, obstacle, expected;
    };
    const std::vector<Case> cases = {
        {"bad_source", "{velocities: sometimes}", PERSON, "'velocities' must be given, estimated or none"},
        {"bad_noise", "{position_noise: -0.1}", PERSON, "'position_noise' must be in [0, 1] m"},
        {"bad_noise_type", "{position_noise: [1]}", PERSON, "'position_noise' must be a number"},
        {"bad_padding", "{perception_padding: -1}", PERSON, "'perception_padding' must be in [0, 1] m"},
        {"bad_human", "{}",
         "{motion: linear, shape: sphere, radius: 0.1, from: [1, 1, 1], to: [1, 1.5, 1], speed: 1, human: maybe}",
         "'human' must be true or false"},
        {"bad_pauses", "{}",
         "{motion: waypoints, shape: sphere, radius: 0.1, speed: 1, points: [[1, 1, 1], [1, 1.5, 1]], pauses: [1]}",
         "'pauses' must have 2 values"},
        {"negative_pause", "{}",
         "{motion: waypoints, shape: sphere, radius: 0.1, speed: 1, points: [[1, 1, 1], [1, 1.5, 1]], "
         "pauses: [1, -1]}",
         "pause"},
        {"pauses_on_linear", "{}",
         "{motion: linear, shape: sphere, radius: 0.1, from: [1, 1, 1], to: [1, 1.5, 1], speed: 1, pauses: [1]}",
         "unknown key 'pauses'"},
    };
    for (const auto &c : cases)
    {
        const std::string file = writeScenario(c.name, c.manager, c.obstacle);
        const std::string error = loadError(file);
        EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": " << error;
        EXPECT_NE(error.find(file + ":"), std::string::npos) << c.name << ": " << error;  // FILE:LINE
    }
}

TEST(Scenarios, HugeOrNonFiniteGeometryIsRefused)
{
    // An ASCII STL with a vertex at 1e30 m.
    const std::string hugeMesh = testing::TempDir() + "/huge_mesh.stl";
    std::ofstream(hugeMesh) << "solid huge\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e30 0 0\n"
                               "vertex 0 1 0\nendloop\nendfacet\nendsolid huge\n";
    const std::string tetra = test::resourcesDir() + "/robot/meshes/tetra_ascii.stl";
    const std::string statics = "static_obstacles:\n  - ";
    const std::string dynamics = "dynamic_obstacles:\n  - ";
    expectLoadErrors({
        {"position_1e200",
         statics + "{shape: sphere, radius: 0.1, position: [1e200, 0, 0]}\n",
         6,
         {"'position'", "in [-10000, 10000] m", "1e200"}},
        {"position_nan",
         statics + "{shape: sphere, radius: 0.1, position: [1, .nan, 1]}\n",
         6,
         {"'position'", "in [-10000, 10000] m"}},
        {"radius_1e160",
         statics + "{shape: sphere, radius: 1e160, position: [1, 1, 1]}\n",
         6,
         {"'radius'", "in (0, 1000] m", "1e160"}},
        {"box_size",
         statics + "{shape: box, size: [0.1, 1e5, 0.1], position: [1, 1, 1]}\n",
         6,
         {"box 'size'", "in (0, 1000] m"}},
        {"cylinder_length",
         statics + "{shape: cylinder, radius: 0.1, length: 1e9, position: [1, 1, 1]}\n",
         6,
         {"'length'", "in (0, 1000] m"}},
        {"capsule_length",
         statics + "{shape: capsule, radius: 0.1, length: -1, position: [1, 1, 1]}\n",
         6,
         {"'length'", "in [0, 1000] m"}},
        {"orientation_1e200",
         statics + "{shape: sphere, radius: 0.1, position: [1, 1, 1], orientation: [1e200, 0, 0, 1]}\n",
         6,
         {"'orientation'", "in [-1000, 1000]"}},
        {"mesh_scale",
         statics + "{shape: mesh, file: " + tetra + ", scale: [1e200, 1, 1], position: [1, 1, 1]}\n",
         6,
         {"mesh 'scale'", "in [-1000, 1000]"}},
        {"mesh_vertex",
         statics + "{shape: mesh, file: " + hugeMesh + ", position: [1, 1, 1]}\n",
         6,
         {"static obstacle 1", "huge_mesh.stl", "10000 m"}},
        {"linear_from",
         dynamics + "{motion: linear, shape: sphere, radius: 0.1, from: [0, 0, 1e300], to: [1, 1, 1], speed: 1}\n",
         6,
         {"'from'", "in [-10000, 10000] m"}},
        {"waypoint",
         dynamics + "{motion: waypoints, shape: sphere, radius: 0.1, points: [[1, 1, 1], [1e9, 1, 1]], speed: 1}\n",
         6,
         {"'points'", "in [-10000, 10000] m"}},
        {"region",
         dynamics + "{motion: random_walk, shape: sphere, radius: 0.1, speed: 1,\n"
                    "     region: {lower: [0, 0, 0],\n              upper: [1, 1, 1e50]}}\n",
         8,
         {"region 'upper'", "in [-10000, 10000] m"}},
        {"speed",
         dynamics + "{motion: linear, shape: sphere, radius: 0.1, from: [1, 1, 1], to: [1, 2, 1], speed: 1e300}\n",
         6,
         {"'speed'", "in (0, 100] m/s"}},
        {"robot_bounds",
         "",
         2,
         {"'upper'", "in [-10000, 10000] m"},
         "robot: {point: {dimension: 3, radius: 0.05, lower: [0, 0, 0], upper: [2, 2, 1e300]}}"},
        {"robot_radius",
         "",
         2,
         {"'radius'", "in (0, 1000] m"},
         "robot: {point: {dimension: 3, radius: 1e160, lower: [0, 0, 0], upper: [2, 2, 2]}}"},
        {"robot_velocity",
         "",
         2,
         {"'max_velocity'", "in (0, 100]"},
         "robot: {point: {dimension: 3, radius: 0.05, lower: [0, 0, 0], upper: [2, 2, 2], max_velocity: 1e300}}"},
        {"arm_acceleration",
         "",
         2,
         {"'max_acceleration'", "in (0, 1000]"},
         "robot: {builtin: arm, max_acceleration: [3, 3, 3, 3, 3, 1e300]}"},
    });
}

TEST(Scenarios, IntegerKeysAreIntegersInRange)
{
    const std::string walk =
        "dynamic_obstacles:\n  - {motion: random_walk, shape: sphere, radius: 0.05, speed: 0.5, "
        "region: {lower: [0.5, 0.5, 0.5], upper: [1.5, 1.5, 1.5]}, count: ";
    std::string times = "[1";
    for (int i = 2; i <= 1001; ++i)
        times += ", " + std::to_string(i);
    times += "]";
    expectLoadErrors({
        {"episodes_1e18", "episodes: 1e18\n", 5, {"'episodes'", "an integer in [1, 100000]", "1e18"}},
        {"episodes_0", "episodes: 0\n", 5, {"'episodes'", "an integer in [1, 100000]"}},
        {"episodes_fraction", "episodes: 2.5\n", 5, {"'episodes'", "an integer in [1, 100000]"}},
        {"seed_1e30", "seed: 1e30\n", 5, {"'seed'", "an integer in [1, 4294967295]", "1e30"}},
        {"seed_negative", "seed: -1\n", 5, {"'seed'", "an integer in [1, 4294967295]"}},
        {"seed_0", "seed: 0\n", 5, {"'seed'", "an integer in [1, 4294967295]"}},  // OMPL would take it as 1
        {"seed_2_32", "seed: 4294967296\n", 5, {"'seed'", "an integer in [1, 4294967295]"}},
        {"seed_overflow", "seed: 18446744073709551617\n", 5, {"'seed'", "an integer in [1, 4294967295]"}},
        {"seed_plus_episodes", "seed: 4294967295\nepisodes: 2\n", 5, {"'seed'", "'episodes'", "4294967295"}},
        {"dimension",
         "",
         2,
         {"'dimension'", "an integer in [1, 3]", "4294967297"},
         "robot: {point: {dimension: 4294967297, radius: 0.05, lower: [0, 0, 0], upper: [2, 2, 2]}}"},
        {"count", walk + "100000}\n", 6, {"'count'", "an integer in [1, 1000]", "100000"}},
        {"count_0", walk + "0}\n", 6, {"'count'", "an integer in [1, 1000]"}},
        {"work_budget",
         "manager: {budget: work, work_budget: 1e18}\n",
         5,
         {"'work_budget'", "an integer in [1, 10000000]"}},
        {"spawn_times",
         "dynamic_obstacles:\n  - {motion: spawn_on_path, shape: sphere, radius: 0.05, times: " + times + "}\n",
         6,
         {"'times'", "at most 1000"}},
    });
    // The ends of the ranges load.
    const auto s =
        tools::loadScenario(writeLines("integer_ends", "seed: 4294967295\nepisodes: 1\n" + walk + "1000}\n"));
    EXPECT_EQ(s.seed, 4294967295u);
    EXPECT_EQ(s.episodes, 1u);
    EXPECT_EQ(s.dynamicObstacles.at(0).count, 1000u);
    EXPECT_EQ(tools::loadScenario(writeLines("seed_1", "seed: 1\nepisodes: 100000\n")).episodes, 100000u);
}

TEST(Scenarios, RatesIntervalsAndDelaysAreBoundedAndNegativesAreNoDefaults)
{
    const std::string walk =
        "dynamic_obstacles:\n  - {motion: random_walk, shape: sphere, radius: 0.05, speed: 0.5, "
        "region: {lower: [0.5, 0.5, 0.5], upper: [1.5, 1.5, 1.5]}, ";
    const std::string line =
        "dynamic_obstacles:\n  - {motion: linear, shape: sphere, radius: 0.1, from: [1, 1, 1], "
        "to: [1, 2, 1], speed: 1, ";
    const std::string spawn = "dynamic_obstacles:\n  - {motion: spawn_on_path, shape: sphere, radius: 0.05, ";
    expectLoadErrors({
        {"execution_rate", "manager: {execution_rate: 1e12}\n", 5, {"'execution_rate'", "in [1, 10000] Hz", "1e12"}},
        // In a block map the key's own line is named, not the manager's.
        {"execution_rate_line", "manager:\n  clock: simulated\n  execution_rate: 1e12\n", 7, {"'execution_rate'"}},
        {"check_rate", "manager: {check_rate: 0}\n", 5, {"'check_rate'", "in [1, 10000] Hz"}},
        {"replan_period", "manager: {replan_period: 1e-9}\n", 5, {"'replan_period'", "in [0.001, 10] s"}},
        {"replan_budget", "manager: {replan_budget: -0.5}\n", 5, {"'replan_budget'", "in (0, 10] s"}},
        {"lookahead", "manager: {lookahead: -1}\n", 5, {"'lookahead'", "in (0, 100]"}},
        {"time_limit", "manager: {time_limit: 1e300}\n", 5, {"'time_limit'", "in (0, 3600] s"}},
        {"initial_planning_time",
         "manager: {initial_planning_time: 1e300}\n",
         5,
         {"'initial_planning_time'", "in (0, 3600] s"}},
        {"max_step_tiny", "manager: {max_step: 1e-9}\n", 5, {"'max_step'", "0 (no limit) or in [0.0001, 100]"}},
        {"max_step_negative", "manager: {max_step: -1}\n", 5, {"'max_step'", "0 (no limit) or in [0.0001, 100]"}},
        {"resolution_negative", "manager: {resolution: -0.1}\n", 5, {"'resolution'", "or in [1e-05, 1]"}},
        {"resolution_tiny", "manager: {resolution: 1e-12}\n", 5, {"'resolution'", "or in [1e-05, 1]"}},
        {"perception_delay_huge", "manager: {perception_delay: 1e300}\n", 5, {"'perception_delay'", "in [0, 10] s"}},
        {"perception_delay_negative", "manager: {perception_delay: -1}\n", 5, {"'perception_delay'", "in [0, 10] s"}},
        {"check_horizon", "manager: {check_horizon: 1e9}\n", 5, {"'check_horizon'", "or in (0, 60] s"}},
        {"prediction_slab", "manager: {prediction_slab: 1e-9}\n", 5, {"'prediction_slab'", "in [0.001, 10] s"}},
        {"goal_tolerance", "manager: {goal_tolerance: 1e300}\n", 5, {"'goal_tolerance'", "in (0, 10]"}},
        {"speed_scaling_rate", "manager: {speed_scaling_rate: 1e300}\n", 5, {"'speed_scaling_rate'", "in (0, 1000]"}},
        {"speed_scaling_reserve", "manager: {speed_scaling_reserve: 1}\n", 5, {"'speed_scaling_reserve'", "in [0, 1)"}},
        {"human_speed", "manager:\n  separation:\n    human_speed: 1e300\n", 7, {"'human_speed'", "in (0, 10] m/s"}},
        {"reaction_time", "manager: {separation: {reaction_time: 1e300}}\n", 5, {"'reaction_time'", "or in [0, 10] s"}},
        {"direction_change_interval",
         walk + "direction_change_interval: 1e-10}\n",
         6,
         {"'direction_change_interval'", "in [0.001, 3600] s"}},
        {"start_time", line + "start_time: 1e300}\n", 6, {"'start_time'", "in [0, 3600] s"}},
        {"appear_time", walk + "appear_time: -1}\n", 6, {"'appear_time'", "in [0, 3600] s"}},
        {"pauses",
         "dynamic_obstacles:\n  - {motion: waypoints, shape: sphere, radius: 0.1, speed: 1, "
         "points: [[1, 1, 1], [1, 1.5, 1]], pauses: [1, 1e300]}\n",
         6,
         {"'pauses'", "in [0, 3600] s"}},
        {"spawn_time", spawn + "times: [1, 1e300]}\n", 6, {"'times'", "in (0, 3600] s"}},
        {"path_fraction", spawn + "times: [1], path_fraction: [0.1, 2]}\n", 6, {"'path_fraction'", "in [0, 1]"}},
        {"min_distance", spawn + "times: [1], min_distance: -1}\n", 6, {"'min_distance'", "in [0, 1000] m"}},
    });
    // The documented special values still load: 0 for resolution and max_step, negative for check_horizon and
    // reaction_time.
    const auto s = tools::loadScenario(
        writeLines("special_values",
                   "manager: {resolution: 0, max_step: 0, check_horizon: -1, separation: {reaction_time: -1}, "
                   "execution_rate: 10000, replan_period: 0.1, perception_delay: 10}\n"));
    EXPECT_EQ(s.spaceOptions.resolution, 0.0);
    EXPECT_EQ(s.spaceOptions.maxStep, 0.0);
    EXPECT_LT(s.settings.checkHorizon, 0.0);
    EXPECT_LT(s.settings.separation.reactionTime, 0.0);
    EXPECT_EQ(s.settings.executionRate, 10000.0);
    EXPECT_EQ(s.perceptionDelay, 10.0);
}

TEST(Scenarios, DuplicateKeysAreRefused)
{
    expectLoadErrors({
        {"root", "seed: 1\nepisodes: 3\nseed: 2\n", 7, {"'seed'", "given twice", "lines 5 and 7"}},
        {"root_robot", "robot: {builtin: arm}\n", 5, {"'robot'", "lines 2 and 5"}},
        {"flow_map", "manager: {time_limit: 10, time_limit: 20}\n", 5, {"'time_limit'", "in manager"}},
        {"obstacle",
         "static_obstacles:\n  - shape: sphere\n    radius: 0.1\n    position: [1, 1, 1]\n"
         "    radius: 0.2\n",
         9,
         {"'radius'", "static obstacle 1", "lines 7 and 9"}},
        {"dynamic",
         "dynamic_obstacles:\n  - {motion: linear, shape: sphere, radius: 0.1, from: [1, 1, 1], "
         "to: [1, 2, 1], speed: 1, speed: 2}\n",
         6,
         {"'speed'", "dynamic obstacle 1"}},
        {"region",
         "dynamic_obstacles:\n  - {motion: random_walk, shape: sphere, radius: 0.05, speed: 0.5,\n"
         "     region: {lower: [0.5, 0.5, 0.5], upper: [1.5, 1.5, 1.5], lower: [0, 0, 0]}}\n",
         7,
         {"'lower'"}},
        {"separation", "manager: {separation: {human_speed: 1, human_speed: 2}}\n", 5, {"'human_speed'"}},
        {"replanner",
         "replanners:\n  - {name: FromScratch, planner: RRTConnect, planner: RRTstar}\n",
         6,
         {"'planner'", "a replanner"}},
        {"replanner_name", "replanners:\n  - {name: FromScratch, name: MARS}\n", 6, {"'name'", "a replanner"}},
        {"command_line_form",
         "replanners: ['FromScratch:planner=RRTstar,planner=RRTConnect']\n",
         5,
         {"'planner'", "twice"}},
        {"point_robot",
         "",
         2,
         {"'radius'", "robot.point"},
         "robot: {point: {dimension: 3, radius: 0.05, lower: [0, 0, 0], upper: [2, 2, 2], radius: 1}}"},
    });
    // The command-line form refuses them too.
    EXPECT_THROW(tools::parseReplannerEntry("FromScratch:planner=RRTstar,planner=RRTConnect"), Exception);
}

TEST(Scenarios, StructureMistakesAndObstacleIdsAreNamedAtTheirLine)
{
    const std::string ball = "shape: sphere, radius: 0.05, position: ";
    const std::string walker =
        "motion: random_walk, shape: sphere, radius: 0.05, speed: 0.5, "
        "region: {lower: [0.5, 0.5, 0.5], upper: [1.5, 1.5, 1.5]}";
    expectLoadErrors({
        {"scalar_obstacle", "dynamic_obstacles: [spawn]\n", 5, {"dynamic obstacle 1 must be a map"}},
        {"list_obstacle", "static_obstacles:\n  - [1, 2]\n", 6, {"static obstacle 1 must be a map"}},
        {"complex_key", "? [a, b]\n: 1\n", 5, {"a key of the scenario must be a name", "a list"}},
        {"complex_key_in_manager", "manager: {{a: 1}: 2}\n", 5, {"a key of manager must be a name", "a map"}},
        {"complex_key_in_replanner",
         "replanners:\n  - {name: FromScratch, [a]: 1}\n",
         6,
         {"a key of a replanner must be a name"}},
        {"duplicate_static_ids",
         "static_obstacles:\n  - {id: box, " + ball + "[1, 0.5, 1]}\n  - {id: box, " + ball + "[0.5, 1, 1]}\n",
         7,
         {"static obstacle 2", "'box'", "static obstacle 1 (line 6)"}},
        {"generated_static_id",
         "static_obstacles:\n  - {id: static_2, " + ball + "[1, 0.5, 1]}\n  - {" + ball + "[0.5, 1, 1]}\n",
         7,
         {"static obstacle 2", "'static_2'", "static obstacle 1 (line 6)"}},
        {"dynamic_id_of_a_static_one",
         "static_obstacles:\n  - {id: wall, " + ball +
             "[1, 0.5, 1]}\ndynamic_obstacles:\n  - {id: wall, motion: linear, shape: sphere, "
             "radius: 0.1, from: [1, 1, 1], to: [1, 2, 1], speed: 1}\n",
         8,
         {"dynamic obstacle 1", "'wall'", "static obstacle 1 (line 6)"}},
        {"dynamic_group_names",
         "dynamic_obstacles:\n  - {id: w, " + walker + ", count: 2}\n  - {id: w, " + walker + "}\n",
         7,
         {"dynamic obstacle 2", "'w_0'", "dynamic obstacle 1 (line 6)"}},
        {"generated_dynamic_name",
         "static_obstacles:\n  - {id: random_walk0_0, " + ball + "[1, 0.5, 1]}\ndynamic_obstacles:\n  - {" + walker +
             "}\n",
         8,
         {"dynamic obstacle 1", "'random_walk0_0'", "static obstacle 1 (line 6)"}},
        {"empty_static_id", "static_obstacles:\n  - {id: '', " + ball + "[1, 0.5, 1]}\n", 6, {"'id'", "empty"}},
        {"empty_dynamic_id", "dynamic_obstacles:\n  - {id: '', " + walker + "}\n", 6, {"'id'", "empty"}},
        {"robot_directory", "", 2, {"directory"}, "robot: {urdf: " + testing::TempDir() + "}"},
    });
    // A file that is a directory.
    const std::string dir = testing::TempDir() + "/a_directory.yaml";
    ::mkdir(dir.c_str(), 0755);
    const std::string error = loadError(dir);
    EXPECT_NE(error.find(dir), std::string::npos) << error;
    EXPECT_NE(error.find("directory"), std::string::npos) << error;
    EXPECT_EQ(error.find("basic_filebuf"), std::string::npos) << error;
    // What the obstacle's own checks say names the file once.
    const std::string unsorted =
        writeLines("unsorted_times",
                   "dynamic_obstacles:\n  - {motion: spawn_on_path, shape: sphere, radius: 0.05, "
                   "times: [2, 1]}\n");
    const std::string message = loadError(unsorted);
    EXPECT_EQ(message.rfind(unsorted + ":6: dynamic obstacle 1", 0), 0u) << message;
    EXPECT_EQ(message.find(unsorted, 1), std::string::npos) << message;
}

TEST(Scenarios, KeysWithoutEffectAndOtherSilentMistakesAreRefused)
{
    const std::string spawn =
        "dynamic_obstacles:\n  - {motion: spawn_on_path, shape: sphere, radius: 0.05, times: [1], ";
    const std::string urdf = "robot: {urdf: " + test::resourcesDir() + "/robot/primitives.urdf, ";
    expectLoadErrors({
        // yaml-cpp reads the first document of a file only.
        {"second_document", "episodes: 2\n---\nepisodes: 3\n", 7, {"a second YAML document", "one"}},
        {"key_of_another_shape",
         "static_obstacles:\n  - {shape: sphere, radius: 0.1, size: [1, 1, 1], position: [1, 1, 1]}\n",
         6,
         {"'size'", "sphere", "'radius'"}},
        {"length_of_a_box",
         "static_obstacles:\n  - {shape: box, size: [0.1, 0.1, 0.1], length: 2, position: [1, 1, 1]}\n",
         6,
         {"'length'", "box", "'size'"}},
        {"region_of_a_still_spawn",
         spawn + "region: {lower: [0, 0, 0], upper: [2, 2, 2]}}\n",
         6,
         {"'region'", "'speed'"}},
        {"interval_of_a_still_spawn",
         spawn + "direction_change_interval: 0.5}\n",
         6,
         {"'direction_change_interval'", "'speed'"}},
        {"reversed_region",
         spawn + "speed: 0.5, region: {lower: [0, 0, 2], upper: [2, 2, 0]}}\n",
         6,
         {"'region'", "'lower'", "'upper'"}},
        {"spawn_interval_range",
         spawn + "speed: 0.5, direction_change_interval: 1e-10}\n",
         6,
         {"'direction_change_interval'", "0 (keep the first direction) or in [0.001, 3600] s"}},
        {"package_paths", "", 2, {"'package_paths'", "list"}, urdf + "package_paths: some/dir}"},
        {"no_joints", "", 2, {"'joints'", "at least one"}, urdf + "joints: []}"},
    });
    // The name of a scenario names the folder and the log of its results: no path, not empty.
    for (const std::string name : {"../elsewhere", "a/b", "''", ".", ".."})
    {
        const std::string file = testing::TempDir() + "/bad_name.yaml";
        std::ofstream(file) << "name: " << name << "\n"
                            << POINT_ROBOT << "\nstart: [0.1, 0.1, 0.1]\ngoal: [1.9, 1.9, 1.9]\n"
                            << "replanners: [FromScratch]\n";
        SCOPED_TRACE(name);
        expectLoadError(file, 1, {"'name'"});
    }

    // A moving spawn's direction change interval is read (it was accepted and ignored), 0 keeps the first direction.
    const auto s = tools::loadScenario(writeLines(
        "spawn_interval", spawn +
                              "speed: 0.5, direction_change_interval: 0.3}\n  - {motion: spawn_on_path, "
                              "shape: sphere, radius: 0.05, times: [2], speed: 0.5, direction_change_interval: 0}\n"));
    ASSERT_EQ(s.dynamicObstacles.size(), 2u);
    EXPECT_DOUBLE_EQ(s.dynamicObstacles[0].directionChangeInterval, 0.3);
    EXPECT_EQ(s.dynamicObstacles[1].directionChangeInterval, 0.0);
    // A replanner's parameters in the map form are taken as written: a comma in a value does not add parameters.
    const auto r = tools::loadScenario(writeLines(
        "replanner_values", "replanners:\n  - {name: FromScratch, planner: RRTConnect, range: '5,goal_bias=1'}\n"));
    ASSERT_EQ(r.replanners.size(), 1u);
    EXPECT_EQ(r.replanners[0].parameters,
              (std::map<std::string, std::string>{{"planner", "RRTConnect"}, {"range", "5,goal_bias=1"}}));
}

// A file that starts with a flow separator: yaml-cpp 0.7 hands out empty documents for ever from it, and reading all
// documents filled the memory (found by fuzz_scenario). The loader asks for two at most.
TEST(Scenarios, EndlessEmptyDocumentsAreRefused)
{
    const std::string file = testing::TempDir() + "/endless_documents.yaml";
    std::ofstream(file) << "# a comment\n, a\n";
    const std::string error = loadError(file);
    EXPECT_NE(error.find(file + ":"), std::string::npos) << error;
    EXPECT_NE(error.find("a second YAML document"), std::string::npos) << error;
}

TEST(Scenarios, TheScenarioFileIsARegularFileOfBoundedSize)
{
    // A pipe nobody writes to would block the reader for ever, a device could be read for ever.
    const std::string fifo = testing::TempDir() + "/a_fifo.yaml";
    ::unlink(fifo.c_str());
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    std::string error = loadError(fifo);
    EXPECT_NE(error.find("'" + fifo + "'"), std::string::npos) << error;
    EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
    ::unlink(fifo.c_str());
    error = loadError("/dev/zero");
    EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
    // Larger than any scenario (a sparse file: nothing is written).
    const std::string huge = testing::TempDir() + "/huge_scenario.yaml";
    std::ofstream(huge).close();
    std::filesystem::resize_file(huge, (16u << 20) + 1);
    error = loadError(huge);
    EXPECT_NE(error.find("larger than 16 MiB"), std::string::npos) << error;
    std::filesystem::remove(huge);
}
