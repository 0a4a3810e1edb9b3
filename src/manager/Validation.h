// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_VALIDATION_
#define OMPL_REPLAN_MANAGER_VALIDATION_

#include "SharedBlock.h"

#include "ompl_replan/collision/Prediction.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/manager/ManagerSettings.h"
#include "ompl_replan/robot/RobotModel.h"
#include "ompl_replan/trajectory/Path.h"
#include "ompl_replan/trajectory/TimeParameterization.h"
#include "ompl_replan/trajectory/Trajectory.h"

#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>

#include <algorithm>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace ompl_replan::manager::detail
{
/** How the manager checks what it will command, on explicit snapshots (never the one the replanner's checker is
    switched to): states, segments, timed trajectories, a returned path; and how it times a path so that the
    timed motion is free. Shared, read-only, by the path check and the replan step. */
class Validation
{
public:
    /** \e space is the planning space (its checker and motion validator are used with explicit snapshots);
        \e timeLaw and \e exactTimeLaw the time law with corner blends and without them. */
    Validation(robot::RobotModelConstPtr robot, collision::CollisionSpaceInformation space,
               trajectory::TimeParameterizationPtr timeLaw, trajectory::TimeParameterizationPtr exactTimeLaw,
               const ManagerSettings &settings, Eigen::VectorXd goal);

    const robot::RobotModel &getRobot() const
    {
        return *robot_;
    }
    bool isValid(const Eigen::VectorXd &q, const collision::SceneSnapshot &snapshot) const
    {
        return space_.checker->isValid(q, snapshot);
    }
    bool checkMotion(const Eigen::VectorXd &a, const Eigen::VectorXd &b, const collision::SceneSnapshot &snapshot,
                     double *lastValid = nullptr) const;

    /** Whether \e q is free at every instant of [\e from, \e to] (manager time) in \e scene. */
    bool isValidDuring(const Eigen::VectorXd &q, const collision::PredictedScene &scene, double from, double to) const;
    /** Checks the states \e trajectory commands from local time \e from on, every sampleStep(), against \e scene
        at the instants \e timing says the robot is there: +inf when none collides, else the time of the last sample
        before the first colliding one (conservative: the motion is known free only up to there). */
    double firstCollision(const trajectory::Trajectory &trajectory, double from, const collision::PredictedScene &scene,
                          const Timing &timing) const;
    bool trajectoryValid(const trajectory::Trajectory &trajectory, const collision::PredictedScene &scene,
                         const Timing &timing) const
    {
        return firstCollision(trajectory, 0.0, scene, timing) == INF;
    }
    /** \e snapshot predicted from manager time \e time over the check horizon. */
    std::shared_ptr<const collision::PredictedScene> predict(const collision::SceneSnapshotPtr &snapshot,
                                                             double time) const;
    /** How far ahead (s) the path check checks in time (ManagerSettings::checkHorizon with its default). */
    double checkHorizon() const
    {
        return checkHorizon_;
    }
    /** The abscissa of the first point of \e path between abscissae \e from and \e to (checked like a motion)
        that collides in \e snapshot; +inf when none does. */
    double firstBlockedOnPath(const trajectory::Path &path, double from, double to,
                              const collision::SceneSnapshot &snapshot) const;

    /** The time law on \e path from \e from; with corner blends when the blended motion is free in \e scene at the
        instants \e timing gives, else stopping at the corners (exactly on the checked polyline); null when neither
        is free. */
    trajectory::TrajectoryConstPtr retime(const trajectory::Path &path, const trajectory::JointState &from,
                                          const collision::PredictedScene &scene, const Timing &timing) const;

    /** The time law with corner blends on \e path from \e from, unchecked (what retime() would try first). */
    trajectory::TrajectoryConstPtr timed(const trajectory::Path &path, const trajectory::JointState &from) const
    {
        return timeLaw_->compute(path, from);
    }

    /** Whether a path a replanner returned can be used: it starts at \e start, ends at the goal, and every state
        (in bounds) and segment is valid on \e snapshot. Else \e why says what is wrong. */
    bool validateReplannedPath(const ompl::geometric::PathGeometric &path, const Eigen::VectorXd &start,
                               const Eigen::VectorXd &goal, const collision::SceneSnapshot &snapshot,
                               std::string &why) const;

    /** A configuration near \e q to escape to: free of where every moving obstacle of \e snapshot is predicted to
        be over two check horizons from \e time (its sweep), within what the joints travel at full speed in one, the
        nearest of a few dozen draws of \e rng; nothing when no draw is free. */
    std::optional<Eigen::VectorXd> escapeConfiguration(const Eigen::VectorXd &q,
                                                       const collision::SceneSnapshotPtr &snapshot, double time,
                                                       std::mt19937_64 &rng) const;

    /** \e snapshot as the replanner sees it at manager time \e time: every moving obstacle by what it sweeps while
        the robot passes (the check horizon; collision::sweptSnapshot()), then every obstacle inflated by the
        planning padding, and people by their protective separation at rest on top, each halved until \e q and the
        goal stay free of it; \e snapshot itself when nothing changes. Same revision. */
    collision::SceneSnapshotPtr planningSnapshot(const collision::SceneSnapshotPtr &snapshot, const Eigen::VectorXd &q,
                                                 double time) const
    {
        return planningSnapshot(snapshot, q, goal_, time);
    }
    /** The same, planning to \e goal (an escape's temporary goal). */
    collision::SceneSnapshotPtr planningSnapshot(const collision::SceneSnapshotPtr &snapshot, const Eigen::VectorXd &q,
                                                 const Eigen::VectorXd &goal, double time) const;

    std::vector<Eigen::VectorXd> toWaypoints(const ompl::geometric::PathGeometric &path) const;
    /** A path of the planning space through \e waypoints. */
    std::shared_ptr<ompl::geometric::PathGeometric> toPath(const std::vector<Eigen::VectorXd> &waypoints) const;

    const collision::CollisionSpaceInformation &space() const
    {
        return space_;
    }
    const Eigen::VectorXd &goal() const
    {
        return goal_;
    }
    /** Time step at which commanded states are checked: one validity-checking resolution at full speed. */
    double sampleStep() const
    {
        return sampleStep_;
    }

private:
    robot::RobotModelConstPtr robot_;
    collision::CollisionSpaceInformation space_;
    trajectory::TimeParameterizationPtr timeLaw_;
    trajectory::TimeParameterizationPtr exactTimeLaw_;
    double goalTolerance_;
    double planningPadding_;
    /** What people are padded by on top (m): safety::resumeSeparation(), within which the separation monitoring
        would hold the robot. */
    double peoplePadding_;
    Eigen::VectorXd goal_;
    double sampleStep_{0.01};
    double checkHorizon_{1.0};
    double predictionSlab_{0.05};
};
}  // namespace ompl_replan::manager::detail

#endif
