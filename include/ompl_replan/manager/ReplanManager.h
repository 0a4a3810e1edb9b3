// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_REPLAN_MANAGER_
#define OMPL_REPLAN_MANAGER_REPLAN_MANAGER_

#include "ompl_replan/detail/EnumNames.h"
#include "ompl_replan/manager/Events.h"
#include "ompl_replan/manager/ManagerSettings.h"
#include "ompl_replan/manager/ManagerSetup.h"
#include "ompl_replan/planners/Replanner.h"
#include "ompl_replan/robot/RobotModel.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <vector>

namespace ompl_replan::manager
{
/** \brief One command to the robot controller. */
struct Command
{
    double time{0.0};
    Eigen::VectorXd position;
    Eigen::VectorXd velocity;
    Eigen::VectorXd acceleration;
};

/** \brief The controller side: called every execution cycle with (t, q, qd, qdd). It runs inside the execution
    step, so it must be quick; its duration counts in the cycle (overruns are reported, not hidden). */
using CommandSink =
    std::function<void(double t, const Eigen::VectorXd &q, const Eigen::VectorXd &qd, const Eigen::VectorXd &qdd)>;

/** \brief Called before each scene check with the manager time, in the loop that checks (to move simulated
    obstacles in step with the simulated clock). */
using WorldUpdate = std::function<void(double t)>;

/** \brief Where a run of a ReplanManager stands (ReplanManager::getState()). */
enum class ManagerState
{
    /** start() has not been called yet. */
    IDLE,
    /** start() found the first path; the loops run. */
    RUNNING,
    /** The robot reached the goal; the loops stop. */
    GOAL_REACHED,
    /** The run failed (EventType::FAILED: time limit, or no way to the goal); the loops stop. */
    FAILED,
    /** stop() ended the run before the goal. */
    STOPPED
};

constexpr const char *toString(ManagerState s)
{
    constexpr const char *names[] = {"idle", "running", "goal reached", "failed", "stopped"};
    return ompl_replan::detail::enumName<ManagerState::STOPPED>(s, names);
}

/** \brief Counters of a run (read after it ends, or at any time as an approximate view). */
struct ManagerStatistics
{
    std::size_t replanCalls{0};
    std::size_t obstructedReplanCalls{0};
    /** Duration of every replan() call (s), and of those made while the path was obstructed. */
    std::vector<double> replanTimes;
    std::vector<double> obstructedReplanTimes;
    /** CPU time of the calling thread during each call (s), in the order of replanTimes: a call that lasted much
        longer than its CPU time waited for a core (other workers of a multi-threaded replanner are not counted; on a
        virtual machine that reports no steal time, a vCPU the host takes away still counts as CPU time). */
    std::vector<double> replanCpuTimes;
    /** Collision checks each call made through the replanner's SpaceInformation (BudgetMode::WORK's unit), in the
        order of replanTimes, whatever the budget mode; and the checks refused because the work budget was spent. */
    std::vector<std::size_t> replanChecks;
    std::size_t refusedChecks{0};
    /** Paths reported during calls (planners::IntermediatePaths) and published before their call ended
        (EventType::REPORTED_PATH). */
    std::size_t reportedPaths{0};
    /** Valid new paths not switched to: not shorter than the current one by ManagerSettings::switchMargin. */
    std::size_t pathsWithinMargin{0};
    std::size_t newPaths{0};
    std::size_t pathSwitches{0};
    std::size_t stops{0};
    std::size_t replannerFaults{0};
    std::size_t replanOverruns{0};
    std::size_t missedSwitches{0};
    std::size_t cycleOverruns{0};
    std::size_t speedScalingClamps{0};
    /** Escape paths taken (EventType::ESCAPE_STARTED). */
    std::size_t escapes{0};
    /** Protective stops for people (EventType::SEPARATION_STOP). */
    std::size_t separationStops{0};
    /** From first obstruction of a path to the switch onto a valid path (s), per obstruction. */
    std::vector<double> obstructionToPathTimes;
    double executionTime{0.0};
    /** The length of the first path (joint space). */
    double initialPathLength{0.0};
};

/** \brief Runs a robot to its goal while the scene changes: trajectory execution, scene checking and replanning
    at the same time (design.md section 4).

    Three steps over data they own plus a small shared block: executionStep() samples the current trajectory and
    hands the command to the sink; checkStep() takes the latest scene snapshot, checks the rest of the path from
    the robot's position and publishes per-edge validity tagged with the path version and snapshot revision (and
    prepares a braking trajectory when the robot must stop before an obstruction, or a resume when it clears);
    replanStep() calls the replanner from the configuration the robot will reach after the look-ahead, checks
    what it returns, joins it to the robot's trajectory and re-times it from the robot's state there. Each step is
    a part of its own (src/manager/, docs/architecture.md); this class assembles them.

    Every trajectory switch is spliced at a future instant of the current trajectory, computed off the execution
    step: the new trajectory starts from the current one's state at that instant, so the motion is continuous in
    position and velocity, and the execution step only swaps a pointer.

    Schedules: ClockMode::REAL_TIME runs one thread per loop on the wall clock; ClockMode::SIMULATED runs the same
    steps in one thread on a virtual clock (replan results arrive after the call's measured wall time, or after
    its share of the budget with BudgetMode::WORK, and so do the paths a replanner reports on the way). */
class ReplanManager
{
public:
    /** \brief Validates everything (settings, dimensions, bounds, start and goal free on the current snapshot),
        builds the planning space and makes the replanner on it; throws ompl_replan::Exception naming what is
        wrong. */
    explicit ReplanManager(ManagerSetup setup);
    ~ReplanManager();
    ReplanManager(const ReplanManager &) = delete;
    ReplanManager &operator=(const ReplanManager &) = delete;

