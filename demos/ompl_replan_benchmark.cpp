// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// ompl_replan_benchmark: runs replanning episodes from scenario files and writes results.json, results.csv, an OMPL
// benchmark log and a summary table. See --help and docs/benchmarks.md. The tool's parts are in the library's tools/:
// the command line (BenchmarkCommandLine.h), the sweep of episodes (BenchmarkSweep.h) in its process pool
// (EpisodePool.h), the output folders (BenchmarkOutput.h) and the merge of --shard runs (ShardMerge.h).
#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/tools/BenchmarkCommandLine.h>
#include <ompl_replan/tools/BenchmarkSweep.h>
#include <ompl_replan/tools/ShardMerge.h>

#include "CommandLine.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace ompl_replan;

int main(int argc, char **argv)
{
    const char *program = "ompl_replan_benchmark";
    try
    {
        const tools::BenchmarkOptions options =
            tools::parseBenchmarkCommandLine(std::vector<std::string>(argv + 1, argv + argc),
                                             [](const std::string &file) { planners::loadReplannerPlugin(file); });
        if (options.help)
            demos::printHelpWithReplanners(tools::benchmarkHelp());
        if (!options.merge.empty())
        {
            tools::mergeShards(options.merge, options.out);
            return 0;
        }
        // Reads and checks everything before any episode runs.
        const char *robots = std::getenv("OMPL_REPLAN_ROBOTS_DIR");
        tools::BenchmarkSweep sweep(options, robots ? robots : OMPL_REPLAN_DEFAULT_ROBOTS_DIR);
        return sweep.run();
    }
    catch (const tools::CommandLineError &e)  // only the parser throws it
    {
        demos::refuse(program, e.what());  // exits with demos::EXIT_USAGE
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return 1;
    }
}
