# SPDX-License-Identifier: BSD-3-Clause
# The manager: ReplanManager.cpp assembles the parts (docs/architecture.md, "The manager's parts"); their private
# headers live beside them.
list(APPEND OMPL_REPLAN_SOURCES
    src/manager/ManagerSettings.cpp
    src/manager/ManagerSetup.cpp
    src/manager/PlanExchange.cpp
    src/manager/Reporter.cpp
    src/manager/RunControl.cpp
    src/manager/Validation.cpp
    src/manager/ExecutionStep.cpp
    src/manager/PathCheck.cpp
    src/manager/ReplanStep.cpp
    src/manager/Schedules.cpp
    src/manager/ReplanManager.cpp)
