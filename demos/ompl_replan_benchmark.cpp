// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// ompl_replan_benchmark: runs replanning episodes from scenario files and writes results.json, results.csv, an OMPL
// benchmark log and a summary table. See --help and docs/benchmarks.md.
#include <ompl_replan/Exception.h>
#include <ompl_replan/planners/PlannerParameters.h>
#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/planners/ReplannerRegistry.h>
#include <ompl_replan/tools/EpisodeRecorder.h>
#include <ompl_replan/tools/EpisodeResults.h>
#include <ompl_replan/tools/Scenario.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "CommandLine.h"

#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace ompl_replan;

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

/** The most episodes per replanner and scenario, and the most episodes run at a time. */
constexpr std::uint64_t MAX_EPISODES = 100000;
constexpr std::uint64_t MAX_JOBS = 256;
/** The most shards a run is split into. */
constexpr std::uint64_t MAX_SHARDS = 10000;
/** The longest scenario name kept in file names (the rest is cut; NAME_MAX is 255). */
constexpr std::size_t MAX_FILE_NAME = 100;

struct Options
{
    std::vector<std::string> scenarios;
    std::vector<std::string> replanners;
    std::vector<std::string> plugins;
    /** 0: the scenario's. */
    std::size_t episodes{0};
    /** 0: the scenario's. */
    std::uint64_t seed{0};
    std::string budget;
    std::size_t jobs{1};
    std::size_t shardIndex{1}, shardCount{1};
    std::string out;
    bool record{false};
    bool quiet{false};
    bool verbose{false};
    std::vector<std::string> merge;
};

using tools::field;
using tools::numberField;
using Record = tools::ResultRecord;

// ---- serialisation between the episode process and the parent: one line, tab-separated key=value ----
std::string encode(const Record &r)
{
    std::string line;
    for (const auto &[k, v] : r)
    {
        std::string clean = v;
        std::replace(clean.begin(), clean.end(), '\t', ' ');
        std::replace(clean.begin(), clean.end(), '\n', ' ');
        line += k + "=" + clean + "\t";
    }
    return line + "\n";
}

Record decode(const std::string &line)
{
    Record r;
    std::stringstream in(line);
    std::string item;
    while (std::getline(in, item, '\t'))
    {
        const auto eq = item.find('=');
        if (eq != std::string::npos)
            r.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
    return r;
}

/** Creates the folder \e path and its parents, and checks that this process can create files in it. */
void makeDirectories(const std::string &path)
{
    std::string partial;
    std::stringstream in(path);
    std::string part;
    if (!path.empty() && path[0] == '/')
        partial = "/";
    while (std::getline(in, part, '/'))
    {
        if (part.empty())
            continue;
        partial += part + "/";
        if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST)
            throw Exception("cannot create folder " + partial + ": " + std::strerror(errno));
    }
    struct stat info;
    if (stat(path.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))
        throw Exception("cannot create folder " + path + ": a file of that name is in the way");
    std::string probe = path + "/.ompl_replan_benchmark_XXXXXX";
    const int fd = mkstemp(probe.data());
    if (fd < 0)
        throw Exception("cannot write in folder " + path + ": " + std::strerror(errno));
    close(fd);
    unlink(probe.c_str());
}

/** Checks that \e file can be written over: it is missing (its folder was checked) or a regular file this process
    may write. */
void checkWritable(const std::string &file)
{
    struct stat info;
    if (stat(file.c_str(), &info) != 0)
        return;
    if (!S_ISREG(info.st_mode))
        throw Exception("cannot write " + file + ": it exists and is not a regular file");
    if (access(file.c_str(), W_OK) != 0)
        throw Exception("cannot write " + file + ": " + std::strerror(errno));
}

/** The files a scenario's results are written to in its output folder (writeResults()). */
std::vector<std::string> resultFiles(const std::string &dir, const std::string &scenarioFileName)
{
    return {dir + "/results.json", dir + "/results.csv", dir + "/" + scenarioFileName + ".log"};
}

