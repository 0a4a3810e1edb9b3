// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/DRRT.h"

#include "ompl_replan/Exception.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/tools/config/SelfConfig.h>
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
// Goal samples tried when the tree has no root.
constexpr unsigned int MAX_ROOT_ATTEMPTS = 100;
// Tree nodes near a target tried for a direct connection at the start of grow().
constexpr std::size_t CONNECT_NEIGHBORS = 8;
// Uniform samples tried per iteration for one below a finite bound, when there is no informed sampler.
constexpr unsigned int REJECTION_ATTEMPTS = 100;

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
}  // namespace

// ---- Motion ----

DRRT::Motion::Motion(const ob::SpaceInformationPtr &si) : state(si->allocState()), si_(si.get())
{
}

DRRT::Motion::~Motion()
{
    si_->freeState(state);
}

// ---- construction and settings ----

DRRT::DRRT(const ob::SpaceInformationPtr &si) : DRRT(si, "DRRT")
{
}

DRRT::DRRT(const ob::SpaceInformationPtr &si, const std::string &name) : Replanner(si, name)
{
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = false;
    specs_.directed = true;
    trigger_ = ReplanTrigger::ON_OBSTRUCTION;

    declareParam<double>("range", this, &DRRT::setRange, &DRRT::getRange, "0.:1.:10000.");
    declareParam<double>("goal_bias", this, &DRRT::setGoalBias, &DRRT::getGoalBias, "0.:.05:1.");
    declareParam<bool>("simplify", this, &DRRT::setSimplify, &DRRT::getSimplify, "0,1");
    declareParam<bool>("recheck_all", this, &DRRT::setRecheckAll, &DRRT::getRecheckAll, "0,1");
    declareParam<double>("recheck_radius", this, &DRRT::setRecheckRadius, &DRRT::getRecheckRadius, "0.:.1:10.");

    addPlannerProgressProperty("tree size INTEGER", [this] { return std::to_string(treeSize_.load()); });
    addPlannerProgressProperty("iterations INTEGER", [this] { return std::to_string(iterations_.load()); });
    addPlannerProgressProperty("replans INTEGER", [this] { return std::to_string(replans_.load()); });
}

DRRT::~DRRT()
{
    freeTree();
    freeStarts();
}

void DRRT::setRange(double distance)
{
    if (!(distance >= 0.0))
        throw Exception(getName(), "range must not be negative (got " + ompl::toString(distance) + ")");
    maxDistance_ = distance;
}

void DRRT::setGoalBias(double goalBias)
{
    if (!(goalBias >= 0.0 && goalBias <= 1.0))
        throw Exception(getName(), "goal_bias must lie in [0, 1] (got " + ompl::toString(goalBias) + ")");
    goalBias_ = goalBias;
}

void DRRT::setRecheckRadius(double factor)
{
    if (!(factor >= 0.0))
        throw Exception(getName(), "recheck_radius must not be negative (got " + ompl::toString(factor) + ")");
    recheckRadius_ = factor;
}

void DRRT::setup()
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
}

void DRRT::freeTree()
{
    if (nn_)
        nn_->clear();
    roots_.clear();
    motions_.clear();
    solveLeaf_ = nullptr;
    lastLeaf_ = nullptr;
    maxEdgeLength_ = 0.0;
    treeSize_ = 0;
}

void DRRT::freeStarts()
{
    for (ob::State *state : startStates_)
        si_->freeState(state);
    startStates_.clear();
    startsFrom_ = nullptr;
}

void DRRT::clear()
{
    Replanner::clear();
    sampler_.reset();
    freeTree();
    freeStarts();
    treeGoal_.reset();
    replans_ = 0;
    iterations_ = 0;
}

void DRRT::clearQuery()
{
    ob::Planner::clear();  // the start and goal states this planner has taken from pdef_
    freeStarts();
    solveLeaf_ = nullptr;
}

