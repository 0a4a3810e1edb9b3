// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/Inflation.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/FCLStateValidityChecker.h"

#include "ompl_replan/collision/Prediction.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

namespace ompl_replan::collision
{
namespace
{
constexpr int HALVINGS = 6;

/** Whether every configuration of \e keepFree is free of \e candidate alone. */
bool keepsFree(const Obstacle &candidate, const FCLStateValidityChecker &checker,
               const std::vector<Eigen::VectorXd> &keepFree)
{
    if (keepFree.empty())
        return true;
    const SceneSnapshotPtr alone = SceneSnapshot::create({candidate});
    return std::all_of(keepFree.begin(), keepFree.end(),
                       [&](const Eigen::VectorXd &q) { return checker.isValid(q, *alone); });
}

/** \e snapshot with each obstacle for which \e grow(obstacle, scale) gives a candidate replaced by the candidate of
    the largest scale 1, 1/2, ..., 1/64 that keeps \e keepFree free, or, when none does, by \e settle(obstacle)
    (null: kept as it is); the snapshot itself when none is replaced. */
template <typename Grow, typename Settle>
SceneSnapshotPtr relaxed(const SceneSnapshotPtr &snapshot, const FCLStateValidityChecker &checker,
                         const std::vector<Eigen::VectorXd> &keepFree, const Grow &grow, const Settle &settle)
{
    std::vector<Obstacle> grown = snapshot->getObstacles();
    bool changed = false;
    for (Obstacle &obstacle : grown)
    {
        double scale = 1.0;
        bool replaced = false;
        for (int k = 0; k <= HALVINGS && !replaced; ++k, scale *= 0.5)
        {
            std::optional<Obstacle> candidate = grow(obstacle, scale);
            if (!candidate)
                break;
            if (keepsFree(*candidate, checker, keepFree))
            {
                obstacle = std::move(*candidate);
                replaced = true;
            }
        }
        if (!replaced)
            if (std::optional<Obstacle> settled = settle(obstacle))
                obstacle = std::move(*settled), replaced = true;
        changed = changed || replaced;
    }
    if (!changed)
        return snapshot;
    return SceneSnapshot::create(std::move(grown), snapshot->getRevision(), snapshot->getTimestamp(),
                                 snapshot->getPrediction());
}
}  // namespace

SceneSnapshotPtr inflatedSnapshot(const SceneSnapshotPtr &snapshot, double padding,
                                  const FCLStateValidityChecker &checker, const std::vector<Eigen::VectorXd> &keepFree,
                                  double peoplePadding)
{
    if (!std::isfinite(padding))
        throw Exception("inflatedSnapshot: the padding must be finite (got " + std::to_string(padding) + ")");
    if (!std::isfinite(peoplePadding) || peoplePadding < 0.0)
        throw Exception("inflatedSnapshot: the people's padding must be finite and >= 0 (got " +
                        std::to_string(peoplePadding) + ")");
    const bool padsPeople = peoplePadding > 0.0 && snapshot && snapshot->hasPeople();
    if (!snapshot || (padding <= 0.0 && !padsPeople) || snapshot->getObstacles().empty())
        return snapshot;
    return relaxed(
        snapshot, checker, keepFree,
        [&](const Obstacle &obstacle, double scale)
        {
            const double total = std::max(0.0, padding) + (obstacle.human ? peoplePadding : 0.0);
            if (total <= 0.0)
                return std::optional<Obstacle>();
            Obstacle candidate = obstacle;
            candidate.shape = obstacle.shape.padded(scale * total);
            return std::optional<Obstacle>(std::move(candidate));
        },
        [](const Obstacle &) { return std::optional<Obstacle>(); });
}

SceneSnapshotPtr sweptSnapshot(const SceneSnapshotPtr &snapshot, double from, double to,
                               const FCLStateValidityChecker &checker, const std::vector<Eigen::VectorXd> &keepFree)
{
    if (!std::isfinite(from) || !std::isfinite(to) || to < from)
        throw Exception("sweptSnapshot: the window must be finite with from <= to (got [" + std::to_string(from) +
                        ", " + std::to_string(to) + "])");
    if (!snapshot || !snapshot->hasMovingObstacles())
        return snapshot;
    const PredictionOptions &prediction = snapshot->getPrediction();
    return relaxed(
        snapshot, checker, keepFree,
        [&](const Obstacle &obstacle, double scale)
        {
            if (!obstacle.isMoving())
                return std::optional<Obstacle>();
            return std::optional<Obstacle>(sweptObstacle(obstacle, from, from + scale * (to - from), prediction));
        },
        // No sweep keeps the configurations free: the obstacle stays where it is, without velocity, so that the
        // result is a static snapshot all the same.
        [](const Obstacle &obstacle)
        {
            if (!obstacle.isMoving())
                return std::optional<Obstacle>();
            Obstacle still = obstacle;
            still.linearVelocity.setZero();
            still.angularVelocity.setZero();
            return std::optional<Obstacle>(std::move(still));
        });
}
}  // namespace ompl_replan::collision
