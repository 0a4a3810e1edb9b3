// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_MARS_
#define OMPL_REPLAN_PLANNERS_MARS_

#include "ompl_replan/planners/Replanner.h"
#include "ompl_replan/planners/mars/ConnectionSearch.h"
#include "ompl_replan/planners/mars/Graph.h"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace ompl_replan::planners
{
OMPL_CLASS_FORWARD(MARS);

/**
   @anchor gMARS
   @par Short description
   MARS (Multi-pAth Replanning Strategy) keeps, besides the current path, a few alternative paths from the start
   to the goal, computed when the problem is first solved, and merges all of them into one graph whose nodes are
   the paths' waypoints and whose edges cache their length and what is known of their validity. When the current
   path is obstructed, and on every call under the CONTINUOUS trigger (its default), it looks for a cheaper route
   in two ways:

   - <em>Lazy graph search.</em> Dijkstra from the goal nodes over the cached costs gives an optimistic route from
     the replanning configuration; only the nodes and edges of that route that this call has not checked yet are
     checked (si->isValid(), si->checkMotion()), in order; a failing one is marked invalid on the request's
     snapshot and the search runs again. Edges the request reports obstructed are known invalid without a check.
   - <em>Path switching by informed sub-searches.</em> From the replanning configuration and the nodes of the
     current path up to the first obstructed edge (all its nodes when it is free), MARS connects to other nodes
     of the graph: those of the alternative paths, of earlier connections, and of the current path beyond the
     obstruction. A pair (s, n) is tried only when g(s) + d(s, n) + h(n) is below the best known cost, with g the
     cost along the current path to s and h the optimistic cost-to-go of n; the connection may then cost at most
     best - g(s) - h(n). It is tried first as a straight motion, then, in later passes, by a bidirectional RRT
     (mars::ConnectionSearch) whose samples and nodes are confined to the informed set of that bound (direct
     ellipsoidal sampling with ompl::base::PathLengthDirectInfSampler in R^n, SE(2), SE(3), rejection sampling
     otherwise), with an iteration cap that doubles with every pass. A connection found is added to the graph
     (for later calls too) and the lazy graph search runs again with the new bound.

   The loop runs while the termination condition allows and some pair can still improve the best cost (anytime:
   the bound shrinks with every improvement), and the best route found is returned. Every edge of a returned
   path has been checked with si->checkMotion() during the call, so on the snapshot the request cites.

   The alternative paths are planned with the inner planner (any OMPL geometric planner by name, then shortcut
   with ompl::geometric::PathSimplifier) on a copy of the SpaceInformation where states closer than a separation
   r to the interior of the paths already kept are invalid (the neighbourhoods of the start and the goal, 1.5 r
   wide, stay free), so each alternative runs at least about r away from the others; an alternative more than
   half of which still runs within r / 2 of a stored path is rejected, and when none is found, r is halved
   (twice). The alternatives and every connection persist across calls; stale validity is dropped when the
   snapshot revision changes (only "invalid on this revision" is trusted across calls); nodes left without use
   (dead ends, redundant splits of an edge, connection nodes no call has needed for 200 calls) are pruned, and
   blocked straight motions between nodes are remembered per revision without becoming edges.
   ReplanStatistics::nodesReused counts the nodes from earlier calls that a call connected to, checked on a
   route or returned.

   MARS minimises path length (the metric of the request's edge costs and of ompl::base::SpaceInformation::
   distance()), and assumes that motion validity is symmetric, as OMPL's geometric planners do. It works on any
   SpaceInformation.

   Differences from the reference implementation (OpenMORE, replanners_lib MARS.cpp): the time-management rules
   of the reference (stop at 0.7 of the mean cycle time, 85 % of the remaining time for the solver, a final 20 ms
   search) need a deadline, while replan() only gets a termination condition (a time or a work budget); MARS
   shares the budget by iteration caps that double per pass instead. Candidate pairs are ordered by their lower
   bound on the total cost rather than by the utopia distance alone, and the graph is undirected. The budget
   sign bug of the reference (MARS.cpp:2182) has no counterpart here.

   Each route verified during a call that is shorter than the last goes to the problem definition's
   intermediate-solution callback at once (IntermediatePaths).

   @par Parameters
   - \e inner_planner (string, default "RRTConnect"): planner of the initial and alternative paths, by name
     (geometricPlannerNames()). It is asked for a first solution only (infinite cost threshold).
   - \e n_other_paths (unsigned, default 2): alternative paths kept besides the initial one (OpenMORE benchmarks:
     2 in 3, 12 and 18 DoF, 3 in 6 DoF).
   - \e full_net_search (bool, default true): search the whole graph for an existing cheaper route before any
     connection is attempted (reference default). When false, the graph is searched only after a connection.
   - \e reverse_start_nodes (bool, default false): try the start nodes from the last one before the obstruction
     back to the replanning configuration (the OpenMORE benchmark setting) instead of the other way round.
   - \e connection_iterations (unsigned, default 100): iteration cap of the first informed sub-search of a pair;
     doubled with every pass, up to 64 times this value.
   - \e range (double, default 0: 0.2 x the space's maximum extent, as OMPL's SelfConfig): the longest motion the
     sub-search adds in one step.
   - \e alternative_separation (double, default 0: 0.1 x the shorter of the space's maximum extent and the
     initial path): the separation r above.
   - \e alternative_time (double, default 1 s): the most wall time one alternative path may take (besides the
     solve() termination condition).
   - \e min_improvement (double, default 0): on a free current path, NEW_PATH only for a path cheaper by at
     least this fraction of its cost (the graph keeps improving in between); 0 returns any cheaper path.
   - \e simplify (bool, default true): shortcut the initial path, the alternatives and every connection.
   - \e continuous (bool, default true): CONTINUOUS trigger (MARS is an anytime replanner), ON_OBSTRUCTION when
     false.

   solve() plans the initial path and the alternatives, and returns the shortest route of the graph; a repeated
   solve() adds missing alternatives and then improves the route by path switching from the start while its
   termination condition allows.

   Every step of replan() evaluates the termination condition within a few milliseconds. A call that goes more
   than 5 ms without evaluating it says so (OMPL_WARN): how long, between which of its phases, and what its thread
   got meanwhile (user and system CPU time, page faults, preemptions: a thread that waited for a core shows less
   CPU time than wall time).

   @par External documentation
   C. Tonola, M. Faroni, M. Beschi, N. Pedrocchi, "Anytime Informed Multi-Path Replanning Strategy for Complex
   Environments", IEEE Access 11:4105-4116, 2023.
   DOI: <a href="https://doi.org/10.1109/ACCESS.2023.3235652">10.1109/ACCESS.2023.3235652</a>.
   Precursor: C. Tonola, M. Faroni, N. Pedrocchi, M. Beschi, "Anytime informed path re-planning and optimization
   for robots in changing environments", IROS 2021, <a href="https://arxiv.org/abs/2103.13245">arXiv:2103.13245</a>.
*/

/** \brief Multi-pAth Replanning Strategy: anytime replanning over a graph of alternative paths, with lazy
    checks and informed sub-searches. */
class MARS : public Replanner
{
public:
    explicit MARS(const ompl::base::SpaceInformationPtr &si);
    ~MARS() override;

    using ompl::base::Planner::solve;  // solve(seconds), as on any OMPL planner
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;

    ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) override;

    void setup() override;

    /** \brief Frees the graph, the alternative paths and the counters. */
    void clear() override;

    /** \brief A new problem definition (another pointer) drops the graph, which belongs to the old goal. */
    void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;

    /** \brief The graph: a vertex per node (tag 1 on the initial path, 2 + k on alternative k, 0 otherwise), the
        start and the last replanning configuration as start vertices, the goal nodes as goal vertices, and both
        directions of every edge not known to be blocked, weighted by length. Vertices point into the graph until
        the next call. Properties: "graph nodes INTEGER", "graph edges INTEGER", "alternative paths INTEGER",
        "replans INTEGER", "sub searches INTEGER", "best cost REAL". */
    void getPlannerData(ompl::base::PlannerData &data) const override;

    void setInnerPlanner(const std::string &plannerName);
    const std::string &getInnerPlannerName() const
    {
        return innerName_;
    }

    void setNumOtherPaths(unsigned int count)
    {
        numOtherPaths_ = count;
    }
    unsigned int getNumOtherPaths() const
    {
        return numOtherPaths_;
    }

    void setFullNetSearch(bool full)
    {
        fullNetSearch_ = full;
    }
    bool getFullNetSearch() const
    {
        return fullNetSearch_;
    }

    void setReverseStartNodes(bool reverse)
    {
        reverseStartNodes_ = reverse;
    }
    bool getReverseStartNodes() const
    {
        return reverseStartNodes_;
    }

    void setConnectionIterations(unsigned int iterations);
    unsigned int getConnectionIterations() const
    {
        return connectionIterations_;
    }

    void setRange(double range);
    double getRange() const
    {
        return range_;
    }

    void setAlternativeSeparation(double separation);
    double getAlternativeSeparation() const
    {
        return separation_;
    }

    void setAlternativeTime(double seconds);
    double getAlternativeTime() const
    {
        return alternativeTime_;
    }

    void setMinImprovement(double fraction);
    double getMinImprovement() const
    {
        return minImprovement_;
    }

    /** \brief The initial path as stored in the graph (empty before solve()). */
    std::shared_ptr<ompl::geometric::PathGeometric> getInitialPath() const;
    /** \brief The alternative paths as stored in the graph. */
    std::vector<std::shared_ptr<ompl::geometric::PathGeometric>> getAlternativePaths() const;

    std::size_t numGraphNodes() const
    {
        return graph_->numNodes();
    }
    std::size_t numGraphEdges() const
    {
        return graph_->numEdges();
    }
    /** \brief Informed sub-searches run since construction or the last clear(). */
    std::size_t numSubSearches() const
    {
        return subSearches_.load();
    }

protected:
    using Id = mars::Graph::Id;
    struct Call;

    /** \brief Starts a solve() or replan() call on the scene \e key. */
    void beginCall(const mars::CheckKey &key);

    /** \brief Plans (and shortcuts) the initial path from \e start with the inner planner. */
    ompl::base::PlannerStatus planInitialPath(const ompl::base::State *start,
                                              const ompl::base::PlannerTerminationCondition &ptc,
                                              ompl::geometric::PathGeometric &path) const;

    /** \brief Plans one more alternative path, kept apart from the stored ones; true when one was added. */
    bool planAlternative(const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Adds \e path (valid, checked in this call) to the graph as a stored path; its first and last states
        become \e first and \e last when given. */
    std::vector<Id> insertPath(const ompl::geometric::PathGeometric &path, Id first, Id last);

    /** \brief Lazy search of the graph for a route from the call's configuration cheaper than the best known;
        true when one was found (it becomes the best). */
    bool searchGraph(Call &call, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Path switching: connections from the start nodes to the other nodes, in passes, while
        \e maxPass and \e ptc allow and some pair can still improve the best cost. */
    void improve(Call &call, unsigned int maxPass, const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief One connection attempt from \e from to \e to, costing less than \e allowed: a straight motion when
        \e iterations is 0, else an informed sub-search. A connection found is added to the graph. */
    bool connect(Call &call, Id from, Id to, double allowed, unsigned int iterations,
                 const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Removes nodes no route can need (dead ends, redundant splits); returns how many. */
    std::size_t prune();

    /** \brief A goal node exists (one is sampled from the goal when needed); false when none can be had. */
    bool ensureGoalNode();

    /** \brief Hands the call's best route to its reports (IntermediatePaths), when one listens. */
    void reportBest(Call &call) const;

    /** \brief The states of \e route as a path. */
    std::shared_ptr<ompl::geometric::PathGeometric> routePath(const std::vector<Id> &route) const;

    /** \brief Drops the graph and the stored paths. */
    void freeGraph();

    std::string innerName_{"RRTConnect"};
    unsigned int numOtherPaths_{2};
    bool fullNetSearch_{true};
    bool reverseStartNodes_{false};
    unsigned int connectionIterations_{100};
    double range_{0.0};
    double separation_{0.0};
    double alternativeTime_{1.0};
    double minImprovement_{0.0};

    std::unique_ptr<mars::Graph> graph_;
    std::unique_ptr<mars::ConnectionSearch> search_;
    /** \brief Node ids of the initial path and of the alternative paths. */
    std::vector<Id> initialPath_;
    std::vector<std::vector<Id>> alternatives_;
    Id startNode_{mars::Graph::NONE};
    Id lastConfiguration_{mars::Graph::NONE};
    /** \brief Straight motions between two nodes found blocked, with the scene they were checked on (they are
        not kept as edges, which searches would otherwise try again on every new scene). */
    std::unordered_map<std::uint64_t, mars::CheckKey> blockedStraight_;

    /** \brief Calls so far (solve() and replan()); solve() calls also number their own scenes. */
    std::uint64_t calls_{0};
    std::uint64_t solveScenes_{0};

    /** \brief Read by progress properties from other threads. */
    std::atomic<std::size_t> subSearches_{0};
    std::atomic<std::size_t> graphNodes_{0};
    std::atomic<double> bestCost_;
};
}  // namespace ompl_replan::planners

#endif
