// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/EpisodeMonitor.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/safety/SeparationMonitor.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace ompl_replan::tools
{
class EpisodeMonitor::Impl
{
public:
    Impl(robot::RobotModelConstPtr robot, std::shared_ptr<const collision::Scene> scene,
         const EpisodeMonitorOptions &options);

    void record(double t, const Eigen::VectorXd &q, const Eigen::VectorXd &qd) noexcept;
    void update();

    robot::RobotModelConstPtr robot_;
    std::shared_ptr<const collision::Scene> scene_;
    EpisodeMonitorOptions options_;
    collision::FCLStateValidityCheckerPtr checker_;
    std::unique_ptr<safety::SeparationMonitor> separation_;
    Eigen::VectorXd accelerationLimits_;
    std::size_t dimension_;

    // ---- single-producer single-consumer ring, filled by record() ----
    std::vector<double> times_;
    std::vector<double> speeds_;
    std::vector<double> positions_;   // bufferSize x dimension_
    std::vector<double> velocities_;  // bufferSize x dimension_
    std::atomic<std::size_t> head_{0};
    std::atomic<std::size_t> tail_{0};
    std::atomic<std::size_t> dropped_{0};

    // ---- update()'s own data ----
    std::vector<Eigen::Isometry3d> transforms_;
    std::vector<double> linkSpeeds_;
    Eigen::VectorXd previousQ_;
    Eigen::Vector3d previousTip_{Eigen::Vector3d::Zero()};
    std::vector<std::string> touching_;  // sorted obstacle ids in contact at the previous command
    std::vector<CollisionRecord> records_;
    std::size_t collisions_{0};
    std::size_t collisionsStopped_{0};
    double minimumClearance_{std::numeric_limits<double>::infinity()};
    double nextClearance_{-std::numeric_limits<double>::infinity()};
    double minimumSeparation_{std::numeric_limits<double>::infinity()};
    double ssmViolationTime_{0.0};
    double maxSpeedNearHuman_{0.0};
    double jointLength_{0.0};
    double toolLength_{0.0};
    double firstTime_{0.0};
    double lastTime_{0.0};
    std::size_t commands_{0};
    /** The snapshot clearances are computed on (without the ignored obstacles), and the revision it was made from. */
    collision::SceneSnapshotPtr clearanceSnapshot_;
    std::uint64_t clearanceRevision_{0};

private:
    const collision::SceneSnapshot &clearanceSnapshot(const collision::SceneSnapshotPtr &snapshot);
    void process(double t, const double *q, const double *qd, double speed,
                 const collision::SceneSnapshotPtr &snapshot);
    /** Speed and separation measures of one command (people in \e snapshot only). */
    void assessPeople(double dt, const Eigen::VectorXd &q, const Eigen::VectorXd &qd, double speed,
                      const collision::SceneSnapshot &snapshot);
    /** The largest point speed over the links (|v| + |w| r per link) at \e q moving with \e qd. */
    double maxLinkSpeed(const Eigen::VectorXd &q, const Eigen::VectorXd &qd);
};

EpisodeMonitor::Impl::Impl(robot::RobotModelConstPtr robot, std::shared_ptr<const collision::Scene> scene,
                           const EpisodeMonitorOptions &options)
  : robot_(std::move(robot)), scene_(std::move(scene)), options_(options)
{
    if (!robot_)
        throw Exception("EpisodeMonitor: no robot model");
    if (!scene_)
        throw Exception("EpisodeMonitor: no scene");
    if (!std::isfinite(options_.stillVelocity) || options_.stillVelocity < 0.0)
        throw Exception("EpisodeMonitor: stillVelocity must be finite and non-negative");
    if (!std::isfinite(options_.clearanceRate) || options_.clearanceRate < 0.0)
        throw Exception("EpisodeMonitor: clearanceRate must be finite and non-negative (0: no clearance)");
    if (options_.bufferSize < 2)
        throw Exception("EpisodeMonitor: bufferSize must be at least 2");
    if (!std::isfinite(options_.nearHumanDistance) || options_.nearHumanDistance < 0.0)
        throw Exception("EpisodeMonitor: nearHumanDistance must be finite and non-negative");
    collision::SpaceInformationOptions siOptions;
    siOptions.checker.selfCollision = false;
    checker_ = collision::makeSpaceInformation(robot_, nullptr, siOptions).checker;
    separation_ =
        std::make_unique<safety::SeparationMonitor>(checker_, options_.separation, options_.separationReactionTime);
    accelerationLimits_ = robot_->getAccelerationLimits();
    dimension_ = robot_->getDimension();
    times_.resize(options_.bufferSize);
    speeds_.resize(options_.bufferSize);
    positions_.resize(options_.bufferSize * dimension_);
    velocities_.resize(options_.bufferSize * dimension_, 0.0);
    transforms_.resize(robot_->getLinks().size());
    previousQ_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dimension_));
}

