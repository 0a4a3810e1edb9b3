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

# The sphere filter's AVX2 kernels, in a file of their own compiled for AVX2 and FMA and chosen at run time when the
# CPU has them (SphereKernels.cpp); the rest of the library keeps the baseline instruction set. Only on x86-64, with
# xsimd, and with a compiler that takes the flags. (AVX-512 kernels were measured slower than AVX2 on the project's
# Xeon: docs/benchmarks.md.)
include(CheckCXXCompilerFlag)
include(CheckIncludeFileCXX)
check_include_file_cxx(xsimd/xsimd.hpp OMPL_REPLAN_HAVE_XSIMD_HEADER)
if(OMPL_REPLAN_HAVE_XSIMD_HEADER AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    check_cxx_compiler_flag("-mavx2 -mfma" OMPL_REPLAN_COMPILER_TAKES_AVX2)
    if(OMPL_REPLAN_COMPILER_TAKES_AVX2)
        list(APPEND OMPL_REPLAN_SOURCES src/collision/SphereKernelsAvx2.cpp)
        set_source_files_properties(src/collision/SphereKernelsAvx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
        set_property(SOURCE src/collision/SphereKernels.cpp APPEND PROPERTY COMPILE_DEFINITIONS OMPL_REPLAN_KERNELS_AVX2)
    endif()
endif()
