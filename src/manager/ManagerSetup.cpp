// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/manager/ManagerSetup.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/PlannerParameters.h"
#include "ompl_replan/planners/ReplannerRegistry.h"

namespace ompl_replan::manager
{
ReplannerFactory::ReplannerFactory(std::string name, std::map<std::string, std::string> parameters)
  : allocate_(
        [name = std::move(name), parameters = std::move(parameters)](const ompl::base::SpaceInformationPtr &si)
        {
            planners::ReplannerPtr replanner = planners::allocateReplanner(name, si);
            planners::applyPlannerParameters(*replanner, parameters);
            return replanner;
        })
{
}

planners::ReplannerPtr ReplannerFactory::make(const ompl::base::SpaceInformationPtr &si) const
{
    if (!allocate_)
        throw Exception("ReplanManager: no replanner");
    planners::ReplannerPtr replanner = allocate_(si);
    if (!replanner)
        throw Exception("ReplanManager: the replanner factory returned no replanner");
    if (replanner->getSpaceInformation() != si)
        throw Exception("ReplanManager: replanner " + replanner->getName() +
                        " plans on another SpaceInformation than the one the manager gave its factory");
    return replanner;
}
}  // namespace ompl_replan::manager
