// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Whole episodes on the simulated clock: FromScratch on a 3D point robot with obstacles spawned on its path reaches
// the goal without collision, its metrics are sane, the observer hooks and the recorder see it all; no first path;
// replanner parameters; the percentile helpers; the replay's collision onsets; the replay's robot, shapes, tool
// positions and separation (format version 2, docs/replay.md); DRRT* repairing its tree in the Panda's shelf cage;
// an arm stopped for a person that goes on without stop-and-go.
#include <ompl_replan/Exception.h>
#include <ompl_replan/planners/FromScratch.h>
#include <ompl_replan/planners/PlannerParameters.h>
#include <ompl_replan/tools/EpisodeRecorder.h>
#include <ompl_replan/tools/EpisodeRunner.h>
#include <ompl_replan/tools/Scenario.h>

#include "../TestUtils.h"

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>

using namespace ompl_replan;
using tools::DynamicObstacleSpec;
using tools::EpisodeConfig;

namespace
{
EpisodeConfig pointRobotEpisode()
{
    EpisodeConfig c;
    c.robot = robot::RobotModel::makePointRobot(3, 0.05, {0.0}, {4.0}, 1.0, 2.0);
    c.start = Eigen::Vector3d(0.5, 2.0, 2.0);
    c.goal = Eigen::Vector3d(3.5, 2.0, 2.0);
    c.settings.clock = manager::ClockMode::SIMULATED;
    c.settings.budget = manager::BudgetMode::WORK;
    c.settings.workBudget = 5000;
    c.settings.timeLimit = 20.0;
    c.replanner = "FromScratch";
    c.seed = 3;
    c.episode = 7;
    // Three spheres on the path, far enough ahead of the robot that it can brake before them.
    auto spawn = DynamicObstacleSpec::spawnOnPath(robot::Shape::sphere(0.25), {0.3, 1.0, 1.8}, 0.0, "spawned");
    spawn.minDistance = 0.8;
    c.dynamicObstacles.push_back(spawn);
    // With OMPL's default resolution (1 % of the box's diagonal, 7 cm) and no margin, a few episodes in a hundred
    // graze a sphere by a fraction of a millimetre (the discrete motion checks miss it, and the robot may stop a
    // little past the first sample found blocked), which the true-scene accounting counts. A finer resolution and
    // a 1 cm margin in the perceived scene make it 0 in 100.
    c.spaceOptions.resolution = 0.002;
    c.perceptionPadding = 0.01;
    return c;
}

/** Counts the hooks and checks their order. */
class CountingObserver : public tools::EpisodeObserver
{
public:
    void onStart(const tools::EpisodeContext &context) override
    {
        ++starts;
        ctx = &context;
        replanner = context.config.replanner;
        EXPECT_EQ(context.manager.getState(), manager::ManagerState::IDLE);
    }
    void onWorldUpdate(double t) override
    {
        EXPECT_EQ(starts, 1);
        EXPECT_GE(t, last);
        last = t;
        ++updates;
    }
    void onEvent(const manager::Event &e) override
    {
        goal += e.type == manager::EventType::GOAL_REACHED ? 1 : 0;
    }
    void onSpawn(const tools::SpawnEvent &) override
    {
        ++spawns;
    }
    void onFinish(const tools::EpisodeMetrics &m) override
    {
        ++finishes;
        success = m.success;
        // The context is valid until onFinish() returns.
        for (const auto &r : ctx->monitor.getCollisionRecords())
            collisions += "collision at " + std::to_string(r.time) + " s with " + r.obstacle + "; ";
    }
    const tools::EpisodeContext *ctx{nullptr};
    std::string collisions;
    int starts{0}, finishes{0}, goal{0};
    std::size_t updates{0}, spawns{0};
    double last{-1.0};
    bool success{false};
    std::string replanner;
};
}  // namespace

