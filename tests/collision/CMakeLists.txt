# SPDX-License-Identifier: BSD-3-Clause
# The collision layer: scene and snapshots, the FCL state validity checker (known answers, self-collision,
# clearance, its own narrowphase against FCL's, threads, no allocation when warm), the motion validators, a Panda
# plan re-checked state by state and edge by edge. FCL is linked for the reference computations.
add_ompl_replan_test(test_collision LABEL unit
    SOURCES test_scene.cpp test_checker.cpp test_fastpaths.cpp test_threads.cpp test_motion.cpp test_planning.cpp
            test_allocation.cpp test_inflation.cpp test_spheres.cpp
    LIBRARIES fcl)
