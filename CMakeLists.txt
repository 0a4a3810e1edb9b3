# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.18)
project(ompl_replan VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Continuous path replanning for OMPL: replanners, a replanning manager, FCL collision checking")

option(OMPL_REPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMPL_REPLAN_BUILD_DEMOS "Build the demos and the benchmark tool" ON)
option(OMPL_REPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
find_package(Doxygen QUIET)
option(OMPL_REPLAN_BUILD_DOCS "Build the Doxygen documentation (target docs; default ON when doxygen is found)"
       ${DOXYGEN_FOUND})
option(OMPL_REPLAN_WERROR "Treat compiler warnings as errors" OFF)
set(OMPL_REPLAN_SANITIZE "" CACHE STRING "Sanitizers to build with: empty, 'address,undefined' or 'thread'")
option(OMPL_REPLAN_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only; instruments the whole build)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(FindOMPLTarget)
find_package(fcl 0.7 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # header-only, PRIVATE: results.json (tools/EpisodeResults.cpp)
find_package(CLI11 CONFIG REQUIRED)  # header-only, PRIVATE: the benchmark tool's command line (tools/BenchmarkCommandLine.cpp)

if(OMPL_REPLAN_SANITIZE)
    # -O1 and line tables only (they override the build type's -O2 -g): half the compile time of -O2 -g, as the
    # sanitizers' own documentation recommends, with file:line in every report.
    add_compile_options(-fsanitize=${OMPL_REPLAN_SANITIZE} -fno-omit-frame-pointer -O1 -g1)
    add_link_options(-fsanitize=${OMPL_REPLAN_SANITIZE})
endif()

if(OMPL_REPLAN_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "OMPL_REPLAN_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++; scripts/fuzz.sh)")
    endif()
    # Coverage for libFuzzer in everything the targets call; the targets link the fuzzer's main (fuzz/).
    add_compile_options(-fsanitize=fuzzer-no-link)
    add_link_options(-fsanitize=fuzzer-no-link)
endif()

# Compiler warnings for our own targets only.
add_library(ompl_replan_warnings INTERFACE)
# GCC 12 reports -Wfree-nonheap-object inside std::vector growth that it has inlined (a known false positive of that
# release); it stays a warning even with -Werror.
target_compile_options(ompl_replan_warnings INTERFACE -Wall -Wextra -Wpedantic $<IF:$<CXX_COMPILER_ID:GNU>,-Wshadow=local,-Wshadow> -Wnon-virtual-dtor
                       $<$<BOOL:${OMPL_REPLAN_WERROR}>:-Werror -Wno-error=free-nonheap-object>)

# Build-time data: the project's own arm model is embedded in the library so the default demo runs anywhere.
file(READ "${PROJECT_SOURCE_DIR}/data/urdf/ompl_replan_arm.urdf" OMPL_REPLAN_ARM_URDF)
configure_file(src/robot/EmbeddedModels.cpp.in "${PROJECT_BINARY_DIR}/generated/EmbeddedModels.cpp" @ONLY)

# AVX2 + FMA kernels (the sphere filter's, the forward kinematics'), each in a file of its own compiled for them
# and chosen at run time when the CPU has them; the rest of the library keeps the baseline instruction set. Only on
# x86-64, with xsimd, and with a compiler that takes the flags.
include(CheckCXXCompilerFlag)
include(CheckIncludeFileCXX)
set(OMPL_REPLAN_AVX2_KERNELS OFF)
check_include_file_cxx(xsimd/xsimd.hpp OMPL_REPLAN_HAVE_XSIMD_HEADER)
if(OMPL_REPLAN_HAVE_XSIMD_HEADER AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    check_cxx_compiler_flag("-mavx2 -mfma" OMPL_REPLAN_COMPILER_TAKES_AVX2)
    set(OMPL_REPLAN_AVX2_KERNELS ${OMPL_REPLAN_COMPILER_TAKES_AVX2})
endif()

set(OMPL_REPLAN_SOURCES "")
# Each layer lists its own sources (src/<layer>/Sources.cmake; the replanners in planners/Sources.cmake).
foreach(area src/robot src/collision src/trajectory src/safety planners src/manager src/tools)
    if(EXISTS "${PROJECT_SOURCE_DIR}/${area}/Sources.cmake")
        include("${PROJECT_SOURCE_DIR}/${area}/Sources.cmake")
    endif()
endforeach()

add_library(ompl_replan SHARED ${OMPL_REPLAN_SOURCES} "${PROJECT_BINARY_DIR}/generated/EmbeddedModels.cpp")
add_library(ompl_replan::ompl_replan ALIAS ompl_replan)
target_compile_features(ompl_replan PUBLIC cxx_std_17)
set_target_properties(ompl_replan PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(ompl_replan PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ompl_replan
    PUBLIC ompl::ompl Eigen3::Eigen Threads::Threads
    PRIVATE fcl urdfdom::urdfdom_model assimp::assimp yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:ompl_replan_warnings>)

if(OMPL_REPLAN_BUILD_DEMOS)
    add_subdirectory(demos)
endif()
if(OMPL_REPLAN_BUILD_TESTS)
    enable_testing()
    add_subdirectory(src/testing)  # the conformance suite's library, installed for plugins' tests
    add_subdirectory(tests)
endif()
if(OMPL_REPLAN_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
if(OMPL_REPLAN_BUILD_FUZZERS)
    add_subdirectory(fuzz)
endif()
if(OMPL_REPLAN_BUILD_DOCS)
    if(NOT DOXYGEN_FOUND)
        message(FATAL_ERROR "OMPL_REPLAN_BUILD_DOCS is ON but doxygen was not found (scripts/setup.sh installs it)")
    endif()
    add_subdirectory(docs)
endif()

# ---- install and package config ----
install(TARGETS ompl_replan EXPORT ompl_replanTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ompl_replan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES data/urdf/ompl_replan_arm.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/ompl_replan/urdf)
set(OMPL_REPLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ompl_replan)
install(EXPORT ompl_replanTargets NAMESPACE ompl_replan:: DESTINATION ${OMPL_REPLAN_CMAKE_DIR})
configure_package_config_file(cmake/ompl_replanConfig.cmake.in "${PROJECT_BINARY_DIR}/ompl_replanConfig.cmake"
                              INSTALL_DESTINATION ${OMPL_REPLAN_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ompl_replanConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/ompl_replanConfig.cmake" "${PROJECT_BINARY_DIR}/ompl_replanConfigVersion.cmake"
              cmake/FindOMPLTarget.cmake DESTINATION ${OMPL_REPLAN_CMAKE_DIR})
