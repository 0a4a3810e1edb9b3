// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/safety/SeparationMonitor.h"

#include "ompl_replan/Exception.h"

#include <algorithm>
#include <cmath>

namespace ompl_replan::safety
{
SeparationMonitor::SeparationMonitor(collision::FCLStateValidityCheckerConstPtr checker,
                                     const SeparationParameters &parameters, double reactionTime, double period,
                                     SeparationScope scope)
  : checker_(std::move(checker))
  , parameters_(parameters)
  , reactionTime_(parameters.effectiveReactionTime(reactionTime))
  , period_(period)
  , scope_(scope)
{
    if (!std::isfinite(period) || period < 0.0)
        throw Exception("SeparationMonitor: the period must be finite and >= 0 s (got " + std::to_string(period) + ")");
    if (!checker_)
        throw Exception("SeparationMonitor: the checker is null");
    parameters_.validate("SeparationMonitor");
    if (!std::isfinite(reactionTime_) || reactionTime_ < 0.0)
        throw Exception("SeparationMonitor: the reaction time T_r must be finite and >= 0 s (got " +
                        std::to_string(reactionTime_) + ")");
}

void SeparationMonitor::linkSpeeds(const Eigen::VectorXd &q, const Eigen::VectorXd &velocity,
                                   std::vector<double> &out) const
{
    // Forward kinematics at q and a short step along the velocity: the links' origin velocities and turn rates.
    const robot::RobotModel &model = *checker_->getRobotModel();
    const std::size_t n = model.getLinks().size();
    const double h = 1e-4;
    thread_local std::vector<Eigen::Isometry3d> now, next;
    thread_local Eigen::VectorXd ahead;
    now.resize(n);
    next.resize(n);
    model.computeLinkTransforms(q.data(), now.data());
    ahead = q + h * velocity;
    model.computeLinkTransforms(ahead.data(), next.data());
    const std::vector<double> &radii = checker_->getLinkRadii();
    out.resize(n);
    for (std::size_t l = 0; l < n; ++l)
    {
        const double linear = (next[l].translation() - now[l].translation()).norm() / h;
        const double angular = Eigen::AngleAxisd(next[l].linear() * now[l].linear().transpose()).angle() / h;
        out[l] = linear + angular * radii[l];
    }
}

SeparationAssessment SeparationMonitor::assess(const Eigen::VectorXd &q, const Eigen::VectorXd &unitVelocity,
                                               double scaling, double unitStoppingTime,
                                               const collision::SceneSnapshot &snapshot, double time,
                                               bool stopped) const
{
    SeparationAssessment result;
    const double cap = 1e3;
    std::vector<double> speeds, distances;
    // A moving obstacle that is not a person: the same formula with an object's terms (SeparationScope).
    const collision::PredictionOptions &prediction = snapshot.getPrediction();
    SeparationParameters object = parameters_;
    object.intrusionDistance = 0.0;
    object.humanPositionUncertainty = prediction.margin;
    const std::vector<collision::Obstacle> &obstacles = snapshot.getObstacles();
    for (std::size_t k = 0; k < obstacles.size(); ++k)
    {
        const collision::Obstacle &obstacle = obstacles[k];
        const bool asObject =
            !obstacle.human && scope_ == SeparationScope::PEOPLE_AND_MOVING_OBSTACLES && obstacle.isMoving();
        if (!obstacle.human && !asObject)
            continue;
        if (!result.monitored)
            linkSpeeds(q, unitVelocity, speeds);
        result.monitored = true;
        result.peoplePresent = result.peoplePresent || obstacle.human;
        const SeparationParameters &p = asObject ? object : parameters_;
        checker_->linkClearances(q, snapshot, k, cap, distances);
        const double measured = obstacle.linearVelocity.norm();
        const double obstacleSpeed =
            asObject ? measured + obstacle.angularVelocity.norm() * obstacle.boundingRadius() + prediction.marginRate
                     : parameters_.effectiveHumanSpeed(obstacle.isMoving() ? std::optional<double>(measured)
                                                                           : std::nullopt);
        const double age = std::max(0.0, time - obstacle.stamp);
        for (std::size_t l = 0; l < distances.size(); ++l)
        {
            if (distances[l] >= cap)
                continue;  // a link without geometry
            const double separation = std::max(0.0, distances[l] - obstacleSpeed * age);
            // The stop must begin before S_p is reached: the next assessment and the reaction come first. The limit
            // keeps that margin at full speed, so that a robot moving at the limit never has to stop.
            const double reaction = period_ + reactionTime_;
            const double limit =
                maxSpeedScaling(p, std::max(0.0, separation - (obstacleSpeed + speeds[l]) * reaction), obstacleSpeed,
                                speeds[l], reactionTime_, unitStoppingTime, stopped);
            const double required = protectiveSeparationDistance(
                p, obstacleSpeed, scaling * speeds[l], reactionTime_, scaling * unitStoppingTime,
                0.5 * scaling * speeds[l] * scaling * unitStoppingTime);
            const double closing = (obstacleSpeed + scaling * speeds[l]) * reaction;
            result.separation = std::min(result.separation, separation);
            result.violated = result.violated || separation < required;
            result.mustStop = result.mustStop || separation < required + closing;
            if (result.link < 0 || limit < result.speedScaling)
            {
                result.speedScaling = limit;
                result.required = required;
                result.obstacle = obstacle.id;
                result.link = static_cast<int>(l);
            }
        }
    }
    return result;
}
}  // namespace ompl_replan::safety
