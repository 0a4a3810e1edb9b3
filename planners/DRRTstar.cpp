// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/DRRTstar.h"

#include "TerminationWatch.h"
#include "drrt/ScopedState.h"
#include "ompl_replan/Exception.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/GeometricEquations.h>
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
constexpr double INF = std::numeric_limits<double>::infinity();
// Samples tried per iteration for one inside the informed set, when it is rejection-sampled.
constexpr unsigned int REJECTION_ATTEMPTS = 100;
// The reference's local ball: 1.1 times half the distance between the ends of the blocked stretch.
constexpr double LOCAL_BALL_FACTOR = 1.1;
// A branch within this relative distance of the straight line cannot be improved.
constexpr double LOWER_BOUND_TOLERANCE = 1e-9;
// A replan() that goes longer than this without evaluating its termination condition says where (s): it could
// return that much after its budget.
constexpr double MAX_CHECK_GAP = 0.005;

using drrt::ScopedState;
}  // namespace

// ---- construction and settings ----

DRRTstar::DRRTstar(const ob::SpaceInformationPtr &si) : GoalRootedTree(si, "DRRTstar")
{
    specs_.optimizingPaths = true;
    specs_.canReportIntermediateSolutions = true;
    opt_ = std::make_shared<ob::PathLengthOptimizationObjective>(si_);
    simplify_ = false;

    declareParam<double>("rewire_factor", this, &DRRTstar::setRewireFactor, &DRRTstar::getRewireFactor, "1.0:0.01:2.0");
    declareParam<bool>("use_k_nearest", this, &DRRTstar::setKNearest, &DRRTstar::getKNearest, "0,1");
    declareParam<double>("local_bias", this, &DRRTstar::setLocalBias, &DRRTstar::getLocalBias, "0.:.05:1.");
    declareParam<double>("local_radius", this, &DRRTstar::setLocalRadius, &DRRTstar::getLocalRadius, "0.:.1:10.");
    declareParam<double>("recheck_radius", this, &DRRTstar::setRecheckRadius, &DRRTstar::getRecheckRadius, "0.:.1:10.");
    declareParam<unsigned int>("improvement_iterations", this, &DRRTstar::setImprovementIterations,
                               &DRRTstar::getImprovementIterations, "0:1:1000000");
    declareParam<bool>("keep_detached", this, &DRRTstar::setKeepDetached, &DRRTstar::getKeepDetached, "0,1");
    declareParam<bool>("continuous", this, &DRRTstar::setContinuous, &DRRTstar::getContinuous, "0,1");
    declareParam<unsigned int>("connect_first", this, &DRRTstar::setConnectFirst, &DRRTstar::getConnectFirst,
                               "0:100:100000");

    addPlannerProgressProperty("best cost REAL", [this] { return ompl::toString(bestCost_.load()); });
}

DRRTstar::~DRRTstar() = default;

void DRRTstar::setRewireFactor(double factor)
{
    if (!(factor > 0.0 && factor < INF))
        throw Exception(getName(), "rewire_factor must be positive (got " + ompl::toString(factor) + ")");
    rewireFactor_ = factor;
    if (isSetup())
        calculateRewiringLowerBounds();
}

void DRRTstar::setLocalBias(double localBias)
{
    if (!(localBias >= 0.0 && localBias <= 1.0))
        throw Exception(getName(), "local_bias must lie in [0, 1] (got " + ompl::toString(localBias) + ")");
    localBias_ = localBias;
}

void DRRTstar::setLocalRadius(double factor)
{
    if (!(factor >= 0.0 && factor < INF))
        throw Exception(getName(), "local_radius must not be negative (got " + ompl::toString(factor) + ")");
    localRadius_ = factor;
}

void DRRTstar::setRecheckRadius(double factor)
{
    if (!(factor >= 0.0 && factor < INF))
        throw Exception(getName(), "recheck_radius must not be negative (got " + ompl::toString(factor) + ")");
    recheckRadius_ = factor;
}

void DRRTstar::setup()
{
    GoalRootedTree::setup();
    calculateRewiringLowerBounds();
}

