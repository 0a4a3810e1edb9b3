// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/drrt/GoalRootedTree.h"

#include "ScopedState.h"
#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/IntermediatePaths.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/samplers/informed/PathLengthDirectInfSampler.h>
#include <ompl/geometric/PathGeometric.h>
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
// Attempts of the direct informed sampler per sample.
constexpr unsigned int INFORMED_ATTEMPTS = 100;
// Insertions into the rebuilt nearest-neighbour structure between two evaluations of the termination condition
// (a few hundred microseconds of GNAT insertions).
constexpr std::size_t REBUILD_INSERTIONS = 256;
}  // namespace

// ---- Motion ----

GoalRootedTree::Motion::Motion(const ob::SpaceInformationPtr &si) : state(si->allocState()), si_(si.get())
{
}

GoalRootedTree::Motion::~Motion()
{
    si_->freeState(state);
}

// ---- construction and settings ----

GoalRootedTree::GoalRootedTree(const ob::SpaceInformationPtr &si, const std::string &name) : Replanner(si, name)
{
    specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
    specs_.approximateSolutions = false;
    specs_.directed = true;
    specs_.canReportIntermediateSolutions = true;  // through IntermediatePaths, in every one of them
    trigger_ = ReplanTrigger::ON_OBSTRUCTION;

    declareParam<double>("range", this, &GoalRootedTree::setRange, &GoalRootedTree::getRange, "0.:1.:10000.");
    declareParam<double>("goal_bias", this, &GoalRootedTree::setGoalBias, &GoalRootedTree::getGoalBias, "0.:.05:1.");
    declareParam<bool>("simplify", this, &GoalRootedTree::setSimplify, &GoalRootedTree::getSimplify, "0,1");

    addPlannerProgressProperty("tree size INTEGER", [this] { return std::to_string(treeSize_.load()); });
    addPlannerProgressProperty("iterations INTEGER", [this] { return std::to_string(iterations_.load()); });
}

GoalRootedTree::~GoalRootedTree()
{
    GoalRootedTree::freeTree();
    GoalRootedTree::freeStarts();
}

void GoalRootedTree::setRange(double distance)
{
    if (!(distance >= 0.0))
        throw Exception(getName(), "range must not be negative (got " + ompl::toString(distance) + ")");
    maxDistance_ = distance;
}

void GoalRootedTree::setGoalBias(double goalBias)
{
    if (!(goalBias >= 0.0 && goalBias <= 1.0))
        throw Exception(getName(), "goal_bias must lie in [0, 1] (got " + ompl::toString(goalBias) + ")");
    goalBias_ = goalBias;
}

void GoalRootedTree::setup()
{
    Replanner::setup();
    ompl::tools::SelfConfig sc(si_, getName());
    sc.configurePlannerRange(maxDistance_);
    if (!nn_)
    {
        // Deleted nodes are handed over to the structure, which frees them once it no longer refers to them.
        // Equidistant neighbours come by creation, not by address.
        nn_ = std::make_shared<DeferredRemovalNearestNeighbors<Motion *>>(
            [this] { return ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion *>(this); },
            [](Motion *const &motion) { delete motion; }, [](Motion *const &motion) { return motion->id; });
        for (const auto &motion : motions_)
            nn_->add(motion.get());
    }
    nn_->setDistanceFunction([this](const Motion *a, const Motion *b) { return si_->distance(a->state, b->state); });
}

void GoalRootedTree::freeTree()
{
    if (nn_)
        nn_->clear();
    roots_.clear();
    motions_.clear();
    maxEdgeLength_ = 0.0;
    treeSize_ = 0;
}

void GoalRootedTree::freeStarts()
{
    for (ob::State *state : startStates_)
        si_->freeState(state);
    startStates_.clear();
    startsFrom_ = nullptr;
}

void GoalRootedTree::clear()
{
    Replanner::clear();
    sampler_.reset();
    freeTree();
    freeStarts();
    treeGoal_.reset();
    iterations_ = 0;
}

void GoalRootedTree::clearQuery()
{
    ob::Planner::clear();  // the start and goal states this planner has taken from pdef_
    freeStarts();
}

void GoalRootedTree::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
{
    Replanner::setProblemDefinition(pdef);
    if (pdef.get() != startsFrom_)
        freeStarts();
}

// ---- calls, goal and starts ----

void GoalRootedTree::validateRequest(const ReplanRequest &request) const
{
    checkRequest(request);
    sampleableGoal();
}

