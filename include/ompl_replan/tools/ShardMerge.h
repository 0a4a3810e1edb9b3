// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_SHARD_MERGE_
#define OMPL_REPLAN_TOOLS_SHARD_MERGE_

#include <cstdio>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief Joins the results of the shards of a sweep (ompl_replan_benchmark --shard I/N --out SHARD_DIR, then
    --merge SHARD_DIR... --out \e out): reads each folder's results.csv, sorts the records by scenario, replanner and
    episode, and writes each scenario's results.json, results.csv and OMPL log into \e out (into out/NAME/, NAME its
   resultFileName(), when the shards hold several scenarios), as one run of the whole sweep would have, and prints each
   scenario's summary to \e summary. Every output is checked before any is written. Throws ompl_replan::Exception when a
   folder cannot be read, an episode is in two folders (the same shard twice), or an output cannot be written. The OMPL
   log of a merge has no time limit (0 s per run): the shards' results do not keep it. */
void mergeShards(const std::vector<std::string> &shardDirs, const std::string &out, std::FILE *summary = stdout);
}  // namespace ompl_replan::tools

#endif
