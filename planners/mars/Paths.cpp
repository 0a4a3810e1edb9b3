// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The paths MARS merges into its graph: the first one (planInitialPath), and the alternatives planned in a tube
// that keeps them apart from the stored paths (planAlternative); insertPath() adds one to the graph.
#include "ompl_replan/planners/MARS.h"

#include "ompl_replan/planners/GeometricPlanners.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathSimplifier.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::planners
{
namespace
{
using mars::Graph;
using mars::Validity;

// Separations tried for an alternative path: the parameter, then halved this many times.
constexpr unsigned int SEPARATION_HALVINGS = 2;
// The default separation, as a fraction of the shorter of the space's maximum extent and the initial path.
constexpr double DEFAULT_SEPARATION_FRACTION = 0.1;
// The tube leaves out the stored paths' points this close (in separations) to the start and the goal, so that
// the alternative can leave the one and reach the other.
constexpr double TUBE_END_CLEARANCE = 1.5;
// An alternative is rejected when more than this fraction of it runs within half a separation of a stored path.
constexpr double MAX_NEAR_FRACTION = 0.5;

/** Points along \e ids (graph nodes) every \e step, appended to \e points (allocated; the caller frees them). */
void samplePath(const ob::SpaceInformationPtr &si, const Graph &graph, const std::vector<Graph::Id> &ids, double step,
                std::vector<ob::State *> &points)
{
    for (std::size_t i = 0; i + 1 < ids.size(); ++i)
    {
        const ob::State *a = graph.node(ids[i]).state;
        const ob::State *b = graph.node(ids[i + 1]).state;
        const unsigned int steps = std::max(1U, static_cast<unsigned int>(std::ceil(si->distance(a, b) / step)));
        for (unsigned int k = i == 0 ? 0 : 1; k <= steps; ++k)
        {
            points.push_back(si->allocState());
            si->getStateSpace()->interpolate(a, b, static_cast<double>(k) / steps, points.back());
        }
    }
}

/** The fraction of the length of \e path closer than \e distance to one of \e points (sampled every half
    \e distance). */
double fractionNear(const ob::SpaceInformationPtr &si, const og::PathGeometric &path,
                    const std::vector<ob::State *> &points, double distance)
{
    double near = 0.0;
    double total = 0.0;
    ob::State *x = si->allocState();
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const double length = si->distance(path.getState(i), path.getState(i + 1));
        const unsigned int steps = std::max(1U, static_cast<unsigned int>(std::ceil(length / (distance / 2.0))));
        for (unsigned int k = 0; k < steps; ++k)
        {
            si->getStateSpace()->interpolate(path.getState(i), path.getState(i + 1), (k + 0.5) / steps, x);
            bool close = false;
            for (std::size_t j = 0; !close && j < points.size(); ++j)
                close = si->distance(x, points[j]) < distance;
            near += close ? length / steps : 0.0;
            total += length / steps;
        }
    }
    si->freeState(x);
    return total > 0.0 ? near / total : 1.0;
}

/** An objective that accepts the first solution: the inner planner only has to find a path. */
ob::OptimizationObjectivePtr firstSolutionObjective(const ob::SpaceInformationPtr &si)
{
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    return objective;
}

/** The SpaceInformation alternative paths are planned in: the replanner's state space (already set up, and
    shared, so it is not set up again) with a validity checker that also rejects the tube around the stored
    paths. */
class TubeSpaceInformation : public ob::SpaceInformation
{
public:
    using ob::SpaceInformation::SpaceInformation;

    void setup() override
    {
        if (!motionValidator_)
            setDefaultMotionValidator();
        setup_ = true;
    }
};

/** Invalid within \e radius of one of \e points, else as the replanner's own checker says. */
class TubeValidityChecker : public ob::StateValidityChecker
{
public:
    TubeValidityChecker(ob::SpaceInformation *tube, ob::SpaceInformationPtr base,
                        const std::vector<ob::State *> &points, double radius)
      : ob::StateValidityChecker(tube), base_(std::move(base)), points_(points), radius_(radius)
    {
    }

    bool isValid(const ob::State *state) const override
    {
        for (const ob::State *p : points_)
            if (base_->distance(p, state) < radius_)
                return false;
        return base_->isValid(state);
    }

private:
    ob::SpaceInformationPtr base_;
    const std::vector<ob::State *> &points_;
    double radius_;
};
}  // namespace

ob::PlannerStatus MARS::planInitialPath(const ob::State *start, const ob::PlannerTerminationCondition &ptc,
                                        og::PathGeometric &path) const
{
    ob::PlannerPtr planner = allocateGeometricPlanner(innerName_, si_);
    auto problem = std::make_shared<ob::ProblemDefinition>(si_);
    problem->addStartState(start);
    problem->setGoal(pdef_->getGoal());
    problem->setOptimizationObjective(firstSolutionObjective(si_));
    planner->setProblemDefinition(problem);
    const ob::PlannerStatus status = planner->solve(ptc);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !problem->hasExactSolution())
        return status == ob::PlannerStatus::APPROXIMATE_SOLUTION ? ob::PlannerStatus(ob::PlannerStatus::TIMEOUT) :
                                                                   status;
    auto found = std::dynamic_pointer_cast<og::PathGeometric>(problem->getSolutionPath());
    if (!found || found->getStateCount() == 0)
        return ob::PlannerStatus::CRASH;
    path = *found;
    if (simplify_)
    {
        og::PathSimplifier simplifier(si_);
        mars::shortenPath(simplifier, path, ptc);
    }
    // The path must start exactly at the start, whatever the planner or the shortcuts did to it.
    if (si_->getStateSpace()->equalStates(path.getState(0), start))
        si_->copyState(path.getState(0), start);
    else if (si_->checkMotion(start, path.getState(0)))
        path.prepend(start);
    else
        return ob::PlannerStatus::CRASH;
    return ob::PlannerStatus::EXACT_SOLUTION;
}

