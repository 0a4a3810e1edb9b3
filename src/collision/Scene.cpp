// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/collision/Scene.h"

#include "SnapshotData.h"
#include "ompl_replan/Exception.h"

#include <cmath>
#include <utility>

namespace ompl_replan::collision
{
void VelocityEstimation::validate(const std::string &context) const
{
    auto check = [&](double value, bool ok, const char *name, const char *range)
    {
        if (!std::isfinite(value) || !ok)
            throw Exception(context + ": velocity estimation " + name + " must be " + range + " (got " +
                            std::to_string(value) + ")");
    };
    check(timeConstant, timeConstant >= 0.0, "timeConstant", "finite and >= 0 s");
    check(minSpeed, minSpeed >= 0.0, "minSpeed", "finite and >= 0 m/s");
    check(minAngularSpeed, minAngularSpeed >= 0.0, "minAngularSpeed", "finite and >= 0 rad/s");
    check(maxGap, maxGap > 0.0, "maxGap", "finite and > 0 s");
}

namespace
{
const SceneOptions &validated(const SceneOptions &options)
{
    options.prediction.validate("Scene");
    options.estimation.validate("Scene");
    return options;
}

/** The filter step of VelocityEstimation for the pose change \e from -> \e to over \e dt > 0. */
detail::VelocityEstimate estimate(const VelocityEstimation &options, const detail::VelocityEstimate &previous,
                                  const Eigen::Isometry3d &from, const Eigen::Isometry3d &to, double dt)
{
    detail::VelocityEstimate next;
    next.timed = true;
    if (!previous.timed || dt > options.maxGap)
        return next;
    const Eigen::Vector3d linear = (to.translation() - from.translation()) / dt;
    const Eigen::AngleAxisd turn(to.linear() * from.linear().transpose());
    const Eigen::Vector3d angular = turn.axis() * (turn.angle() / dt);
    const double gain = options.timeConstant > 0.0 ? 1.0 - std::exp(-dt / options.timeConstant) : 1.0;
    next.linear = previous.linear + gain * (linear - previous.linear);
    next.angular = previous.angular + gain * (angular - previous.angular);
    return next;
}

/** \e obstacle at \e pose, seen at \e stamp. */
Obstacle movedTo(const Obstacle &obstacle, const Eigen::Isometry3d &pose, double stamp)
{
    Obstacle moved = obstacle;
    moved.pose = pose;
    moved.stamp = stamp;
    return moved;
}

/** \e v, or zero when its norm is below \e floor. */
Eigen::Vector3d deadband(const Eigen::Vector3d &v, double floor)
{
    return v.norm() < floor ? Eigen::Vector3d::Zero() : v;
}
}  // namespace

Scene::Scene(const SceneOptions &options) : options_(validated(options)), changed_(SceneSnapshot::Clock::now())
{
}

Scene::~Scene() = default;

void Scene::reject(const std::string &message) const
{
    rejected_.fetch_add(1, std::memory_order_relaxed);
    throw Exception(message);
}

void Scene::addObstacle(const std::string &id, const robot::Shape &shape, const Eigen::Isometry3d &pose)
{
    Obstacle obstacle;
    obstacle.id = id;
    obstacle.shape = shape;
    obstacle.pose = pose;
    add(std::move(obstacle));
}

void Scene::addObstacle(const Obstacle &obstacle)
{
    add(obstacle);
}

void Scene::add(Obstacle obstacle)
{
    if (obstacle.id.empty())
        reject("Scene: an obstacle needs a non-empty id");
    const std::string id = obstacle.id;
    const std::string context = "Scene: obstacle '" + id + "'";
    detail::GeometryPtr geometry;
    try
    {
        obstacle.shape.validate(context);
        detail::validatePose(obstacle.pose, context);
        detail::validateMotion(obstacle, context);
        geometry = detail::makeGeometry(obstacle.shape, context);
    }
    catch (const Exception &e)
    {
        reject(e.what());
    }
    detail::VelocityEstimate given{obstacle.linearVelocity, obstacle.angularVelocity, obstacle.isMoving()};
    // Built outside the lock: a mesh BVH can take milliseconds.
    auto entry = detail::ObstacleEntry::create(std::move(obstacle), std::move(geometry), given);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (entries_.count(id) == 0)
        {
            entries_.emplace(id, std::move(entry));
            changed_ = SceneSnapshot::Clock::now();
            revision_.fetch_add(1, std::memory_order_acq_rel);
            return;
        }
    }
    reject("Scene: duplicate obstacle id '" + id + "'");
}

void Scene::moveObstacle(const std::string &id, const Eigen::Isometry3d &pose)
{
    replace(id,
            [&](const detail::ObstacleEntry &old)
            {
                Obstacle moved = movedTo(old.obstacle, pose, old.obstacle.stamp);
                moved.linearVelocity.setZero();
                moved.angularVelocity.setZero();
                return std::make_pair(moved, detail::VelocityEstimate{});
            });
}

