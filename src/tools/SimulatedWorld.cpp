// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/SimulatedWorld.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/manager/ReplanManager.h"
#include "ompl_replan/trajectory/Path.h"
#include "tools/ObstacleMotion.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <set>

namespace ompl_replan::tools
{
namespace
{
/** Times closer than this (s) are the same instant (so that t - delay lands on the update made delay ago). */
constexpr double TIME_TOLERANCE = 1e-9;

/** Radius of the sphere around the shape's frame that holds the shape. */
double boundingRadius(const robot::Shape &shape)
{
    const auto box = shape.localBounds();
    return std::max(box.min().norm(), box.max().norm());
}

Eigen::Isometry3d makePose(const Eigen::Matrix3d &rotation, const Eigen::Vector3d &position)
{
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation;
    pose.translation() = position;
    return pose;
}

struct PoseSample
{
    double time;
    Eigen::Vector3d position;
    /** The motion law's velocity at \e time. */
    Eigen::Vector3d velocity;
};

collision::Obstacle makeObstacle(const std::string &id, const robot::Shape &shape, const Eigen::Isometry3d &pose,
                                 double stamp, const Eigen::Vector3d &velocity, bool human)
{
    return {id, shape, pose, velocity, Eigen::Vector3d::Zero(), stamp, human};
}

/** One dynamic obstacle: its motion, its state in both scenes and the history of its true positions. */
struct Entry
{
    std::string id;
    robot::Shape shape;
    /** The shape with the perception padding. */
    robot::Shape perceivedShape;
    Eigen::Matrix3d orientation{Eigen::Matrix3d::Identity()};
    bool human{false};
    double appearTime{0.0};
    /** Null for a spawn that has not happened. */
    std::unique_ptr<detail::Motion> motion;
    bool present{false};
    /** Present at time 0: the perceived scene shows it from the start. */
    bool fromStart{false};
    double appearedAt{0.0};
    Eigen::Vector3d truePosition{Eigen::Vector3d::Zero()};
    Eigen::Vector3d trueVelocity{Eigen::Vector3d::Zero()};
    bool truePublished{false};
    Eigen::Vector3d truePublishedPosition{Eigen::Vector3d::Zero()};
    Eigen::Vector3d truePublishedVelocity{Eigen::Vector3d::Zero()};
    std::deque<PoseSample> history;
    bool perceivedPresent{false};
    Eigen::Vector3d perceivedPosition{Eigen::Vector3d::Zero()};
    Eigen::Vector3d perceivedVelocity{Eigen::Vector3d::Zero()};
    double perceivedStamp{0.0};
    /** ESTIMATED: the perceived scene's estimate of this obstacle is not zero (so an obstacle that stopped is
        published until the estimate has come down). */
    bool perceivedMoving{false};
    /** Draws the perception noise of this obstacle. */
    std::mt19937_64 noise;
};

/** The schedule of a SPAWN_ON_PATH spec. */
struct SpawnSchedule
{
    std::size_t spec{0};
    /** Index into the entries of the first spawn of this spec (the spawns are consecutive entries). */
    std::size_t firstEntry{0};
    std::size_t next{0};
    std::mt19937_64 rng;
};
}  // namespace

class SimulatedWorld::Impl
{
public:
    Impl(robot::RobotModelConstPtr robot, std::vector<collision::Obstacle> staticObstacles,
         std::vector<DynamicObstacleSpec> specs, const SimulatedWorldOptions &options);

    void update(double t);

