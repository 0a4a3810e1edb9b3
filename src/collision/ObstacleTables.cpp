// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The sphere filter's obstacle tables (ObstacleTable): proofs, per static obstacle and cell of the one or two
// joints that move an arm's first links, that those links stay apart from it. A robot's base stands on its table
// and its first links turn close to the walls of a cell: without the tables every state would confirm those
// touches of the spheres again.
#include "CheckerCore.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <fcl/narrowphase/distance.h>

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
    const ob::RealVectorBounds &bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
    for (unsigned int v = 0; v < dimension_; ++v)
        if (!std::isfinite(bounds.low[v]) || !std::isfinite(bounds.high[v]) || !(bounds.high[v] > bounds.low[v]))
            return;
    for (std::size_t e = 0; e < elements_.size(); ++e)
    {
        auto table = std::make_unique<PairTable>();
        const double *row = &sweepCoefficients_[e * dimension_];
        bool tooMany = false;
        for (unsigned int v = 0; v < dimension_ && !tooMany; ++v)
        {
            if (row[v] == 0.0)
                continue;
            if (table->dims == 2)
            {
                tooMany = true;
                continue;
            }
            table->variables[table->dims] = v;
            table->low[table->dims] = bounds.low[v];
            table->high[table->dims] = bounds.high[v];
            ++table->dims;
        }
        if (!tooMany)
            elementTables_[e] = std::move(table);
    }
}

std::shared_ptr<ObstacleTable> CheckerCore::obstacleTable(const ObstacleEntryConstPtr &entry) const
{
    std::lock_guard<std::mutex> lock(obstacleTablesMutex_);
    auto it = obstacleTables_.find(entry.get());
    // The same address may hold a new entry once the old one died: the weak pointer tells them apart.
    if (it != obstacleTables_.end() && it->second->entry.lock() == entry)
        return it->second;
    if (obstacleTables_.size() >= MAX_OBSTACLE_TABLES)
    {
        for (auto k = obstacleTables_.begin(); k != obstacleTables_.end();)
            k = k->second->entry.expired() ? obstacleTables_.erase(k) : std::next(k);
        if (obstacleTables_.size() >= MAX_OBSTACLE_TABLES)
            obstacleTables_.clear();  // callers holding a table keep it alive
    }
    auto table = std::make_shared<ObstacleTable>(entry, elements_.size());
    obstacleTables_[entry.get()] = table;
    return table;
}

bool CheckerCore::obstacleKnownApart(int e, const ObstacleEntryConstPtr &entry, const double *q) const
{
    const PairTable *variables = elementTables_[e].get();
    if (variables == nullptr)
        return false;
    std::shared_ptr<ObstacleTable> table;
    {
        std::lock_guard<std::mutex> lock(obstacleTablesMutex_);
        auto it = obstacleTables_.find(entry.get());
        if (it == obstacleTables_.end() || it->second->entry.lock() != entry)
            return false;
        table = it->second;
    }
    const PairGrid *grid = table->grids[e].load(std::memory_order_acquire);
    std::size_t cell = 0;
    return grid != nullptr && pairCell(*variables, *grid, q, cell) == PairCell::APART;
}

bool CheckerCore::obstacleTableProvesApart(int e, const ObstacleEntryConstPtr &entry, const double *q, Context &c) const
{
    const PairTable *variables = elementTables_[e].get();
    if (variables == nullptr)
        return false;
    const std::shared_ptr<ObstacleTable> table = obstacleTable(entry);
    const PairGrid *grid = table->grids[e].load(std::memory_order_acquire);
    if (grid == nullptr)
    {
        std::lock_guard<std::mutex> lock(table->mutex);
        grid = table->grids[e].load(std::memory_order_acquire);
        if (grid == nullptr)
        {
            table->owners[e] = makePairGrid(-1, *variables, PAIR_TABLE_CELLS, e);
            grid = table->owners[e].get();
            table->grids[e].store(grid, std::memory_order_release);
        }
    }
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
    const fcl::DistanceRequestd request;
    c.distance.clear();
    fcl::distance(el.geometry.get(), pose, entry->geometry.get(), entry->obstacle.pose, request, c.distance);
    const bool proven = c.distance.min_distance > grid->motion + PAIR_TABLE_MARGIN;
    const std::uint64_t bit = std::uint64_t{1} << (cell & 63);
    if (proven)
        grid->apart[cell >> 6].fetch_or(bit, std::memory_order_relaxed);
    grid->tried[cell >> 6].fetch_or(bit, std::memory_order_relaxed);
    return proven;
}
}  // namespace ompl_replan::collision::detail
