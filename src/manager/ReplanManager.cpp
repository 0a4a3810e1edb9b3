// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/manager/ReplanManager.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/collision/FCLStateValidityChecker.h"
#include "ompl_replan/collision/Scene.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/robot/StateSpace.h"
#include "ompl_replan/trajectory/Path.h"
#include "ompl_replan/trajectory/TimeParameterization.h"
#include "ompl_replan/trajectory/Trajectory.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <ctime>  // clock_gettime (POSIX)
#include <limits>
#include <mutex>
#include <thread>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::manager
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

/** CPU time of the calling thread (s). */
double threadCpuTime()
{
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/** A trajectory the execution step follows, from manager time-law instant switchTime on. Immutable. */
struct Plan
{
    enum class Kind
    {
        INITIAL,
        NEW_PATH,
        BRAKE,
        RESUME
    };
    std::uint64_t version{0};
    /** Bumped for every new geometric path (a brake or a resume keeps the path). */
    std::uint64_t pathVersion{0};
    /** The plan whose state at switchTime this one starts from. */
    std::uint64_t baseVersion{0};
    Kind kind{Kind::INITIAL};
    double switchTime{0.0};
    trajectory::TrajectoryConstPtr trajectory;
    /** The path to the goal (for a brake, the path it brakes on, to resume on). */
    std::shared_ptr<const trajectory::Path> path;
    /** Revision of the snapshot the trajectory was checked on when it was built. */
    std::uint64_t checkedRevision{0};

    /** What became of a published plan: the execution step switches to it or finds it too late, or the scene
        check withdraws it (blocked on a newer snapshot than it was timed on). One compare-exchange decides, so a
        plan is never both followed and withdrawn. */
    enum class Claim
    {
        OPEN,
        SWITCHED,
        MISSED,
        WITHDRAWN
    };
    mutable std::atomic<Claim> claim{Claim::OPEN};

    /** Claims an open plan; false if it was claimed already (\e seen then says how). */
    bool tryClaim(Claim to, Claim &seen) const
    {
        seen = Claim::OPEN;
        return claim.compare_exchange_strong(seen, to);
    }
};
using PlanPtr = std::shared_ptr<const Plan>;

/** What the scene check found on one path version against one snapshot. Immutable once published. */
struct CheckResult
{
    std::uint64_t pathVersion{0};
    std::uint64_t revision{0};
    collision::SceneSnapshotPtr snapshot;
    std::shared_ptr<const trajectory::Path> path;
    trajectory::Projection robot;
    /** Per segment of path: its length when free, +inf when obstructed (segments behind the robot: length). */
    std::vector<double> edgeCosts;
    /** Abscissa of the first obstructed point ahead of the robot, +inf when the path is free. */
    double blockedAbscissa{INF};
    bool blocked() const
    {
        return blockedAbscissa < INF;
    }
};
using CheckResultPtr = std::shared_ptr<const CheckResult>;

/** The execution step's published state (copied under a short lock). */
struct ExecutionState
{
    double time{0.0};
    double tau{0.0};
    double scaling{1.0};
    std::uint64_t planVersion{0};
    Eigen::VectorXd q, qd, qdd;
};

/** Single-producer single-consumer ring of events: the execution step pushes without locks or allocation. */
class EventRing
{
public:
    bool push(const Event &e)
    {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        const std::size_t next = (head + 1) % buffer_.size();
        if (next == tail_.load(std::memory_order_acquire))
            return false;  // full: the event is dropped (counted by the caller's statistics anyway)
        buffer_[head] = e;
        head_.store(next, std::memory_order_release);
        return true;
    }
    bool pop(Event &e)
    {
        const std::size_t tail = tail_.load(std::memory_order_relaxed);
        if (tail == head_.load(std::memory_order_acquire))
            return false;
        e = buffer_[tail];
        tail_.store((tail + 1) % buffer_.size(), std::memory_order_release);
        return true;
    }

private:
    std::array<Event, 1024> buffer_{};
    std::atomic<std::size_t> head_{0};
    std::atomic<std::size_t> tail_{0};
};

/** A replan() outcome waiting to be joined to the robot's trajectory. */
struct PendingReplan
{
    planners::ReplanResult result;
    double startTime{0.0};
    double duration{0.0};
    bool obstructed{false};
    std::uint64_t pathVersion{0};
    double replanAbscissa{0.0};
    Eigen::VectorXd replanConfiguration;
    CheckResultPtr check;
};
}  // namespace

class ReplanManager::Impl
{
public:
    explicit Impl(ManagerSetup setup);
    ~Impl()
    {
        stop();
    }

    void start();
    void stop() noexcept;
    bool waitForCompletion(double timeout);

    void executionStep(double time, double dt);
    void checkStep(double time);
    std::optional<PendingReplan> replanCompute(double time);
    void replanDeliver(PendingReplan &pending, double time);
    void deliverEvents();

    void setSpeedScaling(double scaling);
    Command latestCommand() const;
    ManagerStatistics statistics() const
    {
        std::scoped_lock lock(statsMutex_);
        return stats_;
    }

    ManagerSetup setup_;
    ManagerSettings settings_;
    CommandSink sink_;
    std::vector<EventObserver> observers_;
    WorldUpdate worldUpdate_;

private:
    void emit(const Event &e);       // any thread but the execution step
    void emitFromExecution(const Event &e);
    void publishPending(PlanPtr plan);
    void finish(ManagerState state);
    bool validateReplannedPath(const og::PathGeometric &path, const Eigen::VectorXd &start,
                               const collision::SceneSnapshot &snapshot, std::string &why) const;
    /** Checks the states \e trajectory commands from local time \e from on, every sampleStep_, against
        \e snapshot: +inf when none collides, else the time of the last sample before the first colliding one
        (conservative: the motion is known free only up to there). */
    double firstCollision(const trajectory::Trajectory &trajectory, double from,
                          const collision::SceneSnapshot &snapshot) const;
    bool trajectoryValid(const trajectory::Trajectory &trajectory, const collision::SceneSnapshot &snapshot) const
    {
        return firstCollision(trajectory, 0.0, snapshot) == INF;
    }
    /** The abscissa of the first point of \e path between abscissae \e from and \e to (checked like a motion)
        that collides in \e snapshot; +inf when none does. */
    double firstBlockedOnPath(const trajectory::Path &path, double from, double to,
                              const collision::SceneSnapshot &snapshot) const;
    /** The time law on \e path from \e from; with corner blends when the blended motion is free in \e snapshot,
        else stopping at the corners (exactly on the checked polyline); null when neither is free. */
    trajectory::TrajectoryConstPtr retime(const trajectory::Path &path, const trajectory::JointState &from,
                                          const collision::SceneSnapshot &snapshot) const;
    /** \e snapshot with each obstacle inflated by the planning padding, halved until \e q and the goal stay free of
        it; \e snapshot itself when nothing is inflated. Same revision: it shows the same scene. */
    collision::SceneSnapshotPtr planningSnapshot(const collision::SceneSnapshotPtr &snapshot,
                                                 const Eigen::VectorXd &q) const;
    ExecutionState copyState() const;
    double switchLead() const
    {
        return std::max(0.01, 3.0 / settings_.executionRate);
    }
    std::vector<Eigen::VectorXd> toWaypoints(const og::PathGeometric &path) const;
    void runRealTime();
    void runSimulated();

public:
    std::atomic<ManagerState> state_{ManagerState::IDLE};
    std::vector<Eigen::VectorXd> initialPath_;

