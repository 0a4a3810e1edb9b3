// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/DRRTstar.h"

#include "ompl_replan/Exception.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/tools/config/SelfConfig.h>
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
// Motion checks spent on choosing the parent of a new node, cheapest candidate first (the RRT* choice, bounded so
// that a node behind a new obstacle does not test its whole neighbourhood).
constexpr unsigned int PARENT_ATTEMPTS = 16;
// Detached neighbours one rewiring tries to adopt, nearest first.
constexpr unsigned int ADOPT_ATTEMPTS = 8;
// Reconnection searches a detached subtree within this many ranges of its root.
constexpr double RECONNECT_RADIUS = 2.0;
// Goal samples tried when the tree has no root.
constexpr unsigned int MAX_ROOT_ATTEMPTS = 100;
// Samples tried per iteration for one inside the informed set, when it is rejection-sampled.
constexpr unsigned int REJECTION_ATTEMPTS = 100;
// Attempts of the direct informed sampler per sample.
constexpr unsigned int INFORMED_ATTEMPTS = 100;
// The reference's local ball: 1.1 times half the distance between the ends of the blocked stretch.
constexpr double LOCAL_BALL_FACTOR = 1.1;
// Edges of the range's length, up to rounding (steps are interpolated to exactly the range), count as within it.
constexpr double RANGE_TOLERANCE = 1e-9;
// A branch within this relative distance of the straight line cannot be improved.
constexpr double LOWER_BOUND_TOLERANCE = 1e-9;
// First neighbourhood size searched for the nearest attached node (multiplied by 4 until one is found).
constexpr std::size_t NEAREST_ATTACHED_K = 8;

/** Frees a state allocated for the duration of a scope. */
class ScopedState
{
public:
    explicit ScopedState(const ob::SpaceInformationPtr &si) : si_(si.get()), state_(si->allocState())
    {
    }
    ~ScopedState()
    {
        si_->freeState(state_);
    }
    ScopedState(const ScopedState &) = delete;
    ScopedState &operator=(const ScopedState &) = delete;
    ob::State *get() const
    {
        return state_;
    }

private:
    ob::SpaceInformation *si_;
    ob::State *state_;
};

/** Orders (key, node) pairs by key alone, so that ties keep a deterministic order. */
template <typename T>
bool keyLess(const std::pair<double, T> &a, const std::pair<double, T> &b)
{
    return a.first < b.first;
}

}  // namespace

// ---- Motion ----

bool DRRTstar::candidateGreater(const Candidate &a, const Candidate &b)
{
    return a.key > b.key;  // a min-heap on the key
}

DRRTstar::Motion::Motion(const ob::SpaceInformationPtr &si) : state(si->allocState()), si_(si.get())
{
}

DRRTstar::Motion::~Motion()
{
    si_->freeState(state);
}

// ---- construction and settings ----

DRRTstar::DRRTstar(const ob::SpaceInformationPtr &si) : Replanner(si, "DRRTstar")
{
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = false;
    specs_.optimizingPaths = true;
    specs_.canReportIntermediateSolutions = true;
    specs_.directed = true;
    trigger_ = ReplanTrigger::ON_OBSTRUCTION;
    opt_ = std::make_shared<ob::PathLengthOptimizationObjective>(si_);

    declareParam<double>("range", this, &DRRTstar::setRange, &DRRTstar::getRange, "0.:1.:10000.");
    declareParam<double>("goal_bias", this, &DRRTstar::setGoalBias, &DRRTstar::getGoalBias, "0.:.05:1.");
    declareParam<double>("rewire_factor", this, &DRRTstar::setRewireFactor, &DRRTstar::getRewireFactor, "1.0:0.01:2.0");
    declareParam<bool>("use_k_nearest", this, &DRRTstar::setKNearest, &DRRTstar::getKNearest, "0,1");
    declareParam<double>("local_bias", this, &DRRTstar::setLocalBias, &DRRTstar::getLocalBias, "0.:.05:1.");
    declareParam<double>("local_radius", this, &DRRTstar::setLocalRadius, &DRRTstar::getLocalRadius, "0.:.1:10.");
    declareParam<double>("recheck_radius", this, &DRRTstar::setRecheckRadius, &DRRTstar::getRecheckRadius, "0.:.1:10.");
    declareParam<unsigned int>("improvement_iterations", this, &DRRTstar::setImprovementIterations,
                               &DRRTstar::getImprovementIterations, "0:1:1000000");
    declareParam<bool>("simplify", this, &DRRTstar::setSimplify, &DRRTstar::getSimplify, "0,1");
    declareParam<bool>("keep_detached", this, &DRRTstar::setKeepDetached, &DRRTstar::getKeepDetached, "0,1");
    declareParam<bool>("continuous", this, &DRRTstar::setContinuous, &DRRTstar::getContinuous, "0,1");

    addPlannerProgressProperty("tree size INTEGER", [this] { return std::to_string(treeSize_.load()); });
    addPlannerProgressProperty("iterations INTEGER", [this] { return std::to_string(iterations_.load()); });
    addPlannerProgressProperty("replans INTEGER", [this] { return std::to_string(replans_.load()); });
    addPlannerProgressProperty("best cost REAL", [this] { return ompl::toString(bestCost_.load()); });
}