void DRRT::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
{
    Replanner::setProblemDefinition(pdef);
    if (pdef.get() != startsFrom_)
    {
        freeStarts();
        solveLeaf_ = nullptr;
    }
}

// ---- tree bookkeeping ----

ob::GoalSampleableRegion *DRRT::sampleableGoal() const
{
    if (!pdef_ || !pdef_->getGoal())
        throw Exception(getName(), "no problem definition with a goal; call setProblemDefinition() first");
    auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (goal == nullptr)
        throw Exception(getName(), "the goal must be a GoalSampleableRegion (the tree is rooted at goal states)");
    return goal;
}

void DRRT::syncGoal()
{
    if (treeGoal_ != pdef_->getGoal())
    {
        freeTree();
        treeGoal_ = pdef_->getGoal();
    }
}

void DRRT::beginCall()
{
    ++epoch_;
    callAdded_ = 0;
    callRemoved_ = 0;
    callIterations_ = 0;
}

DRRT::Motion *DRRT::addMotion(const ob::State *state, Motion *parent)
{
    auto owned = std::make_unique<Motion>(si_);
    Motion *motion = owned.get();
    si_->copyState(motion->state, state);
    motion->parent = parent;
    motion->created = epoch_;
    motion->checked = epoch_;
    motion->index = motions_.size();
    if (parent != nullptr)
    {
        const double length = si_->distance(state, parent->state);
        motion->cost = parent->cost + length;
        maxEdgeLength_ = std::max(maxEdgeLength_, length);
        parent->children.push_back(motion);
    }
    else
        roots_.push_back(motion);
    motions_.push_back(std::move(owned));
    nn_->add(motion);
    ++callAdded_;
    treeSize_ = motions_.size();
    return motion;
}

bool DRRT::ensureRoots(const ob::PlannerTerminationCondition &ptc)
{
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
        addMotion(sample.get(), nullptr);
        if (!countable)
            break;
    }
    return !roots_.empty();
}

void DRRT::collectStarts()
{
    if (startsFrom_ != pdef_.get())
    {
        freeStarts();
        solveLeaf_ = nullptr;
        startsFrom_ = pdef_.get();
    }
    while (const ob::State *start = pis_.nextStart())
        startStates_.push_back(si_->cloneState(start));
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
        {
            auto &siblings = motion->parent->children;
            siblings.erase(std::find(siblings.begin(), siblings.end(), motion));
        }
        if (motion == solveLeaf_)
            solveLeaf_ = nullptr;
        if (motion == lastLeaf_)
            lastLeaf_ = nullptr;
        nn_->remove(motion);
    }
    for (Motion *motion : removed)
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
    callRemoved_ += removed.size();
    treeSize_ = motions_.size();
    return removed.size();
}

bool DRRT::checkEdge(Motion *motion) const
{
    // The motion validator checks the end state and the inside of a motion; the first state is checked here.
    const bool valid = motion->parent == nullptr ?
                           si_->isValid(motion->state) :
                           si_->isValid(motion->state) && si_->checkMotion(motion->state, motion->parent->state);
    if (valid)
        motion->checked = epoch_;
    return valid;
}