    // ---- loops ----
    std::atomic<bool> stopRequested_{false};
    /** Wakes the real-time loops from their sleeps when a stop is requested (so stop() never waits out a
        replanning period). stopRequested_ is set under sleepMutex_. */
    std::mutex sleepMutex_;
    std::condition_variable sleepCondition_;
    void requestStop()
    {
        {
            std::scoped_lock lock(sleepMutex_);
            stopRequested_ = true;
        }
        sleepCondition_.notify_all();
    }
    /** Sleeps until \e until or a stop request. */
    void sleepUntil(Clock::time_point until)
    {
        std::unique_lock lock(sleepMutex_);
        sleepCondition_.wait_until(lock, until, [this] { return stopRequested_.load(); });
    }
    std::vector<std::thread> threads_;
    Clock::time_point startWall_;
    std::atomic<double> now_{0.0};
    std::mutex doneMutex_;
    std::condition_variable doneCondition_;

    // ---- shared block ----
    PlanPtr active_;   // std::atomic_load / std::atomic_store
    PlanPtr pending_;  // std::atomic_load / std::atomic_store
    PlanPtr retired_;  // keeps the last replaced plan alive so the execution step never frees one
    std::mutex publishMutex_;  // serialises producers of plans (check and replan loops)
    CheckResultPtr check_;  // std::atomic_load / std::atomic_store
    mutable std::mutex stateMutex_;
    ExecutionState shared_;
    std::atomic<double> requestedScaling_{1.0};
    std::atomic<std::uint64_t> nextPlanVersion_{1};
    std::atomic<std::uint64_t> nextPathVersion_{1};

    // ---- execution step's own data ----
    PlanPtr execPlan_;
    double tau_{0.0};
    double scaling_{1.0};
    Eigen::VectorXd q_, qd_, qdd_;
    trajectory::SampleHint hint_;
    bool reportedStopped_{false};
    EventRing execEvents_;

    // ---- check step's own data ----
    std::uint64_t checkedPathVersion_{0};
    trajectory::Projection lastProjection_;
    bool wasBlocked_{false};

    // ---- replan step's data ----
    std::mutex ptcMutex_;
    ob::PlannerTerminationCondition *runningPtc_{nullptr};

    // ---- collision and time law ----
    collision::CollisionSpaceInformation checkSpace_;
    collision::FCLStateValidityCheckerPtr replannerChecker_;
    trajectory::TimeParameterizationPtr timeLaw_;
    /** The same limits without corner blends: the motion stays on the polyline. */
    trajectory::TimeParameterizationPtr exactTimeLaw_;
    /** Time step at which commanded states are checked: one validity-checking resolution at full speed. */
    double sampleStep_{0.01};

    // ---- events and statistics ----
    std::mutex eventMutex_;
    std::vector<Event> events_;
    mutable std::mutex statsMutex_;
    ManagerStatistics stats_;
    double obstructionStart_{-1.0};
};

ReplanManager::Impl::Impl(ManagerSetup setup) : setup_(std::move(setup)), settings_(setup_.settings)
{
    settings_.validate();
    if (!setup_.robot)
        throw Exception("ReplanManager: no robot model");
    if (!setup_.scene)
        throw Exception("ReplanManager: no scene");
    if (!setup_.replanner)
        throw Exception("ReplanManager: no replanner");
    const auto &robot = *setup_.robot;
    robot.checkConfiguration(setup_.start, "ReplanManager: start configuration");
    robot.checkConfiguration(setup_.goal, "ReplanManager: goal configuration");
    auto outOfBounds = [&](const Eigen::VectorXd &q, const char *what) {
        for (unsigned int i = 0; i < robot.getDimension(); ++i)
        {
            const auto &j = robot.getVariableJoint(i);
            if (q[i] < j.lower || q[i] > j.upper)
                throw Exception(std::string("ReplanManager: ") + what + " is out of bounds: joint '" + j.name +
                                "' = " + std::to_string(q[i]) + " outside [" + std::to_string(j.lower) + ", " +
                                std::to_string(j.upper) + "]");
        }
    };
    outOfBounds(setup_.start, "start configuration");
    outOfBounds(setup_.goal, "goal configuration");

    const ob::SpaceInformationPtr &rsi = setup_.replanner->getSpaceInformation();
    if (rsi->getStateDimension() != robot.getDimension())
        throw Exception("ReplanManager: the replanner's space has dimension " +
                        std::to_string(rsi->getStateDimension()) + " but robot '" + robot.getName() + "' has " +
                        std::to_string(robot.getDimension()) + " joints");
    replannerChecker_ = collision::getFCLStateValidityChecker(*rsi);

    const auto snapshot = setup_.scene->snapshot();
    collision::SpaceInformationOptions options;
    options.resolution = rsi->getStateValidityCheckingResolution();
    checkSpace_ = collision::makeSpaceInformation(setup_.robot, snapshot, options);
    for (const auto &[q, what] : {std::pair{&setup_.start, "start"}, std::pair{&setup_.goal, "goal"}})
    {
        const auto report = checkSpace_.checker->check(*q, *snapshot);
        if (!report.valid())
        {
            std::string detail;
            for (const auto &c : report.contacts)
                detail += " " + robot.getLinks()[c.link].name + "/" +
                          (c.obstacle.empty() ? robot.getLinks()[c.otherLink].name : "obstacle '" + c.obstacle + "'");
            throw Exception(std::string("ReplanManager: the ") + what + " configuration is in collision:" + detail);
        }
    }

    trajectory::JointLimits limits{robot.getVelocityLimits(), robot.getAccelerationLimits()};
    trajectory::TimeParameterizationOptions tpOptions;
    tpOptions.blendTolerance = settings_.blendTolerance;
    tpOptions.scalingReserve = settings_.speedScalingReserve;
    timeLaw_ = trajectory::makeTimeParameterization(trajectory::TimeParameterizationType::PATH_FOLLOWING, limits,
                                                    tpOptions);
    tpOptions.blendTolerance = 0.0;
    exactTimeLaw_ = trajectory::makeTimeParameterization(trajectory::TimeParameterizationType::PATH_FOLLOWING,
                                                         limits, tpOptions);
    const double resolution = rsi->getStateValidityCheckingResolution() * rsi->getMaximumExtent();
    sampleStep_ = std::clamp(resolution / limits.maxVelocity.norm(), 1e-3, 0.05);
    const auto n = static_cast<Eigen::Index>(robot.getDimension());
    q_ = Eigen::VectorXd::Zero(n);
    qd_ = Eigen::VectorXd::Zero(n);
    qdd_ = Eigen::VectorXd::Zero(n);
    shared_.q = setup_.start;
    shared_.qd = Eigen::VectorXd::Zero(n);
    shared_.qdd = Eigen::VectorXd::Zero(n);
}

