// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/robot/Geometry.h"

#include "ompl_replan/Exception.h"
#include "robot/RegularFile.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace ompl_replan::robot
{
namespace
{
bool positiveFinite(double v)
{
    return std::isfinite(v) && v > 0.0;
}

/** A shape given by a radius and a length (a cylinder or a capsule). */
Shape radiusLengthShape(ShapeType type, double radius, double length)
{
    Shape s;
    s.type = type;
    s.radius = radius;
    s.length = length;
    return s;
}
}  // namespace

Shape Shape::sphere(double radius)
{
    Shape s;
    s.type = ShapeType::SPHERE;
    s.radius = radius;
    return s;
}

Shape Shape::box(double x, double y, double z)
{
    Shape s;
    s.type = ShapeType::BOX;
    s.size = Eigen::Vector3d(x, y, z);
    return s;
}

Shape Shape::cylinder(double radius, double length)
{
    return radiusLengthShape(ShapeType::CYLINDER, radius, length);
}

Shape Shape::capsule(double radius, double length)
{
    return radiusLengthShape(ShapeType::CAPSULE, radius, length);
}

Shape Shape::fromMesh(std::shared_ptr<const TriangleMesh> mesh)
{
    Shape s;
    s.type = ShapeType::MESH;
    s.mesh = std::move(mesh);
    return s;
}

void Shape::validate(const std::string &context) const
{
    auto fail = [&](const std::string &what)
    { throw Exception(context + ": invalid " + toString(type) + ": " + what); };
    switch (type)
    {
        case ShapeType::SPHERE:
            if (!positiveFinite(radius))
                fail("radius must be positive and finite (got " + std::to_string(radius) + ")");
            break;
        case ShapeType::BOX:
            for (int i = 0; i < 3; ++i)
                if (!positiveFinite(size[i]))
                {
                    std::ostringstream os;
                    os << "sizes must be positive and finite (got " << size.transpose() << ")";
                    fail(os.str());
                }
            break;
        case ShapeType::CYLINDER:
        case ShapeType::CAPSULE:
            if (!positiveFinite(radius))
                fail("radius must be positive and finite (got " + std::to_string(radius) + ")");
            // A capsule of zero cylindrical length is a sphere, which is fine; a cylinder is not.
            if (!(std::isfinite(length) && (length > 0.0 || (type == ShapeType::CAPSULE && length == 0.0))))
                fail("length must be positive and finite (got " + std::to_string(length) + ")");
            break;
        case ShapeType::MESH:
            if (!mesh || mesh->triangles.empty())
                fail("the mesh has no triangles");
            for (const auto &v : mesh->vertices)
                if (!v.allFinite())
                    fail("mesh '" + mesh->source + "' has a non-finite vertex");
            for (const auto &t : mesh->triangles)
                for (int i : t)
                    if (i < 0 || static_cast<std::size_t>(i) >= mesh->vertices.size())
                        fail("mesh '" + mesh->source + "' has a triangle with an out-of-range vertex index");
            break;
    }
}

Eigen::AlignedBox3d Shape::localBounds() const
{
    switch (type)
    {
        case ShapeType::SPHERE:
            return {Eigen::Vector3d::Constant(-radius), Eigen::Vector3d::Constant(radius)};
        case ShapeType::BOX:
            return {-0.5 * size, 0.5 * size};
        case ShapeType::CYLINDER:
            return {Eigen::Vector3d(-radius, -radius, -0.5 * length), Eigen::Vector3d(radius, radius, 0.5 * length)};
        case ShapeType::CAPSULE:
        {
            const double h = 0.5 * length + radius;
            return {Eigen::Vector3d(-radius, -radius, -h), Eigen::Vector3d(radius, radius, h)};
        }
        case ShapeType::MESH:
        {
            Eigen::AlignedBox3d box;
            if (mesh)
                for (const auto &v : mesh->vertices)
                    box.extend(v);
            return box;
        }
    }
    return {};
}

Shape Shape::padded(double padding) const
{
    if (!std::isfinite(padding) || padding < 0.0)
        throw Exception("Shape::padded: the padding must be finite and non-negative (got " + std::to_string(padding) +
                        ")");
    if (padding == 0.0)
        return *this;
    Shape s = *this;
    switch (type)
    {
        case ShapeType::SPHERE:
        case ShapeType::CAPSULE:
            s.radius += padding;
            break;
        case ShapeType::CYLINDER:
            s.radius += padding;
            s.length += 2.0 * padding;
            break;
        case ShapeType::BOX:
            s.size.array() += 2.0 * padding;
            break;
        case ShapeType::MESH:
        {
            if (!mesh)
                throw Exception("Shape::padded: mesh shape without a mesh");
            const Eigen::AlignedBox3d box = localBounds();
            const Eigen::Vector3d centre = box.center();
            const Eigen::Vector3d half = 0.5 * box.sizes();
            Eigen::Vector3d scale = Eigen::Vector3d::Ones();
            for (int a = 0; a < 3; ++a)
                if (half[a] > 0.0)
                    scale[a] = (half[a] + padding) / half[a];
            auto grown = std::make_shared<TriangleMesh>(*mesh);
            for (auto &v : grown->vertices)
                v = centre + scale.cwiseProduct(v - centre);
            s.mesh = std::move(grown);
            break;
        }
    }
    return s;
}

/** The largest mesh file read (the Panda's largest is under 2 MiB). */
constexpr std::uintmax_t MAX_MESH_BYTES = std::uintmax_t{256} << 20;

std::shared_ptr<const TriangleMesh> loadMesh(const std::string &filename, const Eigen::Vector3d &scale)
{
    if (!scale.allFinite() || (scale.array() == 0.0).any())
        throw Exception("mesh '" + filename + "': scale must be finite and non-zero");
    requireRegularFile(filename, "mesh file", MAX_MESH_BYTES);
    if (!std::ifstream(filename))
        throw Exception("mesh file '" + filename + "' does not exist or cannot be read");

    Assimp::Importer importer;
    // Keep the mesh as written (no vertex welding that could move geometry), but triangulate polygons.
    const aiScene *scene =
        importer.ReadFile(filename, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode)
        throw Exception("mesh file '" + filename + "' is not a readable mesh: " + importer.GetErrorString());

    auto mesh = std::make_shared<TriangleMesh>();
    mesh->source = filename;
    // Walk the node hierarchy so sub-mesh transforms (used by DAE/OBJ exporters) are applied.
    std::function<void(const aiNode *, const aiMatrix4x4 &)> visit = [&](const aiNode *node, const aiMatrix4x4 &parent)
    {
        const aiMatrix4x4 transform = parent * node->mTransformation;
        for (unsigned int m = 0; m < node->mNumMeshes; ++m)
        {
            const aiMesh *am = scene->mMeshes[node->mMeshes[m]];
            const int offset = static_cast<int>(mesh->vertices.size());
            for (unsigned int v = 0; v < am->mNumVertices; ++v)
            {
                const aiVector3D p = transform * am->mVertices[v];
                mesh->vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
            }
            for (unsigned int f = 0; f < am->mNumFaces; ++f)
            {
                const aiFace &face = am->mFaces[f];
                if (face.mNumIndices != 3)
                    continue;  // points and lines carry no volume
                mesh->triangles.push_back({offset + static_cast<int>(face.mIndices[0]),
                                           offset + static_cast<int>(face.mIndices[1]),
                                           offset + static_cast<int>(face.mIndices[2])});
            }
        }
        for (unsigned int c = 0; c < node->mNumChildren; ++c)
            visit(node->mChildren[c], transform);
    };
    visit(scene->mRootNode, aiMatrix4x4());

    if (mesh->triangles.empty())
        throw Exception("mesh file '" + filename + "' holds no triangles");
    return mesh;
}
}  // namespace ompl_replan::robot
