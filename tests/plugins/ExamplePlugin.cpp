// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// An example replanner plugin (docs/newReplanner.md, "As a plugin"), built as a shared library of its own:
// StraightLineFirst tries the straight motion from the replanning configuration to the goal, and plans with
// FromScratch (RRTConnect) when that motion is blocked.
#include <ompl_replan/planners/FromScratch.h>
#include <ompl_replan/planners/ReplannerPlugin.h>

#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>

#include <memory>

namespace
{
class StraightLineFirst : public ompl_replan::planners::FromScratch
{
public:
    explicit StraightLineFirst(const ompl::base::SpaceInformationPtr &si) : FromScratch(si, "RRTConnect")
    {
        setName("StraightLineFirst");
    }

    ompl_replan::planners::ReplanResult replan(const ompl_replan::planners::ReplanRequest &request,
                                               const ompl::base::PlannerTerminationCondition &ptc) override
    {
        checkRequest(request);
        // A free current path is FromScratch's business (it keeps it unless it finds a shorter one).
        const auto *goal = dynamic_cast<const ompl::base::GoalState *>(pdef_->getGoal().get());
        const ompl::base::State *from = request.configuration();
        if (request.obstructed() && goal != nullptr && !ptc() && si_->isValid(from) &&
            si_->checkMotion(from, goal->getState()))
        {
            ompl_replan::planners::ReplanResult result;
            result.status = ompl_replan::planners::ReplanStatus::NEW_PATH;
            result.path = std::make_shared<ompl::geometric::PathGeometric>(si_, from, goal->getState());
            result.statistics.iterations = 1;
            return result;
        }
        return FromScratch::replan(request, ptc);
    }
};
}  // namespace

OMPL_REPLAN_PLUGIN(registrar)
{
    registrar.add<StraightLineFirst>("StraightLineFirst");
}