/** The scenario's name as it appears in file and folder names: letters, digits, '-', '_' and '.' kept, anything
    else (a '/', a space, a control character) and a leading '.' made '_' (no "..", no hidden file, nothing outside
    the output folder), cut to MAX_FILE_NAME characters. */
std::string fileName(const std::string &name)
{
    std::string out = name.substr(0, MAX_FILE_NAME);
    for (char &c : out)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.')
            c = '_';
    if (!out.empty() && out[0] == '.')
        out[0] = '_';
    return out;
}

/** Writes a scenario's results.json, results.csv and OMPL log; returns what could not be written ("" if all). */
std::string writeResults(const std::string &dir, const std::string &scenario, const std::vector<Record> &records,
                         double timeLimit)
{
    std::string failed;
    const auto files = resultFiles(dir, fileName(scenario));
    const std::vector<std::function<void()>> writers = {
        [&] { tools::writeJson(files[0], records); },
        [&] { tools::writeCsv(files[1], records); },
        [&] { tools::writeOmplLog(files[2], scenario, records, timeLimit); },
    };
    for (const auto &write : writers)
    {
        try
        {
            write();
        }
        catch (const std::exception &e)
        {
            failed += std::string(failed.empty() ? "" : "; ") + e.what();
        }
    }
    return failed;
}

