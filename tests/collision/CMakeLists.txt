# SPDX-License-Identifier: BSD-3-Clause
# The collision layer: scene and snapshots, the FCL state validity checker (known answers, self-collision,
# clearance, its own narrowphase against FCL's, no allocation when warm), the motion validators, a Panda plan
# re-checked state by state and edge by edge. FCL is linked for the reference computations.
add_ompl_replan_test(test_collision LABEL unit
    SOURCES test_scene.cpp test_checker.cpp test_fastpaths.cpp test_motion.cpp test_planning.cpp
            test_allocation.cpp test_inflation.cpp test_spheres.cpp
    LIBRARIES fcl)
# The checker and the scene under concurrency, an executable of its own labelled "threads": CI runs it under
# ThreadSanitizer.
add_ompl_replan_test(test_collision_threads LABEL threads SOURCES test_threads.cpp)

# The sphere kernels' AVX2 object defines nothing with external linkage but its table's accessor
# (add_kernel_symbol_test in tests/CMakeLists.txt; SphereKernelTemplates.h).
add_kernel_symbol_test(SphereKernels.Avx2ObjectDefinesOnlyItsTable src/collision/SphereKernelsAvx2.cpp
                       _ZN11ompl_replan9collision6detail17avx2SphereKernelsEv)
