// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/PlannerParameters.h"

#include "ompl_replan/Exception.h"

#include "JoinedNames.h"

#include <vector>

namespace ompl_replan::planners
{
void applyPlannerParameters(ompl::base::Planner &planner, const std::map<std::string, std::string> &parameters)
{
    auto &params = planner.params();
    for (const auto &[name, value] : parameters)
    {
        if (!params.hasParam(name))
        {
            std::vector<std::string> names;
            params.getParamNames(names);
            const std::string known = detail::joinedNames(names);
            throw Exception("planner " + planner.getName() + " has no parameter '" + name + "'; its parameters: " +
                            (known.empty() ? "none" : known));
        }
        bool accepted = false;
        std::string why;
        try
        {
            accepted = params.setParam(name, value);
        }
        catch (const Exception &)
        {
            throw;  // already names what is wrong (an unknown inner planner, ...)
        }
        catch (const std::exception &e)
        {
            why = std::string(": ") + e.what();  // OMPL's string conversions throw std::runtime_error
        }
        if (!accepted)
            throw Exception("planner " + planner.getName() + " rejected the value '" + value + "' of parameter '" +
                            name + "'" + why);
    }
}
}  // namespace ompl_replan::planners