TEST(Episode, FromScratchAvoidsObstaclesSpawnedOnItsPath)
{
    const EpisodeConfig config = pointRobotEpisode();
    CountingObserver counter;
    tools::EpisodeRecorder recorder(50.0);
    const tools::EpisodeMetrics m = tools::runEpisode(config, {&counter, &recorder});

    EXPECT_TRUE(m.initialPathFound);
    EXPECT_TRUE(m.goalReached) << m.finalState;
    EXPECT_EQ(m.finalState, "goal reached");
    EXPECT_EQ(m.collisions, 0u) << counter.collisions;
    EXPECT_EQ(m.collisionsStopped, 0u) << counter.collisions;
    EXPECT_TRUE(m.success);
    EXPECT_EQ(m.replanner, "FromScratch");
    EXPECT_EQ(m.seed, 3u);
    EXPECT_EQ(m.episode, 7u);

    // The obstacles really were in the way: they were placed, the path was obstructed and replanned.
    EXPECT_GE(m.obstaclesSpawned, 2u);
    EXPECT_GE(m.obstructedReplanCalls, 1u);
    EXPECT_GE(m.replanCalls, m.obstructedReplanCalls);
    EXPECT_GE(m.pathSwitches, 1u);
    EXPECT_GE(m.resolvedObstructions, 1u);

    // Sane numbers.
    EXPECT_NEAR(m.startGoalDistance, 3.0, 1e-12);
    EXPECT_GE(m.initialPathLength, m.startGoalDistance - 1e-9);
    EXPECT_GE(m.jointLength, m.startGoalDistance - 2e-3);  // the goal tolerance is 1e-3
    EXPECT_NEAR(m.toolLength, m.jointLength, 1e-9);         // a point robot's tool tip is its configuration
    EXPECT_GT(m.executionTime, 3.0);                        // 3 m at 1 m/s at best
    EXPECT_LT(m.executionTime, config.settings.timeLimit);
    EXPECT_GT(m.minimumClearance, 0.0);
    EXPECT_LT(m.minimumClearance, 2.0);
    EXPECT_GT(m.replanTimeMean, 0.0);
    EXPECT_LE(m.replanTimeMean, m.replanTimeMax);
    EXPECT_LE(m.replanTimeP95, m.replanTimeMax);
    EXPECT_GE(m.replanTimeStd, 0.0);
    EXPECT_LE(m.obstructedReplanTimeP50, m.obstructedReplanTimeP95);
    EXPECT_LE(m.obstructedReplanTimeP95, m.obstructedReplanTimeMax);
    EXPECT_LE(m.obstructedReplanTimeMax, m.replanTimeMax);
    EXPECT_LE(m.obstructionToPathMean, m.obstructionToPathMax);
    EXPECT_GT(m.obstructionToPathMax, 0.0);

    // The hooks.
    EXPECT_EQ(counter.starts, 1);
    EXPECT_EQ(counter.finishes, 1);
    EXPECT_EQ(counter.goal, 1);
    EXPECT_EQ(counter.spawns, m.obstaclesSpawned);
    EXPECT_TRUE(counter.success);
    EXPECT_NEAR(static_cast<double>(counter.updates), m.executionTime * config.settings.checkRate, 2.0);
    // Every command was checked against the true scene (500 Hz).
    EXPECT_EQ(m.commandsDropped, 0u);
    EXPECT_NEAR(static_cast<double>(m.commandsChecked), m.executionTime * config.settings.executionRate, 2.0);

    // The replay: frames at 50 Hz, the path at the start and after every switch, events, spawns.
    const auto &frames = recorder.getFrames();
    EXPECT_NEAR(static_cast<double>(frames.size()), m.executionTime * 50.0, 2.0);
    ASSERT_GT(frames.size(), 2u);
    // The first frame is taken before the first command (the robot at its start at t = 0), the others every
    // 0.02 s on the latest command.
    EXPECT_GT(frames[1].time, frames[0].time);
    for (std::size_t i = 2; i < frames.size(); ++i)
        EXPECT_NEAR(frames[i].time - frames[i - 1].time, 0.02, 1e-9);
    EXPECT_EQ((frames.front().q - config.start).norm(), 0.0);
    EXPECT_EQ(frames.back().obstacles.size(), 2 * m.obstaclesSpawned);  // true and perceived
    EXPECT_EQ(recorder.getPaths().size(), m.pathSwitches + 1);
    EXPECT_EQ((recorder.getPaths().front().waypoints.front() - config.start).norm(), 0.0);
    EXPECT_EQ(recorder.getSpawns().size(), m.obstaclesSpawned);
    std::ostringstream out;
    recorder.write(out);
    const std::string text = out.str();
    EXPECT_NE(text.find("\nmetrics,success,1\n"), std::string::npos);
    EXPECT_NE(text.find("\nevent,"), std::string::npos);
    EXPECT_NE(text.find("\nobstacle,"), std::string::npos);
    EXPECT_NE(text.find("\nspawn,"), std::string::npos);
    EXPECT_NE(text.find("\npath,"), std::string::npos);
    // Format version 2: the format row first, the point robot's dimension and radius, the tool (its centre) per frame.
    EXPECT_EQ(text.rfind("format,ompl_replan_replay,2\n", 0), 0u);
    EXPECT_NE(text.find("\nrobot,point,3,0.05\n"), std::string::npos);
    EXPECT_NE(text.find("\njoints,"), std::string::npos);
    for (const auto &f : frames)
        EXPECT_EQ((f.tool - f.q).norm(), 0.0) << f.time;
    EXPECT_NE(text.find("\nshape,"), std::string::npos);
    EXPECT_EQ(text.find("\nseparation,"), std::string::npos);  // no person
}

