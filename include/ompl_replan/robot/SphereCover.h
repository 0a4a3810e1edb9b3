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
/** \brief Spheres per link in the finer cover (RobotModelOptions::fineSpheresPerLink) by default. */
constexpr unsigned int DEFAULT_FINE_SPHERES_PER_LINK = 32;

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
      box diagonal. Behind sampled pieces, medial points are found by the shrinking-ball method (Ma, Bae, Choi,
      Rusinkiewicz, 2012): the centre of the largest ball tangent to the surface there that holds no other sample,
      with that ball's radius. A greedy set cover then takes balls centred at medial points, each its inscribed
      radius plus a common slack (what it may stick out beyond the surface), the one holding the most uncovered
      area first; bisection on the slack finds the smallest for which \e count balls suffice. Last, every piece
      goes to one of the chosen balls and each radius becomes the farthest vertex of its pieces, so every piece
      (a convex triangle) lies wholly in its ball whatever the sampling missed.

    Deterministic: the same shape and count give the same spheres (no random numbers, fixed iteration counts).
    Throws ompl_replan::Exception when \e count is 0 or the shape is invalid (Shape::validate). */
std::vector<Ball> coverShape(const Shape &shape, unsigned int count);

/** \brief A ball that holds every ball of \e balls (an approximately smallest one). Throws ompl_replan::Exception
    for an empty list. */
Ball enclosingBall(const std::vector<Ball> &balls);
}  // namespace ompl_replan::robot

#endif
