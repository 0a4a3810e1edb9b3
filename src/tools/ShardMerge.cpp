// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/ShardMerge.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/tools/BenchmarkOutput.h"
#include "ompl_replan/tools/EpisodeResults.h"

#include <algorithm>
#include <map>
#include <tuple>

namespace ompl_replan::tools
{
void mergeShards(const std::vector<std::string> &shardDirs, const std::string &out, std::FILE *summary)
{
    // The rows of one scenario and one replanner, by episode, and the folder each came from.
    using RunKey = std::tuple<std::string, std::string, std::string>;
    std::vector<ResultRecord> all;
    std::map<RunKey, std::string> seen;
    for (const auto &dir : shardDirs)
    {
        auto records = readCsv(dir + "/results.csv");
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
    std::stable_sort(all.begin(), all.end(),
                     [](const ResultRecord &a, const ResultRecord &b)
                     {
                         return std::make_tuple(field(a, "scenario"), field(a, "replanner"),
                                                numberField(a, "episode")) <
                                std::make_tuple(field(b, "scenario"), field(b, "replanner"), numberField(b, "episode"));
                     });
    std::map<std::string, std::vector<ResultRecord>> byScenario;
    for (auto &r : all)
        byScenario[field(r, "scenario")].push_back(r);
    // Check every output before writing any.
    std::map<std::string, std::string> dirs, byFileName;
    try
    {
        makeDirectories(out);
        for (const auto &[scenario, records] : byScenario)
        {
            const std::string name = resultFileName(scenario);
            if (name.empty())
                throw Exception("a scenario without a name in the results");
            if (!byFileName.emplace(name, scenario).second)
                throw Exception("the scenarios '" + byFileName[name] + "' and '" + scenario +
                                "' would write the same files (" + name + ")");
            const std::string dir = byScenario.size() == 1 ? out : out + "/" + name;
            prepareResultFolder(dir, name);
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
        printSummary(scenario, records, summary);
    }
    if (!failed.empty())
        throw Exception(failed);
}
}  // namespace ompl_replan::tools
