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

namespace
{
/** The links' motion at a configuration for a joint velocity: per link (RobotModel::getLinks() order), the velocity
    of its frame's origin and its angular velocity (world frame). */
struct LinkTwists
{
    std::vector<Eigen::Isometry3d> next;
    std::vector<Eigen::Vector3d> linear, angular;
};

/** Where the links are at \e q (\e frames, resized), and their twists \e out moving with \e velocity from there,
    by forward kinematics at q and a short step along the velocity (allocation-free once the buffers have the
    model's size). */
void linkTwists(const robot::RobotModel &model, const Eigen::VectorXd &q, const std::vector<Eigen::Isometry3d> &frames,
                const Eigen::VectorXd &velocity, LinkTwists &out)
{
    const std::size_t n = model.getLinks().size();
    const double h = 1e-4;
    thread_local Eigen::VectorXd ahead;
    out.next.resize(n);
    out.linear.resize(n);
    out.angular.resize(n);
    ahead = q + h * velocity;
    model.computeLinkTransforms(ahead.data(), out.next.data());
    for (std::size_t l = 0; l < n; ++l)
    {
        out.linear[l] = (out.next[l].translation() - frames[l].translation()) / h;
        const Eigen::AngleAxisd turn(out.next[l].linear() * frames[l].linear().transpose());
        out.angular[l] = turn.axis() * (turn.angle() / h);
    }
}

/** The links' frames at \e q, in \e frames. */
void linkFrames(const robot::RobotModel &model, const Eigen::VectorXd &q, std::vector<Eigen::Isometry3d> &frames)
{
    frames.resize(model.getLinks().size());
    model.computeLinkTransforms(q.data(), frames.data());
}

/** Per link, the speed of its fastest point: |v| + |w| r (r: its radius, \e radii), the largest so far in \e out
    when \e accumulate. */
void fastestPointSpeeds(const LinkTwists &twists, const std::vector<double> &radii, std::vector<double> &out,
                        bool accumulate = false)
{
    out.resize(twists.linear.size(), 0.0);
    for (std::size_t l = 0; l < out.size(); ++l)
    {
        const double speed = twists.linear[l].norm() + twists.angular[l].norm() * radii[l];
        out[l] = accumulate ? std::max(out[l], speed) : speed;
    }
}
}  // namespace

void SeparationMonitor::linkSpeeds(const Eigen::VectorXd &q, const Eigen::VectorXd &velocity,
                                   std::vector<double> &out) const
{
    thread_local std::vector<Eigen::Isometry3d> frames;
    thread_local LinkTwists twists;
    const robot::RobotModel &model = *checker_->getRobotModel();
    linkFrames(model, q, frames);
    linkTwists(model, q, frames, velocity, twists);
    fastestPointSpeeds(twists, checker_->getLinkRadii(), out);
}

SeparationAssessment SeparationMonitor::assess(const Eigen::VectorXd &q, const Eigen::VectorXd &unitVelocity,
                                               double scaling, double unitStoppingTime,
                                               const collision::SceneSnapshot &snapshot, double time, bool stopped,
                                               RobotSpeedRule rule) const
{
    thread_local std::vector<Eigen::VectorXd> one(1);
    one[0] = unitVelocity;
    return assess(q, one, scaling, unitStoppingTime, snapshot, time, stopped, rule);
}

