// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_BENCHMARK_COMMAND_LINE_
#define OMPL_REPLAN_TOOLS_BENCHMARK_COMMAND_LINE_

#include "ompl_replan/Exception.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief The most episodes per replanner and scenario that ompl_replan_benchmark runs. */
constexpr std::uint64_t MAX_BENCHMARK_EPISODES = 100000;
/** \brief The most episodes ompl_replan_benchmark runs at a time (--jobs). */
constexpr std::uint64_t MAX_BENCHMARK_JOBS = 256;
/** \brief The most shards a run of ompl_replan_benchmark is split into (--shard I/N). */
constexpr std::uint64_t MAX_BENCHMARK_SHARDS = 10000;

/** \brief What a command line of ompl_replan_benchmark asks for (docs/benchmarks.md; --help lists the flags). */
struct BenchmarkOptions
{
    /** The scenario files. */
    std::vector<std::string> scenarios;
    /** --replanners: the replanner entries (NAME or NAME:param=value,param=value) run instead of the scenarios'. */
    std::vector<std::string> replanners;
    /** --plugin: the plugins whose replanners are loaded before any name is resolved. */
    std::vector<std::string> plugins;
    /** --episodes; 0: the scenario's. */
    std::size_t episodes{0};
    /** --seed; 0: the scenario's. */
    std::uint64_t seed{0};
    /** --budget: "measured", "work" or "" (the scenario's). */
    std::string budget;
    /** --jobs: episodes run at a time. */
    std::size_t jobs{1};
    /** --shard I/N: this run makes the episodes k with k % shardCount == shardIndex - 1. */
    std::size_t shardIndex{1}, shardCount{1};
    /** --out: the output folder ("": results/NAME/, NAME the scenario's resultFileName()). */
    std::string out;
    /** --record: replay files. */
    bool record{false};
    /** --quiet: no progress output. */
    bool quiet{false};
    /** --verbose: OMPL's and the manager's warnings from the episodes. */
    bool verbose{false};
    /** --merge: the shard folders whose results are joined into --out. */
    std::vector<std::string> merge;
    /** --help: print benchmarkHelp() (and the registered replanners) and run nothing. */
    bool help{false};
};

/** \brief A refused command line. Its message names the flag, the value and what is allowed ("--jobs: '0' is not a
    whole number in [1, 256]"), or the flag CLI11 does not know ("The following arguments were not expected:
    --bogus"). */
class CommandLineError : public Exception
{
public:
    explicit CommandLineError(const std::string &what) : Exception(what)
    {
    }
};

/** \brief Reads the command line of ompl_replan_benchmark: \e args are its words after the program's name. It runs
    nothing, reads no scenario and writes no file; with \e loadPlugin, it calls it on each --plugin file (before the
    --replanners names could be resolved, and before --help lists them), and refuses the command line when it
    throws. A command line that asks for help returns with BenchmarkOptions::help set and is not checked for a
    scenario or --out. Throws CommandLineError for everything it refuses, and nothing else. */
BenchmarkOptions parseBenchmarkCommandLine(const std::vector<std::string> &args,
                                           const std::function<void(const std::string &)> &loadPlugin = {});

/** \brief The text of ompl_replan_benchmark --help (without the list of replanners that the program adds). */
std::string benchmarkHelp();
}  // namespace ompl_replan::tools

#endif
