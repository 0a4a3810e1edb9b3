// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/AnytimeDRRT.h"

#include "ompl_replan/Exception.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/String.h>

#include <algorithm>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::planners
{
namespace
{
// A bound this close (relatively) to the distance from the robot to the goal cannot be met.
constexpr double LOWER_BOUND_TOLERANCE = 1e-9;

void checkUnit(const std::string &planner, const char *name, double value)
{
    if (!(value >= 0.0 && value <= 1.0))
        throw Exception(planner, std::string(name) + " must lie in [0, 1] (got " + ompl::toString(value) + ")");
}
}  // namespace

AnytimeDRRT::AnytimeDRRT(const ob::SpaceInformationPtr &si) : DRRT(si, "AnytimeDRRT")
{
    specs_.optimizingPaths = true;
    trigger_ = ReplanTrigger::CONTINUOUS;

    declareParam<double>("cost_improvement", this, &AnytimeDRRT::setCostImprovement, &AnytimeDRRT::getCostImprovement,
                         "0.01:.01:0.99");
    declareParam<double>("distance_bias", this, &AnytimeDRRT::setDistanceBias, &AnytimeDRRT::getDistanceBias,
                         "0.:.1:1.");
    declareParam<double>("bias_delta", this, &AnytimeDRRT::setBiasDelta, &AnytimeDRRT::getBiasDelta, "0.:.05:1.");
    declareParam<double>("min_distance_bias", this, &AnytimeDRRT::setMinDistanceBias, &AnytimeDRRT::getMinDistanceBias,
                         "0.:.1:1.");
    declareParam<unsigned int>("neighbors", this, &AnytimeDRRT::setNeighbors, &AnytimeDRRT::getNeighbors, "1:1:100");
    declareParam<unsigned int>("max_failed_rounds", this, &AnytimeDRRT::setMaxFailedRounds,
                               &AnytimeDRRT::getMaxFailedRounds, "1:1:100");
    declareParam<unsigned int>("round_iterations", this, &AnytimeDRRT::setRoundIterations,
                               &AnytimeDRRT::getRoundIterations, "1:1000:1000000");

    addPlannerProgressProperty("best cost REAL", [this] { return ompl::toString(bestCost_.load()); });
}

AnytimeDRRT::~AnytimeDRRT() = default;

void AnytimeDRRT::setCostImprovement(double improvement)
{
    if (!(improvement > 0.0 && improvement < 1.0))
        throw Exception(getName(), "cost_improvement must lie in (0, 1) (got " + ompl::toString(improvement) + ")");
    costImprovement_ = improvement;
}

void AnytimeDRRT::setDistanceBias(double bias)
{
    checkUnit(getName(), "distance_bias", bias);
    distanceBias_ = bias;
    currentDistanceBias_ = bias;
}

void AnytimeDRRT::setBiasDelta(double delta)
{
    checkUnit(getName(), "bias_delta", delta);
    biasDelta_ = delta;
}

void AnytimeDRRT::setMinDistanceBias(double bias)
{
    checkUnit(getName(), "min_distance_bias", bias);
    minDistanceBias_ = bias;
}

void AnytimeDRRT::setNeighbors(unsigned int neighbors)
{
    if (neighbors < 1)
        throw Exception(getName(), "neighbors must be at least 1");
    neighbors_ = neighbors;
}

void AnytimeDRRT::setMaxFailedRounds(unsigned int rounds)
{
    if (rounds < 1)
        throw Exception(getName(), "max_failed_rounds must be at least 1");
    maxFailedRounds_ = rounds;
}

void AnytimeDRRT::setRoundIterations(unsigned int iterations)
{
    if (iterations < 1)
        throw Exception(getName(), "round_iterations must be at least 1");
    roundIterations_ = iterations;
}

void AnytimeDRRT::clear()
{
    DRRT::clear();
    currentDistanceBias_ = distanceBias_;
    roundProgress_ = 0;
    bestCost_ = std::numeric_limits<double>::infinity();
}

void AnytimeDRRT::prune(const std::vector<const ob::State *> &targets, double bound)
{
    // Protect the branch of the last returned path (the robot follows it). All ancestors of a protected node are
    // protected, and a node's cost-plus-distance never exceeds its children's (triangle inequality), so the
    // pruned nodes have no protected descendants.
    const std::uint64_t protect = ++stamp_;
    for (Motion *motion = lastLeaf_; motion != nullptr; motion = motion->parent)
        motion->visited = protect;
    std::vector<Motion *> pruned;
    for (const auto &motion : motions_)
    {
        if (motion->parent == nullptr || motion->visited == protect)
            continue;
        double toTarget = std::numeric_limits<double>::infinity();
        for (const ob::State *target : targets)
            toTarget = std::min(toTarget, si_->distance(target, motion->state));
        if (!(motion->cost + toTarget < bound))
            pruned.push_back(motion.get());
    }
    const std::size_t removed = removeSubtrees(pruned);
    OMPL_DEBUG("%s: pruned %zu nodes above the bound %g, %zu left", getName().c_str(), removed, bound, motions_.size());
}

void AnytimeDRRT::takeBranch(Motion *leaf, Best &best, const ob::PlannerTerminationCondition &ptc,
                             IntermediatePaths &reports)
{
    best.path = branchPath(leaf);  // from leaf's state (a start, or the configuration itself) to a goal root
    best.reused = countReused(leaf);
    reports.report(*best.path);  // verified on this call's snapshot; handed out before shortcutting
    if (simplify_ && simplifyPath(*best.path, ptc))
        reports.report(*best.path);
    best.cost = best.path->length();
    lastLeaf_ = leaf;
    bestCost_ = best.cost;
}

void AnytimeDRRT::improve(const std::vector<const ob::State *> &targets, Best &best,
                          const ob::PlannerTerminationCondition &ptc, bool solving, IntermediatePaths &reports)
{
    double lowerBound = std::numeric_limits<double>::infinity();
    for (const ob::State *target : targets)
        for (const Motion *root : roots_)
            lowerBound = std::min(lowerBound, si_->distance(target, root->state));
    const std::shared_ptr<ob::InformedSampler> informed =
        allocInformedSampler(targets, std::make_shared<ob::PathLengthOptimizationObjective>(si_));

    unsigned int failures = 0;
    unsigned int rounds = 0;
    while (!ptc && failures < maxFailedRounds_)
    {
        const double bound = (1.0 - costImprovement_) * best.cost;
        if (!(bound > lowerBound * (1.0 + LOWER_BOUND_TOLERANCE)))
            break;  // no path can be that short
        ++rounds;
        prune(targets, bound);

        GrowOptions options;
        options.bound = bound;
        options.distanceWeight = currentDistanceBias_;
        options.costWeight = 1.0 - currentDistanceBias_;
        options.neighbors = neighbors_;
        options.maxIterations = roundIterations_ - std::min<std::size_t>(roundProgress_, roundIterations_ - 1);
        options.informed = informed;
        const std::size_t before = callIterations_;
        Motion *leaf = grow(targets, ptc, options);
        roundProgress_ += callIterations_ - before;
        if (leaf == nullptr)
        {
            if (roundProgress_ < roundIterations_)
                break;  // stopped by the termination condition: the round goes on in the next call
            // The round failed: the next one grows a new tree (the branch of the last path and the roots stay).
            ++failures;
            roundProgress_ = 0;
            prune(targets, -std::numeric_limits<double>::infinity());
            continue;
        }
        roundProgress_ = 0;

        const double previous = best.cost;
        takeBranch(leaf, best, ptc, reports);
        if (solving)
            solveLeaf_ = leaf;
        failures = 0;
        currentDistanceBias_ = std::max(currentDistanceBias_ - biasDelta_, minDistanceBias_);
        OMPL_DEBUG("%s: improved %g -> %g (bound %g), tree of %zu nodes", getName().c_str(), previous, best.cost, bound,
                   motions_.size());

        if (solving && pdef_->hasOptimizationObjective())
        {
            const ob::OptimizationObjectivePtr &objective = pdef_->getOptimizationObjective();
            if (objective->isSatisfied(best.path->cost(objective)))
                break;
        }
    }
    OMPL_DEBUG("%s: %u improvement rounds, best %g", getName().c_str(), rounds, best.cost);
}

ob::PlannerStatus AnytimeDRRT::solve(const ob::PlannerTerminationCondition &ptc)
{
    ob::PlannerStatus status;
    Motion *leaf = solveInitial(ptc, status);
    if (leaf == nullptr)
        return status;
    // Improve from the start the path leaves from (a copy: improve() replaces the path).
    ob::ScopedState<> start(si_);
    start = leaf->state;
    IntermediatePaths reports(*this);
    Best best;
    takeBranch(leaf, best, ptc, reports);
    improve({start.get()}, best, ptc, true, reports);

    ob::PlannerSolution solution(best.path);
    solution.setPlannerName(getName());
    if (pdef_->hasOptimizationObjective())
    {
        const ob::OptimizationObjectivePtr &objective = pdef_->getOptimizationObjective();
        const ob::Cost cost = best.path->cost(objective);
        solution.setOptimized(objective, cost, objective->isSatisfied(cost));
    }
    pdef_->addSolutionPath(solution);
    return status;
}

ReplanResult AnytimeDRRT::replan(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    ReplanResult result;
    if (beginReplan(request, result))
        return result;

    const bool obstructed = request.obstructed();
    // The first path as soon as repair() has it, then each better one; on a free request only paths shorter than
    // the current one (the call returns KEPT_PATH otherwise).
    IntermediatePaths reports(*this);
    if (!obstructed)
        reports.setLengthBound(request.cost());
    Best best;
    best.cost = request.cost();
    if (obstructed)
    {
        Motion *leaf = repair(request, ptc);
        if (leaf == nullptr)
        {
            result.statistics.nodesAdded = callAdded_;
            result.statistics.nodesRemoved = callRemoved_;
            result.statistics.iterations = callIterations_;
            result.status = ptc ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED;
            return result;
        }
        takeBranch(leaf, best, ptc, reports);
        currentDistanceBias_ = distanceBias_;  // a new path from plain RRT growth: start the bias shift again
        roundProgress_ = 0;
    }
    // best.path may point to the states of a branch that improve() prunes: it is a copy, so it stays valid.
    improve({request.configuration()}, best, ptc, false, reports);

    result.statistics.nodesAdded = callAdded_;
    result.statistics.nodesRemoved = callRemoved_;
    result.statistics.iterations = callIterations_;
    if (!best.path || (!obstructed && !(best.cost < request.cost())))
    {
        result.status = ReplanStatus::KEPT_PATH;
        return result;
    }
    result.statistics.nodesReused = best.reused;
    result.path = best.path;
    result.status = ReplanStatus::NEW_PATH;
    return result;
}

void AnytimeDRRT::getPlannerData(ob::PlannerData &data) const
{
    DRRT::getPlannerData(data);
    data.properties["best cost REAL"] = ompl::toString(bestCost_.load());
}
}  // namespace ompl_replan::planners
