// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/DRRT.h"

#include "drrt/ScopedState.h"
#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/IntermediatePaths.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/String.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::planners
{
namespace
{
// Tree nodes near a target tried for a direct connection at the start of grow().
constexpr std::size_t CONNECT_NEIGHBORS = 8;
// Uniform samples tried per iteration for one below a finite bound, when there is no informed sampler.
constexpr unsigned int REJECTION_ATTEMPTS = 100;

using drrt::ScopedState;
}  // namespace

// ---- construction and settings ----

DRRT::DRRT(const ob::SpaceInformationPtr &si) : DRRT(si, "DRRT")
{
}

DRRT::DRRT(const ob::SpaceInformationPtr &si, const std::string &name) : GoalRootedTree(si, name)
{
    declareParam<bool>("recheck_all", this, &DRRT::setRecheckAll, &DRRT::getRecheckAll, "0,1");
    declareParam<double>("recheck_radius", this, &DRRT::setRecheckRadius, &DRRT::getRecheckRadius, "0.:.1:10.");
}

DRRT::~DRRT() = default;

void DRRT::setRecheckRadius(double factor)
{
    if (!(factor >= 0.0))
        throw Exception(getName(), "recheck_radius must not be negative (got " + ompl::toString(factor) + ")");
    recheckRadius_ = factor;
}

void DRRT::freeTree()
{
    GoalRootedTree::freeTree();
    solveLeaf_ = nullptr;
    lastLeaf_ = nullptr;
}

void DRRT::freeStarts()
{
    GoalRootedTree::freeStarts();
    solveLeaf_ = nullptr;
}

// ---- tree bookkeeping ----

DRRT::Motion *DRRT::addMotion(const ob::State *state, Motion *parent)
{
    Motion *motion = newMotion(state);
    motion->parent = parent;
    motion->checked = checkEpoch_;
    const double length = si_->distance(state, parent->state);
    motion->cost = parent->cost + length;
    maxEdgeLength_ = std::max(maxEdgeLength_, length);
    parent->children.push_back(motion);
    return motion;
}

std::size_t DRRT::removeSubtrees(const std::vector<Motion *> &subtreeRoots)
{
    // First mark every node of every subtree, so that overlapping subtrees are visited once and nothing is
    // freed while it may still be reached; then unlink and free the marked nodes.
    const std::uint64_t stamp = ++stamp_;
    // Breadth first: removed doubles as the queue.
    std::vector<Motion *> removed;
    for (Motion *root : subtreeRoots)
    {
        if (root->visited == stamp)
            continue;
        root->visited = stamp;
        removed.push_back(root);
    }
    for (std::size_t next = 0; next < removed.size(); ++next)
    {
        for (Motion *child : removed[next]->children)
        {
            if (child->visited != stamp)
            {
                child->visited = stamp;
                removed.push_back(child);
            }
        }
    }
    if (removed.empty())
        return 0;

    for (Motion *motion : removed)
    {
        if (motion->parent == nullptr)
            roots_.erase(std::find(roots_.begin(), roots_.end(), motion));
        else if (motion->parent->visited != stamp)
            unlinkFromParent(motion);
        if (motion == solveLeaf_)
            solveLeaf_ = nullptr;
        if (motion == lastLeaf_)
            lastLeaf_ = nullptr;
        nn_->remove(motion);
    }
    releaseMotions(removed);
    return removed.size();
}

bool DRRT::checkEdge(Motion *motion) const
{
    // The motion validator checks the end state and the inside of a motion; the first state is checked here.
    const bool valid = motion->parent == nullptr ?
                           si_->isValid(motion->state) :
                           si_->isValid(motion->state) && si_->checkMotion(motion->state, motion->parent->state);
    if (valid)
        motion->checked = checkEpoch_;
    return valid;
}

bool DRRT::checkOrCut(Motion *motion)
{
    if (checkEdge(motion))
        return true;
    removeSubtrees({motion});
    return false;
}

void DRRT::invalidate(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    if (motions_.empty())
        return;
    const std::uint64_t stamp = ++stamp_;
    std::vector<Motion *> candidates;  // nodes whose edge to their parent (or root state) is to be checked
    auto consider = [&](Motion *motion)
    {
        if (motion->visited != stamp)
        {
            motion->visited = stamp;
            candidates.push_back(motion);
        }
    };

    if (recheckAll_)
    {
        for (const auto &motion : motions_)
            consider(motion.get());
    }
    else
    {
        // The obstructed stretch of each obstructed edge of the request (a, b): from the last valid point seen from a
        // to the last valid point seen from b. Every tree edge is at most L = maxEdgeLength_ long, so an edge that
        // passes within recheckRadius_ * range of a point p of that stretch has an endpoint within
        // recheckRadius_ * range + L/2 of p; the query points lie every L/2 along the stretch, so every point of it
        // is within L/4 of one of them.
        const double edge = std::max(maxEdgeLength_, maxDistance_);
        const double spacing = edge / 2.0;
        const double radius = recheckRadius_ * maxDistance_ + edge / 2.0 + spacing / 2.0;
        ScopedState from(si_);
        ScopedState to(si_);
        const og::PathGeometric &path = *request.path;
        for (std::size_t i = 0; i < request.edgeCosts.size() && !ptc; ++i)
        {
            if (request.edgeCosts[i] != std::numeric_limits<double>::infinity())
                continue;
            const ob::State *a = path.getState(i);
            const ob::State *b = path.getState(i + 1);
            std::pair<ob::State *, double> forward(nullptr, 0.0);
            std::pair<ob::State *, double> backward(nullptr, 0.0);
            if (si_->checkMotion(a, b, forward) && si_->isValid(a))
                continue;  // valid on this snapshot after all: nothing to locate
            if (ptc)
                break;
            si_->checkMotion(b, a, backward);
            const double first = std::clamp(forward.second, 0.0, 1.0);
            const double last = std::clamp(1.0 - backward.second, first, 1.0);
            si_->getStateSpace()->interpolate(a, b, first, from.get());
            si_->getStateSpace()->interpolate(a, b, last, to.get());
            visitNear(
                from.get(), to.get(), spacing, radius, [&](Motion *motion, const ob::State *) { consider(motion); },
                ptc);
        }
    }

    // Check, collecting the child ends of invalid edges; nothing is removed before all are known. The edges left
    // unchecked when the termination condition stops the check are cut as if invalid: removing valid nodes is
    // safe, and the next call then starts from a smaller region instead of running out of time on the same one.
    std::vector<Motion *> invalid;
    std::size_t checked = 0;
    for (Motion *motion : candidates)
    {
        if (motion->checked == checkEpoch_)
            continue;
        if (ptc || !checkEdge(motion))
            invalid.push_back(motion);
        else
            ++checked;
    }
    const std::size_t removed = removeSubtrees(invalid);
    OMPL_DEBUG("%s: %zu edges near the obstruction, %zu valid, %zu cut, %zu nodes removed", getName().c_str(),
               candidates.size(), checked, invalid.size(), removed);
}

double DRRT::heuristic(const ob::State *state, const std::vector<const ob::State *> &targets) const
{
    double toTarget = std::numeric_limits<double>::infinity();
    for (const ob::State *target : targets)
        toTarget = std::min(toTarget, si_->distance(target, state));
    return toTarget + rootDistance(state);
}

DRRT::Motion *DRRT::grow(const std::vector<const ob::State *> &targets, const ob::PlannerTerminationCondition &ptc,
                         const GrowOptions &options)
{
    if (targets.empty() || !ensureRoots(ptc))
        return nullptr;
    if (!sampler_)
        sampler_ = si_->allocStateSampler();
    const bool bounded = options.bound < std::numeric_limits<double>::infinity();
    auto nearestTarget = [&](const ob::State *state, double &distance)
    {
        const ob::State *best = nullptr;
        distance = std::numeric_limits<double>::infinity();
        for (const ob::State *target : targets)
        {
            const double d = si_->distance(target, state);
            if (d < distance)
            {
                distance = d;
                best = target;
            }
        }
        return best;
    };

    Motion query(si_);
    std::vector<Motion *> near;

    // First, the targets straight to the tree nodes within range, cheapest branch first.
    for (const ob::State *target : targets)
    {
        if (ptc)
            return nullptr;
        si_->copyState(query.state, target);
        nn_->nearestR(&query, maxDistance_, near);
        std::vector<std::pair<double, Motion *>> ranked;
        for (Motion *motion : near)
        {
            const double total = motion->cost + si_->distance(target, motion->state);
            if (total < options.bound)
                ranked.emplace_back(total, motion);
        }
        std::sort(ranked.begin(), ranked.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        if (ranked.size() > CONNECT_NEIGHBORS)
            ranked.resize(CONNECT_NEIGHBORS);
        for (const auto &candidate : ranked)
        {
            if (ptc)
                return nullptr;
            if (!si_->checkMotion(target, candidate.second->state))
                continue;
            Motion *leaf = addMotion(target, candidate.second);
            const BranchCheck check = verifyBranch(leaf, ptc);
            if (check == BranchCheck::VALID)
                return leaf;
            if (check == BranchCheck::INTERRUPTED)
                return nullptr;
            break;  // a subtree went: the other candidates may be gone with it
        }
    }

    ScopedState extended(si_);
    const std::size_t start = callIterations_;
    while (!ptc && callIterations_ - start < options.maxIterations)
    {
        ++callIterations_;
        ++iterations_;
        if (roots_.empty() && !ensureRoots(ptc))
            return nullptr;

        // Sample: a target with probability goal_bias, else the (informed) space.
        const ob::State *sampledTarget = nullptr;
        if (rng_.uniform01() < goalBias_)
        {
            sampledTarget = targets[targets.size() == 1 ? 0 : rng_.uniformInt(0, static_cast<int>(targets.size()) - 1)];
            si_->copyState(query.state, sampledTarget);
        }
        else if (options.informed)
        {
            if (!options.informed->sampleUniform(query.state, ob::Cost(options.bound)) ||
                !(heuristic(query.state, targets) < options.bound))
                continue;
        }
        else
        {
            bool found = false;
            for (unsigned int attempt = 0; attempt < (bounded ? REJECTION_ATTEMPTS : 1u) && !found; ++attempt)
            {
                sampler_->sampleUniform(query.state);
                found = !bounded || heuristic(query.state, targets) < options.bound;
            }
            if (!found)
                continue;
        }

        // Select the nodes to extend from.
        if (options.neighbors <= 1)
        {
            near.assign(1, nn_->nearest(&query));
        }
        else
        {
            nn_->nearestK(&query, options.neighbors, near);
            std::vector<std::pair<double, Motion *>> ranked;
            ranked.reserve(near.size());
            for (Motion *motion : near)
                ranked.emplace_back(options.distanceWeight * si_->distance(motion->state, query.state) +
                                        options.costWeight * motion->cost,
                                    motion);
            std::stable_sort(ranked.begin(), ranked.end(),
                             [](const auto &a, const auto &b) { return a.first < b.first; });
            for (std::size_t i = 0; i < ranked.size(); ++i)
                near[i] = ranked[i].second;
        }

        // Extend the first of them that gives a valid new node (within the bound).
        Motion *added = nullptr;
        bool reached = false;
        bool motionChecked = false;
        for (Motion *from : near)
        {
            const double d = si_->distance(from->state, query.state);
            if (d <= 0.0)
                continue;
            reached = d <= maxDistance_;
            if (reached)
                si_->copyState(extended.get(), query.state);
            else
                si_->getStateSpace()->interpolate(from->state, query.state, maxDistance_ / d, extended.get());
            if (bounded)
            {
                double toTarget = 0.0;
                nearestTarget(extended.get(), toTarget);
                if (!(from->cost + si_->distance(extended.get(), from->state) + toTarget < options.bound))
                    continue;
            }
            // The robot moves from child to parent: check in that direction. Several candidates may each cost a
            // motion check: the termination condition is looked at between them.
            if (motionChecked && ptc)
                break;
            motionChecked = true;
            if (si_->isValid(extended.get()) && si_->checkMotion(extended.get(), from->state))
            {
                added = addMotion(extended.get(), from);
                break;
            }
        }
        if (added == nullptr)
            continue;

        // Connect to the nearest target.
        Motion *leaf = nullptr;
        if (sampledTarget != nullptr && reached)
            leaf = added;  // the new node is the target itself
        else
        {
            double d = 0.0;
            const ob::State *target = nearestTarget(added->state, d);
            if (d <= maxDistance_ && added->cost + d < options.bound && si_->checkMotion(target, added->state))
                leaf = addMotion(target, added);
        }
        if (leaf == nullptr)
            continue;
        const BranchCheck check = verifyBranch(leaf, ptc);
        if (check == BranchCheck::VALID)
            return leaf;
        if (check == BranchCheck::INTERRUPTED)
            return nullptr;
    }
    return nullptr;
}

std::size_t DRRT::countReused(const Motion *leaf) const
{
    std::size_t reused = 0;
    for (const Motion *motion = leaf; motion != nullptr; motion = motion->parent)
        if (motion->created != epoch_)
            ++reused;
    return reused;
}

// ---- solve ----

DRRT::Motion *DRRT::solveInitial(const ob::PlannerTerminationCondition &ptc, ob::PlannerStatus &status)
{
    if (!beginSolve(status))
        return nullptr;
    takeStarts();
    if (startStates_.empty())
    {
        OMPL_ERROR("%s: there are no valid initial states", getName().c_str());
        status = ob::PlannerStatus::INVALID_START;
        return nullptr;
    }
    if (!ensureRoots(ptc))
    {
        status = ptc ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::INVALID_GOAL;
        if (!ptc)
            OMPL_ERROR("%s: no valid goal state to root the tree at", getName().c_str());
        return nullptr;
    }

    // Resume: the start connected by the last solve() is still in the tree; its branch is checked again.
    if (solveLeaf_ != nullptr)
    {
        const BranchCheck check = verifyBranch(solveLeaf_, ptc);
        if (check == BranchCheck::VALID)
        {
            status = ob::PlannerStatus::EXACT_SOLUTION;
            return solveLeaf_;
        }
        if (check == BranchCheck::INTERRUPTED)
        {
            status = ob::PlannerStatus::TIMEOUT;
            return nullptr;
        }
    }

    OMPL_DEBUG("%s: starting with a tree of %zu nodes", getName().c_str(), motions_.size());
    const std::vector<const ob::State *> targets(startStates_.begin(), startStates_.end());
    Motion *leaf = grow(targets, ptc, GrowOptions());
    if (leaf == nullptr)
    {
        status = roots_.empty() && !ptc ? ob::PlannerStatus::INVALID_GOAL : ob::PlannerStatus::TIMEOUT;
        return nullptr;
    }
    solveLeaf_ = leaf;
    lastLeaf_ = leaf;
    status = ob::PlannerStatus::EXACT_SOLUTION;
    return leaf;
}

ob::PlannerStatus DRRT::solve(const ob::PlannerTerminationCondition &ptc)
{
    ob::PlannerStatus status;
    Motion *leaf = solveInitial(ptc, status);
    if (leaf == nullptr)
        return status;
    lastLeaf_ = leaf;
    auto path = branchPath(leaf);
    // The branch is verified on this call's snapshot: handed out before the time goes to shortcutting it.
    IntermediatePaths reports(*this);
    reports.report(*path);
    if (simplify_ && simplifyPath(*path, ptc))
        reports.report(*path);
    OMPL_DEBUG("%s: solution of %u states, tree of %zu nodes", getName().c_str(), path->getStateCount(),
               motions_.size());
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return status;
}

// ---- replan ----

DRRT::Motion *DRRT::repair(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    if (ptc)
        return nullptr;  // out of time already: leave the tree as it is
    const std::size_t before = motions_.size();
    invalidate(request, ptc);
    OMPL_DEBUG("%s: %zu of %zu nodes kept after invalidation", getName().c_str(), motions_.size(), before);
    return grow({request.configuration()}, ptc, GrowOptions());
}

ReplanResult DRRT::replan(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    ReplanResult result;
    if (beginReplan(request, result))
        return result;
    if (!request.obstructed())
    {
        result.status = ReplanStatus::KEPT_PATH;
        return result;
    }

    Motion *leaf = repair(request, ptc);
    result.statistics.nodesAdded = callAdded_;
    result.statistics.nodesRemoved = callRemoved_;
    result.statistics.iterations = callIterations_;
    if (leaf == nullptr)
    {
        result.status = ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED;
        return result;
    }
    lastLeaf_ = leaf;
    result.statistics.nodesReused = countReused(leaf);
    // The branch from the configuration's node (a copy of it) is verified on this call's snapshot: handed out at
    // once, and again once shortcut.
    result.path = branchPath(leaf);
    IntermediatePaths reports(*this);
    reports.report(*result.path);
    if (simplify_ && simplifyPath(*result.path, ptc))
        reports.report(*result.path);
    result.status = ReplanStatus::NEW_PATH;
    return result;
}

// ---- planner data ----

void DRRT::getPlannerData(ob::PlannerData &data) const
{
    exportTree(data, {lastLeaf_, solveLeaf_}, false, 0);
}
}  // namespace ompl_replan::planners
