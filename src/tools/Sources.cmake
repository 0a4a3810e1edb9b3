# SPDX-License-Identifier: BSD-3-Clause
# The tools layer (simulated obstacles, episode monitor, runner, recorder, result files), relative to the project root.
list(APPEND OMPL_REPLAN_SOURCES
    src/tools/ObstacleMotion.cpp
    src/tools/DynamicObstacle.cpp
    src/tools/SimulatedWorld.cpp
    src/tools/EpisodeMonitor.cpp
    src/tools/EpisodeMetrics.cpp
    src/tools/EpisodeRunner.cpp
    src/tools/EpisodeRecorder.cpp
    src/tools/EpisodeResults.cpp
    src/tools/Scenario.cpp)
