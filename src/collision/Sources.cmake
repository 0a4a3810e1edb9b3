list(APPEND OMPL_REPLAN_SOURCES
    src/collision/SceneSnapshot.cpp
    src/collision/Scene.cpp
    src/collision/CheckerCore.cpp
    src/collision/SphereFilter.cpp
    src/collision/ObstacleTables.cpp
    src/collision/SphereKernels.cpp
    src/collision/FCLStateValidityChecker.cpp
    src/collision/SnapshotMotionValidator.cpp
    src/collision/DiscreteMotionValidator.cpp
    src/collision/ContinuousMotionValidator.cpp
    src/collision/SpaceInformation.cpp
    src/collision/Inflation.cpp
    src/collision/Prediction.cpp)

# The sphere filter's AVX2 kernels (OMPL_REPLAN_AVX2_KERNELS in CMakeLists.txt; SphereKernels.cpp chooses them at
# run time). AVX-512 kernels were measured slower than AVX2 on the project's Xeon: docs/benchmarks.md.
if(OMPL_REPLAN_AVX2_KERNELS)
    list(APPEND OMPL_REPLAN_SOURCES src/collision/SphereKernelsAvx2.cpp)
    set_source_files_properties(src/collision/SphereKernelsAvx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
    set_property(SOURCE src/collision/SphereKernels.cpp APPEND PROPERTY COMPILE_DEFINITIONS OMPL_REPLAN_KERNELS_AVX2)
endif()
