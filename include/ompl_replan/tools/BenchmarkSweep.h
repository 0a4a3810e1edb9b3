// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_BENCHMARK_SWEEP_
#define OMPL_REPLAN_TOOLS_BENCHMARK_SWEEP_

#include "ompl_replan/tools/BenchmarkCommandLine.h"

#include <cstddef>
#include <memory>
#include <string>

namespace ompl_replan::tools
{
/** \brief The episodes of a run of ompl_replan_benchmark: every episode of every scenario file with every replanner
    (the scenario's, or --replanners), the share of them that --shard picks, run in an EpisodePool and written where
    the options say (BenchmarkOutput.h).

    Everything that can be checked is checked when it is made, before any episode runs: each scenario loads, its
    name gives file names no other scenario's gives, the command line's overrides keep its episodes and seeds in
    range, every replanner can be made on it and takes its parameters (in a child process, so that this process
    makes no OMPL random generator), and the output folders and files can be written. */
class BenchmarkSweep
{
public:
    /** Loads and checks the scenarios of \e options (robots found in \e robotsDir) and prepares the output folders.
        Throws ompl_replan::Exception naming the file, the flag or the folder. */
    BenchmarkSweep(const BenchmarkOptions &options, const std::string &robotsDir);
    ~BenchmarkSweep();
    BenchmarkSweep(const BenchmarkSweep &) = delete;
    BenchmarkSweep &operator=(const BenchmarkSweep &) = delete;

    /** The episodes this run makes (those of its shard). */
    std::size_t episodes() const;

    /** Runs the episodes, --jobs at a time, each in a process of its own, with progress on stdout (unless --quiet);
        then writes each scenario's results and prints its summary. Returns the program's exit status: 0 when every
        episode ran to its end and every file was written, 1 otherwise (the episodes and files are listed on
        stderr). */
    int run();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};
}  // namespace ompl_replan::tools

#endif
