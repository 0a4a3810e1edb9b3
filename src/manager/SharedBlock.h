// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// What passes between the manager's parts (docs/architecture.md, "The manager's parts"): plans, check results and
// the robot's state. Every type here is immutable once published, or guarded by its own short lock.
#ifndef OMPL_REPLAN_MANAGER_SHARED_BLOCK_
#define OMPL_REPLAN_MANAGER_SHARED_BLOCK_

#include "ompl_replan/collision/Prediction.h"
#include "ompl_replan/collision/SceneSnapshot.h"
#include "ompl_replan/trajectory/Path.h"
#include "ompl_replan/trajectory/Trajectory.h"

#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace ompl_replan::manager::detail
{
constexpr double INF = std::numeric_limits<double>::infinity();

/** A trajectory the execution step follows, from time-law instant switchTime on. Immutable but for its claim. */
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
    /** A brake: the speed scaling its trajectory was built from (Trajectory::stoppingTrajectory(t, scaling)). It is
        followed at scaling 1, so that it decelerates with the whole limits; until it is switched to, the execution
        step holds the scaling at this value, so that the switch is continuous. */
    double brakeScaling{1.0};
    /** The speed scaling the execution step applies from the switch on; none: the applied one carries on. A brake:
        1 (see brakeScaling). A resume: the user's request within the separation's limit when it was built; its
        trajectory starts at the braking velocity divided by it, so that the switch is continuous and the robot does
        not speed up past the limit while the scaling comes down to it. */
    std::optional<double> switchScaling;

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
    bool open() const
    {
        return claim.load() == Claim::OPEN;
    }
    /** Whether this plan was built on \e base and is newer than it (the only kind of plan that may follow it). */
    bool follows(const Plan &base) const
    {
        return version > base.version && baseVersion == base.version;
    }
};
using PlanPtr = std::shared_ptr<const Plan>;

/** The execution step's published state. */
struct ExecutionState
{
    double time{0.0};
    double tau{0.0};
    double scaling{1.0};
    /** The scaling the applied one moves toward (the user's request within the safety limit). */
    double targetScaling{1.0};
    std::uint64_t planVersion{0};
    Eigen::VectorXd q, qd, qdd;
};

/** The speed scaling that speed and separation monitoring allows: written by the path check, read by the execution
    step, which moves the applied scaling toward the smaller of it and the user's request. */
struct SafetyLimit
{
    std::atomic<double> scaling{1.0};
};

/** When the robot will be at the instants of a trajectory that starts at time-law instant \e start: the robot is at
    instant \e tau at manager time \e time and the time law runs at the applied scaling, moving toward the target
    one. Future scalings lie between the two, so an instant \e local of the trajectory is reached in the window
    [earliest(local), latest(local)] (unbounded when the robot is stopping). */
struct Timing
{
    double time{0.0};
    double tau{0.0};
    double scaling{1.0};
    double targetScaling{1.0};
    double start{0.0};

    /** The timing of the plan the robot follows in \e state (whose trajectory starts at \e start). */
    static Timing of(const ExecutionState &state, double start)
    {
        return {state.time, state.tau, state.scaling, state.targetScaling, start};
    }
    /** The same robot on a brake, which is followed at scaling 1 (Plan::brakeScaling). */
    Timing unscaled() const
    {
        Timing timing = *this;
        timing.scaling = timing.targetScaling = 1.0;
        return timing;
    }
    /** The same robot, for a trajectory that starts at instant \e begin. */
    Timing startingAt(double begin) const
    {
        Timing timing = *this;
        timing.start = begin;
        return timing;
    }
    double earliest(double local) const
    {
        const double fastest = std::max(scaling, targetScaling);
        const double a = ahead(local);
        return a <= 0.0 ? time : fastest > 1e-3 ? time + a / fastest : INF;  // held at scaling 0: never gets there
    }
    double latest(double local) const
    {
        const double slowest = std::min(scaling, targetScaling);
        return slowest > 1e-3 ? time + ahead(local) / slowest : INF;
    }

private:
    double ahead(double local) const
    {
        return std::max(0.0, start + local - tau);
    }
};

/** What the scene check found on one path version against one snapshot. Immutable once published. */
struct CheckResult
{
    std::uint64_t pathVersion{0};
    std::uint64_t revision{0};
    collision::SceneSnapshotPtr snapshot;
    /** The snapshot predicted over the check horizon from the check's time. */
    std::shared_ptr<const collision::PredictedScene> predicted;
    /** The robot's timing when it was checked (start: 0; Timing::of() a plan's switch time for its trajectory). */
    Timing timing;
    std::shared_ptr<const trajectory::Path> path;
    trajectory::Projection robot;
    /** Per segment of path: its length when free, +inf when obstructed (segments behind the robot: length). */
    std::vector<double> edgeCosts;
    /** Abscissa of the first obstructed point ahead of the robot, +inf when the path is free. */
    double blockedAbscissa{INF};
    /** The robot brakes or stands, and a moving obstacle is predicted to reach it there. */
    bool threatened{false};
    bool blocked() const
    {
        return blockedAbscissa < INF;
    }
};
using CheckResultPtr = std::shared_ptr<const CheckResult>;

/** The robot's state as the execution step last commanded it: written by it every cycle, copied by the others,
    each under one short lock (the vectors are preallocated: copying into them does not allocate). */
class RobotStateChannel
{
public:
    void reset(const Eigen::VectorXd &q)
    {
        std::scoped_lock lock(mutex_);
        state_.q = q;
        state_.qd = Eigen::VectorXd::Zero(q.size());
        state_.qdd = Eigen::VectorXd::Zero(q.size());
    }
    void setPlan(std::uint64_t planVersion, double scaling)
    {
        std::scoped_lock lock(mutex_);
        state_.planVersion = planVersion;
        state_.scaling = scaling;
    }
    void write(double time, double tau, double scaling, double targetScaling, std::uint64_t planVersion,
               const Eigen::VectorXd &q, const Eigen::VectorXd &qd, const Eigen::VectorXd &qdd)
    {
        std::scoped_lock lock(mutex_);
        state_.time = time;
        state_.tau = tau;
        state_.scaling = scaling;
        state_.targetScaling = targetScaling;
        state_.planVersion = planVersion;
        state_.q = q;
        state_.qd = qd;
        state_.qdd = qdd;
    }
    double scaling() const
    {
        std::scoped_lock lock(mutex_);
        return state_.scaling;
    }
    ExecutionState copy() const
    {
        std::scoped_lock lock(mutex_);
        return state_;
    }

private:
    mutable std::mutex mutex_;
    ExecutionState state_;
};
}  // namespace ompl_replan::manager::detail

#endif
