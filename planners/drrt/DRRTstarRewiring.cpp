// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// DRRTstar's neighbourhoods, rewiring, reconnection of detached subtrees and node insertion; the rest of the
// replanner is in planners/DRRTstar.cpp.
#include "ompl_replan/planners/DRRTstar.h"

#include "../TerminationWatch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ob = ompl::base;

namespace ompl_replan::planners
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
// Motion checks spent on choosing the parent of a new node, cheapest candidate first (the RRT* choice, bounded so
// that a node behind a new obstacle does not test its whole neighbourhood).
constexpr unsigned int PARENT_ATTEMPTS = 16;
// Detached neighbours one rewiring tries to adopt, nearest first.
constexpr unsigned int ADOPT_ATTEMPTS = 8;
// Reconnection searches a detached subtree within this many ranges of its root.
constexpr double RECONNECT_RADIUS = 2.0;
// Edges of the range's length, up to rounding (steps are interpolated to exactly the range), count as within it.
constexpr double RANGE_TOLERANCE = 1e-9;
// First neighbourhood size searched for the nearest attached node (multiplied by 4 until one is found).
constexpr std::size_t NEAREST_ATTACHED_K = 8;

/** Orders (key, node) pairs by key alone, so that ties keep a deterministic order. */
template <typename T>
bool keyLess(const std::pair<double, T> &a, const std::pair<double, T> &b)
{
    return a.first < b.first;
}
}  // namespace

// ---- heap order ----

bool DRRTstar::candidateGreater(const Candidate &a, const Candidate &b)
{
    return a.key > b.key;  // a min-heap on the key
}

// ---- neighbourhoods and rewiring ----

void DRRTstar::getNeighbors(Motion *motion, std::vector<Motion *> &neighbors) const
{
    const TerminationWatch::Phase phase(watch_, "neighbours");
    const auto card = static_cast<double>(nn_->size() + 1u);
    if (useKNearest_)
    {
        // Edges are never longer than the range, so that the region re-checked around an obstruction stays local:
        // the k nearest within the range. Asked as the nodes within the range (sorted by distance, ties by
        // creation), cut to the first k, which is the same set: a k-nearest query asks for hundreds of nodes (k grows
        // with 2^(d+1) log n), most of them beyond the range in a sparse region, and such a query of GNAT took up to
        // 100 ms in a tree of 7000 nodes, with no termination check in between.
        const auto k = static_cast<std::size_t>(std::ceil(k_rrt_ * std::log(card)));
        nn_->nearestR(motion, maxDistance_ * (1.0 + RANGE_TOLERANCE), neighbors);
        if (neighbors.size() > k)
            neighbors.resize(k);
    }
    else
    {
        const double r =
            std::min(maxDistance_ * (1.0 + RANGE_TOLERANCE),
                     r_rrt_ * std::pow(std::log(card) / card, 1.0 / static_cast<double>(si_->getStateDimension())));
        nn_->nearestR(motion, r, neighbors);
    }
}

DRRTstar::Motion *DRRTstar::nearestAttached(Motion *motion, const ob::PlannerTerminationCondition &ptc) const
{
    const TerminationWatch::Phase phase(watch_, "nearest attached");
    std::vector<Motion *> near;
    // Around a detached target the search may have to widen to much of the tree: the condition is looked at
    // between the widenings.
    for (std::size_t k = NEAREST_ATTACHED_K; k == NEAREST_ATTACHED_K || !ptc; k *= 4)
    {
        nn_->nearestK(motion, k, near);
        for (Motion *candidate : near)
            if (candidate != motion && candidate->cost < INF && candidate->invalid != checkEpoch_)
                return candidate;
        if (near.size() < k)
            return nullptr;
    }
    return nullptr;
}

void DRRTstar::propagate(std::vector<Candidate> &heap, const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(watch_, "propagate");
    const std::uint64_t stamp = ++stamp_;
    std::make_heap(heap.begin(), heap.end(), candidateGreater);
    while (!heap.empty())
    {
        if (ptc)
        {
            heap.clear();
            return;
        }
        std::pop_heap(heap.begin(), heap.end(), candidateGreater);
        Motion *x = heap.back().motion;
        const bool rewire = heap.back().rewire;
        heap.pop_back();
        if (x->visited == stamp || !(x->cost < INF) || x->invalid == checkEpoch_)
            continue;
        x->visited = stamp;
        rewireAround(x, heap, ptc, rewire);
    }
}

