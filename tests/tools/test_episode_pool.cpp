// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The benchmark's process pool (tools/EpisodePool.h): each job in a child process of its own, its record back in
// the parent over the pipe (encodeRecord()/decodeRecord()), and a child that is killed, exits with a status, throws
// or sends half a record reported by what happened to it while the other jobs' records arrive whole.
#include "ompl_replan/tools/EpisodePool.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

using namespace ompl_replan;

namespace
{
/** A complete record of episode \e episode whose error column holds \e text. */
tools::ResultRecord recordOf(std::size_t episode, const std::string &text)
{
    tools::EpisodeMetrics m;
    m.episode = episode;
    m.seed = 100 + episode;
    m.success = true;
    return tools::toRecord("scenario", "FromScratch", m, 0.5, text);
}

struct Finished
{
    tools::ResultRecord record;
    std::string failure;
};

/** Runs \e jobs jobs of \e work in a pool of \e maxRunning; each job's record and failure, by job. */
std::map<std::size_t, Finished> runPool(std::size_t maxRunning, std::size_t jobs, const tools::EpisodePool::Work &work)
{
    std::map<std::size_t, Finished> finished;
    tools::EpisodePool(maxRunning)
        .run(jobs, work,
             [&](std::size_t job, tools::ResultRecord record, const std::string &failure)
             {
                 EXPECT_EQ(finished.count(job), 0u) << "job " << job << " finished twice";
                 finished[job] = {std::move(record), failure};
             });
    return finished;
}
}  // namespace

TEST(EpisodePool, EncodedRecordsDecodeToThemselves)
{
    const tools::ResultRecord record = recordOf(3, "a message = with an equals sign, and a comma");
    const std::string line = tools::encodeRecord(record);
    EXPECT_EQ(line.back(), '\n');
    EXPECT_EQ(line.find('\n'), line.size() - 1) << "one line per record";
    EXPECT_EQ(tools::decodeRecord(line), record);
    EXPECT_EQ(tools::decodeRecord(line).size(), tools::resultColumns().size());
}

TEST(EpisodePool, TabsAndNewlinesInATextBecomeSpaces)
{
    const tools::ResultRecord decoded = tools::decodeRecord(tools::encodeRecord(recordOf(0, "two\tcells\nand lines")));
    EXPECT_EQ(tools::field(decoded, "error"), "two cells and lines");
    EXPECT_EQ(decoded.size(), tools::resultColumns().size());
}

TEST(EpisodePool, EachJobRunsInAChildProcessAndItsRecordComesBack)
{
    const std::string parent = std::to_string(getpid());
    const auto finished = runPool(3, 7, [](std::size_t job) { return recordOf(job, std::to_string(getpid())); });
    ASSERT_EQ(finished.size(), 7u);
    std::set<std::string> pids;
    for (const auto &[job, f] : finished)
    {
        EXPECT_EQ(f.failure, "") << "job " << job;
        EXPECT_EQ(tools::field(f.record, "episode"), std::to_string(job));
        EXPECT_EQ(tools::field(f.record, "seed"), std::to_string(100 + job));
        const std::string pid = tools::field(f.record, "error");
        EXPECT_NE(pid, parent) << "job " << job << " ran in the parent";
        pids.insert(pid);
    }
    EXPECT_EQ(pids.size(), 7u) << "each job has a process of its own";
}

TEST(EpisodePool, AChildThatIsKilledOrFailsIsReportedAndTheOthersFinish)
{
    const auto finished =
        runPool(2, 6,
                [](std::size_t job) -> tools::ResultRecord
                {
                    switch (job)
                    {
                        case 1:
                            raise(SIGKILL);  // as the OOM killer does (a SIGSEGV would be caught by AddressSanitizer)
                            break;
                        case 2:
                            _exit(3);
                        case 3:
                            throw std::runtime_error("the episode threw");
                        case 4:
                        {
                            tools::ResultRecord half = recordOf(job, "");
                            half.resize(half.size() / 2);
                            return half;
                        }
                        default:
                            break;
                    }
                    return recordOf(job, "");
                });
    ASSERT_EQ(finished.size(), 6u);
    EXPECT_EQ(finished.at(1).failure,
              "the episode process was killed by signal 9 (" + std::string(strsignal(SIGKILL)) + ")");
    EXPECT_EQ(finished.at(2).failure, "the episode process exited with status 3");
    EXPECT_EQ(finished.at(3).failure, "the episode process exited with status 1");
    EXPECT_EQ(finished.at(4).failure, "the episode process sent no complete result");
    for (const std::size_t failed : {1, 2, 3, 4})
        EXPECT_TRUE(finished.at(failed).record.empty()) << "job " << failed;
    for (const std::size_t good : {0, 5})
    {
        EXPECT_EQ(finished.at(good).failure, "") << "job " << good;
        EXPECT_EQ(tools::field(finished.at(good).record, "episode"), std::to_string(good));
    }
}

TEST(EpisodePool, ZeroJobsReturnAtOnceAndAZeroSizedPoolRunsOneAtATime)
{
    EXPECT_TRUE(runPool(4, 0, [](std::size_t job) { return recordOf(job, ""); }).empty());
    EXPECT_EQ(tools::EpisodePool(0).maxRunning(), 1u);
    EXPECT_EQ(runPool(0, 2, [](std::size_t job) { return recordOf(job, ""); }).size(), 2u);
}

TEST(EpisodePool, RunInChildProcessBringsBackTheTextAndTheStatus)
{
    const tools::ChildProcessResult ok = tools::runInChildProcess([] { return std::string("hello from the child"); });
    EXPECT_EQ(ok.output, "hello from the child");
    EXPECT_EQ(tools::processFailure("the child", ok.status), "");

    const tools::ChildProcessResult killed = tools::runInChildProcess(
        []() -> std::string
        {
            raise(SIGKILL);
            return "never";
        });
    EXPECT_EQ(killed.output, "");
    EXPECT_EQ(tools::processFailure("the child", killed.status),
              "the child was killed by signal 9 (" + std::string(strsignal(SIGKILL)) + ")");

    const tools::ChildProcessResult threw =
        tools::runInChildProcess([]() -> std::string { throw std::runtime_error("no"); });
    EXPECT_EQ(tools::processFailure("the child", threw.status), "the child exited with status 1");
    EXPECT_EQ(tools::processFailure("the child", -1), "the child could not be waited for");
}
