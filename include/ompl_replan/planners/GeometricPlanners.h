// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_GEOMETRIC_PLANNERS_
#define OMPL_REPLAN_PLANNERS_GEOMETRIC_PLANNERS_

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <string>
#include <vector>

/** \file
    Allocation of OMPL geometric planners by name, for the replanners that wrap OMPL planners (FromScratch, MARS,
    MPRRT, and out-of-tree ones) and for configuration files. Apart from the replanner registry
    (ReplannerRegistry.h), so that a replanner needs only this. All functions are thread-safe. */

namespace ompl_replan::planners
{
/** \brief A new OMPL geometric planner by name ("RRTConnect", "RRTstar", "BITstar", "PRM", ...; see
    geometricPlannerNames()), with OMPL's default settings except that "BITstar" and "ABITstar" use an r-disc
    neighbourhood (the k-nearest versions are "kBITstar" and "kABITstar"). Throws ompl_replan::Exception,
    listing the known names, when \e name is unknown or \e si is null. */
ompl::base::PlannerPtr allocateGeometricPlanner(const std::string &name, const ompl::base::SpaceInformationPtr &si);

/** \brief The names allocateGeometricPlanner() knows, sorted. */
std::vector<std::string> geometricPlannerNames();
}  // namespace ompl_replan::planners

#endif