TEST(Episode, TheReplayListsTheCollisionOnsets)
{
    // A sphere that rams the robot head-on along its path at 3 m/s: no braking avoids it.
    EpisodeConfig config = pointRobotEpisode();
    config.dynamicObstacles = {DynamicObstacleSpec::linear(robot::Shape::sphere(0.2), Eigen::Vector3d(3.9, 2.0, 2.0),
                                                           Eigen::Vector3d(0.1, 2.0, 2.0), 3.0, 0.5, false, "ram")};
    config.settings.timeLimit = 2.0;  // it has passed the robot by then
    CountingObserver counter;
    tools::EpisodeRecorder recorder(50.0);
    const tools::EpisodeMetrics m = tools::runEpisode(config, {&counter, &recorder});
    std::cerr << m.finalState << " " << m.executionTime << " " << m.replanCalls << std::endl;
    ASSERT_GE(m.collisions + m.collisionsStopped, 1u);
    const auto &records = recorder.getCollisions();
    ASSERT_EQ(records.size(), m.collisions + m.collisionsStopped);
    std::ostringstream out;
    recorder.write(out);
    // The replay carries the obstacle's velocity in both scenes (given by the law: -3 m/s along x once it moves)
    // and the commanded speed.
    std::size_t moving = 0;
    for (const auto &f : recorder.getFrames())
        for (const auto &o : f.obstacles)
            if (o.id == "ram" && f.time > 0.55 && f.time < 1.5)
            {
                EXPECT_NEAR((o.linearVelocity - Eigen::Vector3d(-3.0, 0, 0)).norm(), 0.0, 1e-9) << f.time;
                EXPECT_NEAR(o.stamp, f.time, 0.03);
                ++moving;
            }
    EXPECT_GT(moving, 20u);
    EXPECT_NE(out.str().find(",-3,0,0,0,0,0,"), std::string::npos);
    EXPECT_NE(out.str().find("\nspeed,"), std::string::npos);
    for (const auto &r : records)
    {
        EXPECT_EQ(r.obstacle, "ram");
        EXPECT_GT(r.time, 0.5);
        EXPECT_LE(r.time, m.executionTime + 1e-9);
        ASSERT_EQ(r.links.size(), 1u);
        std::ostringstream line;
        line.precision(9);
        line << "\ncollision," << r.time << ",ram," << r.speed << ',' << (r.stopped ? 1 : 0) << ',' << r.links[0]
             << '\n';
        EXPECT_NE(out.str().find(line.str()), std::string::npos) << line.str();
    }
}

TEST(Episode, SuccessRateOverSeedsWithAPerceptionDelay)
{
    // Twenty worlds (other spawn draws; OMPL's generator goes on from one episode to the next), a 50 ms perception
    // delay: the spheres are seen late. None is hit, and (almost) all reach the goal.
    std::size_t successes = 0, collisions = 0, spawned = 0;
    for (std::uint64_t seed = 100; seed < 120; ++seed)
    {
        EpisodeConfig config = pointRobotEpisode();
        config.seed = seed;
        config.perceptionDelay = 0.05;
        const tools::EpisodeMetrics m = tools::runEpisode(config);
        successes += m.success ? 1 : 0;
        collisions += m.collisions + m.collisionsStopped;
        spawned += m.obstaclesSpawned;
    }
    EXPECT_EQ(collisions, 0u);
    EXPECT_GE(successes, 18u);
    EXPECT_GE(spawned, 50u);
}

