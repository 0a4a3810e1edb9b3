# SPDX-License-Identifier: BSD-3-Clause
# The robot layer: kinematics (against a KDL oracle built from the URDF), model structure, geometry, bad input.
add_ompl_replan_test(test_robot LABEL unit
    SOURCES KdlOracle.cpp test_kinematics.cpp test_model.cpp test_geometry.cpp test_bad_input.cpp test_spheres.cpp
    LIBRARIES ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(test_robot SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# The forward kinematics' AVX2 object defines nothing with external linkage but its accessor
# (add_kernel_symbol_test in tests/CMakeLists.txt).
add_kernel_symbol_test(ChainKernels.Avx2ObjectDefinesOnlyItsAccessor src/robot/ChainKernelsAvx2.cpp
                       _ZN11ompl_replan5robot6detail15avx2ChainKernelEv)