void EpisodeMonitor::Impl::record(double t, const Eigen::VectorXd &q, const Eigen::VectorXd &qd) noexcept
{
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) % times_.size();
    if (next == tail_.load(std::memory_order_acquire) || static_cast<std::size_t>(q.size()) != dimension_)
    {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    times_[head] = t;
    const bool withVelocity = qd.size() == q.size();
    speeds_[head] = withVelocity ? qd.norm() : 0.0;
    std::copy(q.data(), q.data() + dimension_, positions_.data() + head * dimension_);
    if (withVelocity)
        std::copy(qd.data(), qd.data() + dimension_, velocities_.data() + head * dimension_);
    else
        std::fill_n(velocities_.data() + head * dimension_, dimension_, 0.0);
    head_.store(next, std::memory_order_release);
}

void EpisodeMonitor::Impl::update()
{
    std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    if (tail == head)
        return;
    const auto snapshot = scene_->snapshot();
    while (tail != head)
    {
        process(times_[tail], positions_.data() + tail * dimension_, velocities_.data() + tail * dimension_,
                speeds_[tail], snapshot);
        tail = (tail + 1) % times_.size();
        tail_.store(tail, std::memory_order_release);
    }
}

const collision::SceneSnapshot &EpisodeMonitor::Impl::clearanceSnapshot(const collision::SceneSnapshotPtr &snapshot)
{
    if (options_.clearanceIgnored.empty())
        return *snapshot;
    if (!clearanceSnapshot_ || clearanceRevision_ != snapshot->getRevision())
    {
        std::vector<collision::Obstacle> kept;
        for (const auto &o : snapshot->getObstacles())
            if (!options_.clearanceIgnored.count(o.id))
                kept.push_back(o);
        clearanceSnapshot_ = collision::SceneSnapshot::create(std::move(kept), snapshot->getRevision());
        clearanceRevision_ = snapshot->getRevision();
    }
    return *clearanceSnapshot_;
}

double EpisodeMonitor::Impl::maxLinkSpeed(const Eigen::VectorXd &q, const Eigen::VectorXd &qd)
{
    separation_->linkSpeeds(q, qd, linkSpeeds_);
    return linkSpeeds_.empty() ? 0.0 : *std::max_element(linkSpeeds_.begin(), linkSpeeds_.end());
}

void EpisodeMonitor::Impl::assessPeople(double dt, const Eigen::VectorXd &q, const Eigen::VectorXd &qd, double speed,
                                        const collision::SceneSnapshot &snapshot)
{
    // The true scene is exact: assess at the people's own stamp (the world's last update), so none is aged.
    bool people = false;
    double stamp = -std::numeric_limits<double>::infinity();
    for (const auto &o : snapshot.getObstacles())
        if (o.human)
        {
            people = true;
            stamp = std::max(stamp, o.stamp);
        }
    if (!people)
        return;
    // Braking along the path at the joints' full limits from the commanded velocity.
    const Eigen::VectorXd &amax = accelerationLimits_;
    double stoppingTime = 0.0;
    for (Eigen::Index i = 0; i < qd.size(); ++i)
        stoppingTime = std::max(stoppingTime, std::abs(qd[i]) / amax[i]);
    const safety::SeparationAssessment a = separation_->assess(q, qd, 1.0, stoppingTime, snapshot, stamp, false);
    minimumSeparation_ = std::min(minimumSeparation_, a.separation);
    if (a.violated && speed >= options_.stillVelocity)
        ssmViolationTime_ += dt;
    if (a.separation < options_.nearHumanDistance)
        maxSpeedNearHuman_ = std::max(maxSpeedNearHuman_, maxLinkSpeed(q, qd));
}

