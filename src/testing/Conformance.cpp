// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The one-line form of the conformance suite (ReplannerConformance.h): replanners from plugins.
#include "ompl_replan/planners/ReplannerPlugin.h"
#include "ompl_replan/testing/ReplannerConformance.h"

namespace ompl_replan::test
{
planners::ReplannerAllocator fromPlugin(const std::string &file, const std::string &name)
{
    return [file, name](const ompl::base::SpaceInformationPtr &si)
    {
        planners::loadReplannerPlugin(file);  // loads it on the first call only
        return planners::allocateReplanner(name, si);
    };
}
}  // namespace ompl_replan::test
