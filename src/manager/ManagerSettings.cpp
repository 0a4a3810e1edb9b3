// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/manager/ManagerSettings.h"

#include "ompl_replan/Exception.h"

#include <cmath>

namespace ompl_replan::manager
{
namespace
{
void requirePositive(double value, const char *name)
{
    if (!(std::isfinite(value) && value > 0.0))
        throw Exception(std::string("manager settings: ") + name + " must be positive and finite (got " +
                        std::to_string(value) + ")");
}
}  // namespace

void ManagerSettings::validate() const
{
    requirePositive(executionRate, "execution_rate");
    requirePositive(checkRate, "check_rate");
    requirePositive(replanPeriod, "replan_period");
    requirePositive(effectiveReplanBudget(), "replan_budget");
    requirePositive(effectiveLookahead(), "lookahead");
    requirePositive(goalTolerance, "goal_tolerance");
    requirePositive(timeLimit, "time_limit");
    requirePositive(speedScalingRate, "speed_scaling_rate");
    requirePositive(blendTolerance, "blend_tolerance");
    if (!(std::isfinite(speedScalingReserve) && speedScalingReserve >= 0.0 && speedScalingReserve < 1.0))
        throw Exception("manager settings: speed_scaling_reserve must be in [0, 1) (got " +
                        std::to_string(speedScalingReserve) + ")");
    if (!(std::isfinite(stopMargin) && stopMargin >= 0.0))
        throw Exception("manager settings: stop_margin must be zero or positive");
    if (!(std::isfinite(planningPadding) && planningPadding >= 0.0))
        throw Exception("manager settings: planning_padding must be zero or positive");
    if (!std::isfinite(checkHorizon) || checkHorizon == 0.0)
        throw Exception(
            "manager settings: check_horizon must be positive (or negative for the default) and finite "
            "(got " +
            std::to_string(checkHorizon) + ")");
    requirePositive(predictionSlab, "prediction_slab");
    separation.validate("manager settings: separation");
    if (effectiveReplanBudget() > replanPeriod)
        throw Exception("manager settings: replan_budget (" + std::to_string(effectiveReplanBudget()) +
                        " s) is longer than replan_period (" + std::to_string(replanPeriod) + " s)");
    if (checkRate > executionRate)
        throw Exception("manager settings: check_rate (" + std::to_string(checkRate) +
                        " Hz) is above execution_rate (" + std::to_string(executionRate) + " Hz)");
    if (1.0 / checkRate > replanPeriod)
        throw Exception("manager settings: the scene check (" + std::to_string(checkRate) +
                        " Hz) must run at least once per replan_period (" + std::to_string(replanPeriod) + " s)");
    if (!(switchMargin >= 0.0 && switchMargin < 1.0))
        throw Exception("ManagerSettings: switchMargin must be in [0, 1), got " + std::to_string(switchMargin));
    if (budget == BudgetMode::WORK && workBudget == 0)
        throw Exception("manager settings: work_budget must be positive with the work-based budget");
}
}  // namespace ompl_replan::manager