DRRT::BranchCheck DRRT::verifyBranch(Motion *leaf, const ob::PlannerTerminationCondition &ptc)
{
    for (Motion *motion = leaf; motion != nullptr; motion = motion->parent)
    {
        if (motion->checked == epoch_)
            continue;
        if (ptc)
            return BranchCheck::INTERRUPTED;
        if (!checkEdge(motion))
        {
            removeSubtrees({motion});
            return BranchCheck::INVALID;
        }
    }
    return BranchCheck::VALID;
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
        Motion query(si_);
        ScopedState from(si_);
        ScopedState to(si_);
        std::vector<Motion *> near;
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
            const double length = si_->distance(from.get(), to.get());
            const auto pieces = static_cast<unsigned int>(std::max(1.0, std::ceil(length / spacing)));
            for (unsigned int j = 0; j <= pieces; ++j)
            {
                si_->getStateSpace()->interpolate(from.get(), to.get(), static_cast<double>(j) / pieces, query.state);
                nn_->nearestR(&query, radius, near);
                for (Motion *motion : near)
                {
                    consider(motion);  // its edge to the parent
                    for (Motion *child : motion->children)
                        consider(child);  // the edges to its children
                }
            }
        }
    }

    // Check, collecting the child ends of invalid edges; nothing is removed before all are known. The edges left
    // unchecked when the termination condition stops the check are cut as if invalid: removing valid nodes is
    // safe, and the next call then starts from a smaller region instead of running out of time on the same one.
    std::vector<Motion *> invalid;
    std::size_t checked = 0;
    for (Motion *motion : candidates)
    {
        if (motion->checked == epoch_)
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
    double toRoot = std::numeric_limits<double>::infinity();
    for (const Motion *root : roots_)
        toRoot = std::min(toRoot, si_->distance(state, root->state));
    return toTarget + toRoot;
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

std::shared_ptr<og::PathGeometric> DRRT::branchPath(const Motion *leaf) const
{
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (const Motion *motion = leaf; motion != nullptr; motion = motion->parent)
        path->append(motion->state);
    return path;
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
    checkValidity();
    if (dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get()) == nullptr)
    {
        OMPL_ERROR("%s: unknown type of goal (the tree is rooted at goal states)", getName().c_str());
        status = ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        return nullptr;
    }
    beginCall();
    syncGoal();
    collectStarts();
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
    if (simplify_)
        simplifyPath(*path, ptc);
    OMPL_DEBUG("%s: solution of %u states, tree of %zu nodes", getName().c_str(), path->getStateCount(),
               motions_.size());
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return status;
}

// ---- replan ----

void DRRT::validateRequest(const ReplanRequest &request) const
{
    checkRequest(request);
    sampleableGoal();
}

bool DRRT::beginReplan(const ReplanRequest &request, ReplanResult &result)
{
    validateRequest(request);
    if (!isSetup())
        setup();
    ++replans_;
    beginCall();
    syncGoal();
    result = ReplanResult();
    const ob::State *configuration = request.configuration();
    if (!si_->satisfiesBounds(configuration) || !si_->isValid(configuration))
    {
        OMPL_DEBUG("%s: the replanning configuration is invalid", getName().c_str());
        result.status = ReplanStatus::FAILED;
        return true;
    }
    if (pdef_->getGoal()->isSatisfied(configuration))
    {
        // Already there: the path is the configuration alone.
        result.path = std::make_shared<og::PathGeometric>(si_, configuration);
        result.status = ReplanStatus::NEW_PATH;
        return true;
    }
    return false;
}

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
    result.path = branchPath(leaf);
    if (simplify_)
        simplifyPath(*result.path, ptc);
    result.status = ReplanStatus::NEW_PATH;
    return result;
}

// ---- planner data ----

void DRRT::getPlannerData(ob::PlannerData &data) const
{
    Replanner::getPlannerData(data);
    for (const Motion *root : roots_)
        data.addGoalVertex(ob::PlannerDataVertex(root->state));
    for (const Motion *leaf : {lastLeaf_, solveLeaf_})
        if (leaf != nullptr)
            data.addStartVertex(ob::PlannerDataVertex(leaf->state));
    for (const auto &motion : motions_)
        if (motion->parent != nullptr)
            data.addEdge(ob::PlannerDataVertex(motion->state), ob::PlannerDataVertex(motion->parent->state));
    data.properties["tree size INTEGER"] = std::to_string(motions_.size());
    data.properties["replans INTEGER"] = std::to_string(replans_.load());
    data.properties["iterations INTEGER"] = std::to_string(iterations_.load());
}
}  // namespace ompl_replan::planners
