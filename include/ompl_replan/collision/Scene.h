// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_SCENE_
#define OMPL_REPLAN_COLLISION_SCENE_

#include "ompl_replan/collision/SceneSnapshot.h"

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace ompl_replan::collision
{
namespace detail
{
struct ObstacleEntry;
}

/** \brief How Scene estimates the velocity of an obstacle from timestamped poses (Scene::moveObstacle() with a
    stamp and no velocity).

    Each update gives a finite difference (position change over stamp change; for the orientation, the rotation
    vector of the change over the stamp change), which an exponential filter with time constant \e timeConstant
    smooths: v += (1 - exp(-dt / timeConstant)) (difference - v). Perception noise of amplitude n on updates dt apart
    gives a velocity noise of about n / dt x sqrt(dt / (2 timeConstant)); the price is a lag of about timeConstant
    behind a change of velocity. The obstacle is given the filtered velocity, set to zero below \e minSpeed
    (resp. \e minAngularSpeed) so that a still obstacle seen through noise stays still; the filter itself keeps the
    small value. The estimate starts again from zero after an update without a stamp or a gap longer than
    \e maxGap (the obstacle was out of sight). */
struct VelocityEstimation
{
    /** Smoothing time constant (s, >= 0; 0: the last finite difference alone). */
    double timeConstant{0.05};
    /** Filtered speeds below this are published as 0 (m/s, >= 0). */
    double minSpeed{0.02};
    /** Filtered angular speeds below this are published as 0 (rad/s, >= 0). */
    double minAngularSpeed{0.05};
    /** Updates further apart than this restart the estimate (s, > 0). */
    double maxGap{0.5};

    /** \brief Throws ompl_replan::Exception naming \e context and the field for a value out of its range. */
    void validate(const std::string &context) const;
};

/** \brief Options of a Scene: how it estimates velocities, and how its snapshots predict motion. */
struct SceneOptions
{
    /** Copied into every snapshot (SceneSnapshot::getPrediction()). */
    PredictionOptions prediction;
    /** For pose updates that come without a velocity. */
    VelocityEstimation estimation;
};

/** \brief The live world: obstacles with string ids, added, moved and removed from any thread (perception, a
    simulator, a test). Every successful change bumps the revision by one. snapshot() hands out an immutable
    SceneSnapshot of the current revision (the same object while the revision does not change).

    Every method is thread-safe. Geometry is converted to FCL outside the lock, which is held only to copy or
    swap small data (an entry pointer, the list of entry pointers). A rejected update (bad input) throws
    ompl_replan::Exception naming the obstacle, changes nothing and is counted in rejectedUpdates(). */
class Scene
{
public:
    /** \brief An empty scene. Throws ompl_replan::Exception for options out of range. */
    explicit Scene(const SceneOptions &options = {});
    ~Scene();
    Scene(const Scene &) = delete;
    Scene &operator=(const Scene &) = delete;

    /** \brief Adds an obstacle. Throws for an empty or duplicate id, a bad shape (Shape::validate) or a
        non-finite or non-rigid pose. */
    void addObstacle(const std::string &id, const robot::Shape &shape, const Eigen::Isometry3d &pose);
    /** \brief Adds an obstacle with its velocities, stamp and person flag as given. Throws as above, and for a
        non-finite velocity or stamp. */
    void addObstacle(const Obstacle &obstacle);
    /** \brief Moves an obstacle to a new pose, without a time: its motion is unknown from now on (velocities 0,
        the stamp kept; the velocity estimate restarts). Throws for an unknown id or a bad pose. */
    void moveObstacle(const std::string &id, const Eigen::Isometry3d &pose);
    /** \brief The obstacle was at \e pose at time \e stamp; its velocities are estimated from its successive
        timestamped poses (VelocityEstimation). Throws for an unknown id, a bad pose, or a stamp that is not finite
        or older than the obstacle's. */
    void moveObstacle(const std::string &id, const Eigen::Isometry3d &pose, double stamp);
    /** \brief The obstacle was at \e pose at time \e stamp, moving with the given velocities (m/s, rad/s, world
        frame; from a tracker, a simulator). Throws as above, and for a non-finite velocity. */
    void moveObstacle(const std::string &id, const Eigen::Isometry3d &pose, double stamp,
                      const Eigen::Vector3d &linearVelocity, const Eigen::Vector3d &angularVelocity);
    /** \brief Removes an obstacle. Throws for an unknown id. */
    void removeObstacle(const std::string &id);
    /** \brief Removes every obstacle (one revision bump, even for an empty scene). */
    void clear();

    bool hasObstacle(const std::string &id) const;
    /** \brief A copy of the obstacle, if there is one with this id. */
    std::optional<Obstacle> getObstacle(const std::string &id) const;
    std::size_t getNumObstacles() const;

    /** \brief The current revision: 0 for a new scene, +1 per successful change. */
    std::uint64_t getRevision() const
    {
        return revision_.load(std::memory_order_acquire);
    }
    /** \brief Number of updates rejected for bad input since construction. */
    std::uint64_t rejectedUpdates() const
    {
        return rejected_.load(std::memory_order_relaxed);
    }

    /** \brief The snapshot of the current revision. Cached: while the revision is unchanged every call returns
        the same object. Building one (after a change) costs O(n log n) for n obstacles and happens in the
        calling thread, without holding the lock. */
    SceneSnapshotPtr snapshot() const;

    const SceneOptions &getOptions() const
    {
        return options_;
    }

private:
    [[noreturn]] void reject(const std::string &message) const;
    void add(Obstacle obstacle);
    /** Replaces the entry of \e id by the obstacle and velocity estimate \e make(old entry) returns (the shape kept,
        a fresh geometry copy); \e timed updates may not go back in time. */
    template <typename Update>
    void replace(const std::string &id, const Update &make, bool timed = false);

    const SceneOptions options_;
    mutable std::mutex mutex_;
    std::map<std::string, std::shared_ptr<const detail::ObstacleEntry>> entries_;
    std::atomic<std::uint64_t> revision_{0};
    SceneSnapshot::Clock::time_point changed_;
    mutable std::atomic<std::uint64_t> rejected_{0};
    mutable SceneSnapshotPtr cached_;
};
}  // namespace ompl_replan::collision

#endif
