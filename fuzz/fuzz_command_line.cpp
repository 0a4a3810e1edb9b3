// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// libFuzzer target: the command line of ompl_replan_benchmark through tools::parseBenchmarkCommandLine(). The input
// is the command line's words, one a line (so that a word may be empty or hold spaces). A command line must either
// be refused with tools::CommandLineError or give options within their documented ranges; any other exception, a
// crash, a hang, runaway memory or options out of range is a finding (docs/fuzzing.md). The parser is given no
// plugin loader: it loads nothing, runs no episode and writes no file.
#include <ompl_replan/tools/BenchmarkCommandLine.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace
{
/** The words of \e text, one a line (a last line without its newline counts). */
std::vector<std::string> words(const std::string &text)
{
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size())
    {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        out.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return out;
}

/** Options that parseBenchmarkCommandLine() documents it never returns: a finding. */
bool outOfRange(const ompl_replan::tools::BenchmarkOptions &o)
{
    using namespace ompl_replan::tools;
    if (o.help)
        return false;  // a command line that asks for help is not checked for a scenario or --out
    bool emptyName = false;
    for (const auto &entry : o.replanners)
        emptyName = emptyName || entry.empty();
    return o.jobs < 1 || o.jobs > MAX_BENCHMARK_JOBS || o.episodes > MAX_BENCHMARK_EPISODES || o.seed > 4294967295ULL ||
           o.shardIndex < 1 || o.shardIndex > o.shardCount || o.shardCount > MAX_BENCHMARK_SHARDS || emptyName ||
           (o.scenarios.empty() && o.merge.empty()) || (!o.merge.empty() && (o.out.empty() || !o.scenarios.empty())) ||
           (!o.budget.empty() && o.budget != "measured" && o.budget != "work");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::vector<std::string> args = words(std::string(reinterpret_cast<const char *>(data), size));
    try
    {
        if (outOfRange(ompl_replan::tools::parseBenchmarkCommandLine(args)))
            __builtin_trap();
    }
    catch (const ompl_replan::tools::CommandLineError &)
    {
    }
    return 0;
}
