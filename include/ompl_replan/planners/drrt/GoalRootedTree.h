// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_DRRT_GOAL_ROOTED_TREE_
#define OMPL_REPLAN_PLANNERS_DRRT_GOAL_ROOTED_TREE_

#include "ompl_replan/planners/DeferredRemovalNearestNeighbors.h"
#include "ompl_replan/planners/Replanner.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ompl_replan::planners
{
/** \brief The base of the replanners that keep one tree rooted at the goal between calls (DRRT, AnytimeDRRT,
    DRRTstar): the nodes, the roots, the start states and the goal the tree belongs to, the re-check region
    around an obstruction, branch verification and the export to ompl::base::PlannerData. Each replanner adds
    its own growth, repair and cut of an invalid edge (DRRT removes the subtree, DRRT* detaches it).

    Parameters declared here: \e range, \e goal_bias and \e simplify; progress properties "tree size INTEGER",
    "iterations INTEGER" and "replans INTEGER". */
class GoalRootedTree : public Replanner
{
public:
    ~GoalRootedTree() override;

    void setup() override;

    /** \brief Frees the tree and the start states. */
    void clear() override;

    /** \brief Forgets the start states but keeps the goal-rooted tree for a new start. */
    void clearQuery() override;

    void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;

    /** \brief Longest extension (0: self-configured at setup()). */
    void setRange(double distance);
    double getRange() const
    {
        return maxDistance_;
    }

    /** \brief Probability of sampling (or steering to) the robot's configuration. */
    void setGoalBias(double goalBias);
    double getGoalBias() const
    {
        return goalBias_;
    }

    /** \brief Nodes in the tree. */
    std::size_t treeSize() const
    {
        return treeSize_.load();
    }

protected:
    GoalRootedTree(const ompl::base::SpaceInformationPtr &si, const std::string &name);

    /** \brief A tree node. It owns its state; the planner owns the node (motions_). The fields after \e checked
        are used by DRRTstar only. */
    class Motion
    {
    public:
        explicit Motion(const ompl::base::SpaceInformationPtr &si);
        ~Motion();
        Motion(const Motion &) = delete;
        Motion &operator=(const Motion &) = delete;

        /** The configuration. */
        ompl::base::State *state{nullptr};
        /** Towards the root (the goal); null for a goal root and for the root of a detached subtree (DRRT*).
            Non-owning. */
        Motion *parent{nullptr};
        /** The nodes whose parent this is. Non-owning. */
        std::vector<Motion *> children;
        /** Length of the branch from here to the goal root; +infinity in a detached subtree (DRRT*). */
        double cost{std::numeric_limits<double>::infinity()};
        /** Whether this is a root at a goal state. */
        bool goalRoot{false};
        /** Position in motions_. */
        std::size_t index{0};
        /** Creation number (nextId_): orders the equidistant neighbours nn_ returns, which would otherwise come in
            the order of their addresses. */
        std::uint64_t id{0};
        /** The call (epoch_) that added the node. */
        std::uint64_t created{0};
        /** The check epoch (checkEpoch_) in which the edge to the parent (for a root: the state) was last found
            valid. */
        std::uint64_t checked{0};
        /** Scratch mark of tree traversals (stamp_). */
        std::uint64_t visited{0};

        /** Length of the edge to the parent (DRRT*). */
        double incCost{0.0};
        /** The check epoch in which the state was found valid (DRRT*). */
        std::uint64_t stateChecked{0};
        /** The check epoch in which the state was found invalid (DRRT*: the node is deleted at the next safe
            point). */
        std::uint64_t invalid{0};
        /** The check epoch in which reconnection found no attached neighbour that takes the detached node
            (DRRT*): it does not try again on the same snapshot (nodes attached since adopt it themselves). */
        std::uint64_t attachFailed{0};
        /** The call in which the node went from detached to attached (DRRT*). */
        std::uint64_t reattached{0};
        /** Second scratch mark of traversals (DRRT*). */
        std::uint64_t used{0};

    private:
        ompl::base::SpaceInformation *si_;
    };

    /** \brief Outcome of verifyBranch(). */
    enum class BranchCheck
    {
        VALID,
        INVALID,
        INTERRUPTED
    };

    /** \brief Throws ompl_replan::Exception for a malformed request or a missing problem definition. */
    void validateRequest(const ReplanRequest &request) const;

    /** \brief Starts a solve() or replan() call: a new epoch, zeroed counters. */
    virtual void beginCall();

    /** \brief The first part of solve(): checks the problem, starts the call and syncs the goal; false (with
        \e status set) when the goal is not sampleable. */
    bool beginSolve(ompl::base::PlannerStatus &status);

    /** \brief The first part of replan(): checks the request and the configuration; true when \e result is
        already final. */
    bool beginReplan(const ReplanRequest &request, ReplanResult &result);

    /** \brief The goal of the problem definition; throws ompl_replan::Exception when it cannot be sampled. */
    ompl::base::GoalSampleableRegion *sampleableGoal() const;

    /** \brief Frees the tree when the problem's goal is not the one it is rooted at. */
    void syncGoal();

    /** \brief Adds roots from the goal when there are none; false when no valid goal state was found. */
    virtual bool ensureRoots(const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Stores the start states the problem definition has not given yet (all of them for a new
        problem definition). */
    void takeStarts();

    /** \brief A new node at a copy of \e state, with no parent, added to motions_ and nn_. */
    Motion *newMotion(const ompl::base::State *state);

    /** \brief A new goal root at a copy of \e state (valid). */
    Motion *addRoot(const ompl::base::State *state);

    /** \brief Removes \e child from its parent's children (the parent pointer is left as it is). */
    static void unlinkFromParent(Motion *child);

    /** \brief Drops \e gone (already unlinked and removed from nn_, which frees them) from motions_. */
    void releaseMotions(const std::vector<Motion *> &gone);

    /** \brief Calls \e visit(node, p) for every node within \e radius of the points p every \e spacing (or
        less) from \e from to \e to, both included, and then for each of that node's children: the nodes of
        the edges an obstruction there can touch. \e ptc is evaluated before each point (a query of a large tree
        and the visits of its answer are the work between two evaluations); false when it stopped the visit. */
    bool visitNear(const ompl::base::State *from, const ompl::base::State *to, double spacing, double radius,
                   const std::function<void(Motion *, const ompl::base::State *)> &visit,
                   const ompl::base::PlannerTerminationCondition &ptc) const;

    /** \brief Completes a rebuild of the nearest-neighbour structure that removals started (nn_ copies only a few
        elements per insertion, and until the rebuild is complete every query also goes through the removed nodes),
        or begins one where queries wade through many removed nodes (DeferredRemovalNearestNeighbors::crowded()), a
        bounded number of insertions per evaluation of \e ptc; returns early when \e ptc becomes true. */
    void completeNeighborRebuild(const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Checks the edge from \e motion to its parent (for a root, the state) on this call's snapshot and
        records success; cuts an invalid one off as the replanner does, and returns false. */
    virtual bool checkOrCut(Motion *motion) = 0;

    /** \brief Checks every edge of the branch from \e leaf to its root not yet checked in this call; the first
        invalid one is cut (checkOrCut()). */
    BranchCheck verifyBranch(Motion *leaf, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief The branch from \e leaf to its root as a path. */
    std::shared_ptr<ompl::geometric::PathGeometric> branchPath(const Motion *leaf) const;

    /** \brief The distance from \e state to the nearest root. */
    double rootDistance(const ompl::base::State *state) const;

    /** \brief The direct informed sampler of \e objective (path length) for \e targets and the roots, or null
        where it does not apply. */
    std::shared_ptr<ompl::base::InformedSampler> allocInformedSampler(
        const std::vector<const ompl::base::State *> &targets,
        const ompl::base::OptimizationObjectivePtr &objective) const;

    /** \brief The tree into \e data: goal roots as goal vertices, \e starts as start vertices, edges from child
        to parent (weighted with their lengths if \e weighted, else OMPL's default weight), other parentless
        nodes as plain vertices; nodes of infinite cost get tag \e detachedTag. Properties "tree size INTEGER",
        "replans INTEGER" and "iterations INTEGER". */
    void exportTree(ompl::base::PlannerData &data, const std::vector<const Motion *> &starts, bool weighted,
                    int detachedTag) const;

    /** \brief Frees every node. */
    virtual void freeTree();

    /** \brief Frees the stored start states. */
    virtual void freeStarts();

    /** \brief The nodes; owns them. */
    std::vector<std::unique_ptr<Motion>> motions_;

    /** \brief The goal roots. Non-owning. */
    std::vector<Motion *> roots_;

    /** \brief Nearest-neighbour structure over motions_. Owns the deleted nodes until it releases them. */
    std::shared_ptr<DeferredRemovalNearestNeighbors<Motion *>> nn_;

    /** \brief Uniform sampler of the space. */
    ompl::base::StateSamplerPtr sampler_;

    /** \brief The goal the tree is rooted at. */
    ompl::base::GoalPtr treeGoal_;

    /** \brief Start states taken from the problem definition \e startsFrom_ (owned). */
    std::vector<ompl::base::State *> startStates_;
    const ompl::base::ProblemDefinition *startsFrom_{nullptr};

    double maxDistance_{0.0};
    double goalBias_{0.05};

    /** \brief Longest edge in the tree (an upper bound). */
    double maxEdgeLength_{0.0};

    /** \brief Number of the current call; Motion::created and the other per-call marks refer to it. */
    std::uint64_t epoch_{0};
    /** \brief What Motion::checked, stateChecked and invalid refer to: a new one at each solve() and whenever a
        replan() request cites another snapshot revision than the call before, so that what a call checked stays
        known to the next calls on the same snapshot (a repair cut short by the budget goes on where it stopped
        instead of checking the same edges again). */
    std::uint64_t checkEpoch_{0};
    /** \brief The snapshot revision the check epoch belongs to (none after a solve()). */
    std::optional<std::uint64_t> checkRevision_;

    /** \brief Mark of the current traversal (Motion::visited, Motion::used). */
    std::uint64_t stamp_{0};

    /** \brief Motion::id of the next node. */
    std::uint64_t nextId_{0};

    /** \brief Counters of the current call. */
    std::size_t callAdded_{0};
    std::size_t callRemoved_{0};
    std::size_t callIterations_{0};

    ompl::RNG rng_;

    /** \brief Read by progress properties from other threads. */
    std::atomic<std::size_t> treeSize_{0};
    std::atomic<std::size_t> iterations_{0};
};
}  // namespace ompl_replan::planners

#endif
