# SPDX-License-Identifier: BSD-3-Clause
# A consumer of the installed package: find_package(ompl_replan), link ompl_replan::ompl_replan, run; a replanner
# plugin built against it, which the consumer loads; demo_ompl_benchmark built against it (.ci/run reads its OMPL
# log with ompl_benchmark_statistics); and, when the package has its testing component, the
# conformance suite on that plugin in one line.
cmake_minimum_required(VERSION 3.18)
project(ompl_replan_consumer LANGUAGES CXX)
find_package(ompl_replan 0.1 REQUIRED OPTIONAL_COMPONENTS testing)
add_library(ompl_replan_consumer_plugin MODULE plugin.cpp)
target_link_libraries(ompl_replan_consumer_plugin PRIVATE ompl_replan::ompl_replan)
add_executable(ompl_replan_consumer main.cpp)
target_link_libraries(ompl_replan_consumer PRIVATE ompl_replan::ompl_replan)
target_compile_definitions(ompl_replan_consumer PRIVATE CONSUMER_PLUGIN="$<TARGET_FILE:ompl_replan_consumer_plugin>")
add_dependencies(ompl_replan_consumer ompl_replan_consumer_plugin)
# An OMPL user's benchmark program: the replanners, the plugin's among them, in ompl::tools::Benchmark.
find_package(CLI11 CONFIG REQUIRED)
add_executable(ompl_replan_consumer_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/../../demos/demo_ompl_benchmark.cpp)
target_link_libraries(ompl_replan_consumer_benchmark PRIVATE ompl_replan::ompl_replan CLI11::CLI11)
target_include_directories(ompl_replan_consumer_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../demos)
if(TARGET ompl_replan::testing)
    add_executable(ompl_replan_consumer_conformance test_plugin.cpp)
    target_link_libraries(ompl_replan_consumer_conformance PRIVATE ompl_replan::testing ompl_replan::testing_main)
    target_compile_definitions(ompl_replan_consumer_conformance PRIVATE
                               CONSUMER_PLUGIN="$<TARGET_FILE:ompl_replan_consumer_plugin>")
    add_dependencies(ompl_replan_consumer_conformance ompl_replan_consumer_plugin)
endif()
