# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets (clang only). Two ways to build them (scripts/fuzz.sh does both, docs/fuzzing.md says when):
# - inside the project (-DCMAKE_CXX_COMPILER=clang++ -DOMPL_REPLAN_BUILD_FUZZERS=ON), which instruments the whole
#   library for coverage and the sanitizers: the real fuzzing;
# - as a project of its own against an installed ompl_replan (cmake -S fuzz -DCMAKE_PREFIX_PATH=PREFIX): only the
#   targets are instrumented, so libFuzzer mutates the seeds nearly blind, but crashes, hangs, runaway memory and
#   escaping exceptions still show, in a minute's build (what CI runs).
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
    cmake_minimum_required(VERSION 3.18)
    project(ompl_replan_fuzz LANGUAGES CXX)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "the fuzz targets need clang (-DCMAKE_CXX_COMPILER=clang++)")
    endif()
    find_package(ompl_replan 0.1 REQUIRED)
    set(library ompl_replan::ompl_replan)
    set(sanitizers -fsanitize=fuzzer,address,undefined)
else()
    set(library ompl_replan ompl_replan_warnings)
    set(sanitizers -fsanitize=fuzzer)  # the project's build adds the sanitizers everywhere
endif()
get_filename_component(source_root "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

foreach(target fuzz_urdf fuzz_scenario fuzz_command_line)
    add_executable(${target} ${target}.cpp)
    target_link_libraries(${target} PRIVATE ${library})
    target_compile_options(${target} PRIVATE ${sanitizers} -g)
    target_link_options(${target} PRIVATE ${sanitizers})
    target_compile_definitions(${target} PRIVATE
        OMPL_REPLAN_FUZZ_RESOURCES="${source_root}/tests/resources/robot"
        OMPL_REPLAN_FUZZ_ROBOTS="${source_root}/../shared/robots")
endforeach()
