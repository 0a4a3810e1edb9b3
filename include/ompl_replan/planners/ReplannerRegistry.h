// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_REPLANNER_REGISTRY_
#define OMPL_REPLAN_PLANNERS_REPLANNER_REGISTRY_

#include "ompl_replan/planners/GeometricPlanners.h"  // allocateGeometricPlanner(), for the code that used it from here
#include "ompl_replan/planners/Replanner.h"

#include <functional>
#include <string>
#include <vector>

/** \file
    Allocation of replanners by name, for configuration files, the benchmark tool and the demos; replanners
    from shared libraries register here too (ReplannerPlugin.h). OMPL's geometric planners by name are in
    GeometricPlanners.h. All functions are thread-safe. */

namespace ompl_replan::planners
{
/** \brief Makes a replanner for a SpaceInformation. */
using ReplannerAllocator = std::function<ReplannerPtr(const ompl::base::SpaceInformationPtr &)>;

/** \brief A new replanner of the type registered as \e name ("FromScratch", ...). Throws
    ompl_replan::Exception, listing the registered names, when \e name is unknown; also when \e si is null or
    the allocator returns null. */
ReplannerPtr allocateReplanner(const std::string &name, const ompl::base::SpaceInformationPtr &si);

/** \brief Registers (or, for a name already registered, replaces) the allocator of \e name. Throws
    ompl_replan::Exception for an empty name or an empty allocator. */
void registerReplanner(const std::string &name, ReplannerAllocator allocator);

/** \brief The registered replanner names, sorted. */
std::vector<std::string> registeredReplanners();

}  // namespace ompl_replan::planners

#endif