void DRRTstar::calculateRewiringLowerBounds()
{
    // As ompl::geometric::RRTstar: k_rrt > 2^(d + 1) e (1 + 1/d), r_rrt > (2 (1 + 1/d) measure / ball)^(1/d).
    const auto dim = static_cast<double>(si_->getStateDimension());
    k_rrt_ = rewireFactor_ * (std::pow(2.0, dim + 1.0) * std::exp(1.0) * (1.0 + 1.0 / dim));
    r_rrt_ = rewireFactor_ * std::pow(2.0 * (1.0 + 1.0 / dim) *
                                          (si_->getSpaceMeasure() / ompl::unitNBallMeasure(si_->getStateDimension())),
                                      1.0 / dim);
}

void DRRTstar::freeTree()
{
    GoalRootedTree::freeTree();
    pendingRemoval_.clear();
    pendingReconnect_.clear();
    std::fill(startNodes_.begin(), startNodes_.end(), nullptr);
    lastTarget_ = nullptr;
    bestCost_ = INF;
}

void DRRTstar::freeStarts()
{
    GoalRootedTree::freeStarts();
    startNodes_.clear();
}

// ---- tree bookkeeping ----

void DRRTstar::beginCall()
{
    GoalRootedTree::beginCall();
    pendingRemoval_.clear();
    pendingReconnect_.clear();
}

DRRTstar::Motion *DRRTstar::addMotion(const ob::State *state, Motion *parent)
{
    Motion *motion = newMotion(state);
    if (parent != nullptr)
        setParent(motion, parent, opt_->motionCost(state, parent->state).value());
    return motion;
}

void DRRTstar::setParent(Motion *child, Motion *parent, double incCost)
{
    if (child->parent != nullptr)
        unlinkFromParent(child);
    child->parent = parent;
    child->incCost = incCost;
    parent->children.push_back(child);
    maxEdgeLength_ = std::max(maxEdgeLength_, incCost);
    updateSubtreeCosts(child);
}

void DRRTstar::detach(Motion *child)
{
    if (child->parent == nullptr)
        return;
    unlinkFromParent(child);
    child->parent = nullptr;
    updateSubtreeCosts(child);
    pendingReconnect_.push_back(child);
}

void DRRTstar::updateSubtreeCosts(Motion *top)
{
    const TerminationWatch::Phase phase(watch_, "subtree costs");
    std::vector<Motion *> stack{top};
    while (!stack.empty())
    {
        Motion *motion = stack.back();
        stack.pop_back();
        const double cost = motion->parent != nullptr ?
                                opt_->combineCosts(ob::Cost(motion->parent->cost), ob::Cost(motion->incCost)).value() :
                                (motion->goalRoot ? 0.0 : INF);
        if (motion->cost == INF && cost < INF && motion->created != epoch_)
            motion->reattached = epoch_;
        motion->cost = cost;
        stack.insert(stack.end(), motion->children.begin(), motion->children.end());
    }
}

bool DRRTstar::stateValid(Motion *motion)
{
    if (motion->invalid == checkEpoch_)
        return false;
    if (motion->stateChecked == checkEpoch_)
        return true;
    if (!si_->isValid(motion->state))
    {
        // A check refused because the call's budget or deadline ran out answers invalid too: not recorded.
        if (watch_ != nullptr && watch_->condition()())
            return false;
        motion->invalid = checkEpoch_;
        pendingRemoval_.push_back(motion);
        return false;
    }
    motion->stateChecked = checkEpoch_;
    return true;
}

bool DRRTstar::edgeValid(Motion *child, Motion *parent)
{
    // The motion validator checks the end state and the inside of a motion (the robot moves from child to
    // parent); the first state is checked here.
    return stateValid(child) && si_->checkMotion(child->state, parent->state);
}

void DRRTstar::flushRemovals()
{
    if (pendingRemoval_.empty())
        return;
    std::vector<Motion *> doomed;
    doomed.swap(pendingRemoval_);
    removeMotions(doomed);
}