/** A CLI11 check of --shard: I/N with 1 <= I <= N <= MAX_SHARDS. */
CLI::Validator shardFormat()
{
    return CLI::Validator(
        [](std::string &text) {
            const auto slash = text.find('/');
            std::uint64_t index = 0, count = 0;
            if (slash == std::string::npos || !demos::parseWholeNumber(text.substr(0, slash), index) ||
                !demos::parseWholeNumber(text.substr(slash + 1), count) || index < 1 || index > count ||
                count > MAX_SHARDS)
                return "'" + text + "' is not I/N with 1 <= I <= N <= " + std::to_string(MAX_SHARDS);
            text = std::to_string(index) + "/" + std::to_string(count);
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
        items.push_back(demos::replannerEntryText(item));
    if (text.empty() || text.back() == ',')
        items.emplace_back();
    for (const auto &i : items)
        if (i.empty())
            demos::refuse(PROGRAM, "--replanners: '" + text + "' has an empty replanner name (expected A,B,...)");
    return items;
}

Options parse(int argc, char **argv)
{
    Options o;
    CLI::App app(DESCRIPTION, PROGRAM);
    bool help = false;
    demos::useConventions(app, help);
    auto *scenarios = app.add_option("scenarios", o.scenarios, "scenario files (docs/scenarios.md)")
                          ->type_name("SCENARIO.yaml")
                          ->check(demos::notEmpty());
    std::vector<std::string> replannerLists;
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
                       ->check(demos::notEmpty());
    auto *episodes = app.add_option("--episodes", o.episodes,
                                    "episodes per replanner, " + demos::rangeText(1, MAX_EPISODES) +
                                        " (overrides the scenario)")
                         ->type_name("N")
                         ->check(demos::wholeNumberIn(1, MAX_EPISODES));
    auto *seed = app.add_option("--seed", o.seed,
                                "first seed, " + demos::rangeText(1, demos::MAX_SEED) +
                                    " (overrides the scenario); episode i uses S + i")
                     ->type_name("S")
                     ->check(demos::wholeNumberIn(1, demos::MAX_SEED));
    auto *budget = demos::addBudgetOption(app, o.budget, "overrides the scenario's manager.budget");
    auto *jobs = app.add_option("--jobs", o.jobs, "episodes run in parallel, " + demos::rangeText(1, MAX_JOBS) +
                                                      " (default 1)")
                     ->type_name("J")
                     ->check(demos::wholeNumberIn(1, MAX_JOBS));
    std::string shard;
    auto *shardOption = app.add_option("--shard", shard,
                                       "run only the episodes k (counted over all scenarios, replanners and\n"
                                       "episodes) with k % N == I - 1, 1 <= I <= N <= " +
                                           std::to_string(MAX_SHARDS) + ";\njoin the shards' folders with --merge")
                            ->type_name("I/N")
                            ->check(shardFormat());
    app.add_option("--out", o.out, "output folder")->type_name("DIR")->check(demos::notEmpty());
    auto *record = app.add_flag("--record", o.record, "write replay files");
    app.add_option("--merge", o.merge, "join the results.csv files of shard folders into --out")
                      ->type_name("DIR")
                      ->check(demos::notEmpty());
    app.add_flag("--quiet", o.quiet, "no progress output");
    auto *verbose = app.add_flag("--verbose", o.verbose, "OMPL's and the manager's warnings from the episodes");
    demos::parseOrRefuse(app, argc, argv);
    if (!o.merge.empty())
        for (const CLI::Option *option : {scenarios, replanners, plugin, episodes, seed, budget, jobs, shardOption,
                                          record, verbose})
            if (option->count() > 0)
                demos::refuse(PROGRAM, "--merge joins the results of shard folders: " +
                                           (option == scenarios ? "a scenario file (" + o.scenarios.front() + ")"
                                                                : option->get_name()) +
                                           " has no effect on it");

    for (const auto &list : replannerLists)
        for (const auto &item : splitReplanners(list))
            o.replanners.push_back(item);
    if (!shard.empty())
    {
        const auto slash = shard.find('/');
        o.shardIndex = std::stoul(shard.substr(0, slash));  // checked by shardFormat()
        o.shardCount = std::stoul(shard.substr(slash + 1));
    }
    // Before any replanner name is resolved (and before --help lists them).
    demos::loadPluginsOrRefuse(PROGRAM, o.plugins);
    if (help)
        demos::printHelpWithReplanners(app);
    if (o.scenarios.empty() && o.merge.empty())
        demos::refuse(PROGRAM, "no scenario file given");
    if (!o.merge.empty() && o.out.empty())
        demos::refuse(PROGRAM, "--merge needs --out DIR");
    return o;
}

struct Job
{
    std::size_t scenario;
    /** Its index in the scenario's list of replanner entries. */
    std::size_t entry;
    std::size_t episode;
};

/** Runs one episode in this (child) process, writes its record to \e fd and exits: never returns to the parent's
    code, whatever happens. */
[[noreturn]] void runChild(const tools::Scenario &scenario, const tools::ReplannerEntry &entry, const Job &job,
                           const Options &options, const std::string &outDir, int fd)
{
    std::string line;
    const auto start = std::chrono::steady_clock::now();
    try
    {
        const tools::EpisodeConfig config = scenario.episodeConfig(job.episode, entry);
        ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(config.seed));  // before any OMPL RNG exists here
        ompl::msg::setLogLevel(options.verbose ? ompl::msg::LOG_WARN : ompl::msg::LOG_ERROR);
        tools::EpisodeRecorder recorder;
        std::vector<tools::EpisodeObserver *> observers;
        if (options.record)
            observers.push_back(&recorder);
        const tools::EpisodeMetrics metrics = tools::runEpisode(config, observers);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (options.record)
        {
            std::string label = entry.label;
            std::replace_if(
                label.begin(), label.end(),
                [](char c) { return !std::isalnum(static_cast<unsigned char>(c)) && c != '_'; }, '_');
            recorder.write(outDir + "/replays/" + label + "_" + std::to_string(job.episode) + ".csv");
        }
        line = encode(tools::toRecord(scenario.name, entry.label, metrics, wall, ""));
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
        tools::EpisodeMetrics failed;
        failed.replanner = entry.label;
        failed.seed = scenario.seed + job.episode;
        failed.episode = job.episode;
        failed.finalState = "error";
        line = encode(tools::toRecord(scenario.name, entry.label, failed, 0.0, what));
    }
    std::size_t written = 0;
    while (written < line.size())
    {
        const ssize_t n = write(fd, line.data() + written, line.size() - written);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            _exit(1);
        written += static_cast<std::size_t>(n);
    }
    close(fd);
    _exit(0);
}

/** Forks a child with a pipe to the parent: the child writes to fds[1], the parent reads fds[0] (each end is closed
    on the side that does not use it in the child). stdout and stderr are flushed first, or the child would print the
    parent's buffered lines again. Returns the child's pid, 0 in the child. */
pid_t forkWithPipe(int fds[2])
{
    if (pipe(fds) != 0)
        throw Exception("pipe failed");
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid < 0)
        throw Exception("fork failed");
    if (pid == 0)
        close(fds[0]);
    return pid;
}