void GoalRootedTree::beginCall()
{
    ++epoch_;
    callAdded_ = 0;
    callRemoved_ = 0;
    callIterations_ = 0;
}

bool GoalRootedTree::beginSolve(ob::PlannerStatus &status)
{
    checkValidity();
    if (dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get()) == nullptr)
    {
        OMPL_ERROR("%s: unknown type of goal (the tree is rooted at goal states)", getName().c_str());
        status = ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        return false;
    }
    beginCall();
    ++checkEpoch_;  // the problem's snapshot is unknown
    checkRevision_.reset();
    syncGoal();
    return true;
}

bool GoalRootedTree::beginReplan(const ReplanRequest &request, ReplanResult &result)
{
    validateRequest(request);  // the goal too, before anything changes
    startReplan(request);
    beginCall();
    if (checkRevision_ != request.snapshotRevision)
    {
        ++checkEpoch_;
        checkRevision_ = request.snapshotRevision;
    }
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
        IntermediatePaths(*this).report(*result.path);
        return true;
    }
    return false;
}

ob::GoalSampleableRegion *GoalRootedTree::sampleableGoal() const
{
    if (!pdef_ || !pdef_->getGoal())
        throw Exception(getName(), "no problem definition with a goal; call setProblemDefinition() first");
    auto *goal = dynamic_cast<ob::GoalSampleableRegion *>(pdef_->getGoal().get());
    if (goal == nullptr)
        throw Exception(getName(), "the goal must be a GoalSampleableRegion (the tree is rooted at goal states)");
    return goal;
}

void GoalRootedTree::syncGoal()
{
    if (treeGoal_ != pdef_->getGoal())
    {
        freeTree();
        treeGoal_ = pdef_->getGoal();
    }
}

bool GoalRootedTree::ensureRoots(const ob::PlannerTerminationCondition &ptc)
{
    if (!roots_.empty())
        return true;
    ob::GoalSampleableRegion *goal = sampleableGoal();
    if (!goal->canSample())
        return false;
    const bool countable = goal->hasType(ob::GOAL_STATES);
    const unsigned int attempts = std::min(goal->maxSampleCount(), MAX_ROOT_ATTEMPTS);
    drrt::ScopedState sample(si_);
    for (unsigned int i = 0; i < attempts && !ptc; ++i)
    {
        goal->sampleGoal(sample.get());
        if (!si_->satisfiesBounds(sample.get()) || !si_->isValid(sample.get()))
            continue;
        addRoot(sample.get());
        if (!countable)
            break;
    }
    return !roots_.empty();
}

void GoalRootedTree::takeStarts()
{
    if (startsFrom_ != pdef_.get())
    {
        freeStarts();
        startsFrom_ = pdef_.get();
    }
    while (const ob::State *start = pis_.nextStart())
        startStates_.push_back(si_->cloneState(start));
}

// ---- nodes ----

GoalRootedTree::Motion *GoalRootedTree::newMotion(const ob::State *state)
{
    auto owned = std::make_unique<Motion>(si_);
    Motion *motion = owned.get();
    si_->copyState(motion->state, state);
    motion->created = epoch_;
    motion->index = motions_.size();
    motion->id = nextId_++;
    motions_.push_back(std::move(owned));
    nn_->add(motion);
    ++callAdded_;
    treeSize_ = motions_.size();
    return motion;
}

GoalRootedTree::Motion *GoalRootedTree::addRoot(const ob::State *state)
{
    Motion *root = newMotion(state);
    root->goalRoot = true;
    root->cost = 0.0;
    root->stateChecked = checkEpoch_;
    root->checked = checkEpoch_;
    roots_.push_back(root);
    return root;
}

void GoalRootedTree::unlinkFromParent(Motion *child)
{
    auto &siblings = child->parent->children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), child));
}

void GoalRootedTree::releaseMotions(const std::vector<Motion *> &gone)
{
    for (Motion *motion : gone)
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
    callRemoved_ += gone.size();
    treeSize_ = motions_.size();
}

// ---- re-check region and verification ----

bool GoalRootedTree::visitNear(const ob::State *from, const ob::State *to, double spacing, double radius,
                               const std::function<void(Motion *, const ob::State *)> &visit,
                               const ob::PlannerTerminationCondition &ptc) const
{
    Motion query(si_);
    std::vector<Motion *> near;
    const double length = si_->distance(from, to);
    const auto pieces = static_cast<unsigned int>(std::max(1.0, std::ceil(length / spacing)));
    for (unsigned int j = 0; j <= pieces; ++j)
    {
        if (ptc)
            return false;
        si_->getStateSpace()->interpolate(from, to, static_cast<double>(j) / pieces, query.state);
        nn_->nearestR(&query, radius, near);
        for (Motion *motion : near)
        {
            visit(motion, query.state);  // its edge to the parent
            for (Motion *child : motion->children)
                visit(child, query.state);  // the edges to its children
        }
    }
    return true;
}