std::size_t DRRTstar::removeMotions(const std::vector<Motion *> &doomed)
{
    const TerminationWatch::Phase phase(watch_, "remove");
    if (doomed.empty())
        return 0;
    const std::uint64_t stamp = ++stamp_;
    for (Motion *motion : doomed)
        motion->visited = stamp;
    for (Motion *motion : doomed)
    {
        // The children that stay become detached roots, to be reconnected.
        for (Motion *child : motion->children)
        {
            if (child->visited == stamp)
                continue;
            child->parent = nullptr;
            updateSubtreeCosts(child);
            pendingReconnect_.push_back(child);
        }
        motion->children.clear();
        if (motion->parent != nullptr && motion->parent->visited != stamp)
            unlinkFromParent(motion);
        motion->parent = nullptr;
        if (motion->goalRoot)
            roots_.erase(std::find(roots_.begin(), roots_.end(), motion));
        if (motion == lastTarget_)
            lastTarget_ = nullptr;
        std::replace(startNodes_.begin(), startNodes_.end(), motion, static_cast<Motion *>(nullptr));
        nn_->remove(motion);
    }
    const auto gone = [stamp](const Motion *motion) { return motion->visited == stamp; };
    pendingReconnect_.erase(std::remove_if(pendingReconnect_.begin(), pendingReconnect_.end(), gone),
                            pendingReconnect_.end());
    pendingRemoval_.erase(std::remove_if(pendingRemoval_.begin(), pendingRemoval_.end(), gone), pendingRemoval_.end());
    releaseMotions(doomed);
    return doomed.size();
}

bool DRRTstar::ensureRoots(const ob::PlannerTerminationCondition &ptc)
{
    // Roots whose state has become invalid go (their subtrees are detached).
    for (Motion *root : roots_)
        if (root->checked != checkEpoch_ && stateValid(root))
            root->checked = checkEpoch_;
    flushRemovals();
    return GoalRootedTree::ensureRoots(ptc);
}

// ---- invalidation and verification ----

void DRRTstar::invalidate(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(watch_, "invalidate");
    if (motions_.empty())
        return;
    // Every tree edge is at most maxEdgeLength_ long, so an edge that passes within recheckRadius_ * range of a
    // point p has an endpoint within recheckRadius_ * range + L/2 of p; the query points lie every L/2 along the
    // obstructed edges, so every point of those edges is within L/4 of one of them.
    const double edge = std::max(maxEdgeLength_, maxDistance_);
    const double spacing = edge / 2.0;
    const double reach = recheckRadius_ * maxDistance_ + spacing / 2.0;
    const double radius = reach + edge / 2.0;
    // Each candidate edge (a node and its parent) gets a lower bound of its distance to the query points: a point
    // of the edge a-b is at least (d(a, p) + d(b, p) - |ab|) / 2 from p. Edges whose bound exceeds the reach are
    // left out, the others checked nearest first, so that an interrupted re-check has done the likeliest ones.
    std::vector<double> bound(motions_.size(), INF);
    std::vector<Motion *> candidates;
    const auto consider = [&](Motion *motion, const ob::State *p, double toMotion)
    {
        double lower = toMotion;
        if (motion->parent != nullptr)
            lower = 0.5 * (toMotion + si_->distance(motion->parent->state, p) - motion->incCost);
        double &best = bound[motion->index];
        if (lower <= reach && best > reach)
            candidates.push_back(motion);  // once
        best = std::min(best, lower);
    };
    const auto visit = [&](Motion *motion, const ob::State *p)
    { consider(motion, p, si_->distance(motion->state, p)); };
    const og::PathGeometric &path = *request.path;
    for (std::size_t i = 0; i < request.edgeCosts.size() && !ptc; ++i)
    {
        if (request.edgeCosts[i] != INF)
            continue;
        if (!visitNear(path.getState(i), path.getState(i + 1), spacing, radius, visit, ptc))
            break;  // the candidates found so far are checked: step 5 covers the rest
    }
    // Nearest first, by a heap rather than a sort: the candidates may be most of the tree (an arm's re-check ball
    // holds tens of thousands of nodes, whose sort took 10 ms), and a heap is made in linear time and then costs
    // one pop per check. Equal bounds come in the order they were found.
    const TerminationWatch::Phase ordering(watch_, "invalidate: order");
    std::vector<std::pair<double, std::size_t>> order;
    order.reserve(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i)
        order.emplace_back(bound[candidates[i]->index], i);
    const auto later = [](const std::pair<double, std::size_t> &a, const std::pair<double, std::size_t> &b)
    { return a.first > b.first || (a.first == b.first && a.second > b.second); };
    std::make_heap(order.begin(), order.end(), later);

    // Check; the invalid edges are cut after all checks, the invalid states deleted at the next safe point.
    std::vector<Motion *> cut;
    std::size_t checked = 0;
    while (!order.empty())
    {
        if (ptc)
            break;
        std::pop_heap(order.begin(), order.end(), later);
        Motion *motion = candidates[order.back().second];
        order.pop_back();
        ++checked;
        if (motion->checked == checkEpoch_ || !stateValid(motion))
            continue;
        if (motion->parent == nullptr || si_->checkMotion(motion->state, motion->parent->state))
            motion->checked = checkEpoch_;
        else if (ptc)
            break;  // the check may have been refused at the end of the budget: the edge stays unknown
        else
            cut.push_back(motion);
    }
    for (Motion *motion : cut)
        detach(motion);
    OMPL_DEBUG("%s: %zu of %zu edges re-checked, %zu cut, %zu states invalid", getName().c_str(), checked,
               candidates.size(), cut.size(), pendingRemoval_.size());
}

