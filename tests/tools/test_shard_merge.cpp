// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The merge of --shard runs (tools/ShardMerge.h) and the output folders (tools/BenchmarkOutput.h): the shards of a
// sweep, merged, give the records and the very files of one run of the whole sweep; the same shard twice and
// outputs that cannot be written are refused before anything is written; scenario names become safe file names.
#include "ompl_replan/tools/BenchmarkOutput.h"
#include "ompl_replan/tools/ShardMerge.h"

#include "ompl_replan/Exception.h"

#include "TempDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace ompl_replan;
using test::TempDir;

namespace
{
/** The records of a sweep in the order one run writes them: each scenario's replanners' episodes. */
std::vector<tools::ResultRecord> sweep(const std::string &scenario)
{
    std::vector<tools::ResultRecord> records;
    for (const std::string replanner : {"DRRT", "FromScratch"})
        for (std::size_t episode = 0; episode < 11; ++episode)  // 11 > 9: episode 10 sorts after 9, as a number
        {
            tools::EpisodeMetrics m;
            m.episode = episode;
            m.seed = 1 + episode;
            m.success = episode % 3 != 0;
            m.replanCalls = episode * 7 + replanner.size();
            m.executionTime = 0.25 * static_cast<double>(episode);
            records.push_back(tools::toRecord(scenario, replanner, m, 1.5, episode == 4 ? "it, \"failed\"" : ""));
        }
    return records;
}

std::string contents(const std::string &file)
{
    std::ifstream in(file, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

/** \e file without the line of an OMPL log that holds the time it was written ("Starting at ..."). */
std::string withoutDate(const std::string &file)
{
    std::istringstream in(contents(file));
    std::string line, out;
    while (std::getline(in, line))
        if (line.rfind("Starting at ", 0) != 0)
            out += line + "\n";
    return out;
}

/** Writes the shards of \e records as --shard I/N runs would (record k in shard k % N + 1), each shard's records in
    the order of its run; the shard folders. */
std::vector<std::string> writeShards(const TempDir &dir, const std::vector<tools::ResultRecord> &records,
                                     std::size_t shards)
{
    std::vector<std::string> dirs;
    for (std::size_t i = 0; i < shards; ++i)
    {
        std::vector<tools::ResultRecord> mine;
        for (std::size_t k = i; k < records.size(); k += shards)
            mine.push_back(records[k]);
        dirs.push_back(dir.path() + "/shard" + std::to_string(i + 1));
        tools::makeDirectories(dirs.back());
        tools::writeCsv(dirs.back() + "/results.csv", mine);
    }
    return dirs;
}
}  // namespace

TEST(ShardMerge, MergedShardsWriteTheFilesOfOneRun)
{
    const TempDir dir;
    const auto records = sweep("point3d_simple");
    tools::makeDirectories(dir.path() + "/single");
    ASSERT_EQ(tools::writeResults(dir.path() + "/single", "point3d_simple", records, 0.0), "");

    // The shards end in another order than the run's (the last first): the merge sorts them back.
    auto shards = writeShards(dir, records, 3);
    std::reverse(shards.begin(), shards.end());
    std::FILE *summary = std::tmpfile();
    tools::mergeShards(shards, dir.path() + "/merged", summary);
    std::fclose(summary);

    EXPECT_EQ(tools::readCsv(dir.path() + "/merged/results.csv"), tools::readCsv(dir.path() + "/single/results.csv"));
    for (const auto &file : {"results.csv", "results.json"})
        EXPECT_EQ(contents(dir.path() + "/merged/" + file), contents(dir.path() + "/single/" + file)) << file;
    EXPECT_EQ(withoutDate(dir.path() + "/merged/point3d_simple.log"),
              withoutDate(dir.path() + "/single/point3d_simple.log"));
    EXPECT_NE(withoutDate(dir.path() + "/merged/point3d_simple.log").find("11 runs"), std::string::npos);
    EXPECT_FALSE(contents(dir.path() + "/merged/results.json").empty());
}

TEST(ShardMerge, SeveralScenariosGoToAFolderEach)
{
    const TempDir dir;
    auto records = sweep("a:b");
    const auto other = sweep("second");
    records.insert(records.end(), other.begin(), other.end());
    std::FILE *summary = std::tmpfile();
    tools::mergeShards(writeShards(dir, records, 2), dir.path() + "/merged", summary);
    std::fclose(summary);
    EXPECT_EQ(tools::readCsv(dir.path() + "/merged/a_b/results.csv"), sweep("a:b"));
    EXPECT_EQ(tools::readCsv(dir.path() + "/merged/second/results.csv"), other);
    EXPECT_FALSE(contents(dir.path() + "/merged/a_b/a_b.log").empty());
}

TEST(ShardMerge, TheSameShardTwiceIsRefusedBeforeAnythingIsWritten)
{
    const TempDir dir;
    const auto shards = writeShards(dir, sweep("s"), 2);
    try
    {
        tools::mergeShards({shards[0], shards[1], shards[0]}, dir.path() + "/merged");
        FAIL() << "the same shard twice was merged";
    }
    catch (const Exception &e)
    {
        EXPECT_EQ(std::string(e.what()), "--merge: episode 0 of s with DRRT is in " + shards[0] + " and in " +
                                             shards[0] + " (the same shard twice?)");
    }
    EXPECT_EQ(contents(dir.path() + "/merged/results.csv"), "");
}

TEST(ShardMerge, AnOutputThatCannotBeWrittenIsRefusedBeforeAnythingIsWritten)
{
    const TempDir dir;
    const auto shards = writeShards(dir, sweep("s"), 2);
    tools::makeDirectories(dir.path() + "/merged/results.json");  // a folder where a file goes
    try
    {
        tools::mergeShards(shards, dir.path() + "/merged");
        FAIL() << "a folder in the way of results.json was written over";
    }
    catch (const Exception &e)
    {
        EXPECT_EQ(std::string(e.what()),
                  "--out: cannot write " + dir.path() + "/merged/results.json: it exists and is not a regular file");
    }
    EXPECT_EQ(contents(dir.path() + "/merged/results.csv"), "");
    EXPECT_THROW(tools::mergeShards({dir.path() + "/missing"}, dir.path() + "/m2"), Exception);
}

TEST(BenchmarkOutput, ScenarioNamesBecomeFileNamesInsideTheOutputFolder)
{
    EXPECT_EQ(tools::resultFileName("point3d_simple"), "point3d_simple");
    EXPECT_EQ(tools::resultFileName("a/b c:d"), "a_b_c_d");
    EXPECT_EQ(tools::resultFileName("../../x"), "_._.._x");
    EXPECT_EQ(tools::resultFileName(".hidden"), "_hidden");
    EXPECT_EQ(tools::resultFileName(std::string(300, 'n')), std::string(tools::MAX_RESULT_FILE_NAME, 'n'));
    EXPECT_EQ(tools::resultFiles("out", "s"),
              (std::vector<std::string>{"out/results.json", "out/results.csv", "out/s.log"}));
}

TEST(BenchmarkOutput, FoldersAreMadeAndCheckedWritable)
{
    const TempDir dir;
    EXPECT_NO_THROW(tools::prepareResultFolder(dir.path() + "/a/b/c", "s"));
    std::ofstream(dir.path() + "/afile") << "x";
    try
    {
        tools::makeDirectories(dir.path() + "/afile");
        FAIL() << "a file was taken for a folder";
    }
    catch (const Exception &e)
    {
        EXPECT_EQ(std::string(e.what()),
                  "cannot create folder " + dir.path() + "/afile: a file of that name is in the way");
    }
    EXPECT_THROW(tools::makeDirectories(dir.path() + "/afile/sub"), Exception);
    EXPECT_NO_THROW(tools::checkWritable(dir.path() + "/afile"));
    EXPECT_NO_THROW(tools::checkWritable(dir.path() + "/missing"));
    EXPECT_THROW(tools::checkWritable(dir.path() + "/a"), Exception);
}