TEST(Episode, NoFirstPath)
{
    // The goal sits in a closed cage: no first path, reported in the metrics rather than thrown.
    EpisodeConfig config = pointRobotEpisode();
    config.dynamicObstacles.clear();
    config.settings.workBudget = 300;
    const Eigen::Vector3d g(3.5, 2.0, 2.0);
    const double h = 0.25, w = 0.05;
    for (int axis = 0; axis < 3; ++axis)
        for (const double side : {-1.0, 1.0})
        {
            Eigen::Vector3d size = Eigen::Vector3d::Constant(2 * h + 2 * w);
            size[axis] = w;
            Eigen::Vector3d centre = g;
            centre[axis] += side * (h + 0.5 * w);
            config.staticObstacles.push_back({"cage" + std::to_string(2 * axis + (side > 0)),
                                              robot::Shape::box(size.x(), size.y(), size.z()),
                                              Eigen::Isometry3d(Eigen::Translation3d(centre))});
        }
    CountingObserver counter;
    const tools::EpisodeMetrics m = tools::runEpisode(config, {&counter});
    EXPECT_FALSE(m.initialPathFound);
    EXPECT_FALSE(m.success);
    EXPECT_FALSE(m.goalReached);
    EXPECT_EQ(m.finalState, "no initial path");
    EXPECT_EQ(counter.finishes, 1);
    EXPECT_EQ(counter.updates, 0u);
}

TEST(Episode, DRRTstarRepairsItsTreeInTheShelfCage)
{
    // A sphere spawned near the goal cuts off most of DRRT*'s goal-rooted tree. Each call retried the same detached
    // subtrees first and tried the same failing attachments again, which used up its budget: the robot stood until
    // the time limit in 28 of 50 benchmark episodes, and in this one (one episode: under the sanitizers it takes
    // half a minute). Without connect_first, whose first path would hide a repair that fails.
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto scenario = tools::loadScenario(std::string(OMPL_REPLAN_SOURCE_DIR) + "/scenarios/panda_shelf_cage.yaml",
                                              test::robotsDir());
    const tools::ReplannerEntry drrtStar{"DRRTstar", {{"connect_first", "0"}}, "DRRTstar"};
    const tools::EpisodeMetrics m = tools::runEpisode(scenario.episodeConfig(4, drrtStar));
    EXPECT_TRUE(m.success) << "seed " << m.seed << ": " << m.finalState;
    EXPECT_EQ(m.collisions, 0u) << "seed " << m.seed;
}

TEST(Episode, AnArmStoppedForAPersonGoesOnWithoutStopAndGo)
{
    // arm_person_walkthrough: a person walks through the arm's cell. Resumed at exactly the speed the separation
    // allowed, from a stand-in of the motion that the resumed trajectory did not match, the arm stopped again at
    // the next check, 35 to 75 times per episode (50 in this one); with the resume assessed as the checks will
    // assess it and some headroom under the limit, a few times. Every command keeps the protective separation all
    // the same. One episode: under the sanitizers it takes a minute and a half.
    const auto scenario = tools::loadScenario(
        std::string(OMPL_REPLAN_SOURCE_DIR) + "/scenarios/arm_person_walkthrough.yaml", test::robotsDir());
    const tools::ReplannerEntry fromScratch{"FromScratch", {}, "FromScratch"};
    const tools::EpisodeMetrics m = tools::runEpisode(scenario.episodeConfig(1, fromScratch));
    EXPECT_TRUE(m.success) << "seed " << m.seed << ": " << m.finalState;
    EXPECT_EQ(m.ssmViolationTime, 0.0) << "seed " << m.seed;
    EXPECT_GE(m.separationStops, 1u) << "seed " << m.seed << ": the person never stopped the arm";
    EXPECT_LE(m.separationStops, 12u) << "seed " << m.seed;
}

TEST(Episode, AResumeTheSeparationWouldSlowIsBuiltAgainAtTheScalingItAllows)
{
    // arm_person_walkthrough with DRRT, seed 12: the person stops at the end of the walk, 0.97 m from the arm held
    // for them. The resume's own trajectory turns more toward the person than the brake's stand-in for it, so the
    // monitoring allowed it less than the scaling it was built at; refused at every check, the arm stood until the
    // time limit. Now such a resume is built again at the scaling its own trajectory allows. The episode is the
    // benchmark tool's, OMPL seed included: no OMPL RNG exists yet in this process (each test runs in its own).
    const auto scenario = tools::loadScenario(
        std::string(OMPL_REPLAN_SOURCE_DIR) + "/scenarios/arm_person_walkthrough.yaml", test::robotsDir());
    const tools::ReplannerEntry drrt{"DRRT", {}, "DRRT"};
    const EpisodeConfig config = scenario.episodeConfig(11, drrt);
    ASSERT_EQ(config.seed, 12u);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(config.seed));
    const tools::EpisodeMetrics m = tools::runEpisode(config);
    EXPECT_TRUE(m.success) << "seed " << m.seed << ": " << m.finalState;
    EXPECT_EQ(m.ssmViolationTime, 0.0) << "seed " << m.seed;
}

