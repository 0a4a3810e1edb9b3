// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// How long this machine holds up a busy thread. Each thread spins on the clock for the given time; a gap
// between two clock reads is time the thread did not run. Gaps with no preemption seen by the guest and CPU
// time as long as the wall time come from below the guest (a hypervisor taking the vCPU away). Run it before
// trusting replanning times measured with as many busy threads as cores:
//
//   build/bench/bench_stalls            # one spinning thread per core, 60 s
//   build/bench/bench_stalls 1 60       # one thread, 60 s
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace
{
struct Stalls
{
    double longest{0.0};  // ms
    int over5{0};
    int over50{0};
    double cpu{0.0};  // s, user + system
    long preemptions{0};
};

double seconds(const timeval &t)
{
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

Stalls spin(double duration)
{
    using Clock = std::chrono::steady_clock;
    rusage before{};
    getrusage(RUSAGE_THREAD, &before);
    Stalls s;
    const auto start = Clock::now();
    auto last = start;
    while (std::chrono::duration<double>(last - start).count() < duration)
    {
        const auto now = Clock::now();
        const double gap = std::chrono::duration<double, std::milli>(now - last).count();
        s.longest = std::max(s.longest, gap);
        s.over5 += gap > 5.0 ? 1 : 0;
        s.over50 += gap > 50.0 ? 1 : 0;
        last = now;
    }
    rusage after{};
    getrusage(RUSAGE_THREAD, &after);
    s.cpu = seconds(after.ru_utime) - seconds(before.ru_utime) + seconds(after.ru_stime) - seconds(before.ru_stime);
    s.preemptions = after.ru_nivcsw - before.ru_nivcsw;
    return s;
}
}  // namespace

int main(int argc, char **argv)
{
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const int threads = argc > 1 ? std::atoi(argv[1]) : static_cast<int>(hardware);
    const double duration = argc > 2 ? std::atof(argv[2]) : 60.0;
    if (threads < 1 || !(duration > 0.0))
    {
        std::fprintf(stderr, "usage: bench_stalls [THREADS (default: cores)] [SECONDS (default 60)]\n");
        return 2;
    }
    std::vector<Stalls> results(static_cast<std::size_t>(threads));
    std::vector<std::thread> workers;
    for (int k = 0; k < threads; ++k)
        workers.emplace_back([&results, k, duration] { results[static_cast<std::size_t>(k)] = spin(duration); });
    for (auto &w : workers)
        w.join();
    std::printf("%d spinning thread(s) for %.0f s on %u core(s)\n", threads, duration, hardware);
    for (int k = 0; k < threads; ++k)
    {
        const Stalls &s = results[static_cast<std::size_t>(k)];
        std::printf("thread %d: longest gap %.1f ms, %d gaps over 5 ms, %d over 50 ms; CPU time %.1f s, preempted %ld "
                    "times\n",
                    k, s.longest, s.over5, s.over50, s.cpu, s.preemptions);
    }
    return 0;
}