DRRTstar::~DRRTstar()
{
    freeTree();
    freeStarts();
}

void DRRTstar::setRange(double distance)
{
    if (!(distance >= 0.0))
        throw Exception(getName(), "range must not be negative (got " + ompl::toString(distance) + ")");
    maxDistance_ = distance;
}

void DRRTstar::setGoalBias(double goalBias)
{
    if (!(goalBias >= 0.0 && goalBias <= 1.0))
        throw Exception(getName(), "goal_bias must lie in [0, 1] (got " + ompl::toString(goalBias) + ")");
    goalBias_ = goalBias;
}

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
    Replanner::setup();
    ompl::tools::SelfConfig sc(si_, getName());
    sc.configurePlannerRange(maxDistance_);
    if (!nn_)
    {
        // Deleted nodes are handed over to the structure, which frees them once it no longer refers to them.
        nn_ = std::make_shared<DeferredRemovalNearestNeighbors<Motion *>>(
            [this] { return ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion *>(this); },
            [](Motion *const &motion) { delete motion; });
        for (const auto &motion : motions_)
            nn_->add(motion.get());
    }
    nn_->setDistanceFunction([this](const Motion *a, const Motion *b) { return si_->distance(a->state, b->state); });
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
    if (nn_)
        nn_->clear();
    roots_.clear();
    pendingRemoval_.clear();
    pendingReconnect_.clear();
    motions_.clear();
    std::fill(startNodes_.begin(), startNodes_.end(), nullptr);
    lastTarget_ = nullptr;
    maxEdgeLength_ = 0.0;
    treeSize_ = 0;
    bestCost_ = INF;
}

void DRRTstar::freeStarts()
{
    for (ob::State *state : startStates_)
        si_->freeState(state);
    startStates_.clear();
    startNodes_.clear();
    startsFrom_ = nullptr;
}

void DRRTstar::clear()
{
    Replanner::clear();
    sampler_.reset();
    freeTree();
    freeStarts();
    treeGoal_.reset();
    replans_ = 0;
    iterations_ = 0;
}

void DRRTstar::clearQuery()
{
    ob::Planner::clear();  // the start and goal states this planner has taken from pdef_
    freeStarts();
}

void DRRTstar::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
{
    Replanner::setProblemDefinition(pdef);
    if (pdef.get() != startsFrom_)
        freeStarts();
}

// ---- tree bookkeeping ----

ob::GoalSampleableRegion *DRRTstar::sampleableGoal() const
{
    if (!pdef_ || !pdef_->getGoal())
        throw Exception(getName(), "no problem definition with a goal; call setProblemDefinition() first");
    auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (goal == nullptr)
        throw Exception(getName(), "the goal must be a GoalSampleableRegion (the tree is rooted at goal states)");
    return goal;
}

void DRRTstar::syncGoal()
{
    if (treeGoal_ != pdef_->getGoal())
    {
        freeTree();
        treeGoal_ = pdef_->getGoal();
    }
}

void DRRTstar::beginCall()
{
    ++epoch_;
    callAdded_ = 0;
    callRemoved_ = 0;
    callIterations_ = 0;
    pendingRemoval_.clear();
    pendingReconnect_.clear();
}