void EpisodeMonitor::Impl::process(double t, const double *q, const double *qd, double speed,
                                   const collision::SceneSnapshotPtr &snapshotPtr)
{
    const collision::SceneSnapshot &snapshot = *snapshotPtr;
    const Eigen::Map<const Eigen::VectorXd> qv(q, static_cast<Eigen::Index>(dimension_));
    if (snapshot.getNumObstacles() > 0)
        assessPeople(commands_ == 0 ? 0.0 : t - lastTime_, qv,
                     Eigen::Map<const Eigen::VectorXd>(qd, static_cast<Eigen::Index>(dimension_)), speed, snapshot);
    robot_->computeLinkTransforms(q, transforms_.data());
    const Eigen::Vector3d tip = transforms_[static_cast<std::size_t>(robot_->getTipLink())].translation();
    if (commands_ == 0)
        firstTime_ = t;
    else
    {
        jointLength_ += (qv - previousQ_).norm();
        toolLength_ += (tip - previousTip_).norm();
    }
    ++commands_;
    lastTime_ = t;
    previousQ_ = qv;
    previousTip_ = tip;

    // Contacts with the true scene, every link (the checker has no self-collision: only obstacles count).
    std::vector<std::string> touching;
    std::vector<std::vector<std::string>> links;
    if (snapshot.getNumObstacles() > 0 && !checker_->isValid(q, snapshot))
    {
        const auto report = checker_->check(qv, snapshot);
        for (const auto &c : report.contacts)
        {
            if (c.obstacle.empty())
                continue;
            const auto it = std::lower_bound(touching.begin(), touching.end(), c.obstacle);
            const auto k = static_cast<std::size_t>(it - touching.begin());
            if (it == touching.end() || *it != c.obstacle)
            {
                touching.insert(it, c.obstacle);
                links.insert(links.begin() + static_cast<std::ptrdiff_t>(k), std::vector<std::string>{});
            }
            const std::string &name = robot_->getLinks()[static_cast<std::size_t>(c.link)].name;
            if (std::find(links[k].begin(), links[k].end(), name) == links[k].end())
                links[k].push_back(name);
        }
    }
    for (std::size_t k = 0; k < touching.size(); ++k)
    {
        if (std::binary_search(touching_.begin(), touching_.end(), touching[k]))
            continue;  // the contact goes on: not an onset
        CollisionRecord r;
        r.time = t;
        r.obstacle = touching[k];
        r.links = links[k];
        r.speed = speed;
        r.stopped = speed < options_.stillVelocity;
        (r.stopped ? collisionsStopped_ : collisions_) += 1;
        records_.push_back(std::move(r));
    }
    touching_ = std::move(touching);

    bool ignoredOnly = !touching_.empty();
    for (const auto &id : touching_)
        ignoredOnly = ignoredOnly && options_.clearanceIgnored.count(id) > 0;
    if (!touching_.empty() && !ignoredOnly)
        minimumClearance_ = 0.0;
    else if (options_.clearanceRate > 0.0 && t + 1e-12 >= nextClearance_ && snapshot.getNumObstacles() > 0)
    {
        // On a fixed grid of command time (k / rate), so that the samples do not drift.
        const collision::SceneSnapshot &counted = clearanceSnapshot(snapshotPtr);
        if (counted.getNumObstacles() > 0)
            minimumClearance_ = std::min(minimumClearance_, checker_->clearance(q, counted));
        nextClearance_ = (std::floor(t * options_.clearanceRate + 1e-9) + 1.0) / options_.clearanceRate;
    }
}

// ---------------------------------------------------------------------------------------------------------------
EpisodeMonitor::EpisodeMonitor(robot::RobotModelConstPtr robot, std::shared_ptr<const collision::Scene> trueScene,
                               const EpisodeMonitorOptions &options)
  : impl_(std::make_unique<Impl>(std::move(robot), std::move(trueScene), options))
{
}

EpisodeMonitor::~EpisodeMonitor() = default;

void EpisodeMonitor::record(double t, const Eigen::VectorXd &q, const Eigen::VectorXd &qd) noexcept
{
    impl_->record(t, q, qd);
}

manager::CommandSink EpisodeMonitor::sink()
{
    Impl *impl = impl_.get();
    return [impl](double t, const Eigen::VectorXd &q, const Eigen::VectorXd &qd, const Eigen::VectorXd &)
    { impl->record(t, q, qd); };
}

void EpisodeMonitor::update()
{
    impl_->update();
}

std::size_t EpisodeMonitor::getCollisions() const
{
    return impl_->collisions_;
}

std::size_t EpisodeMonitor::getCollisionsStopped() const
{
    return impl_->collisionsStopped_;
}

const std::vector<CollisionRecord> &EpisodeMonitor::getCollisionRecords() const
{
    return impl_->records_;
}

double EpisodeMonitor::getMinimumClearance() const
{
    return impl_->minimumClearance_;
}

double EpisodeMonitor::getMinimumSeparation() const
{
    return impl_->minimumSeparation_;
}

double EpisodeMonitor::getSsmViolationTime() const
{
    return impl_->ssmViolationTime_;
}

double EpisodeMonitor::getMaxSpeedNearHuman() const
{
    return impl_->maxSpeedNearHuman_;
}

double EpisodeMonitor::getJointLength() const
{
    return impl_->jointLength_;
}

double EpisodeMonitor::getToolLength() const
{
    return impl_->toolLength_;
}

double EpisodeMonitor::getFirstTime() const
{
    return impl_->firstTime_;
}

double EpisodeMonitor::getLastTime() const
{
    return impl_->lastTime_;
}

std::size_t EpisodeMonitor::getNumCommands() const
{
    return impl_->commands_;
}

std::size_t EpisodeMonitor::getNumDropped() const
{
    return impl_->dropped_.load(std::memory_order_relaxed);
}
}  // namespace ompl_replan::tools
