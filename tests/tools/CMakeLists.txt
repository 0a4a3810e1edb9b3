# SPDX-License-Identifier: BSD-3-Clause
# The tools layer: obstacle motion laws and their validation, the true and perceived scenes (perception delay,
# velocities given, estimated or none, people, spawns on the robot's path), scenario files, collision accounting
# with every link and the separation from people, percentiles, the names of the public enums, the results files (CSV, JSON, OMPL log), the benchmark tool's command line, process pool, output folders and
# merge of shards, and whole episodes on the simulated clock (runner, metrics, recorder). test_tools_threads runs an episode on the wall clock (label
# "threads": CI also runs it under ThreadSanitizer).
add_ompl_replan_test(test_tools LABEL unit
    SOURCES test_obstacles.cpp test_world.cpp test_monitor.cpp test_episode.cpp test_perception.cpp
            test_scenario.cpp test_names.cpp test_results.cpp test_episode_pool.cpp test_shard_merge.cpp
            test_benchmark_command_line.cpp
    LIBRARIES nlohmann_json::nlohmann_json)
add_ompl_replan_test(test_tools_threads LABEL threads SOURCES test_realtime.cpp)