void GoalRootedTree::completeNeighborRebuild(const ob::PlannerTerminationCondition &ptc)
{
    while (nn_ && (nn_->rebuilding() || nn_->crowded()) && !ptc)
        if (!nn_->rebuildStep(REBUILD_INSERTIONS))
            break;
}

GoalRootedTree::BranchCheck GoalRootedTree::verifyBranch(Motion *leaf, const ob::PlannerTerminationCondition &ptc)
{
    for (Motion *motion = leaf; motion != nullptr; motion = motion->parent)
    {
        if (motion->checked == checkEpoch_)
            continue;
        if (ptc)
            return BranchCheck::INTERRUPTED;
        if (!checkOrCut(motion))
            return BranchCheck::INVALID;
    }
    return BranchCheck::VALID;
}

// ---- paths, bounds and samplers ----

std::shared_ptr<og::PathGeometric> GoalRootedTree::branchPath(const Motion *leaf) const
{
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (const Motion *motion = leaf; motion != nullptr; motion = motion->parent)
        path->append(motion->state);
    return path;
}

double GoalRootedTree::rootDistance(const ob::State *state) const
{
    double toRoot = std::numeric_limits<double>::infinity();
    for (const Motion *root : roots_)
        toRoot = std::min(toRoot, si_->distance(state, root->state));
    return toRoot;
}

std::shared_ptr<ob::InformedSampler> GoalRootedTree::allocInformedSampler(
    const std::vector<const ob::State *> &targets, const ob::OptimizationObjectivePtr &objective) const
{
    // The direct sampler draws from prolate hyperspheroids in the Euclidean part of these spaces, a superset of
    // the informed set for their distances; the callers check every sample against the exact heuristic.
    const int type = si_->getStateSpace()->getType();
    if ((type != ob::STATE_SPACE_REAL_VECTOR && type != ob::STATE_SPACE_SE2 && type != ob::STATE_SPACE_SE3) ||
        roots_.empty() || targets.empty())
        return nullptr;
    auto problem = std::make_shared<ob::ProblemDefinition>(si_);
    for (const ob::State *target : targets)
        problem->addStartState(target);
    auto goals = std::make_shared<ob::GoalStates>(si_);
    for (const Motion *root : roots_)
        goals->addState(root->state);
    problem->setGoal(goals);
    problem->setOptimizationObjective(objective);
    try
    {
        return std::make_shared<ob::PathLengthDirectInfSampler>(problem, INFORMED_ATTEMPTS);
    }
    catch (const ompl::Exception &e)
    {
        OMPL_DEBUG("%s: no direct informed sampler (%s); rejection sampling instead", getName().c_str(), e.what());
        return nullptr;
    }
}

// ---- planner data ----

void GoalRootedTree::exportTree(ob::PlannerData &data, const std::vector<const Motion *> &starts, bool weighted,
                                int detachedTag) const
{
    Replanner::getPlannerData(data);
    const auto tag = [detachedTag](const Motion *motion)
    { return motion->cost < std::numeric_limits<double>::infinity() ? 0 : detachedTag; };
    for (const Motion *root : roots_)
        data.addGoalVertex(ob::PlannerDataVertex(root->state));
    for (const Motion *start : starts)
        if (start != nullptr)
            data.addStartVertex(ob::PlannerDataVertex(start->state, tag(start)));
    for (const auto &motion : motions_)
    {
        if (motion->parent != nullptr)
        {
            const ob::PlannerDataVertex child(motion->state, tag(motion.get()));
            const ob::PlannerDataVertex parent(motion->parent->state, tag(motion->parent));
            if (weighted)
                data.addEdge(child, parent, ob::PlannerDataEdge(), ob::Cost(motion->incCost));
            else
                data.addEdge(child, parent);
        }
        else if (!motion->goalRoot)
            data.addVertex(ob::PlannerDataVertex(motion->state, tag(motion.get())));
    }
    data.properties["tree size INTEGER"] = std::to_string(motions_.size());
    addReplanCount(data);
    data.properties["iterations INTEGER"] = std::to_string(iterations_.load());
}
}  // namespace ompl_replan::planners
