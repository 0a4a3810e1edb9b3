// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/mars/Graph.h"

#include <functional>
#include <queue>
#include <utility>

namespace ob = ompl::base;

namespace ompl_replan::planners::mars
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();

/** A slot of \e items for a new element: the last one freed (taken from \e freed), else a new one at the end;
    its element is reset. */
template <typename T>
Graph::Id takeSlot(std::vector<T> &items, std::vector<Graph::Id> &freed)
{
    Graph::Id id;
    if (!freed.empty())
    {
        id = freed.back();
        freed.pop_back();
    }
    else
    {
        id = items.size();
        items.emplace_back();
    }
    items[id] = T();
    return id;
}

// Nodes and edges keep the same record of what is known of their validity: validity, found on the scene checkedOn
// by the call checkedIn.

/** Known invalid on the scene \e key. */
template <typename Element>
bool blockedOn(const Element &element, const CheckKey &key)
{
    return element.validity == Validity::INVALID && element.checkedOn == key;
}

/** Checked valid by the call \e call on the scene \e key. */
template <typename Element>
bool verifiedIn(const Element &element, const CheckKey &key, std::uint64_t call)
{
    return element.validity == Validity::VALID && element.checkedIn == call && element.checkedOn == key;
}

/** Records \e validity, found by the call \e call on the scene \e key; true when that changes whether \e element
    is blocked there. */
template <typename Element>
bool record(Element &element, Validity validity, const CheckKey &key, std::uint64_t call)
{
    const bool wasBlocked = blockedOn(element, key);
    element.validity = validity;
    element.checkedOn = key;
    element.checkedIn = call;
    return wasBlocked != blockedOn(element, key);
}
}  // namespace

Graph::Graph(ob::SpaceInformationPtr si) : si_(std::move(si))
{
}

Graph::~Graph()
{
    clear();
}

void Graph::clear()
{
    for (Node &n : nodes_)
        if (n.state != nullptr)
            si_->freeState(n.state);
    nodes_.clear();
    edges_.clear();
    freeNodes_.clear();
    freeEdges_.clear();
    numNodes_ = 0;
    numEdges_ = 0;
    ++version_;
}

void Graph::beginCall(std::uint64_t call, const CheckKey &key)
{
    call_ = call;
    key_ = key;
    ++version_;
}

Graph::Id Graph::addNode(const ob::State *state)
{
    const Id id = takeSlot(nodes_, freeNodes_);
    Node &n = nodes_[id];
    n.state = si_->cloneState(state);
    n.created = call_;
    n.used = call_;
    n.seen = call_;
    n.alive = true;
    ++numNodes_;
    ++version_;
    return id;
}

void Graph::removeNode(Id id)
{
    Node &n = nodes_[id];
    if (!n.alive)
        return;
    for (Id e : std::vector<Id>(n.edges))
    {
        Edge &edge = edges_[e];
        Node &other = nodes_[edge.other(id)];
        for (std::size_t i = 0; i < other.edges.size(); ++i)
            if (other.edges[i] == e)
            {
                other.edges[i] = other.edges.back();
                other.edges.pop_back();
                break;
            }
        edge = Edge();
        freeEdges_.push_back(e);
        --numEdges_;
    }
    si_->freeState(n.state);
    n = Node();
    freeNodes_.push_back(id);
    --numNodes_;
    ++version_;
}

Graph::Id Graph::findNode(const ob::State *state, double tolerance) const
{
    Id best = NONE;
    double bestDistance = INF;
    // A linear scan: the graph holds path waypoints only (tens to a few thousand).
    for (Id id = 0; id < nodes_.size(); ++id)
    {
        if (!nodes_[id].alive)
            continue;
        const double d = si_->distance(nodes_[id].state, state);
        if (d < bestDistance)
        {
            bestDistance = d;
            best = id;
        }
    }
    return bestDistance <= tolerance ? best : NONE;
}

Graph::Id Graph::findEdge(Id a, Id b) const
{
    const Node &na = nodes_[a];
    const Node &nb = nodes_[b];
    const Node &fewer = na.edges.size() <= nb.edges.size() ? na : nb;
    const Id target = na.edges.size() <= nb.edges.size() ? b : a;
    const Id source = target == b ? a : b;
    for (Id e : fewer.edges)
        if (edges_[e].other(source) == target)
            return e;
    return NONE;
}

Graph::Id Graph::addEdge(Id a, Id b)
{
    const Id existing = findEdge(a, b);
    if (existing != NONE)
        return existing;
    const Id id = takeSlot(edges_, freeEdges_);
    Edge &e = edges_[id];
    e.a = a;
    e.b = b;
    e.length = si_->distance(nodes_[a].state, nodes_[b].state);
    e.alive = true;
    nodes_[a].edges.push_back(id);
    nodes_[b].edges.push_back(id);
    ++numEdges_;
    ++version_;
    return id;
}

