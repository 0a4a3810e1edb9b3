// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The sphere filter's obstacle tables (ObstacleTable): proofs, per static obstacle and cell of the one or two
// joints that move an arm's first links, that those links stay apart from it. A robot's base stands on its table
// and its first links turn close to the walls of a cell: without the tables every state would confirm those
// touches of the spheres again.
#include "CheckerCore.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cmath>

namespace ob = ompl::base;

namespace ompl_replan::collision::detail
{
void CheckerCore::buildElementTables()
{
    elementTables_.clear();
    elementTables_.resize(elements_.size());
    if (!filter_)
        return;
    for (std::size_t e = 0; e < elements_.size(); ++e)
        elementTables_[e] = tableVariables(&sweepCoefficients_[e * dimension_]);
}

std::shared_ptr<ObstacleTable> CheckerCore::findObstacleTable(const ObstacleEntry &entry) const
{
    auto it = obstacleTables_.find(&entry);
    // A live table entry is this entry: an address is reused only once its entry died.
    return it != obstacleTables_.end() && !it->second->entry.expired() ? it->second : nullptr;
}

ObstacleTable &CheckerCore::obstacleTable(const ObstacleEntryConstPtr &entry, Context &c) const
{
    // The context's recent tables first: no lock for a state that touches the obstacles the last ones touched.
    for (const std::shared_ptr<ObstacleTable> &t : c.obstacleTables)
        if (t->address == entry.get() && !t->entry.expired())
            return *t;
    std::shared_ptr<ObstacleTable> table;
    {
        std::lock_guard<std::mutex> lock(obstacleTablesMutex_);
        table = findObstacleTable(*entry);
        if (!table)
        {
            if (obstacleTables_.size() >= MAX_OBSTACLE_TABLES)
            {
                for (auto k = obstacleTables_.begin(); k != obstacleTables_.end();)
                    k = k->second->entry.expired() ? obstacleTables_.erase(k) : std::next(k);
                if (obstacleTables_.size() >= MAX_OBSTACLE_TABLES)
                    obstacleTables_.clear();  // the contexts holding a table keep it alive
            }
            table = std::make_shared<ObstacleTable>(entry, elements_.size());
            obstacleTables_[entry.get()] = table;
        }
    }
    if (c.obstacleTables.size() < CONTEXT_OBSTACLE_TABLES)
        c.obstacleTables.push_back(table);
    else
        c.obstacleTables[c.nextObstacleTable++ % CONTEXT_OBSTACLE_TABLES] = table;
    return *table;
}

bool CheckerCore::obstacleKnownApart(int e, const ObstacleEntryConstPtr &entry, const double *q) const
{
    const PairTable *variables = elementTables_[e].get();
    if (variables == nullptr)
        return false;
    std::shared_ptr<ObstacleTable> table;
    {
        std::lock_guard<std::mutex> lock(obstacleTablesMutex_);
        table = findObstacleTable(*entry);
    }
    const PairGrid *grid = table ? table->grids[e].load(std::memory_order_acquire) : nullptr;
    std::size_t cell = 0;
    return grid != nullptr && pairCell(*variables, *grid, q, cell) == PairCell::APART;
}

bool CheckerCore::obstacleTableProvesApart(int e, const ObstacleEntryConstPtr &entry, const double *q, Context &c) const
{
    const PairTable *variables = elementTables_[e].get();
    if (variables == nullptr)
        return false;
    ObstacleTable &table = obstacleTable(entry, c);
    const PairGrid *grid = &gridOnce(table.grids[e], table.owners[e], table.mutex,
                                     [&] { return makePairGrid(-1, *variables, PAIR_TABLE_CELLS, e); });
    std::size_t cell = 0;
    const PairCell known = pairCell(*variables, *grid, q, cell);
    if (known == PairCell::APART)
        return true;
    if (known != PairCell::UNTRIED)
        return false;
    // The proof: at the cell's centre, FCL's distance beyond how far the element moves across the cell.
    cellCentre(*variables, *grid, q, c);
    model_->computeLinkTransforms(c.proofQ.data(), c.proofPoses.data());
    const Element &el = elements_[e];
    const Eigen::Isometry3d pose = el.identityOrigin ? c.proofPoses[el.link] : c.proofPoses[el.link] * el.origin;
    const bool proven = elementFartherThan(e, pose, *entry, grid->motion + PAIR_TABLE_MARGIN, c);
    recordProof(*grid, cell, proven);
    return proven;
}
}  // namespace ompl_replan::collision::detail
