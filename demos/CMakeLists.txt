# SPDX-License-Identifier: BSD-3-Clause
# One program per file: demo_<Topic>.cpp, plus the benchmark tool. Their command lines use CLI11 (header-only,
# Debian's libcli11-dev) with the checks of CommandLine.h.
find_package(CLI11 CONFIG REQUIRED)
file(GLOB demo_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/demo_*.cpp)
foreach(src ${demo_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ompl_replan ompl_replan_warnings CLI11::CLI11)
    target_compile_definitions(${name} PRIVATE
        OMPL_REPLAN_DEFAULT_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/../shared/robots")
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

add_executable(ompl_replan_benchmark ompl_replan_benchmark.cpp)
target_link_libraries(ompl_replan_benchmark PRIVATE ompl_replan ompl_replan_warnings CLI11::CLI11)
target_compile_definitions(ompl_replan_benchmark PRIVATE
    OMPL_REPLAN_DEFAULT_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/../shared/robots")
install(TARGETS ompl_replan_benchmark RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