bool DRRTstar::checkOrCut(Motion *motion)
{
    if (!stateValid(motion))
        return false;  // deleted at the next safe point, its children detached
    if (motion->parent == nullptr || si_->checkMotion(motion->state, motion->parent->state))
    {
        motion->checked = checkEpoch_;
        return true;
    }
    if (watch_ == nullptr || !watch_->condition()())
        detach(motion);  // not a check refused at the end of the budget
    return false;
}

// ---- sampling and growth ----

double DRRTstar::heuristic(const ob::State *state, const std::vector<Motion *> &targets) const
{
    double toTarget = INF;
    for (const Motion *target : targets)
        toTarget = std::min(toTarget, si_->distance(target->state, state));
    return toTarget + rootDistance(state);
}

bool DRRTstar::sample(Search &search, ob::State *state)
{
    const bool bounded = search.bestCost < INF;
    const bool local = search.stretch && rng_.uniform01() < localBias_;
    if (!local && bounded)
    {
        if (!search.informedTried)
        {
            std::vector<const ob::State *> targets;
            for (const Motion *target : search.targets)
                targets.push_back(target->state);
            search.informed = allocInformedSampler(targets, opt_);
            search.informedTried = true;
        }
        if (search.informed)
            return search.informed->sampleUniform(state, ob::Cost(search.bestCost)) &&
                   heuristic(state, search.targets) < search.bestCost;
    }
    for (unsigned int attempt = 0; attempt < (bounded ? REJECTION_ATTEMPTS : 1u); ++attempt)
    {
        if (local)
        {
            // Near a point drawn uniformly along the blocked stretch.
            double along = rng_.uniform01() * search.stretchLength;
            const og::PathGeometric &stretch = *search.stretch;
            si_->copyState(search.centre, stretch.getState(stretch.getStateCount() - 1));
            for (std::size_t i = 0; i + 1 < stretch.getStateCount(); ++i)
            {
                const double length = si_->distance(stretch.getState(i), stretch.getState(i + 1));
                if (along <= length)
                {
                    si_->getStateSpace()->interpolate(stretch.getState(i), stretch.getState(i + 1),
                                                      length > 0.0 ? along / length : 0.0, search.centre);
                    break;
                }
                along -= length;
            }
            sampler_->sampleUniformNear(state, search.centre, search.localRadius);
        }
        else
            sampler_->sampleUniform(state);
        if (!bounded || heuristic(state, search.targets) < search.bestCost)
            return true;
    }
    return false;
}

