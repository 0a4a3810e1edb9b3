# SPDX-License-Identifier: BSD-3-Clause
# Benchmark programs (not tests; bench_stalls is plain C++): see docs/benchmarks.md for how to run them.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ompl_replan benchmark::benchmark fcl ompl_replan_warnings)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(${name} PRIVATE
        OMPL_REPLAN_TEST_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/../shared/robots")
endforeach()
