// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "Validation.h"

#include "ompl_replan/collision/Inflation.h"
#include "ompl_replan/robot/StateSpace.h"

#include <algorithm>

namespace ompl_replan::manager::detail
{
Validation::Validation(robot::RobotModelConstPtr robot, collision::CollisionSpaceInformation space,
                       trajectory::TimeParameterizationPtr timeLaw, trajectory::TimeParameterizationPtr exactTimeLaw,
                       const ManagerSettings &settings, Eigen::VectorXd goal)
  : robot_(std::move(robot))
  , space_(std::move(space))
  , timeLaw_(std::move(timeLaw))
  , exactTimeLaw_(std::move(exactTimeLaw))
  , goalTolerance_(settings.goalTolerance)
  , planningPadding_(settings.planningPadding)
  , peoplePadding_(
        safety::resumeSeparation(settings.separation, settings.separation.effectiveHumanSpeed(),
                                 settings.separation.effectiveReactionTime(settings.separationReactionTime())))
  , goal_(std::move(goal))
  , predictionSlab_(settings.predictionSlab)
{
    const auto &si = *space_.si;
    const double resolution = si.getStateValidityCheckingResolution() * si.getMaximumExtent();
    sampleStep_ = std::clamp(resolution / robot_->getVelocityLimits().norm(), 1e-3, 0.05);
    // Braking from full speed with the acceleration the time law leaves (the scaling reserve is not braked with).
    const Eigen::ArrayXd brake = robot_->getVelocityLimits().array() /
                                 ((1.0 - settings.speedScalingReserve) * robot_->getAccelerationLimits().array());
    checkHorizon_ = settings.checkHorizon > 0.0 ? settings.checkHorizon : brake.maxCoeff() + settings.replanPeriod;
}

bool Validation::checkMotion(const Eigen::VectorXd &a, const Eigen::VectorXd &b,
                             const collision::SceneSnapshot &snapshot, double *lastValid) const
{
    if (lastValid)
        return space_.motionValidator->checkMotion(a, b, snapshot, lastValid);
    return space_.motionValidator->checkMotion(a, b, snapshot);
}

bool Validation::isValidDuring(const Eigen::VectorXd &q, const collision::PredictedScene &scene, double from,
                               double to) const
{
    const std::size_t last = scene.slabAt(to);
    for (std::size_t k = scene.slabAt(from); k <= last; ++k)
        if (!isValid(q, scene.slab(k)))
            return false;
    return true;
}

double Validation::firstCollision(const trajectory::Trajectory &trajectory, double from,
                                  const collision::PredictedScene &scene, const Timing &timing) const
{
    Eigen::VectorXd q(static_cast<Eigen::Index>(trajectory.dimension()));
    Eigen::VectorXd qd(q.size()), qdd(q.size());
    trajectory::SampleHint hint;
    const double end = trajectory.duration();
    double lastFree = from;
    for (double t = from;; t += sampleStep_)
    {
        const double at = std::min(t, end);
        trajectory.sample(at, q, qd, qdd, &hint);
        // The robot stays at the last state once the trajectory ends.
        const double latest = at >= end ? INF : timing.latest(at);
        if (!isValidDuring(q, scene, timing.earliest(at), latest))
            return lastFree;
        if (at >= end)
            return INF;
        lastFree = at;
    }
}

std::shared_ptr<const collision::PredictedScene> Validation::predict(const collision::SceneSnapshotPtr &snapshot,
                                                                     double time) const
{
    return std::make_shared<const collision::PredictedScene>(snapshot, time, predictionSlab_, checkHorizon_);
}

double Validation::firstBlockedOnPath(const trajectory::Path &path, double from, double to,
                                      const collision::SceneSnapshot &snapshot) const
{
    if (!isValid(path.pointAt(from), snapshot))
        return from;
    for (std::size_t k = path.segmentAt(from); k < path.segmentCount() && path.abscissa(k) < to; ++k)
    {
        const double a = std::max(from, path.abscissa(k));
        const double b = std::min(to, path.abscissa(k + 1));
        if (b <= a)
            continue;
        double lastValid = 1.0;
        if (!checkMotion(path.pointAt(a), path.pointAt(b), snapshot, &lastValid))
            return a + lastValid * (b - a);
    }
    return INF;
}

trajectory::TrajectoryConstPtr Validation::retime(const trajectory::Path &path, const trajectory::JointState &from,
                                                  const collision::PredictedScene &scene, const Timing &timing) const
{
    trajectory::TrajectoryConstPtr blended = timeLaw_->compute(path, from);
    if (trajectoryValid(*blended, scene, timing))
        return blended;
    trajectory::TrajectoryConstPtr exact = exactTimeLaw_->compute(path, from);
    return trajectoryValid(*exact, scene, timing) ? exact : nullptr;
}

bool Validation::validateReplannedPath(const ompl::geometric::PathGeometric &path, const Eigen::VectorXd &start,
                                       const Eigen::VectorXd &goal, const collision::SceneSnapshot &snapshot,
                                       std::string &why) const
{
    const auto &space = *space_.si->getStateSpace();
    if (path.getStateCount() < 1)
        return why = "empty path", false;
    const Eigen::VectorXd first = robot::toEigen(space, path.getState(0));
    if ((first - start).norm() > 1e-9)
        return why = "it does not start at the replanning configuration", false;
    const Eigen::VectorXd last = robot::toEigen(space, path.getState(path.getStateCount() - 1));
    if ((last - goal).norm() > goalTolerance_)
        return why = "it does not end at the goal", false;
    Eigen::VectorXd previous = first;
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
    {
        const Eigen::VectorXd q = robot::toEigen(space, path.getState(i));
        if (!q.allFinite() || !robot_->satisfiesBounds(q))
            return why = "state " + std::to_string(i) + " is out of bounds", false;
        if (!isValid(q, snapshot))
            return why = "state " + std::to_string(i) + " is in collision", false;
        if (i > 0 && !checkMotion(previous, q, snapshot))
            return why = "segment " + std::to_string(i - 1) + " is in collision", false;
        previous = q;
    }
    return true;
}

collision::SceneSnapshotPtr Validation::planningSnapshot(const collision::SceneSnapshotPtr &snapshot,
                                                         const Eigen::VectorXd &q, const Eigen::VectorXd &goal,
                                                         double time) const
{
    const std::vector<Eigen::VectorXd> keepFree{q, goal};
    const collision::SceneSnapshotPtr swept =
        collision::sweptSnapshot(snapshot, time, time + checkHorizon_, *space_.checker, keepFree);
    return collision::inflatedSnapshot(swept, planningPadding_, *space_.checker, keepFree, peoplePadding_);
}

std::optional<Eigen::VectorXd> Validation::escapeConfiguration(const Eigen::VectorXd &q,
                                                               const collision::SceneSnapshotPtr &snapshot, double time,
                                                               std::mt19937_64 &rng) const
{
    constexpr int DRAWS = 48;
    // Clear of the sweep over two check horizons, so that the robot can stay there a while; within what the joints
    // travel in one (half of it at full speed, the rest to accelerate and brake).
    const collision::SceneSnapshotPtr sweep =
        collision::sweptSnapshot(snapshot, time, time + 2.0 * checkHorizon_, *space_.checker, {});
    const Eigen::VectorXd reach = checkHorizon_ * robot_->getVelocityLimits();
    const Eigen::VectorXd lo = (q - reach).cwiseMax(robot_->getLowerLimits());
    const Eigen::VectorXd hi = (q + reach).cwiseMin(robot_->getUpperLimits());
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::optional<Eigen::VectorXd> best;
    double bestDistance = INF;
    for (int i = 0; i < DRAWS; ++i)
    {
        Eigen::VectorXd candidate(q.size());
        for (Eigen::Index j = 0; j < q.size(); ++j)
            candidate[j] = lo[j] + unit(rng) * (hi[j] - lo[j]);
        const double distance = (candidate - q).norm();
        if (distance < bestDistance && isValid(candidate, *sweep))
        {
            best = candidate;
            bestDistance = distance;
        }
    }
    return best;
}

std::vector<Eigen::VectorXd> Validation::toWaypoints(const ompl::geometric::PathGeometric &path) const
{
    const auto &space = *space_.si->getStateSpace();
    std::vector<Eigen::VectorXd> waypoints;
    waypoints.reserve(path.getStateCount());
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        waypoints.push_back(robot::toEigen(space, path.getState(i)));
    return waypoints;
}

std::shared_ptr<ompl::geometric::PathGeometric> Validation::toPath(const std::vector<Eigen::VectorXd> &waypoints) const
{
    const auto &si = space_.si;
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si);
    ompl::base::State *state = si->allocState();
    for (const Eigen::VectorXd &q : waypoints)
    {
        robot::fromEigen(*si->getStateSpace(), q, state);
        path->append(state);
    }
    si->freeState(state);
    return path;
}
}  // namespace ompl_replan::manager::detail
