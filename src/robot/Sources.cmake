list(APPEND OMPL_REPLAN_SOURCES
    src/robot/Geometry.cpp
    src/robot/RobotModel.cpp
    src/robot/ChainKernels.cpp
    src/robot/SphereCover.cpp
    src/robot/UrdfLoader.cpp
    src/robot/StateSpace.cpp)

# The forward kinematics' AVX2 kernel (OMPL_REPLAN_AVX2_KERNELS in CMakeLists.txt).
if(OMPL_REPLAN_AVX2_KERNELS)
    list(APPEND OMPL_REPLAN_SOURCES src/robot/ChainKernelsAvx2.cpp)
    set_source_files_properties(src/robot/ChainKernelsAvx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
    set_property(SOURCE src/robot/ChainKernels.cpp APPEND PROPERTY COMPILE_DEFINITIONS OMPL_REPLAN_FK_AVX2)
endif()