DRRTstar::Motion *DRRTstar::addMotion(const ob::State *state, Motion *parent, bool goalRoot)
{
    auto owned = std::make_unique<Motion>(si_);
    Motion *motion = owned.get();
    si_->copyState(motion->state, state);
    motion->created = epoch_;
    motion->index = motions_.size();
    motion->goalRoot = goalRoot;
    motions_.push_back(std::move(owned));
    nn_->add(motion);
    ++callAdded_;
    treeSize_ = motions_.size();
    if (goalRoot)
    {
        motion->cost = 0.0;
        roots_.push_back(motion);
    }
    else if (parent != nullptr)
        setParent(motion, parent, opt_->motionCost(state, parent->state).value());
    return motion;
}

void DRRTstar::setParent(Motion *child, Motion *parent, double incCost)
{
    if (child->parent != nullptr)
    {
        auto &siblings = child->parent->children;
        siblings.erase(std::find(siblings.begin(), siblings.end(), child));
    }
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
    auto &siblings = child->parent->children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), child));
    child->parent = nullptr;
    updateSubtreeCosts(child);
    pendingReconnect_.push_back(child);
}

void DRRTstar::updateSubtreeCosts(Motion *top)
{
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
    if (motion->invalid == epoch_)
        return false;
    if (motion->stateChecked == epoch_)
        return true;
    if (!si_->isValid(motion->state))
    {
        motion->invalid = epoch_;
        pendingRemoval_.push_back(motion);
        return false;
    }
    motion->stateChecked = epoch_;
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
        {
            auto &siblings = motion->parent->children;
            siblings.erase(std::find(siblings.begin(), siblings.end(), motion));
        }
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
    for (Motion *motion : doomed)
    {
        // Swap with the last node and drop it (the moved node gets the freed index).
        const std::size_t index = motion->index;
        if (index + 1 != motions_.size())
        {
            std::swap(motions_[index], motions_.back());
            motions_[index]->index = index;
        }
        motions_.back().release();  // nn_ frees it
        motions_.pop_back();
    }
    callRemoved_ += doomed.size();
    treeSize_ = motions_.size();
    return doomed.size();
}

bool DRRTstar::ensureRoots(const ob::PlannerTerminationCondition &ptc)
{
    // Roots whose state has become invalid go (their subtrees are detached).
    for (Motion *root : roots_)
        if (root->checked != epoch_ && stateValid(root))
            root->checked = epoch_;
    flushRemovals();
    if (!roots_.empty())
        return true;
    ob::GoalSampleableRegion *goal = sampleableGoal();
    if (!goal->canSample())
        return false;
    const bool countable = goal->hasType(ob::GOAL_STATES);
    const unsigned int attempts = std::min(goal->maxSampleCount(), MAX_ROOT_ATTEMPTS);
    ScopedState sample(si_);
    for (unsigned int i = 0; i < attempts && !ptc; ++i)
    {
        goal->sampleGoal(sample.get());
        if (!si_->satisfiesBounds(sample.get()) || !si_->isValid(sample.get()))
            continue;
        Motion *root = addMotion(sample.get(), nullptr, true);
        root->stateChecked = epoch_;
        root->checked = epoch_;
        if (!countable)
            break;
    }
    return !roots_.empty();
}

// ---- neighbourhoods and rewiring ----

void DRRTstar::getNeighbors(Motion *motion, std::vector<Motion *> &neighbors) const
{
    const auto card = static_cast<double>(nn_->size() + 1u);
    if (useKNearest_)
    {
        // Edges are never longer than the range, so that the region re-checked around an obstruction stays local.
        const auto k = static_cast<unsigned int>(std::ceil(k_rrt_ * std::log(card)));
        nn_->nearestK(motion, k, neighbors);
        const double reach = maxDistance_ * (1.0 + RANGE_TOLERANCE);
        neighbors.erase(std::remove_if(neighbors.begin(), neighbors.end(),
                                       [this, motion, reach](const Motion *n)
                                       { return si_->distance(n->state, motion->state) > reach; }),
                        neighbors.end());
    }
    else
    {
        const double r =
            std::min(maxDistance_ * (1.0 + RANGE_TOLERANCE),
                     r_rrt_ * std::pow(std::log(card) / card, 1.0 / static_cast<double>(si_->getStateDimension())));
        nn_->nearestR(motion, r, neighbors);
    }
}