SeparationAssessment SeparationMonitor::assess(const Eigen::VectorXd &q,
                                               const std::vector<Eigen::VectorXd> &unitVelocities, double scaling,
                                               double unitStoppingTime, const collision::SceneSnapshot &snapshot,
                                               double time, bool stopped, RobotSpeedRule rule) const
{
    if (unitVelocities.empty())
        throw Exception("SeparationMonitor::assess: no robot velocity given");
    SeparationAssessment result;
    const double cap = 1e3;
    thread_local std::vector<Eigen::Isometry3d> frames;
    thread_local std::vector<LinkTwists> twists;
    thread_local std::vector<double> fastest;
    thread_local std::vector<collision::LinkProximity> proximities;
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
        {
            // Each velocity's link twists; per link the fastest point's speed over all of them.
            const robot::RobotModel &model = *checker_->getRobotModel();
            linkFrames(model, q, frames);
            if (twists.size() < unitVelocities.size())
                twists.resize(unitVelocities.size());
            for (std::size_t c = 0; c < unitVelocities.size(); ++c)
            {
                linkTwists(model, q, frames, unitVelocities[c], twists[c]);
                fastestPointSpeeds(twists[c], checker_->getLinkRadii(), fastest, c > 0);
            }
        }
        result.monitored = true;
        result.peoplePresent = result.peoplePresent || obstacle.human;
        const SeparationParameters &p = asObject ? object : parameters_;
        checker_->linkProximities(q, snapshot, k, cap, proximities);
        const double measured = obstacle.linearVelocity.norm();
        const double obstacleSpeed =
            asObject ? measured + obstacle.angularVelocity.norm() * obstacle.boundingRadius() + prediction.marginRate
                     : parameters_.effectiveHumanSpeed(obstacle.isMoving() ? std::optional<double>(measured)
                                                                           : std::nullopt);
        const double age = std::max(0.0, time - obstacle.stamp);
        for (const collision::LinkProximity &near : proximities)
        {
            if (near.distance >= cap)
                continue;
            const auto l = static_cast<std::size_t>(near.link);
            // v1 toward this obstacle: the velocity of the link's material point nearest to it, along the direction
            // to the obstacle's nearest point (0 when it moves away), the largest over the velocities. Without a
            // direction (touching, points that coincide, or no points) the fastest point counts. It cannot exceed
            // the fastest point's speed but for rounding: capped by it.
            double toward = fastest[l];
            const Eigen::Vector3d direction = near.onObstacle - near.onLink;
            if (rule == RobotSpeedRule::TOWARD_OBSTACLE && near.hasPoints && direction.norm() > 1e-9)
            {
                toward = 0.0;
                for (std::size_t c = 0; c < unitVelocities.size(); ++c)
                {
                    const Eigen::Vector3d pointVelocity =
                        twists[c].linear[l] + twists[c].angular[l].cross(near.onLink - frames[l].translation());
                    toward = std::max(toward, speedToward(pointVelocity, direction));
                }
                toward = std::min(fastest[l], toward);
            }
            const double separation = std::max(0.0, near.distance - obstacleSpeed * age);
            // The stop must begin before S_p is reached: the next assessment and the reaction come first. The limit
            // keeps that margin at full speed, so that a robot moving at the limit never has to stop. Within that
            // time the nearest points may change (another part of the link may come nearest, the link may turn
            // toward the obstacle), so the margin takes the fastest point's speed, which bounds how fast any
            // distance can shrink; the speed toward the obstacle enters S_r and S_s only (docs/safety.md).
            const double reaction = period_ + reactionTime_;
            const double limit = maxSpeedScaling(p, std::max(0.0, separation - (obstacleSpeed + fastest[l]) * reaction),
                                                 obstacleSpeed, toward, reactionTime_, unitStoppingTime, stopped);
            const double required = protectiveSeparationDistance(p, obstacleSpeed, scaling * toward, reactionTime_,
                                                                 scaling * unitStoppingTime,
                                                                 0.5 * scaling * toward * scaling * unitStoppingTime);
            const double closing = (obstacleSpeed + scaling * fastest[l]) * reaction;
            result.separation = std::min(result.separation, separation);
            result.violated = result.violated || separation < required;
            result.mustStop = result.mustStop || separation < required + closing;
            if (result.link < 0 || limit < result.speedScaling)
            {
                result.speedScaling = limit;
                result.required = required;
                result.obstacle = obstacle.id;
                result.link = near.link;
            }
        }
    }
    return result;
}
}  // namespace ompl_replan::safety
