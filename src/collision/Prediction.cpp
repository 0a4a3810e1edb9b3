// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/Prediction.h"

#include "SnapshotData.h"
#include "ompl_replan/Exception.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ompl_replan::collision
{
namespace
{
/** A capsule of radius \e radius from \e a to \e b (a sphere when they coincide). */
robot::Shape capsuleBetween(const Eigen::Vector3d &a, const Eigen::Vector3d &b, double radius, Eigen::Isometry3d &pose)
{
    const Eigen::Vector3d d = b - a;
    pose = Eigen::Isometry3d::Identity();
    pose.translation() = 0.5 * (a + b);
    const double length = d.norm();
    if (length < 1e-9)
        return robot::Shape::sphere(radius);
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
    return robot::Shape::capsule(radius, length);
}
}  // namespace

Obstacle sweptObstacle(const Obstacle &obstacle, double from, double to, const PredictionOptions &prediction)
{
    if (!obstacle.isMoving())
        return obstacle;
    to = std::max(from, to);
    const Eigen::Isometry3d first = obstacle.poseAt(from, prediction.horizon);
    const Eigen::Isometry3d last = obstacle.poseAt(to, prediction.horizon);
    const double margin = prediction.marginAt(to - obstacle.stamp);
    const double displacement = (last.translation() - first.translation()).norm();
    const double radius = obstacle.boundingRadius();

    Obstacle cover = obstacle;
    cover.linearVelocity.setZero();
    cover.angularVelocity.setZero();
    cover.stamp = from;
    if (displacement > radius)
    {
        cover.shape = capsuleBetween(first.translation(), last.translation(), radius + margin, cover.pose);
        return cover;
    }
    // A short sweep keeps the shape (a sphere stays a sphere, which the checker tests against meshes in closed form;
    // FCL fits a bounding volume around a capsule for every mesh test).
    const bool round = obstacle.shape.type == robot::ShapeType::SPHERE;
    const double turn = round ? 0.0 : Eigen::AngleAxisd(last.linear() * first.linear().transpose()).angle();
    cover.pose = obstacle.poseAt(0.5 * (from + to), prediction.horizon);
    cover.shape = obstacle.shape.padded(0.5 * displacement + 0.5 * turn * radius + margin);
    return cover;
}

PredictedScene::PredictedScene(SceneSnapshotPtr snapshot, double start, double slab, double horizon)
  : snapshot_(std::move(snapshot)), start_(start), slab_(slab), numSlabs_(1)
{
    if (!snapshot_)
        throw Exception("PredictedScene: the snapshot is null");
    if (!std::isfinite(start))
        throw Exception("PredictedScene: the start time must be finite");
    if (!std::isfinite(slab) || slab <= 0.0)
        throw Exception("PredictedScene: the slab must be finite and > 0 s (got " + std::to_string(slab) + ")");
    if (!std::isfinite(horizon) || horizon <= 0.0)
        throw Exception("PredictedScene: the horizon must be finite and > 0 s (got " + std::to_string(horizon) + ")");
    if (isTimed())
        numSlabs_ = static_cast<std::size_t>(std::max(1.0, std::ceil(horizon / slab - 1e-9)));
    slabs_ = std::make_unique<Slab[]>(numSlabs_);
}

PredictedScene::~PredictedScene() = default;

std::size_t PredictedScene::slabAt(double t) const
{
    if (numSlabs_ == 1 || !(t > start_))
        return 0;
    const double k = (t - start_) / slab_;  // may be +inf: the robot stays there for good
    return k >= static_cast<double>(numSlabs_ - 1) ? numSlabs_ - 1 : static_cast<std::size_t>(k);
}

const SceneSnapshot &PredictedScene::slab(std::size_t k) const
{
    if (!isTimed())
        return *snapshot_;
    Slab &s = slabs_[std::min(k, numSlabs_ - 1)];
    std::call_once(s.built,
                   [&]
                   {
                       const double from = start_ + static_cast<double>(k) * slab_;
                       const auto &source = snapshot_->getData().entries;
                       std::vector<detail::ObstacleEntryConstPtr> entries;
                       entries.reserve(source.size());
                       for (const auto &entry : source)
                       {
                           if (!entry->obstacle.isMoving())
                           {
                               entries.push_back(entry);
                               continue;
                           }
                           Obstacle cover =
                               sweptObstacle(entry->obstacle, from, from + slab_, snapshot_->getPrediction());
                           detail::GeometryPtr geometry = detail::makeGeometry(cover.shape, cover.id);
                           entries.push_back(detail::ObstacleEntry::create(std::move(cover), std::move(geometry)));
                       }
                       auto data = std::make_unique<detail::SnapshotData>(std::move(entries));
                       s.snapshot.reset(new SceneSnapshot(snapshot_->getRevision(), snapshot_->getTimestamp(),
                                                          snapshot_->getPrediction(), std::move(data)));
                   });
    return *s.snapshot;
}
}  // namespace ompl_replan::collision