void DRRTstar::iterate(Search &search, const ob::PlannerTerminationCondition &ptc)
{
    const TerminationWatch::Phase phase(watch_, "iterate");
    ++callIterations_;
    ++iterations_;

    // Steering to a detached target from the nearest attached node.
    if (rng_.uniform01() < goalBias_)
    {
        std::vector<Motion *> detached;
        for (Motion *target : search.targets)
            if (!(target->cost < INF))
                detached.push_back(target);
        Motion *target =
            detached.empty() ?
                nullptr :
                detached[detached.size() == 1 ? 0 : rng_.uniformInt(0, static_cast<int>(detached.size()) - 1)];
        Motion *source = target != nullptr ? nearestAttached(target, ptc) : nullptr;
        if (source != nullptr)
        {
            const double d = si_->distance(source->state, target->state);
            if (ptc)
                return;
            if (d <= maxDistance_)
            {
                if (edgeValid(target, source))
                {
                    setParent(target, source, opt_->motionCost(target->state, source->state).value());
                    target->checked = checkEpoch_;
                    std::vector<Candidate> heap{{target->cost, target, false}};
                    propagate(heap, ptc);
                }
                return;
            }
            si_->getStateSpace()->interpolate(source->state, target->state, maxDistance_ / d, search.extended);
            if (si_->isValid(search.extended) && si_->checkMotion(search.extended, source->state))
                insertState(search.extended, source, ptc);
            return;
        }
    }

    if (!sample(search, search.query->state))
        return;
    watch_ != nullptr ? static_cast<void>(watch_->enter("iterate: nearest")) : static_cast<void>(0);
    Motion *nearest = nn_->nearest(search.query);
    const double d = si_->distance(nearest->state, search.query->state);
    if (!(d > 0.0))
        return;
    if (d > maxDistance_)
        si_->getStateSpace()->interpolate(nearest->state, search.query->state, maxDistance_ / d, search.extended);
    else
        si_->copyState(search.extended, search.query->state);
    if (ptc)
        return;
    // The robot moves from child to parent: check in that direction (the new state itself first).
    if (si_->isValid(search.extended) && si_->checkMotion(search.extended, nearest->state))
        insertState(search.extended, nearest, ptc);
}

void DRRTstar::recordBest(Search &search, Motion *target)
{
    const TerminationWatch::Phase phase(watch_, "record best");
    search.best = target;
    search.bestCost = target->cost;
    search.bestPath = branchPath(target);
    const std::uint64_t mark = ++stamp_;
    std::size_t reused = 0;
    for (Motion *motion = target; motion != nullptr; motion = motion->parent)
    {
        motion->used = mark;
        if (motion->created != epoch_)
            ++reused;
    }
    search.bestReused = reused;
    search.bestMark = mark;
    bestCost_ = target->cost;
    // The target's node is a copy of the configuration (or a node at distance 0 from it): exactly it.
    if (search.configuration != nullptr && !startAtConfiguration(*search.bestPath, search.configuration))
        return;  // cannot happen: the states are equal
    if (search.reports != nullptr)
        search.reports->report(*search.bestPath);
}

std::size_t DRRTstar::countReused(const Search &search) const
{
    const TerminationWatch::Phase phase(watch_, "count reused");
    std::size_t reused = search.bestReused;
    for (const auto &motion : motions_)
        if (motion->created != epoch_ && motion->reattached == epoch_ && motion->cost < INF &&
            motion->used != search.bestMark)
            ++reused;
    return reused;
}

void DRRTstar::run(Search &search, const ob::PlannerTerminationCondition &ptc)
{
    if (!sampler_)
        sampler_ = si_->allocStateSampler();
    Motion query(si_);
    ScopedState centre(si_);
    ScopedState extended(si_);
    search.query = &query;
    search.centre = centre.get();
    search.extended = extended.get();

    // Only a path threshold of the user's objective can end solve() early (the tree's costs are lengths).
    std::shared_ptr<ob::OptimizationObjective> threshold;
    if (search.solving && pdef_->hasOptimizationObjective())
    {
        threshold = pdef_->getOptimizationObjective();
        if (!std::dynamic_pointer_cast<ob::PathLengthOptimizationObjective>(threshold))
        {
            OMPL_WARN("%s: the tree optimizes path length, not '%s'; its cost threshold is ignored", getName().c_str(),
                      threshold->getDescription().c_str());
            threshold.reset();
        }
    }

    unsigned int improving = 0;
    while (!ptc)
    {
        // A target that became cheaper is verified and reported before anything else.
        {
            const TerminationWatch::Phase phase(watch_, "verify");
            bool interrupted = false;
            for (Motion *target : search.targets)
            {
                if (!(target->cost < search.bestCost))
                    continue;
                const BranchCheck check = verifyBranch(target, ptc);
                if (check == BranchCheck::VALID)
                    recordBest(search, target);
                interrupted = interrupted || check == BranchCheck::INTERRUPTED;
            }
            if (interrupted)
                break;
        }
        // A safe point: marked nodes are deleted and the detached roots reconnected.
        {
            const TerminationWatch::Phase phase(watch_, "safe point");
            flushRemovals();
            completeNeighborRebuild(ptc);
            reconnect(ptc);
            if (roots_.empty() && !ensureRoots(ptc))
                break;
        }
        const TerminationWatch::Phase phase(watch_, "improve");

        if (search.bestCost < INF)
        {
            double lowerBound = INF;
            for (const Motion *target : search.targets)
                for (const Motion *root : roots_)
                    lowerBound = std::min(lowerBound, si_->distance(target->state, root->state));
            if (search.bestCost <= lowerBound * (1.0 + LOWER_BOUND_TOLERANCE))
                break;  // the straight line
            if (search.best != nullptr && threshold && threshold->isSatisfied(ob::Cost(search.bestCost)))
                break;
            if (improvementIterations_ > 0 && improving >= improvementIterations_)
                break;
            ++improving;
        }
        iterate(search, ptc);
    }
    flushRemovals();
    search.query = nullptr;
    search.centre = nullptr;
    search.extended = nullptr;
}