void DRRTstar::rewireAround(Motion *x, std::vector<Candidate> &heap, const ob::PlannerTerminationCondition &ptc,
                            bool rewire, const std::vector<Motion *> *known)
{
    const TerminationWatch::Phase phase(watch_, "rewire");
    std::vector<Motion *> own;
    if (known == nullptr)
        getNeighbors(x, own);
    const std::vector<Motion *> &neighbors = known != nullptr ? *known : own;
    std::vector<std::pair<double, Motion *>> detached;
    for (Motion *n : neighbors)
    {
        if (n == x || n == x->parent || n->goalRoot || n->invalid == checkEpoch_)
            continue;
        const double d = opt_->motionCost(n->state, x->state).value();
        if (n->cost < INF)
        {
            if (!rewire)
                continue;
            // RRT* rewiring. x cannot lie in n's subtree: costs grow away from the root, so an ancestor of x is
            // never improved through x.
            if (x->cost + d < n->cost)
            {
                if (ptc)
                    return;
                if (edgeValid(n, x))
                {
                    setParent(n, x, d);
                    n->checked = checkEpoch_;
                }
            }
        }
        else
            detached.emplace_back(d, n);
    }
    // Adoption of detached nodes (x is attached, so it is in none of their subtrees).
    std::stable_sort(detached.begin(), detached.end(), keyLess<Motion *>);
    unsigned int attempts = 0;
    for (const auto &candidate : detached)
    {
        Motion *n = candidate.second;
        if (attempts >= ADOPT_ATTEMPTS)
            break;
        if (n->cost < INF || n->invalid == checkEpoch_)
            continue;  // adopted meanwhile with a subtree above it, or found invalid
        if (ptc)
            return;
        ++attempts;
        if (edgeValid(n, x))
        {
            setParent(n, x, candidate.first);
            n->checked = checkEpoch_;
            heap.push_back({n->cost, n, false});
            std::push_heap(heap.begin(), heap.end(), candidateGreater);
        }
    }
}

bool DRRTstar::tryAttach(Motion *orphan, unsigned int attempts, const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(watch_, "attach");
    if (!stateValid(orphan))
        return false;
    std::vector<Motion *> neighbors;
    getNeighbors(orphan, neighbors);
    std::vector<std::pair<double, Motion *>> candidates;
    for (Motion *n : neighbors)
        if (n->cost < INF && n->invalid != checkEpoch_)  // attached, so not in the orphan's subtree
            candidates.emplace_back(n->cost + opt_->motionCost(orphan->state, n->state).value(), n);
    std::stable_sort(candidates.begin(), candidates.end(), keyLess<Motion *>);
    unsigned int tried = 0;
    for (const auto &candidate : candidates)
    {
        if (tried++ >= attempts || ptc)
            return false;
        if (candidate.second->invalid != checkEpoch_ && si_->checkMotion(orphan->state, candidate.second->state))
        {
            setParent(orphan, candidate.second, opt_->motionCost(orphan->state, candidate.second->state).value());
            orphan->checked = checkEpoch_;
            return true;
        }
    }
    return false;
}

void DRRTstar::reconnect(const ob::PlannerTerminationCondition &ptc, const Motion *first)
{
    const TerminationWatch::Phase phase(watch_, "reconnect");
    if (pendingReconnect_.empty())
        return;
    std::vector<Motion *> detachedRoots;
    detachedRoots.swap(pendingReconnect_);
    std::size_t count = detachedRoots.size();
    if (first != nullptr)
    {
        const Motion *root = first;
        while (root->parent != nullptr)
            root = root->parent;
        const auto at = std::find(detachedRoots.begin(), detachedRoots.end(), root);
        if (root->cost < INF || at == detachedRoots.end())
            count = 0;  // attached, or alone
        else
        {
            std::rotate(detachedRoots.begin(), at, at + 1);
            count = 1;
        }
    }
    // Each detached subtree is searched breadth-first from its root, within two ranges of the root (around the
    // cut): a node that reaches a valid attached neighbour is hung under the cheapest one with its subtree; the
    // children of one that does not are tried next.
    std::vector<Candidate> heap;
    std::vector<Motion *> queue;
    std::size_t done = 0;
    for (; done < count && !ptc; ++done)
    {
        Motion *root = detachedRoots[done];
        if (root->cost < INF || root->parent != nullptr || root->invalid == checkEpoch_)
            continue;  // re-attached or hung elsewhere since, or about to be deleted
        queue.assign(1, root);
        for (std::size_t next = 0; next < queue.size() && !ptc; ++next)
        {
            Motion *orphan = queue[next];
            if (orphan->cost < INF || orphan->invalid == checkEpoch_)
                continue;
            // On the snapshot of a failed try nothing has changed for it: a call cut short by the budget goes on
            // deeper into the subtree where the last one stopped.
            if (orphan->attachFailed != checkEpoch_)
            {
                if (tryAttach(orphan, PARENT_ATTEMPTS, ptc))
                {
                    heap.push_back({orphan->cost, orphan, false});
                    continue;
                }
                if (!ptc)
                    orphan->attachFailed = checkEpoch_;
            }
            if (orphan->invalid == checkEpoch_)
                continue;  // its children come back as detached roots when it is deleted
            for (Motion *child : orphan->children)
                if (si_->distance(child->state, root->state) <= RECONNECT_RADIUS * maxDistance_)
                    queue.push_back(child);
        }
    }
    pendingReconnect_.insert(pendingReconnect_.end(), detachedRoots.begin() + static_cast<std::ptrdiff_t>(done),
                             detachedRoots.end());
    // The re-attached nodes adopt their detached neighbours, which do the same in turn.
    propagate(heap, ptc);
}