std::vector<Eigen::VectorXd> ReplanManager::Impl::toWaypoints(const og::PathGeometric &path) const
{
    const auto &space = *setup_.replanner->getSpaceInformation()->getStateSpace();
    std::vector<Eigen::VectorXd> waypoints;
    waypoints.reserve(path.getStateCount());
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        waypoints.push_back(robot::toEigen(space, path.getState(i)));
    return waypoints;
}

void ReplanManager::Impl::start()
{
    if (state_.load() != ManagerState::IDLE)
        throw Exception("ReplanManager: start() called twice");
    const auto &si = setup_.replanner->getSpaceInformation();
    replannerChecker_->setSnapshot(planningSnapshot(setup_.scene->snapshot(), setup_.start));
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
    robot::fromEigen(*si->getStateSpace(), setup_.start, start.get());
    robot::fromEigen(*si->getStateSpace(), setup_.goal, goal.get());
    pdef->setStartAndGoalStates(start, goal, settings_.goalTolerance);
    setup_.replanner->setProblemDefinition(pdef);
    if (!setup_.replanner->isSetup())
        setup_.replanner->setup();

    ob::PlannerStatus status;
    if (settings_.budget == BudgetMode::WORK)
    {
        auto count = std::make_shared<std::atomic<std::size_t>>(0);
        const std::size_t limit = 10 * settings_.workBudget;
        status = setup_.replanner->solve(ob::PlannerTerminationCondition([count, limit] { return ++*count > limit; }));
    }
    else
        status = setup_.replanner->solve(setup_.initialPlanningTime);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->getSolutionPath())
        throw Exception("ReplanManager: no path from start to goal found by " + setup_.replanner->getName() + " (" +
                        status.asString() + ")");
    const auto *solution = pdef->getSolutionPath()->as<og::PathGeometric>();
    initialPath_ = toWaypoints(*solution);
    auto path = std::make_shared<trajectory::Path>(initialPath_);
    auto plan = std::make_shared<Plan>();
    plan->version = nextPlanVersion_++;
    plan->pathVersion = nextPathVersion_++;
    plan->kind = Plan::Kind::INITIAL;
    plan->trajectory = retime(*path, trajectory::JointState::atRest(path->front()), *setup_.scene->snapshot());
    if (!plan->trajectory)
        throw Exception("ReplanManager: the first path of " + setup_.replanner->getName() +
                        " cannot be followed without collision");
    plan->path = std::make_shared<trajectory::Path>(plan->trajectory->path());
    {
        std::scoped_lock lock(statsMutex_);
        stats_.initialPathLength = plan->path->length();
    }
    std::atomic_store(&active_, PlanPtr(plan));
    execPlan_ = plan;
    {
        std::scoped_lock lock(stateMutex_);
        shared_.planVersion = plan->version;
    }

    // The robot is at rest at the start: the applied scaling may start at the requested one without a jump in
    // the commanded velocity (a request made before start() then applies from the first cycle).
    scaling_ = requestedScaling_.load();
    {
        std::scoped_lock lock(stateMutex_);
        shared_.scaling = scaling_;
    }
    state_ = ManagerState::RUNNING;
    stopRequested_ = false;
    startWall_ = Clock::now();
    if (settings_.clock == ClockMode::REAL_TIME)
        runRealTime();
    else if (settings_.clock == ClockMode::SIMULATED)
        threads_.emplace_back([this] { runSimulated(); });
}

void ReplanManager::Impl::stop() noexcept
{
    requestStop();
    {
        std::scoped_lock lock(ptcMutex_);
        if (runningPtc_)
            runningPtc_->terminate();
    }
    for (auto &t : threads_)
        if (t.joinable())
            t.join();
    threads_.clear();
    ManagerState running = ManagerState::RUNNING;
    state_.compare_exchange_strong(running, ManagerState::STOPPED);
    try
    {
        deliverEvents();
    }
    catch (...)
    {
        // an observer threw while stopping: nothing sensible to do with it here
    }
    doneCondition_.notify_all();
}

bool ReplanManager::Impl::waitForCompletion(double timeout)
{
    std::unique_lock lock(doneMutex_);
    auto done = [this] { return state_.load() != ManagerState::RUNNING; };
    if (timeout < 0.0)
        doneCondition_.wait(lock, done);
    else if (!doneCondition_.wait_for(lock, std::chrono::duration<double>(timeout), done))
        return false;
    lock.unlock();
    for (auto &t : threads_)
        if (t.joinable())
            t.join();
    threads_.clear();
    deliverEvents();
    return true;
}

void ReplanManager::Impl::finish(ManagerState state)
{
    ManagerState running = ManagerState::RUNNING;
    if (state_.compare_exchange_strong(running, state))
    {
        requestStop();
        std::scoped_lock lock(ptcMutex_);
        if (runningPtc_)
            runningPtc_->terminate();
    }
    std::scoped_lock lock(doneMutex_);
    doneCondition_.notify_all();
}

void ReplanManager::Impl::emit(const Event &e)
{
    std::scoped_lock lock(eventMutex_);
    events_.push_back(e);
}

void ReplanManager::Impl::emitFromExecution(const Event &e)
{
    execEvents_.push(e);
}

void ReplanManager::Impl::deliverEvents()
{
    std::vector<Event> batch;
    {
        std::scoped_lock lock(eventMutex_);
        batch.swap(events_);
    }
    Event e;
    while (execEvents_.pop(e))
        batch.push_back(e);
    std::stable_sort(batch.begin(), batch.end(), [](const Event &a, const Event &b) { return a.time < b.time; });
    for (const Event &event : batch)
    {
        {
            std::scoped_lock lock(statsMutex_);
            switch (event.type)
            {
                case EventType::OBSTRUCTION:
                    if (obstructionStart_ < 0.0)
                        obstructionStart_ = event.time;
                    break;
                case EventType::PATH_SWITCHED:
                case EventType::PATH_CLEARED:
                    if (obstructionStart_ >= 0.0)
                        stats_.obstructionToPathTimes.push_back(event.time - obstructionStart_);
                    obstructionStart_ = -1.0;
                    if (event.type == EventType::PATH_SWITCHED)
                        ++stats_.pathSwitches;
                    break;
                case EventType::STOPPING:
                    ++stats_.stops;
                    break;
                case EventType::CYCLE_OVERRUN:
                    ++stats_.cycleOverruns;
                    break;
                case EventType::SWITCH_MISSED:
                    ++stats_.missedSwitches;
                    break;
                default:
                    break;
            }
        }
        for (const auto &observer : observers_)
            observer(event);
    }
}

ExecutionState ReplanManager::Impl::copyState() const
{
    std::scoped_lock lock(stateMutex_);
    return shared_;
}

Command ReplanManager::Impl::latestCommand() const
{
    std::scoped_lock lock(stateMutex_);
    return Command{shared_.time, shared_.q, shared_.qd, shared_.qdd};
}

void ReplanManager::Impl::setSpeedScaling(double scaling)
{
    double clamped = scaling;
    if (std::isnan(clamped))
        clamped = 0.0;  // the safe choice for a broken monitor
    clamped = std::clamp(clamped, 0.0, 1.0);
    if (clamped != scaling)
    {
        {
            std::scoped_lock lock(statsMutex_);
            ++stats_.speedScalingClamps;
        }
        emit({EventType::SPEED_SCALING_CLAMPED, now_.load(), planners::ReplanStatus::FAILED, scaling, 0, 0});
    }
    requestedScaling_ = clamped;
}

