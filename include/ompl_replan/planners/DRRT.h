// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_DRRT_
#define OMPL_REPLAN_PLANNERS_DRRT_

#include "ompl_replan/planners/drrt/GoalRootedTree.h"

#include <ompl/base/samplers/InformedStateSampler.h>

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ompl_replan::planners
{
OMPL_CLASS_FORWARD(DRRT);

/**
   @anchor gDRRT
   @par Short description
   Dynamic RRT keeps one RRT between calls, rooted at the goal and grown towards the robot, so that the
   robot's motion only moves the query point and the root never has to move. The first solve() grows the
   tree from the goal (a root per goal state: the goal state of a GoalState, every valid state of a
   GoalStates, one valid sample of any other GoalSampleableRegion) until a new node lies within \e range of
   the start and the edge to it is valid. The path is the branch from the start down to the root.

   replan() reacts only to an obstructed request (ReplanTrigger::ON_OBSTRUCTION; a free request gives
   ReplanStatus::KEPT_PATH). It then
   1. locates, on the snapshot of the call, the obstructed stretch of each obstructed edge of the request's
      path (from the last valid point seen from one end to the last valid point seen from the other) and
      re-checks every tree edge with an endpoint within <tt>recheck_radius * range + 3 L / 4</tt> of that
      stretch, where L is the longest tree edge (or every tree edge when \e recheck_all is set). This covers
      every tree edge that passes within <tt>recheck_radius * range</tt> of the stretch: the edges an obstacle
      of that size where it cuts the path can touch. Region edges still unchecked when the termination
      condition stops the re-check are cut as if invalid (safe, and the next call starts from a smaller
      region instead of running out of time on the same one);
   2. collects the child endpoints of the invalid edges (and invalid roots) first, then removes their
      whole subtrees in one pass (the paper's InvalidateNodes and TrimRRT);
   3. grows the trimmed tree towards the replanning configuration (first straight to the tree nodes within
      \e range, cheapest branch first; then sampling the configuration with probability \e goal_bias),
      connecting when a new node lies within \e range and the edge is valid;
   4. verifies, before returning it, every edge of the branch from the replanning configuration to the root
      that was not checked during this call. Edges away from the obstruction may be stale: an obstacle can
      appear anywhere, and the request only shows where it meets the current path. An invalid edge found
      there removes its subtree and the growth goes on. So every returned path is valid on the snapshot of
      the call whatever step 1 covered; step 1 only spares the growth branches that are known to be cut.
      Validity found in one call is never trusted in the next one;
   5. shortcuts the path with ompl::geometric::PathSimplifier in what is left of the termination condition
      (parameter \e simplify) and checks the shortcut path once more; if that check fails or is cut short,
      the verified branch is returned instead.

   Obstacles that vanish are not tracked: the freed space is simply grown into again. The tree is kept
   between calls and exported by getPlannerData() (edges from child to parent, i.e. in the direction of
   travel; roots are goal vertices, the replanning configuration or start of the last result a start
   vertex). ReplanStatistics: \e nodesReused counts the nodes of the returned branch that existed before
   the call (the root included; 0 without a new path), \e nodesAdded and \e nodesRemoved the tree nodes
   added and removed during the call. Edge costs are lengths (SpaceInformation::distance), as in
   ReplanRequest. A replanning configuration inside the goal gives the one-state path; a goal without a
   valid state gives ReplanStatus::FAILED.

   The branch found goes to the problem definition's intermediate-solution callback (IntermediatePaths) before it
   is shortcut, the shortcut one after; AnytimeDRRT's improvement rounds hand over each better one.

   @par Parameters
   - \e range (double, default 0: self-configured, 0.2 x the space's maximum extent): longest extension.
   - \e goal_bias (double, default 0.05, as ompl::geometric::RRT): probability of sampling the robot's
     configuration (the start in solve()).
   - \e simplify (bool, default true): shortcut the returned path.
   - \e recheck_all (bool, default false): re-check every tree edge on each obstructed replan() instead of
     the edges near the obstruction.
   - \e recheck_radius (double, default 0.5): how far beyond where it cuts the path an obstacle is assumed
     to reach, in units of \e range (see step 1).

   @par External documentation
   D. Ferguson, N. Kalra, A. Stentz, "Replanning with RRTs", IEEE International Conference on Robotics and
   Automation (ICRA), 2006. DOI: <a href="https://doi.org/10.1109/ROBOT.2006.1641879">
   10.1109/ROBOT.2006.1641879</a>.
*/

/** \brief Dynamic RRT (Ferguson, Kalra, Stentz 2006): a goal-rooted RRT that is trimmed and regrown. The tree, its
    bookkeeping and the parameters \e range, \e goal_bias and \e simplify are GoalRootedTree's. */
class DRRT : public GoalRootedTree
{
public:
    explicit DRRT(const ompl::base::SpaceInformationPtr &si);
    ~DRRT() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;

    ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) override;

    /** \brief The tree: edges from child to parent, roots as goal vertices, the start of the last result as
        start vertex; properties "tree size INTEGER", "replans INTEGER" and "iterations INTEGER". The
        vertices point into the planner's memory until the next call or clear(). */
    void getPlannerData(ompl::base::PlannerData &data) const override;

    /** \brief Whether replan() re-checks every tree edge instead of those near the obstruction. */
    void setRecheckAll(bool recheckAll)
    {
        recheckAll_ = recheckAll;
    }
    bool getRecheckAll() const
    {
        return recheckAll_;
    }

    /** \brief Size of the obstruction region whose edges replan() re-checks, in units of the range. */
    void setRecheckRadius(double factor);
    double getRecheckRadius() const
    {
        return recheckRadius_;
    }

protected:
    /** \brief Constructor for derived planners, under their own name. */
    DRRT(const ompl::base::SpaceInformationPtr &si, const std::string &name);

    /** \brief How grow() extends the tree. The defaults are DRRT's plain RRT growth. */
    struct GrowOptions
    {
        /** Only samples, nodes and branches whose cost (or lower bound of it) is below this. */
        double bound{std::numeric_limits<double>::infinity()};
        /** Node selection: the candidate minimising distanceWeight * distance + costWeight * cost. */
        double distanceWeight{1.0};
        double costWeight{0.0};
        /** Nearest neighbours considered for an extension (1: the nearest only). */
        unsigned int neighbors{1};
        /** Iterations before grow() gives up (besides the termination condition). */
        std::size_t maxIterations{std::numeric_limits<std::size_t>::max()};
        /** Sampler of the informed set (samples below \e bound); null: rejection of uniform samples. */
        std::shared_ptr<ompl::base::InformedSampler> informed;
    };

    /** \brief A new node at a copy of \e state under \e parent, its edge taken as checked. */
    Motion *addMotion(const ompl::base::State *state, Motion *parent);

    /** \brief Removes the subtrees under \e subtreeRoots (which may overlap) in one pass; returns how many
        nodes went. */
    std::size_t removeSubtrees(const std::vector<Motion *> &subtreeRoots);

    /** \brief Checks the edge from \e motion to its parent (for a root, the state) on the current snapshot,
        recording success. */
    bool checkEdge(Motion *motion) const;

    /** \brief checkEdge(); an invalid edge removes its subtree. */
    bool checkOrCut(Motion *motion) override;

    /** \brief Re-checks the edges near the request's obstructed edges (or all) and removes the subtrees
        under the invalid ones. */
    void invalidate(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Grows the tree until one of \e targets is connected by a verified branch; returns its node, or
        null (termination, iteration limit, or no valid goal state). */
    Motion *grow(const std::vector<const ompl::base::State *> &targets,
                 const ompl::base::PlannerTerminationCondition &ptc, const GrowOptions &options);

    /** \brief Nodes of the branch from \e leaf to its root that existed before this call. */
    std::size_t countReused(const Motion *leaf) const;

    /** \brief A lower bound on the cost of a branch through \e state from one of \e targets. */
    double heuristic(const ompl::base::State *state, const std::vector<const ompl::base::State *> &targets) const;

    /** \brief The first part of solve(): grows to a start and returns its node (null: no solution). */
    Motion *solveInitial(const ompl::base::PlannerTerminationCondition &ptc, ompl::base::PlannerStatus &status);

    /** \brief DRRT's repair: invalidation, trimming, regrowth to \e configuration; its node or null. */
    Motion *repair(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Frees every node (and forgets the leaves). */
    void freeTree() override;

    /** \brief Frees the stored start states (and forgets the start's leaf). */
    void freeStarts() override;

    /** \brief The node of the start connected by the last solve() (null if removed since). Non-owning. */
    Motion *solveLeaf_{nullptr};

    /** \brief The first node of the branch of the last returned path (null if removed since). Non-owning. */
    Motion *lastLeaf_{nullptr};

    bool recheckAll_{false};
    double recheckRadius_{0.5};
};
}  // namespace ompl_replan::planners

#endif
