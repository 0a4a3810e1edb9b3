# SPDX-License-Identifier: BSD-3-Clause
# The replanners, relative to the project root; add one line per new source file.
list(APPEND OMPL_REPLAN_SOURCES
    planners/Replanner.cpp
    planners/IntermediatePaths.cpp
    planners/ReplannerRegistry.cpp
    planners/PlannerParameters.cpp
    planners/GeometricPlanners.cpp
    planners/ReplannerPlugin.cpp
    planners/FromScratch.cpp
    planners/drrt/GoalRootedTree.cpp
    planners/DRRT.cpp
    planners/AnytimeDRRT.cpp
    planners/MARS.cpp
    planners/mars/Graph.cpp
    planners/mars/ConnectionSearch.cpp
    planners/mars/Paths.cpp
    planners/DRRTstar.cpp
    planners/drrt/DRRTstarRewiring.cpp
    planners/MPRRT.cpp)
