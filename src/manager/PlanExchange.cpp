// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "PlanExchange.h"

namespace ompl_replan::manager::detail
{
void PlanExchange::publish(PlanPtr plan)
{
    std::scoped_lock lock(publishMutex_);
    // The previous pending plan may still be read by the execution step: keep it alive here, so that the last
    // reference the execution step drops is never the one that frees it.
    retired_ = std::atomic_load(&pending_);
    std::atomic_store(&pending_, std::move(plan));
}

bool PlanExchange::withdraw(const PlanPtr &plan, Plan::Claim &seen)
{
    if (!plan->tryClaim(Plan::Claim::WITHDRAWN, seen))
        return false;
    std::scoped_lock lock(publishMutex_);
    if (std::atomic_load(&pending_) == plan)
    {
        retired_ = plan;
        std::atomic_store(&pending_, PlanPtr());
    }
    return true;
}
}  // namespace ompl_replan::manager::detail
