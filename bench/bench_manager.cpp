// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Costs of the manager's steps (Panda, 7 joints) and the real-time execution loop's period jitter.
// Run: build/bench/bench_manager --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <ompl_replan/collision/Scene.h>
#include <ompl_replan/collision/SpaceInformation.h>
#include <ompl_replan/manager/ReplanManager.h>
#include <ompl_replan/planners/ReplannerRegistry.h>

#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

using namespace ompl_replan;
using Clock = std::chrono::steady_clock;

namespace
{
std::string robotsDir()
{
    const char *dir = std::getenv("OMPL_REPLAN_ROBOTS_DIR");
    return dir ? dir : OMPL_REPLAN_TEST_ROBOTS_DIR;
}

robot::RobotModelPtr panda()
{
    static robot::RobotModelPtr model = [] {
        robot::RobotModelOptions o;
        o.baseLink = "panda_link0";
        o.tipLink = "panda_link8";
        return robot::RobotModel::fromUrdfFile(robotsDir() + "/panda/panda.urdf", o);
    }();
    return model;
}

std::unique_ptr<manager::ReplanManager> makePandaManager(std::shared_ptr<collision::Scene> &scene)
{
    scene = std::make_shared<collision::Scene>();
    for (int i = 0; i < 10; ++i)  // ten spheres around the cell, off the straight path
        scene->addObstacle("sphere_" + std::to_string(i), robot::Shape::sphere(0.05),
                           Eigen::Isometry3d(Eigen::Translation3d(-0.6 + 0.02 * i, 0.6, 0.1 * i)));
    manager::ManagerSetup setup;
    setup.robot = panda();
    setup.scene = scene;
    setup.replanner = "FromScratch";
    setup.start.resize(7);
    setup.start << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
    setup.goal.resize(7);
    setup.goal << 1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0;
    setup.settings.clock = manager::ClockMode::MANUAL;
    auto m = std::make_unique<manager::ReplanManager>(setup);
    m->start();
    return m;
}

double percentile(std::vector<double> v, double p)
{
    if (v.empty())
        return 0.0;
    const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

void BM_ExecutionStep(benchmark::State &state)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    std::shared_ptr<collision::Scene> scene;
    auto m = makePandaManager(scene);
    std::vector<double> times;
    times.reserve(1 << 20);
    const double dt = 1.0 / 500.0;
    double t = 0.0;
    for (auto _ : state)
    {
        if (m->getState() != manager::ManagerState::RUNNING)
        {
            state.PauseTiming();
            m = makePandaManager(scene);
            t = 0.0;
            state.ResumeTiming();
        }
        const auto a = Clock::now();
        m->executionStep(t, dt);
        times.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
        t += dt;
    }
    state.counters["p50_us"] = percentile(times, 0.5);
    state.counters["p99_us"] = percentile(times, 0.99);
    state.counters["max_us"] = percentile(times, 1.0);
}
BENCHMARK(BM_ExecutionStep)->Iterations(20000);

void BM_CheckStep(benchmark::State &state)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    std::shared_ptr<collision::Scene> scene;
    auto m = makePandaManager(scene);
    m->executionStep(0.0, 0.002);
    for (auto _ : state)
        m->checkStep(0.0);
    state.counters["path_states"] = static_cast<double>(m->getCurrentPath().size());
}
BENCHMARK(BM_CheckStep)->Unit(benchmark::kMicrosecond);

