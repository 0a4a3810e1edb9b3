// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Private to the goal-rooted tree replanners (planners/drrt/, DRRT, DRRTstar).
#ifndef OMPL_REPLAN_PLANNERS_DRRT_SCOPED_STATE_
#define OMPL_REPLAN_PLANNERS_DRRT_SCOPED_STATE_

#include <ompl/base/SpaceInformation.h>

namespace ompl_replan::planners::drrt
{
/** Frees a state allocated for the duration of a scope. */
class ScopedState
{
public:
    explicit ScopedState(const ompl::base::SpaceInformationPtr &si) : si_(si.get()), state_(si->allocState())
    {
    }
    ~ScopedState()
    {
        si_->freeState(state_);
    }
    ScopedState(const ScopedState &) = delete;
    ScopedState &operator=(const ScopedState &) = delete;
    ompl::base::State *get() const
    {
        return state_;
    }

private:
    ompl::base::SpaceInformation *si_;
    ompl::base::State *state_;
};
}  // namespace ompl_replan::planners::drrt

#endif
