// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/EpisodeRecorder.h"

#include "ompl_replan/Exception.h"

#include <cmath>
#include <fstream>
#include <ostream>

namespace ompl_replan::tools
{
EpisodeRecorder::EpisodeRecorder(double rate) : rate_(rate)
{
    if (!std::isfinite(rate) || rate <= 0.0)
        throw Exception("EpisodeRecorder: the rate must be positive and finite (got " + std::to_string(rate) + ")");
}

void EpisodeRecorder::onStart(const EpisodeContext &context)
{
    context_ = &context;
    nextFrame_ = 0.0;
    initialPathRecorded_ = false;
    finished_ = false;
    frames_.clear();
    paths_.clear();
    events_.clear();
    spawns_.clear();
    collisions_.clear();
}

void EpisodeRecorder::onWorldUpdate(double t)
{
    if (!context_)
        return;
    if (!initialPathRecorded_)
    {
        paths_.push_back({t, context_->manager.getInitialPath()});
        initialPathRecorded_ = true;
    }
    if (t + 1e-9 < nextFrame_)
        return;
    // On a fixed grid (k / rate), so that the frames do not drift.
    nextFrame_ = (std::floor(t * rate_ + 1e-9) + 1.0) / rate_;
    const manager::Command command = context_->manager.getLatestCommand();
    Frame frame;
    frame.time = command.time;
    frame.q = command.position;
    frame.speed = command.velocity.size() == command.position.size() ? command.velocity.norm() : 0.0;
    frame.speedScaling = context_->manager.getSpeedScaling();
    for (const bool perceived : {false, true})
    {
        const auto &scene = perceived ? context_->world.getPerceivedScene() : context_->world.getTrueScene();
        for (const auto &o : scene->snapshot()->getObstacles())
            frame.obstacles.push_back({o.id, perceived, o.pose, o.linearVelocity, o.angularVelocity, o.stamp, o.human});
    }
    frames_.push_back(std::move(frame));
}

void EpisodeRecorder::onEvent(const manager::Event &event)
{
    events_.push_back(event);
    if (context_ && event.type == manager::EventType::PATH_SWITCHED)
        paths_.push_back({event.time, context_->manager.getCurrentPath()});
}

void EpisodeRecorder::onSpawn(const SpawnEvent &spawn)
{
    spawns_.push_back(spawn);
}

void EpisodeRecorder::onFinish(const EpisodeMetrics &metrics)
{
    metrics_ = metrics;
    if (context_)
        collisions_ = context_->monitor.getCollisionRecords();
    finished_ = true;
    context_ = nullptr;
}

void EpisodeRecorder::write(std::ostream &out) const
{
    auto vector = [&out](const Eigen::VectorXd &v)
    {
        for (Eigen::Index j = 0; j < v.size(); ++j)
            out << ',' << v[j];
    };
    out.precision(9);
    out << "# ompl_replan episode replay: q,t,q...; speed,t,joint_speed,scaling; "
           "obstacle,t,scene,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,stamp,human; path,t,k,q...; "
           "event,t,type,value; spawn,t,id,x,y,z; collision,t,obstacle,speed,stopped,link;link...; "
           "metrics,name,value\n";
    for (const auto &f : frames_)
    {
        out << "q," << f.time;
        vector(f.q);
        out << '\n';
        out << "speed," << f.time << ',' << f.speed << ',' << f.speedScaling << '\n';
        for (const auto &o : f.obstacles)
        {
            const Eigen::Quaterniond r(o.pose.linear());
            const Eigen::Vector3d p = o.pose.translation();
            const Eigen::Vector3d &v = o.linearVelocity, &w = o.angularVelocity;
            out << "obstacle," << f.time << ',' << (o.perceived ? "perceived" : "true") << ',' << o.id << ',' << p.x()
                << ',' << p.y() << ',' << p.z() << ',' << r.w() << ',' << r.x() << ',' << r.y() << ',' << r.z() << ','
                << v.x() << ',' << v.y() << ',' << v.z() << ',' << w.x() << ',' << w.y() << ',' << w.z() << ','
                << o.stamp << ',' << (o.human ? 1 : 0) << '\n';
        }
    }
    for (const auto &path : paths_)
        for (std::size_t k = 0; k < path.waypoints.size(); ++k)
        {
            out << "path," << path.time << ',' << k;
            vector(path.waypoints[k]);
            out << '\n';
        }
    for (const auto &e : events_)
        out << "event," << e.time << ',' << manager::toString(e.type) << ',' << e.value << '\n';
    for (const auto &s : spawns_)
        out << "spawn," << s.time << ',' << s.id << ',' << s.position.x() << ',' << s.position.y() << ','
            << s.position.z() << '\n';
    for (const auto &c : collisions_)
    {
        out << "collision," << c.time << ',' << c.obstacle << ',' << c.speed << ',' << (c.stopped ? 1 : 0) << ',';
        for (std::size_t k = 0; k < c.links.size(); ++k)
            out << (k > 0 ? ";" : "") << c.links[k];
        out << '\n';
    }
    if (!finished_)
        return;
    const EpisodeMetrics &m = metrics_;
    auto row = [&out](const char *name, auto value) { out << "metrics," << name << ',' << value << '\n'; };
    row("replanner", m.replanner);
    row("seed", m.seed);
    row("episode", m.episode);
    row("success", m.success ? 1 : 0);
    row("final_state", m.finalState);
    row("collisions", m.collisions);
    row("collisions_stopped", m.collisionsStopped);
    row("obstacles_spawned", m.obstaclesSpawned);
    row("joint_length", m.jointLength);
    row("tool_length", m.toolLength);
    row("execution_time", m.executionTime);
    row("replan_calls", m.replanCalls);
    row("replan_time_mean", m.replanTimeMean);
    row("replan_time_max", m.replanTimeMax);
    row("replan_time_max_cpu", m.replanTimeMaxCpu);
    row("minimum_clearance", m.minimumClearance);
    row("min_separation", m.minSeparation);
    row("ssm_violation_time", m.ssmViolationTime);
    row("max_speed_near_human", m.maxSpeedNearHuman);
    row("escapes", m.escapes);
    row("separation_stops", m.separationStops);
    row("path_switches", m.pathSwitches);
    row("stops", m.stops);
}

void EpisodeRecorder::write(const std::string &filename) const
{
    std::ofstream out(filename);
    if (!out)
        throw Exception("EpisodeRecorder: cannot write '" + filename + "'");
    write(out);
    if (!out)
        throw Exception("EpisodeRecorder: error while writing '" + filename + "'");
}
}  // namespace ompl_replan::tools
