// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Soak of the real-time manager (scripts/soak.sh, docs/benchmarks.md): the embedded arm shuttles between two
// configurations on the real-time clock, one manager after another, for MINUTES, while another thread moves a ball
// through its workspace at 100 Hz. The resident memory is sampled every second; the program prints the mean of the
// first and of the last tenth of the samples and fails when the last exceeds the first by more than 5 %.
//
//   bench_soak [--minutes M] [--replanner NAME]      (default 10 minutes, FromScratch)
#include <ompl_replan/collision/Scene.h>
#include <ompl_replan/manager/ReplanManager.h>
#include <ompl_replan/robot/RobotModel.h>

#include <ompl/util/Console.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

using namespace ompl_replan;

namespace
{
/** Resident memory of this process (MiB), from /proc/self/statm. */
double residentMiB()
{
    std::ifstream statm("/proc/self/statm");
    long size = 0, resident = 0;
    statm >> size >> resident;
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double mean(const std::vector<double> &v, std::size_t begin, std::size_t end)
{
    return std::accumulate(v.begin() + static_cast<long>(begin), v.begin() + static_cast<long>(end), 0.0) /
           static_cast<double>(end - begin);
}
}  // namespace

int main(int argc, char **argv)
{
    double minutes = 10.0;
    std::string replanner = "FromScratch";
    for (int i = 1; i + 1 < argc; i += 2)
    {
        const std::string flag = argv[i];
        if (flag == "--minutes")
            minutes = std::atof(argv[i + 1]);
        else if (flag == "--replanner")
            replanner = argv[i + 1];
        else
        {
            std::fprintf(stderr, "bench_soak: unknown flag '%s' (--minutes M, --replanner NAME)\n", flag.c_str());
            return 2;
        }
    }
    if (!(minutes > 0.0 && minutes <= 24 * 60.0) || argc % 2 == 0)
    {
        std::fprintf(stderr, "bench_soak: --minutes must be in (0, 1440], each flag needs a value\n");
        return 2;
    }
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

    const auto arm = robot::RobotModel::makeDefaultArm();
    auto scene = std::make_shared<collision::Scene>();
    const auto at = [](double x, double y, double z) { return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)); };
    scene->addObstacle("table", robot::Shape::box(1.2, 1.2, 0.05), at(0.4, 0.0, -0.03));
    scene->addObstacle("post", robot::Shape::cylinder(0.05, 0.5), at(0.3, -0.4, 0.25));
    scene->addObstacle("ball", robot::Shape::sphere(0.08), at(0.45, 0.0, 0.9));
    Eigen::VectorXd a(6), b(6);
    a << -1.2, -1.6, 1.4, -1.4, -1.57, 0.0;
    b << 1.2, -1.2, 1.0, -1.4, -1.57, 0.0;

    // The perception thread: the ball circles high above the table at 100 Hz, through part of the arm's reach.
    std::atomic<bool> done{false};
    std::thread perception(
        [&]
        {
            const auto start = std::chrono::steady_clock::now();
            for (long k = 0; !done; ++k)
            {
                const double t = 0.01 * static_cast<double>(k);
                scene->moveObstacle("ball", at(0.45 + 0.25 * std::cos(0.4 * t), 0.4 * std::sin(0.4 * t), 0.9));
                std::this_thread::sleep_until(start + std::chrono::milliseconds(10 * (k + 1)));
            }
        });

    std::vector<double> samples;
    std::mutex samplesLock;
    std::thread sampler(
        [&]
        {
            while (!done)
            {
                {
                    const std::lock_guard<std::mutex> lock(samplesLock);
                    samples.push_back(residentMiB());
                }
                std::this_thread::sleep_for(std::chrono::seconds(1));
            }
        });

    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(60.0 * minutes);
    unsigned long episodes = 0, reached = 0;
    while (std::chrono::steady_clock::now() < end)
    {
        manager::ManagerSetup setup;
        setup.robot = arm;
        setup.scene = scene;
        setup.replanner = replanner;
        setup.start = episodes % 2 == 0 ? a : b;
        setup.goal = episodes % 2 == 0 ? b : a;
        setup.settings.clock = manager::ClockMode::REAL_TIME;
        setup.settings.budget = manager::BudgetMode::MEASURED;
        try
        {
            manager::ReplanManager mgr(setup);
            reached += mgr.run() == manager::ManagerState::GOAL_REACHED ? 1 : 0;
        }
        catch (const std::exception &e)
        {
            std::fprintf(stderr, "episode %lu: %s\n", episodes, e.what());
        }
        ++episodes;
    }
    done = true;
    perception.join();
    sampler.join();

    const std::size_t n = samples.size(), tenth = std::max<std::size_t>(1, n / 10);
    const double first = mean(samples, 0, tenth), last = mean(samples, n - tenth, n);
    const double growth = 100.0 * (last - first) / first;
    std::printf("soak: %.1f min, %lu real-time episodes (%lu reached the goal), ball moved at 100 Hz\n", minutes,
                episodes, reached);
    std::printf("resident memory: first tenth %.1f MiB, last tenth %.1f MiB (%+.2f %%), %zu samples, peak %.1f MiB\n",
                first, last, growth, n, *std::max_element(samples.begin(), samples.end()));
    return growth <= 5.0 ? 0 : 1;
}
