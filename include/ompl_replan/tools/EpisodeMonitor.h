// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_EPISODE_MONITOR_
#define OMPL_REPLAN_TOOLS_EPISODE_MONITOR_

#include "ompl_replan/collision/Scene.h"
#include "ompl_replan/manager/ReplanManager.h"
#include "ompl_replan/robot/RobotModel.h"
#include "ompl_replan/safety/SeparationMonitoring.h"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief Options of an EpisodeMonitor. */
struct EpisodeMonitorOptions
{
    /** The robot stands still when the joint-space norm of its commanded velocity is below this. */
    double stillVelocity{1e-3};
    /** Rate (Hz, of command time) at which the clearance to the true scene is computed; 0: never. */
    double clearanceRate{50.0};
    /** Obstacles left out of the clearance (not out of the collision count): the floor or table the robot stands
        on, which would otherwise set the minimum. */
    std::set<std::string> clearanceIgnored;
    /** Commands the buffer between the sink and update() holds (older ones are never overwritten: when it is
        full, new commands are dropped and counted in EpisodeMonitor::getNumDropped()). */
    std::size_t bufferSize{8192};
    /** Speed and separation monitoring of the people of the true scene (collision::Obstacle::human): the
        parameters (runEpisode() passes manager::ManagerSettings::separation) ... */
    safety::SeparationParameters separation;
    /** ... and T_r (s) where separation.reactionTime is negative (manager::ManagerSettings::separationReactionTime(),
        which runEpisode() passes; the default is that of default settings). */
    double separationReactionTime{manager::ManagerSettings{}.separationReactionTime()};
    /** A person is near the robot when closer than this (m, >= 0) to some link: getMaxSpeedNearHuman() counts
        those commands. Default 0.5 m, where ISO 13855's approach speed changes (2 m/s below, 1.6 m/s above). */
    double nearHumanDistance{0.5};
};

/** \brief One collision onset: a robot link starts touching an obstacle of the true scene. */
struct CollisionRecord
{
    double time{0.0};
    std::string obstacle;
    /** The links touching it at that command (every link of the model is checked, not only the tool). */
    std::vector<std::string> links;
    /** Joint-space norm of the commanded velocity. */
    double speed{0.0};
    /** True when the robot was standing still (speed below EpisodeMonitorOptions::stillVelocity). */
    bool stopped{false};
};

/** \brief Collision accounting and motion measures of an episode, against the true scene, with every robot link.

    The command sink (sink(), or record()) only copies (t, q, qd) into a preallocated single-producer
    single-consumer buffer: no lock, no allocation, no collision check in the execution step. update() then
    checks the buffered commands against the true scene's current snapshot. Call it right before the world moves
    (first thing in the world update), so that commands are checked against the world they were executed in;
    in the simulated clock this is exact, in real time the scene may have moved by up to one check period. Call
    finish() after the episode to check the rest.

    An onset is counted per obstacle: when a command touches an obstacle that the previous command did not touch,
    whatever link touches it. It goes to getCollisions() when the robot moves, to getCollisionsStopped() when it
    stands still. The clearance (FCL distance from every link to the nearest obstacle) is computed at
    EpisodeMonitorOptions::clearanceRate and at every contact (0). Lengths are summed over consecutive commands:
    joint space and the tool tip's Cartesian position.

    People (obstacles of the true scene marked human) are assessed at every command with safety::SeparationMonitor
    (EpisodeMonitorOptions::separation and separationReactionTime), with the commanded joint velocity as the
    velocity at scaling 1 (so S_p is that of the speed the robot really has) and, as its stopping time, the time
    to brake that velocity along the path at the joints' full acceleration limits (max_i |qd_i| / a_max,i; the
    manager brakes at its whole limits). The true scene is exact: its people are not aged (the assessment's time
    is their stamp, the world's last update). From that:
    - getMinimumSeparation(): the smallest distance between a robot link and a person (+inf without people);
    - getSsmViolationTime(): the time (the command intervals ending at the command) the robot moved (commanded
      joint speed at or above EpisodeMonitorOptions::stillVelocity) while some link was closer to some person
      than S_p;
    - getMaxSpeedNearHuman(): the largest speed of any point of any link (the bound |v| + |w| r of the link's
      origin speed v, turn rate w and radius r) at commands where a person is closer to the robot than
      EpisodeMonitorOptions::nearHumanDistance; 0 when none is.

    record() (the sink) may run in one thread while update() runs in another; update() and the getters must be
    called from one thread at a time. */
class EpisodeMonitor
{
public:
    EpisodeMonitor(robot::RobotModelConstPtr robot, std::shared_ptr<const collision::Scene> trueScene,
                   const EpisodeMonitorOptions &options = {});
    ~EpisodeMonitor();
    EpisodeMonitor(const EpisodeMonitor &) = delete;
    EpisodeMonitor &operator=(const EpisodeMonitor &) = delete;

    /** \brief Buffers one command (cheap; the sink's body). */
    void record(double t, const Eigen::VectorXd &q, const Eigen::VectorXd &qd) noexcept;
    /** \brief A sink that calls record(); this monitor must outlive it. */
    manager::CommandSink sink();

    /** \brief Checks the buffered commands against the true scene's current snapshot. */
    void update();
    /** \brief Same as update() (after the episode). */
    void finish()
    {
        update();
    }

    std::size_t getCollisions() const;
    std::size_t getCollisionsStopped() const;
    const std::vector<CollisionRecord> &getCollisionRecords() const;
    /** \brief Minimum clearance seen; +infinity when no obstacle was ever there; 0 after a contact. */
    double getMinimumClearance() const;
    /** \brief Smallest distance between a robot link and a person of the true scene (m); +infinity when no person
        was ever there. */
    double getMinimumSeparation() const;
    /** \brief Seconds during which the robot moved while a person was closer than S_p (see the class). */
    double getSsmViolationTime() const;
    /** \brief Largest robot point speed (m/s) while a person was within nearHumanDistance; 0 if never. */
    double getMaxSpeedNearHuman() const;
    /** \brief Sum of the joint-space distances between consecutive commands. */
    double getJointLength() const;
    /** \brief Sum of the tool tip's Cartesian displacements between consecutive commands (m). */
    double getToolLength() const;
    /** \brief Time of the first and the last checked command (0 before any). */
    double getFirstTime() const;
    double getLastTime() const;
    std::size_t getNumCommands() const;
    /** \brief Commands lost because the buffer was full (update() not called often enough). */
    std::size_t getNumDropped() const;

private:
    class Impl;
    std::unique_ptr<Impl> impl_;
};
}  // namespace ompl_replan::tools

#endif
