// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/Inflation.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/FCLStateValidityChecker.h"

#include <cmath>
#include <string>
#include <utility>

namespace ompl_replan::collision
{
SceneSnapshotPtr inflatedSnapshot(const SceneSnapshotPtr &snapshot, double padding,
                                  const FCLStateValidityChecker &checker,
                                  const std::vector<Eigen::VectorXd> &keepFree)
{
    if (!std::isfinite(padding))
        throw Exception("inflatedSnapshot: the padding must be finite (got " + std::to_string(padding) + ")");
    if (!snapshot || padding <= 0.0 || snapshot->getObstacles().empty())
        return snapshot;
    constexpr int HALVINGS = 6;
    std::vector<Obstacle> inflated = snapshot->getObstacles();
    bool changed = false;
    for (Obstacle &obstacle : inflated)
    {
        double p = padding;
        for (int k = 0; k <= HALVINGS; ++k, p *= 0.5)
        {
            Obstacle candidate = obstacle;
            candidate.shape = obstacle.shape.padded(p);
            const SceneSnapshotPtr alone = SceneSnapshot::create({candidate});
            bool free = true;
            for (const Eigen::VectorXd &q : keepFree)
                if (!checker.isValid(q, *alone))
                {
                    free = false;
                    break;
                }
            if (free)
            {
                obstacle = std::move(candidate);
                changed = true;
                break;
            }
        }
    }
    if (!changed)
        return snapshot;
    return SceneSnapshot::create(std::move(inflated), snapshot->getRevision(), snapshot->getTimestamp());
}
}  // namespace ompl_replan::collision
