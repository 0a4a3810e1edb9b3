# SPDX-License-Identifier: BSD-3-Clause
# Replanners from shared libraries: an example plugin (a MODULE library, as a plugin author builds it), broken
# ones the loader must refuse, the loader's tests with the one-line conformance suite on the example, and an
# episode of the benchmark tool with the plugin.
add_library(ompl_replan_example_plugin MODULE ExamplePlugin.cpp)
target_link_libraries(ompl_replan_example_plugin PRIVATE ompl_replan ompl_replan_warnings)
set(broken_kinds no_entry other_abi throwing)
foreach(kind IN LISTS broken_kinds)
    list(FIND broken_kinds ${kind} index)
    math(EXPR index "${index} + 1")
    add_library(ompl_replan_${kind}_plugin MODULE BrokenPlugin.cpp)
    target_link_libraries(ompl_replan_${kind}_plugin PRIVATE ompl_replan ompl_replan_warnings)
    target_compile_definitions(ompl_replan_${kind}_plugin PRIVATE BROKEN_PLUGIN_KIND=${index})
endforeach()

add_ompl_replan_test(test_plugins LABEL unit SOURCES test_plugins.cpp LIBRARIES ompl_replan_testing)
add_dependencies(test_plugins ompl_replan_example_plugin ompl_replan_no_entry_plugin ompl_replan_other_abi_plugin
                 ompl_replan_throwing_plugin)
target_compile_definitions(test_plugins PRIVATE
    OMPL_REPLAN_EXAMPLE_PLUGIN="$<TARGET_FILE:ompl_replan_example_plugin>"
    OMPL_REPLAN_NO_ENTRY_PLUGIN="$<TARGET_FILE:ompl_replan_no_entry_plugin>"
    OMPL_REPLAN_OTHER_ABI_PLUGIN="$<TARGET_FILE:ompl_replan_other_abi_plugin>"
    OMPL_REPLAN_THROWING_PLUGIN="$<TARGET_FILE:ompl_replan_throwing_plugin>")

if(TARGET ompl_replan_benchmark)
    add_test(NAME Plugins.BenchmarkEpisode
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin_benchmark.sh $<TARGET_FILE:ompl_replan_benchmark>
                     $<TARGET_FILE:ompl_replan_example_plugin> ${PROJECT_SOURCE_DIR}/scenarios/point3d_simple.yaml)
    set_tests_properties(Plugins.BenchmarkEpisode PROPERTIES LABELS integration TIMEOUT 600)
endif()