TEST(Episode, BadInputThrows)
{
    EpisodeConfig config = pointRobotEpisode();
    config.replannerParameters = {{"no_such_parameter", "1"}};
    try
    {
        tools::runEpisode(config);
        FAIL() << "no exception";
    }
    catch (const Exception &e)
    {
        EXPECT_NE(std::string(e.what()).find("no_such_parameter"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("planner"), std::string::npos) << e.what();  // lists the known ones
    }
    config.replannerParameters = {{"range", "not a number"}};
    EXPECT_THROW(tools::runEpisode(config), Exception);
    config.replannerParameters = {{"planner", "NoSuchPlanner"}};
    EXPECT_THROW(tools::runEpisode(config), Exception);
    config.replannerParameters.clear();

    EpisodeConfig c = config;
    c.replanner = "NoSuchReplanner";
    EXPECT_THROW(tools::runEpisode(c), Exception);
    c = config;
    c.robot = nullptr;
    EXPECT_THROW(tools::runEpisode(c), Exception);
    c = config;
    c.perceptionDelay = -1.0;
    EXPECT_THROW(tools::runEpisode(c), Exception);
    c = config;
    c.start = Eigen::Vector2d(1, 1);
    EXPECT_THROW(tools::runEpisode(c), Exception);
    c = config;
    c.settings.replanPeriod = -1.0;
    EXPECT_THROW(tools::runEpisode(c), Exception);
    c = config;
    c.dynamicObstacles = {DynamicObstacleSpec::linear(robot::Shape::sphere(0.1), {1, 1, 1}, {2, 2, 2}, 0.0)};
    EXPECT_THROW(tools::runEpisode(c), Exception);
    c = config;
    c.staticObstacles = {{"on_start", robot::Shape::sphere(0.2), Eigen::Isometry3d(Eigen::Translation3d(0.5, 2, 2))}};
    EXPECT_THROW(tools::runEpisode(c), Exception);  // the manager refuses a start in collision
}

TEST(Episode, PlannerParametersAreApplied)
{
    const EpisodeConfig config = pointRobotEpisode();
    const auto si = collision::makeSpaceInformation(config.robot, nullptr).si;
    planners::FromScratch planner(si);
    ASSERT_TRUE(planner.getSimplify());
    planners::applyPlannerParameters(planner, {{"simplify", "0"}, {"planner", "RRT"}});
    EXPECT_FALSE(planner.getSimplify());
    EXPECT_EQ(planner.getInnerPlannerName(), "RRT");
}

TEST(Statistics, Percentiles)
{
    EXPECT_DOUBLE_EQ(tools::percentile({5, 1, 4, 2, 3}, 50), 3.0);
    EXPECT_DOUBLE_EQ(tools::percentile({5, 1, 4, 2, 3}, 0), 1.0);
    EXPECT_DOUBLE_EQ(tools::percentile({5, 1, 4, 2, 3}, 100), 5.0);
    EXPECT_DOUBLE_EQ(tools::percentile({5, 1, 4, 2, 3}, 25), 2.0);
    EXPECT_DOUBLE_EQ(tools::percentile({1, 2}, 50), 1.5);
    EXPECT_DOUBLE_EQ(tools::percentile({7}, 95), 7.0);
    std::vector<double> hundred;
    for (int i = 1; i <= 100; ++i)
        hundred.push_back(i);
    EXPECT_NEAR(tools::percentile(hundred, 95), 95.05, 1e-12);
    EXPECT_TRUE(std::isnan(tools::percentile({}, 50)));
    EXPECT_THROW(tools::percentile({1, 2}, -1), Exception);
    EXPECT_THROW(tools::percentile({1, 2}, 101), Exception);
    EXPECT_THROW(tools::percentile({1, 2}, std::nan("")), Exception);

    EXPECT_DOUBLE_EQ(tools::mean({2, 4, 4, 4, 5, 5, 7, 9}), 5.0);
    EXPECT_DOUBLE_EQ(tools::standardDeviation({2, 4, 4, 4, 5, 5, 7, 9}), 2.0);
    EXPECT_TRUE(std::isnan(tools::mean({})));

    const auto s = tools::summarize({3, 1, 2});
    EXPECT_EQ(s.count, 3u);
    EXPECT_DOUBLE_EQ(s.mean, 2.0);
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.p50, 2.0);
    EXPECT_DOUBLE_EQ(s.p95, 2.9);
    EXPECT_DOUBLE_EQ(s.max, 3.0);
    const auto none = tools::summarize({});
    EXPECT_EQ(none.count, 0u);
    EXPECT_EQ(none.mean, 0.0);
    EXPECT_EQ(none.max, 0.0);
}

