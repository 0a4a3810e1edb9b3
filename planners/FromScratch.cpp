// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/FromScratch.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/GeometricPlanners.h"
#include "ompl_replan/planners/IntermediatePaths.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/String.h>

#include <utility>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::planners
{
namespace
{
// A free path this close (relatively) to the distance to the goal cannot be improved.
constexpr double LOWER_BOUND_TOLERANCE = 1e-9;

/** A condition for the inner planner that follows \e ptc: some OMPL planners (RRTstar once its objective is
    satisfied) call terminate() on the condition they are given, which must not end the time left for
    shortcutting. */
ob::PlannerTerminationCondition follow(const ob::PlannerTerminationCondition &ptc)
{
    return ob::PlannerTerminationCondition([&ptc] { return ptc(); });
}

ReplanResult withStatus(ReplanResult result, ReplanStatus status)
{
    result.status = status;
    return result;
}

/** While it lives, the intermediate solutions that the inner planner hands to \e problem's callback go through
    \e reports instead, from a state of \e starts (OMPL's RRTstar hands them over from the goal to the start: they
    are turned round; those that end at no start are dropped); then \e problem's own callback is back. Nothing is
    changed when no one listens. */
class ForwardIntermediateSolutions
{
public:
    ForwardIntermediateSolutions(ob::ProblemDefinition &problem, IntermediatePaths &reports,
                                 const ob::SpaceInformation &si, std::vector<const ob::State *> starts)
      : problem_(problem), previous_(problem.getIntermediateSolutionCallback()), active_(reports.listening())
    {
        if (!active_)
            return;
        problem_.setIntermediateSolutionCallback(
            [&reports, &si, starts = std::move(starts)](const ob::Planner *,
                                                        const std::vector<const ob::State *> &states, ob::Cost cost)
            {
                const auto isStart = [&](const ob::State *state)
                {
                    for (const ob::State *start : starts)
                        if (si.getStateSpace()->equalStates(state, start))
                            return true;
                    return false;
                };
                if (states.empty())
                    return;
                if (isStart(states.front()))
                    reports.report(states, cost);
                else if (isStart(states.back()))
                    reports.report(std::vector<const ob::State *>(states.rbegin(), states.rend()), cost);
            });
    }
    ~ForwardIntermediateSolutions()
    {
        if (active_)
            problem_.setIntermediateSolutionCallback(previous_);
    }
    ForwardIntermediateSolutions(const ForwardIntermediateSolutions &) = delete;
    ForwardIntermediateSolutions &operator=(const ForwardIntermediateSolutions &) = delete;

private:
    ob::ProblemDefinition &problem_;
    ob::ReportIntermediateSolutionFn previous_;
    bool active_;
};
}  // namespace

FromScratch::FromScratch(const ob::SpaceInformationPtr &si, const std::string &plannerName)
  : Replanner(si, "FromScratch")
{
    declareParam<std::string>("planner", this, &FromScratch::setInnerPlanner, &FromScratch::getInnerPlannerName);
    declareParam<bool>("simplify", this, &FromScratch::setSimplify, &FromScratch::getSimplify, "0,1");
    declareParam<double>("range", this, &FromScratch::setRange, &FromScratch::getRange, "0.:1.:10000.");
    declareParam<bool>("continuous", this, &FromScratch::setContinuous, &FromScratch::getContinuous, "0,1");
    setInnerPlanner(plannerName);
}

FromScratch::~FromScratch() = default;

void FromScratch::setInnerPlanner(const std::string &plannerName)
{
    ob::PlannerPtr planner = allocateGeometricPlanner(plannerName, si_);  // throws for unknown names
    if (range_ > 0.0 && planner->params().hasParam("range"))
        planner->params().setParam("range", ompl::toString(range_));
    if (pdef_)
        planner->setProblemDefinition(pdef_);

    inner_ = std::move(planner);
    innerName_ = plannerName;
    lastGraphSize_ = 0;

    // What this planner can do is what the inner planner can do.
    specs_ = inner_->getSpecs();
    specs_.canReportIntermediateSolutions = true;  // its path before shortcutting, then the shortcut one

    // The inner planner's progress properties (read while solve() runs, as OMPL's own are), plus ours.
    plannerProgressProperties_ = inner_->getPlannerProgressProperties();
}

void FromScratch::setRange(double range)
{
    if (range < 0.0)
        throw Exception(getName(), "range must not be negative (got " + ompl::toString(range) + ")");
    range_ = range;
    if (range_ > 0.0 && inner_->params().hasParam("range"))
        inner_->params().setParam("range", ompl::toString(range_));
}

double FromScratch::getRange() const
{
    std::string value;
    if (inner_->params().getParam("range", value))
        return ompl::stod(value);
    return range_;
}

void FromScratch::setProblemDefinition(const ob::ProblemDefinitionPtr &pdef)
{
    Replanner::setProblemDefinition(pdef);
    inner_->setProblemDefinition(pdef);
}

void FromScratch::attachInner(const ob::ProblemDefinitionPtr &pdef)
{
    if (inner_->getProblemDefinition() != pdef)
    {
        inner_->clear();
        inner_->setProblemDefinition(pdef);
    }
}

void FromScratch::setup()
{
    Replanner::setup();
    if (pdef_)
    {
        attachInner(pdef_);
        if (!inner_->isSetup())
            inner_->setup();
    }
}

void FromScratch::clear()
{
    Replanner::clear();
    inner_->clear();
    if (pdef_)
        inner_->setProblemDefinition(pdef_);
    lastGraphSize_ = 0;
}

void FromScratch::clearQuery()
{
    ob::Planner::clear();  // only the start and goal states this planner has taken from pdef_
    inner_->clearQuery();
}

ob::PlannerStatus FromScratch::solve(const ob::PlannerTerminationCondition &ptc)
{
    checkValidity();
    attachInner(pdef_);  // after a replan() the inner planner holds that call's problem

    IntermediatePaths reports(*this);
    ob::PlannerStatus status;
    {
        // The inner planner's own intermediate solutions (RRTstar's) go through reports too.
        std::vector<const ob::State *> starts;
        for (unsigned int i = 0; i < pdef_->getStartStateCount(); ++i)
            starts.push_back(pdef_->getStartState(i));
        const ForwardIntermediateSolutions forward(*pdef_, reports, *si_, std::move(starts));
        status = inner_->solve(follow(ptc));
    }
    std::size_t iterations = 0;
    lastGraphSize_ = innerGraphSize(iterations);
    if (status != ob::PlannerStatus::EXACT_SOLUTION)
        return status;

    auto found = std::dynamic_pointer_cast<og::PathGeometric>(pdef_->getSolutionPath());
    if (!found)
        return status;
    reports.report(*found);  // before the time goes to shortcutting it
    if (!simplify_)
        return status;
    auto path = std::make_shared<og::PathGeometric>(*found);
    const ob::OptimizationObjectivePtr objective =
        pdef_->hasOptimizationObjective() ? pdef_->getOptimizationObjective() : nullptr;
    if (!simplifyPath(*path, ptc, objective))
        return status;  // nothing gained, or a shortcut that a full re-check rejects
    reports.report(*path);

    // Ranked next to the inner planner's solution: by cost when there is an objective, else by length. The
    // objective itself is left out of the PlannerSolution because OMPL then compares against the inner
    // planner's solution cost, which is not set by planners that do not optimize.
    ob::PlannerSolution solution(path);
    solution.setPlannerName(getName());
    if (objective)
    {
        solution.cost_ = path->cost(objective);
        solution.optimized_ = objective->isSatisfied(solution.cost_);
    }
    pdef_->addSolutionPath(solution);
    return status;
}

ReplanResult FromScratch::replan(const ReplanRequest &request, const ob::PlannerTerminationCondition &ptc)
{
    startReplan(request);

    ReplanResult result;
    const ob::State *configuration = request.configuration();
    if (!si_->satisfiesBounds(configuration) || !si_->isValid(configuration))
    {
        OMPL_DEBUG("%s: the replanning configuration is invalid", getName().c_str());
        return withStatus(result, ReplanStatus::FAILED);
    }

    const ob::GoalPtr &goal = pdef_->getGoal();
    const bool obstructed = request.obstructed();
    const double currentCost = request.cost();
    if (!obstructed && si_->getStateSpace()->isMetricSpace())
    {
        // No path to a goal region is shorter than the distance to it.
        const auto *region = dynamic_cast<const ob::GoalRegion *>(goal.get());
        if (region != nullptr && currentCost <= (region->distanceGoal(configuration) - region->getThreshold()) *
                                                    (1.0 + LOWER_BOUND_TOLERANCE))
            return withStatus(result, ReplanStatus::KEPT_PATH);
    }

    auto problem = std::make_shared<ob::ProblemDefinition>(si_);
    problem->addStartState(configuration);
    problem->setGoal(goal);
    if (pdef_->hasOptimizationObjective())
        problem->setOptimizationObjective(pdef_->getOptimizationObjective());

    // Every path handed out starts exactly at the configuration, ends in the goal and is valid on this call's
    // snapshot; on a free request only paths shorter than the current one (otherwise the result is KEPT_PATH).
    IntermediatePaths reports(*this);
    if (!obstructed)
        reports.setLengthBound(currentCost);

    inner_->clear();
    inner_->setProblemDefinition(problem);
    result.statistics.nodesRemoved = lastGraphSize_;
    ob::PlannerStatus status;
    {
        const ForwardIntermediateSolutions forward(*problem, reports, *si_, {configuration});
        status = inner_->solve(follow(ptc));
    }
    lastGraphSize_ = innerGraphSize(result.statistics.iterations);
    result.statistics.nodesAdded = lastGraphSize_;

    if (status != ob::PlannerStatus::EXACT_SOLUTION)
    {
        const bool outOfTime =
            status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
        return withStatus(result, outOfTime && ptc() ? ReplanStatus::TIMEOUT : ReplanStatus::FAILED);
    }
    auto found = std::dynamic_pointer_cast<og::PathGeometric>(problem->getSolutionPath());
    if (!found || found->getStateCount() == 0)
        return withStatus(result, ReplanStatus::FAILED);

    // The path must start exactly at the configuration (see startAtConfiguration()); it is handed out at once,
    // before the time goes to shortcutting it.
    auto path = std::make_shared<og::PathGeometric>(*found);
    if (!startAtConfiguration(*path, configuration))
        return withStatus(result, ReplanStatus::FAILED);
    reports.report(*path);
    if (simplify_ &&
        simplifyPath(*path, ptc, problem->hasOptimizationObjective() ? problem->getOptimizationObjective() : nullptr))
    {
        // Shortcutting keeps the first state; this only makes sure of it.
        if (!startAtConfiguration(*path, configuration))
            return withStatus(result, ReplanStatus::FAILED);
        reports.report(*path);
    }

    if (!obstructed && !(path->length() < currentCost))
        return withStatus(result, ReplanStatus::KEPT_PATH);

    OMPL_DEBUG("%s: new path of %u states from %s", getName().c_str(), path->getStateCount(),
               inner_->getName().c_str());
    result.path = std::move(path);
    return withStatus(std::move(result), ReplanStatus::NEW_PATH);
}

std::size_t FromScratch::innerGraphSize(std::size_t &iterations) const
{
    ob::PlannerData data(si_);
    inner_->getPlannerData(data);
    iterations = 0;
    auto it = data.properties.find("iterations INTEGER");
    if (it != data.properties.end())
    {
        try
        {
            iterations = std::stoul(it->second);
        }
        catch (const std::exception &)
        {
            iterations = 0;
        }
    }
    return data.numVertices();
}

void FromScratch::getPlannerData(ob::PlannerData &data) const
{
    Replanner::getPlannerData(data);
    inner_->getPlannerData(data);
    addReplanCount(data);
}
}  // namespace ompl_replan::planners
