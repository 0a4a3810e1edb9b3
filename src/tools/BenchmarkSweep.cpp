// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/BenchmarkSweep.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/PlannerParameters.h"
#include "ompl_replan/planners/ReplannerRegistry.h"
#include "ompl_replan/tools/BenchmarkOutput.h"
#include "ompl_replan/tools/EpisodePool.h"
#include "ompl_replan/tools/EpisodeRecorder.h"
#include "ompl_replan/tools/EpisodeResults.h"
#include "ompl_replan/tools/Scenario.h"

#include "CommandLineChecks.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>

namespace ompl_replan::tools
{
namespace
{
const char *PROGRAM = "ompl_replan_benchmark";

/** One episode of the sweep. */
struct Job
{
    std::size_t scenario;
    /** Its index in the scenario's list of replanner entries. */
    std::size_t entry;
    std::size_t episode;
};

/** Checks in a child process that every replanner of the scenario can be made and takes its parameters (done in
    a child so that the parent never creates an OMPL random generator, which would stop children from seeding). */
void validateReplanners(const Scenario &scenario, const std::vector<ReplannerEntry> &entries)
{
    const ChildProcessResult child = runInChildProcess(
        [&]
        {
            std::string message;
            try
            {
                ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
                auto snapshot = collision::SceneSnapshot::create(scenario.staticObstacles);
                auto space = collision::makeSpaceInformation(scenario.robot, snapshot, scenario.spaceOptions);
                for (const auto &entry : entries)
                {
                    auto replanner = planners::allocateReplanner(entry.name, space.si);
                    planners::applyPlannerParameters(*replanner, entry.parameters);
                }
            }
            catch (const std::exception &e)
            {
                message = e.what();
            }
            catch (...)
            {
                message = "unknown exception";
            }
            return message;
        });
    const std::string failure = processFailure("the process checking its replanners", child.status);
    if (!child.output.empty() || !failure.empty())
        throw Exception(scenario.file + ": " + (child.output.empty() ? failure : child.output));
}

/** The replanner entries of a scenario, each label once. */
std::vector<ReplannerEntry> replannerEntries(const Scenario &scenario, const BenchmarkOptions &options)
{
    std::vector<ReplannerEntry> list = scenario.replanners;
    const std::string from = options.replanners.empty() ? scenario.file + ": 'replanners'" : "--replanners";
    if (!options.replanners.empty())
    {
        list.clear();
        for (const auto &text : options.replanners)
        {
            try
            {
                list.push_back(parseReplannerEntry(text));
            }
            catch (const std::exception &e)
            {
                throw Exception("--replanners: " + std::string(e.what()));
            }
        }
    }
    if (list.empty())
        throw Exception(scenario.file + ": the scenario lists no 'replanners' and no --replanners was given");
    std::set<std::string> labels;
    for (const auto &entry : list)
        if (!labels.insert(entry.label).second)
            throw Exception(from + ": '" + entry.label + "' is given twice (its results would mix)");
    return list;
}

/** Applies the command line's overrides to a loaded scenario and checks its episodes and seeds. */
void applyOverrides(Scenario &s, const BenchmarkOptions &options)
{
    using detail::MAX_SEED;
    using detail::rangeText;
    if (options.episodes > 0)
        s.episodes = options.episodes;
    if (options.seed > 0)
        s.seed = options.seed;
    if (!options.budget.empty())
        s.settings.budget = detail::budgetMode(options.budget);
    if (s.episodes < 1 || s.episodes > MAX_BENCHMARK_EPISODES)
        throw Exception(s.file + ": 'episodes' " + std::to_string(s.episodes) + " is outside " +
                        rangeText(1, MAX_BENCHMARK_EPISODES) + " (--episodes overrides it)");
    // Episode i is seeded with seed + i: every one must be an OMPL seed.
    const std::string from = options.seed > 0 ? "--seed" : s.file + ": 'seed'";
    if (s.seed < 1 || s.seed > MAX_SEED)
        throw Exception(from + " " + std::to_string(s.seed) + " is outside " + rangeText(1, MAX_SEED) +
                        " (OMPL's seeds are 32-bit, and OMPL replaces 0 by 1)");
    if (s.episodes - 1 > MAX_SEED - s.seed)
        throw Exception(from + " " + std::to_string(s.seed) + " with " + std::to_string(s.episodes) +
                        " episodes: the last episode's seed (seed + episode) " +
                        std::to_string(s.seed + s.episodes - 1) + " is outside " + rangeText(1, MAX_SEED) +
                        " (OMPL's seeds are 32-bit)");
}
}  // namespace

struct BenchmarkSweep::Impl
{
    BenchmarkOptions options;
    std::vector<Scenario> scenarios;
    /** Each scenario's replanner entries. */
    std::vector<std::vector<ReplannerEntry>> entries;
    /** Each scenario's output folder. */
    std::vector<std::string> outDirs;
    /** The episodes of this shard. */
    std::vector<Job> jobs;

