# SPDX-License-Identifier: BSD-3-Clause
# The replanning manager: limits and continuity of the commands, reproducibility of simulated episodes (forked
# children), real-time episodes, stopping before an impassable wall and resuming, speed scaling, stop() during a
# long replan, replanner faults, planning on inflated obstacles, bad input, the paths reported during a call, and the
# parts driven alone. Label "threads": CI also runs it under ThreadSanitizer.
add_ompl_replan_test(test_manager LABEL threads
    SOURCES test_episodes.cpp test_faults.cpp test_input.cpp test_padding.cpp test_parts.cpp test_moving.cpp test_reports.cpp ManagerTestUtils.cpp)
target_include_directories(test_manager PRIVATE ${PROJECT_SOURCE_DIR}/src/manager)  # the parts' private headers
