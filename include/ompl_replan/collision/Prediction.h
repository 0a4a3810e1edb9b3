// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_PREDICTION_
#define OMPL_REPLAN_COLLISION_PREDICTION_

#include "ompl_replan/collision/SceneSnapshot.h"

#include <memory>
#include <mutex>

namespace ompl_replan::collision
{
/** \brief A static obstacle that contains every pose \e obstacle is predicted at (Obstacle::poseAt())
    over the times [\e from, \e to], grown by its prediction margin at \e to.

    A shape whose displacement over the window is shorter than its bounding radius R becomes the shape padded
    (robot::Shape::padded()) by half the displacement plus R x half the turn (in rad; none for a sphere) plus the
    margin, at the pose of the window's middle (a sphere stays a sphere); a longer sweep becomes a capsule of radius
    R + margin along the displacement. The result has the obstacle's id, stamp and person flag, the
    stamp moved to \e from, and no velocity (it is a cover, not a prediction). An obstacle that does not move is
    returned as it is. */
Obstacle sweptObstacle(const Obstacle &obstacle, double from, double to, const PredictionOptions &prediction);

/** \brief The scene as it will be over a window of time, for checking a timed motion: for each instant, a
    snapshot with the static obstacles as they are and every moving obstacle by the sweptObstacle() of the slab
    of time holding that instant.

    Slab k covers [start + k slab, start + (k + 1) slab] for k < ceil(horizon / slab); instants before the start
    use the first slab, instants past the last slab the last one (beyond the horizon an obstacle is taken to stay
    where the horizon leaves it, within its margin there). A snapshot without moving obstacles answers itself for
    every instant, at no cost. Slab snapshots are built on first use (shared, thread-safe); static obstacles are
    shared with the snapshot, not copied. */
class PredictedScene
{
public:
    /** \brief Throws ompl_replan::Exception for a null snapshot, a non-finite start or a slab or horizon that is
        not finite and positive. */
    PredictedScene(SceneSnapshotPtr snapshot, double start, double slab, double horizon);
    ~PredictedScene();
    PredictedScene(const PredictedScene &) = delete;
    PredictedScene &operator=(const PredictedScene &) = delete;

    /** \brief The snapshot this prediction is made from. */
    const SceneSnapshotPtr &getSnapshot() const
    {
        return snapshot_;
    }
    double getStart() const
    {
        return start_;
    }
    double getSlab() const
    {
        return slab_;
    }
    /** \brief The number of slabs (1 when nothing moves). */
    std::size_t getNumSlabs() const
    {
        return numSlabs_;
    }
    /** \brief Whether the snapshot has moving obstacles (otherwise at() is the snapshot itself). */
    bool isTimed() const
    {
        return snapshot_->hasMovingObstacles();
    }
    /** \brief The slab holding time \e t (clamped to the slabs). */
    std::size_t slabAt(double t) const;
    /** \brief The snapshot to check a state the robot has at time \e t against. */
    const SceneSnapshot &at(double t) const
    {
        return slab(slabAt(t));
    }
    /** \brief The snapshot of slab \e k (< getNumSlabs()). */
    const SceneSnapshot &slab(std::size_t k) const;

private:
    struct Slab
    {
        std::once_flag built;
        SceneSnapshotPtr snapshot;
    };
    SceneSnapshotPtr snapshot_;
    double start_;
    double slab_;
    std::size_t numSlabs_;
    std::unique_ptr<Slab[]> slabs_;
};
}  // namespace ompl_replan::collision

#endif
