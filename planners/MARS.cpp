// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/MARS.h"

#include "TerminationWatch.h"
#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/GeometricPlanners.h"
#include "ompl_replan/planners/IntermediatePaths.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/tools/config/SelfConfig.h>
#include <ompl/util/String.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <utility>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::planners
{
namespace
{
using mars::Graph;
using mars::RouteCheck;
using mars::Validity;

constexpr double INF = std::numeric_limits<double>::infinity();
constexpr Graph::Id NONE = Graph::NONE;
// A route must be cheaper than the best known by this fraction (at least this much in absolute terms) to count
// as an improvement: the request's edge costs and the graph's lengths are summed in different orders.
constexpr double IMPROVEMENT_TOLERANCE = 1e-6;
// Request states closer than this fraction of the space's extent to a node are that node.
constexpr double MATCH_TOLERANCE = 1e-9;
// A node whose two neighbours are this close (relatively) to the straight line through it splits an edge.
constexpr double COLLINEAR_TOLERANCE = 1e-9;
// Nodes of connections that no call has used or had on its current path for this many calls are dropped.
constexpr std::uint64_t MAX_IDLE_CALLS = 200;
// The iteration cap of a pair's sub-search doubles with every pass up to this many times.
constexpr unsigned int MAX_DOUBLINGS = 6;
constexpr unsigned int UNLIMITED_PASSES = std::numeric_limits<unsigned int>::max();
// A replan() that goes longer than this without evaluating its termination condition says where (s): it could
// return that much after its budget.
constexpr double MAX_CHECK_GAP = 0.005;

bool cheaper(double cost, double best)
{
    if (!(cost < INF))
        return false;
    if (!(best < INF))
        return true;
    return cost < best - IMPROVEMENT_TOLERANCE * std::max(1.0, best);
}

/** Key of an ordered pair of node ids ... */
std::uint64_t pairKey(Graph::Id a, Graph::Id b)
{
    return (static_cast<std::uint64_t>(a) << 32U) ^ static_cast<std::uint64_t>(b);
}

/** ... and of an unordered one. */
std::uint64_t edgeKey(Graph::Id a, Graph::Id b)
{
    return pairKey(std::min(a, b), std::max(a, b));
}

// The cache of blocked straight motions is dropped when it grows past this size.
constexpr std::size_t MAX_BLOCKED_STRAIGHT = 1U << 16U;

}  // namespace

/** What one solve() or replan() call works with. */
struct MARS::Call
{
    /** The replanning configuration (the start, in solve()). */
    Id from{NONE};
    /** The current path as graph nodes, and the cost along it to each of them. */
    std::vector<Id> current;
    std::vector<double> prefix;
    /** Path switching starts from current[0 .. startNodes - 1]. */
    std::size_t startNodes{1};
    /** The best verified route (empty: none better than the current path) and its cost. */
    double best{INF};
    std::vector<Id> bestRoute;
    /** Optimistic cost-to-go of every node, valid for graph version costToGoVersion. */
    std::vector<double> costToGo;
    std::vector<Id> next;
    std::uint64_t costToGoVersion{std::numeric_limits<std::uint64_t>::max()};
    /** Pairs tried, with the pass after the last try. */
    std::unordered_map<std::uint64_t, unsigned int> tried;
    std::size_t checks{0};
    std::size_t iterations{0};
    std::size_t nodesAdded{0};
    /** Where the call is, for the report of a long stretch without a termination check (may be null). */
    TerminationWatch *watch{nullptr};
    /** Where each better verified route goes at once (may be null), as a path that starts exactly at
        \e configuration. */
    IntermediatePaths *reports{nullptr};
    const ob::State *configuration{nullptr};

    void refresh(const Graph &graph)
    {
        if (costToGoVersion != graph.version())
        {
            graph.costToGo(costToGo, next);
            costToGoVersion = graph.version();
        }
    }
};

MARS::MARS(const ob::SpaceInformationPtr &si) : Replanner(si, "MARS"), bestCost_(INF)
{
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = false;
    specs_.optimizingPaths = true;
    specs_.canReportIntermediateSolutions = true;  // each better verified route (IntermediatePaths)
    setTrigger(ReplanTrigger::CONTINUOUS);

    graph_ = std::make_unique<mars::Graph>(si_);

    declareParam<std::string>("inner_planner", this, &MARS::setInnerPlanner, &MARS::getInnerPlannerName);
    declareParam<unsigned int>("n_other_paths", this, &MARS::setNumOtherPaths, &MARS::getNumOtherPaths, "0:1:10");
    declareParam<bool>("full_net_search", this, &MARS::setFullNetSearch, &MARS::getFullNetSearch, "0,1");
    declareParam<bool>("reverse_start_nodes", this, &MARS::setReverseStartNodes, &MARS::getReverseStartNodes, "0,1");
    declareParam<unsigned int>("connection_iterations", this, &MARS::setConnectionIterations,
                               &MARS::getConnectionIterations, "1:10:10000");
    declareParam<double>("range", this, &MARS::setRange, &MARS::getRange, "0.:1.:10000.");
    declareParam<double>("alternative_separation", this, &MARS::setAlternativeSeparation,
                         &MARS::getAlternativeSeparation, "0.:0.01:10.");
    declareParam<double>("alternative_time", this, &MARS::setAlternativeTime, &MARS::getAlternativeTime, "0.:0.1:60.");
    declareParam<double>("min_improvement", this, &MARS::setMinImprovement, &MARS::getMinImprovement, "0.:0.01:1.");
    declareParam<bool>("simplify", this, &MARS::setSimplify, &MARS::getSimplify, "0,1");
    declareParam<bool>("continuous", this, &MARS::setContinuous, &MARS::getContinuous, "0,1");

    addPlannerProgressProperty("best cost REAL", [this] { return ompl::toString(bestCost_.load()); });
    addPlannerProgressProperty("graph nodes INTEGER", [this] { return std::to_string(graphNodes_.load()); });
}

MARS::~MARS() = default;

void MARS::setInnerPlanner(const std::string &plannerName)
{
    allocateGeometricPlanner(plannerName, si_);  // throws, listing the known names, for an unknown one
    innerName_ = plannerName;
}

void MARS::setConnectionIterations(unsigned int iterations)
{
    if (iterations == 0)
        throw Exception(getName(), "connection_iterations must be positive");
    connectionIterations_ = iterations;
}

void MARS::setRange(double range)
{
    if (!(range >= 0.0))
        throw Exception(getName(), "range must not be negative (got " + ompl::toString(range) + ")");
    range_ = range;
    if (search_ && range_ > 0.0)
        search_->setRange(range_);
}

void MARS::setAlternativeSeparation(double separation)
{
    if (!(separation >= 0.0))
        throw Exception(getName(),
                        "alternative_separation must not be negative (got " + ompl::toString(separation) + ")");
    separation_ = separation;
}

void MARS::setAlternativeTime(double seconds)
{
    if (!(seconds >= 0.0))
        throw Exception(getName(), "alternative_time must not be negative (got " + ompl::toString(seconds) + ")");
    alternativeTime_ = seconds;
}

void MARS::setMinImprovement(double fraction)
{
    if (!(fraction >= 0.0 && fraction < 1.0))
        throw Exception(getName(), "min_improvement must be in [0, 1) (got " + ompl::toString(fraction) + ")");
    minImprovement_ = fraction;
}

void MARS::setup()
{
    Replanner::setup();
    ompl::tools::SelfConfig sc(si_, getName());
    sc.configurePlannerRange(range_);
    if (!search_)
        search_ = std::make_unique<mars::ConnectionSearch>(si_);
    search_->setRange(range_);
}

void MARS::freeGraph()
{
    graph_->clear();
    initialPath_.clear();
    alternatives_.clear();
    startNode_ = NONE;
    lastConfiguration_ = NONE;
    blockedStraight_.clear();
    graphNodes_ = 0;
    bestCost_ = INF;
}

void MARS::clear()
{
    Replanner::clear();
    freeGraph();
    subSearches_ = 0;
}

void MARS::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
{
    if (pdef != pdef_)
        freeGraph();
    Replanner::setProblemDefinition(pdef);
}

void MARS::beginCall(const mars::CheckKey &key)
{
    graph_->beginCall(++calls_, key);
}

bool MARS::ensureGoalNode()
{
    for (Id id = 0; id < graph_->nodeSlots(); ++id)
        if (graph_->node(id).alive && graph_->node(id).goal)
            return true;
    auto *region = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (region == nullptr || !region->canSample())
        return false;
    ob::State *state = si_->allocState();
    region->sampleGoal(state);
    const Id id = graph_->addNode(state);
    si_->freeState(state);
    graph_->markGoal(id);
    return true;
}

std::size_t MARS::prune()
{
    std::size_t removed = 0;
    bool changed = true;
    while (changed)
    {
        changed = false;
        for (Id id = 0; id < graph_->nodeSlots(); ++id)
        {
            const Graph::Node &n = graph_->node(id);
            if (!n.alive || n.goal || n.onPath || id == startNode_)
                continue;
            // A dead end, or a node no call has needed for long ...
            bool useless = n.edges.size() <= 1 || std::max(n.used, n.seen) + MAX_IDLE_CALLS < calls_;
            if (!useless && n.edges.size() == 2)
            {
                // ... or the split of an edge that is still there (an old replanning configuration).
                const Id a = graph_->edge(n.edges[0]).other(id);
                const Id b = graph_->edge(n.edges[1]).other(id);
                const Id ab = a != b ? graph_->findEdge(a, b) : NONE;
                useless = ab != NONE && graph_->edge(n.edges[0]).length + graph_->edge(n.edges[1]).length <=
                                            graph_->edge(ab).length * (1.0 + COLLINEAR_TOLERANCE) + 1e-12;
            }
            if (useless)
            {
                if (id == lastConfiguration_)
                    lastConfiguration_ = NONE;
                graph_->removeNode(id);
                ++removed;
                changed = true;
            }
        }
    }
    return removed;
}

bool MARS::searchGraph(Call &call, const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(call.watch, "graph search");
    std::vector<Id> route;
    while (true)
    {
        call.refresh(*graph_);
        if (!cheaper(call.costToGo[call.from], call.best))
            return false;
        route.clear();
        for (Id n = call.from; n != NONE && route.size() <= graph_->nodeSlots(); n = call.next[n])
            route.push_back(n);
        if (!graph_->node(route.back()).goal)
            return false;  // cannot happen: the cost-to-go is finite
        switch (graph_->checkRoute(route, ptc, call.checks))
        {
            case RouteCheck::VALID:
                call.best = graph_->routeLength(route);
                call.bestRoute = route;
                reportBest(call);
                return true;
            case RouteCheck::INTERRUPTED:
                return false;
            case RouteCheck::INVALID:
                break;  // marked; search again
        }
    }
}

bool MARS::connect(Call &call, Id from, Id to, double allowed, unsigned int iterations,
                   const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(call.watch, iterations == 0 ? "straight connection" : "sub-search");
    const ob::State *a = graph_->node(from).state;
    const ob::State *b = graph_->node(to).state;
    if (iterations == 0)
    {
        const std::uint64_t key = edgeKey(from, to);
        const auto known = blockedStraight_.find(key);
        if (known != blockedStraight_.end() && known->second == graph_->currentKey())
            return false;
        ++call.iterations;
        ++call.checks;
        if (!si_->checkMotion(a, b))
        {
            if (ptc)
                return false;  // maybe refused at the end of the budget: not known blocked
            // Not kept as an edge: a search on a later scene would try it again, optimistically.
            if (blockedStraight_.size() >= MAX_BLOCKED_STRAIGHT)
                blockedStraight_.clear();
            blockedStraight_[key] = graph_->currentKey();
            return false;
        }
        graph_->setEdgeValidity(graph_->addEdge(from, to), Validity::VALID);
        return true;
    }

    ++subSearches_;
    og::PathGeometric path(si_);
    std::size_t used = 0;
    search_->setSimplify(simplify_);  // the replanner's simplify as it is now
    const bool found = search_->connect(a, b, allowed, iterations, ptc, path, used);
    call.iterations += used;
    if (!found)
        return false;
    Id previous = from;
    for (std::size_t i = 1; i + 1 < path.getStateCount(); ++i)
    {
        const Id id = graph_->addNode(path.getState(i));
        graph_->setNodeValidity(id, Validity::VALID);
        graph_->setEdgeValidity(graph_->addEdge(previous, id), Validity::VALID);
        ++call.nodesAdded;
        previous = id;
    }
    graph_->setEdgeValidity(graph_->addEdge(previous, to), Validity::VALID);
    return true;
}

void MARS::improve(Call &call, unsigned int maxPass, const ob::PlannerTerminationCondition &ptc)
{
    struct Target
    {
        double bound;
        double distance;
        Id node;
        bool blocked;
    };
    std::vector<std::size_t> order(std::min(call.startNodes, call.current.size()));
    std::iota(order.begin(), order.end(), 0);
    if (reverseStartNodes_)
        std::reverse(order.begin(), order.end());
    std::vector<char> inPrefix;
    std::vector<Target> targets;

    for (unsigned int pass = 0; pass <= maxPass && !ptc; ++pass)
    {
        const unsigned int iterations =
            pass == 0 ? 0U : connectionIterations_ * (1U << std::min(pass - 1, MAX_DOUBLINGS));
        bool remaining = false;
        for (const std::size_t index : order)
        {
            const Id s = call.current[index];
            const double g = call.prefix[index];
            bool restart = true;
            bool startValid = true;
            while (restart && startValid && !ptc && cheaper(g, call.best))
            {
                const TerminationWatch::Phase candidatesPhase(call.watch, "candidate nodes");
                restart = false;
                call.refresh(*graph_);
                inPrefix.assign(graph_->nodeSlots(), 0);
                for (std::size_t k = 0; k <= index; ++k)
                    inPrefix[call.current[k]] = 1;

                // Candidates: nodes that can still lead to a cheaper route, by the lower bound
                // g(s) + d(s, n) + h(n); a node already joined to s by a usable edge is the search's business.
                targets.clear();
                for (Id n = 0; n < graph_->nodeSlots(); ++n)
                {
                    if (!graph_->node(n).alive || inPrefix[n] != 0 || !(call.costToGo[n] < INF))
                        continue;
                    const double d = si_->distance(graph_->node(s).state, graph_->node(n).state);
                    const double bound = g + d + call.costToGo[n];
                    if (!cheaper(bound, call.best))
                        continue;
                    const Id e = graph_->findEdge(s, n);
                    if (e != NONE && !graph_->edgeBlocked(e))
                        continue;
                    targets.push_back({bound, d, n, e != NONE});
                }
                std::sort(targets.begin(), targets.end(),
                          [](const Target &x, const Target &y)
                          { return x.bound < y.bound || (x.bound == y.bound && x.node < y.node); });
                const TerminationWatch::Phase targetsPhase(call.watch, "connection targets");

                for (const Target &t : targets)
                {
                    if (ptc)
                        break;
                    const double allowed = call.best - g - call.costToGo[t.node];
                    if (!cheaper(g + t.distance + call.costToGo[t.node], call.best) || !(t.distance < allowed))
                        continue;
                    remaining = true;
                    if (iterations == 0 && t.blocked)
                        continue;  // the straight motion is known to be blocked
                    unsigned int &tried = call.tried[pairKey(s, t.node)];
                    if (tried > pass)
                        continue;
                    tried = pass + 1;
                    if (!graph_->checkNode(s, ptc))
                    {
                        startValid = false;
                        break;
                    }
                    graph_->node(s).used = graph_->currentCall();
                    graph_->node(t.node).used = graph_->currentCall();
                    if (!graph_->checkNode(t.node, ptc))
                        continue;
                    if (connect(call, s, t.node, allowed, iterations, ptc))
                    {
                        searchGraph(call, ptc);
                        restart = true;
                        break;
                    }
                }
            }
            if (ptc)
                break;
        }
        if (!remaining)
            break;  // no pair can improve the best cost any more
    }
}

void MARS::reportBest(Call &call) const
{
    if (call.reports == nullptr || !call.reports->listening())
        return;
    // Every node and edge of the route was checked in this call (checkRoute()): what replan() could return now.
    auto path = routePath(call.bestRoute);
    if (call.configuration == nullptr || startAtConfiguration(*path, call.configuration))
        call.reports->report(*path);
}

std::shared_ptr<og::PathGeometric> MARS::routePath(const std::vector<Id> &route) const
{
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (Id id : route)
        path->append(graph_->node(id).state);
    return path;
}

ob::PlannerStatus MARS::solve(const ob::PlannerTerminationCondition &ptc)
{
    checkValidity();
    const ob::State *start = pdef_->getStartState(0);
    if (!si_->satisfiesBounds(start) || !si_->isValid(start))
    {
        OMPL_ERROR("%s: the start state is invalid", getName().c_str());
        return ob::PlannerStatus::INVALID_START;
    }
    if (dynamic_cast<const ob::GoalSampleableRegion *>(pdef_->getGoal().get()) == nullptr)
    {
        OMPL_ERROR("%s: the goal must be a sampleable region", getName().c_str());
        return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    }

    // A graph for another start is of no use.
    if (startNode_ != NONE && !si_->getStateSpace()->equalStates(graph_->node(startNode_).state, start))
        freeGraph();
    beginCall({++solveScenes_, false});

    bool fresh = false;
    if (startNode_ == NONE)
    {
        og::PathGeometric initial(si_);
        const ob::PlannerStatus status = planInitialPath(start, ptc, initial);
        if (status != ob::PlannerStatus::EXACT_SOLUTION)
            return status;
        initialPath_ = insertPath(initial, NONE, NONE);
        startNode_ = initialPath_.front();
        fresh = true;
        OMPL_DEBUG("%s: initial path of %u states, length %g", getName().c_str(), initial.getStateCount(),
                   initial.length());
    }
    // The best stored route first (a repeated solve() checks it again, the scene may have changed), so that a
    // budget spent on alternative paths does not cost the solution.
    IntermediatePaths reports(*this);
    Call call;
    call.from = startNode_;
    call.reports = &reports;
    call.configuration = start;
    searchGraph(call, ptc);
    while (alternatives_.size() < numOtherPaths_ && !ptc)
        if (!planAlternative(ptc))
            break;
    searchGraph(call, ptc);
    call.current = call.bestRoute.empty() ? std::vector<Id>{startNode_} : call.bestRoute;
    call.prefix.assign(call.current.size(), 0.0);
    for (std::size_t i = 1; i < call.current.size(); ++i)
        call.prefix[i] = call.prefix[i - 1] + graph_->routeLength({call.current[i - 1], call.current[i]});
    call.startNodes = call.bestRoute.empty() ? 1 : call.current.size() - 1;
    // A first solve() only joins the stored paths by straight motions; a repeated one keeps improving.
    improve(call, fresh ? 0 : UNLIMITED_PASSES, ptc);
    graphNodes_ = graph_->numNodes();
    if (call.bestRoute.empty())
        return ptc ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;

    bestCost_ = call.best;
    auto path = routePath(call.bestRoute);
    ob::PlannerSolution solution(path);
    solution.setPlannerName(getName());
    if (pdef_->hasOptimizationObjective())
    {
        const ob::OptimizationObjectivePtr &objective = pdef_->getOptimizationObjective();
        solution.cost_ = path->cost(objective);
        solution.optimized_ = objective->isSatisfied(solution.cost_);
    }
    pdef_->addSolutionPath(solution);
    return ob::PlannerStatus::EXACT_SOLUTION;
}

ReplanResult MARS::replan(const ReplanRequest &request, const ob::PlannerTerminationCondition &budget)
{
    // Every step below gets the watched condition; a long stretch without a check is reported however the call
    // returns.
    TerminationWatch watch(budget);
    const ob::PlannerTerminationCondition &ptc = watch.condition();
    const TerminationWatch::Ending ending(watch, getName(), MAX_CHECK_GAP);

    startReplan(request);

    ReplanResult result;
    result.status = ReplanStatus::FAILED;
    const ob::State *configuration = request.configuration();
    if (!si_->satisfiesBounds(configuration) || !si_->isValid(configuration))
    {
        OMPL_DEBUG("%s: the replanning configuration is invalid", getName().c_str());
        return result;
    }

    watch.enter("prune");
    result.statistics.nodesRemoved = prune();
    watch.enter("current path");
    if (result.statistics.nodesRemoved > 0)
        blockedStraight_.clear();  // node ids are reused
    beginCall({request.snapshotRevision, true});
    const std::uint64_t thisCall = graph_->currentCall();
    const ob::GoalPtr &goal = pdef_->getGoal();
    const og::PathGeometric &requestPath = *request.path;
    const double tolerance = MATCH_TOLERANCE * si_->getMaximumExtent();

    // The current path in the graph: its states are nodes (most already are: the waypoints of earlier paths),
    // its edges take the request's verdicts (obstructed: known invalid; free: to be checked when used).
    Call call;
    call.watch = &watch;
    std::vector<double> costs;
    for (std::size_t i = 0; i < requestPath.getStateCount(); ++i)
    {
        const ob::State *state = requestPath.getState(i);
        Id id = graph_->findNode(state, i == 0 ? 0.0 : tolerance);
        if (id == NONE)
        {
            id = graph_->addNode(state);
            ++call.nodesAdded;
        }
        graph_->node(id).seen = thisCall;
        if (!call.current.empty() && call.current.back() == id)
            continue;
        if (i > 0)
            costs.push_back(request.edgeCosts[i - 1]);
        call.current.push_back(id);
    }
    call.from = call.current.front();
    graph_->setNodeValidity(call.from, Validity::VALID);
    for (std::size_t k = 0; k + 1 < call.current.size(); ++k)
    {
        const Id e = graph_->addEdge(call.current[k], call.current[k + 1]);
        if (costs[k] == INF)
            graph_->setEdgeValidity(e, Validity::INVALID);
        else
            graph_->resetEdgeValidity(e);
    }
    // The configuration splits an edge of an earlier path: join it to that edge's other end too, so that
    // routes back along that path are known.
    if (graph_->node(call.from).created == thisCall && call.current.size() >= 2)
    {
        const Id next = call.current[1];
        const std::vector<Id> incident = graph_->node(next).edges;
        for (Id e : incident)
        {
            const Id other = graph_->edge(e).other(next);
            if (other == call.from)
                continue;
            const double viaConfiguration = si_->distance(graph_->node(other).state, configuration) +
                                            si_->distance(configuration, graph_->node(next).state);
            if (viaConfiguration <= graph_->edge(e).length * (1.0 + COLLINEAR_TOLERANCE) + 1e-12)
            {
                graph_->addEdge(call.from, other);
                break;
            }
        }
    }
    const Id last = call.current.back();
    if (goal->isSatisfied(graph_->node(last).state))
        graph_->markGoal(last);
    const bool reachesGoal = graph_->node(last).goal;
    lastConfiguration_ = call.from;
    if (!ensureGoalNode())
    {
        OMPL_ERROR("%s: no goal state to plan to", getName().c_str());
        return result;
    }

    // Start nodes of path switching: up to the first obstructed edge (all but the goal on a free path).
    const std::size_t firstBlocked =
        static_cast<std::size_t>(std::find(costs.begin(), costs.end(), INF) - costs.begin());
    const bool obstructed = firstBlocked < costs.size() || !reachesGoal;
    call.prefix.assign(call.current.size(), 0.0);
    for (std::size_t k = 0; k < costs.size(); ++k)
        call.prefix[k + 1] = call.prefix[k] + costs[k];
    if (firstBlocked < costs.size())
        call.startNodes = firstBlocked + 1;
    else
        call.startNodes = reachesGoal ? call.current.size() - 1 : call.current.size();
    const double currentCost = obstructed ? INF : request.cost();
    call.best = currentCost;
    // The first route found and each better one go out at once; on a free request only those that the call would
    // return (shorter than the current path by the least improvement).
    IntermediatePaths reports(*this);
    if (!obstructed)
        reports.setLengthBound(currentCost * (1.0 - minImprovement_));
    call.reports = &reports;
    call.configuration = configuration;

    if (call.startNodes > 0)
    {
        watch.enter("improve");
        if (fullNetSearch_)
            searchGraph(call, ptc);
        improve(call, UNLIMITED_PASSES, ptc);
    }

    // Every node and edge of the best route was checked in this call; make sure of it before returning it.
    watch.enter("verify");
    if (!call.bestRoute.empty())
    {
        bool verified = true;
        for (std::size_t i = 0; verified && i < call.bestRoute.size(); ++i)
        {
            verified = graph_->nodeVerified(call.bestRoute[i]);
            if (verified && i > 0)
            {
                const Id e = graph_->findEdge(call.bestRoute[i - 1], call.bestRoute[i]);
                verified = e != NONE && graph_->edgeVerified(e);
            }
        }
        if (!verified &&
            graph_->checkRoute(call.bestRoute, ob::plannerNonTerminatingCondition(), call.checks) != RouteCheck::VALID)
            call.bestRoute.clear();
    }

    watch.enter("result");
    for (Id id : call.bestRoute)
        graph_->node(id).used = thisCall;
    for (Id id = 0; id < graph_->nodeSlots(); ++id)
    {
        const Graph::Node &n = graph_->node(id);
        if (n.alive && n.created < thisCall && n.used == thisCall)
            ++result.statistics.nodesReused;
    }
    result.statistics.nodesAdded = call.nodesAdded;
    result.statistics.iterations = call.iterations;
    graphNodes_ = graph_->numNodes();

    if (!call.bestRoute.empty() && cheaper(call.best, currentCost) &&
        (obstructed || call.best <= currentCost * (1.0 - minImprovement_)))
    {
        bestCost_ = call.best;
        result.path = routePath(call.bestRoute);
        result.status = ReplanStatus::NEW_PATH;
        OMPL_DEBUG("%s: new path of %zu states, cost %g (was %g)", getName().c_str(), call.bestRoute.size(), call.best,
                   currentCost);
    }
    else if (!obstructed)
    {
        bestCost_ = currentCost;
        result.status = ReplanStatus::KEPT_PATH;
    }
    else
        result.status = ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED;
    return result;
}

std::shared_ptr<og::PathGeometric> MARS::getInitialPath() const
{
    return routePath(initialPath_);
}

std::vector<std::shared_ptr<og::PathGeometric>> MARS::getAlternativePaths() const
{
    std::vector<std::shared_ptr<og::PathGeometric>> paths;
    for (const auto &ids : alternatives_)
        paths.push_back(routePath(ids));
    return paths;
}

void MARS::getPlannerData(ob::PlannerData &data) const
{
    Replanner::getPlannerData(data);
    std::vector<int> tags(graph_->nodeSlots(), 0);
    for (Id id : initialPath_)
        tags[id] = 1;
    for (std::size_t k = 0; k < alternatives_.size(); ++k)
        for (Id id : alternatives_[k])
            if (tags[id] == 0)
                tags[id] = static_cast<int>(2 + k);

    std::vector<unsigned int> index(graph_->nodeSlots(), 0);
    for (Id id = 0; id < graph_->nodeSlots(); ++id)
    {
        const Graph::Node &n = graph_->node(id);
        if (!n.alive)
            continue;
        const ob::PlannerDataVertex vertex(n.state, tags[id]);
        if (id == startNode_ || id == lastConfiguration_)
            index[id] = data.addStartVertex(vertex);
        else if (n.goal)
            index[id] = data.addGoalVertex(vertex);
        else
            index[id] = data.addVertex(vertex);
    }
    for (Id e = 0; e < graph_->edgeSlots(); ++e)
    {
        const Graph::Edge &edge = graph_->edge(e);
        if (!edge.alive || graph_->edgeBlocked(e))
            continue;
        data.addEdge(index[edge.a], index[edge.b], ob::PlannerDataEdge(), ob::Cost(edge.length));
        data.addEdge(index[edge.b], index[edge.a], ob::PlannerDataEdge(), ob::Cost(edge.length));
    }
    data.properties["graph nodes INTEGER"] = std::to_string(graph_->numNodes());
    data.properties["graph edges INTEGER"] = std::to_string(graph_->numEdges());
    data.properties["alternative paths INTEGER"] = std::to_string(alternatives_.size());
    addReplanCount(data);
    data.properties["sub searches INTEGER"] = std::to_string(subSearches_.load());
    data.properties["best cost REAL"] = ompl::toString(bestCost_.load());
}
}  // namespace ompl_replan::planners
