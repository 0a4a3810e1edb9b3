// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_EPISODE_RECORDER_
#define OMPL_REPLAN_TOOLS_EPISODE_RECORDER_

#include "ompl_replan/tools/EpisodeRunner.h"

#include <Eigen/Geometry>

#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief Records a replay of an episode run by runEpisode(): the commanded configuration, its speed and the speed
    scaling, the tool position, the separation from the people, and the obstacle poses, shapes and velocities (true
    and perceived scenes) at a fixed rate, the path at the start and at every switch, the events, the spawns and the
    collision onsets. write() saves it as CSV rows tagged by their first field, in the replay format
    docs/replay.md describes (version REPLAY_FORMAT_VERSION; viewer/ and scripts/plot_results.py read it):

    - `format,ompl_replan_replay,2` first; then the robot: `robot,urdf,FILE` (an absolute path),
      `robot,urdf_inline,TEXT` (a built-in model's URDF, percent-encoded), `robot,point,DIMENSION,RADIUS` or
      `robot,none,SOURCE`; `robot_name`, `base_link`, `tip_link`, `joints,NAME...` (configuration order),
      `fixed_joint,NAME,VALUE` and `mesh,LINK,FILE` (every mesh file the model was loaded with, absolute);
    - `q,t,q1,...,qn`: the latest command at t;
    - `speed,t,joint_speed,scaling`: the joint-space norm of its velocity, and the manager's applied speed scaling
      (manager::ReplanManager::getSpeedScaling());
    - `tool,t,x,y,z`: the tool link's origin (RobotModel::getTipLink()) at that command;
    - `separation,t,d`: the smallest distance between a robot link and a person of the true scene (frames with
      people only);
    - `shape,t,scene,id,type,radius,length,sx,sy,sz,file`: an obstacle's shape, when it is first seen in a scene
      and whenever it changes (sx, sy, sz: a box's sides, or a mesh's bounding box);
    - `obstacle,t,scene,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,stamp,human`: a pose (scene is `true` or
      `perceived`), the linear and angular velocity the scene gives it, the time of the pose and the person flag
      (0 or 1);
    - `path,t,k,q1,...,qn`: waypoint k of the path taken at t (at the start and after each switch), and
      `path_tool,t,k,x,y,z`: the tool positions along it (PATH_TOOL_STEPS per segment, interpolated in joint space);
    - `event,t,type,value`, `spawn,t,id,x,y,z`, `collision,t,obstacle,speed,stopped,link;link...`;
    - `metrics,name,value` rows at the end. */
class EpisodeRecorder : public EpisodeObserver
{
public:
    /** The version written in the `format` row (docs/replay.md lists what each version added). */
    static constexpr int REPLAY_FORMAT_VERSION = 2;
    /** Tool positions per path segment in the `path_tool` rows. */
    static constexpr int PATH_TOOL_STEPS = 8;

    struct ObstaclePose
    {
        std::string id;
        bool perceived{false};
        Eigen::Isometry3d pose{Eigen::Isometry3d::Identity()};
        Eigen::Vector3d linearVelocity{Eigen::Vector3d::Zero()};
        Eigen::Vector3d angularVelocity{Eigen::Vector3d::Zero()};
        double stamp{0.0};
        bool human{false};
    };
    struct Frame
    {
        /** Time of the command. */
        double time{0.0};
        Eigen::VectorXd q;
        /** Joint-space norm of the commanded velocity. */
        double speed{0.0};
        /** The applied speed scaling (NaN: unknown). */
        double speedScaling{1.0};
        /** The tool link's origin at q. */
        Eigen::Vector3d tool{Eigen::Vector3d::Zero()};
        /** Smallest distance between a robot link and a person of the true scene (m); NaN without people. */
        double separation{std::numeric_limits<double>::quiet_NaN()};
        std::vector<ObstaclePose> obstacles;
    };
    /** An obstacle's shape, from the frame it is first seen in a scene and whenever it changes. */
    struct ShapeRecord
    {
        double time{0.0};
        std::string id;
        bool perceived{false};
        robot::Shape shape;
    };
    struct PathRecord
    {
        double time{0.0};
        std::vector<Eigen::VectorXd> waypoints;
    };

    /** \brief \e rate: frames per second of manager time (> 0; at most the check rate in effect). */
    explicit EpisodeRecorder(double rate = 50.0);

    void onStart(const EpisodeContext &context) override;
    void onWorldUpdate(double t) override;
    void onEvent(const manager::Event &event) override;
    void onSpawn(const SpawnEvent &spawn) override;
    void onFinish(const EpisodeMetrics &metrics) override;

    const std::vector<Frame> &getFrames() const
    {
        return frames_;
    }
    const std::vector<PathRecord> &getPaths() const
    {
        return paths_;
    }
    const std::vector<manager::Event> &getEvents() const
    {
        return events_;
    }
    const std::vector<SpawnEvent> &getSpawns() const
    {
        return spawns_;
    }
    const std::vector<ShapeRecord> &getShapes() const
    {
        return shapes_;
    }
    /** The episode monitor's collision onsets, copied when the episode finishes. */
    const std::vector<CollisionRecord> &getCollisions() const
    {
        return collisions_;
    }

    void write(std::ostream &out) const;
    /** \brief Throws ompl_replan::Exception when the file cannot be written. */
    void write(const std::string &filename) const;

private:
    double rate_;
    const EpisodeContext *context_{nullptr};
    robot::RobotModelConstPtr robot_;
    double nextFrame_{0.0};
    bool initialPathRecorded_{false};
    std::vector<Frame> frames_;
    std::vector<PathRecord> paths_;
    std::vector<manager::Event> events_;
    std::vector<SpawnEvent> spawns_;
    std::vector<ShapeRecord> shapes_;
    std::vector<CollisionRecord> collisions_;
    /** Per-link distance buffer for the separation. */
    std::vector<double> clearances_;
    EpisodeMetrics metrics_;
    bool finished_{false};
};
}  // namespace ompl_replan::tools

#endif
