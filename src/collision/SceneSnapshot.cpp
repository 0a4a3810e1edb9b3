// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/SceneSnapshot.h"

#include "SnapshotData.h"
#include "ompl_replan/Exception.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <limits>
#include <set>
#include <utility>

namespace ompl_replan::collision
{
namespace detail
{
using Mesh = fcl::BVHModel<fcl::OBBRSSd>;

GeometryPtr makeGeometry(const robot::Shape &shape, const std::string &context)
{
    GeometryPtr geometry;
    switch (shape.type)
    {
        case robot::ShapeType::SPHERE:
            geometry = std::make_shared<fcl::Sphered>(shape.radius);
            break;
        case robot::ShapeType::BOX:
            geometry = std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
            break;
        case robot::ShapeType::CYLINDER:
            geometry = std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
            break;
        case robot::ShapeType::CAPSULE:
            geometry = std::make_shared<fcl::Capsuled>(shape.radius, shape.length);
            break;
        case robot::ShapeType::MESH:
        {
            if (!shape.mesh || shape.mesh->triangles.empty())
                throw Exception(context + ": the mesh has no triangles");
            const auto &mesh = *shape.mesh;
            const int numVertices = static_cast<int>(mesh.vertices.size());
            std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
            std::vector<fcl::Triangle> triangles;
            triangles.reserve(mesh.triangles.size());
            for (const auto &t : mesh.triangles)
            {
                for (int i : t)
                    if (i < 0 || i >= numVertices)
                        throw Exception(context + ": mesh " + (mesh.source.empty() ? "" : "'" + mesh.source + "' ") +
                                        "has a triangle with vertex index " + std::to_string(i) + " (" +
                                        std::to_string(numVertices) + " vertices)");
                triangles.emplace_back(t[0], t[1], t[2]);
            }
            auto model = std::make_shared<Mesh>();
            model->beginModel(static_cast<int>(triangles.size()), numVertices);
            model->addSubModel(vertices, triangles);
            model->endModel();
            geometry = model;
            break;
        }
    }
    if (!geometry)
        throw Exception(context + ": unknown shape type");
    geometry->computeLocalAABB();
    return geometry;
}

void validatePose(const Eigen::Isometry3d &pose, const std::string &context)
{
    if (!pose.matrix().allFinite())
        throw Exception(context + ": the pose has a non-finite (NaN or infinite) entry");
    const Eigen::Matrix3d r = pose.linear();
    const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality > 1e-6 || r.determinant() < 0.0)
        throw Exception(context + ": the pose is not a rigid transform (its rotation is not orthonormal)");
    if (!pose.matrix().row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)))
        throw Exception(context + ": the pose is not a rigid transform (last row is not 0 0 0 1)");
}

void validateMotion(const Obstacle &obstacle, const std::string &context)
{
    if (!obstacle.linearVelocity.allFinite())
        throw Exception(context + ": the linear velocity has a non-finite (NaN or infinite) entry");
    if (!obstacle.angularVelocity.allFinite())
        throw Exception(context + ": the angular velocity has a non-finite (NaN or infinite) entry");
    if (!std::isfinite(obstacle.stamp))
        throw Exception(context + ": the stamp is not finite");
}

double shapeRadius(const robot::Shape &shape)
{
    switch (shape.type)
    {
        case robot::ShapeType::SPHERE:
            return shape.radius;
        case robot::ShapeType::BOX:
            return 0.5 * shape.size.norm();
        case robot::ShapeType::CYLINDER:
            return std::hypot(shape.radius, 0.5 * shape.length);
        case robot::ShapeType::CAPSULE:
            return shape.radius + 0.5 * shape.length;
        case robot::ShapeType::MESH:
        {
            double r = 0.0;
            if (shape.mesh)
                for (const auto &v : shape.mesh->vertices)
                    r = std::max(r, v.norm());
            return r;
        }
    }
    return 0.0;
}

