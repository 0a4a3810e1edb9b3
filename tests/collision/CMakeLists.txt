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

# The AVX2 kernels' object must define nothing with external linkage but its table's accessor: an inline function
# compiled there for AVX2 and emitted as a weak symbol could be linked in where the baseline's copy is called, and
# fault on a CPU without AVX2 (SphereKernelTemplates.h).
if(OMPL_REPLAN_AVX2_KERNELS AND CMAKE_NM)
    add_test(NAME SphereKernels.Avx2ObjectDefinesOnlyItsTable
             COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                     -DOBJECT=${PROJECT_BINARY_DIR}/CMakeFiles/ompl_replan.dir/src/collision/SphereKernelsAvx2.cpp.o
                     -DACCESSOR=_ZN11ompl_replan9collision6detail17avx2SphereKernelsEv
                     -P ${PROJECT_SOURCE_DIR}/tests/CheckKernelSymbols.cmake)
    set_tests_properties(SphereKernels.Avx2ObjectDefinesOnlyItsTable PROPERTIES LABELS unit)
endif()
