list(APPEND OMPL_REPLAN_SOURCES
    src/collision/SceneSnapshot.cpp
    src/collision/Scene.cpp
    src/collision/CheckerCore.cpp
    src/collision/SphereFilter.cpp
    src/collision/FCLStateValidityChecker.cpp
    src/collision/SnapshotMotionValidator.cpp
    src/collision/DiscreteMotionValidator.cpp
    src/collision/ContinuousMotionValidator.cpp
    src/collision/SpaceInformation.cpp
    src/collision/Inflation.cpp
    src/collision/Prediction.cpp)
