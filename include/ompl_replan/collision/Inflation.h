// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_INFLATION_
#define OMPL_REPLAN_COLLISION_INFLATION_

#include "ompl_replan/collision/SceneSnapshot.h"

#include <Eigen/Core>

#include <vector>

namespace ompl_replan::collision
{
class FCLStateValidityChecker;

/** \brief A copy of \e snapshot with every obstacle grown by \e padding (robot::Shape::padded()), so that a planner
    keeps that margin from what it avoids, while the configurations in \e keepFree stay free.

    Each obstacle gets \e padding, halved (up to 6 times, so down to \e padding / 64) until every configuration of
    \e keepFree is free of the padded obstacle; an obstacle that cannot be padded even by the smallest amount
    without touching one of them stays as it is (a floor the robot stands on gets no padding, a ball in the
    workspace all of it). Each candidate is checked alone, in a snapshot holding just that obstacle, with
    \e checker (the robot's FCL checker; its bounds and self-collision checks apply too, so the configurations
    should be valid without obstacles). Meshes are padded like every other shape, with the rule and limits that
    robot::Shape::padded() documents.

    Obstacles marked human get \e peoplePadding (>= 0) on top, halved with the rest: the manager passes the
    protective separation at rest, so that paths keep out of where the separation monitoring would hold the robot.

    The result has the revision and timestamp of \e snapshot. Returns \e snapshot itself when both paddings are
    <= 0, when it has no obstacles or when no obstacle could be padded. Typical \e keepFree: the replanning configuration and
    the goal. Builds snapshots: for the planning side, not for executor cycles. Throws ompl_replan::Exception for
    a non-finite \e padding, a negative or non-finite \e peoplePadding, or (from the checker) for a configuration of the wrong size. */
SceneSnapshotPtr inflatedSnapshot(const SceneSnapshotPtr &snapshot, double padding,
                                  const FCLStateValidityChecker &checker, const std::vector<Eigen::VectorXd> &keepFree,
                                  double peoplePadding = 0.0);

/** \brief A static copy of \e snapshot in which every moving obstacle is replaced by the cover of the volume it is
    predicted to sweep over the times [\e from, \e to] (sweptObstacle()), so that a planner avoids where the
    obstacle goes while the robot passes, while the configurations in \e keepFree stay free.

    As in inflatedSnapshot(), the window of an obstacle is halved (from + (to - from) / 2^k, k <= 6) until the
    configurations are free of its cover alone; an obstacle whose every cover touches them (it is about to reach
    the robot or the goal) stays at its pose, without velocity. Static obstacles are kept as they are. The result
    has no moving obstacle and the revision, timestamp and prediction options of \e snapshot; it is \e snapshot
    itself when nothing moves. Throws ompl_replan::Exception for a non-finite window or \e to < \e from. */
SceneSnapshotPtr sweptSnapshot(const SceneSnapshotPtr &snapshot, double from, double to,
                               const FCLStateValidityChecker &checker, const std::vector<Eigen::VectorXd> &keepFree);
}  // namespace ompl_replan::collision

#endif
