// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_DRRTSTAR_
#define OMPL_REPLAN_PLANNERS_DRRTSTAR_

#include "ompl_replan/planners/DeferredRemovalNearestNeighbors.h"
#include "ompl_replan/planners/Replanner.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ompl_replan::planners
{
OMPL_CLASS_FORWARD(DRRTstar);

/**
   @anchor gDRRTstar
   @par Short description
   DRRT* keeps one RRT* tree between calls, rooted at the goal and grown towards the robot, so that the robot's
   motion only moves the query point. Costs are path lengths (ompl::base::PathLengthOptimizationObjective). A new
   node chooses the cheapest valid parent among its RRT* neighbours (k-nearest or r-disc, with the bounds of
   ompl::geometric::RRTstar scaled by \e rewire_factor; unlike RRTstar, no edge is longer than \e range, which
   keeps the re-checked region of replan() local) and then rewires the neighbours that get cheaper through it. The
   first solve() grows the tree from the goal until the start is connected and improves it until the termination
   condition (or the cost threshold of a path-length objective of the problem); the result is the branch from
   the start down to the goal.

   replan() reacts to an obstructed request (ReplanTrigger::ON_OBSTRUCTION; a free request gives
   ReplanStatus::KEPT_PATH unless \e continuous is set). It then
   1. re-checks, on the snapshot of the call, the tree edges near the obstruction: every edge with an endpoint
      within <tt>recheck_radius * range + L/2 + s/2</tt> of a point of an obstructed edge of the request, where L
      is the longest tree edge and the points are taken every s = L/2 along those edges, so every tree edge that
      passes within <tt>recheck_radius * range</tt> of the obstructed stretch is among them (in spaces whose
      interpolation follows the metric). Those whose lower bound of distance to the points, (d(a, p) + d(b, p) -
      |ab|) / 2, shows they cannot are left out; the others are checked nearest first, so that a re-check cut
      short by the termination condition has done the likeliest ones (step 5 covers the rest). A node whose state
      is invalid is deleted; an invalid edge cuts its child off: the child's subtree is \e detached (cost
      +infinity, marked orphan), not deleted;
   2. rewires locally around the blocked part (the orphans' reconnection of both papers): each detached subtree
      is searched breadth-first from its root within two ranges of it, and a node that reaches a valid attached
      neighbour is hung, with its subtree (whose costs are propagated), under the cheapest one. Every re-attached
      node then adopts the detached neighbours it reaches with a valid edge, which do the same in turn, cheapest
      first (this also reverses the cut-off chain towards the obstruction). Detached nodes that no valid neighbour
      reaches stay as a detached forest for later: a node that lands next to them adopts them, so a branch behind
      a moving obstacle comes back when it leaves. Detached subtrees from earlier calls are retried at each call;
   3. inserts the replanning configuration as a node: under the cheapest attached neighbour it reaches, else
      under a detached neighbour (it comes back with that subtree), else alone;
   4. runs RRT* iterations until the termination condition: with probability \e local_bias a sample is drawn
      within <tt>max(local_radius * range, 1.1 |b - a| / 2)</tt> of a point of the blocked stretch of the request
      (a and b the states before and after it; the second term is the reference's ball); with probability
      \e goal_bias, while the configuration is detached, the nearest attached node is steered to it; once a path
      is known every sample must lie in the informed set of its cost (OMPL's direct sampler in real vector, SE(2)
      and SE(3) spaces, rejection elsewhere). A new node that no attached neighbour reaches hangs under the
      detached node it was steered from, so the detached forest grows too and the two meet as in a bidirectional
      search;
   5. verifies, whenever the configuration's cost drops, every edge of its branch not checked during this call:
      the request only shows where the new obstacles meet the current path and an obstacle can appear anywhere, so
      an edge that step 1 did not re-check may be invalid. A failing edge is cut as in step 1 and the search goes
      on. Every edge created during the call is checked when it is created. The result is the cheapest branch
      verified on the snapshot of the call, whatever step 1 covered; step 1 only keeps the search from building
      on branches that are known to be cut;
   6. optionally shortcuts the path with ompl::geometric::PathSimplifier (\e simplify) in what is left of the
      termination condition, keeping the shortcut path only if it is shorter and passes a full re-check.

   With \e improvement_iterations 0 (the default) the improvement goes on until the termination condition, as in
   the reference implementation (98 % of the budget) and in ompl::geometric::RRTstar; a straight path to the goal
   ends it at once. The termination condition is checked before every collision check. The tree is kept between
   calls and exported by getPlannerData(): edges from child to parent (the direction of travel) weighted with
   their lengths, goal roots as goal vertices, the starts and the last replanning configuration as start
   vertices, detached nodes tagged DETACHED_VERTEX_TAG. ReplanStatistics: \e nodesReused counts the nodes from
   earlier calls on the returned branch or re-attached during the call, \e nodesRemoved the nodes deleted
   (invalid states; detached nodes when \e keep_detached is off), \e nodesAdded the new nodes.

   @par Parameters
   - \e range (double, default 0: self-configured, 0.2 x the space's maximum extent): longest edge.
   - \e goal_bias (double, default 0.05, as ompl::geometric::RRTstar): probability of steering to the robot's
     configuration (a start in solve()) while it is detached.
   - \e rewire_factor (double, default 1.1, as ompl::geometric::RRTstar): scales the RRT* neighbourhood bounds.
   - \e use_k_nearest (bool, default true, as ompl::geometric::RRTstar): k-nearest neighbourhoods, else r-disc.
   - \e local_bias (double, default 0.5): probability of a sample near the blocked stretch in replan(). The
     reference samples only there (1.0), which fails when the detour leaves its ball.
   - \e local_radius (double, default 1): the least radius of the local samples, in units of \e range.
   - \e recheck_radius (double, default 1, as DRRT): the size of the region re-checked in step 1, in units of
     \e range.
   - \e improvement_iterations (unsigned, default 0: until the termination condition): iterations spent improving
     a path once one is known.
   - \e simplify (bool, default false, as the reference): shortcut the returned path.
   - \e keep_detached (bool, default true): keep the detached forest between calls; off, the nodes still detached
     at the end of a call are deleted.
   - \e continuous (bool, default false): ReplanTrigger::CONTINUOUS; a free request is then improved on, and a
     branch shorter than the request's path is returned as a new path.

   @par External documentation
   O. Adiyatov, H. A. Varol, "A novel RRT*-based algorithm for motion planning in dynamic environments", IEEE
   International Conference on Mechatronics and Automation (ICMA), 2017. DOI:
   <a href="https://doi.org/10.1109/ICMA.2017.8016024">10.1109/ICMA.2017.8016024</a>.

   D. Connell, H. M. La, "Dynamic path planning and replanning for mobile robots using RRT*", IEEE International
   Conference on Systems, Man, and Cybernetics (SMC), 2017. DOI:
   <a href="https://doi.org/10.1109/SMC.2017.8122814">10.1109/SMC.2017.8122814</a>.
*/

/** \brief Dynamic RRT* (Adiyatov & Varol 2017; Connell & La 2017): a goal-rooted RRT* that is repaired by local
    rewiring around new obstacles. */
class DRRTstar : public Replanner
{
public:
    /** \brief The tag of detached nodes in getPlannerData() (attached nodes have tag 0). */
    static constexpr int DETACHED_VERTEX_TAG = 1;

    explicit DRRTstar(const ompl::base::SpaceInformationPtr &si);
    ~DRRTstar() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;

    ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) override;

    void setup() override;

    /** \brief Frees the tree and forgets the start states. */
    void clear() override;

    /** \brief Forgets the start states but keeps the goal-rooted tree for a new start. */
    void clearQuery() override;

    void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;

    /** \brief The tree as described in the class documentation; properties "tree size INTEGER", "detached nodes
        INTEGER", "replans INTEGER", "iterations INTEGER" and "best cost REAL". The vertices point into the
        planner's memory until the next call or clear(). */
    void getPlannerData(ompl::base::PlannerData &data) const override;

    /** \brief Longest extension (0: self-configured at setup()). */
    void setRange(double distance);
    double getRange() const
    {
        return maxDistance_;
    }

    /** \brief Probability of steering to the robot's configuration while it is detached. */
    void setGoalBias(double goalBias);
    double getGoalBias() const
    {
        return goalBias_;
    }

    /** \brief Scale of the RRT* neighbourhood bounds (at least 1). */
    void setRewireFactor(double factor);
    double getRewireFactor() const
    {
        return rewireFactor_;
    }

    /** \brief k-nearest (true) or r-disc (false) neighbourhoods. */
    void setKNearest(bool useKNearest)
    {
        useKNearest_ = useKNearest;
    }
    bool getKNearest() const
    {
        return useKNearest_;
    }

    /** \brief Probability of a sample near the blocked stretch in replan(). */
    void setLocalBias(double localBias);
    double getLocalBias() const
    {
        return localBias_;
    }

    /** \brief Least radius of the local samples, in units of the range. */
    void setLocalRadius(double factor);
    double getLocalRadius() const
    {
        return localRadius_;
    }

    /** \brief Size of the region re-checked around the obstruction, in units of the range. */
    void setRecheckRadius(double factor);
    double getRecheckRadius() const
    {
        return recheckRadius_;
    }

    /** \brief Iterations spent improving a known path (0: until the termination condition). */
    void setImprovementIterations(unsigned int iterations)
    {
        improvementIterations_ = iterations;
    }
    unsigned int getImprovementIterations() const
    {
        return improvementIterations_;
    }

    /** \brief Whether returned paths are shortcut. */
    void setSimplify(bool simplify)
    {
        simplify_ = simplify;
    }
    bool getSimplify() const
    {
        return simplify_;
    }

    /** \brief Whether detached nodes are kept between calls. */
    void setKeepDetached(bool keep)
    {
        keepDetached_ = keep;
    }
    bool getKeepDetached() const
    {
        return keepDetached_;
    }

    /** \brief Whether the replanner runs under ReplanTrigger::CONTINUOUS (improving free paths). */
    void setContinuous(bool continuous)
    {
        trigger_ = continuous ? ReplanTrigger::CONTINUOUS : ReplanTrigger::ON_OBSTRUCTION;
    }
    bool getContinuous() const
    {
        return trigger_ == ReplanTrigger::CONTINUOUS;
    }

    /** \brief Nodes in the tree, detached ones included. */
    std::size_t treeSize() const
    {
        return treeSize_.load();
    }

    /** \brief replan() calls since construction or the last clear(). */
    std::size_t numReplans() const
    {
        return replans_.load();
    }

    /** \brief Cost of the last path found (+infinity before the first). */
    double getBestCost() const
    {
        return bestCost_.load();
    }

protected:
    /** \brief A tree node. It owns its state; the planner owns the node (motions_). */
    class Motion
    {
    public:
        explicit Motion(const ompl::base::SpaceInformationPtr &si);
        ~Motion();
        Motion(const Motion &) = delete;
        Motion &operator=(const Motion &) = delete;

        /** The configuration. */
        ompl::base::State *state{nullptr};
        /** Towards the root (the goal); null for a goal root and for the root of a detached subtree. Non-owning. */
        Motion *parent{nullptr};
        /** The nodes whose parent this is. Non-owning. */
        std::vector<Motion *> children;
        /** Length of the branch from here to the goal root; +infinity in a detached subtree. */
        double cost{std::numeric_limits<double>::infinity()};
        /** Length of the edge to the parent. */
        double incCost{0.0};
        /** Whether this is a root at a goal state. */
        bool goalRoot{false};
        /** Position in DRRTstar::motions_. */
        std::size_t index{0};
        /** The call (DRRTstar::epoch_) that added the node. */
        std::uint64_t created{0};
        /** The call in which the state and the edge to the parent (for a root: the state) were found valid. */
        std::uint64_t checked{0};
        /** The call in which the state was found valid. */
        std::uint64_t stateChecked{0};
        /** The call in which the state was found invalid (the node is deleted at the next safe point). */
        std::uint64_t invalid{0};
        /** The call in which the node went from detached to attached. */
        std::uint64_t reattached{0};
        /** Scratch marks of traversals (DRRTstar::stamp_). */
        std::uint64_t visited{0};
        std::uint64_t used{0};

    private:
        ompl::base::SpaceInformation *si_;
    };

    /** \brief An entry of the propagation heap of propagate(). */
    struct Candidate
    {
        /** The node's cost when it was pushed. */
        double key;
        Motion *motion;
        /** Whether the node rewires its attached neighbours (RRT*) besides adopting detached ones. */
        bool rewire;
    };

    /** \brief The heap order of propagate(): cheapest first. */
    static bool candidateGreater(const Candidate &a, const Candidate &b);

    /** \brief Outcome of verifyBranch(). */
    enum class BranchCheck
    {
        VALID,
        INVALID,
        INTERRUPTED
    };

    /** \brief What one solve() or replan() call searches for. */
    struct Search
    {
        /** The start nodes (solve()) or the replanning configuration's node (replan()). Non-owning. */
        std::vector<Motion *> targets;
        /** The blocked stretch of the request (local sampling), or null. */
        std::shared_ptr<ompl::geometric::PathGeometric> stretch;
        double stretchLength{0.0};
        double localRadius{0.0};
        /** The cheapest verified branch so far: its target, its states and its cost (initially the bound). */
        Motion *best{nullptr};
        std::shared_ptr<ompl::geometric::PathGeometric> bestPath;
        double bestCost{std::numeric_limits<double>::infinity()};
        /** Old nodes on the branch of \e bestPath, and the Motion::used mark they carry. */
        std::size_t bestReused{0};
        std::uint64_t bestMark{0};
        /** Whether this is solve() (intermediate solutions, the objective's threshold). */
        bool solving{false};
        /** Informed sampler of the current bound (null: rejection), allocated once per call. */
        std::shared_ptr<ompl::base::InformedSampler> informed;
        bool informedTried{false};
        /** Scratch node and states of the call (owned by run()). */
        Motion *query{nullptr};
        ompl::base::State *centre{nullptr};
        ompl::base::State *extended{nullptr};
    };

    /** \brief Throws ompl_replan::Exception for a malformed request or a missing problem definition. */
    void validateRequest(const ReplanRequest &request) const;

    /** \brief Starts a solve() or replan() call: a new epoch, zeroed counters. */
    void beginCall();

    /** \brief The goal of the problem definition; throws ompl_replan::Exception when it cannot be sampled. */
    ompl::base::GoalSampleableRegion *sampleableGoal() const;

    /** \brief Frees the tree when the problem's goal is not the one it is rooted at. */
    void syncGoal();

    /** \brief Computes the RRT* neighbourhood constants (k_rrt, r_rrt). */
    void calculateRewiringLowerBounds();

    /** \brief Checks the roots, then adds roots from the goal when there are none; false when no valid goal state
        was found. */
    bool ensureRoots(const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief The RRT* neighbourhood of \e motion (which may be outside the tree). */
    void getNeighbors(Motion *motion, std::vector<Motion *> &neighbors) const;

    /** \brief The nearest attached node to \e motion's state, or null. */
    Motion *nearestAttached(Motion *motion) const;

    /** \brief A new node at a copy of \e state: a goal root, or under \e parent (null: a detached root). */
    Motion *addMotion(const ompl::base::State *state, Motion *parent, bool goalRoot = false);

    /** \brief Hangs \e child (and its subtree) under \e parent, updating the subtree's costs. */
    void setParent(Motion *child, Motion *parent, double incCost);

    /** \brief Removes \e child from its parent's children; it becomes a detached root (subtree costs infinite). */
    void detach(Motion *child);

    /** \brief Sets the costs of the subtree under \e top from \e top's parent down. */
    void updateSubtreeCosts(Motion *top);

    /** \brief Whether the state of \e motion is valid on this call's snapshot (cached; an invalid one is marked
        for deletion). */
    bool stateValid(Motion *motion);

    /** \brief Whether \e child -> \e parent is a valid edge on this call's snapshot (the child's state included). */
    bool edgeValid(Motion *child, Motion *parent);

    /** \brief Deletes the nodes marked invalid; their children become detached roots to reconnect. */
    void flushRemovals();

    /** \brief Deletes \e doomed (the children of deleted nodes become detached roots); returns how many went. */
    std::size_t removeMotions(const std::vector<Motion *> &doomed);

    /** \brief Hangs the detached \e orphan (and its subtree) under the cheapest attached neighbour it reaches
        with a valid edge, trying at most \e attempts of them; false when none. */
    bool tryAttach(Motion *orphan, unsigned int attempts, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Reconnects the detached subtrees waiting for it (pendingReconnect_) around their roots, then lets
        the re-attached nodes adopt their detached neighbours. */
    void reconnect(const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Runs rewireAround() from the nodes in \e heap, cheapest first, and from every node adopted on the
        way (which only adopts in turn: its neighbours' costs are improved later by the samples that land there). */
    void propagate(std::vector<Candidate> &heap, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Rewiring through the attached node \e x: with \e rewire, the attached neighbours that get cheaper
        through it go under it (RRT*); up to a few detached neighbours are adopted and pushed onto \e heap.
        \e known: \e x's neighbourhood when already computed. */
    void rewireAround(Motion *x, std::vector<Candidate> &heap, const ompl::base::PlannerTerminationCondition &ptc,
                      bool rewire, const std::vector<Motion *> *known = nullptr);

    /** \brief Adds a node at \e state (valid) under the cheapest valid attached neighbour, else under
        \e fallback (whose edge from \e state is valid; may be null); null when neither. Then rewires. */
    Motion *insertState(const ompl::base::State *state, Motion *fallback,
                        const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Adds a target node at \e state (valid): attached if possible, else under a detached neighbour, else a
        detached root; an existing node at exactly that state is reused. */
    Motion *insertTarget(const ompl::base::State *state, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Re-checks the edges near the request's obstructed edges and cuts the invalid ones. */
    void invalidate(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Checks every edge of the branch from \e leaf not yet checked in this call; an invalid one is cut. */
    BranchCheck verifyBranch(Motion *leaf, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief One RRT* iteration of \e search. */
    void iterate(Search &search, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Draws a sample for \e search into \e state; false when none was found. */
    bool sample(Search &search, ompl::base::State *state);

    /** \brief Lower bound on the length of a branch through \e state from one of \e targets. */
    double heuristic(const ompl::base::State *state, const std::vector<Motion *> &targets) const;

    /** \brief The RRT* loop of a call: grows, repairs and improves until \e ptc or the improvement limit. */
    void run(Search &search, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Records the branch of \e target as the best of \e search. */
    void recordBest(Search &search, Motion *target);

    /** \brief The branch from \e leaf to its root as a path. */
    std::shared_ptr<ompl::geometric::PathGeometric> branchPath(const Motion *leaf) const;

    /** \brief Old nodes used by the result of \e search: on its branch or re-attached during the call. */
    std::size_t countReused(const Search &search) const;

    /** \brief Deletes every detached node (keep_detached off). */
    void dropDetached();

    /** \brief Takes the start states the problem definition has not given yet, and inserts a target node for
        each valid start state that has none. */
    void collectStarts(const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief The informed sampler of \e search (null: rejection sampling only). */
    std::shared_ptr<ompl::base::InformedSampler> allocInformedSampler(const Search &search) const;

    /** \brief Frees every node. */
    void freeTree();

    /** \brief Frees the stored start states. */
    void freeStarts();

    /** \brief The nodes; owns them. */
    std::vector<std::unique_ptr<Motion>> motions_;

    /** \brief The goal roots. Non-owning. */
    std::vector<Motion *> roots_;

    /** \brief Nodes marked invalid, to delete at the next safe point. Non-owning. */
    std::vector<Motion *> pendingRemoval_;

    /** \brief Detached roots to reconnect at the next safe point. Non-owning. */
    std::vector<Motion *> pendingReconnect_;

    /** \brief Nearest-neighbour structure over motions_. Owns the deleted nodes until it releases them. */
    std::shared_ptr<DeferredRemovalNearestNeighbors<Motion *>> nn_;

    /** \brief Uniform sampler of the space. */
    ompl::base::StateSamplerPtr sampler_;

    /** \brief The path-length objective of the tree's costs. */
    ompl::base::OptimizationObjectivePtr opt_;

    /** \brief The goal the tree is rooted at. */
    ompl::base::GoalPtr treeGoal_;

    /** \brief Start states taken from the problem definition \e startsFrom_ (owned), and their nodes (null when
        not in the tree). */
    std::vector<ompl::base::State *> startStates_;
    std::vector<Motion *> startNodes_;
    const ompl::base::ProblemDefinition *startsFrom_{nullptr};

    /** \brief The replanning configuration's node of the last replan() (null if deleted since). Non-owning. */
    Motion *lastTarget_{nullptr};

    double maxDistance_{0.0};
    double goalBias_{0.05};
    double rewireFactor_{1.1};
    bool useKNearest_{true};
    double localBias_{0.5};
    double localRadius_{1.0};
    double recheckRadius_{1.0};
    unsigned int improvementIterations_{0};
    bool simplify_{false};
    bool keepDetached_{true};

    /** \brief RRT* neighbourhood constants. */
    double k_rrt_{0.0};
    double r_rrt_{0.0};

    /** \brief Longest edge in the tree (an upper bound). */
    double maxEdgeLength_{0.0};

    /** \brief Number of the current call; the Motion epochs refer to it. */
    std::uint64_t epoch_{0};

    /** \brief Mark of the current traversal (Motion::visited, Motion::used). */
    std::uint64_t stamp_{0};

    /** \brief Counters of the current call. */
    std::size_t callAdded_{0};
    std::size_t callRemoved_{0};
    std::size_t callIterations_{0};

    ompl::RNG rng_;

    /** \brief Read by progress properties from other threads. */
    std::atomic<std::size_t> treeSize_{0};
    std::atomic<std::size_t> replans_{0};
    std::atomic<std::size_t> iterations_{0};
    std::atomic<double> bestCost_{std::numeric_limits<double>::infinity()};
};
}  // namespace ompl_replan::planners

#endif