DRRTstar::Motion *DRRTstar::insertState(const ob::State *state, Motion *fallback,
                                        const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(watch_, "insert state");
    Motion query(si_);
    si_->copyState(query.state, state);
    std::vector<Motion *> neighbors;
    getNeighbors(&query, neighbors);
    std::vector<std::pair<double, Motion *>> candidates;
    for (Motion *n : neighbors)
        if (n->cost < INF && n->invalid != checkEpoch_)
            candidates.emplace_back(n->cost + opt_->motionCost(state, n->state).value(), n);
    std::stable_sort(candidates.begin(), candidates.end(), keyLess<Motion *>);

    // Choose the cheapest valid parent (delayed collision checking, as RRTstar's default).
    Motion *parent = nullptr;
    unsigned int attempts = 0;
    for (const auto &candidate : candidates)
    {
        if (candidate.second == fallback)
        {
            parent = fallback;  // its edge is known to be valid
            break;
        }
        if (attempts >= PARENT_ATTEMPTS)
            break;
        if (ptc)
            return nullptr;
        ++attempts;
        if (si_->checkMotion(state, candidate.second->state))
        {
            parent = candidate.second;
            break;
        }
    }
    if (parent == nullptr)
        parent = fallback;  // attached beyond the attempts, or detached: the node joins its subtree
    if (parent == nullptr)
        return nullptr;

    Motion *motion = addMotion(state, parent);
    motion->stateChecked = checkEpoch_;
    motion->checked = checkEpoch_;
    if (motion->cost < INF)
    {
        // RRT* rewiring of the same neighbourhood, then the adoption cascade.
        std::vector<Candidate> heap;
        rewireAround(motion, heap, ptc, true, &neighbors);
        propagate(heap, ptc);
    }
    return motion;
}

DRRTstar::Motion *DRRTstar::insertTarget(const ob::State *state, const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(watch_, "insert target");
    Motion query(si_);
    si_->copyState(query.state, state);
    if (nn_->size() > 0)
    {
        Motion *nearest = nn_->nearest(&query);
        if (si_->distance(nearest->state, state) == 0.0 && nearest->invalid != checkEpoch_)
        {
            nearest->stateChecked = checkEpoch_;
            return nearest;
        }
    }

    Motion *target = addMotion(state, nullptr);
    target->stateChecked = checkEpoch_;
    target->checked = checkEpoch_;
    if (tryAttach(target, PARENT_ATTEMPTS, ptc))
    {
        std::vector<Candidate> heap{{target->cost, target, false}};
        propagate(heap, ptc);
        return target;
    }
    // Else hang it under the nearest detached neighbour it reaches: it comes back with that subtree.
    std::vector<Motion *> neighbors;
    getNeighbors(target, neighbors);
    std::vector<std::pair<double, Motion *>> detached;
    for (Motion *n : neighbors)
        if (n != target && !(n->cost < INF) && n->invalid != checkEpoch_)
            detached.emplace_back(opt_->motionCost(state, n->state).value(), n);
    std::stable_sort(detached.begin(), detached.end(), keyLess<Motion *>);
    unsigned int attempts = 0;
    for (const auto &candidate : detached)
    {
        if (attempts++ >= ADOPT_ATTEMPTS || ptc)
            break;
        if (si_->checkMotion(state, candidate.second->state))
        {
            setParent(target, candidate.second, candidate.first);
            break;
        }
    }
    return target;
}
}  // namespace ompl_replan::planners