void DRRTstar::queueDetachedRoots()
{
    // Only once the last round is through: requeued every call, the same subtrees would be retried first each time
    // and use up the budget, while the rest waited (and the search with them).
    if (!pendingReconnect_.empty())
        return;
    for (const auto &motion : motions_)
        if (motion->parent == nullptr && !motion->goalRoot)
            pendingReconnect_.push_back(motion.get());
}

void DRRTstar::dropDetached()
{
    const TerminationWatch::Phase phase(watch_, "drop detached");
    flushRemovals();
    std::vector<Motion *> doomed;
    for (const auto &motion : motions_)
        if (!(motion->cost < INF))
            doomed.push_back(motion.get());
    removeMotions(doomed);
    pendingReconnect_.clear();
}

// ---- solve ----

void DRRTstar::collectStarts(const ob::PlannerTerminationCondition &ptc)
{
    takeStarts();
    startNodes_.resize(startStates_.size(), nullptr);
    for (std::size_t i = 0; i < startStates_.size(); ++i)
    {
        if (startNodes_[i] != nullptr && stateValid(startNodes_[i]))
            continue;
        flushRemovals();
        if (si_->satisfiesBounds(startStates_[i]) && si_->isValid(startStates_[i]))
            startNodes_[i] = insertTarget(startStates_[i], ptc);
    }
}

ob::PlannerStatus DRRTstar::solve(const ob::PlannerTerminationCondition &ptc)
{
    ob::PlannerStatus status;
    if (!beginSolve(status))
        return status;
    if (!ensureRoots(ptc))
    {
        if (ptc)
            return ob::PlannerStatus::TIMEOUT;
        OMPL_ERROR("%s: no valid goal state to root the tree at", getName().c_str());
        return ob::PlannerStatus::INVALID_GOAL;
    }
    queueDetachedRoots();
    reconnect(ptc);
    collectStarts(ptc);

    IntermediatePaths reports(*this);
    Search search;
    search.solving = true;
    search.reports = &reports;
    for (Motion *node : startNodes_)
        if (node != nullptr)
            search.targets.push_back(node);
    if (search.targets.empty())
    {
        OMPL_ERROR("%s: there are no valid initial states", getName().c_str());
        return ob::PlannerStatus::INVALID_START;
    }
    OMPL_DEBUG("%s: starting with a tree of %zu nodes", getName().c_str(), motions_.size());
    run(search, ptc);
    if (!keepDetached_)
        dropDetached();
    if (search.best == nullptr)
        return roots_.empty() && !ptc ? ob::PlannerStatus::INVALID_GOAL : ob::PlannerStatus::TIMEOUT;

    auto path = search.bestPath;
    if (simplify_ && simplifyPath(*path, ptc))
        reports.report(*path);
    OMPL_DEBUG("%s: solution of cost %g, tree of %zu nodes", getName().c_str(), search.bestCost, motions_.size());
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
}

// ---- replan ----