void ReplanManager::Impl::publishPending(PlanPtr plan)
{
    std::scoped_lock lock(publishMutex_);
    const PlanPtr previous = std::atomic_load(&pending_);
    // The previous pending plan may still be read by the execution step: keep it alive here, so that the last
    // reference the execution step drops is never the one that frees it.
    retired_ = previous;
    std::atomic_store(&pending_, std::move(plan));
}

// ---------------------------------------------------------------------------------------------------------------
// The execution step: no allocation, no lock but the short state copy, never waits on the replanner.
void ReplanManager::Impl::executionStep(double time, double dt)
{
    if (state_.load(std::memory_order_relaxed) != ManagerState::RUNNING)
        return;
    const auto cycleStart = Clock::now();
    now_.store(time, std::memory_order_relaxed);

    const PlanPtr pending = std::atomic_load(&pending_);
    // Speed scaling follows the request smoothly, within what the trajectory's reserve allows.
    const double maxRate = std::min(settings_.speedScalingRate, execPlan_->trajectory->maxScalingRate());
    const double target = requestedScaling_.load(std::memory_order_relaxed);
    const double change = std::clamp(target - scaling_, -maxRate * dt, maxRate * dt);
    scaling_ += change;
    const double scalingRate = change / dt;
    tau_ += scaling_ * dt;

    if (pending && pending->version > execPlan_->version && pending->claim.load() == Plan::Claim::OPEN &&
        tau_ >= pending->switchTime)
    {
        Plan::Claim seen;
        if (pending->baseVersion == execPlan_->version && tau_ - pending->switchTime <= 2.0 * dt + 1e-12)
        {
            if (pending->tryClaim(Plan::Claim::SWITCHED, seen))  // else the scene check withdrew it just now
            {
                const bool newPath = pending->pathVersion != execPlan_->pathVersion;
                const bool wasBraking = execPlan_->kind == Plan::Kind::BRAKE;
                execPlan_ = pending;  // the shared block still holds the old one: not freed here
                std::atomic_store(&active_, execPlan_);
                hint_ = {};
                reportedStopped_ = false;
                if (newPath)
                    emitFromExecution({EventType::PATH_SWITCHED, time, planners::ReplanStatus::NEW_PATH,
                                       execPlan_->path->length(), 0, execPlan_->pathVersion});
                if (wasBraking && execPlan_->kind != Plan::Kind::BRAKE)
                    emitFromExecution({EventType::RESUMED, time, planners::ReplanStatus::NEW_PATH, 0.0, 0,
                                       execPlan_->pathVersion});
            }
        }
        else if (pending->tryClaim(Plan::Claim::MISSED, seen))
            emitFromExecution(
                {EventType::SWITCH_MISSED, time, planners::ReplanStatus::FAILED, 0.0, 0, pending->pathVersion});
    }

    const auto &trajectory = *execPlan_->trajectory;
    const double local = tau_ - execPlan_->switchTime;
    trajectory.sampleScaled(local, scaling_, scalingRate, q_, qd_, qdd_, &hint_);
    if (sink_)
        sink_(time, q_, qd_, qdd_);
    {
        std::scoped_lock lock(stateMutex_);
        shared_.time = time;
        shared_.tau = tau_;
        shared_.scaling = scaling_;
        shared_.planVersion = execPlan_->version;
        shared_.q = q_;
        shared_.qd = qd_;
        shared_.qdd = qdd_;
    }

    const bool atEnd = local >= trajectory.duration();
    if (execPlan_->kind == Plan::Kind::BRAKE && atEnd && !reportedStopped_)
    {
        reportedStopped_ = true;
        emitFromExecution({EventType::STOPPED, time, planners::ReplanStatus::FAILED, 0.0, 0, execPlan_->pathVersion});
    }
    if (execPlan_->kind != Plan::Kind::BRAKE && atEnd && (q_ - setup_.goal).norm() <= settings_.goalTolerance)
    {
        emitFromExecution({EventType::GOAL_REACHED, time, planners::ReplanStatus::NEW_PATH, 0.0, 0,
                           execPlan_->pathVersion});
        {
            std::scoped_lock lock(statsMutex_);
            stats_.executionTime = time;
        }
        finish(ManagerState::GOAL_REACHED);
        return;
    }
    if (time >= settings_.timeLimit)
    {
        emitFromExecution({EventType::FAILED, time, planners::ReplanStatus::FAILED, time, 0, execPlan_->pathVersion});
        {
            std::scoped_lock lock(statsMutex_);
            stats_.executionTime = time;
        }
        finish(ManagerState::FAILED);
        return;
    }
    const double cycle = std::chrono::duration<double>(Clock::now() - cycleStart).count();
    if (settings_.clock == ClockMode::REAL_TIME && cycle > 1.0 / settings_.executionRate)
        emitFromExecution({EventType::CYCLE_OVERRUN, time, planners::ReplanStatus::FAILED, cycle, 0, 0});
}

