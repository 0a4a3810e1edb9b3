// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/EpisodeRecorder.h"

#include "ompl_replan/Exception.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <system_error>

namespace ompl_replan::tools
{
namespace
{
/** An absolute, normalised path (canonical where the file exists), for the viewer that runs elsewhere. */
std::string absolutePath(const std::string &file)
{
    std::error_code error;
    const auto canonical = std::filesystem::canonical(file, error);
    if (!error)
        return canonical.string();
    return std::filesystem::absolute(file, error).lexically_normal().string();
}

bool isFile(const std::string &file)
{
    std::error_code error;
    return !file.empty() && std::filesystem::is_regular_file(file, error);
}

/** Percent-encodes the characters that would break a CSV row (and '%' itself), as JavaScript's
    decodeURIComponent() reads them back. */
std::string percentEncode(const std::string &text)
{
    static const char *hex = "0123456789ABCDEF";
    std::string out;
    out.reserve(text.size());
    for (const char ch : text)
    {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '%' || c == ',' || c == '\n' || c == '\r' || c < 0x20)
        {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        }
        else
            out += ch;
    }
    return out;
}

bool sameShape(const robot::Shape &a, const robot::Shape &b)
{
    return a.type == b.type && a.radius == b.radius && a.length == b.length && a.size == b.size && a.mesh == b.mesh;
}

void writeRobot(std::ostream &out, const robot::RobotModel &robot)
{
    const std::string &source = robot.getSource();
    const auto &links = robot.getLinks();
    if (isFile(source))
        out << "robot,urdf," << absolutePath(source) << '\n';
    else if (source == "built-in ompl_replan_arm.urdf")
        out << "robot,urdf_inline," << percentEncode(robot::RobotModel::defaultArmUrdf()) << '\n';
    else if (source == "built-in point robot" && robot.getTipLink() >= 0 &&
             !links[robot.getTipLink()].collision.empty())
        out << "robot,point," << robot.getDimension() << ',' << links[robot.getTipLink()].collision.front().shape.radius
            << '\n';
    else
        out << "robot,none," << percentEncode(source) << '\n';
    out << "robot_name," << robot.getName() << '\n';
    if (!links.empty())
        out << "base_link," << links.front().name << '\n';
    if (robot.getTipLink() >= 0)
        out << "tip_link," << links[robot.getTipLink()].name << '\n';
    out << "joints";
    for (const auto &name : robot.getVariableNames())
        out << ',' << name;
    out << '\n';
    for (const auto &j : robot.getJoints())
        if (j.type != robot::JointType::FIXED && j.variable < 0 && j.mimicJoint < 0)
            out << "fixed_joint," << j.name << ',' << j.fixedPosition << '\n';
    for (const auto &link : links)
    {
        std::set<std::string> files;
        for (const auto &element : link.collision)
            if (element.shape.type == robot::ShapeType::MESH && element.shape.mesh &&
                isFile(element.shape.mesh->source) && files.insert(element.shape.mesh->source).second)
                out << "mesh," << link.name << ',' << absolutePath(element.shape.mesh->source) << '\n';
    }
}

void writeShape(std::ostream &out, const EpisodeRecorder::ShapeRecord &r)
{
    const robot::Shape &s = r.shape;
    Eigen::Vector3d size = s.size;
    std::string file;
    if (s.type == robot::ShapeType::MESH)
    {
        size = s.localBounds().sizes();
        if (s.mesh && isFile(s.mesh->source))
            file = absolutePath(s.mesh->source);
    }
    out << "shape," << r.time << ',' << (r.perceived ? "perceived" : "true") << ',' << r.id << ',' << toString(s.type)
        << ',' << s.radius << ',' << s.length << ',' << size.x() << ',' << size.y() << ',' << size.z() << ',' << file
        << '\n';
}
}  // namespace

EpisodeRecorder::EpisodeRecorder(double rate) : rate_(rate)
{
    if (!std::isfinite(rate) || rate <= 0.0)
        throw Exception("EpisodeRecorder: the rate must be positive and finite (got " + std::to_string(rate) + ")");
}

