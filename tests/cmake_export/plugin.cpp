// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// A replanner plugin built against the installed ompl_replan: FromScratch registered as "ConsumerFromScratch".
#include <ompl_replan/planners/FromScratch.h>
#include <ompl_replan/planners/ReplannerPlugin.h>

OMPL_REPLAN_PLUGIN(registrar)
{
    registrar.add("ConsumerFromScratch", [](const ompl::base::SpaceInformationPtr &si)
                  { return std::make_shared<ompl_replan::planners::FromScratch>(si, "RRTConnect"); });
}