std::vector<MARS::Id> MARS::insertPath(const og::PathGeometric &path, Id first, Id last)
{
    std::vector<Id> ids;
    const ob::GoalPtr &goal = pdef_->getGoal();
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
    {
        Id id;
        if (i == 0 && first != Graph::NONE)
            id = first;
        else if (i + 1 == path.getStateCount() && last != Graph::NONE)
            id = last;
        else
            id = graph_->addNode(path.getState(i));
        graph_->node(id).onPath = true;
        graph_->setNodeValidity(id, Validity::VALID);
        if (!ids.empty() && ids.back() == id)
            continue;
        if (!ids.empty())
            graph_->setEdgeValidity(graph_->addEdge(ids.back(), id), Validity::VALID);
        ids.push_back(id);
    }
    if (!ids.empty() && goal->isSatisfied(graph_->node(ids.back()).state))
        graph_->markGoal(ids.back());
    return ids;
}

bool MARS::planAlternative(const ob::PlannerTerminationCondition &ptc)
{
    if (initialPath_.size() < 2)
        return false;
    const Id startId = initialPath_.front();
    const Id goalId = initialPath_.back();
    const ob::State *start = graph_->node(startId).state;
    const ob::State *goal = graph_->node(goalId).state;
    const double separation =
        separation_ > 0.0 ?
            separation_ :
            DEFAULT_SEPARATION_FRACTION * std::min(si_->getMaximumExtent(), graph_->routeLength(initialPath_));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(alternativeTime_);

    std::vector<const std::vector<Id> *> stored{&initialPath_};
    for (const auto &alternative : alternatives_)
        stored.push_back(&alternative);

    for (unsigned int attempt = 0; attempt <= SEPARATION_HALVINGS && !ptc; ++attempt)
    {
        const double radius = separation / static_cast<double>(1U << attempt);
        const double remaining = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        if (remaining <= 0.0)
            break;
        const double limit = attempt < SEPARATION_HALVINGS ? remaining / 2.0 : remaining;

        // The tube: points along the stored paths, every radius / 4, away from the start and the goal.
        std::vector<ob::State *> points;
        for (const std::vector<Id> *ids : stored)
            samplePath(si_, *graph_, *ids, radius / 4.0, points);
        std::vector<ob::State *> tube;
        for (ob::State *point : points)
            if (si_->distance(point, start) > TUBE_END_CLEARANCE * radius &&
                si_->distance(point, goal) > TUBE_END_CLEARANCE * radius)
                tube.push_back(point);

        bool added = false;
        {
            auto tubeSi = std::make_shared<TubeSpaceInformation>(si_->getStateSpace());
            tubeSi->setStateValidityChecker(std::make_shared<TubeValidityChecker>(tubeSi.get(), si_, tube, radius));
            tubeSi->setup();
            ob::PlannerPtr planner = allocateGeometricPlanner(innerName_, tubeSi);
            auto problem = std::make_shared<ob::ProblemDefinition>(tubeSi);
            problem->addStartState(start);
            auto goalState = std::make_shared<ob::GoalState>(tubeSi);
            goalState->setState(goal);
            problem->setGoal(goalState);
            problem->setOptimizationObjective(firstSolutionObjective(tubeSi));
            planner->setProblemDefinition(problem);
            const ob::PlannerStatus status =
                planner->solve(ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(limit)));
            auto found = status == ob::PlannerStatus::EXACT_SOLUTION ?
                             std::dynamic_pointer_cast<og::PathGeometric>(problem->getSolutionPath()) :
                             nullptr;
            if (found && found->getStateCount() >= 2)
            {
                // In the tube's space: PathSimplifier checks motions with the path's SpaceInformation, so the
                // shortcuts stay out of the tube and the alternative does not collapse onto the stored paths.
                og::PathGeometric path(*found);
                if (simplify_)
                {
                    og::PathSimplifier simplifier(tubeSi);
                    mars::shortenPath(simplifier, path, ptc);
                }
                const std::size_t n = path.getStateCount();
                bool valid = si_->getStateSpace()->equalStates(path.getState(0), start) &&
                             si_->getStateSpace()->equalStates(path.getState(n - 1), goal);
                // Not mostly along a stored path (the tube leaves their ends free) ...
                valid = valid && fractionNear(si_, path, points, radius / 2.0) <= MAX_NEAR_FRACTION;
                // ... and valid: the tube's motion validator is OMPL's discrete one, check with the replanner's.
                for (std::size_t i = 0; valid && i < n; ++i)
                    valid = si_->isValid(path.getState(i)) &&
                            (i == 0 || si_->checkMotion(path.getState(i - 1), path.getState(i)));
                if (valid)
                {
                    alternatives_.push_back(insertPath(path, startId, goalId));
                    added = true;
                    OMPL_DEBUG("%s: alternative path %zu: %u states, length %g, separation %g", getName().c_str(),
                               alternatives_.size(), path.getStateCount(), path.length(), radius);
                }
            }
        }
        for (ob::State *point : points)
            si_->freeState(point);
        if (added)
            return true;
    }
    return false;
}

}  // namespace ompl_replan::planners