ReplanResult DRRTstar::replan(const ReplanRequest &request, const ob::PlannerTerminationCondition &budget)
{
    // Every step below gets the watched condition; a long stretch without a check is reported however the call
    // returns.
    TerminationWatch watch(budget);
    const ob::PlannerTerminationCondition &ptc = watch.condition();
    const TerminationWatch::Ending ending(watch, getName(), MAX_CHECK_GAP);
    struct Forget  // the steps see the watch for this call only
    {
        TerminationWatch *&current;
        ~Forget()
        {
            current = nullptr;
        }
    } forget{watch_};
    watch_ = &watch;

    ReplanResult result;
    watch.enter("begin");
    if (beginReplan(request, result))
        return result;
    const ob::State *configuration = request.configuration();
    const bool obstructed = request.obstructed();
    if (!obstructed && !getContinuous())
    {
        result.status = ReplanStatus::KEPT_PATH;
        return result;
    }

    const auto finish = [&](ReplanStatus status)
    {
        result.status = status;
        result.statistics.nodesAdded = callAdded_;
        result.statistics.nodesRemoved = callRemoved_;
        result.statistics.iterations = callIterations_;
        return result;
    };
    watch.enter("ensure roots");
    if (!ensureRoots(ptc))
        return finish(ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED);

    // Each better path is handed out as soon as it is known; on a free request only those shorter than the current
    // path (search.bestCost below).
    IntermediatePaths reports(*this);
    if (!obstructed)
        reports.setLengthBound(request.cost());
    // The robot waits for its first path: a bidirectional search gives one before the tree's repair.
    std::shared_ptr<og::PathGeometric> connected;
    if (obstructed && connectFirst_ > 0)
    {
        watch.enter("connect first");
        connected = connectFirst(configuration, ptc);
        if (connected)
        {
            reports.report(*connected);
            watch.enter("connect first: shortcut");
            if (simplifyPath(*connected, ptc))
                reports.report(*connected);
        }
    }

    // The tree is repaired around the obstruction; the subtrees it cuts off are reconnected first, then those
    // detached before (the scene may have changed since).
    watch.enter("invalidate");
    completeNeighborRebuild(ptc);  // one that the last call's removals began
    if (obstructed)
        invalidate(request, ptc);
    watch.enter("flush");
    flushRemovals();
    completeNeighborRebuild(ptc);
    queueDetachedRoots();
    watch.enter("ensure roots");
    if (roots_.empty() && !ensureRoots(ptc))
        return finish(ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED);

    Search search;
    search.reports = &reports;
    search.configuration = configuration;
    watch.enter("insert target");
    Motion *target = insertTarget(configuration, ptc);
    search.targets.push_back(target);
    // The subtree that holds the configuration is reconnected first, so that a path comes as soon as it is attached
    // (the first step of run() verifies and reports it); the other detached subtrees follow at the safe points.
    reconnect(ptc, target);
    if (connected)
        graft(*connected, target);
    if (obstructed)
    {
        // The blocked stretch: from the state before the first obstructed edge to the state after the last one.
        std::size_t first = request.edgeCosts.size();
        std::size_t last = 0;
        for (std::size_t i = 0; i < request.edgeCosts.size(); ++i)
        {
            if (request.edgeCosts[i] == INF)
            {
                first = std::min(first, i);
                last = i;
            }
        }
        search.stretch = std::make_shared<og::PathGeometric>(si_);
        for (std::size_t i = first; i <= last + 1; ++i)
            search.stretch->append(request.path->getState(i));
        search.stretchLength = search.stretch->length();
        search.localRadius = std::max(
            localRadius_ * maxDistance_,
            LOCAL_BALL_FACTOR * 0.5 * si_->distance(request.path->getState(first), request.path->getState(last + 1)));
    }
    else
        search.bestCost = request.cost();  // continuous: only a shorter branch is a new path

    watch.enter("run");
    run(search, ptc);
    watch.enter("result");
    lastTarget_ = target;
    // The first path stays the answer unless the tree verified a shorter branch (a grafted one is the same path);
    // it reuses no node of the tree.
    const bool firstPathStays =
        connected && (search.best == nullptr || connected->length() < search.bestCost * (1.0 - 1e-9));
    const std::size_t reused = search.best != nullptr && !firstPathStays ? countReused(search) : 0;
    if (!keepDetached_)
        dropDetached();
    result.statistics.nodesReused = reused;
    if (firstPathStays)
    {
        result.path = connected;
        bestCost_ = connected->length();
        return finish(ReplanStatus::NEW_PATH);
    }
    if (search.best != nullptr)
    {
        result.path = search.bestPath;
        watch.enter("simplify");
        if (simplify_ && simplifyPath(*result.path, ptc))
            reports.report(*result.path);
        OMPL_DEBUG("%s: path of cost %g, tree of %zu nodes", getName().c_str(), search.bestCost, motions_.size());
        return finish(ReplanStatus::NEW_PATH);
    }
    if (!obstructed)
        return finish(ReplanStatus::KEPT_PATH);
    return finish(ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED);
}

