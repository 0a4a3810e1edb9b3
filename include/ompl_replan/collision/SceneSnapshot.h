// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_SCENE_SNAPSHOT_
#define OMPL_REPLAN_COLLISION_SCENE_SNAPSHOT_

#include "ompl_replan/robot/Geometry.h"

#include <Eigen/Geometry>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ompl_replan::collision
{
namespace detail
{
/** The FCL side of a snapshot (collision objects, broadphase tree, flat bounds); defined in the library only,
    so that users of this header do not compile FCL. */
struct SnapshotData;
}  // namespace detail

/** \brief How the motion of obstacles is extrapolated: constant velocity from the time of the last pose, over a
    bounded horizon, inside a margin that grows with the prediction time (docs/moving_world.md).

    At a time \e dt after its stamp a moving obstacle is predicted at pose(stamp) moved by its linear velocity and
    turned by its angular velocity for min(dt, horizon) (beyond the horizon it is taken to stay where the horizon
    leaves it), and grown by margin + marginRate x min(dt, horizon). The margin rate is the error of the velocity
    the prediction allows for: an obstacle that changes its velocity by less than marginRate is inside the
    prediction. Obstacles without velocity are not predicted (their margin is 0). */
struct PredictionOptions
{
    /** Longest extrapolation (s, > 0). */
    double horizon{2.0};
    /** Margin (m, >= 0) every moving obstacle is grown by, at zero prediction time. */
    double margin{0.0};
    /** Growth of the margin (m per second of prediction, >= 0). */
    double marginRate{0.2};

    /** \brief The margin \e dt seconds after the stamp (dt clamped to [0, horizon]). */
    double marginAt(double dt) const;
    /** \brief Throws ompl_replan::Exception naming \e context and the field for a value out of its range. */
    void validate(const std::string &context) const;
};

/** \brief An obstacle of the scene: a shape (centred on its frame) placed at \e pose in the world frame, which
    is the robot's base frame, at time \e stamp, moving with the given velocities.

    Times are seconds on the clock of the manager that reads the scene (manager::ReplanManager::getTime(); in a
    simulated episode the world's update time). An obstacle is moving when either velocity is non-zero; only moving
    obstacles are predicted (PredictionOptions). */
struct Obstacle
{
    std::string id;
    robot::Shape shape;
    Eigen::Isometry3d pose{Eigen::Isometry3d::Identity()};
    /** Velocity of the shape's frame origin (m/s, world frame). */
    Eigen::Vector3d linearVelocity{Eigen::Vector3d::Zero()};
    /** Angular velocity about the shape's frame origin (rad/s, world frame). */
    Eigen::Vector3d angularVelocity{Eigen::Vector3d::Zero()};
    /** When the obstacle was at \e pose (s). */
    double stamp{0.0};
    /** A person: speed and separation monitoring (docs/safety.md) applies to it. */
    bool human{false};

    /** \brief Whether either velocity is non-zero. */
    bool isMoving() const
    {
        return linearVelocity.squaredNorm() > 0.0 || angularVelocity.squaredNorm() > 0.0;
    }
    /** \brief The pose extrapolated at constant velocity to time \e t, at most \e horizon past the stamp (the
        pose itself for t <= stamp or for an obstacle that does not move). */
    Eigen::Isometry3d poseAt(double t, double horizon) const;
    /** \brief Largest distance from the frame origin to a point of the shape (m). */
    double boundingRadius() const;
};

class SceneSnapshot;
using SceneSnapshotPtr = std::shared_ptr<const SceneSnapshot>;

/** \brief An immutable picture of the scene at one revision: the obstacles (sorted by id), their FCL collision
    objects and a broadphase structure over them. Built once, never modified afterwards, so any number of
    threads may query it at the same time. Shared as std::shared_ptr<const SceneSnapshot>; whoever holds one
    keeps it alive while the scene moves on. */
class SceneSnapshot
{
public:
    using Clock = std::chrono::steady_clock;

    /** \brief Builds a snapshot from a list of obstacles (for tests, tools and scenes kept elsewhere). Throws
        ompl_replan::Exception naming the obstacle for a duplicate or empty id, a bad size or a non-rigid or
        non-finite pose. */
    static SceneSnapshotPtr create(std::vector<Obstacle> obstacles, std::uint64_t revision = 0,
                                   Clock::time_point timestamp = Clock::now(),
                                   const PredictionOptions &prediction = {});
    /** \brief A snapshot without obstacles. */
    static SceneSnapshotPtr empty(std::uint64_t revision = 0);

    ~SceneSnapshot();
    SceneSnapshot(const SceneSnapshot &) = delete;
    SceneSnapshot &operator=(const SceneSnapshot &) = delete;

    /** \brief The scene revision this snapshot shows (Scene bumps it on every change). */
    std::uint64_t getRevision() const
    {
        return revision_;
    }
    /** \brief When the scene reached this revision (the time of the change, not of the snapshot's build). */
    Clock::time_point getTimestamp() const
    {
        return timestamp_;
    }
    /** \brief The obstacles, sorted by id. */
    const std::vector<Obstacle> &getObstacles() const
    {
        return obstacles_;
    }
    std::size_t getNumObstacles() const
    {
        return obstacles_.size();
    }
    /** \brief The obstacle with this id, or nullptr. */
    const Obstacle *findObstacle(const std::string &id) const;
    /** \brief Whether any obstacle moves (Obstacle::isMoving()). */
    bool hasMovingObstacles() const
    {
        return numMoving_ > 0;
    }
    /** \brief Whether any obstacle is a person (Obstacle::human). */
    bool hasPeople() const
    {
        return numPeople_ > 0;
    }
    /** \brief How obstacle motion is extrapolated (the scene's options when the snapshot was taken): obstacle k
        is predicted at time t at getObstacles()[k].poseAt(t, getPrediction().horizon), within
        getPrediction().marginAt(t - stamp) when it moves. */
    const PredictionOptions &getPrediction() const
    {
        return prediction_;
    }
    /** \brief The FCL data, for the collision layer's own use (an incomplete type outside the library). */
    const detail::SnapshotData &getData() const
    {
        return *data_;
    }

private:
    friend class Scene;
    friend class PredictedScene;
    SceneSnapshot(std::uint64_t revision, Clock::time_point timestamp, const PredictionOptions &prediction,
                  std::unique_ptr<detail::SnapshotData> data);

    std::uint64_t revision_;
    Clock::time_point timestamp_;
    PredictionOptions prediction_;
    std::vector<Obstacle> obstacles_;
    std::size_t numMoving_{0};
    std::size_t numPeople_{0};
    std::unique_ptr<const detail::SnapshotData> data_;
};
}  // namespace ompl_replan::collision

#endif
