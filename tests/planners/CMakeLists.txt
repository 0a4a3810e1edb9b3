# SPDX-License-Identifier: BSD-3-Clause
# The replanners' tests: the shared conformance suite (ompl_replan/testing/ReplannerConformance.h, its scenes in
# ompl_replan_testing, src/testing/), one
# test_<Replanner>.cpp per replanner that instantiates it, and the registry's tests.
set(OMPL_REPLAN_PLANNER_TEST_SOURCES
    test_ReplannerRegistry.cpp
    test_FromScratch.cpp
    test_DRRT.cpp
    test_DRRTstar.cpp
    test_GoalRootedTree.cpp
    test_DeferredRemovalNearestNeighbors.cpp
    test_MARS.cpp
    test_MPRRT.cpp
    test_TerminationWatch.cpp)
add_ompl_replan_test(test_planners LABEL unit SOURCES ${OMPL_REPLAN_PLANNER_TEST_SOURCES} LIBRARIES ompl_replan_testing)
target_include_directories(test_planners PRIVATE ${PROJECT_SOURCE_DIR})  # the replanners' private headers
# MPRRT runs threads: its tests also form an executable of their own, labelled "threads", which CI runs under
# ThreadSanitizer.
add_ompl_replan_test(test_mprrt LABEL threads SOURCES test_MPRRT.cpp LIBRARIES ompl_replan_testing)
target_compile_definitions(test_mprrt PRIVATE OMPL_REPLAN_TEST_MPRRT_ALONE)  # suite MPRRTThreads, not MPRRT
