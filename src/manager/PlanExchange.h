// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_PLAN_EXCHANGE_
#define OMPL_REPLAN_MANAGER_PLAN_EXCHANGE_

#include "SharedBlock.h"

#include <atomic>
#include <cstdint>
#include <mutex>

namespace ompl_replan::manager::detail
{
/** The plan exchange: the plan the robot follows (active), the one published to follow it (pending), and who
    decides between them. Producers (the path check, the replan step) publish; the execution step switches to a
    pending plan by claiming it; the path check withdraws one by claiming it. One compare-exchange on the plan's
    claim decides, so a plan is never both followed and withdrawn (see Plan::Claim).

    The exchange keeps a reference to the plan last replaced, so the execution step never drops the last reference
    to a plan (it would free it, which allocates nothing but may take a lock in the allocator). */
class PlanExchange
{
public:
    /** The plan the robot follows (any thread). */
    PlanPtr active() const
    {
        return std::atomic_load(&active_);
    }
    /** The plan published to follow it, or null (any thread). */
    PlanPtr pending() const
    {
        return std::atomic_load(&pending_);
    }

    /** Installs the first plan, before any loop runs. */
    void begin(PlanPtr plan)
    {
        std::atomic_store(&active_, std::move(plan));
    }

    /** Makes \e plan the pending one (producers; serialised among them). */
    void publish(PlanPtr plan);

    /** The execution step, having claimed \e plan (Claim::SWITCHED): it is the active plan now. The caller holds
        its own reference, and the exchange still holds the pending one, so nothing is freed here. */
    void switchTo(const PlanPtr &plan)
    {
        std::atomic_store(&active_, plan);
    }

    /** Claims \e plan as withdrawn and takes it out of the exchange if it is still pending. Returns false if the
        plan was claimed before (\e seen then says how: Claim::SWITCHED means the robot follows it now). */
    bool withdraw(const PlanPtr &plan, Plan::Claim &seen);

    std::uint64_t nextPlanVersion()
    {
        return nextPlanVersion_++;
    }
    std::uint64_t nextPathVersion()
    {
        return nextPathVersion_++;
    }

private:
    PlanPtr active_;           // std::atomic_load / std::atomic_store
    PlanPtr pending_;          // std::atomic_load / std::atomic_store
    PlanPtr retired_;          // the plan last taken out of pending_, kept alive for the execution step
    std::mutex publishMutex_;  // serialises the producers
    std::atomic<std::uint64_t> nextPlanVersion_{1};
    std::atomic<std::uint64_t> nextPathVersion_{1};
};
}  // namespace ompl_replan::manager::detail

#endif