// The check among moving obstacles: the same ten spheres, five of which move at 0.5 m/s and are updated before every
// check (a new snapshot each cycle, as with a perception system). Arg 0: the moving spheres come without velocity
// (the check sees each snapshot as frozen, the check of the first version); 1: with their velocity (the in-time
// check over the check horizon).
void BM_CheckStepMoving(benchmark::State &state)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const bool timed = state.range(0) != 0;
    std::shared_ptr<collision::Scene> scene;
    auto m = makePandaManager(scene);
    m->executionStep(0.0, 0.002);
    const Eigen::Vector3d velocity(0.0, -0.5, 0.0);
    double t = 0.0;
    for (auto _ : state)
    {
        t += 0.01;
        for (int i = 0; i < 10; i += 2)
        {
            const Eigen::Isometry3d pose(
                Eigen::Translation3d(-0.6 + 0.02 * i, 0.6 + velocity.y() * std::fmod(t, 0.4), 0.1 * i));
            if (timed)
                scene->moveObstacle("sphere_" + std::to_string(i), pose, 0.002, velocity, Eigen::Vector3d::Zero());
            else
                scene->moveObstacle("sphere_" + std::to_string(i), pose);
        }
        m->checkStep(0.0);
    }
    state.counters["path_states"] = static_cast<double>(m->getCurrentPath().size());
}
BENCHMARK(BM_CheckStepMoving)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The check with speed and separation monitoring: the ten spheres, and a person (a capsule of radius 0.25, 1.7 m
// tall) 1.2 m from the robot's base walking at 0.5 m/s, updated before every check. Arg 0: the same capsule not marked
// as a person (the in-time check alone); 1: a person (each check also assesses the separation of every link).
void BM_CheckStepPerson(benchmark::State &state)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    std::shared_ptr<collision::Scene> scene;
    auto m = makePandaManager(scene);
    collision::Obstacle walker{"walker", robot::Shape::capsule(0.25, 1.2),
                               Eigen::Isometry3d(Eigen::Translation3d(1.2, -0.4, 0.85))};
    walker.human = state.range(0) != 0;
    walker.linearVelocity = Eigen::Vector3d(0.0, 0.5, 0.0);
    scene->addObstacle(walker);
    m->executionStep(0.0, 0.002);
    double t = 0.0;
    for (auto _ : state)
    {
        t += 0.01;
        const Eigen::Isometry3d pose(Eigen::Translation3d(1.2, -0.4 + 0.5 * std::fmod(t, 0.4), 0.85));
        scene->moveObstacle("walker", pose, 0.002, walker.linearVelocity, Eigen::Vector3d::Zero());
        m->checkStep(0.0);
    }
}
BENCHMARK(BM_CheckStepPerson)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Real time: a point robot on a free 4 m path; the sink time-stamps every cycle.
void BM_RealTimeJitter(benchmark::State &state)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const double rate = static_cast<double>(state.range(0));
    std::vector<double> jitter;
    for (auto _ : state)
    {
        auto model = robot::RobotModel::makePointRobot(3, 0.05, {0.0}, {5.0}, 1.0, 2.0);
        auto scene = std::make_shared<collision::Scene>();
        manager::ManagerSetup setup;
        setup.robot = model;
        setup.scene = scene;
        setup.replanner = "FromScratch";
        setup.start = Eigen::Vector3d(0.5, 0.5, 0.5);
        setup.goal = Eigen::Vector3d(4.5, 0.5, 0.5);
        setup.settings.executionRate = rate;
        manager::ReplanManager m(setup);
        std::vector<Clock::time_point> stamps;
        stamps.reserve(static_cast<std::size_t>(rate * 20));
        m.setCommandSink([&](double, const Eigen::VectorXd &, const Eigen::VectorXd &, const Eigen::VectorXd &) {
            if (stamps.size() < stamps.capacity())
                stamps.push_back(Clock::now());
        });
        m.run();
        for (std::size_t i = 1; i < stamps.size(); ++i)
            jitter.push_back(
                std::abs(std::chrono::duration<double, std::micro>(stamps[i] - stamps[i - 1]).count() - 1e6 / rate));
    }
    state.counters["cycles"] = static_cast<double>(jitter.size());
    state.counters["jitter_p50_us"] = percentile(jitter, 0.5);
    state.counters["jitter_p99_us"] = percentile(jitter, 0.99);
    state.counters["jitter_max_us"] = percentile(jitter, 1.0);
}
BENCHMARK(BM_RealTimeJitter)->Arg(500)->Arg(1000)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
