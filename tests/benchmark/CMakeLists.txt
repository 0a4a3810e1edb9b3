# SPDX-License-Identifier: BSD-3-Clause
if(TARGET ompl_replan_benchmark)
    add_test(NAME BenchmarkTool.EndToEnd
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_benchmark_tool.sh $<TARGET_FILE:ompl_replan_benchmark>
                     ${PROJECT_SOURCE_DIR}/scenarios/point3d_simple.yaml)
    set_tests_properties(BenchmarkTool.EndToEnd PROPERTIES LABELS integration TIMEOUT 600)
    add_test(NAME BenchmarkTool.SweepThroughGnuParallel
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_parallel.sh $<TARGET_FILE:ompl_replan_benchmark>
                     ${PROJECT_SOURCE_DIR}/scenarios/point3d_simple.yaml)
    set_tests_properties(BenchmarkTool.SweepThroughGnuParallel PROPERTIES LABELS integration TIMEOUT 600)
endif()

if(TARGET demo_ompl_benchmark)  # the example plugin comes from tests/plugins
    add_test(NAME OMPLTools.BenchmarkLogLoads
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_ompl_benchmark.sh $<TARGET_FILE:demo_ompl_benchmark>
                     $<TARGET_FILE:ompl_replan_example_plugin> StraightLineFirst)
    set_tests_properties(OMPLTools.BenchmarkLogLoads PROPERTIES LABELS integration TIMEOUT 600)
endif()

if(TARGET demo_replanning)  # short episodes: a few seconds each
    add_test(NAME DemoReplanning.Reproducible
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_replanning.sh $<TARGET_FILE:demo_replanning> reproducible)
    foreach(robot ur5e iiwa)
        add_test(NAME DemoReplanning.Robot_${robot}
                 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_replanning.sh $<TARGET_FILE:demo_replanning> robot
                         ${robot})
    endforeach()
    add_test(NAME DemoReplanning.BadReplannerParameter
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_replanning.sh $<TARGET_FILE:demo_replanning>
                     bad-parameter)
    # Seconds in a release build; under AddressSanitizer the two MARS runs of Reproducible took 269 s in one CI run
    # and over 300 s in the next, so the limit leaves room for a sanitizer build on a loaded machine.
    set_tests_properties(DemoReplanning.Reproducible DemoReplanning.Robot_ur5e DemoReplanning.Robot_iiwa
                         DemoReplanning.BadReplannerParameter PROPERTIES LABELS integration TIMEOUT 900)
endif()
