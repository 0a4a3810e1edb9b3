// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_PLANNER_PARAMETERS_
#define OMPL_REPLAN_PLANNERS_PLANNER_PARAMETERS_

#include <ompl/base/Planner.h>

#include <map>
#include <string>

namespace ompl_replan::planners
{
/** \brief Applies \e parameters to \e planner with params().setParam(); throws ompl_replan::Exception naming the
    planner, the parameter and the known names for an unknown parameter, or for a value the planner rejects. */
void applyPlannerParameters(ompl::base::Planner &planner, const std::map<std::string, std::string> &parameters);
}  // namespace ompl_replan::planners

#endif
