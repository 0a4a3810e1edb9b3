// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_REPLANNER_
#define OMPL_REPLAN_PLANNERS_REPLANNER_

#include "ompl_replan/detail/EnumNames.h"

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace ompl::geometric
{
class PathSimplifier;
}

namespace ompl_replan::planners
{
/** \brief When the manager calls replan(): only when the current path is obstructed, or every replanning
    period so that the replanner can keep improving the path. */
enum class ReplanTrigger
{
    ON_OBSTRUCTION,
    CONTINUOUS
};

/** \brief Outcome of one replan() call. */
enum class ReplanStatus
{
    /** A new path from the replanning configuration to the goal is in ReplanResult::path. */
    NEW_PATH,
    /** The current path is still the best the replanner has; keep it. */
    KEPT_PATH,
    /** The replanner gave up (no path exists that it can find, invalid configuration, ...). */
    FAILED,
    /** The termination condition stopped the call before a path was found. */
    TIMEOUT
};

constexpr const char *toString(ReplanStatus s)
{
    constexpr const char *names[] = {"NEW_PATH", "KEPT_PATH", "FAILED", "TIMEOUT"};
    return ompl_replan::detail::enumName<ReplanStatus::TIMEOUT>(s, names, "UNKNOWN");
}

constexpr const char *toString(ReplanTrigger t)
{
    constexpr const char *names[] = {"ON_OBSTRUCTION", "CONTINUOUS"};
    return ompl_replan::detail::enumName<ReplanTrigger::CONTINUOUS>(t, names, "UNKNOWN");
}

/** \brief What the manager knows when it asks for a new path.

    \e path is the current path cut so that its first state is the replanning configuration and its last state
    is the goal (the replanning configuration is free; when the robot is off the current path, on a transition
    onto it, it may be the robot's own future state, and the first edge then joins it to the path). \e edgeCosts[i]
    is the cost of the edge from state i to state i+1 as the scene check computed it on the snapshot of revision
    \e snapshotRevision: its length when free, +infinity when obstructed. The replanner's SpaceInformation checks
    states against that same snapshot during the call. */
struct ReplanRequest
{
    std::shared_ptr<const ompl::geometric::PathGeometric> path;
    std::vector<double> edgeCosts;
    std::uint64_t snapshotRevision{0};

    const ompl::base::State *configuration() const
    {
        return path->getState(0);
    }
    /** \brief True when some edge of the path is obstructed. */
    bool obstructed() const
    {
        for (double c : edgeCosts)
            if (c == std::numeric_limits<double>::infinity())
                return true;
        return false;
    }
    /** \brief Sum of the edge costs (+infinity when obstructed). */
    double cost() const
    {
        double total = 0.0;
        for (double c : edgeCosts)
            total += c;
        return total;
    }
};

/** \brief Counters of one replan() call, for tests and benchmarks. */
struct ReplanStatistics
{
    /** Tree or graph nodes that were there before the call and are still used. */
    std::size_t nodesReused{0};
    /** Nodes added during the call. */
    std::size_t nodesAdded{0};
    /** Nodes removed (invalidated, pruned) during the call. */
    std::size_t nodesRemoved{0};
    /** Iterations of the replanner's main loop. */
    std::size_t iterations{0};
};

/** \brief The result of one replan() call. */
struct ReplanResult
{
    ReplanStatus status{ReplanStatus::FAILED};
    /** With NEW_PATH: the new path, from the replanning configuration to the goal. */
    std::shared_ptr<ompl::geometric::PathGeometric> path;
    ReplanStatistics statistics;
};

OMPL_CLASS_FORWARD(Replanner);

/** \brief An OMPL planner that replans while the robot moves.

    A first solve() behaves as in any OMPL planner (set a ProblemDefinition, call solve(ptc), read the solution
    path), so every replanner also runs in ompl::tools::Benchmark. Then replan() is called again and again
    with the replanning configuration, the current path and its per-edge validity; whatever the replanner
    needs between calls (trees, alternative paths) stays inside it and is exported by getPlannerData(). The
    goal is the one of the ProblemDefinition given for solve().

    While a call goes on, a replanner hands each better path it has to the problem definition's
    intermediate-solution callback (IntermediatePaths, OMPL's convention): the manager checks it and switches to it
    at once, and the robot need not wait for the end of the call. What the call returns is its last word.

    A replan() call must return soon after \e ptc becomes true (within a few milliseconds), must not keep
    pointers to the request's states after it returns, and must return a path whose first state equals the
    request's configuration and whose last state satisfies the goal. The manager re-checks every returned path
    against the snapshot the request cites before using it, whatever the replanner says. */
class Replanner : public ompl::base::Planner
{
public:
    Replanner(const ompl::base::SpaceInformationPtr &si, const std::string &name);
    ~Replanner() override = default;

