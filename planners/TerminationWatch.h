// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Private to the replanners: how often a planner evaluates its termination condition.
#ifndef OMPL_REPLAN_PLANNERS_TERMINATION_WATCH_
#define OMPL_REPLAN_PLANNERS_TERMINATION_WATCH_

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>

#include <sys/resource.h>

#include <chrono>
#include <string>

namespace ompl_replan::planners
{
/** Wraps a termination condition and records the longest stretch of wall time between two of its evaluations,
    with the phases (names the planner sets) that stretch began and ended in. A planner returns within a few
    milliseconds of its budget only if it evaluates the condition that often; a longer stretch names the step that
    runs on (or, when the step is short, a thread that waited for a core). One thread at a time. */
class TerminationWatch
{
public:
    using Clock = std::chrono::steady_clock;

    explicit TerminationWatch(const ompl::base::PlannerTerminationCondition &outer)
      : outer_(outer), condition_([this] { return evaluate(); }), start_(Clock::now()), last_(start_),
        startUsage_(threadUsage())
    {
    }
    TerminationWatch(const TerminationWatch &) = delete;
    TerminationWatch &operator=(const TerminationWatch &) = delete;

    /** The condition to pass on instead of the wrapped one (valid while this watch lives). */
    const ompl::base::PlannerTerminationCondition &condition() const
    {
        return condition_;
    }

    /** Enters phase \e name (a string literal); returns the phase left. Entering counts as an evaluation. */
    const char *enter(const char *name)
    {
        mark();
        const char *left = phase_;
        phase_ = name;
        lastPhase_ = name;  // the stretch from here on runs in the new phase
        return left;
    }

    /** Ends the watch (counts as an evaluation). */
    void finish()
    {
        mark();
        wall_ = std::chrono::duration<double>(last_ - start_).count();
        const Usage end = threadUsage();
        usage_ = {end.user - startUsage_.user,
                  end.system - startUsage_.system,
                  end.pageFaults - startUsage_.pageFaults,
                  end.preemptions - startUsage_.preemptions};
    }

    /** After finish(): warns, naming \e planner, when the call returned more than \e limit (s) after the condition
        first answered true, with the phase it answered in. */
    void warnOfLateReturn(const std::string &planner, double limit) const
    {
        if (afterStop() <= limit)
            return;
        OMPL_WARN(
            "%s: replan() returned %.1f ms after its termination condition became true (in phase '%s'); the "
            "call took %.1f ms, its thread %.1f ms of user CPU time",
            planner.c_str(), 1e3 * afterStop(), stoppedIn(), 1e3 * wallTime(), 1e3 * usage().user);
    }

    /** Finishes \e watch when it goes out of scope, however the call returns, and warns as warnOfLateReturn() and
        warnOfLongStretch() do. */
    class Ending
    {
    public:
        Ending(TerminationWatch &watch, const std::string &planner, double limit)
          : watch_(watch), planner_(planner), limit_(limit)
        {
        }
        ~Ending()
        {
            watch_.finish();
            watch_.warnOfLateReturn(planner_, limit_);
            watch_.warnOfLongStretch(planner_, limit_);
        }
        Ending(const Ending &) = delete;
        Ending &operator=(const Ending &) = delete;

    private:
        TerminationWatch &watch_;
        const std::string &planner_;
        double limit_;
    };

    /** After finish(): warns, naming \e planner, when the longest stretch without an evaluation was longer than
        \e limit (s), with its phases and what the thread got meanwhile. */
    void warnOfLongStretch(const std::string &planner, double limit) const
    {
        if (longestGap() <= limit)
            return;
        OMPL_WARN(
            "%s: replan() went %.1f ms without a termination check (from phase '%s' to '%s'); the call took "
            "%.1f ms, its thread %.1f ms of user and %.1f ms of system CPU time, %ld page faults, preempted "
            "%ld times",
            planner.c_str(), 1e3 * longestGap(), gapBegan(), gapEnded(), 1e3 * wallTime(), 1e3 * usage().user,
            1e3 * usage().system, usage().pageFaults, usage().preemptions);
    }

    /** What the calling thread got from construction to finish(): CPU time in user and kernel mode (s), page
        faults, and the times it was preempted. Less CPU than wall time: it waited (for a core, a disk, a lock). */
    struct Usage
    {
        double user{0.0};
        double system{0.0};
        long pageFaults{0};
        long preemptions{0};
    };
    double wallTime() const
    {
        return wall_;
    }
    const Usage &usage() const
    {
        return usage_;
    }

    /** Time (s) from the first evaluation that answered true to finish() (0 when none did), and the phase it came
        in: the work done after the condition told the planner to stop, however often it looked at it meanwhile. */
    double afterStop() const
    {
        return stopped_ ? std::chrono::duration<double>(last_ - stoppedAt_).count() : 0.0;
    }
    const char *stoppedIn() const
    {
        return stoppedIn_;
    }

    /** Longest stretch (s) without an evaluation, and the phases at its two ends. */
    double longestGap() const
    {
        return longest_;
    }
    const char *gapBegan() const
    {
        return began_;
    }
    const char *gapEnded() const
    {
        return ended_;
    }

    /** Sets a phase for the lifetime of the scope, then goes back to the one before (no-op on a null watch). */
    class Phase
    {
    public:
        Phase(TerminationWatch *watch, const char *name) : watch_(watch), left_(watch ? watch->enter(name) : nullptr)
        {
        }
        ~Phase()
        {
            if (watch_)
                watch_->enter(left_);
        }
        Phase(const Phase &) = delete;
        Phase &operator=(const Phase &) = delete;

    private:
        TerminationWatch *watch_;
        const char *left_;
    };

private:
    static Usage threadUsage()
    {
        rusage r{};
        getrusage(RUSAGE_THREAD, &r);
        const auto seconds = [](const timeval &t) { return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec; };
        return {seconds(r.ru_utime), seconds(r.ru_stime), r.ru_minflt + r.ru_majflt, r.ru_nivcsw};
    }
    bool evaluate()
    {
        mark();
        const bool stop = outer_();
        if (stop && !stopped_)
        {
            stopped_ = true;
            stoppedAt_ = last_;
            stoppedIn_ = phase_;
        }
        return stop;
    }
    void mark()
    {
        const Clock::time_point now = Clock::now();
        const double gap = std::chrono::duration<double>(now - last_).count();
        if (gap > longest_)
        {
            longest_ = gap;
            began_ = lastPhase_;
            ended_ = phase_;
        }
        last_ = now;
        lastPhase_ = phase_;
    }

    ompl::base::PlannerTerminationCondition outer_;
    ompl::base::PlannerTerminationCondition condition_;
    Clock::time_point start_;
    Clock::time_point last_;
    Usage startUsage_;
    double wall_{0.0};
    Usage usage_;
    const char *phase_{"start"};
    const char *lastPhase_{"start"};
    double longest_{0.0};
    const char *began_{"start"};
    const char *ended_{"start"};
    bool stopped_{false};
    Clock::time_point stoppedAt_;
    const char *stoppedIn_{"start"};
};
}  // namespace ompl_replan::planners

#endif
