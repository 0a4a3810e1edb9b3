// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_ROBOT_GEOMETRY_
#define OMPL_REPLAN_ROBOT_GEOMETRY_

#include "ompl_replan/detail/EnumNames.h"

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace ompl_replan::robot
{
/** \brief A triangle mesh, already scaled, in the frame of the element that owns it. */
struct TriangleMesh
{
    std::vector<Eigen::Vector3d> vertices;
    std::vector<std::array<int, 3>> triangles;
    /** The file the mesh was read from (empty for meshes built in code); used in error messages. */
    std::string source;
};

enum class ShapeType
{
    SPHERE,
    BOX,
    CYLINDER,
    CAPSULE,
    MESH
};

constexpr const char *toString(ShapeType t)
{
    constexpr const char *names[] = {"sphere", "box", "cylinder", "capsule", "mesh"};
    return ompl_replan::detail::enumName<ShapeType::MESH>(t, names);
}

/** \brief A collision shape, centred on its frame, with FCL's conventions: box sizes are full side
    lengths; cylinders and capsules lie along local z and `length` is the cylindrical part only. */
struct Shape
{
    ShapeType type{ShapeType::SPHERE};
    double radius{0.0};
    double length{0.0};
    Eigen::Vector3d size{Eigen::Vector3d::Zero()};
    std::shared_ptr<const TriangleMesh> mesh;

    static Shape sphere(double radius);
    static Shape box(double x, double y, double z);
    static Shape cylinder(double radius, double length);
    static Shape capsule(double radius, double length);
    static Shape fromMesh(std::shared_ptr<const TriangleMesh> mesh);

    /** \brief Throws ompl_replan::Exception, naming \e context, for a zero, negative or non-finite size or an
        empty mesh. */
    void validate(const std::string &context) const;

    /** \brief A box that contains the shape, in the shape's frame. */
    Eigen::AlignedBox3d localBounds() const;

    /** \brief The shape grown by \e padding (m): the one definition of a padded shape, used for the planning
        inflation (collision::inflatedSnapshot()) and for perception padding (tools::SimulatedWorld).

        Spheres and capsules gain \e padding in radius (exactly the set of points within \e padding of the
        original); cylinders gain \e padding in radius and 2 x \e padding in length, boxes 2 x \e padding on every
        side (both contain every point within \e padding of the original, with the corners and rims filled in).

        A mesh is scaled about the centre \e c of its bounding box, along each axis by (h + \e padding) / h where h
        is the box's half extent on that axis (an axis where the mesh is flat, h = 0, is left as it is). What this
        guarantees: the padded mesh's bounding box is the original's grown by \e padding on every side (on every
        axis where it is not flat); an axis-aligned box mesh becomes exactly the padded box, so it contains every
        point within \e padding of the original; a mesh that is star-shaped about \e c (for instance convex and
        centrally symmetric) contains the original. What it does not guarantee: that every point within
        \e padding of the mesh is covered, even for a convex mesh, since a face moves outwards by \e padding
        times its distance from \e c over the half extent (a sphere mesh's faces between vertices by a little less
        than \e padding, the long sides of a thin rod lying diagonally in its box by much less); nor, for a mesh
        that is not star-shaped about \e c (a concave mesh, or a convex one that does not contain \e c such as a
        corner tetrahedron), that the original is contained at all. The mesh is copied; the source name is kept.

        \e padding 0 returns the shape unchanged. Throws ompl_replan::Exception for a negative or non-finite
        \e padding, or a mesh shape without a mesh. */
    Shape padded(double padding) const;
};

/** \brief A shape placed in a link's frame (URDF `<collision>` origin). */
struct CollisionElement
{
    Shape shape;
    Eigen::Isometry3d origin{Eigen::Isometry3d::Identity()};
};

/** \brief Reads a mesh file (STL, and whatever else assimp reads: OBJ, DAE, PLY...) and scales it.
    Throws ompl_replan::Exception naming the file when it is missing, unreadable or holds no triangles. */
std::shared_ptr<const TriangleMesh> loadMesh(const std::string &filename,
                                             const Eigen::Vector3d &scale = Eigen::Vector3d::Ones());
}  // namespace ompl_replan::robot

#endif
