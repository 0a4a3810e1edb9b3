// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_SIMULATED_WORLD_
#define OMPL_REPLAN_TOOLS_SIMULATED_WORLD_

#include "ompl_replan/collision/Scene.h"
#include "ompl_replan/detail/EnumNames.h"
#include "ompl_replan/robot/RobotModel.h"
#include "ompl_replan/tools/DynamicObstacle.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ompl_replan::manager
{
class ReplanManager;
}

namespace ompl_replan::tools
{
/** \brief An obstacle put on the robot's path by a SPAWN_ON_PATH spec. */
struct SpawnEvent
{
    /** Time of the update that placed it in the true scene (the first update at or after its spawn time). */
    double time{0.0};
    std::string id;
    Eigen::Vector3d position{Eigen::Vector3d::Zero()};
    /** The configuration of the remaining path whose tool tip it was placed at. */
    Eigen::VectorXd configuration;
};

/** \brief Where the velocities of the perceived scene's dynamic obstacles come from. */
enum class VelocitySource
{
    /** From a tracker: the true velocity of the motion law at the time of the pose shown
        (collision::Scene::moveObstacle() with a stamp and velocities). */
    GIVEN,
    /** Estimated by the perceived scene from the timestamped poses (collision::Scene::moveObstacle() with a stamp;
        collision::VelocityEstimation): the first pose of an obstacle comes without a velocity. */
    ESTIMATED,
    /** None: untimed pose updates (collision::Scene::moveObstacle() without a stamp), every obstacle seen still;
        what the world did before obstacles had velocities, for comparison. */
    NONE
};

constexpr const char *toString(VelocitySource v)
{
    constexpr const char *names[] = {"given", "estimated", "none"};
    return ompl_replan::detail::enumName<VelocitySource::NONE>(v, names);
}

/** \brief The source named \e name ("given", "estimated", "none", as toString() writes them). Throws
    ompl_replan::Exception, listing the known names, for any other. */
VelocitySource velocitySourceFromString(const std::string &name);

/** \brief Options of a SimulatedWorld. */
struct SimulatedWorldOptions
{
    /** Seconds between the true scene and what the perceived scene shows (>= 0). */
    double perceptionDelay{0.0};
    /** Safety margin (m, >= 0) for what perception reports: the perceived scene shows every dynamic obstacle grown
        by this much (robot::Shape::padded()), so that what the planner avoids contains what is really there. Static
        obstacles are shown as they are (they are known exactly, and the robot often stands on or next to one). The
       motion checks of the planner and the manager are discrete, so a path may graze an obstacle by a fraction of a
        millimetre; a margin of a centimetre keeps the true scene untouched. */
    double perceptionPadding{0.0};
    /** Where the perceived velocities come from. Default GIVEN: what a tracking perception system (a Kalman filter
        over its detections) reports, so that benchmarks measure the manager rather than our own finite-difference
        estimator; ESTIMATED exercises that estimator (collision::VelocityEstimation), with positionNoise. */
    VelocitySource velocities{VelocitySource::GIVEN};
    /** Standard deviation (m, >= 0) of a Gaussian error added to each coordinate of every perceived dynamic
        obstacle position, drawn anew at every update (each obstacle from its own generator, derived from \e seed).
        The true scene has none; 0: none. */
    double positionNoise{0.0};
    /** Options of the perceived scene (its velocity estimation and the prediction of its snapshots). */
    collision::SceneOptions perceivedScene;
    /** Seeds every random draw of the world (each obstacle has its own generator derived from it, so that one
        obstacle's draws do not depend on another's). */
    std::uint64_t seed{0};
    /** Configurations the robot must be free at when a random walker takes its initial position (the start and
        the goal, so that the manager accepts them). */
    std::vector<Eigen::VectorXd> keepFree;
    /** Draws tried per spawn (and per initial random-walk position) before giving up. */
    unsigned int maxAttempts{100};
};

/** \brief A simulated world: the true scene (what is really there) and the perceived scene (what the manager is
    given), with static obstacles and the dynamic ones of DynamicObstacleSpec.

    update(t) advances every obstacle to time \e t in the true scene, then sets the perceived scene to the true
    poses of \e t - perceptionDelay (linearly interpolated between the two updates around that time; the world
    keeps a short history of poses for this). An obstacle appears in the perceived scene \e perceptionDelay after
    it appears in the true one, except those present from time 0, which the perceived scene shows from the start
    (the world is taken to have been there before the episode began). Plug update() into
    manager::ReplanManager::setWorldUpdate().

    Motion, as a perception system reports it: the true scene's dynamic obstacles carry their stamp \e t and the
    true velocity of their motion law at \e t. The perceived ones carry the stamp of the pose they show
    (\e t - perceptionDelay; 0 for the time-0 pose shown before then) and, by SimulatedWorldOptions::velocities,
    the law's velocity at that time (GIVEN; the velocity in effect from the last update at or before it), the
    perceived scene's estimate (ESTIMATED) or none (NONE: untimed updates). In the timed modes an obstacle is
    published at every update where it moved, moves or carries a velocity, and a person (DynamicObstacleSpec::human)
    at every update, so that its stamp stays fresh; a still obstacle is not re-published (its pose is unchanged and
    its stamp does not matter). Both scenes' obstacles carry the person flag from their first appearance; static
    obstacles are added as given (no velocity).

    Motions are laws of time, evaluated at each update, so the trajectory of an obstacle does not depend on how
    often update() is called (a random walker redraws its direction at fixed multiples of its interval). An
    obstacle that appears between two updates appears at the second one.

    SPAWN_ON_PATH needs the robot's current path and configuration: attach() a manager, or setRobotSource(). A
    spawn is placed at the tool tip (RobotModel::getTipLink(); the centre for a point robot) of a configuration of
    the remaining path, at least \e minDistance from the tool tip now and at the goal (the path's last waypoint),
    at least \e minClearance from every link of the robot now, not touching the robot at the goal, and further along
    the path than \e stoppingDistanceFactor times the robot's stopping distance (estimated from its velocity and
    acceleration limits: |qd| max_i(|qd_i| / amax_i) / 2, braking along the path). A spawn that moves keeps these
    clearances grown by its reach (its speed times the perception delay plus the robot's braking time
    max_i(|qd_i| / amax_i)), so that a robot braking as soon as it sees it can stop before it arrives, whichever way
    it heads. After SimulatedWorldOptions::maxAttempts failed draws the spawn is skipped and counted in
    getNumSkippedSpawns().

    update() must be called from one thread at a time with non-decreasing times; the scenes themselves may be read
    from any thread. Bad specs, duplicate ids and a negative delay throw ompl_replan::Exception in the constructor. */
class SimulatedWorld
{
public:
    using PathSource = std::function<std::vector<Eigen::VectorXd>()>;
    using ConfigurationSource = std::function<Eigen::VectorXd()>;
    using SpawnCallback = std::function<void(const SpawnEvent &)>;

