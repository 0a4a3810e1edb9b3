# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

# Where the real robot models live (../shared/robots beside the project); OMPL_REPLAN_ROBOTS_DIR in the
# environment overrides it when the tests run.
set(OMPL_REPLAN_TEST_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/../shared/robots" CACHE PATH "Robot models for the tests")

add_library(ompl_replan_test_main STATIC TestUtils.cpp)  # main() from ompl_replan_testing_main (src/testing/)
target_link_libraries(ompl_replan_test_main PUBLIC ompl_replan ompl_replan_testing_main GTest::gtest GTest::gmock
                      PRIVATE ompl_replan_warnings)
target_include_directories(ompl_replan_test_main PUBLIC ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(ompl_replan_test_main PUBLIC
    OMPL_REPLAN_TEST_ROBOTS_DIR="${OMPL_REPLAN_TEST_ROBOTS_DIR}"
    OMPL_REPLAN_TEST_RESOURCES_DIR="${PROJECT_SOURCE_DIR}/tests/resources"
    OMPL_REPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# add_ompl_replan_test(NAME LABEL label SOURCES a.cpp b.cpp [LIBRARIES ...])
function(add_ompl_replan_test name)
    cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBRARIES" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ompl_replan_test_main ompl_replan_warnings ${ARG_LIBRARIES})
    if(NOT ARG_LABEL)
        set(ARG_LABEL unit)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

# add_kernel_symbol_test(NAME SOURCE ACCESSOR): an AVX2 kernel object (the library's object of SOURCE) defines nothing
# with external linkage but its accessor ACCESSOR (a mangled name): an inline function compiled there for AVX2 and
# emitted as a weak symbol could be linked in where the baseline's copy is called, and fault on a CPU without AVX2.
function(add_kernel_symbol_test name source accessor)
    if(NOT OMPL_REPLAN_AVX2_KERNELS OR NOT CMAKE_NM)
        return()
    endif()
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                     -DOBJECT=${PROJECT_BINARY_DIR}/CMakeFiles/ompl_replan.dir/${source}.o -DACCESSOR=${accessor}
                     -P ${PROJECT_SOURCE_DIR}/tests/CheckKernelSymbols.cmake)
    set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()

foreach(area robot collision trajectory safety planners manager tools benchmark plugins)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
        add_subdirectory(${area})
    endif()
endforeach()
