// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_BENCHMARK_OUTPUT_
#define OMPL_REPLAN_TOOLS_BENCHMARK_OUTPUT_

#include "ompl_replan/tools/EpisodeResults.h"

#include <cstddef>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief The longest scenario name kept in file names (resultFileName(); the rest is cut; NAME_MAX is 255). */
constexpr std::size_t MAX_RESULT_FILE_NAME = 100;

/** \brief Creates the folder \e path and its parents, and checks that this process can create files in it. Throws
    ompl_replan::Exception naming the folder and the reason. */
void makeDirectories(const std::string &path);

/** \brief Checks that \e file can be written over: it is missing (its folder was checked) or a regular file this
    process may write. Throws ompl_replan::Exception naming the file and the reason. */
void checkWritable(const std::string &file);

/** \brief A scenario's name as it appears in file and folder names: letters, digits, '-', '_' and '.' kept, anything
    else (a '/', a space, a control character) and a leading '.' made '_' (no "..", no hidden file, nothing outside
    the output folder), cut to MAX_RESULT_FILE_NAME characters. */
std::string resultFileName(const std::string &scenario);

/** \brief The files a scenario's results are written to in its output folder \e dir, by writeResults():
    results.json, results.csv and the OMPL log, \e fileName with ".log". */
std::vector<std::string> resultFiles(const std::string &dir, const std::string &fileName);

/** \brief Checks the output folder \e dir of a scenario (resultFileName() \e fileName) before anything runs: it is
    created, and each file of resultFiles() can be written. Throws ompl_replan::Exception. */
void prepareResultFolder(const std::string &dir, const std::string &fileName);

/** \brief Writes a scenario's results.json, results.csv and OMPL log (\e timeLimit: its seconds per run) into \e dir.
    Each file is tried even when another could not be written; returns what could not be written ("" if all). */
std::string writeResults(const std::string &dir, const std::string &scenario, const std::vector<ResultRecord> &records,
                         double timeLimit);
}  // namespace ompl_replan::tools

#endif
