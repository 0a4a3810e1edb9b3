// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_ROBOT_SPHERE_COVER_
#define OMPL_REPLAN_ROBOT_SPHERE_COVER_

#include "ompl_replan/robot/Geometry.h"

#include <Eigen/Core>

#include <vector>

namespace ompl_replan::robot
{
/** \brief Spheres per link computed at load when RobotModelOptions::spheresPerLink is not given. */
constexpr unsigned int DEFAULT_SPHERES_PER_LINK = 8;

/** \brief A ball: centre and radius. */
struct Ball
{
    Eigen::Vector3d center{Eigen::Vector3d::Zero()};
    double radius{0.0};
};

/** \brief One sphere of a link's cover, in the link's frame. */
struct CollisionSphere
{
    Eigen::Vector3d center{Eigen::Vector3d::Zero()};
    double radius{0.0};
    /** Index of the collision element (in Link::collision) the sphere covers. */
    int element{0};
};

/** \brief At most \e count spheres (in the shape's frame) whose union contains the shape, by construction.

    What "contains" means follows FCL, whose tests the spheres stand in front of: primitives (sphere, box, cylinder,
    capsule) are solids and their whole volume is covered; meshes are surfaces and their whole surface is covered
    (every point of every triangle), which is what FCL's mesh tests see. So whatever touches none of the spheres
    touches none of the shape.

    - sphere: the sphere itself (one, whatever \e count).
    - capsule and cylinder: \e count spheres on the axis, evenly spaced, each of the smallest radius that covers its
      share; box: a grid of \e count cells or fewer (the one with the smallest cells), one sphere around each cell.
    - mesh: the triangles are cut (longest-edge bisection) until no edge is longer than 1/24 of the mesh's bounding
      box diagonal; the pieces are clustered by their centroids (k-means, area-weighted, farthest-point start);
      each cluster gets a sphere that holds every vertex of its pieces (centre from Badoiu-Clarkson's iteration,
      radius the largest vertex distance), so it holds the pieces, which are convex.

    Deterministic: the same shape and count give the same spheres (no random numbers, fixed iteration counts).
    Throws ompl_replan::Exception when \e count is 0 or the shape is invalid (Shape::validate). */
std::vector<Ball> coverShape(const Shape &shape, unsigned int count);

/** \brief A ball that holds every ball of \e balls (an approximately smallest one). Throws ompl_replan::Exception
    for an empty list. */
Ball enclosingBall(const std::vector<Ball> &balls);
}  // namespace ompl_replan::robot

#endif