    void setCommandSink(CommandSink sink);
    void addObserver(EventObserver observer);
    void setWorldUpdate(WorldUpdate update);

    /** \brief Plans the first path and starts the loops (threads in real time; one thread for the simulated
        clock). The first path avoids what the moving obstacles sweep over the check horizon, as every replanned
        path does; when the replanner finds none there, it plans again around where they are now (the path check
        then holds the robot at the start until the path's timed motion is free, and replans meanwhile). Throws if
        no first path is found either way or if already started. */
    void start();
    /** \brief Stops every loop and joins the threads (within about one replanning period: a running replan() is
        terminated). Idempotent; noexcept. */
    void stop() noexcept;
    /** \brief Blocks until the goal is reached, the episode fails or stop() is called; false on \e timeout
        (wall seconds, negative: no timeout). */
    bool waitForCompletion(double timeout = -1.0);
    /** \brief start() then waitForCompletion(); returns the final state. */
    ManagerState run();

    ManagerState getState() const;
    /** \brief Requested speed scaling in [0, 1] (NaN or outside: clamped and reported). Any thread. The applied
        scaling follows it at ManagerSettings::speedScalingRate. */
    void setSpeedScaling(double scaling);
    /** \brief The speed scaling applied in the latest command (the request, within the limit speed and separation
        monitoring sets, reached at the allowed rate; 1 while a brake runs). Any thread. */
    double getSpeedScaling() const;
    /** \brief The latest command (copied under a short lock). */
    Command getLatestCommand() const;
    /** \brief Manager time (s) since start. */
    double getTime() const;
    ManagerStatistics getStatistics() const;
    /** \brief The path the robot follows now (joint-space waypoints). */
    std::vector<Eigen::VectorXd> getCurrentPath() const;
    /** \brief The first path found by start(). */
    std::vector<Eigen::VectorXd> getInitialPath() const;
    const ManagerSettings &getSettings() const;
    /** \brief The replanner (made by ManagerSetup::replanner), e.g. to read its PlannerData after a run. */
    planners::ReplannerPtr getReplanner() const;
    /** \brief The planning space the replanner plans on. Its checker's snapshot is switched before every replan()
        call; check states on explicit snapshots (FCLStateValidityChecker::isValid(q, snapshot)). */
    const collision::CollisionSpaceInformation &getSpaceInformation() const;

    /** \brief The steps, for tests and custom schedules. Each must be called from one thread at a time. */
    void executionStep(double time, double dt);
    void checkStep(double time);
    void replanStep(double time);

private:
    class Impl;
    std::unique_ptr<Impl> impl_;
};
}  // namespace ompl_replan::manager

#endif
