// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_INTERMEDIATE_PATHS_
#define OMPL_REPLAN_PLANNERS_INTERMEDIATE_PATHS_

#include <ompl/base/Cost.h>
#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>

#include <mutex>
#include <vector>

namespace ompl::geometric
{
class PathGeometric;
}

namespace ompl_replan::planners
{
/** \brief The better paths of one solve() or replan() call, handed out while the call goes on.

    OMPL's convention: a planner that finds a solution before its termination condition ends calls the problem
    definition's intermediate-solution callback (ompl::base::ProblemDefinition::setIntermediateSolutionCallback())
    with the solution's states, from the start to the goal, and its cost. The ReplanManager sets one so that the
    robot switches to a path as soon as the replanner has it, and to each better one after it. A replanner makes one
    IntermediatePaths at the start of each call and reports every path it would return if the call stopped there;
    only paths cheaper than every one reported before in the call reach the callback, so the callback sees
    strictly improving costs.

    A reported path must be what replan() could return: its first state the request's configuration, its last
    in the goal, every state and segment valid on the snapshot of the call. The callback copies what it needs.
    report() may be called from several threads at once (MPRRT's); the callback then runs in the reporting thread,
    one call at a time. */
class IntermediatePaths
{
public:
    /** \brief Reads \e planner's problem definition: its callback and its optimization objective (path length when
        it has none). Without a problem definition nothing is reported. */
    explicit IntermediatePaths(const ompl::base::Planner &planner);

    /** \brief Whether a callback listens (otherwise report() does nothing and returns false). */
    bool listening() const
    {
        return static_cast<bool>(callback_);
    }

    /** \brief Only paths shorter than \e length reach the callback from now on, as if a path of that length had
        been reported: a free request's current path (ReplanRequest::cost()), for which the call returns no path
        unless it finds a shorter one (ReplanStatus::KEPT_PATH), or that length less the least improvement a
        replanner asks for. Never raises the bound. Applies only when costs are lengths (no objective, or
        ompl::base::PathLengthOptimizationObjective); other objectives are not comparable with a request's cost. */
    void setLengthBound(double length);

    /** \brief Whether a path of \e cost would reach the callback now (a callback listens and \e cost is cheaper
        than every path reported before): a replanner asks before it copies a path only to report it. */
    bool wouldReport(ompl::base::Cost cost);

    /** \brief Hands \e path to the callback when one listens and \e path is cheaper than every path reported
        before (and than the bound of setLengthBound()); returns whether it was. */
    bool report(const ompl::geometric::PathGeometric &path);
    /** \brief The same for a path given as its states (start to goal) and its cost under the objective. */
    bool report(const std::vector<const ompl::base::State *> &states, ompl::base::Cost cost);

    /** \brief The cost of \e path as report() measures it. */
    ompl::base::Cost costOf(const ompl::geometric::PathGeometric &path) const;

private:
    bool improves(ompl::base::Cost cost) const;
    /** Makes \e cost the best so far when it improves on it (mutex_ held); returns whether it did. */
    bool take(ompl::base::Cost cost);

    const ompl::base::Planner &planner_;
    ompl::base::ReportIntermediateSolutionFn callback_;
    ompl::base::OptimizationObjectivePtr objective_;
    /** Whether costs are path lengths (setLengthBound()). */
    bool lengths_{true};
    std::mutex mutex_;
    bool reported_{false};
    ompl::base::Cost best_;
};
}  // namespace ompl_replan::planners

#endif