/** Waits for the child \e pid; its status as waitpid() gives it (-1 if it could not be waited for). */
int waitFor(pid_t pid)
{
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    return status;
}

/** What went wrong with a child process that ended with \e status: "" when it exited with 0. */
std::string processFailure(const std::string &what, int status)
{
    if (status == -1)
        return what + " could not be waited for";
    if (WIFSIGNALED(status))
        return what + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
               strsignal(WTERMSIG(status)) + ")";
    if (!WIFEXITED(status))
        return what + " ended with status " + std::to_string(status);
    if (WEXITSTATUS(status) != 0)
        return what + " exited with status " + std::to_string(WEXITSTATUS(status));
    return "";
}

/** Checks in a child process that every replanner of the scenario can be made and takes its parameters (done in
    a child so that the parent never creates an OMPL random generator, which would stop children from seeding). */
void validateReplanners(const tools::Scenario &scenario, const std::vector<tools::ReplannerEntry> &entries)
{
    int fds[2];
    const pid_t pid = forkWithPipe(fds);
    if (pid == 0)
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
        if (!message.empty() && write(fds[1], message.data(), message.size()) < 0)
            _exit(1);
        close(fds[1]);
        _exit(0);
    }
    close(fds[1]);
    std::string message;
    char buffer[4096];
    ssize_t n;
    while ((n = read(fds[0], buffer, sizeof(buffer))) != 0)
        if (n > 0)
            message.append(buffer, static_cast<std::size_t>(n));
        else if (errno != EINTR)
            break;
    close(fds[0]);
    const std::string failure = processFailure("the process checking its replanners", waitFor(pid));
    if (!message.empty() || !failure.empty())
        throw Exception(scenario.file + ": " + (message.empty() ? failure : message));
}

std::string defaultRobotsDir()
{
    const char *dir = std::getenv("OMPL_REPLAN_ROBOTS_DIR");
    return dir ? dir : OMPL_REPLAN_DEFAULT_ROBOTS_DIR;
}

/** The replanner entries of a scenario, each label once. */
std::vector<tools::ReplannerEntry> replannerEntries(const tools::Scenario &scenario, const Options &options)
{
    std::vector<tools::ReplannerEntry> list = scenario.replanners;
    const std::string from = options.replanners.empty() ? scenario.file + ": 'replanners'" : "--replanners";
    if (!options.replanners.empty())
    {
        list.clear();
        for (const auto &text : options.replanners)
        {
            try
            {
                list.push_back(tools::parseReplannerEntry(text));
            }
            catch (const std::exception &e)
            {
                throw Exception("--replanners: " + std::string(e.what()));
            }
        }
    }
    if (list.empty())
        throw Exception(from + ": no replanner to run");
    std::set<std::string> labels;
    for (const auto &entry : list)
        if (!labels.insert(entry.label).second)
            throw Exception(from + ": '" + entry.label + "' is given twice (its results would mix)");
    return list;
}

