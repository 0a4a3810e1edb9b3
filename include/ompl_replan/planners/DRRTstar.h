// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_DRRTSTAR_
#define OMPL_REPLAN_PLANNERS_DRRTSTAR_

#include "ompl_replan/planners/IntermediatePaths.h"
#include "ompl_replan/planners/drrt/GoalRootedTree.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace ompl::geometric
{
class RRTConnect;
}

namespace ompl_replan::planners
{
class TerminationWatch;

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
      a moving obstacle comes back when it leaves. Detached subtrees from earlier calls are retried in turn, each call
   going on where the last one stopped;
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
      on branches that are known to be cut. Each verified branch cheaper than the last goes to the problem
      definition's intermediate-solution callback at once (IntermediatePaths), the first as soon as it is found;
   6. optionally shortcuts the path with ompl::geometric::PathSimplifier (\e simplify) in what is left of the
      termination condition, keeping the shortcut path only if it is shorter and passes a full re-check.

   With \e improvement_iterations 0 (the default) the improvement goes on until the termination condition, as in
   the reference implementation (98 % of the budget) and in ompl::geometric::RRTstar; a straight path to the goal
   ends it at once. The termination condition is checked before every collision check. The tree is kept between
   calls and exported by getPlannerData(): edges from child to parent (the direction of travel) weighted with
   their lengths, goal roots as goal vertices, the starts and the last replanning configuration as start
   vertices, detached nodes tagged DETACHED_VERTEX_TAG. ReplanStatistics: \e nodesReused counts the nodes from
   earlier calls on the returned branch or re-attached during the call (0 when the path returned is the one of
   \e connect_first, not grafted), \e nodesRemoved the nodes deleted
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
   - \e connect_first (unsigned, default 1000; 0 as the reference): in an obstructed replan(), before step 1, a
     bidirectional search (ompl::geometric::RRTConnect with the tree's range) from the configuration to the goal,
     of at most this many iterations. Its path is reported at once, and grafted into the tree after step 3 as a
     branch of new nodes when it is shorter than the configuration's branch; the repair and the RRT* iterations
     then improve on it. Without it the robot waits for the repair of the tree: 2.6 to 7 times as long as
     planning from scratch under the measured budget (docs/benchmarks.md).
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
    rewiring around new obstacles. The tree, its bookkeeping and the parameters \e range, \e goal_bias and
    \e simplify are GoalRootedTree's. */
class DRRTstar : public GoalRootedTree
{
public:
    /** \brief The tag of detached nodes in getPlannerData() (attached nodes have tag 0). */
    static constexpr int DETACHED_VERTEX_TAG = 1;

    explicit DRRTstar(const ompl::base::SpaceInformationPtr &si);
    ~DRRTstar() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;

    ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) override;

    void setup() override;

    /** \brief The tree as described in the class documentation; properties "tree size INTEGER", "detached nodes
        INTEGER", "replans INTEGER", "iterations INTEGER" and "best cost REAL". The vertices point into the
        planner's memory until the next call or clear(). */
    void getPlannerData(ompl::base::PlannerData &data) const override;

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

    /** \brief Iterations of the bidirectional search that looks for a first path in an obstructed replan() before
        the tree is repaired (0: none, as the reference). */
    void setConnectFirst(unsigned int iterations)
    {
        connectFirst_ = iterations;
    }
    unsigned int getConnectFirst() const
    {
        return connectFirst_;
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

    /** \brief Cost of the last path found (+infinity before the first). */
    double getBestCost() const
    {
        return bestCost_.load();
    }

protected:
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
        /** Whether this is solve() (the objective's threshold). */
        bool solving{false};
        /** Where each better branch goes as soon as it is verified (owned by the caller), and the configuration
            its path must start at exactly (null in solve()). */
        IntermediatePaths *reports{nullptr};
        const ompl::base::State *configuration{nullptr};
        /** Informed sampler of the current bound (null: rejection), allocated once per call. */
        std::shared_ptr<ompl::base::InformedSampler> informed;
        bool informedTried{false};
        /** Scratch node and states of the call (owned by run()). */
        Motion *query{nullptr};
        ompl::base::State *centre{nullptr};
        ompl::base::State *extended{nullptr};
    };

    /** \brief Starts a call: besides GoalRootedTree's, forgets the pending removals and reconnections. */
    void beginCall() override;

    /** \brief Computes the RRT* neighbourhood constants (k_rrt, r_rrt). */
    void calculateRewiringLowerBounds();

    /** \brief Checks the roots, then adds roots from the goal when there are none; false when no valid goal state
        was found. */
    bool ensureRoots(const ompl::base::PlannerTerminationCondition &ptc) override;

    /** \brief The RRT* neighbourhood of \e motion (which may be outside the tree). */
    void getNeighbors(Motion *motion, std::vector<Motion *> &neighbors) const;

    /** \brief The nearest attached node to \e motion's state, or null (also when \e ptc ends the search). */
    Motion *nearestAttached(Motion *motion, const ompl::base::PlannerTerminationCondition &ptc) const;

    /** \brief A new node at a copy of \e state under \e parent (null: a detached root). */
    Motion *addMotion(const ompl::base::State *state, Motion *parent);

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
        the re-attached nodes adopt their detached neighbours. With \e first, only the subtree holding it (when it
        waits): the others wait for the next safe point. Those the termination condition leaves wait too. */
    void reconnect(const ompl::base::PlannerTerminationCondition &ptc, const Motion *first = nullptr);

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

    /** \brief Checks the node's state and its edge to the parent; an invalid edge is cut (detached), an invalid
        state deleted at the next safe point. */
    bool checkOrCut(Motion *motion) override;

    /** \brief One RRT* iteration of \e search. */
    void iterate(Search &search, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Draws a sample for \e search into \e state; false when none was found. */
    bool sample(Search &search, ompl::base::State *state);

    /** \brief Lower bound on the length of a branch through \e state from one of \e targets. */
    double heuristic(const ompl::base::State *state, const std::vector<Motion *> &targets) const;

    /** \brief The RRT* loop of a call: grows, repairs and improves until \e ptc or the improvement limit. */
    void run(Search &search, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Records the branch of \e target (verified on this call's snapshot) as the best of \e search, and
        hands its path to the search's reports. */
    void recordBest(Search &search, Motion *target);

    /** \brief A path from \e configuration to the goal found by OMPL's RRTConnect within \e connect_first
        iterations (and \e ptc), or null. */
    std::shared_ptr<ompl::geometric::PathGeometric> connectFirst(const ompl::base::State *configuration,
                                                                 const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Hangs \e target under the states of \e path (from \e target's state to a goal state, every state and
        edge valid on this call's snapshot), added as a branch to a goal root, when \e path is shorter than
        \e target's branch. */
    void graft(const ompl::geometric::PathGeometric &path, Motion *target);

    /** \brief Old nodes used by the result of \e search: on its branch or re-attached during the call. */
    std::size_t countReused(const Search &search) const;

    /** \brief Queues every detached subtree for reconnection (the scene may have changed since it was cut off),
        once those queued before have all had their turn: a call that runs out of budget leaves the rest to the
        next. */
    void queueDetachedRoots();
    /** \brief Deletes every detached node (keep_detached off). */
    void dropDetached();

    /** \brief Takes the start states the problem definition has not given yet, and inserts a target node for
        each valid start state that has none. */
    void collectStarts(const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Frees every node (and forgets the start and target nodes). */
    void freeTree() override;

    /** \brief Frees the stored start states and forgets their nodes. */
    void freeStarts() override;

    /** \brief Nodes marked invalid, to delete at the next safe point. Non-owning. */
    std::vector<Motion *> pendingRemoval_;

    /** \brief Detached roots to reconnect at the next safe point. Non-owning. */
    std::vector<Motion *> pendingReconnect_;

    /** \brief The path-length objective of the tree's costs. */
    ompl::base::OptimizationObjectivePtr opt_;

    /** \brief The nodes of startStates_ (null when not in the tree). */
    std::vector<Motion *> startNodes_;

    /** \brief The replanning configuration's node of the last replan() (null if deleted since). Non-owning. */
    Motion *lastTarget_{nullptr};

    double rewireFactor_{1.1};
    bool useKNearest_{true};
    double localBias_{0.5};
    double localRadius_{1.0};
    double recheckRadius_{1.0};
    unsigned int improvementIterations_{0};
    bool keepDetached_{true};
    unsigned int connectFirst_{1000};
    /** \brief The bidirectional search of connectFirst() (OMPL's RRTConnect), made at its first use. */
    std::shared_ptr<ompl::geometric::RRTConnect> connector_;

    /** \brief RRT* neighbourhood constants. */
    double k_rrt_{0.0};
    double r_rrt_{0.0};

    /** \brief Where the current call is, for the report of a long stretch without a termination check (null
        outside replan()). */
    TerminationWatch *watch_{nullptr};

    /** \brief Read by a progress property from other threads. */
    std::atomic<double> bestCost_{std::numeric_limits<double>::infinity()};
};
}  // namespace ompl_replan::planners

#endif