    /** Loads every scenario file, applies the overrides and checks the replanners, before any episode runs. */
    void loadScenarios(const std::string &robotsDir);
    /** The output folder of each scenario, created and checked (with the files written at the end) before any
        episode runs. */
    void prepareOutput();
    /** Runs job \e job in this (child) process: its record, with the error that ended it if it did not run to its
        end. */
    ResultRecord runJob(const Job &job) const;
    /** Prints the progress after an episode: a bar on a terminal, a line otherwise. */
    void printProgress(const Job &job, bool success, std::size_t done, std::size_t succeeded, double elapsed,
                       bool tty) const;
};

void BenchmarkSweep::Impl::loadScenarios(const std::string &robotsDir)
{
    std::map<std::string, std::size_t> byFileName;  // the scenarios' file names, to find two that clash
    for (const auto &file : options.scenarios)
    {
        Scenario s = loadScenario(file, robotsDir);
        if (s.name.empty())
            throw Exception(file + ": 'name' is empty");
        const std::string name = resultFileName(s.name);
        const auto [it, added] = byFileName.emplace(name, scenarios.size());
        if (!added)
        {
            const Scenario &other = scenarios[it->second];
            throw Exception(file + ": the scenario name '" + s.name + "' is " +
                            (other.name == s.name ? "that of "
                                                  : "written " + name + " in file names, as '" + other.name + "' of ") +
                            other.file + " (their results would overwrite each other)");
        }
        applyOverrides(s, options);
        std::vector<ReplannerEntry> list = replannerEntries(s, options);
        validateReplanners(s, list);
        scenarios.push_back(std::move(s));
        entries.push_back(std::move(list));
    }
}

void BenchmarkSweep::Impl::prepareOutput()
{
    for (const auto &s : scenarios)
    {
        const std::string name = resultFileName(s.name);
        const std::string dir = options.out.empty()     ? "results/" + name
                                : scenarios.size() == 1 ? options.out
                                                        : options.out + "/" + name;
        const std::string flag = options.out.empty() ? "the output folder (--out)" : "--out";
        try
        {
            prepareResultFolder(dir, name);
        }
        catch (const std::exception &e)
        {
            throw Exception(flag + ": " + e.what());
        }
        if (options.record)
        {
            try
            {
                makeDirectories(dir + "/replays");
            }
            catch (const std::exception &e)
            {
                throw Exception("--record: " + std::string(e.what()));
            }
        }
        outDirs.push_back(dir);
    }
}

ResultRecord BenchmarkSweep::Impl::runJob(const Job &job) const
{
    const Scenario &scenario = scenarios[job.scenario];
    const ReplannerEntry &entry = entries[job.scenario][job.entry];
    const auto start = std::chrono::steady_clock::now();
    try
    {
        const EpisodeConfig config = scenario.episodeConfig(job.episode, entry);
        ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(config.seed));  // before any OMPL RNG exists here
        ompl::msg::setLogLevel(options.verbose ? ompl::msg::LOG_WARN : ompl::msg::LOG_ERROR);
        EpisodeRecorder recorder;
        std::vector<EpisodeObserver *> observers;
        if (options.record)
            observers.push_back(&recorder);
        const EpisodeMetrics metrics = runEpisode(config, observers);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (options.record)
        {
            std::string label = entry.label;
            std::replace_if(
                label.begin(), label.end(),
                [](char c) { return !std::isalnum(static_cast<unsigned char>(c)) && c != '_'; }, '_');
            recorder.write(outDirs[job.scenario] + "/replays/" + label + "_" + std::to_string(job.episode) + ".csv");
        }
        return toRecord(scenario.name, entry.label, metrics, wall, "");
    }
    catch (...)
    {
        std::string what = "unknown exception";
        try
        {
            throw;
        }
        catch (const std::exception &e)
        {
            what = e.what();
        }
        catch (...)
        {
        }
        EpisodeMetrics failed;
        failed.replanner = entry.label;
        failed.seed = scenario.seed + job.episode;
        failed.episode = job.episode;
        failed.finalState = "error";
        return toRecord(scenario.name, entry.label, failed, 0.0, what);
    }
}