// ---------------------------------------------------------------------------------------------------------------
// The scene check: the rest of the path against the latest snapshot; brake or resume when needed.
void ReplanManager::Impl::checkStep(double time)
{
    if (state_.load() != ManagerState::RUNNING)
        return;
    PlanPtr plan = std::atomic_load(&active_);
    const auto snapshot = setup_.scene->snapshot();
    // A plan published but not switched to yet may have been timed on an older snapshot: check it on this one and
    // withdraw it if it is blocked now (a path the robot is about to take is as much its path as the one it
    // follows). If the execution step took it meanwhile, it is the plan to check below.
    if (const PlanPtr pending = std::atomic_load(&pending_);
        pending && pending->kind != Plan::Kind::BRAKE && pending->baseVersion == plan->version &&
        pending->version > plan->version && pending->claim.load() == Plan::Claim::OPEN &&
        pending->checkedRevision != snapshot->getRevision() &&
        firstCollision(*pending->trajectory, 0.0, *snapshot) < INF)
    {
        Plan::Claim seen;
        if (pending->tryClaim(Plan::Claim::WITHDRAWN, seen))
        {
            {
                std::scoped_lock lock(publishMutex_);
                if (std::atomic_load(&pending_) == pending)
                {
                    retired_ = pending;
                    std::atomic_store(&pending_, PlanPtr());
                }
            }
            OMPL_DEBUG("ReplanManager: withdrew plan %llu: it collides on snapshot %llu",
                       static_cast<unsigned long long>(pending->version),
                       static_cast<unsigned long long>(snapshot->getRevision()));
            emit({EventType::SWITCH_MISSED, time, planners::ReplanStatus::FAILED, 0.0, snapshot->getRevision(),
                  pending->pathVersion});
        }
        else if (seen == Plan::Claim::SWITCHED)
            plan = pending;
    }
    const ExecutionState state = copyState();
    const trajectory::Path &path = *plan->path;

    auto result = std::make_shared<CheckResult>();
    result->pathVersion = plan->pathVersion;
    result->revision = snapshot->getRevision();
    result->snapshot = snapshot;
    result->path = plan->path;
    result->robot = checkedPathVersion_ == plan->pathVersion ? path.projectFrom(state.q, lastProjection_)
                                                             : path.project(state.q);
    checkedPathVersion_ = plan->pathVersion;
    lastProjection_ = result->robot;

    const auto &validator = *checkSpace_.motionValidator;
    result->edgeCosts.resize(path.segmentCount());
    for (std::size_t k = 0; k < path.segmentCount(); ++k)
        result->edgeCosts[k] = path.abscissa(k + 1) - path.abscissa(k);
    Eigen::VectorXd from = path.pointAt(result->robot.abscissa);
    if (!checkSpace_.checker->isValid(state.q, *snapshot) || !checkSpace_.checker->isValid(from, *snapshot))
        result->blockedAbscissa = result->robot.abscissa;
    // While following a trajectory, check exactly the states it will command (its corner blends and its initial
    // transition leave the polyline); the edge holding the first colliding one is the obstructed edge. While
    // braking, check the rest of the polyline, which is what a resume would follow.
    const bool braking = plan->kind == Plan::Kind::BRAKE;
    if (!braking && !result->blocked())
    {
        const double local = state.tau - plan->switchTime;
        const double t = firstCollision(*plan->trajectory, std::max(0.0, local), *snapshot);
        if (t < INF)
        {
            result->blockedAbscissa = std::max(result->robot.abscissa, plan->trajectory->pathAbscissa(t));
            result->edgeCosts[std::min(path.segmentAt(result->blockedAbscissa), path.segmentCount() - 1)] = INF;
        }
    }
    for (std::size_t k = result->robot.segment; braking && k < path.segmentCount(); ++k)
    {
        const double s0 = k == result->robot.segment ? result->robot.abscissa : path.abscissa(k);
        double lastValid = 1.0;
        if (k != result->robot.segment)
            from = path.waypoint(k);
        if (!validator.checkMotion(from, path.waypoint(k + 1), *snapshot, &lastValid))
        {
            result->edgeCosts[k] = INF;
            if (!result->blocked())
                result->blockedAbscissa = s0 + lastValid * (path.abscissa(k + 1) - s0);
        }
    }
    if (result->blocked() && result->robot.segment < result->edgeCosts.size())
        result->edgeCosts[std::min(path.segmentAt(result->blockedAbscissa), path.segmentCount() - 1)] = INF;
    std::atomic_store(&check_, CheckResultPtr(result));

    if (result->blocked() && !wasBlocked_)
        emit({EventType::OBSTRUCTION, time, planners::ReplanStatus::FAILED, result->blockedAbscissa,
              result->revision, plan->pathVersion});
    if (!result->blocked() && wasBlocked_)
        emit({EventType::PATH_CLEARED, time, planners::ReplanStatus::FAILED, 0.0, result->revision,
              plan->pathVersion});
    wasBlocked_ = result->blocked();

    // Safety. Braking is prepared here, spliced in by the execution step a little ahead of the robot.
    const double lead = switchLead();
    const double tauSwitch = state.tau + lead * state.scaling;
    const double localSwitch = tauSwitch - plan->switchTime;
    const PlanPtr pending = std::atomic_load(&pending_);
    const bool pendingFromActive = pending && pending->version > plan->version && pending->baseVersion == plan->version;
    if (result->blocked())
    {
        const double limit = result->blockedAbscissa - settings_.stopMargin;
        // Would braking one check period from now still stop before the obstruction? If not, brake now. A braking
        // plan already decelerates as hard as the limits allow: braking again from it changes nothing.
        bool brakeNow = false;
        if (plan->kind != Plan::Kind::BRAKE && !(pendingFromActive && pending->kind == Plan::Kind::BRAKE))
        {
            const double latestLocal = tauSwitch + state.scaling / settings_.checkRate - plan->switchTime;
            brakeNow = plan->trajectory->stoppingAbscissa(latestLocal) >= limit;
            // Abscissae alone can mislead: a transition onto a new path (from a robot moving elsewhere) runs off the
            // path, where the abscissa it is given is only interpolated. So the states that braking later would
            // command are checked too.
            if (!brakeNow)
                brakeNow = firstCollision(*plan->trajectory->stoppingTrajectory(latestLocal), 0.0, *snapshot) < INF;
        }
        if (brakeNow)
        {
            auto brake = std::make_shared<Plan>();
            brake->version = nextPlanVersion_++;
            brake->pathVersion = plan->pathVersion;
            brake->baseVersion = plan->version;
            brake->kind = Plan::Kind::BRAKE;
            brake->switchTime = tauSwitch;
            brake->trajectory = plan->trajectory->stoppingTrajectory(localSwitch);
            brake->path = plan->path;
            publishPending(brake);
            emit({EventType::STOPPING, time, planners::ReplanStatus::FAILED, result->blockedAbscissa,
                  result->revision, plan->pathVersion});
        }
    }
    else if (plan->kind == Plan::Kind::BRAKE && !pendingFromActive)
    {
        // The path is free again: resume on it from the braking trajectory's state.
        const trajectory::JointState resumeFrom = plan->trajectory->stateAt(localSwitch);
        auto resume = std::make_shared<Plan>();
        resume->version = nextPlanVersion_++;
        resume->pathVersion = plan->pathVersion;
        resume->baseVersion = plan->version;
        resume->kind = Plan::Kind::RESUME;
        resume->switchTime = tauSwitch;
        const trajectory::Path rest =
            path.startFrom(resumeFrom.position, path.projectFrom(resumeFrom.position, result->robot));
        resume->trajectory = retime(rest, resumeFrom, *snapshot);
        resume->checkedRevision = snapshot->getRevision();
        resume->path = plan->path;
        if (resume->trajectory)
            publishPending(resume);
    }
}

double ReplanManager::Impl::firstCollision(const trajectory::Trajectory &trajectory, double from,
                                          const collision::SceneSnapshot &snapshot) const
{
    Eigen::VectorXd q(static_cast<Eigen::Index>(trajectory.dimension()));
    Eigen::VectorXd qd(q.size()), qdd(q.size());
    trajectory::SampleHint hint;
    const double end = trajectory.duration();
    double lastFree = from;
    for (double t = from;; t += sampleStep_)
    {
        const double at = std::min(t, end);
        trajectory.sample(at, q, qd, qdd, &hint);
        if (!checkSpace_.checker->isValid(q, snapshot))
            return lastFree;
        if (at >= end)
            return INF;
        lastFree = at;
    }
}

double ReplanManager::Impl::firstBlockedOnPath(const trajectory::Path &path, double from, double to,
                                              const collision::SceneSnapshot &snapshot) const
{
    if (!checkSpace_.checker->isValid(path.pointAt(from), snapshot))
        return from;
    for (std::size_t k = path.segmentAt(from); k < path.segmentCount() && path.abscissa(k) < to; ++k)
    {
        const double a = std::max(from, path.abscissa(k));
        const double b = std::min(to, path.abscissa(k + 1));
        if (b <= a)
            continue;
        double lastValid = 1.0;
        if (!checkSpace_.motionValidator->checkMotion(path.pointAt(a), path.pointAt(b), snapshot, &lastValid))
            return a + lastValid * (b - a);
    }
    return INF;
}

