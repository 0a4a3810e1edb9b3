# SPDX-License-Identifier: BSD-3-Clause
# The tools layer (simulated obstacles, episode monitor, runner, recorder, result files, and the benchmark tool's
# command line, episode pool, output folders, sweep and shard merge), relative to the project root.
list(APPEND OMPL_REPLAN_SOURCES
    src/tools/ObstacleMotion.cpp
    src/tools/DynamicObstacle.cpp
    src/tools/SimulatedWorld.cpp
    src/tools/EpisodeMonitor.cpp
    src/tools/EpisodeMetrics.cpp
    src/tools/EpisodeRunner.cpp
    src/tools/EpisodeRecorder.cpp
    src/tools/EpisodeResults.cpp
    src/tools/Scenario.cpp
    src/tools/BenchmarkCommandLine.cpp
    src/tools/BenchmarkOutput.cpp
    src/tools/EpisodePool.cpp
    src/tools/ShardMerge.cpp
    src/tools/BenchmarkSweep.cpp)
