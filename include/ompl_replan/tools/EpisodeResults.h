// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_EPISODE_RESULTS_
#define OMPL_REPLAN_TOOLS_EPISODE_RESULTS_

#include "ompl_replan/tools/EpisodeMetrics.h"

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace ompl_replan::tools
{
/** \brief One result row of the benchmark: (column name, text) pairs in the order of resultColumns(). Numbers are
    written with 9 significant digits ("nan", "inf", "-inf" for the non-finite ones), booleans as "1"/"0". */
using ResultRecord = std::vector<std::pair<std::string, std::string>>;

/** \brief A column of the results: its name and its type in the OMPL benchmark log ("INTEGER", "REAL", "BOOLEAN",
    "VARCHAR(n)"). */
struct ResultColumn
{
    std::string name;
    std::string type;
};

/** \brief The columns of results.csv, results.json and the OMPL log, in order (docs/benchmarks.md). */
const std::vector<ResultColumn> &resultColumns();

/** \brief \e v as a result cell: 9 significant digits, "nan", "inf" or "-inf". */
std::string formatNumber(double v);

/** \brief The row of one episode: its metrics, its wall time (s) and the error that ended it ("" when it ran to
    its end). */
ResultRecord toRecord(const std::string &scenario, const std::string &replanner, const EpisodeMetrics &m,
                      double wallTime, const std::string &error);

/** \brief The text of column \e name in \e record ("" when it has none). */
std::string field(const ResultRecord &record, const std::string &name);
/** \brief Column \e name of \e record as a number (NaN when it is empty or "nan"). */
double numberField(const ResultRecord &record, const std::string &name);

/** \brief Writes \e records as CSV with a header line (the columns of resultColumns(); a cell holding a comma, a
    quote or a newline is quoted, its quotes doubled). Throws ompl_replan::Exception when it cannot be written. */
void writeCsv(const std::string &file, const std::vector<ResultRecord> &records);
/** \brief Reads a file written by writeCsv(): each row with the columns of its header line. Throws
    ompl_replan::Exception when it cannot be read or a row has more or fewer cells than the header. */
std::vector<ResultRecord> readCsv(const std::string &file);

/** \brief Writes \e records as a JSON array of objects, one per line, keys in column order: text columns as
    strings (control characters made spaces), booleans as true/false, numbers as numbers and the non-finite ones
    (JSON has none) as null. Throws ompl_replan::Exception when it cannot be written. */
void writeJson(const std::string &file, const std::vector<ResultRecord> &records);

/** \brief Writes an OMPL benchmark log (OMPL's doc/markdown/benchmark.md, read by ompl_benchmark_statistics):
    experiment \e scenario, one planner per replanner in the order they first appear in \e records, one run per
    record with every column that is not text plus OMPL's "time" (the execution time) and "solved" (success).
    \e timeLimit is written as the seconds per run. Throws ompl_replan::Exception when it cannot be written. */
void writeOmplLog(const std::string &file, const std::string &scenario, const std::vector<ResultRecord> &records,
                  double timeLimit);

/** \brief Prints the summary table of \e scenario to \e out: one line per replanner (episodes, success rate,
    collisions while moving, escapes, medians and 95th percentiles of the replanning times, lengths and execution
    times), with the separation columns when a person was in some episode. */
void printSummary(const std::string &scenario, const std::vector<ResultRecord> &records, std::FILE *out = stdout);
}  // namespace ompl_replan::tools

#endif
