# SPDX-License-Identifier: BSD-3-Clause
# The robot layer: kinematics (against a KDL oracle built from the URDF), model structure, geometry, bad input.
add_ompl_replan_test(test_robot LABEL unit
    SOURCES KdlOracle.cpp test_kinematics.cpp test_model.cpp test_geometry.cpp test_bad_input.cpp test_spheres.cpp
    LIBRARIES ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(test_robot SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# The forward kinematics' AVX2 object defines nothing with external linkage but its accessor (as the sphere
# kernels', tests/collision/CMakeLists.txt).
if(OMPL_REPLAN_AVX2_KERNELS AND CMAKE_NM)
    add_test(NAME ChainKernels.Avx2ObjectDefinesOnlyItsAccessor
             COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                     -DOBJECT=${PROJECT_BINARY_DIR}/CMakeFiles/ompl_replan.dir/src/robot/ChainKernelsAvx2.cpp.o
                     -DACCESSOR=_ZN11ompl_replan5robot6detail15avx2ChainKernelEv
                     -P ${PROJECT_SOURCE_DIR}/tests/CheckKernelSymbols.cmake)
    set_tests_properties(ChainKernels.Avx2ObjectDefinesOnlyItsAccessor PROPERTIES LABELS unit)
endif()