std::shared_ptr<const ObstacleEntry> ObstacleEntry::create(Obstacle obstacle, GeometryPtr geometry,
                                                           const VelocityEstimate &estimate)
{
    auto entry = std::make_shared<ObstacleEntry>();
    entry->obstacle = std::move(obstacle);
    entry->estimate = estimate;
    entry->geometry = std::move(geometry);
    const Eigen::Isometry3d &pose = entry->obstacle.pose;
    // The constructor writes the geometry's local AABB: fine here, the geometry is still private to this entry.
    entry->object = std::make_unique<fcl::CollisionObjectd>(entry->geometry, pose);
    entry->object->setUserData(entry.get());
    const robot::Shape &shape = entry->obstacle.shape;
    if (shape.type == robot::ShapeType::MESH)
    {
        Box box{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
        for (const auto &v : shape.mesh->vertices)
        {
            const Eigen::Vector3d p = pose * v;
            box.lo = box.lo.cwiseMin(p);
            box.hi = box.hi.cwiseMax(p);
        }
        entry->bounds = box;
        entry->sphereCenter = 0.5 * (box.lo + box.hi);
        entry->sphereRadius = 0.0;
        for (const auto &v : shape.mesh->vertices)
            entry->sphereRadius = std::max(entry->sphereRadius, (pose * v - entry->sphereCenter).norm());
    }
    else
    {
        const Eigen::AlignedBox3d local = shape.localBounds();
        entry->bounds = transformBox(local.center(), 0.5 * local.sizes(), pose);
        entry->sphereCenter = pose.translation();
        entry->sphereRadius = shapeRadius(shape);
    }
    FilterShape &f = entry->filter;
    Eigen::Isometry3d placement = pose;
    switch (shape.type)
    {
        case robot::ShapeType::SPHERE:
            f.kind = FilterShape::SPHERE;
            f.radius = shape.radius;
            break;
        case robot::ShapeType::BOX:
            f.kind = FilterShape::BOX;
            for (int k = 0; k < 3; ++k)
                f.half[k] = 0.5 * shape.size[k];
            break;
        case robot::ShapeType::CYLINDER:
        case robot::ShapeType::CAPSULE:
            f.kind = shape.type == robot::ShapeType::CYLINDER ? FilterShape::CYLINDER : FilterShape::CAPSULE;
            f.radius = shape.radius;
            f.half[2] = 0.5 * shape.length;
            break;
        case robot::ShapeType::MESH:
        {
            // The root of the mesh's OBBRSS tree holds every triangle.
            const fcl::OBBd &obb = static_cast<const Mesh &>(*entry->geometry).getBV(0).bv.obb;
            f.kind = FilterShape::BOX;
            Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
            local.linear() = obb.axis;
            local.translation() = obb.To;
            placement = pose * local;
            for (int k = 0; k < 3; ++k)
                f.half[k] = obb.extent[k];
            break;
        }
    }
    for (int k = 0; k < 3; ++k)
    {
        f.center[k] = placement.translation()[k];
        for (int j = 0; j < 3; ++j)
            f.axes[k][j] = placement.linear()(j, k);
    }
    return entry;
}

GeometryPtr ObstacleEntry::copyGeometry(const ObstacleEntry &source)
{
    if (source.obstacle.shape.type == robot::ShapeType::MESH)
    {
        // Copying the BVH only reads the source (which other threads may be reading too); no rebuild.
        return std::make_shared<Mesh>(static_cast<const Mesh &>(*source.geometry));
    }
    return makeGeometry(source.obstacle.shape, "obstacle '" + source.obstacle.id + "'");
}

SnapshotData::SnapshotData(std::vector<ObstacleEntryConstPtr> sortedEntries) : entries(std::move(sortedEntries))
{
    bounds.reserve(entries.size());
    std::vector<fcl::CollisionObjectd *> objects;
    objects.reserve(entries.size());
    for (const auto &e : entries)
    {
        bounds.push_back(e->bounds);
        // The manager stores non-const pointers but only reads the objects (their AABBs, set at construction).
        objects.push_back(const_cast<fcl::CollisionObjectd *>(e->object.get()));
    }
    // The sphere filter's arrays; the padding lies infinitely far away.
    paddedCount = (entries.size() + OBSTACLE_PADDING - 1) / OBSTACLE_PADDING * OBSTACLE_PADDING;
    constexpr double far = std::numeric_limits<double>::infinity();
    for (auto *v : {&ballX, &ballY, &ballZ, &boxLo[0], &boxLo[1], &boxLo[2], &boxHi[0], &boxHi[1], &boxHi[2]})
        v->assign(paddedCount, far);
    ballR.assign(paddedCount, 0.0);
    filters.assign(paddedCount, nullptr);
    for (std::size_t i = 0; i < entries.size(); ++i)
    {
        const ObstacleEntry &e = *entries[i];
        filters[i] = &e.filter;
        ballX[i] = e.sphereCenter.x();
        ballY[i] = e.sphereCenter.y();
        ballZ[i] = e.sphereCenter.z();
        ballR[i] = e.sphereRadius;
        for (int k = 0; k < 3; ++k)
        {
            boxLo[k][i] = e.bounds.lo[k];
            boxHi[k][i] = e.bounds.hi[k];
        }
    }
    // Only large snapshots are searched through the tree: small ones (the per-instant snapshots of the in-time check
    // among them) do without building it.
    useTree = entries.size() > TREE_THRESHOLD;
    if (!useTree)
        return;
    manager.registerObjects(objects);
    manager.setup();
}

SnapshotData::~SnapshotData() = default;

namespace
{
std::vector<ObstacleEntryConstPtr> makeEntries(std::vector<Obstacle> obstacles)
{
    std::vector<ObstacleEntryConstPtr> entries;
    entries.reserve(obstacles.size());
    std::set<std::string> ids;
    for (auto &o : obstacles)
    {
        if (o.id.empty())
            throw Exception("SceneSnapshot: an obstacle needs a non-empty id");
        const std::string context = "obstacle '" + o.id + "'";
        if (!ids.insert(o.id).second)
            throw Exception("SceneSnapshot: duplicate obstacle id '" + o.id + "'");
        o.shape.validate(context);
        validatePose(o.pose, context);
        validateMotion(o, context);
        GeometryPtr geometry = makeGeometry(o.shape, context);
        entries.push_back(ObstacleEntry::create(std::move(o), std::move(geometry)));
    }
    std::sort(entries.begin(), entries.end(),
              [](const ObstacleEntryConstPtr &a, const ObstacleEntryConstPtr &b)
              { return a->obstacle.id < b->obstacle.id; });
    return entries;
}
}  // namespace
}  // namespace detail

