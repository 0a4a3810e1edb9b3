// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "Schedules.h"

#include <ompl/util/Console.h>

#include <cmath>

namespace ompl_replan::manager::detail
{
void startRealTime(Steps &steps, const ManagerSettings &settings, RunControl &run, std::vector<std::thread> &threads)
{
    const Clock::time_point startWall = Clock::now();
    const double execPeriod = 1.0 / settings.executionRate;
    auto elapsed = [startWall] { return std::chrono::duration<double>(Clock::now() - startWall).count(); };
    auto at = [startWall](double t)
    { return startWall + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)); };
    threads.emplace_back(
        [&steps, &run, execPeriod, at]
        {
            for (std::size_t cycle = 0; !run.stopRequested();)
            {
                steps.execute(static_cast<double>(cycle) * execPeriod, execPeriod);
                ++cycle;
                run.sleepUntil(at(static_cast<double>(cycle) * execPeriod));
            }
        });
    threads.emplace_back(
        [&steps, &run, checkRate = settings.checkRate, elapsed, at]
        {
            for (std::size_t cycle = 0; !run.stopRequested();)
            {
                steps.check(elapsed());
                steps.deliverEvents();
                ++cycle;
                run.sleepUntil(at(static_cast<double>(cycle) / checkRate));
            }
        });
    threads.emplace_back(
        [&steps, &run, period = settings.replanPeriod, elapsed, at]
        {
            for (std::size_t cycle = 0; !run.stopRequested();)
            {
                if (auto pending = steps.replan(elapsed()))
                    steps.deliver(*pending, elapsed(), true);  // its reports were published as they came
                ++cycle;
                run.sleepUntil(at(static_cast<double>(cycle) * period));
            }
        });
}

void runSimulated(Steps &steps, const ManagerSettings &settings, RunControl &run)
{
    // Ticks are integers of the execution period so the order is exact.
    const double dt = 1.0 / settings.executionRate;
    const auto checkEvery =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(settings.executionRate / settings.checkRate)));
    const auto replanEvery =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(settings.replanPeriod / dt)));
    std::optional<PendingReplan> inFlight;
    std::size_t nextReplanTick = replanEvery;
    try
    {
        for (std::size_t tick = 0; !run.stopRequested(); ++tick)
        {
            const double t = static_cast<double>(tick) * dt;
            if (inFlight && steps.deliver(*inFlight, t, false))
                inFlight.reset();
            if (tick % checkEvery == 0)
                steps.check(t);
            if (!inFlight && tick >= nextReplanTick)
            {
                inFlight = steps.replan(t);
                nextReplanTick = tick + replanEvery;
                if (inFlight)
                {
                    const double deliverAt = t + inFlight->duration;
                    nextReplanTick =
                        std::max(nextReplanTick, static_cast<std::size_t>(std::ceil(deliverAt / dt - 1e-9)));
                }
            }
            steps.execute(t, dt);
            steps.deliverEvents();
        }
    }
    catch (const std::exception &e)
    {
        OMPL_ERROR("ReplanManager: simulated run stopped: %s", e.what());
        run.finish(ManagerState::FAILED);
    }
}
}  // namespace ompl_replan::manager::detail