void BenchmarkSweep::Impl::printProgress(const Job &job, bool success, std::size_t done, std::size_t succeeded,
                                         double elapsed, bool tty) const
{
    const double left = elapsed / static_cast<double>(done) * static_cast<double>(jobs.size() - done);
    if (tty)
    {
        const int width = 30;
        const int filled = static_cast<int>(width * done / jobs.size());
        std::printf("\r[%s%s] %zu/%zu episodes, %.0f%% success, %.0f s left   ",
                    std::string(static_cast<std::size_t>(filled), '#').c_str(),
                    std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, jobs.size(),
                    100.0 * static_cast<double>(succeeded) / static_cast<double>(done), left);
        std::fflush(stdout);
    }
    else if (!options.quiet)
        std::printf("episode %zu/%zu: %s %s #%zu %s (%.0f s left)\n", done, jobs.size(),
                    scenarios[job.scenario].name.c_str(), entries[job.scenario][job.entry].label.c_str(), job.episode,
                    success ? "success" : "failure", left);
}

BenchmarkSweep::BenchmarkSweep(const BenchmarkOptions &options, const std::string &robotsDir)
  : impl_(std::make_unique<Impl>())
{
    impl_->options = options;
    impl_->loadScenarios(robotsDir);
    std::size_t k = 0;
    for (std::size_t s = 0; s < impl_->scenarios.size(); ++s)
        for (std::size_t r = 0; r < impl_->entries[s].size(); ++r)
            for (std::size_t e = 0; e < impl_->scenarios[s].episodes; ++e, ++k)
                if (k % options.shardCount == options.shardIndex - 1)
                    impl_->jobs.push_back({s, r, e});
    impl_->prepareOutput();
}

BenchmarkSweep::~BenchmarkSweep() = default;

std::size_t BenchmarkSweep::episodes() const
{
    return impl_->jobs.size();
}

int BenchmarkSweep::run()
{
    const Impl &d = *impl_;
    std::vector<ResultRecord> results(d.jobs.size());
    std::size_t done = 0, succeeded = 0;
    const bool tty = isatty(STDOUT_FILENO) && !d.options.quiet;
    const auto started = std::chrono::steady_clock::now();
    std::fflush(stdout);
    EpisodePool(d.options.jobs)
        .run(
            d.jobs.size(), [&](std::size_t j) { return d.runJob(d.jobs[j]); },
            [&](std::size_t j, ResultRecord record, const std::string &failure)
            {
                const Job &job = d.jobs[j];
                const Scenario &scenario = d.scenarios[job.scenario];
                if (!failure.empty())
                {
                    EpisodeMetrics crashed;
                    crashed.episode = job.episode;
                    crashed.seed = scenario.seed + job.episode;
                    crashed.finalState = "crashed";
                    record = toRecord(scenario.name, d.entries[job.scenario][job.entry].label, crashed, 0.0, failure);
                }
                const bool success = field(record, "success") == "1";
                succeeded += success ? 1 : 0;
                results[j] = std::move(record);
                ++done;
                d.printProgress(job, success, done, succeeded,
                                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), tty);
            });
    if (tty)
        std::printf("\n");
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    // The episodes that did not run to their end, and the files that could not be written: exit status 1.
    std::vector<std::string> failures, unwrittenFiles;
    for (std::size_t s = 0; s < d.scenarios.size(); ++s)
    {
        std::vector<ResultRecord> records;
        for (std::size_t j = 0; j < d.jobs.size(); ++j)
            if (d.jobs[j].scenario == s)
                records.push_back(results[j]);
        const std::string unwritten =
            writeResults(d.outDirs[s], d.scenarios[s].name, records, d.scenarios[s].settings.timeLimit);
        if (!unwritten.empty())
            unwrittenFiles.push_back(unwritten);
        printSummary(d.scenarios[s].name, records);
        for (const auto &r : records)
            if (!field(r, "error").empty())
            {
                std::printf("  %s #%s: %s\n", field(r, "replanner").c_str(), field(r, "episode").c_str(),
                            field(r, "error").c_str());
                failures.push_back(d.scenarios[s].name + " " + field(r, "replanner") + " episode " +
                                   field(r, "episode") + " (seed " + field(r, "seed") + "): " + field(r, "error"));
            }
        std::printf("results in %s (%.1f s wall)\n", d.outDirs[s].c_str(), total);
    }
    std::fflush(stdout);
    if (!failures.empty())
    {
        std::fprintf(stderr, "%s: %zu of %zu episodes did not run to their end:\n", PROGRAM, failures.size(),
                     d.jobs.size());
        for (const auto &f : failures)
            std::fprintf(stderr, "  %s\n", f.c_str());
    }
    for (const auto &f : unwrittenFiles)
        std::fprintf(stderr, "%s: %s\n", PROGRAM, f.c_str());
    return failures.empty() && unwrittenFiles.empty() ? 0 : 1;
}
}  // namespace ompl_replan::tools