void Scene::moveObstacle(const std::string &id, const Eigen::Isometry3d &pose, double stamp)
{
    replace(
        id,
        [&](const detail::ObstacleEntry &old)
        {
            Obstacle moved = movedTo(old.obstacle, pose, stamp);
            const double dt = stamp - old.obstacle.stamp;
            // The same stamp again: a corrected pose, no new information on the motion.
            const detail::VelocityEstimate next =
                dt > 0.0 ? estimate(options_.estimation, old.estimate, old.obstacle.pose, pose, dt)
                         : detail::VelocityEstimate{old.estimate.linear, old.estimate.angular, true};
            moved.linearVelocity = deadband(next.linear, options_.estimation.minSpeed);
            moved.angularVelocity = deadband(next.angular, options_.estimation.minAngularSpeed);
            return std::make_pair(moved, next);
        },
        true);
}

void Scene::moveObstacle(const std::string &id, const Eigen::Isometry3d &pose, double stamp,
                         const Eigen::Vector3d &linearVelocity, const Eigen::Vector3d &angularVelocity)
{
    replace(
        id,
        [&](const detail::ObstacleEntry &old)
        {
            Obstacle moved = movedTo(old.obstacle, pose, stamp);
            moved.linearVelocity = linearVelocity;
            moved.angularVelocity = angularVelocity;
            return std::make_pair(moved, detail::VelocityEstimate{linearVelocity, angularVelocity, true});
        },
        true);
}

template <typename Update>
void Scene::replace(const std::string &id, const Update &make, bool timed)
{
    const std::string context = "Scene: obstacle '" + id + "'";
    // Built outside the lock from the entry it replaces; if another thread replaced that entry meanwhile, the update
    // is built again on the newer one (an estimate must go on from the pose it differs from).
    for (bool first = true;; first = false)
    {
        std::shared_ptr<const detail::ObstacleEntry> old;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = entries_.find(id);
            if (it != entries_.end())
                old = it->second;
        }
        if (!old)
            reject(first ? "Scene: cannot move unknown obstacle '" + id + "'"
                         : "Scene: cannot move obstacle '" + id + "': it was removed meanwhile");
        auto [moved, estimate] = make(*old);
        try
        {
            detail::validatePose(moved.pose, context);
            detail::validateMotion(moved, context);
        }
        catch (const Exception &e)
        {
            reject(e.what());
        }
        if (timed && moved.stamp < old->obstacle.stamp)
            reject(context + ": stamp " + std::to_string(moved.stamp) + " s is older than the obstacle's (" +
                   std::to_string(old->obstacle.stamp) + " s); timestamped updates must not go back in time");
        // A new entry with its own geometry: snapshots holding the old one keep reading it undisturbed.
        detail::GeometryPtr geometry = detail::ObstacleEntry::copyGeometry(*old);
        auto entry = detail::ObstacleEntry::create(std::move(moved), std::move(geometry), estimate);
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = entries_.find(id);
        if (it != entries_.end() && it->second == old)
        {
            it->second = std::move(entry);
            changed_ = SceneSnapshot::Clock::now();
            revision_.fetch_add(1, std::memory_order_acq_rel);
            return;
        }
    }
}

void Scene::removeObstacle(const std::string &id)
{
    std::shared_ptr<const detail::ObstacleEntry> removed;  // released outside the lock
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = entries_.find(id);
        if (it != entries_.end())
        {
            removed = std::move(it->second);
            entries_.erase(it);
            changed_ = SceneSnapshot::Clock::now();
            revision_.fetch_add(1, std::memory_order_acq_rel);
            return;
        }
    }
    reject("Scene: cannot remove unknown obstacle '" + id + "'");
}

void Scene::clear()
{
    std::map<std::string, std::shared_ptr<const detail::ObstacleEntry>> removed;
    std::lock_guard<std::mutex> lock(mutex_);
    removed.swap(entries_);
    changed_ = SceneSnapshot::Clock::now();
    revision_.fetch_add(1, std::memory_order_acq_rel);
}

bool Scene::hasObstacle(const std::string &id) const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.count(id) != 0;
}

std::optional<Obstacle> Scene::getObstacle(const std::string &id) const
{
    std::shared_ptr<const detail::ObstacleEntry> entry;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = entries_.find(id);
        if (it == entries_.end())
            return std::nullopt;
        entry = it->second;
    }
    return entry->obstacle;
}

std::size_t Scene::getNumObstacles() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
}

SceneSnapshotPtr Scene::snapshot() const
{
    std::vector<detail::ObstacleEntryConstPtr> entries;
    std::uint64_t revision;
    SceneSnapshot::Clock::time_point changed;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        revision = revision_.load(std::memory_order_relaxed);
        if (cached_ && cached_->getRevision() == revision)
            return cached_;
        entries.reserve(entries_.size());
        for (const auto &kv : entries_)
            entries.push_back(kv.second);
        changed = changed_;
    }
    // The broadphase is built without the lock; updates go on meanwhile and make a later revision.
    auto data = std::make_unique<detail::SnapshotData>(std::move(entries));
    SceneSnapshotPtr built(new SceneSnapshot(revision, changed, options_.prediction, std::move(data)));
    std::lock_guard<std::mutex> lock(mutex_);
    if (cached_ && cached_->getRevision() == revision)
        return cached_;  // another thread built the same revision first: hand out one object per revision
    if (!cached_ || cached_->getRevision() < revision)
        cached_ = built;
    return built;
}
}  // namespace ompl_replan::collision