void EpisodeRecorder::onStart(const EpisodeContext &context)
{
    context_ = &context;
    robot_ = context.config.robot;
    nextFrame_ = 0.0;
    initialPathRecorded_ = false;
    finished_ = false;
    frames_.clear();
    paths_.clear();
    events_.clear();
    spawns_.clear();
    shapes_.clear();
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
    if (robot_ && frame.q.size() == robot_->getDimension() && robot_->getTipLink() >= 0)
        frame.tool = robot_->computeLinkTransform(frame.q, robot_->getTipLink()).translation();
    for (const bool perceived : {false, true})
    {
        const auto &scene = perceived ? context_->world.getPerceivedScene() : context_->world.getTrueScene();
        const auto snapshot = scene->snapshot();
        const auto &obstacles = snapshot->getObstacles();
        for (std::size_t k = 0; k < obstacles.size(); ++k)
        {
            const auto &o = obstacles[k];
            frame.obstacles.push_back({o.id, perceived, o.pose, o.linearVelocity, o.angularVelocity, o.stamp, o.human});
            // The latest shape of this obstacle in this scene.
            const auto last =
                std::find_if(shapes_.rbegin(), shapes_.rend(),
                             [&](const ShapeRecord &r) { return r.perceived == perceived && r.id == o.id; });
            if (last == shapes_.rend() || !sameShape(last->shape, o.shape))
                shapes_.push_back({frame.time, o.id, perceived, o.shape});
            if (!perceived && o.human && robot_ && frame.q.size() == robot_->getDimension())
            {
                // What the episode monitor takes the minimum of (getMinimumSeparation()), at this frame.
                context_->manager.getSpaceInformation().checker->linkClearances(
                    frame.q, *snapshot, k, std::numeric_limits<double>::infinity(), clearances_);
                const double d = *std::min_element(clearances_.begin(), clearances_.end());
                frame.separation = std::isnan(frame.separation) ? d : std::min(frame.separation, d);
            }
        }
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
    auto point = [&out](const Eigen::Vector3d &p) { out << ',' << p.x() << ',' << p.y() << ',' << p.z(); };
    out.precision(9);
    out << "format,ompl_replan_replay," << REPLAY_FORMAT_VERSION << '\n';
    out << "# ompl_replan episode replay (docs/replay.md): robot,...; joints,...; mesh,link,file; q,t,q...; "
           "speed,t,joint_speed,scaling; tool,t,x,y,z; separation,t,d; "
           "shape,t,scene,id,type,radius,length,sx,sy,sz,file; "
           "obstacle,t,scene,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,stamp,human; path,t,k,q...; path_tool,t,k,x,y,z; "
           "event,t,type,value; spawn,t,id,x,y,z; collision,t,obstacle,speed,stopped,link;link...; "
           "metrics,name,value\n";
    if (robot_)
        writeRobot(out, *robot_);
    auto shape = shapes_.begin();
    for (const auto &f : frames_)
    {
        out << "q," << f.time;
        vector(f.q);
        out << '\n';
        out << "speed," << f.time << ',' << f.speed << ',' << f.speedScaling << '\n';
        out << "tool," << f.time;
        point(f.tool);
        out << '\n';
        if (!std::isnan(f.separation))
            out << "separation," << f.time << ',' << f.separation << '\n';
        for (; shape != shapes_.end() && shape->time <= f.time; ++shape)
            writeShape(out, *shape);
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
    for (const auto &path : paths_)
    {
        if (!robot_ || robot_->getTipLink() < 0)
            break;
        std::size_t k = 0;
        for (std::size_t w = 0; w < path.waypoints.size(); ++w)
        {
            if (path.waypoints[w].size() != robot_->getDimension())
                break;
            const int steps = w + 1 < path.waypoints.size() ? PATH_TOOL_STEPS : 1;
            for (int i = 0; i < steps; ++i)
            {
                const double a = static_cast<double>(i) / PATH_TOOL_STEPS;
                const Eigen::VectorXd q =
                    i == 0 ? path.waypoints[w]
                           : Eigen::VectorXd((1.0 - a) * path.waypoints[w] + a * path.waypoints[w + 1]);
                out << "path_tool," << path.time << ',' << k++;
                point(robot_->computeLinkTransform(q, robot_->getTipLink()).translation());
                out << '\n';
            }
        }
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