collision::SceneSnapshotPtr ReplanManager::Impl::planningSnapshot(const collision::SceneSnapshotPtr &snapshot,
                                                                  const Eigen::VectorXd &q) const
{
    if (settings_.planningPadding <= 0.0 || snapshot->getObstacles().empty())
        return snapshot;
    const auto inflate = [](collision::Obstacle obstacle, double padding)
    {
        robot::Shape &shape = obstacle.shape;
        switch (shape.type)
        {
            case robot::ShapeType::SPHERE:
            case robot::ShapeType::CAPSULE:
                shape.radius += padding;
                break;
            case robot::ShapeType::CYLINDER:
                shape.radius += padding;
                shape.length += 2.0 * padding;
                break;
            case robot::ShapeType::BOX:
                shape.size.array() += 2.0 * padding;
                break;
            case robot::ShapeType::MESH:
                break;
        }
        return obstacle;
    };
    // Each obstacle gets the padding, halved until the configuration and the goal stay free of it (a floor the
    // robot stands on gets none, a ball in the workspace all of it); meshes have no cheap exact offset.
    constexpr int HALVINGS = 6;
    std::vector<collision::Obstacle> inflated = snapshot->getObstacles();
    bool changed = false;
    for (collision::Obstacle &obstacle : inflated)
    {
        if (obstacle.shape.type == robot::ShapeType::MESH)
            continue;
        double padding = settings_.planningPadding;
        for (int k = 0; k <= HALVINGS; ++k, padding *= 0.5)
        {
            collision::Obstacle candidate = inflate(obstacle, padding);
            const auto alone = collision::SceneSnapshot::create({candidate});
            if (checkSpace_.checker->isValid(q, *alone) && checkSpace_.checker->isValid(setup_.goal, *alone))
            {
                obstacle = std::move(candidate);
                changed = true;
                break;
            }
        }
    }
    if (!changed)
        return snapshot;
    return collision::SceneSnapshot::create(std::move(inflated), snapshot->getRevision(), snapshot->getTimestamp());
}

trajectory::TrajectoryConstPtr ReplanManager::Impl::retime(const trajectory::Path &path,
                                                           const trajectory::JointState &from,
                                                           const collision::SceneSnapshot &snapshot) const
{
    trajectory::TrajectoryConstPtr blended = timeLaw_->compute(path, from);
    if (trajectoryValid(*blended, snapshot))
        return blended;
    trajectory::TrajectoryConstPtr exact = exactTimeLaw_->compute(path, from);
    return trajectoryValid(*exact, snapshot) ? exact : nullptr;
}

// ---------------------------------------------------------------------------------------------------------------
// Replanning: compute from the look-ahead configuration, then join the result to the robot's trajectory.
std::optional<PendingReplan> ReplanManager::Impl::replanCompute(double time)
{
    if (state_.load() != ManagerState::RUNNING)
        return std::nullopt;
    const CheckResultPtr check = std::atomic_load(&check_);
    const PlanPtr plan = std::atomic_load(&active_);
    if (!check || check->pathVersion != plan->pathVersion)
        return std::nullopt;  // the replanner reads only what was checked on the current path
    auto &replanner = *setup_.replanner;
    if (replanner.getTrigger() == planners::ReplanTrigger::ON_OBSTRUCTION && !check->blocked())
        return std::nullopt;

    const ExecutionState state = copyState();
    const trajectory::Path &path = *check->path;
    // Latency compensation: replan from where the robot will be after the look-ahead, on the checked path, never
    // behind the robot and never at or past the obstruction.
    const double tauAhead = state.tau + settings_.effectiveLookahead() * state.scaling;
    double s = plan->trajectory->pathAbscissa(tauAhead - plan->switchTime);
    // And no nearer than where the robot would stop braking from there: the new path may turn sharply at the
    // replanning configuration, and a robot that cannot slow down for the corner in time could not follow it.
    s = std::max(s, plan->trajectory->stoppingAbscissa(tauAhead - plan->switchTime));
    s = std::clamp(s, check->robot.abscissa, path.length());
    if (check->blocked())
        s = std::min(s, std::max(check->robot.abscissa, check->blockedAbscissa - settings_.stopMargin));
    // The check follows the commanded states, which a transition onto a new path takes off the polyline (their
    // abscissae only interpolated): the polyline up to s may be blocked where the trajectory is not, or before
    // the abscissa the check found blocked. Replanning from a configuration in collision cannot succeed.
    const double polylineBlocked = firstBlockedOnPath(path, check->robot.abscissa, s, *check->snapshot);
    if (polylineBlocked < INF)
        s = std::max(check->robot.abscissa, polylineBlocked - settings_.stopMargin);
    PendingReplan pending;
    pending.startTime = time;
    pending.obstructed = check->blocked();
    pending.pathVersion = check->pathVersion;
    pending.replanAbscissa = s;
    pending.replanConfiguration = path.pointAt(s);
    pending.check = check;
    // The request's path: from the configuration, along the polyline from abscissa `along` (in its segment) on.
    double along = s;
    std::size_t segment = path.segmentAt(s);
    // Blocked right at the robot's projection (the robot is off the polyline): replan from the state the robot's
    // own trajectory will be in, and join the new path straight to it (no polyline waypoints in between).
    bool offPath = false;
    if (polylineBlocked <= s)
    {
        const Eigen::VectorXd ahead = plan->trajectory->stateAt(tauAhead - plan->switchTime).position;
        if (!checkSpace_.checker->isValid(ahead, *check->snapshot))
            return std::nullopt;  // nowhere free to replan from; the scene check brakes if it must
        offPath = true;
        pending.replanConfiguration = ahead;
        pending.replanAbscissa = -INF;
        const trajectory::Projection projection = path.project(ahead);
        along = projection.abscissa;
        segment = projection.segment;
    }

    const auto &si = replanner.getSpaceInformation();
    auto request = planners::ReplanRequest();
    auto current = std::make_shared<og::PathGeometric>(si);
    auto append = [&](const Eigen::VectorXd &q) {
        ob::State *st = si->allocState();
        robot::fromEigen(*si->getStateSpace(), q, st);
        current->append(st);
        si->freeState(st);
    };
    append(pending.replanConfiguration);
    std::size_t k = segment;
    if (offPath)
    {
        // The edge onto the polyline is no segment the check saw: check it here.
        const Eigen::VectorXd &next = path.waypoint(k + 1);
        const double length = (next - pending.replanConfiguration).norm();
        if (length > trajectory::Path::DUPLICATE_TOLERANCE)
        {
            append(next);
            const bool free =
                checkSpace_.motionValidator->checkMotion(pending.replanConfiguration, next, *check->snapshot);
            request.edgeCosts.push_back(free ? length : INF);
        }
        ++k;
    }
    const std::size_t blockedSegment = polylineBlocked < INF
                                           ? std::min(path.segmentAt(polylineBlocked), path.segmentCount() - 1)
                                           : path.segmentCount();  // none
    for (; k < path.segmentCount(); ++k)
    {
        if (path.abscissa(k + 1) - along <= trajectory::Path::DUPLICATE_TOLERANCE)
            continue;
        append(path.waypoint(k + 1));
        const bool blocked = check->edgeCosts[k] == INF || k == blockedSegment;
        request.edgeCosts.push_back(blocked ? INF : path.abscissa(k + 1) - std::max(along, path.abscissa(k)));
    }
    if (current->getStateCount() < 2)
        return std::nullopt;  // at the goal already
    request.path = current;
    request.snapshotRevision = check->revision;
    const collision::SceneSnapshotPtr planning = planningSnapshot(check->snapshot, pending.replanConfiguration);
    replannerChecker_->setSnapshot(planning);
    // With the goal in collision there is no path: the replanner is not called (OMPL's planners would spend the
    // whole budget waiting for a valid goal sample, 10 ms per termination check).
    const bool goalBlocked = !checkSpace_.checker->isValid(setup_.goal, *planning);

    emit({EventType::REPLAN_STARTED, time, planners::ReplanStatus::FAILED, 0.0, check->revision, check->pathVersion});
    const auto wallStart = Clock::now();
    const double cpuStart = threadCpuTime();
    ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
    if (settings_.budget == BudgetMode::WORK)
    {
        auto count = std::make_shared<std::atomic<std::size_t>>(0);
        const std::size_t limit = settings_.workBudget;
        ptc = ob::PlannerTerminationCondition([count, limit] { return ++*count > limit; });
    }
    else
        ptc = ob::timedPlannerTerminationCondition(settings_.effectiveReplanBudget());
    {
        std::scoped_lock lock(ptcMutex_);
        runningPtc_ = &ptc;
        if (stopRequested_)
            ptc.terminate();
    }
    bool fault = false;
    try
    {
        if (!goalBlocked)  // else the result stays FAILED, its default
            pending.result = replanner.replan(request, ptc);
    }
    catch (const std::exception &e)
    {
        fault = true;
        OMPL_WARN("ReplanManager: replanner %s threw: %s", replanner.getName().c_str(), e.what());
    }
    catch (...)
    {
        fault = true;
    }
    {
        std::scoped_lock lock(ptcMutex_);
        runningPtc_ = nullptr;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - wallStart).count();
    const double cpu = threadCpuTime() - cpuStart;
    pending.duration =
        settings_.clock == ClockMode::SIMULATED && settings_.budget == BudgetMode::WORK ? settings_.effectiveReplanBudget()
                                                                                         : wall;
    if (fault)
    {
        pending.result = {};
        pending.result.status = planners::ReplanStatus::FAILED;
    }
    {
        std::scoped_lock lock(statsMutex_);
        ++stats_.replanCalls;
        stats_.replanTimes.push_back(wall);
        stats_.replanCpuTimes.push_back(cpu);
        if (pending.obstructed)
        {
            ++stats_.obstructedReplanCalls;
            stats_.obstructedReplanTimes.push_back(wall);
        }
        if (fault)
            ++stats_.replannerFaults;
        if (wall > 1.1 * settings_.effectiveReplanBudget() + 0.005)
            ++stats_.replanOverruns;
    }
    if (fault)
        emit({EventType::REPLANNER_FAULT, time, planners::ReplanStatus::FAILED, wall, check->revision,
              check->pathVersion});
    if (wall > 1.1 * settings_.effectiveReplanBudget() + 0.005)
    {
        // Whether the replanner kept working past its budget or its thread waited for a core meanwhile.
        OMPL_WARN("ReplanManager: replan() of %s took %.1f ms (budget %.1f ms), %.1f ms of them on the CPU of the "
                  "calling thread",
                  replanner.getName().c_str(), 1e3 * wall, 1e3 * settings_.effectiveReplanBudget(), 1e3 * cpu);
        emit({EventType::REPLAN_OVERRUN, time, pending.result.status, wall, check->revision, check->pathVersion});
    }
    return pending;
}