DRRTstar::Motion *DRRTstar::nearestAttached(Motion *motion) const
{
    std::vector<Motion *> near;
    for (std::size_t k = NEAREST_ATTACHED_K;; k *= 4)
    {
        nn_->nearestK(motion, k, near);
        for (Motion *candidate : near)
            if (candidate != motion && candidate->cost < INF && candidate->invalid != epoch_)
                return candidate;
        if (near.size() < k)
            return nullptr;
    }
}

void DRRTstar::propagate(std::vector<Candidate> &heap, const ob::PlannerTerminationCondition &ptc)
{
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
        if (x->visited == stamp || !(x->cost < INF) || x->invalid == epoch_)
            continue;
        x->visited = stamp;
        rewireAround(x, heap, ptc, rewire);
    }
}

void DRRTstar::rewireAround(Motion *x, std::vector<Candidate> &heap, const ob::PlannerTerminationCondition &ptc,
                            bool rewire, const std::vector<Motion *> *known)
{
    std::vector<Motion *> own;
    if (known == nullptr)
        getNeighbors(x, own);
    const std::vector<Motion *> &neighbors = known != nullptr ? *known : own;
    std::vector<std::pair<double, Motion *>> detached;
    for (Motion *n : neighbors)
    {
        if (n == x || n == x->parent || n->goalRoot || n->invalid == epoch_)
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
                    n->checked = epoch_;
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
        if (n->cost < INF || n->invalid == epoch_)
            continue;  // adopted meanwhile with a subtree above it, or found invalid
        if (ptc)
            return;
        ++attempts;
        if (edgeValid(n, x))
        {
            setParent(n, x, candidate.first);
            n->checked = epoch_;
            heap.push_back({n->cost, n, false});
            std::push_heap(heap.begin(), heap.end(), candidateGreater);
        }
    }
}

bool DRRTstar::tryAttach(Motion *orphan, unsigned int attempts, const ob::PlannerTerminationCondition &ptc)
{
    if (!stateValid(orphan))
        return false;
    std::vector<Motion *> neighbors;
    getNeighbors(orphan, neighbors);
    std::vector<std::pair<double, Motion *>> candidates;
    for (Motion *n : neighbors)
        if (n->cost < INF && n->invalid != epoch_)  // attached, so not in the orphan's subtree
            candidates.emplace_back(n->cost + opt_->motionCost(orphan->state, n->state).value(), n);
    std::stable_sort(candidates.begin(), candidates.end(), keyLess<Motion *>);
    unsigned int tried = 0;
    for (const auto &candidate : candidates)
    {
        if (tried++ >= attempts || ptc)
            return false;
        if (candidate.second->invalid != epoch_ && si_->checkMotion(orphan->state, candidate.second->state))
        {
            setParent(orphan, candidate.second, opt_->motionCost(orphan->state, candidate.second->state).value());
            orphan->checked = epoch_;
            return true;
        }
    }
    return false;
}

void DRRTstar::reconnect(const ob::PlannerTerminationCondition &ptc)
{
    if (pendingReconnect_.empty())
        return;
    std::vector<Motion *> detachedRoots;
    detachedRoots.swap(pendingReconnect_);
    // Each detached subtree is searched breadth-first from its root, within two ranges of the root (around the
    // cut): a node that reaches a valid attached neighbour is hung under the cheapest one with its subtree; the
    // children of one that does not are tried next.
    std::vector<Candidate> heap;
    std::vector<Motion *> queue;
    for (Motion *root : detachedRoots)
    {
        if (ptc)
            break;
        if (root->cost < INF || root->parent != nullptr || root->invalid == epoch_)
            continue;  // re-attached or hung elsewhere since, or about to be deleted
        queue.assign(1, root);
        for (std::size_t next = 0; next < queue.size() && !ptc; ++next)
        {
            Motion *orphan = queue[next];
            if (orphan->cost < INF || orphan->invalid == epoch_)
                continue;
            if (tryAttach(orphan, PARENT_ATTEMPTS, ptc))
            {
                heap.push_back({orphan->cost, orphan, false});
                continue;
            }
            if (orphan->invalid == epoch_)
                continue;  // its children come back as detached roots when it is deleted
            for (Motion *child : orphan->children)
                if (si_->distance(child->state, root->state) <= RECONNECT_RADIUS * maxDistance_)
                    queue.push_back(child);
        }
    }
    // The re-attached nodes adopt their detached neighbours, which do the same in turn.
    propagate(heap, ptc);
}