    robot::RobotModelConstPtr robot_;
    std::vector<DynamicObstacleSpec> specs_;
    SimulatedWorldOptions options_;
    std::shared_ptr<collision::Scene> trueScene_;
    std::shared_ptr<collision::Scene> perceivedScene_;
    collision::FCLStateValidityCheckerPtr checker_;
    std::vector<Entry> entries_;
    std::vector<SpawnSchedule> schedules_;
    PathSource pathSource_;
    ConfigurationSource configurationSource_;
    ConfigurationSource velocitySource_;
    SpawnCallback spawnCallback_;
    std::vector<SpawnEvent> spawns_;
    std::size_t skipped_{0};
    std::size_t present_{0};
    double time_{0.0};
    bool initialised_{false};

private:
    void spawn(SpawnSchedule &schedule, double t);
    bool touchesRobot(const robot::Shape &shape, const Eigen::Isometry3d &pose,
                      const std::vector<Eigen::VectorXd> &configurations) const;
    /** The smallest distance from the obstacle to the robot at \e configurations (0 when touching). */
    double clearance(const robot::Shape &shape, const Eigen::Isometry3d &pose,
                     const std::vector<Eigen::VectorXd> &configurations) const;
    Eigen::Vector3d toolTip(const Eigen::VectorXd &q) const
    {
        return robot_->computeLinkTransform(q, robot_->getTipLink()).translation();
    }
    void publish(double t);
};

SimulatedWorld::Impl::Impl(robot::RobotModelConstPtr robot, std::vector<collision::Obstacle> staticObstacles,
                           std::vector<DynamicObstacleSpec> specs, const SimulatedWorldOptions &options)
  : robot_(std::move(robot))
  , specs_(std::move(specs))
  , options_(options)
  , trueScene_(std::make_shared<collision::Scene>())
  , perceivedScene_(std::make_shared<collision::Scene>(options.perceivedScene))
{
    if (!robot_)
        throw Exception("SimulatedWorld: no robot model");
    if (!std::isfinite(options_.perceptionDelay) || options_.perceptionDelay < 0.0)
        throw Exception("SimulatedWorld: the perception delay must be finite and non-negative (got " +
                        std::to_string(options_.perceptionDelay) + ")");
    if (!std::isfinite(options_.perceptionPadding) || options_.perceptionPadding < 0.0)
        throw Exception("SimulatedWorld: the perception padding must be finite and non-negative (got " +
                        std::to_string(options_.perceptionPadding) + ")");
    if (!std::isfinite(options_.positionNoise) || options_.positionNoise < 0.0)
        throw Exception("SimulatedWorld: the position noise must be finite and non-negative (got " +
                        std::to_string(options_.positionNoise) + ")");
    if (toString(options_.velocities) == std::string("unknown"))
        throw Exception("SimulatedWorld: unknown velocity source " +
                        std::to_string(static_cast<int>(options_.velocities)));
    if (options_.maxAttempts == 0)
        throw Exception("SimulatedWorld: maxAttempts must be at least 1");
    for (const auto &q : options_.keepFree)
        robot_->checkConfiguration(q, "SimulatedWorld: configuration to keep free");

    std::set<std::string> ids;
    for (const auto &o : staticObstacles)
    {
        trueScene_->addObstacle(o);
        perceivedScene_->addObstacle(o);
        ids.insert(o.id);
    }
    collision::SpaceInformationOptions siOptions;
    siOptions.checker.selfCollision = false;
    checker_ = collision::makeSpaceInformation(robot_, nullptr, siOptions).checker;

    for (std::size_t i = 0; i < specs_.size(); ++i)
    {
        const DynamicObstacleSpec &spec = specs_[i];
        spec.validate("SimulatedWorld: dynamic obstacle " + std::to_string(i));
        const std::string base = spec.id.empty() ? std::string(toString(spec.motion)) + std::to_string(i) : spec.id;
        auto addEntry = [&](const std::string &id) -> Entry &
        {
            if (!ids.insert(id).second)
                throw Exception("SimulatedWorld: dynamic obstacle " + std::to_string(i) + ": the id '" + id +
                                "' is already used");
            Entry e;
            e.id = id;
            e.shape = spec.shape;
            e.perceivedShape = spec.shape.padded(options_.perceptionPadding);
            e.orientation = spec.orientation;
            e.human = spec.human;
            e.appearTime = spec.appearTime;
            // A stream of its own, apart from the motions' (item ~i: no spec index reaches it).
            e.noise.seed(detail::deriveSeed(options_.seed, ~static_cast<std::uint64_t>(i), entries_.size()));
            entries_.push_back(std::move(e));
            return entries_.back();
        };
        switch (spec.motion)
        {
            case MotionType::SPAWN_ON_PATH:
            {
                SpawnSchedule schedule;
                schedule.spec = i;
                schedule.firstEntry = entries_.size();
                schedule.rng.seed(detail::deriveSeed(options_.seed, i, 0));
                for (std::size_t k = 0; k < spec.spawnTimes.size(); ++k)
                    addEntry(base + "_" + std::to_string(k)).appearTime = spec.spawnTimes[k];
                schedules_.push_back(std::move(schedule));
                break;
            }
            case MotionType::LINEAR:
                addEntry(base).motion =
                    std::make_unique<detail::LinearMotion>(spec.from, spec.to, spec.speed, spec.startTime, spec.bounce);
                break;
            case MotionType::WAYPOINTS:
                addEntry(base).motion = std::make_unique<detail::WaypointMotion>(
                    spec.points, spec.speed, spec.startTime, spec.loop, spec.pauses);
                break;
            case MotionType::RANDOM_WALK:
            {
                std::mt19937_64 rng(detail::deriveSeed(options_.seed, i, 0));
                std::uniform_real_distribution<double> unit(0.0, 1.0);
                for (std::size_t k = 0; k < spec.count; ++k)
                {
                    Entry &e = addEntry(base + "_" + std::to_string(k));
                    Eigen::Vector3d start;
                    bool found = false;
                    for (unsigned int attempt = 0; attempt < options_.maxAttempts && !found; ++attempt)
                    {
                        for (int a = 0; a < 3; ++a)
                            start[a] = spec.region.min()[a] + unit(rng) * (spec.region.max()[a] - spec.region.min()[a]);
                        found = !touchesRobot(e.perceivedShape, makePose(spec.orientation, start), options_.keepFree);
                    }
                    if (!found)
                        throw Exception("SimulatedWorld: random walk '" + base + "': no initial position in its " +
                                        "region keeps the robot's start and goal free after " +
                                        std::to_string(options_.maxAttempts) + " draws");
                    e.motion = std::make_unique<detail::WalkMotion>(start, spec.appearTime, spec.speed, spec.region,
                                                                    spec.directionChangeInterval,
                                                                    detail::deriveSeed(options_.seed, i, k + 1));
                }
                break;
            }
        }
    }
    update(0.0);
}

bool SimulatedWorld::Impl::touchesRobot(const robot::Shape &shape, const Eigen::Isometry3d &pose,
                                        const std::vector<Eigen::VectorXd> &configurations) const
{
    if (configurations.empty())
        return false;
    const auto snapshot = collision::SceneSnapshot::create({collision::Obstacle{"candidate", shape, pose}});
    for (const auto &q : configurations)
        if (!checker_->check(q, *snapshot).contacts.empty())
            return true;
    return false;
}

double SimulatedWorld::Impl::clearance(const robot::Shape &shape, const Eigen::Isometry3d &pose,
                                       const std::vector<Eigen::VectorXd> &configurations) const
{
    const auto snapshot = collision::SceneSnapshot::create({collision::Obstacle{"candidate", shape, pose}});
    double d = std::numeric_limits<double>::infinity();
    for (const auto &q : configurations)
        d = std::min(d, checker_->clearance(q, *snapshot));
    return d;
}

void SimulatedWorld::Impl::spawn(SpawnSchedule &schedule, double t)
{
    const DynamicObstacleSpec &spec = specs_[schedule.spec];
    Entry &entry = entries_[schedule.firstEntry + schedule.next];
    ++schedule.next;
    if (!pathSource_ || !configurationSource_)
        throw Exception("SimulatedWorld: obstacle '" + entry.id +
                        "' is due to spawn on the robot's path but no robot source is set (attach() a manager)");
    const std::vector<Eigen::VectorXd> waypoints = pathSource_();
    const Eigen::VectorXd q = configurationSource_();
    robot_->checkConfiguration(q, "SimulatedWorld: the robot's configuration");
    if (waypoints.empty())
    {
        ++skipped_;
        return;
    }
    const trajectory::Path path(waypoints);
    if (path.dimension() != robot_->getDimension())
        throw Exception("SimulatedWorld: the robot's path has dimension " + std::to_string(path.dimension()) +
                        " but robot '" + robot_->getName() + "' has " + std::to_string(robot_->getDimension()) +
                        " joints");
    const double s0 = path.project(q).abscissa;
    const double remaining = path.length() - s0;
    if (remaining <= trajectory::Path::DUPLICATE_TOLERANCE)
    {
        ++skipped_;
        return;
    }
    const double minDistance = spec.minDistance < 0.0 ? 2.0 * boundingRadius(spec.shape) : spec.minDistance;
    const double minClearance = spec.minClearance < 0.0 ? boundingRadius(spec.shape) : spec.minClearance;
    // Stopping time and distance along the path when braking at the joints' acceleration limits.
    double stopping = 0.0;
    double stoppingTime = 0.0;
    if (velocitySource_)
    {
        const Eigen::VectorXd qd = velocitySource_();
        robot_->checkConfiguration(qd, "SimulatedWorld: the robot's velocity");
        const Eigen::VectorXd amax = robot_->getAccelerationLimits();
        stoppingTime = (qd.cwiseAbs().array() / amax.array()).maxCoeff();
        stopping = 0.5 * qd.norm() * stoppingTime;
    }
    const double sMin = s0 + spec.stoppingDistanceFactor * stopping;
    // The states the robot passes through while it brakes: the obstacle must touch none of them, however far along
    // the path its centre is (an obstacle reaches back along the path by its size, and a path can bend back).
    std::vector<Eigen::VectorXd> braking;
    const double brakingEnd = std::min(sMin, path.length());
    if (brakingEnd > s0)
    {
        constexpr double BRAKING_STEP = 0.01;  // joint-space units: 1 cm for a point robot, 0.01 rad for an arm
        constexpr int MAX_BRAKING_STATES = 200;
        const int steps =
            std::clamp(static_cast<int>(std::ceil((brakingEnd - s0) / BRAKING_STEP)), 1, MAX_BRAKING_STATES);
        for (int k = 1; k <= steps; ++k)
            braking.push_back(path.pointAt(s0 + (brakingEnd - s0) * k / steps));
    }
    const Eigen::Vector3d here = toolTip(q);
    const Eigen::Vector3d atGoal = toolTip(path.back());
    const std::vector<Eigen::VectorXd> keepFree{q, path.back()};
    const bool moving = spec.speed > 0.0;
    // A moving obstacle may head for the robot as soon as it appears: while the robot sees it (the perception delay)
    // and brakes, it covers speed x that time. It must appear beyond that reach, or no robot could have stopped.
    const robot::Shape reach =
        moving ? entry.perceivedShape.padded(spec.speed * (options_.perceptionDelay + stoppingTime))
               : entry.perceivedShape;
    std::uniform_real_distribution<double> fraction(spec.pathFractionMin, spec.pathFractionMax);
    for (unsigned int attempt = 0; attempt < options_.maxAttempts; ++attempt)
    {
        const double s = s0 + fraction(schedule.rng) * remaining;
        if (s < sMin)
            continue;
        const Eigen::VectorXd qs = path.pointAt(s);
        const Eigen::Vector3d p = toolTip(qs);
        if ((p - here).norm() < minDistance || (p - atGoal).norm() < minDistance)
            continue;
        if (moving && !spec.region.isEmpty() && !spec.region.contains(p))
            continue;
        // Not within reach of any link now or while the robot brakes (it could not avoid it), not on the goal
        // configuration.
        const Eigen::Isometry3d pose = makePose(spec.orientation, p);
        if (touchesRobot(entry.perceivedShape, pose, keepFree) || clearance(reach, pose, {q}) < minClearance ||
            touchesRobot(reach, pose, braking))
            continue;
        if (moving)
            entry.motion =
                std::make_unique<detail::WalkMotion>(p, t, spec.speed, spec.region, spec.directionChangeInterval,
                                                     detail::deriveSeed(options_.seed, schedule.spec, schedule.next));
        else
            entry.motion = std::make_unique<detail::LinearMotion>(p, p, 1.0, 0.0, false);
        entry.appearTime = t;
        SpawnEvent event{t, entry.id, p, qs};
        spawns_.push_back(event);
        if (spawnCallback_)
            spawnCallback_(event);
        return;
    }
    ++skipped_;
}

void SimulatedWorld::Impl::update(double t)
{
    if (!std::isfinite(t))
        throw Exception("SimulatedWorld: update time is not finite");
    if (initialised_ && t < time_)
        throw Exception("SimulatedWorld: update(" + std::to_string(t) + ") goes back in time (last update at " +
                        std::to_string(time_) + ")");
    if (initialised_ && t == time_)
        return;
    for (auto &schedule : schedules_)
    {
        const auto &times = specs_[schedule.spec].spawnTimes;
        while (schedule.next < times.size() && times[schedule.next] <= t + TIME_TOLERANCE)
            spawn(schedule, t);
    }
    for (auto &e : entries_)
    {
        if (!e.motion || (!e.present && e.appearTime > t + TIME_TOLERANCE))
            continue;
        e.truePosition = e.motion->positionAt(t);
        e.trueVelocity = e.motion->velocityAt(t);
        if (!e.present)
        {
            e.present = true;
            e.appearedAt = t;
            e.fromStart = t <= 0.0;
            ++present_;
        }
        e.history.push_back({t, e.truePosition, e.trueVelocity});
    }
    time_ = t;
    initialised_ = true;
    publish(t);
}

void SimulatedWorld::Impl::publish(double t)
{
    const double seen = t - options_.perceptionDelay;
    const VelocitySource source = options_.velocities;
    const Eigen::Vector3d still = Eigen::Vector3d::Zero();
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (auto &e : entries_)
    {
        if (!e.present)
            continue;
        // The truth: where it is at t and how it moves then.
        const Eigen::Isometry3d truePose = makePose(e.orientation, e.truePosition);
        if (!e.truePublished)
            trueScene_->addObstacle(makeObstacle(e.id, e.shape, truePose, t, e.trueVelocity, e.human));
        else if (e.truePosition != e.truePublishedPosition || e.trueVelocity != e.truePublishedVelocity || e.human)
            trueScene_->moveObstacle(e.id, truePose, t, e.trueVelocity, still);
        e.truePublished = true;
        e.truePublishedPosition = e.truePosition;
        e.truePublishedVelocity = e.trueVelocity;

        // What the perceived scene shows: the true position at t - delay, stamped with that time.
        bool visible = true;
        Eigen::Vector3d position, velocity;
        double stamp = seen;
        if (seen + TIME_TOLERANCE < e.appearedAt)
        {
            visible = e.fromStart;
            position = e.history.front().position;
            velocity = e.history.front().velocity;
            stamp = e.appearedAt;  // the pose of time 0
        }
        else
        {
            // Drop samples no later lookup needs (lookups only move forward): keep the last one at or before seen.
            while (e.history.size() >= 2 && e.history[1].time <= seen + TIME_TOLERANCE)
                e.history.pop_front();
            const PoseSample &a = e.history.front();
            position = a.position;
            velocity = a.velocity;
            if (e.history.size() >= 2 && seen > a.time + TIME_TOLERANCE)
            {
                const PoseSample &b = e.history[1];
                const double u = std::clamp((seen - a.time) / (b.time - a.time), 0.0, 1.0);
                position = a.position + u * (b.position - a.position);
            }
        }
        if (!visible)
            continue;
        stamp = std::max(stamp, e.perceivedStamp);  // never back in time (seen is within the tolerance of appearance)
        if (options_.positionNoise > 0.0)
            position += options_.positionNoise * Eigen::Vector3d(gauss(e.noise), gauss(e.noise), gauss(e.noise));
        if (source != VelocitySource::GIVEN)
            velocity = still;
        const Eigen::Isometry3d perceivedPose = makePose(e.orientation, position);
        const bool changed = position != e.perceivedPosition;
        if (!e.perceivedPresent)
        {
            perceivedScene_->addObstacle(makeObstacle(e.id, e.perceivedShape, perceivedPose, stamp, velocity, e.human));
            e.perceivedPresent = true;
        }
        else if (source == VelocitySource::NONE)
        {
            if (changed)
                perceivedScene_->moveObstacle(e.id, perceivedPose);
        }
        else if (source == VelocitySource::GIVEN)
        {
            if (changed || velocity != e.perceivedVelocity || e.human)
                perceivedScene_->moveObstacle(e.id, perceivedPose, stamp, velocity, still);
        }
        else if (changed || e.perceivedMoving || e.human)
        {
            perceivedScene_->moveObstacle(e.id, perceivedPose, stamp);
            const auto now = perceivedScene_->getObstacle(e.id);
            e.perceivedMoving = now && now->isMoving();
        }
        e.perceivedPosition = position;
        e.perceivedVelocity = velocity;
        e.perceivedStamp = stamp;
    }
}

// ---------------------------------------------------------------------------------------------------------------
VelocitySource velocitySourceFromString(const std::string &name)
{
    for (const auto v : {VelocitySource::GIVEN, VelocitySource::ESTIMATED, VelocitySource::NONE})
        if (name == toString(v))
            return v;
    throw Exception("unknown velocity source '" + name + "'; known sources: given, estimated, none");
}

SimulatedWorld::SimulatedWorld(robot::RobotModelConstPtr robot, std::vector<collision::Obstacle> staticObstacles,
                               std::vector<DynamicObstacleSpec> dynamicObstacles, const SimulatedWorldOptions &options)
  : impl_(std::make_unique<Impl>(std::move(robot), std::move(staticObstacles), std::move(dynamicObstacles), options))
{
}

SimulatedWorld::~SimulatedWorld() = default;

void SimulatedWorld::attach(const manager::ReplanManager &manager)
{
    const manager::ReplanManager *m = &manager;
    setRobotSource([m] { return m->getCurrentPath(); }, [m] { return m->getLatestCommand().position; });
    setVelocitySource([m] { return m->getLatestCommand().velocity; });
}

void SimulatedWorld::setVelocitySource(ConfigurationSource velocity)
{
    impl_->velocitySource_ = std::move(velocity);
}

void SimulatedWorld::setRobotSource(PathSource path, ConfigurationSource configuration)
{
    impl_->pathSource_ = std::move(path);
    impl_->configurationSource_ = std::move(configuration);
}

void SimulatedWorld::setSpawnCallback(SpawnCallback callback)
{
    impl_->spawnCallback_ = std::move(callback);
}

void SimulatedWorld::update(double t)
{
    impl_->update(t);
}

double SimulatedWorld::getTime() const
{
    return impl_->time_;
}

const std::shared_ptr<collision::Scene> &SimulatedWorld::getTrueScene() const
{
    return impl_->trueScene_;
}

const std::shared_ptr<collision::Scene> &SimulatedWorld::getPerceivedScene() const
{
    return impl_->perceivedScene_;
}

double SimulatedWorld::getPerceptionDelay() const
{
    return impl_->options_.perceptionDelay;
}

std::size_t SimulatedWorld::getNumSpawned() const
{
    return impl_->spawns_.size();
}

std::size_t SimulatedWorld::getNumSkippedSpawns() const
{
    return impl_->skipped_;
}

const std::vector<SpawnEvent> &SimulatedWorld::getSpawns() const
{
    return impl_->spawns_;
}

std::size_t SimulatedWorld::getNumDynamicObstacles() const
{
    return impl_->present_;
}

std::vector<std::string> SimulatedWorld::getDynamicObstacleIds() const
{
    std::vector<std::string> ids;
    for (const auto &e : impl_->entries_)
        ids.push_back(e.id);
    return ids;
}
}  // namespace ompl_replan::tools
