// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_SRC_TRAJECTORY_INTERVALS_
#define OMPL_REPLAN_SRC_TRAJECTORY_INTERVALS_

#include <algorithm>
#include <cstddef>
#include <vector>

namespace ompl_replan::trajectory::detail
{
/** \brief The one of \e count consecutive intervals that holds \e s, looked for at \e hint and \e hint + 1 only
    (the common case of a caller walking forwards); \e count when neither holds it. Interval k starts at
    \e starts[k]; the first one is open below and the last one above. */
inline std::size_t intervalNear(const std::vector<double> &starts, std::size_t count, double s, std::size_t hint)
{
    for (std::size_t k = hint; k < std::min(hint + 2, count); ++k)
    {
        const bool afterStart = k == 0 || s >= starts[k];
        const bool beforeEnd = k + 1 == count || s < starts[k + 1];
        if (afterStart && beforeEnd)
            return k;
    }
    return count;
}
}  // namespace ompl_replan::trajectory::detail

#endif
