list(APPEND OMPL_REPLAN_SOURCES
    src/robot/Geometry.cpp
    src/robot/RobotModel.cpp
    src/robot/SphereCover.cpp
    src/robot/UrdfLoader.cpp
    src/robot/StateSpace.cpp)
