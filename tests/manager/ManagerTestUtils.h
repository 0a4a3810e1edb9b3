// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Shared pieces of the manager tests: a 3D point robot in a box, a recording command sink and event observer,
// a scripted replanner (straight-line first path, then a chosen misbehaviour in replan()), and the checks run on
// recorded commands (limits, continuity, collisions).
#ifndef OMPL_REPLAN_TESTS_MANAGER_TEST_UTILS_
#define OMPL_REPLAN_TESTS_MANAGER_TEST_UTILS_

#include <ompl_replan/collision/FCLStateValidityChecker.h>
#include <ompl_replan/collision/Scene.h>
#include <ompl_replan/collision/SpaceInformation.h>
#include <ompl_replan/manager/ReplanManager.h>
#include <ompl_replan/planners/Replanner.h>
#include <ompl_replan/robot/RobotModel.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace ompl_replan::test
{
constexpr double RADIUS = 0.05;
constexpr double VMAX = 1.0;
constexpr double AMAX = 2.0;
constexpr double LO = 0.0;
constexpr double HI = 4.0;

/** One recorded command. */
struct Sample
{
    double t;
    Eigen::VectorXd q, qd, qdd;
};

/** Records every command and event (the sink runs in the execution step, the observer off it; both are read
    after the run, once the threads are joined). */
struct Recorder
{
    std::vector<Sample> samples;
    std::mutex eventMutex;
    std::vector<manager::Event> events;

    void attach(manager::ReplanManager &mgr);
    std::size_t count(manager::EventType type);
    /** Time of the first event of \e type at or after \e after, or -1. */
    double firstTime(manager::EventType type, double after = -1.0);
};

/** The world of the tests: a 3D point robot (radius 0.05, box [0, length + 1] x [0, 4] x [0, 4], vmax 1,
    amax 2), an empty scene, a query of \e length along x through the middle of the box, from x = 0.5. */
struct World
{
    robot::RobotModelPtr model;
    std::shared_ptr<collision::Scene> scene;
    collision::CollisionSpaceInformation space;
    Eigen::VectorXd start, goal;

    explicit World(double length = 3.0);
    /** A setup with FromScratch (RRTConnect), simulated clock, WORK budget. */
    manager::ManagerSetup fromScratchSetup(std::size_t workBudget = 5000);
    /** A setup around the replanner \e replanner makes (on the manager's planning space). */
    manager::ManagerSetup setupWith(manager::ReplannerFactory replanner);
};

/** A factory that makes an \e R on the manager's space from (si, args...) and keeps it in \e out, for the test to
    read once the manager is made. */
template <typename R, typename... Args>
manager::ReplannerFactory keepIn(std::shared_ptr<R> &out, Args... args)
{
    return [&out, args...](const ompl::base::SpaceInformationPtr &si) {
        out = std::make_shared<R>(si, args...);
        return out;
    };
}

/** Samples in [from, to) in collision with \e snapshot (by the robot model, with an FCL checker). */
std::vector<double> collidingTimes(const World &world, const std::vector<Sample> &samples,
                                   const collision::SceneSnapshot &snapshot, double from, double to);

/** Pose of an axis-aligned box or sphere centre. */
Eigen::Isometry3d at(double x, double y, double z);

/** A point at \e fraction of the length of a polyline. */
Eigen::VectorXd pointAlong(const std::vector<Eigen::VectorXd> &path, double fraction);

/** A replanner whose first solve() returns the straight segment from start to goal (the tests use it in free
    space) and whose replan() misbehaves as asked. */
class ScriptedReplanner : public planners::Replanner
{
public:
    enum class Mode
    {
        /** Loops until ptc is true, then returns TIMEOUT. */
        LOOP_UNTIL_PTC,
        /** Sleeps in 1 ms steps until ptc is true, then returns TIMEOUT. */
        SLEEP_UNTIL_PTC,
        /** Throws std::runtime_error. */
        THROW,
        /** Returns a path that starts 0.3 off the replanning configuration. */
        WRONG_START,
        /** Returns the straight segment from the replanning configuration to the goal, whatever is there. */
        STRAIGHT,
        /** Returns a path from the replanning configuration through detourCorner (detourOffset from it) to the
            goal. */
        DETOUR
    };
    ScriptedReplanner(const ompl::base::SpaceInformationPtr &si, Mode mode,
                      planners::ReplanTrigger trigger = planners::ReplanTrigger::ON_OBSTRUCTION);

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    planners::ReplanResult replan(const planners::ReplanRequest &request,
                                  const ompl::base::PlannerTerminationCondition &ptc) override;

    Mode mode;
    std::atomic<bool> inside{false};
    std::atomic<std::size_t> calls{0};
    std::atomic<std::size_t> returned{0};
    /** The replanning configuration of every call, in order (read them once replan() has returned). */
    std::vector<Eigen::VectorXd> configurations;
    /** The corner of the last DETOUR path (read it once replan() has returned). */
    Eigen::VectorXd detourCorner;
    /** Called at the start of every replan() (with a manual clock: the robot moves on while it plans). */
    std::function<void()> duringReplan;
    /** Where the DETOUR corner is, from the replanning configuration (x, y, z). */
    Eigen::Vector3d detourOffset{0.5, 0.6, 0.0};
};

/** FNV-1a over bytes. */
class Hash
{
public:
    void add(const void *data, std::size_t size);
    void add(double v)
    {
        add(&v, sizeof v);
    }
    void add(const Eigen::VectorXd &v)
    {
        for (Eigen::Index i = 0; i < v.size(); ++i)
            add(v[i]);
    }
    std::uint64_t value() const
    {
        return h_;
    }

private:
    std::uint64_t h_{1469598103934665603ull};
};
}  // namespace ompl_replan::test

#endif
