// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/BenchmarkCommandLine.h"

#include "CommandLineChecks.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <sstream>

namespace ompl_replan::tools
{
namespace
{
const char *PROGRAM = "ompl_replan_benchmark";

const char *DESCRIPTION = R"(ompl_replan_benchmark SCENARIO.yaml... [options]
ompl_replan_benchmark --merge DIR... --out DIR     (joins the results of --shard runs)

Runs every episode of every scenario with every replanner of the scenario (or of --replanners) and writes, in
the output folder (default results/<scenario>/, or DIR/<scenario>/ with --out DIR when several scenarios run;
<scenario> is the scenario's name with every character but letters, digits, '-', '_' and '.' replaced by '_'):
  results.json     one record per episode
  results.csv      the same columns
  <scenario>.log   an OMPL benchmark log (ompl_benchmark_statistics <scenario>.log -d db.sqlite builds the database
                   that Planner Arena reads: one experiment per scenario, one planner per replanner)
  replays/         with --record: one replay file per episode (robot, obstacles, paths, events and
                   collision onsets over time)
and prints a summary table. Each episode runs in its own process, seeded with the scenario's seed + episode, so a
simulated-clock episode with a work-based budget gives the same result whatever --jobs and --shard are.
Exit status: 0 when every episode ran to its end (whether it reached its goal or not), 1 when an episode
failed to run or its process crashed (they are listed) or the results could not be written, 2 for a refused
command line.
)";

/** A CLI11 check of --shard: I/N with 1 <= I <= N <= MAX_BENCHMARK_SHARDS, both whole decimal numbers. */
CLI::Validator shardFormat()
{
    return CLI::Validator(
        [](const std::string &text)
        {
            const auto slash = text.find('/');
            std::uint64_t index = 0, count = 0;
            if (slash == std::string::npos || !detail::parseWholeNumber(text.substr(0, slash), index) ||
                !detail::parseWholeNumber(text.substr(slash + 1), count) || index < 1 || index > count ||
                count > MAX_BENCHMARK_SHARDS)
                return "'" + text + "' is not I/N with 1 <= I <= N <= " + std::to_string(MAX_BENCHMARK_SHARDS);
            return std::string();
        },
        "", "shardFormat");
}

/** The replanner entries of --replanners A,B (NAME:param=value;param=value inside the comma list). */
std::vector<std::string> splitReplanners(const std::string &text)
{
    std::vector<std::string> items;
    std::string item;
    std::stringstream list(text);
    while (std::getline(list, item, ','))
        items.push_back(detail::replannerEntryText(item));
    if (text.empty() || text.back() == ',')
        items.emplace_back();
    for (const auto &i : items)
        if (i.empty())
            throw CommandLineError("--replanners: '" + text + "' has an empty replanner name (expected A,B,...)");
    return items;
}

/** The command line's options on \e app, read into \e o (the --replanners lists into \e replannerLists and --shard
    into \e shard, which parseBenchmarkCommandLine() splits). Returns the options that --merge refuses. */
std::vector<const CLI::Option *> addOptions(CLI::App &app, BenchmarkOptions &o,
                                            std::vector<std::string> &replannerLists, std::string &shard)
{
    detail::useConventions(app, o.help);
    auto *scenarios = app.add_option("scenarios", o.scenarios, "scenario files (docs/scenarios.md)")
                          ->type_name("SCENARIO.yaml")
                          ->check(detail::notEmpty());
    auto *replanners =
        app.add_option("--replanners", replannerLists,
                       "replanners to run instead of the scenario's\n(NAME or NAME:param=value;param=value)")
            ->type_name("A,B")
            ->allow_extra_args(false);
    auto *plugin = app.add_option("--plugin", o.plugins,
                                  "load the replanners of a plugin (docs/newReplanner.md) before any name is\n"
                                  "resolved; repeatable (a scenario's plugins: key loads more)")
                       ->type_name("FILE.so")
                       ->allow_extra_args(false)
                       ->check(detail::notEmpty());
    auto *episodes = app.add_option("--episodes", o.episodes,
                                    "episodes per replanner, " + detail::rangeText(1, MAX_BENCHMARK_EPISODES) +
                                        " (overrides the scenario)")
                         ->type_name("N")
                         ->transform(detail::wholeNumberIn(1, MAX_BENCHMARK_EPISODES));
    auto *seed = app.add_option("--seed", o.seed,
                                "first seed, " + detail::rangeText(1, detail::MAX_SEED) +
                                    " (overrides the scenario); episode i uses S + i")
                     ->type_name("S")
                     ->transform(detail::wholeNumberIn(1, detail::MAX_SEED));
    auto *budget = detail::addBudgetOption(app, o.budget, "overrides the scenario's manager.budget");
    auto *jobs =
        app.add_option("--jobs", o.jobs,
                       "episodes run in parallel, " + detail::rangeText(1, MAX_BENCHMARK_JOBS) + " (default 1)")
            ->type_name("J")
            ->transform(detail::wholeNumberIn(1, MAX_BENCHMARK_JOBS));
    auto *shardOption =
        app.add_option("--shard", shard,
                       "run only the episodes k (counted over all scenarios, replanners and\n"
                       "episodes) with k % N == I - 1, 1 <= I <= N <= " +
                           std::to_string(MAX_BENCHMARK_SHARDS) + ";\njoin the shards' folders with --merge")
            ->type_name("I/N")
            ->check(shardFormat());
    app.add_option("--out", o.out, "output folder")->type_name("DIR")->check(detail::notEmpty());
    auto *record = app.add_flag("--record", o.record, "write replay files");
    app.add_option("--merge", o.merge, "join the results.csv files of shard folders into --out")
        ->type_name("DIR")
        ->check(detail::notEmpty());
    app.add_flag("--quiet", o.quiet, "no progress output");
    auto *verbose = app.add_flag("--verbose", o.verbose, "OMPL's and the manager's warnings from the episodes");
    return {scenarios, replanners, plugin, episodes, seed, budget, jobs, shardOption, record, verbose};
}
}  // namespace

BenchmarkOptions parseBenchmarkCommandLine(const std::vector<std::string> &args,
                                           const std::function<void(const std::string &)> &loadPlugin)
{
    BenchmarkOptions o;
    CLI::App app(DESCRIPTION, PROGRAM);
    std::vector<std::string> replannerLists;
    std::string shard;
    const auto notWithMerge = addOptions(app, o, replannerLists, shard);
    try
    {
        app.parse(std::vector<std::string>(args.rbegin(), args.rend()));  // CLI11 takes them last first
    }
    catch (const CLI::Success &)
    {
        o.help = true;  // CLI11's own help flags (the conventions replace them with ours)
        return o;
    }
    catch (const CLI::ParseError &e)
    {
        throw CommandLineError(e.what());
    }
    if (!o.merge.empty())
        for (const CLI::Option *option : notWithMerge)
            if (option->count() > 0)
                throw CommandLineError("--merge joins the results of shard folders: " +
                                       (option == notWithMerge.front() ? "a scenario file (" + o.scenarios.front() + ")"
                                                                       : option->get_name()) +
                                       " has no effect on it");
    for (const auto &list : replannerLists)
        for (const auto &item : splitReplanners(list))
            o.replanners.push_back(item);
    if (!shard.empty())
    {
        // shardFormat() checked it (a check() cannot change the text: it is read here, in decimal).
        const auto slash = shard.find('/');
        std::uint64_t index = 0, count = 0;
        detail::parseWholeNumber(shard.substr(0, slash), index);
        detail::parseWholeNumber(shard.substr(slash + 1), count);
        o.shardIndex = static_cast<std::size_t>(index);
        o.shardCount = static_cast<std::size_t>(count);
    }
    // Before any replanner name is resolved (and before --help lists them).
    if (loadPlugin)
        for (const auto &file : o.plugins)
        {
            try
            {
                loadPlugin(file);
            }
            catch (const std::exception &e)
            {
                throw CommandLineError(std::string("--plugin: ") + e.what());
            }
        }
    if (o.help)
        return o;
    if (o.scenarios.empty() && o.merge.empty())
        throw CommandLineError("no scenario file given");
    if (!o.merge.empty() && o.out.empty())
        throw CommandLineError("--merge needs --out DIR");
    return o;
}

std::string benchmarkHelp()
{
    BenchmarkOptions o;
    CLI::App app(DESCRIPTION, PROGRAM);
    std::vector<std::string> replannerLists;
    std::string shard;
    addOptions(app, o, replannerLists, shard);
    return app.help();
}
}  // namespace ompl_replan::tools