double PredictionOptions::marginAt(double dt) const
{
    return margin + marginRate * std::clamp(dt, 0.0, horizon);
}

void PredictionOptions::validate(const std::string &context) const
{
    if (!std::isfinite(horizon) || horizon <= 0.0)
        throw Exception(context + ": prediction horizon must be finite and > 0 s (got " + std::to_string(horizon) +
                        ")");
    if (!std::isfinite(margin) || margin < 0.0)
        throw Exception(context + ": prediction margin must be finite and >= 0 m (got " + std::to_string(margin) + ")");
    if (!std::isfinite(marginRate) || marginRate < 0.0)
        throw Exception(context + ": prediction margin rate must be finite and >= 0 m/s (got " +
                        std::to_string(marginRate) + ")");
}

Eigen::Isometry3d Obstacle::poseAt(double t, double horizon) const
{
    const double dt = std::clamp(t - stamp, 0.0, horizon);
    if (dt <= 0.0 || !isMoving())
        return pose;
    Eigen::Isometry3d predicted = pose;
    predicted.translation() += dt * linearVelocity;
    const double angle = dt * angularVelocity.norm();
    if (angle > 0.0)
        predicted.linear() = Eigen::AngleAxisd(angle, angularVelocity.normalized()).toRotationMatrix() * pose.linear();
    return predicted;
}

double Obstacle::boundingRadius() const
{
    return detail::shapeRadius(shape);
}

SceneSnapshot::SceneSnapshot(std::uint64_t revision, Clock::time_point timestamp, const PredictionOptions &prediction,
                             std::unique_ptr<detail::SnapshotData> data)
  : revision_(revision), timestamp_(timestamp), prediction_(prediction)
{
    obstacles_.reserve(data->entries.size());
    for (const auto &e : data->entries)
    {
        obstacles_.push_back(e->obstacle);
        numMoving_ += e->obstacle.isMoving() ? 1 : 0;
        numPeople_ += e->obstacle.human ? 1 : 0;
    }
    data_ = std::move(data);
}

SceneSnapshot::~SceneSnapshot() = default;

SceneSnapshotPtr SceneSnapshot::create(std::vector<Obstacle> obstacles, std::uint64_t revision,
                                       Clock::time_point timestamp, const PredictionOptions &prediction)
{
    prediction.validate("SceneSnapshot");
    auto data = std::make_unique<detail::SnapshotData>(detail::makeEntries(std::move(obstacles)));
    return SceneSnapshotPtr(new SceneSnapshot(revision, timestamp, prediction, std::move(data)));
}

SceneSnapshotPtr SceneSnapshot::empty(std::uint64_t revision)
{
    return create({}, revision);
}

const Obstacle *SceneSnapshot::findObstacle(const std::string &id) const
{
    auto it = std::lower_bound(obstacles_.begin(), obstacles_.end(), id,
                               [](const Obstacle &o, const std::string &key) { return o.id < key; });
    return it != obstacles_.end() && it->id == id ? &*it : nullptr;
}
}  // namespace ompl_replan::collision
