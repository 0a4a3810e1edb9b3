// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/Replanner.h"

#include "ompl_replan/Exception.h"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include <string>

namespace ompl_replan::planners
{
namespace
{
// Shortcutting runs in rounds of a few attempts, checking the termination condition between rounds, so that it
// stops soon after the condition becomes true even when every attempt is an expensive motion check; it stops by
// itself after this many rounds in a row that shortened the path by less than SIMPLIFY_MIN_GAIN of its length (the
// last rounds of a converged path move vertices for gains of a few 1e-4, at a motion check per attempt), or this
// many rounds in all.
constexpr unsigned int SIMPLIFY_ATTEMPTS_PER_ROUND = 8;
constexpr unsigned int SIMPLIFY_IDLE_ROUNDS = 2;
constexpr double SIMPLIFY_MIN_GAIN = 1e-3;
constexpr unsigned int SIMPLIFY_MAX_ROUNDS = 64;
}  // namespace

Replanner::Replanner(const ompl::base::SpaceInformationPtr &si, const std::string &name) : ompl::base::Planner(si, name)
{
    addPlannerProgressProperty("replans INTEGER", [this] { return std::to_string(replans_.load()); });
}

void Replanner::clear()
{
    ompl::base::Planner::clear();
    replans_ = 0;
}

void Replanner::startReplan(const ReplanRequest &request)
{
    checkRequest(request);
    if (!isSetup())
        setup();
    ++replans_;
}

void Replanner::addReplanCount(ompl::base::PlannerData &data) const
{
    data.properties["replans INTEGER"] = std::to_string(replans_.load());
}

void Replanner::checkRequest(const ReplanRequest &request) const
{
    if (!pdef_ || !pdef_->getGoal())
        throw Exception(getName(),
                        "replan() needs a problem definition with a goal; call setProblemDefinition() first");
    if (!request.path || request.path->getStateCount() == 0)
        throw Exception(getName(), "replan() needs a request whose path holds at least the replanning configuration");
    if (request.edgeCosts.size() + 1 != request.path->getStateCount())
        throw Exception(getName(), "the request has " + std::to_string(request.edgeCosts.size()) +
                                       " edge costs for a path of " + std::to_string(request.path->getStateCount()) +
                                       " states (one per edge needed)");
}

bool Replanner::pathValid(const ompl::geometric::PathGeometric &path,
                          const ompl::base::PlannerTerminationCondition &ptc) const
{
    return planners::pathValid(*si_, path, ptc);
}

bool Replanner::startAtConfiguration(ompl::geometric::PathGeometric &path, const ompl::base::State *configuration) const
{
    ompl::base::State *first = path.getState(0);
    if (si_->getStateSpace()->equalStates(first, configuration))
        si_->copyState(first, configuration);
    else if (si_->checkMotion(configuration, first))
        path.prepend(configuration);
    else
        return false;
    return true;
}

bool Replanner::simplifyPath(ompl::geometric::PathGeometric &path, const ompl::base::PlannerTerminationCondition &ptc,
                             const ompl::base::OptimizationObjectivePtr &objective) const
{
    if (path.getStateCount() < 3 || ptc)
        return false;
    ompl::geometric::PathGeometric shortcut(path);
    ompl::geometric::PathSimplifier simplifier(si_, ompl::base::GoalPtr(), objective);
    if (!shortcutInRounds(simplifier, shortcut, ptc))
        return false;
    const bool better = objective ? objective->isCostBetterThan(shortcut.cost(objective), path.cost(objective))
                                  : shortcut.length() < path.length();
    if (!better || !pathValid(shortcut, ptc))
        return false;
    path = shortcut;
    return true;
}

bool shortcutInRounds(ompl::geometric::PathSimplifier &simplifier, ompl::geometric::PathGeometric &path,
                      const ompl::base::PlannerTerminationCondition &ptc)
{
    unsigned int idle = 0;
    bool changedAny = false;
    for (unsigned int round = 0;
         round < SIMPLIFY_MAX_ROUNDS && idle < SIMPLIFY_IDLE_ROUNDS && path.getStateCount() > 2 && !ptc; ++round)
    {
        const double before = path.length();
        bool changed = simplifier.reduceVertices(path, SIMPLIFY_ATTEMPTS_PER_ROUND, SIMPLIFY_ATTEMPTS_PER_ROUND);
        if (!ptc)
            changed =
                simplifier.shortcutPath(path, SIMPLIFY_ATTEMPTS_PER_ROUND, SIMPLIFY_ATTEMPTS_PER_ROUND) || changed;
        idle = changed && path.length() < (1.0 - SIMPLIFY_MIN_GAIN) * before ? 0 : idle + 1;
        changedAny = changedAny || changed;
    }
    return changedAny;
}

bool pathValid(const ompl::base::SpaceInformation &si, const ompl::geometric::PathGeometric &path,
               const ompl::base::PlannerTerminationCondition &ptc)
{
    if (path.getStateCount() == 0 || !si.isValid(path.getState(0)))
        return false;
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        if (ptc || !si.checkMotion(path.getState(i), path.getState(i + 1)))
            return false;
    return true;
}
}  // namespace ompl_replan::planners
