# SPDX-License-Identifier: BSD-3-Clause
# The conformance suite for replanners built outside the project (include/ompl_replan/testing/): its scenes, and a
# test main. Installed and exported as ompl_replan::testing and ompl_replan::testing_main (the package's
# "testing" component); the project's own tests use them too.
find_package(GTest REQUIRED)

add_library(ompl_replan_testing STATIC PointScene.cpp Conformance.cpp OMPLTools.cpp)
add_library(ompl_replan_testing_main STATIC TestMain.cpp)
foreach(target ompl_replan_testing ompl_replan_testing_main)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_EXTENSIONS OFF)
    target_link_libraries(${target} PUBLIC ompl_replan GTest::gtest PRIVATE $<BUILD_INTERFACE:ompl_replan_warnings>)
endforeach()
set_target_properties(ompl_replan_testing PROPERTIES EXPORT_NAME testing)
set_target_properties(ompl_replan_testing_main PROPERTIES EXPORT_NAME testing_main)
add_library(ompl_replan::testing ALIAS ompl_replan_testing)
add_library(ompl_replan::testing_main ALIAS ompl_replan_testing_main)

install(TARGETS ompl_replan_testing ompl_replan_testing_main EXPORT ompl_replanTestingTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT ompl_replanTestingTargets NAMESPACE ompl_replan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ompl_replan)
