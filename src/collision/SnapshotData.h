// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Internal to the collision layer: the FCL side of scenes and snapshots. Not installed.
#ifndef OMPL_REPLAN_COLLISION_SNAPSHOT_DATA_
#define OMPL_REPLAN_COLLISION_SNAPSHOT_DATA_

#include "SphereKernels.h"
#include "ompl_replan/collision/SceneSnapshot.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/collision_geometry.h>
#include <fcl/narrowphase/collision_object.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace ompl_replan::collision::detail
{
using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;
using TreeNode = fcl::detail::NodeBase<fcl::AABBd>;

/** An axis-aligned box in the world frame. */
struct Box
{
    Eigen::Vector3d lo;
    Eigen::Vector3d hi;
};

inline bool overlap(const Box &a, const Box &b)
{
    return a.lo.x() <= b.hi.x() && b.lo.x() <= a.hi.x() && a.lo.y() <= b.hi.y() && b.lo.y() <= a.hi.y() &&
           a.lo.z() <= b.hi.z() && b.lo.z() <= a.hi.z();
}

inline bool overlap(const Box &a, const fcl::AABBd &b)
{
    return a.lo.x() <= b.max_.x() && b.min_.x() <= a.hi.x() && a.lo.y() <= b.max_.y() && b.min_.y() <= a.hi.y() &&
           a.lo.z() <= b.max_.z() && b.min_.z() <= a.hi.z();
}

/** Euclidean distance between two boxes (0 when they overlap): a lower bound on the distance of their contents. */
inline double boxDistance(const Box &a, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi)
{
    const Eigen::Vector3d gap = (lo - a.hi).cwiseMax(a.lo - hi).cwiseMax(0.0);
    return gap.norm();
}

inline double boxDistance(const Box &a, const Box &b)
{
    return boxDistance(a, b.lo, b.hi);
}

inline double boxDistance(const Box &a, const fcl::AABBd &b)
{
    return boxDistance(a, b.min_, b.max_);
}

/** The world box around a local box (centre \e c, half extents \e h) posed at \e tf: exact for the box itself. */
inline Box transformBox(const Eigen::Vector3d &c, const Eigen::Vector3d &h, const Eigen::Isometry3d &tf)
{
    const Eigen::Vector3d center = tf * c;
    const Eigen::Vector3d half = tf.linear().cwiseAbs() * h;
    return {center - half, center + half};
}

/** FCL geometry for a shape (meshes as BVHModel<OBBRSS>), local AABB computed. \e context names the shape in
    errors (bad triangle indices). The shape must already be valid (Shape::validate). */
GeometryPtr makeGeometry(const robot::Shape &shape, const std::string &context);

/** Throws ompl_replan::Exception naming \e context when \e pose has a non-finite entry or is not a rigid
    transform (orthonormal rotation, determinant +1, last row 0 0 0 1). */
void validatePose(const Eigen::Isometry3d &pose, const std::string &context);

/** Throws ompl_replan::Exception naming \e context for a non-finite velocity or stamp. */
void validateMotion(const Obstacle &obstacle, const std::string &context);

/** Largest distance from the shape's frame origin to a point of the shape. */
double shapeRadius(const robot::Shape &shape);

/** One obstacle in FCL form. Immutable once created, and shared by every snapshot that holds the obstacle unmoved:
    the geometry and the collision object are only read after construction (never re-posed), so concurrent
    queries from any number of snapshots and threads are safe. A moved obstacle gets a new entry with its own copy
    of the geometry, because the CollisionObject constructor writes the geometry's local AABB. */
/** The velocity filter's state of an obstacle (Scene, VelocityEstimation): the unthresholded estimates, and whether
    the pose came with a stamp (an estimate can go on from it). */
struct VelocityEstimate
{
    Eigen::Vector3d linear{Eigen::Vector3d::Zero()};
    Eigen::Vector3d angular{Eigen::Vector3d::Zero()};
    bool timed{false};
};

struct ObstacleEntry
{
    Obstacle obstacle;
    VelocityEstimate estimate;
    GeometryPtr geometry;
    std::unique_ptr<fcl::CollisionObjectd> object;
    /** Tight world box (from the mesh vertices for meshes), tighter than FCL's for rotated shapes. */
    Box bounds;
    /** A sphere around the obstacle (world frame), for cheap distance lower bounds. */
    Eigen::Vector3d sphereCenter;
    double sphereRadius;
    /** What the checker's sphere filter tests robot spheres against: the shape itself, or for a mesh the world
        placement of its bounding volume tree's root box. */
    FilterShape filter;

    /** Builds an entry; the geometry must not be shared with anything else (see above). Validates nothing. */
    static std::shared_ptr<const ObstacleEntry> create(Obstacle obstacle, GeometryPtr geometry,
                                                       const VelocityEstimate &estimate = {});
    /** A private copy of \e source's geometry (a BVH copy for meshes, a fresh primitive otherwise). */
    static GeometryPtr copyGeometry(const ObstacleEntry &source);
};

using ObstacleEntryConstPtr = std::shared_ptr<const ObstacleEntry>;

/** Snapshots with more obstacles than this are pruned through the broadphase tree instead of a linear scan. */
constexpr std::size_t TREE_THRESHOLD = 24;

/** What a SceneSnapshot holds on the FCL side. Built once, frozen afterwards. */
struct SnapshotData
{
    explicit SnapshotData(std::vector<ObstacleEntryConstPtr> entries);
    ~SnapshotData();

    /** Sorted by id. */
    std::vector<ObstacleEntryConstPtr> entries;
    /** entries[i]->bounds, contiguous for the linear scan. */
    std::vector<Box> bounds;
    /** Broadphase over every entry's collision object; set up in the constructor and never modified after. */
    fcl::DynamicAABBTreeCollisionManagerd manager;
    bool useTree{false};
    /** The entries' bounding spheres and boxes for the sphere filter, structure of arrays, padded to a multiple of
        OBSTACLE_PADDING with entries that touch nothing. */
    std::vector<double> ballX, ballY, ballZ, ballR, boxLo[3], boxHi[3];
    /** entries[i]->filter, padded with null. */
    std::vector<const FilterShape *> filters;
    std::size_t paddedCount{0};

    SphereArrays balls() const
    {
        return {ballX.data(), ballY.data(), ballZ.data(), ballR.data()};
    }
    SceneArrays sceneArrays() const
    {
        return {balls(),
                {boxLo[0].data(), boxLo[1].data(), boxLo[2].data()},
                {boxHi[0].data(), boxHi[1].data(), boxHi[2].data()},
                paddedCount,
                filters.data()};
    }

    const TreeNode *root() const
    {
        return manager.getTree().getRoot();
    }
};

/** Entry of a tree leaf. */
inline const ObstacleEntry &leafEntry(const TreeNode &node)
{
    const auto *object = static_cast<const fcl::CollisionObjectd *>(node.data);
    return *static_cast<const ObstacleEntry *>(object->getUserData());
}
}  // namespace ompl_replan::collision::detail

#endif