/** Applies the command line's overrides to a loaded scenario and checks its episodes and seeds. */
void applyOverrides(tools::Scenario &s, const Options &options)
{
    if (options.episodes > 0)
        s.episodes = options.episodes;
    if (options.seed > 0)
        s.seed = options.seed;
    if (!options.budget.empty())
        s.settings.budget = demos::budgetMode(options.budget);
    if (s.episodes < 1 || s.episodes > MAX_EPISODES)
        throw Exception(s.file + ": 'episodes' " + std::to_string(s.episodes) + " is outside " +
                        demos::rangeText(1, MAX_EPISODES) + " (--episodes overrides it)");
    // Episode i is seeded with seed + i: every one must be an OMPL seed.
    const std::string from = options.seed > 0 ? "--seed" : s.file + ": 'seed'";
    if (s.seed < 1 || s.seed > demos::MAX_SEED)
        throw Exception(from + " " + std::to_string(s.seed) + " is outside " + demos::rangeText(1, demos::MAX_SEED) +
                        " (OMPL's seeds are 32-bit, and OMPL replaces 0 by 1)");
    if (s.episodes - 1 > demos::MAX_SEED - s.seed)
        throw Exception(from + " " + std::to_string(s.seed) + " with " + std::to_string(s.episodes) +
                        " episodes: the last episode's seed (seed + episode) " +
                        std::to_string(s.seed + s.episodes - 1) + " is outside " +
                        demos::rangeText(1, demos::MAX_SEED) + " (OMPL's seeds are 32-bit)");
}

/** The rows of one scenario and one replanner, by episode. */
using RunKey = std::tuple<std::string, std::string, std::string>;

int runMerge(const Options &options)
{
    std::vector<Record> all;
    std::map<RunKey, std::string> seen;  // each episode's folder
    for (const auto &dir : options.merge)
    {
        auto records = tools::readCsv(dir + "/results.csv");
        for (const auto &r : records)
        {
            const RunKey key{field(r, "scenario"), field(r, "replanner"), field(r, "episode")};
            const auto [it, added] = seen.emplace(key, dir);
            if (!added)
                throw Exception("--merge: episode " + field(r, "episode") + " of " + field(r, "scenario") + " with " +
                                field(r, "replanner") + " is in " + it->second + " and in " + dir +
                                " (the same shard twice?)");
        }
        all.insert(all.end(), records.begin(), records.end());
    }
    std::stable_sort(all.begin(), all.end(), [](const Record &a, const Record &b) {
        return std::make_tuple(field(a, "scenario"), field(a, "replanner"), numberField(a, "episode")) <
               std::make_tuple(field(b, "scenario"), field(b, "replanner"), numberField(b, "episode"));
    });
    std::map<std::string, std::vector<Record>> byScenario;
    for (auto &r : all)
        byScenario[field(r, "scenario")].push_back(r);
    // Check every output before writing any.
    std::map<std::string, std::string> dirs, byFileName;
    try
    {
        makeDirectories(options.out);
        for (const auto &[scenario, records] : byScenario)
        {
            const std::string name = fileName(scenario);
            if (name.empty())
                throw Exception("a scenario without a name in the results");
            if (!byFileName.emplace(name, scenario).second)
                throw Exception("the scenarios '" + byFileName[name] + "' and '" + scenario +
                                "' would write the same files (" + name + ")");
            const std::string dir = byScenario.size() == 1 ? options.out : options.out + "/" + name;
            makeDirectories(dir);
            for (const auto &file : resultFiles(dir, name))
                checkWritable(file);
            dirs[scenario] = dir;
        }
    }
    catch (const std::exception &e)
    {
        throw Exception("--out: " + std::string(e.what()));
    }
    std::string failed;
    for (const auto &[scenario, records] : byScenario)
    {
        const std::string error = writeResults(dirs[scenario], scenario, records, 0.0);
        failed += error.empty() ? "" : (failed.empty() ? "" : "; ") + error;
        tools::printSummary(scenario, records);
    }
    if (!failed.empty())
        throw Exception(failed);
    return 0;
}

