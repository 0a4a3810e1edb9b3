# SPDX-License-Identifier: BSD-3-Clause
# The safety layer: speed and separation monitoring after ISO/TS 15066 (protective separation distance, speed limit).
add_ompl_replan_test(test_safety LABEL unit
    SOURCES test_SeparationMonitoring.cpp)
