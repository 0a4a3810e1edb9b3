# SPDX-License-Identifier: BSD-3-Clause
# The safety layer (speed and separation monitoring after ISO/TS 15066, docs/safety.md), relative to the project root.
list(APPEND OMPL_REPLAN_SOURCES
    src/safety/SeparationMonitoring.cpp
    src/safety/SeparationMonitor.cpp)