    /** \brief Also forgets the count of replan() calls. */
    void clear() override;

    /** \brief replan() calls since construction or the last clear() (also the progress property and planner data
        property "replans INTEGER"). */
    std::size_t numReplans() const
    {
        return replans_.load();
    }

    /** \brief Plans again from \e request.configuration() within \e ptc. */
    virtual ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) = 0;

    /** \brief When the manager should call replan(). */
    ReplanTrigger getTrigger() const
    {
        return trigger_;
    }
    void setTrigger(ReplanTrigger trigger)
    {
        trigger_ = trigger;
    }

    /** \brief The trigger as a bool (CONTINUOUS when true, ON_OBSTRUCTION when false): what the replanners that
        let their users choose declare as the parameter \e continuous. */
    void setContinuous(bool continuous)
    {
        trigger_ = continuous ? ReplanTrigger::CONTINUOUS : ReplanTrigger::ON_OBSTRUCTION;
    }
    bool getContinuous() const
    {
        return trigger_ == ReplanTrigger::CONTINUOUS;
    }

    /** \brief Whether the replanner shortcuts the paths it finds: the parameter \e simplify of the replanners
        that declare it. */
    void setSimplify(bool simplify)
    {
        simplify_ = simplify;
    }
    bool getSimplify() const
    {
        return simplify_;
    }

protected:
    /** \brief Throws ompl_replan::Exception naming this replanner when replan() cannot run: no problem definition
        or goal, a request without a path, or edge costs that do not match its path. */
    void checkRequest(const ReplanRequest &request) const;

    /** \brief What replan() does first: checkRequest(), setup() unless done, and counts the call. */
    void startReplan(const ReplanRequest &request);

    /** \brief Adds the property "replans INTEGER" (numReplans()) to \e data. */
    void addReplanCount(ompl::base::PlannerData &data) const;

    /** \brief Whether every state and segment of \e path is valid (false when \e ptc cuts the check short). */
    bool pathValid(const ompl::geometric::PathGeometric &path,
                   const ompl::base::PlannerTerminationCondition &ptc) const;

    /** \brief Makes \e path (not empty) start exactly at \e configuration: inner planners copy the start state, but
        the inner planner or the shortcutting may have moved it. A first state equal to \e configuration is
        overwritten with it, else \e configuration is prepended when the motion from it to the first state is
        valid; false (path unchanged) when it is not. */
    bool startAtConfiguration(ompl::geometric::PathGeometric &path, const ompl::base::State *configuration) const;

    /** \brief Shortcuts \e path with ompl::geometric::PathSimplifier (shortcutInRounds(), with \e objective when
        given) while \e ptc allows, and keeps the result only if it is better (cheaper under \e objective, else
        shorter) and passes pathValid() (shortcuts hug obstacles, and a discrete check can pass one split of a
        segment and fail another); otherwise \e path is left as it was. Returns whether \e path changed. */
    bool simplifyPath(ompl::geometric::PathGeometric &path, const ompl::base::PlannerTerminationCondition &ptc,
                      const ompl::base::OptimizationObjectivePtr &objective = nullptr) const;

    ReplanTrigger trigger_{ReplanTrigger::ON_OBSTRUCTION};

    /** \brief Shortcut the paths found (read by the replanners that declare \e simplify). */
    bool simplify_{true};

private:
    std::atomic<std::size_t> replans_{0};
};

/** \brief The shortcutting rounds of Replanner::simplifyPath() without its checks, for code that runs outside a
    replanner (each of MPRRT's threads has its own SpaceInformation): vertex reduction then shortcutting, a few
    attempts at a time with \e ptc checked between them, until two rounds in a row shorten the path by less than
    0.1 % of its length (64 rounds at most). Returns whether \e path changed; the caller re-checks it. */
bool shortcutInRounds(ompl::geometric::PathSimplifier &simplifier, ompl::geometric::PathGeometric &path,
                      const ompl::base::PlannerTerminationCondition &ptc);

/** \brief Replanner::pathValid() on \e si: whether every state and segment of \e path is valid, false when \e ptc
    cuts the check short (a segment at most is checked after \e ptc became true). */
bool pathValid(const ompl::base::SpaceInformation &si, const ompl::geometric::PathGeometric &path,
               const ompl::base::PlannerTerminationCondition &ptc);
}  // namespace ompl_replan::planners

#endif
