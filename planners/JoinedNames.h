// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Private to the replanner sources: the list of known names that error messages show.
#ifndef OMPL_REPLAN_PLANNERS_JOINED_NAMES_
#define OMPL_REPLAN_PLANNERS_JOINED_NAMES_

#include <string>
#include <vector>

namespace ompl_replan::planners::detail
{
/** \e names separated by ", ". */
inline std::string joinedNames(const std::vector<std::string> &names)
{
    std::string result;
    for (const auto &name : names)
        result += (result.empty() ? "" : ", ") + name;
    return result;
}
}  // namespace ompl_replan::planners::detail

#endif
