// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The benchmark's results files (tools/EpisodeResults.h): results.csv read back as written (cells with commas,
// quotes and newlines included), results.json parsed back by nlohmann-json with the records' values (null for the
// non-finite numbers), and the OMPL log loaded by OMPL's ompl_benchmark_statistics with one run per record.
#include "ompl_replan/tools/EpisodeResults.h"

#include "TempDir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

using namespace ompl_replan;

namespace
{
using test::TempDir;

/** Three episodes of two replanners: finite, infinite and NaN numbers, and text that CSV must quote. */
std::vector<tools::ResultRecord> sampleRecords()
{
    std::vector<tools::ResultRecord> records;
    for (std::size_t i = 0; i < 3; ++i)
    {
        tools::EpisodeMetrics m;
        m.episode = i;
        m.seed = 41 + i;
        m.success = i != 1;
        m.goalReached = m.success;
        m.finalState = i == 1 ? "failed, \"stuck\"" : "goal reached";
        m.executionTime = 6.39 + static_cast<double>(i);
        m.jointLength = 3.28891429;
        m.initialPathLength = 3.11769145;
        m.replanCalls = 6;
        m.replanTimeMean = 0.000382027333;
        m.replanTimeP95 = 1.5e-05;
        m.minimumClearance = i == 0 ? std::numeric_limits<double>::infinity() : 0.25;
        m.minSeparation = i == 2 ? -std::numeric_limits<double>::infinity() : std::nan("");
        records.push_back(tools::toRecord("point3d, \"quoted\"", i == 0 ? "FromScratch" : "DRRT", m, 0.05 * i,
                                          i == 1 ? "line one\nline two, with \"quotes\"" : ""));
    }
    return records;
}

std::string readFile(const std::string &file)
{
    std::ifstream in(file);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string run(const std::string &command)
{
    std::string out;
    if (FILE *pipe = popen(command.c_str(), "r"))
    {
        char buffer[256];
        while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr)
            out += buffer;
        pclose(pipe);
    }
    return out;
}
}  // namespace

TEST(EpisodeResults, RecordHasEveryColumnInOrder)
{
    const auto records = sampleRecords();
    const auto &columns = tools::resultColumns();
    ASSERT_EQ(records[0].size(), columns.size());
    for (std::size_t i = 0; i < columns.size(); ++i)
        EXPECT_EQ(records[0][i].first, columns[i].name);
    EXPECT_EQ(tools::field(records[0], "seed"), "41");
    EXPECT_EQ(tools::field(records[0], "min_clearance"), "inf");
    EXPECT_EQ(tools::field(records[0], "min_separation"), "nan");
    EXPECT_EQ(tools::field(records[2], "min_separation"), "-inf");
    EXPECT_EQ(tools::field(records[0], "no such column"), "");
    EXPECT_TRUE(std::isinf(tools::numberField(records[0], "min_clearance")));
    EXPECT_TRUE(std::isnan(tools::numberField(records[0], "min_separation")));
    EXPECT_DOUBLE_EQ(tools::numberField(records[0], "execution_time"), 6.39);
    EXPECT_EQ(tools::formatNumber(1.0 / 3.0), "0.333333333");
}

TEST(EpisodeResults, CsvRoundTrip)
{
    const TempDir dir;
    ASSERT_FALSE(dir.path().empty());
    const std::string file = dir.path() + "/results.csv";
    const auto records = sampleRecords();
    tools::writeCsv(file, records);
    const std::string text = readFile(file);
    EXPECT_NE(text.find("\"point3d, \"\"quoted\"\"\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"line one\nline two, with \"\"quotes\"\"\""), std::string::npos) << text;
    EXPECT_EQ(tools::readCsv(file), records);
}

TEST(EpisodeResults, CsvReaderRefusesBadFiles)
{
    const TempDir dir;
    ASSERT_FALSE(dir.path().empty());
    EXPECT_THROW(tools::readCsv(dir.path() + "/missing.csv"), std::exception);
    const std::string file = dir.path() + "/short.csv";
    std::ofstream(file) << "a,b\n1,2\n\n3\n";
    EXPECT_THROW(tools::readCsv(file), std::exception);
}

TEST(EpisodeResults, JsonParsesBackToTheRecords)
{
    const TempDir dir;
    ASSERT_FALSE(dir.path().empty());
    const std::string file = dir.path() + "/results.json";
    const auto records = sampleRecords();
    tools::writeJson(file, records);
    const auto json = nlohmann::json::parse(readFile(file));
    ASSERT_TRUE(json.is_array());
    ASSERT_EQ(json.size(), records.size());
    for (std::size_t n = 0; n < records.size(); ++n)
    {
        ASSERT_EQ(json[n].size(), tools::resultColumns().size());
        for (const auto &column : tools::resultColumns())
        {
            const std::string text = tools::field(records[n], column.name);
            const auto &value = json[n].at(column.name);
            if (column.type.rfind("VARCHAR", 0) == 0)
            {
                std::string expected = text;
                for (char &c : expected)
                    c = static_cast<unsigned char>(c) < 0x20 ? ' ' : c;  // control characters are written as spaces
                EXPECT_EQ(value, expected) << column.name;
            }
            else if (column.type == "BOOLEAN")
                EXPECT_EQ(value, text == "1") << column.name;
            else if (!std::isfinite(tools::numberField(records[n], column.name)))
                EXPECT_TRUE(value.is_null()) << column.name << " = " << text;
            else
            {
                ASSERT_TRUE(value.is_number()) << column.name;
                EXPECT_EQ(value.get<double>(), std::strtod(text.c_str(), nullptr)) << column.name;
            }
        }
    }
    EXPECT_NE(readFile(file).find("\"min_clearance\": null"), std::string::npos);
}

TEST(EpisodeResults, OmplLogLoadsIntoTheBenchmarkDatabase)
{
    if (run("command -v ompl_benchmark_statistics >/dev/null && command -v sqlite3 >/dev/null && echo yes") !=
        "yes\n")
        GTEST_SKIP() << "ompl_benchmark_statistics or sqlite3 is not installed";
    const TempDir dir;
    ASSERT_FALSE(dir.path().empty());
    const std::string log = dir.path() + "/scenario.log", db = dir.path() + "/scenario.db";
    tools::writeOmplLog(log, "point3d", sampleRecords(), 40.0);
    ASSERT_EQ(run("ompl_benchmark_statistics '" + log + "' -d '" + db + "' >/dev/null 2>&1 && echo ok"), "ok\n");
    EXPECT_EQ(run("sqlite3 '" + db + "' 'SELECT COUNT(*) FROM runs;'"), "3\n");
    EXPECT_EQ(run("sqlite3 '" + db + "' 'SELECT name FROM plannerConfigs ORDER BY id;'"), "FromScratch\nDRRT\n");
    EXPECT_EQ(run("sqlite3 '" + db + "' 'SELECT COUNT(*) FROM runs WHERE solved = 1;'"), "2\n");
}