std::shared_ptr<og::PathGeometric> DRRTstar::connectFirst(const ob::State *configuration,
                                                          const ob::PlannerTerminationCondition &ptc)
{
    // A call whose budget is spent already does not start it: its check of the start state would be refused, and
    // it would log that the start is invalid.
    if (ptc)
        return nullptr;
    if (!connector_)
        connector_ = std::make_shared<og::RRTConnect>(si_);
    connector_->setRange(maxDistance_);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
    pdef->addStartState(configuration);
    pdef->setGoal(pdef_->getGoal());
    connector_->clear();
    connector_->setProblemDefinition(pdef);
    // RRTConnect looks at its condition once per iteration.
    unsigned int looks = 0;
    const ob::PlannerTerminationCondition bounded([&] { return ptc() || ++looks > connectFirst_; });
    if (connector_->solve(bounded) != ob::PlannerStatus::EXACT_SOLUTION)
        return nullptr;
    auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
    if (!path || path->getStateCount() < 2 || si_->distance(path->getState(0), configuration) != 0.0)
        return nullptr;
    return path;
}

void DRRTstar::graft(const og::PathGeometric &path, Motion *target)
{
    const TerminationWatch::Phase phase(watch_, "graft");
    const std::size_t n = path.getStateCount();
    if (!(path.length() < target->cost))
        return;
    // No tree edge is longer than the range (the re-checks around an obstruction stay local): a shortcut path's
    // longer segments get states in between, on segments found valid.
    og::PathGeometric branch(si_);
    branch.append(path.getState(0));
    ScopedState between(si_);
    for (std::size_t i = 0; i + 1 < n; ++i)
    {
        const double length = si_->distance(path.getState(i), path.getState(i + 1));
        const auto pieces = static_cast<unsigned int>(std::ceil(length / maxDistance_ * (1.0 - 1e-9)));
        for (unsigned int k = 1; k < pieces; ++k)
        {
            si_->getStateSpace()->interpolate(path.getState(i), path.getState(i + 1), static_cast<double>(k) / pieces,
                                              between.get());
            branch.append(between.get());
        }
        branch.append(path.getState(i + 1));
    }
    const std::size_t count = branch.getStateCount();
    const ob::State *goal = branch.getState(count - 1);
    Motion *parent = nullptr;
    for (Motion *root : roots_)
        if (si_->distance(root->state, goal) == 0.0)
            parent = root;
    if (parent == nullptr)
        parent = addRoot(goal);
    // RRTConnect checked every state and edge of the path on this call's snapshot, in the direction of travel.
    for (std::size_t i = count - 2; i >= 1; --i)
    {
        Motion *motion = addMotion(branch.getState(i), parent);
        motion->stateChecked = checkEpoch_;
        motion->checked = checkEpoch_;
        parent = motion;
    }
    setParent(target, parent, opt_->motionCost(target->state, parent->state).value());
    target->checked = checkEpoch_;
}

// ---- planner data ----

void DRRTstar::getPlannerData(ob::PlannerData &data) const
{
    std::vector<const Motion *> starts(startNodes_.begin(), startNodes_.end());
    starts.push_back(lastTarget_);
    exportTree(data, starts, true, DETACHED_VERTEX_TAG);
    std::size_t detached = 0;
    for (const auto &motion : motions_)
        if (!(motion->cost < INF))
            ++detached;
    data.properties["detached nodes INTEGER"] = std::to_string(detached);
    data.properties["best cost REAL"] = ompl::toString(bestCost_.load());
}
}  // namespace ompl_replan::planners