DRRTstar::Motion *DRRTstar::insertState(const ob::State *state, Motion *fallback,
                                        const ob::PlannerTerminationCondition &ptc)
{
    Motion query(si_);
    si_->copyState(query.state, state);
    std::vector<Motion *> neighbors;
    getNeighbors(&query, neighbors);
    std::vector<std::pair<double, Motion *>> candidates;
    for (Motion *n : neighbors)
        if (n->cost < INF && n->invalid != epoch_)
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
    motion->stateChecked = epoch_;
    motion->checked = epoch_;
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
    Motion query(si_);
    si_->copyState(query.state, state);
    if (nn_->size() > 0)
    {
        Motion *nearest = nn_->nearest(&query);
        if (si_->distance(nearest->state, state) == 0.0 && nearest->invalid != epoch_)
        {
            nearest->stateChecked = epoch_;
            return nearest;
        }
    }

    Motion *target = addMotion(state, nullptr);
    target->stateChecked = epoch_;
    target->checked = epoch_;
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
        if (n != target && !(n->cost < INF) && n->invalid != epoch_)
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

// ---- invalidation and verification ----

void DRRTstar::invalidate(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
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
    Motion query(si_);
    std::vector<Motion *> near;
    const og::PathGeometric &path = *request.path;
    for (std::size_t i = 0; i < request.edgeCosts.size() && !ptc; ++i)
    {
        if (request.edgeCosts[i] != INF)
            continue;
        const ob::State *a = path.getState(i);
        const ob::State *b = path.getState(i + 1);
        const auto pieces = static_cast<unsigned int>(std::max(1.0, std::ceil(si_->distance(a, b) / spacing)));
        for (unsigned int j = 0; j <= pieces; ++j)
        {
            si_->getStateSpace()->interpolate(a, b, static_cast<double>(j) / pieces, query.state);
            nn_->nearestR(&query, radius, near);
            for (Motion *motion : near)
            {
                const double d = si_->distance(motion->state, query.state);
                consider(motion, query.state, d);  // its edge to the parent
                for (Motion *child : motion->children)
                    consider(child, query.state, si_->distance(child->state, query.state));  // those to its children
            }
        }
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [&bound](const Motion *x, const Motion *y) { return bound[x->index] < bound[y->index]; });

    // Check; the invalid edges are cut after all checks, the invalid states deleted at the next safe point.
    std::vector<Motion *> cut;
    std::size_t checked = 0;
    for (Motion *motion : candidates)
    {
        if (ptc)
            break;
        ++checked;
        if (motion->checked == epoch_ || !stateValid(motion))
            continue;
        if (motion->parent == nullptr || si_->checkMotion(motion->state, motion->parent->state))
            motion->checked = epoch_;
        else
            cut.push_back(motion);
    }
    for (Motion *motion : cut)
        detach(motion);
    OMPL_DEBUG("%s: %zu of %zu edges re-checked, %zu cut, %zu states invalid", getName().c_str(), checked,
               candidates.size(), cut.size(), pendingRemoval_.size());
}

DRRTstar::BranchCheck DRRTstar::verifyBranch(Motion *leaf, const ob::PlannerTerminationCondition &ptc)
{
    for (Motion *motion = leaf; motion != nullptr; motion = motion->parent)
    {
        if (motion->checked == epoch_)
            continue;
        if (ptc)
            return BranchCheck::INTERRUPTED;
        if (!stateValid(motion))
            return BranchCheck::INVALID;  // deleted at the next safe point, its children detached
        if (motion->parent == nullptr || si_->checkMotion(motion->state, motion->parent->state))
            motion->checked = epoch_;
        else
        {
            detach(motion);
            return BranchCheck::INVALID;
        }
    }
    return BranchCheck::VALID;
}

// ---- sampling and growth ----

double DRRTstar::heuristic(const ob::State *state, const std::vector<Motion *> &targets) const
{
    double toTarget = INF;
    for (const Motion *target : targets)
        toTarget = std::min(toTarget, si_->distance(target->state, state));
    double toRoot = INF;
    for (const Motion *root : roots_)
        toRoot = std::min(toRoot, si_->distance(state, root->state));
    return toTarget + toRoot;
}

std::shared_ptr<ob::InformedSampler> DRRTstar::allocInformedSampler(const Search &search) const
{
    // OMPL's direct sampler draws from prolate hyperspheroids in the Euclidean part of these spaces, a superset
    // of the informed set for their distances; every sample is checked against the exact heuristic.
    const int type = si_->getStateSpace()->getType();
    if ((type != ob::STATE_SPACE_REAL_VECTOR && type != ob::STATE_SPACE_SE2 && type != ob::STATE_SPACE_SE3) ||
        roots_.empty() || search.targets.empty())
        return nullptr;
    auto problem = std::make_shared<ob::ProblemDefinition>(si_);
    for (const Motion *target : search.targets)
        problem->addStartState(target->state);
    auto goals = std::make_shared<ob::GoalStates>(si_);
    for (const Motion *root : roots_)
        goals->addState(root->state);
    problem->setGoal(goals);
    problem->setOptimizationObjective(opt_);
    try
    {
        return opt_->allocInformedStateSampler(problem, INFORMED_ATTEMPTS);
    }
    catch (const ompl::Exception &e)
    {
        OMPL_DEBUG("%s: no direct informed sampler (%s); rejection sampling instead", getName().c_str(), e.what());
        return nullptr;
    }
}

bool DRRTstar::sample(Search &search, ob::State *state)
{
    const bool bounded = search.bestCost < INF;
    const bool local = search.stretch && rng_.uniform01() < localBias_;
    if (!local && bounded)
    {
        if (!search.informedTried)
        {
            search.informed = allocInformedSampler(search);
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
        Motion *source = target != nullptr ? nearestAttached(target) : nullptr;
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
                    target->checked = epoch_;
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

std::shared_ptr<og::PathGeometric> DRRTstar::branchPath(const Motion *leaf) const
{
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (const Motion *motion = leaf; motion != nullptr; motion = motion->parent)
        path->append(motion->state);
    return path;
}

void DRRTstar::recordBest(Search &search, Motion *target)
{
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
    if (search.solving && pdef_->getIntermediateSolutionCallback())
    {
        std::vector<const ob::State *> states;
        for (const Motion *motion = target; motion != nullptr; motion = motion->parent)
            states.push_back(motion->state);
        pdef_->getIntermediateSolutionCallback()(this, states, ob::Cost(target->cost));
    }
}

std::size_t DRRTstar::countReused(const Search &search) const
{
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
        // A safe point: marked nodes are deleted and the detached roots reconnected.
        flushRemovals();
        reconnect(ptc);
        if (roots_.empty() && !ensureRoots(ptc))
            break;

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

void DRRTstar::dropDetached()
{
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
    if (startsFrom_ != pdef_.get())
    {
        freeStarts();
        startsFrom_ = pdef_.get();
    }
    while (const ob::State *start = pis_.nextStart())
    {
        startStates_.push_back(si_->cloneState(start));
        startNodes_.push_back(nullptr);
    }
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
    checkValidity();
    if (dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get()) == nullptr)
    {
        OMPL_ERROR("%s: unknown type of goal (the tree is rooted at goal states)", getName().c_str());
        return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    }
    beginCall();
    syncGoal();
    if (!ensureRoots(ptc))
    {
        if (ptc)
            return ob::PlannerStatus::TIMEOUT;
        OMPL_ERROR("%s: no valid goal state to root the tree at", getName().c_str());
        return ob::PlannerStatus::INVALID_GOAL;
    }
    // Detached subtrees from earlier calls get another chance (the scene may have changed).
    for (const auto &motion : motions_)
        if (motion->parent == nullptr && !motion->goalRoot)
            pendingReconnect_.push_back(motion.get());
    reconnect(ptc);
    collectStarts(ptc);

    Search search;
    search.solving = true;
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
    if (simplify_)
        simplifyPath(*path, ptc);
    OMPL_DEBUG("%s: solution of cost %g, tree of %zu nodes", getName().c_str(), search.bestCost, motions_.size());
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
}

// ---- replan ----

void DRRTstar::validateRequest(const ReplanRequest &request) const
{
    checkRequest(request);
    sampleableGoal();
}

ReplanResult DRRTstar::replan(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    validateRequest(request);
    if (!isSetup())
        setup();
    ++replans_;
    beginCall();
    syncGoal();
    ReplanResult result;
    const ob::State *configuration = request.configuration();
    if (!si_->satisfiesBounds(configuration) || !si_->isValid(configuration))
    {
        OMPL_DEBUG("%s: the replanning configuration is invalid", getName().c_str());
        result.status = ReplanStatus::FAILED;
        return result;
    }
    if (pdef_->getGoal()->isSatisfied(configuration))
    {
        // Already there: the path is the configuration alone.
        result.path = std::make_shared<og::PathGeometric>(si_, configuration);
        result.status = ReplanStatus::NEW_PATH;
        return result;
    }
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
    if (!ensureRoots(ptc))
        return finish(ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED);

    // Detached subtrees from earlier calls get another chance, then the tree is repaired around the obstruction.
    for (const auto &motion : motions_)
        if (motion->parent == nullptr && !motion->goalRoot)
            pendingReconnect_.push_back(motion.get());
    if (obstructed)
        invalidate(request, ptc);
    flushRemovals();
    reconnect(ptc);
    if (roots_.empty() && !ensureRoots(ptc))
        return finish(ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED);

    Search search;
    Motion *target = insertTarget(configuration, ptc);
    search.targets.push_back(target);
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

    run(search, ptc);
    lastTarget_ = target;
    const std::size_t reused = search.best != nullptr ? countReused(search) : 0;
    if (!keepDetached_)
        dropDetached();
    result.statistics.nodesReused = reused;
    if (search.best != nullptr)
    {
        result.path = search.bestPath;
        if (simplify_)
            simplifyPath(*result.path, ptc);
        OMPL_DEBUG("%s: path of cost %g, tree of %zu nodes", getName().c_str(), search.bestCost, motions_.size());
        return finish(ReplanStatus::NEW_PATH);
    }
    if (!obstructed)
        return finish(ReplanStatus::KEPT_PATH);
    return finish(ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED);
}

// ---- planner data ----

void DRRTstar::getPlannerData(ob::PlannerData &data) const
{
    Replanner::getPlannerData(data);
    const auto tag = [](const Motion *motion) { return motion->cost < INF ? 0 : DETACHED_VERTEX_TAG; };
    for (const Motion *root : roots_)
        data.addGoalVertex(ob::PlannerDataVertex(root->state));
    for (const Motion *start : startNodes_)
        if (start != nullptr)
            data.addStartVertex(ob::PlannerDataVertex(start->state, tag(start)));
    if (lastTarget_ != nullptr)
        data.addStartVertex(ob::PlannerDataVertex(lastTarget_->state, tag(lastTarget_)));
    std::size_t detached = 0;
    for (const auto &motion : motions_)
    {
        if (!(motion->cost < INF))
            ++detached;
        if (motion->parent != nullptr)
            data.addEdge(ob::PlannerDataVertex(motion->state, tag(motion.get())),
                         ob::PlannerDataVertex(motion->parent->state, tag(motion->parent)), ob::PlannerDataEdge(),
                         ob::Cost(motion->incCost));
        else if (!motion->goalRoot)
            data.addVertex(ob::PlannerDataVertex(motion->state, tag(motion.get())));
    }
    data.properties["tree size INTEGER"] = std::to_string(motions_.size());
    data.properties["detached nodes INTEGER"] = std::to_string(detached);
    data.properties["replans INTEGER"] = std::to_string(replans_.load());
    data.properties["iterations INTEGER"] = std::to_string(iterations_.load());
    data.properties["best cost REAL"] = ompl::toString(bestCost_.load());
}
}  // namespace ompl_replan::planners