    /** \brief Builds both scenes at time 0: the static obstacles and the dynamic ones that appear at time 0. */
    SimulatedWorld(robot::RobotModelConstPtr robot, std::vector<collision::Obstacle> staticObstacles,
                   std::vector<DynamicObstacleSpec> dynamicObstacles, const SimulatedWorldOptions &options = {});
    ~SimulatedWorld();
    SimulatedWorld(const SimulatedWorld &) = delete;
    SimulatedWorld &operator=(const SimulatedWorld &) = delete;

    /** \brief Reads the path (manager::ReplanManager::getCurrentPath()) and the configuration (the latest
        command) from \e manager, which must outlive this world's updates. */
    void attach(const manager::ReplanManager &manager);
    /** \brief Where SPAWN_ON_PATH reads the robot's current path (joint-space waypoints to the goal) and
        configuration. */
    void setRobotSource(PathSource path, ConfigurationSource configuration);
    /** \brief Where SPAWN_ON_PATH reads the robot's joint velocity (to keep spawns beyond its stopping distance);
        none: the robot is taken to be at rest. attach() sets it to the latest command's velocity. */
    void setVelocitySource(ConfigurationSource velocity);
    /** \brief Called (in update()'s thread) for every spawn. */
    void setSpawnCallback(SpawnCallback callback);

    /** \brief Advances the world to time \e t. Throws ompl_replan::Exception when \e t is before the last
        update's time, or when a spawn is due and no robot source is set. */
    void update(double t);

    /** \brief The time of the last update (0 after construction). */
    double getTime() const;
    const std::shared_ptr<collision::Scene> &getTrueScene() const;
    /** \brief The scene to give the manager. */
    const std::shared_ptr<collision::Scene> &getPerceivedScene() const;
    double getPerceptionDelay() const;

    /** \brief Obstacles placed by SPAWN_ON_PATH specs so far. */
    std::size_t getNumSpawned() const;
    /** \brief Spawns given up because no draw satisfied the constraints (or the remaining path was empty). */
    std::size_t getNumSkippedSpawns() const;
    /** \brief Every spawn so far, in order. */
    const std::vector<SpawnEvent> &getSpawns() const;
    /** \brief Dynamic obstacles in the true scene now (spawned ones included). */
    std::size_t getNumDynamicObstacles() const;
    /** \brief The ids every dynamic obstacle has or will have (SPAWN_ON_PATH: one per spawn time), in spec
        order. */
    std::vector<std::string> getDynamicObstacleIds() const;

private:
    class Impl;
    std::unique_ptr<Impl> impl_;
};
}  // namespace ompl_replan::tools

#endif
