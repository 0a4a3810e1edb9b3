// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The command line of ompl_replan_benchmark (tools/BenchmarkCommandLine.h): good command lines read into the options
// (plain decimals, the last of a repeated flag, NAME:param=value;param=value lists), bad ones refused with a
// CommandLineError that names the flag, the value and what is allowed, and --plugin files handed to the loader in
// order and only to it.
#include "ompl_replan/tools/BenchmarkCommandLine.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

using namespace ompl_replan;
using Args = std::vector<std::string>;

namespace
{
/** The message of the CommandLineError that \e args is refused with ("" when it is accepted, and a test failure). */
std::string refusal(const Args &args)
{
    try
    {
        tools::parseBenchmarkCommandLine(args);
    }
    catch (const tools::CommandLineError &e)
    {
        return e.what();
    }
    ADD_FAILURE() << "accepted: " << ::testing::PrintToString(args);
    return "";
}
}  // namespace

TEST(BenchmarkCommandLine, AGoodCommandLineIsReadIntoTheOptions)
{
    const tools::BenchmarkOptions o = tools::parseBenchmarkCommandLine(
        {"a.yaml", "b.yaml", "--replanners", "FromScratch,DRRT:goal_bias=0.2;range=0.5", "--episodes", "010", "--seed",
         "7", "--budget", "work", "--jobs", "4", "--shard", "02/3", "--out", "dir", "--record", "--quiet"});
    EXPECT_EQ(o.scenarios, (Args{"a.yaml", "b.yaml"}));
    EXPECT_EQ(o.replanners, (Args{"FromScratch", "DRRT:goal_bias=0.2,range=0.5"}));
    EXPECT_EQ(o.episodes, 10u) << "a leading zero is no octal";
    EXPECT_EQ(o.seed, 7u);
    EXPECT_EQ(o.budget, "work");
    EXPECT_EQ(o.jobs, 4u);
    EXPECT_EQ(o.shardIndex, 2u);
    EXPECT_EQ(o.shardCount, 3u);
    EXPECT_EQ(o.out, "dir");
    EXPECT_TRUE(o.record);
    EXPECT_TRUE(o.quiet);
    EXPECT_FALSE(o.verbose);
    EXPECT_FALSE(o.help);
    EXPECT_TRUE(o.merge.empty());
}

// CLI11 reads "010" as octal 8 and refuses "08": the checks hand it plain decimals (they once ran as CLI11 check()s,
// on a copy of the text, and --episodes 010 ran 8 episodes).
TEST(BenchmarkCommandLine, NumbersWithLeadingZerosAreDecimal)
{
    const tools::BenchmarkOptions o =
        tools::parseBenchmarkCommandLine({"a.yaml", "--episodes", "010", "--seed", "0100", "--jobs", "08"});
    EXPECT_EQ(o.episodes, 10u);
    EXPECT_EQ(o.seed, 100u);
    EXPECT_EQ(o.jobs, 8u);
}

TEST(BenchmarkCommandLine, DefaultsLeaveTheScenarioItsOwnValues)
{
    const tools::BenchmarkOptions o = tools::parseBenchmarkCommandLine({"a.yaml"});
    EXPECT_EQ(o.episodes, 0u);
    EXPECT_EQ(o.seed, 0u);
    EXPECT_EQ(o.budget, "");
    EXPECT_EQ(o.jobs, 1u);
    EXPECT_EQ(o.shardIndex, 1u);
    EXPECT_EQ(o.shardCount, 1u);
    EXPECT_TRUE(o.replanners.empty());
    EXPECT_EQ(o.out, "");
}

TEST(BenchmarkCommandLine, TheLastOfARepeatedFlagCountsAndReplannerListsAdd)
{
    const tools::BenchmarkOptions o = tools::parseBenchmarkCommandLine(
        {"a.yaml", "--jobs", "2", "--jobs", "3", "--replanners", "A", "--replanners", "B,C"});
    EXPECT_EQ(o.jobs, 3u);
    EXPECT_EQ(o.replanners, (Args{"A", "B", "C"}));
}

TEST(BenchmarkCommandLine, NumbersOutsideTheirRangeAreRefusedWithTheFlagTheValueAndTheRange)
{
    EXPECT_EQ(refusal({"a.yaml", "--jobs", "0"}), "--jobs: '0' is not a whole number in [1, 256]");
    EXPECT_EQ(refusal({"a.yaml", "--jobs", "abc"}), "--jobs: 'abc' is not a whole number in [1, 256]");
    EXPECT_EQ(refusal({"a.yaml", "--jobs", "4294967296"}), "--jobs: '4294967296' is not a whole number in [1, 256]");
    EXPECT_EQ(refusal({"a.yaml", "--jobs", "2.5"}), "--jobs: '2.5' is not a whole number in [1, 256]");
    EXPECT_EQ(refusal({"a.yaml", "--episodes", "-5"}), "--episodes: '-5' is not a whole number in [1, 100000]");
    EXPECT_EQ(refusal({"a.yaml", "--episodes", "1000000000000"}),
              "--episodes: '1000000000000' is not a whole number in [1, 100000]");
    EXPECT_EQ(refusal({"a.yaml", "--seed", "-7"}), "--seed: '-7' is not a whole number in [1, 4294967295]");
    EXPECT_EQ(refusal({"a.yaml", "--seed", "99999999999999999999"}),
              "--seed: '99999999999999999999' is not a whole number in [1, 4294967295]");
    EXPECT_EQ(refusal({"a.yaml", "--seed", " 7"}), "--seed: ' 7' is not a whole number in [1, 4294967295]");
}

