// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/IntermediatePaths.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>

namespace ompl_replan::planners
{
IntermediatePaths::IntermediatePaths(const ompl::base::Planner &planner) : planner_(planner)
{
    const ompl::base::ProblemDefinitionPtr &pdef = planner.getProblemDefinition();
    if (!pdef)
        return;
    callback_ = pdef->getIntermediateSolutionCallback();
    if (pdef->hasOptimizationObjective())
    {
        objective_ = pdef->getOptimizationObjective();
        lengths_ = dynamic_cast<const ompl::base::PathLengthOptimizationObjective *>(objective_.get()) != nullptr;
    }
}

ompl::base::Cost IntermediatePaths::costOf(const ompl::geometric::PathGeometric &path) const
{
    return objective_ ? path.cost(objective_) : ompl::base::Cost(path.length());
}

bool IntermediatePaths::improves(ompl::base::Cost cost) const
{
    if (!reported_)
        return true;
    return objective_ ? objective_->isCostBetterThan(cost, best_) : cost.value() < best_.value();
}

bool IntermediatePaths::take(ompl::base::Cost cost)
{
    if (!improves(cost))
        return false;
    reported_ = true;
    best_ = cost;
    return true;
}

void IntermediatePaths::setLengthBound(double length)
{
    if (!lengths_)
        return;
    std::lock_guard<std::mutex> lock(mutex_);
    take(ompl::base::Cost(length));
}

bool IntermediatePaths::wouldReport(ompl::base::Cost cost)
{
    if (!callback_)
        return false;
    std::lock_guard<std::mutex> lock(mutex_);
    return improves(cost);
}

bool IntermediatePaths::report(const ompl::geometric::PathGeometric &path)
{
    if (!callback_)
        return false;  // no one listens: not even the cost is computed
    std::vector<const ompl::base::State *> states;
    states.reserve(path.getStateCount());
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        states.push_back(path.getState(static_cast<unsigned int>(i)));
    return report(states, costOf(path));
}

bool IntermediatePaths::report(const std::vector<const ompl::base::State *> &states, ompl::base::Cost cost)
{
    std::lock_guard<std::mutex> lock(mutex_);
    if (!take(cost))
        return false;
    if (callback_)
        callback_(&planner_, states, cost);
    return true;
}
}  // namespace ompl_replan::planners