bool ReplanManager::Impl::validateReplannedPath(const og::PathGeometric &path, const Eigen::VectorXd &start,
                                                const collision::SceneSnapshot &snapshot, std::string &why) const
{
    const auto &space = *setup_.replanner->getSpaceInformation()->getStateSpace();
    if (path.getStateCount() < 1)
        return why = "empty path", false;
    const Eigen::VectorXd first = robot::toEigen(space, path.getState(0));
    if ((first - start).norm() > 1e-9)
        return why = "it does not start at the replanning configuration", false;
    const Eigen::VectorXd last = robot::toEigen(space, path.getState(path.getStateCount() - 1));
    if ((last - setup_.goal).norm() > settings_.goalTolerance)
        return why = "it does not end at the goal", false;
    Eigen::VectorXd previous = first;
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
    {
        const Eigen::VectorXd q = robot::toEigen(space, path.getState(i));
        if (!q.allFinite() || !setup_.robot->satisfiesBounds(q))
            return why = "state " + std::to_string(i) + " is out of bounds", false;
        if (!checkSpace_.checker->isValid(q, snapshot))
            return why = "state " + std::to_string(i) + " is in collision", false;
        if (i > 0 && !checkSpace_.motionValidator->checkMotion(previous, q, snapshot))
            return why = "segment " + std::to_string(i - 1) + " is in collision", false;
        previous = q;
    }
    return true;
}

void ReplanManager::Impl::replanDeliver(PendingReplan &pending, double time)
{
    const auto status = pending.result.status;
    emit({EventType::REPLAN_FINISHED, time, status, pending.duration, pending.check->revision, pending.pathVersion});
    if (status != planners::ReplanStatus::NEW_PATH || !pending.result.path || state_.load() != ManagerState::RUNNING)
        return;
    std::string why;
    const auto &snapshot = *pending.check->snapshot;
    if (!validateReplannedPath(*pending.result.path, pending.replanConfiguration, snapshot, why))
    {
        OMPL_WARN("ReplanManager: dropped the path of %s: %s", setup_.replanner->getName().c_str(), why.c_str());
        {
            std::scoped_lock lock(statsMutex_);
            ++stats_.replannerFaults;
        }
        emit({EventType::REPLANNER_FAULT, time, status, 0.0, pending.check->revision, pending.pathVersion});
        return;
    }
    {
        std::scoped_lock lock(statsMutex_);
        ++stats_.newPaths;
    }

    // The scene may have changed while the replanner ran: the motion the robot will execute is checked on the
    // newest snapshot, not only on the one the request cited (and the scene check checks it again on newer ones
    // until the switch).
    const collision::SceneSnapshotPtr newest = setup_.scene->snapshot();
    const collision::SceneSnapshot &current = *newest;

    // Join: from the robot's state a little ahead (where the switch will happen) along the checked path up to
    // the replanning configuration, then the new path; re-timed from that state.
    const PlanPtr base = std::atomic_load(&active_);
    const ExecutionState state = copyState();
    const double tauSwitch = state.tau + switchLead() * state.scaling;
    const double localSwitch = tauSwitch - base->switchTime;
    const trajectory::JointState from = base->trajectory->stateAt(localSwitch);
    std::vector<Eigen::VectorXd> waypoints = toWaypoints(*pending.result.path);
    const trajectory::Path &checked = *pending.check->path;
    std::vector<Eigen::VectorXd> joined;
    if (base->pathVersion == pending.pathVersion)
    {
        const auto projection = checked.project(from.position);
        if (projection.abscissa <= pending.replanAbscissa)
            for (std::size_t k = projection.segment + 1; k < checked.waypointCount(); ++k)
                if (checked.abscissa(k) < pending.replanAbscissa - trajectory::Path::DUPLICATE_TOLERANCE)
                    joined.push_back(checked.waypoint(k));
    }
    joined.insert(joined.end(), waypoints.begin(), waypoints.end());
    const trajectory::Path newPath(std::move(joined));
    const trajectory::Path startingHere = newPath.startFrom(from.position);
    // A connecting edge (the robot passed the replanning configuration) must be free too.
    if ((startingHere.waypoint(0) - startingHere.waypoint(std::min<std::size_t>(1, startingHere.waypointCount() - 1)))
                .norm() > 0.0 &&
        !checkSpace_.motionValidator->checkMotion(startingHere.waypoint(0),
                                                  startingHere.waypoint(std::min<std::size_t>(1, startingHere.waypointCount() - 1)),
                                                  current))
    {
        OMPL_DEBUG("ReplanManager: switch missed: the edge from the robot to the new path collides");
        emit({EventType::SWITCH_MISSED, time, status, 0.0, pending.check->revision, pending.pathVersion});
        return;
    }
    auto plan = std::make_shared<Plan>();
    plan->version = nextPlanVersion_++;
    plan->pathVersion = nextPathVersion_++;
    plan->baseVersion = base->version;
    plan->kind = Plan::Kind::NEW_PATH;
    plan->switchTime = tauSwitch;
    plan->trajectory = retime(startingHere, from, current);
    plan->checkedRevision = current.getRevision();
    if (!plan->trajectory)
    {
        OMPL_DEBUG("ReplanManager: switch missed: the new trajectory from speed %g collides (snapshot %llu)",
                   from.velocity.norm(), static_cast<unsigned long long>(current.getRevision()));
        emit({EventType::SWITCH_MISSED, time, status, 0.0, pending.check->revision, pending.pathVersion});
        return;
    }
    plan->path = std::make_shared<trajectory::Path>(plan->trajectory->path());
    publishPending(plan);
}