TEST(BenchmarkCommandLine, ABadShardIsRefusedWithTheFormat)
{
    for (const std::string shard : {"1/2x", "0/2", "3/2", "1/0", "1/10001", "a/b", "1", "/", "1/-2", ""})
        EXPECT_EQ(refusal({"a.yaml", "--shard", shard}),
                  "--shard: '" + shard + "' is not I/N with 1 <= I <= N <= 10000");
}

TEST(BenchmarkCommandLine, OtherBadValuesAreRefusedWithTheFlag)
{
    EXPECT_EQ(refusal({"a.yaml", "--budget", "sometimes"}),
              "--budget: 'sometimes' is not allowed (expected measured or work)");
    EXPECT_EQ(refusal({"a.yaml", "--out", ""}), "--out: the value is empty");
    EXPECT_EQ(refusal({""}), "scenarios: the value is empty");
    EXPECT_EQ(refusal({"a.yaml", "--replanners", ""}),
              "--replanners: '' has an empty replanner name (expected A,B,...)");
    EXPECT_EQ(refusal({"a.yaml", "--replanners", "A,,B"}),
              "--replanners: 'A,,B' has an empty replanner name (expected A,B,...)");
    EXPECT_EQ(refusal({"a.yaml", "--replanners", "A,"}),
              "--replanners: 'A,' has an empty replanner name (expected A,B,...)");
}

TEST(BenchmarkCommandLine, UnknownFlagsAndMissingValuesAreNamed)
{
    EXPECT_NE(refusal({"a.yaml", "--bogus"}).find("--bogus"), std::string::npos);
    EXPECT_NE(refusal({"a.yaml", "--jobs=3", "--frobnicate=1"}).find("--frobnicate"), std::string::npos);
    EXPECT_NE(refusal({"a.yaml", "--jobs"}).find("--jobs"), std::string::npos);
    EXPECT_NE(refusal({"a.yaml", "--record=maybe"}).find("maybe"), std::string::npos);
}

TEST(BenchmarkCommandLine, WhatIsMissingOrHasNoEffectIsRefused)
{
    EXPECT_EQ(refusal({}), "no scenario file given");
    EXPECT_EQ(refusal({"--jobs", "2"}), "no scenario file given");
    EXPECT_EQ(refusal({"--merge", "s1", "s2"}), "--merge needs --out DIR");
    EXPECT_EQ(refusal({"--merge", "s1", "--episodes", "3", "--out", "m"}),
              "--merge joins the results of shard folders: --episodes has no effect on it");
    EXPECT_EQ(refusal({"a.yaml", "--merge", "s1", "--out", "m"}),
              "--merge joins the results of shard folders: a scenario file (a.yaml) has no effect on it");
    const tools::BenchmarkOptions merge = tools::parseBenchmarkCommandLine({"--merge", "s1", "s2", "--out", "m"});
    EXPECT_EQ(merge.merge, (Args{"s1", "s2"}));
    EXPECT_EQ(merge.out, "m");
    EXPECT_TRUE(merge.scenarios.empty());
}

TEST(BenchmarkCommandLine, HelpNeedsNoScenarioButBadValuesAreStillRefused)
{
    EXPECT_TRUE(tools::parseBenchmarkCommandLine({"--help"}).help);
    EXPECT_TRUE(tools::parseBenchmarkCommandLine({"-h", "--merge", "s1"}).help);
    EXPECT_EQ(refusal({"--help", "--jobs", "0"}), "--jobs: '0' is not a whole number in [1, 256]");
    const std::string help = tools::benchmarkHelp();
    for (const std::string text : {"ompl_replan_benchmark SCENARIO.yaml...", "--jobs", "[1, 256]", "--shard", "--merge",
                                   "Exit status: 0 when every episode ran to its end"})
        EXPECT_NE(help.find(text), std::string::npos) << text;
}

TEST(BenchmarkCommandLine, PluginsGoToTheLoaderInOrderAndItsErrorsNameTheFlag)
{
    std::vector<std::string> loaded;
    const auto record = [&](const std::string &file) { loaded.push_back(file); };
    const tools::BenchmarkOptions o =
        tools::parseBenchmarkCommandLine({"a.yaml", "--plugin", "one.so", "--plugin", "two.so"}, record);
    EXPECT_EQ(o.plugins, (Args{"one.so", "two.so"}));
    EXPECT_EQ(loaded, (Args{"one.so", "two.so"}));

    // Without a loader nothing is loaded (what the fuzz target relies on).
    EXPECT_EQ(tools::parseBenchmarkCommandLine({"a.yaml", "--plugin", "/no/such.so"}).plugins, (Args{"/no/such.so"}));

    const auto refuse = [](const std::string &file) { throw std::runtime_error("cannot open " + file); };
    try
    {
        tools::parseBenchmarkCommandLine({"--help", "--plugin", "bad.so"}, refuse);
        FAIL() << "a plugin that cannot be loaded was accepted";
    }
    catch (const tools::CommandLineError &e)
    {
        EXPECT_EQ(std::string(e.what()), "--plugin: cannot open bad.so");
    }
}

TEST(BenchmarkCommandLine, ARefusalIsAnOmplReplanException)
{
    EXPECT_THROW(tools::parseBenchmarkCommandLine({"a.yaml", "--jobs", "0"}), Exception);
}