void Graph::markGoal(Id id)
{
    if (!nodes_[id].goal)
    {
        nodes_[id].goal = true;
        ++version_;
    }
}

void Graph::setEdgeValidity(Id id, Validity validity)
{
    if (record(edges_[id], validity, key_, call_))
        ++version_;
}

void Graph::setNodeValidity(Id id, Validity validity)
{
    if (record(nodes_[id], validity, key_, call_))
        ++version_;
}

void Graph::resetEdgeValidity(Id id)
{
    const bool wasBlocked = edgeBlocked(id);
    edges_[id].validity = Validity::UNKNOWN;
    if (wasBlocked)
        ++version_;
}

bool Graph::edgeVerified(Id id) const
{
    return verifiedIn(edges_[id], key_, call_);
}

bool Graph::nodeVerified(Id id) const
{
    return verifiedIn(nodes_[id], key_, call_);
}

bool Graph::edgeBlocked(Id id) const
{
    return blockedOn(edges_[id], key_);
}

bool Graph::nodeBlocked(Id id) const
{
    return blockedOn(nodes_[id], key_);
}

double Graph::optimisticCost(Id id) const
{
    const Edge &e = edges_[id];
    if (edgeBlocked(id) || nodeBlocked(e.a) || nodeBlocked(e.b))
        return INF;
    return e.length;
}

bool Graph::checkNode(Id id, const ob::PlannerTerminationCondition &ptc)
{
    if (nodeVerified(id))
        return true;
    if (nodeBlocked(id))
        return false;
    const bool valid = si_->satisfiesBounds(nodes_[id].state) && si_->isValid(nodes_[id].state);
    if (valid || !ptc)
        setNodeValidity(id, valid ? Validity::VALID : Validity::INVALID);
    return valid;
}

void Graph::costToGo(std::vector<double> &cost, std::vector<Id> &next) const
{
    cost.assign(nodes_.size(), INF);
    next.assign(nodes_.size(), NONE);
    using Entry = std::pair<double, Id>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    for (Id id = 0; id < nodes_.size(); ++id)
        if (nodes_[id].alive && nodes_[id].goal && !nodeBlocked(id))
        {
            cost[id] = 0.0;
            open.emplace(0.0, id);
        }
    while (!open.empty())
    {
        const auto [c, id] = open.top();
        open.pop();
        if (c > cost[id])
            continue;
        for (Id e : nodes_[id].edges)
        {
            const double w = optimisticCost(e);
            if (w == INF)
                continue;
            const Id other = edges_[e].other(id);
            const double candidate = c + w;
            if (candidate < cost[other])
            {
                cost[other] = candidate;
                next[other] = id;
                open.emplace(candidate, other);
            }
        }
    }
}

RouteCheck Graph::checkRoute(const std::vector<Id> &route, const ob::PlannerTerminationCondition &ptc,
                             std::size_t &checks)
{
    for (std::size_t i = 0; i < route.size(); ++i)
    {
        const Id n = route[i];
        nodes_[n].used = call_;
        if (!nodeVerified(n))
        {
            if (ptc)
                return RouteCheck::INTERRUPTED;
            ++checks;
            if (!checkNode(n, ptc))
                return ptc ? RouteCheck::INTERRUPTED : RouteCheck::INVALID;
        }
        if (i == 0)
            continue;
        const Id e = findEdge(route[i - 1], n);
        if (e == NONE || edgeBlocked(e))
            return RouteCheck::INVALID;
        if (edgeVerified(e))
            continue;
        if (ptc)
            return RouteCheck::INTERRUPTED;
        ++checks;
        const bool valid = si_->checkMotion(nodes_[route[i - 1]].state, nodes_[n].state);
        if (!valid && ptc)
            return RouteCheck::INTERRUPTED;  // maybe refused at the end of the budget: not known invalid
        setEdgeValidity(e, valid ? Validity::VALID : Validity::INVALID);
        if (!valid)
            return RouteCheck::INVALID;
    }
    return RouteCheck::VALID;
}

double Graph::routeLength(const std::vector<Id> &route) const
{
    double total = 0.0;
    for (std::size_t i = 1; i < route.size(); ++i)
    {
        const Id e = findEdge(route[i - 1], route[i]);
        if (e == NONE)
            return INF;
        total += edges_[e].length;
    }
    return total;
}
}  // namespace ompl_replan::planners::mars