// ---------------------------------------------------------------------------------------------------------------
// Schedules.
void ReplanManager::Impl::runRealTime()
{
    const double execPeriod = 1.0 / settings_.executionRate;
    auto elapsed = [this] { return std::chrono::duration<double>(Clock::now() - startWall_).count(); };
    auto at = [this](double t) {
        return startWall_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
    };
    threads_.emplace_back([this, execPeriod, at] {
        std::size_t cycle = 0;
        while (!stopRequested_)
        {
            const double t = static_cast<double>(cycle) * execPeriod;
            executionStep(t, execPeriod);
            ++cycle;
            sleepUntil(at(static_cast<double>(cycle) * execPeriod));
        }
    });
    threads_.emplace_back([this, elapsed, at] {
        std::size_t cycle = 0;
        while (!stopRequested_)
        {
            const double t = elapsed();
            if (worldUpdate_)
                worldUpdate_(t);
            checkStep(t);
            deliverEvents();
            ++cycle;
            sleepUntil(at(static_cast<double>(cycle) / settings_.checkRate));
        }
    });
    threads_.emplace_back([this, elapsed, at] {
        std::size_t cycle = 0;
        while (!stopRequested_)
        {
            if (auto pending = replanCompute(elapsed()))
                replanDeliver(*pending, elapsed());
            ++cycle;
            sleepUntil(at(static_cast<double>(cycle) * settings_.replanPeriod));
        }
    });
}

void ReplanManager::Impl::runSimulated()
{
    // One thread, virtual time. Ticks are integers of the execution period so the order is exact.
    const double dt = 1.0 / settings_.executionRate;
    const auto checkEvery = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(settings_.executionRate / settings_.checkRate)));
    const auto replanEvery = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(settings_.replanPeriod / dt)));
    std::optional<PendingReplan> inFlight;
    double deliverAt = 0.0;
    std::size_t nextReplanTick = replanEvery;
    try
    {
        for (std::size_t tick = 0; !stopRequested_; ++tick)
        {
            const double t = static_cast<double>(tick) * dt;
            if (inFlight && t >= deliverAt)
            {
                replanDeliver(*inFlight, t);
                inFlight.reset();
            }
            if (tick % checkEvery == 0)
            {
                if (worldUpdate_)
                    worldUpdate_(t);
                checkStep(t);
            }
            if (!inFlight && tick >= nextReplanTick)
            {
                inFlight = replanCompute(t);
                if (inFlight)
                {
                    deliverAt = t + inFlight->duration;
                    nextReplanTick = std::max(tick + replanEvery,
                                              static_cast<std::size_t>(std::ceil(deliverAt / dt - 1e-9)));
                }
                else
                    nextReplanTick = tick + replanEvery;
            }
            executionStep(t, dt);
            deliverEvents();
        }
    }
    catch (const std::exception &e)
    {
        OMPL_ERROR("ReplanManager: simulated run stopped: %s", e.what());
        finish(ManagerState::FAILED);
    }
}

// ---------------------------------------------------------------------------------------------------------------
ReplanManager::ReplanManager(ManagerSetup setup) : impl_(std::make_unique<Impl>(std::move(setup)))
{
}

ReplanManager::~ReplanManager()
{
    stop();
}

void ReplanManager::setCommandSink(CommandSink sink)
{
    impl_->sink_ = std::move(sink);
}

void ReplanManager::addObserver(EventObserver observer)
{
    impl_->observers_.push_back(std::move(observer));
}

void ReplanManager::setWorldUpdate(WorldUpdate update)
{
    impl_->worldUpdate_ = std::move(update);
}

void ReplanManager::start()
{
    impl_->start();
}

void ReplanManager::stop() noexcept
{
    impl_->stop();
}

bool ReplanManager::waitForCompletion(double timeout)
{
    return impl_->waitForCompletion(timeout);
}

ManagerState ReplanManager::run()
{
    start();
    waitForCompletion();
    stop();
    return getState();
}

ManagerState ReplanManager::getState() const
{
    return impl_->state_.load();
}

void ReplanManager::setSpeedScaling(double scaling)
{
    impl_->setSpeedScaling(scaling);
}

Command ReplanManager::getLatestCommand() const
{
    return impl_->latestCommand();
}

double ReplanManager::getTime() const
{
    return impl_->now_.load();
}

ManagerStatistics ReplanManager::getStatistics() const
{
    return impl_->statistics();
}

std::vector<Eigen::VectorXd> ReplanManager::getCurrentPath() const
{
    const auto plan = std::atomic_load(&impl_->active_);
    return plan ? plan->path->waypoints() : std::vector<Eigen::VectorXd>{};
}

std::vector<Eigen::VectorXd> ReplanManager::getInitialPath() const
{
    return impl_->initialPath_;
}

const ManagerSettings &ReplanManager::getSettings() const
{
    return impl_->settings_;
}

void ReplanManager::executionStep(double time, double dt)
{
    impl_->executionStep(time, dt);
}

void ReplanManager::checkStep(double time)
{
    impl_->checkStep(time);
}

void ReplanManager::replanStep(double time)
{
    if (auto pending = impl_->replanCompute(time))
        impl_->replanDeliver(*pending, time);
}
}  // namespace ompl_replan::manager