TEST(Episode, TheReplayDescribesTheRobotTheShapesAndTheSeparation)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    // A Panda moving past a person who stands 1 m away (a capsule marked human).
    EpisodeConfig config = pointRobotEpisode();
    config.robot = test::loadPanda();
    config.start = (Eigen::VectorXd(7) << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785).finished();
    config.goal = (Eigen::VectorXd(7) << 1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0).finished();
    auto person = DynamicObstacleSpec::linear(robot::Shape::capsule(0.2, 1.1), Eigen::Vector3d(1.0, -1.0, 0.8),
                                              Eigen::Vector3d(1.0, -0.9, 0.8), 0.05, 0.0, false, "person");
    person.human = true;
    config.dynamicObstacles = {person};
    config.settings.timeLimit = 10.0;
    tools::EpisodeRecorder recorder(50.0);
    const tools::EpisodeMetrics m = tools::runEpisode(config, {&recorder});
    ASSERT_TRUE(m.initialPathFound);
    std::ostringstream out;
    recorder.write(out);
    const std::string text = out.str();
    auto count = [&text](const std::string &prefix)
    {
        std::size_t n = 0;
        for (std::size_t at = text.find("\n" + prefix); at != std::string::npos; at = text.find("\n" + prefix, at + 1))
            ++n;
        return n;
    };
    EXPECT_EQ(text.rfind("format,ompl_replan_replay,2\n", 0), 0u);
    const std::string urdf = std::filesystem::canonical(test::robotsDir() + "/panda/panda.urdf").string();
    EXPECT_NE(text.find("\nrobot,urdf," + urdf + "\n"), std::string::npos);
    EXPECT_NE(text.find("\nbase_link,panda_link0\ntip_link,panda_link8\n"), std::string::npos);
    EXPECT_NE(text.find("\njoints,panda_joint1,panda_joint2,panda_joint3,panda_joint4,panda_joint5,panda_joint6,"
                        "panda_joint7\n"),
              std::string::npos);
    // Links 0 to 7 have a mesh each, named by its absolute path.
    EXPECT_EQ(count("mesh,"), 8u);
    EXPECT_NE(text.find("\nmesh,panda_link3," +
                        std::filesystem::canonical(test::robotsDir() + "/panda/meshes/link3.stl").string() + "\n"),
              std::string::npos);
    // The person's shape once per scene (it does not change); the perceived one is padded.
    EXPECT_EQ(count("shape,0,true,person,capsule,0.2,1.1,"), 1u);
    EXPECT_EQ(count("shape,0,perceived,person,capsule,"), 1u);
    std::ostringstream padded;
    padded << "\nshape,0,perceived,person,capsule," << 0.2 + config.perceptionPadding << ",1.1,";
    EXPECT_NE(text.find(padded.str()), std::string::npos) << padded.str();
    // The tool at every frame, the separation at every frame (the person is always there); the frames' smallest
    // separation is the monitor's minimum, seen at 50 Hz instead of at every command.
    const auto &frames = recorder.getFrames();
    ASSERT_GT(frames.size(), 10u);
    EXPECT_EQ(count("tool,"), frames.size());
    EXPECT_EQ(count("separation,"), frames.size());
    double smallest = std::numeric_limits<double>::infinity();
    for (const auto &f : frames)
    {
        const Eigen::Vector3d tool = config.robot->computeLinkTransform(f.q, config.robot->getTipLink()).translation();
        EXPECT_NEAR((f.tool - tool).norm(), 0.0, 1e-12);
        ASSERT_FALSE(std::isnan(f.separation));
        smallest = std::min(smallest, f.separation);
    }
    // The monitor checks each command against the scene it was executed in, a frame the latest command against
    // the scene just moved to: the two differ by at most the motion of one check period.
    EXPECT_NEAR(smallest, m.minSeparation, 0.05);
    // Tool positions along every path: PATH_TOOL_STEPS per segment and the last waypoint.
    std::size_t toolPoints = 0;
    for (const auto &p : recorder.getPaths())
        toolPoints += (p.waypoints.size() - 1) * tools::EpisodeRecorder::PATH_TOOL_STEPS + 1;
    EXPECT_EQ(count("path_tool,"), toolPoints);
}