/** Loads every scenario file, applies the overrides and checks the replanners, before any episode runs. */
void loadScenarios(const Options &options, std::vector<tools::Scenario> &scenarios,
                   std::vector<std::vector<tools::ReplannerEntry>> &entries)
{
    std::map<std::string, std::size_t> byFileName;  // the scenarios' file names, to find two that clash
    for (const auto &file : options.scenarios)
    {
        tools::Scenario s = tools::loadScenario(file, defaultRobotsDir());
        if (s.name.empty())
            throw Exception(file + ": 'name' is empty");
        const std::string name = fileName(s.name);
        const auto [it, added] = byFileName.emplace(name, scenarios.size());
        if (!added)
        {
            const tools::Scenario &other = scenarios[it->second];
            throw Exception(file + ": the scenario name '" + s.name + "' is " +
                            (other.name == s.name ? "that of " : "written " + name + " in file names, as '" +
                                                                     other.name + "' of ") +
                            other.file + " (their results would overwrite each other)");
        }
        applyOverrides(s, options);
        std::vector<tools::ReplannerEntry> list = replannerEntries(s, options);
        validateReplanners(s, list);
        scenarios.push_back(std::move(s));
        entries.push_back(std::move(list));
    }
}

/** The output folder of each scenario, created and checked (with the files written at the end) before any
    episode runs. */
std::vector<std::string> prepareOutput(const Options &options, const std::vector<tools::Scenario> &scenarios)
{
    std::vector<std::string> outDirs;
    for (const auto &s : scenarios)
    {
        const std::string name = fileName(s.name);
        const std::string dir = options.out.empty()      ? "results/" + name
                                : scenarios.size() == 1 ? options.out
                                                        : options.out + "/" + name;
        const std::string flag = options.out.empty() ? "the output folder (--out)" : "--out";
        try
        {
            makeDirectories(dir);
            for (const auto &file : resultFiles(dir, name))
                checkWritable(file);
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
    return outDirs;
}
}  // namespace

int main(int argc, char **argv)
{
    try
    {
        const Options options = parse(argc, argv);
        if (!options.merge.empty())
            return runMerge(options);

        // Read and check everything before any episode runs.
        std::vector<tools::Scenario> scenarios;
        std::vector<std::vector<tools::ReplannerEntry>> entries;
        loadScenarios(options, scenarios, entries);

        std::vector<Job> jobs;
        std::size_t k = 0;
        for (std::size_t s = 0; s < scenarios.size(); ++s)
            for (std::size_t r = 0; r < entries[s].size(); ++r)
                for (std::size_t e = 0; e < scenarios[s].episodes; ++e, ++k)
                    if (k % options.shardCount == options.shardIndex - 1)
                        jobs.push_back({s, r, e});

        const std::vector<std::string> outDirs = prepareOutput(options, scenarios);

        // Episodes run in child processes, at most --jobs at a time; each sends one line back.
        struct Running
        {
            pid_t pid;
            int fd;
            std::size_t job;
            std::string buffer;
        };
        std::vector<Running> running;
        std::vector<Record> results(jobs.size());
        std::size_t next = 0, done = 0, succeeded = 0;
        const bool tty = isatty(STDOUT_FILENO) && !options.quiet;
        const auto started = std::chrono::steady_clock::now();
        std::fflush(stdout);
        while (done < jobs.size())
        {
            while (running.size() < options.jobs && next < jobs.size())
            {
                int fds[2];
                const pid_t pid = forkWithPipe(fds);
                if (pid == 0)
                {
                    const Job &job = jobs[next];
                    runChild(scenarios[job.scenario], entries[job.scenario][job.entry], job, options,
                             outDirs[job.scenario], fds[1]);
                }
                close(fds[1]);
                running.push_back({pid, fds[0], next, ""});
                ++next;
            }
            std::vector<pollfd> polls;
            for (const auto &r : running)
                polls.push_back({r.fd, POLLIN, 0});
            if (poll(polls.data(), polls.size(), -1) < 0)
            {
                if (errno != EINTR)
                    throw Exception("poll failed");
                continue;
            }
            for (std::size_t i = 0; i < running.size();)
            {
                if (!(polls[i].revents & (POLLIN | POLLHUP | POLLERR)))
                {
                    ++i;
                    continue;
                }
                char buffer[8192];
                const ssize_t n = read(running[i].fd, buffer, sizeof(buffer));
                if (n > 0 || (n < 0 && errno == EINTR))
                {
                    running[i].buffer.append(buffer, static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
                    ++i;
                    continue;
                }
                close(running[i].fd);
                const Job job = jobs[running[i].job];
                const tools::Scenario &scenario = scenarios[job.scenario];
                const std::string &label = entries[job.scenario][job.entry].label;
                Record record = decode(running[i].buffer);
                std::string failure = processFailure("the episode process", waitFor(running[i].pid));
                if (failure.empty() &&
                    (running[i].buffer.empty() || running[i].buffer.back() != '\n' || record.size() != tools::resultColumns().size()))
                    failure = "the episode process sent no complete result";
                if (!failure.empty())
                {
                    tools::EpisodeMetrics crashed;
                    crashed.episode = job.episode;
                    crashed.seed = scenario.seed + job.episode;
                    crashed.finalState = "crashed";
                    record = tools::toRecord(scenario.name, label, crashed, 0.0, failure);
                }
                const bool success = field(record, "success") == "1";
                succeeded += success ? 1 : 0;
                results[running[i].job] = std::move(record);
                ++done;
                polls.erase(polls.begin() + static_cast<std::ptrdiff_t>(i));
                running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
                const double elapsed =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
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
                                scenario.name.c_str(), label.c_str(), job.episode, success ? "success" : "failure",
                                left);
            }
        }
        if (tty)
            std::printf("\n");
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

        // The episodes that did not run to their end, and the files that could not be written: exit status 1.
        std::vector<std::string> failures, unwrittenFiles;
        for (std::size_t s = 0; s < scenarios.size(); ++s)
        {
            std::vector<Record> records;
            for (std::size_t j = 0; j < jobs.size(); ++j)
                if (jobs[j].scenario == s)
                    records.push_back(results[j]);
            const std::string unwritten =
                writeResults(outDirs[s], scenarios[s].name, records, scenarios[s].settings.timeLimit);
            if (!unwritten.empty())
                unwrittenFiles.push_back(unwritten);
            tools::printSummary(scenarios[s].name, records);
            for (const auto &r : records)
                if (!field(r, "error").empty())
                {
                    std::printf("  %s #%s: %s\n", field(r, "replanner").c_str(), field(r, "episode").c_str(),
                                field(r, "error").c_str());
                    failures.push_back(scenarios[s].name + " " + field(r, "replanner") + " episode " +
                                       field(r, "episode") + " (seed " + field(r, "seed") + "): " + field(r, "error"));
                }
            std::printf("results in %s (%.1f s wall)\n", outDirs[s].c_str(), total);
        }
        std::fflush(stdout);
        if (!failures.empty())
        {
            std::fprintf(stderr, "%s: %zu of %zu episodes did not run to their end:\n", PROGRAM, failures.size(),
                         jobs.size());
            for (const auto &f : failures)
                std::fprintf(stderr, "  %s\n", f.c_str());
        }
        for (const auto &f : unwrittenFiles)
            std::fprintf(stderr, "%s: %s\n", PROGRAM, f.c_str());
        return failures.empty() && unwrittenFiles.empty() ? 0 : 1;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "%s: %s\n", PROGRAM, e.what());
        return 1;
    }
}
