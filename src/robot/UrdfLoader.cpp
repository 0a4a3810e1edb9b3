// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Loading a RobotModel from URDF (urdfdom) and building the small built-in robots.
#include "ompl_replan/robot/RobotModel.h"

#include "ompl_replan/Exception.h"
#include "robot/RegularFile.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace ompl_replan::robot
{
namespace
{
/** Collects urdfdom's console_bridge messages while parsing, so the exception can say why parsing failed. */
class CapturingHandler : public console_bridge::OutputHandler
{
public:
    void log(const std::string &text, console_bridge::LogLevel level, const char * /*filename*/, int /*line*/) override
    {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
            messages.push_back(text);
    }
    std::vector<std::string> messages;
};

std::string join(const std::vector<std::string> &parts)
{
    std::string all;
    for (const auto &p : parts)
        all += (all.empty() ? "" : "; ") + p;
    return all;
}

/** Our type of the URDF joint \e joint; throws, naming \e where, for a type we do not model (floating, planar). */
JointType jointType(const urdf::Joint &joint, const std::string &where)
{
    switch (joint.type)
    {
        case urdf::Joint::FIXED:
            return JointType::FIXED;
        case urdf::Joint::REVOLUTE:
            return JointType::REVOLUTE;
        case urdf::Joint::CONTINUOUS:
            return JointType::CONTINUOUS;
        case urdf::Joint::PRISMATIC:
            return JointType::PRISMATIC;
        default:
            throw Exception(where + ": only fixed, revolute, continuous and prismatic joints are supported");
    }
}

/** When urdfdom cannot read an <inertial>, <visual> or <collision> element of a link (unknown geometry type such
    as <capsule>, a size that is not a number, a missing attribute), it logs "Could not parse ELEMENT element for
    Link [NAME]", stops reading that link, and still returns the model: the link has lost all its collision
    elements, the good ones too. Returns NAME, or "" if no link was cut short. */
std::string linkCutShort(const std::vector<std::string> &messages)
{
    static const std::string marker = " element for Link [";
    for (const auto &m : messages)
    {
        const auto at = m.find(marker);
        if (m.compare(0, 16, "Could not parse ") != 0 || at == std::string::npos)
            continue;
        const auto begin = at + marker.size();
        const auto end = m.find(']', begin);
        return end == std::string::npos ? m.substr(begin) : m.substr(begin, end - begin);
    }
    return "";
}

urdf::ModelInterfaceSharedPtr parseCapturingErrors(const std::string &xml, std::vector<std::string> &messages)
{
    // console_bridge's handler is process-global: serialise parses.
    static std::mutex mutex;
    std::scoped_lock lock(mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf::ModelInterfaceSharedPtr model;
    try
    {
        model = urdf::parseURDF(xml);
    }
    catch (...)
    {
        console_bridge::restorePreviousOutputHandler();
        throw;
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
    return model;
}

/** The largest URDF file read (the Panda's is 20 KiB; the meshes are files of their own). */
constexpr std::uintmax_t MAX_URDF_BYTES = std::uintmax_t{16} << 20;

/** No origin in a robot model is farther than this from its parent frame (m): FCL's trees fail on huge coordinates. */
constexpr double MAX_ORIGIN_DISTANCE = 1e3;

/** \e pose as a transform; throws, naming \e where, when it is not finite or lies beyond MAX_ORIGIN_DISTANCE. */
Eigen::Isometry3d toIsometry(const urdf::Pose &pose, const std::string &where)
{
    const Eigen::Vector3d p(pose.position.x, pose.position.y, pose.position.z);
    const Eigen::Vector4d q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    if (!p.allFinite() || !q.allFinite() || !(q.norm() > 1e-12))
        throw Exception(where + ": origin is not finite (xyz " + std::to_string(p.x()) + " " + std::to_string(p.y()) +
                        " " + std::to_string(p.z()) + ")");
    if (p.cwiseAbs().maxCoeff() > MAX_ORIGIN_DISTANCE)
        throw Exception(where + ": origin xyz is beyond " + std::to_string(static_cast<int>(MAX_ORIGIN_DISTANCE)) +
                        " m of its parent frame (got " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
                        std::to_string(p.z()) + ")");
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = p;
    t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    return t;
}

std::string directoryOf(const std::string &path)
{
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos)
        return ".";
    return slash == 0 ? std::string("/") : path.substr(0, slash);
}

bool readable(const std::string &path)
{
    return static_cast<bool>(std::ifstream(path));
}
}  // namespace

/** Builds RobotModel instances; the only code allowed to fill a model before finalize(). */
class RobotModelBuilder
{
public:
    static RobotModelPtr fromUrdf(const std::string &xml, const RobotModelOptions &options,
                                  const std::string &baseDirectory, const std::string &source);
    static RobotModelPtr pointRobot(unsigned int dimension, double radius, const std::vector<double> &lower,
                                    const std::vector<double> &upper, double maxVelocity, double maxAcceleration);
    static RobotModelPtr planarArm(unsigned int numLinks, double linkLength, double linkRadius, double jointRange,
                                   double maxVelocity, double maxAcceleration);

private:
    static std::string resolveMesh(const std::string &uri, const std::string &linkName,
                                   const RobotModelOptions &options, const std::string &baseDirectory,
                                   const std::string &source);
};

std::string RobotModelBuilder::resolveMesh(const std::string &uri, const std::string &linkName,
                                           const RobotModelOptions &options, const std::string &baseDirectory,
                                           const std::string &source)
{
    const std::string where = "URDF '" + source + "', link '" + linkName + "': mesh '" + uri + "'";
    std::vector<std::string> tried;
    auto attempt = [&](const std::string &path) {
        tried.push_back(path);
        return readable(path);
    };
    const std::string packagePrefix = "package://", filePrefix = "file://";
    if (uri.compare(0, packagePrefix.size(), packagePrefix) == 0)
    {
        const std::string rest = uri.substr(packagePrefix.size());
        const auto slash = rest.find('/');
        if (slash == std::string::npos)
            throw Exception(where + " is not of the form package://PACKAGE/PATH");
        const std::string package = rest.substr(0, slash), relative = rest.substr(slash + 1);
        for (const std::string &dir : options.packagePaths)
            if (attempt(dir + "/" + package + "/" + relative))
                return tried.back();
        if (options.packagePaths.empty())
            throw Exception(where + " uses package://, but no package search path was given "
                                    "(RobotModelOptions::packagePaths)");
    }
    else
    {
        std::string path = uri.compare(0, filePrefix.size(), filePrefix) == 0 ? uri.substr(filePrefix.size()) : uri;
        if (!path.empty() && path[0] != '/')
            path = (baseDirectory.empty() ? std::string(".") : baseDirectory) + "/" + path;
        if (attempt(path))
            return path;
    }
    std::string list;
    for (const auto &t : tried)
        list += (list.empty() ? "" : ", ") + t;
    throw Exception(where + " not found (tried " + list + ")");
}

namespace
{
/** The line (from 1) of the first '%' of \e xml outside a comment, 0 when there is none. */
int percentLine(const std::string &xml)
{
    int line = 1;
    for (std::size_t i = 0; i < xml.size(); ++i)
    {
        if (xml.compare(i, 4, "<!--") == 0)
        {
            const std::size_t end = xml.find("-->", i + 4);
            line += static_cast<int>(
                std::count(xml.begin() + static_cast<long>(i),
                           end == std::string::npos ? xml.end() : xml.begin() + static_cast<long>(end), '\n'));
            if (end == std::string::npos)
                return 0;  // an unterminated comment: urdfdom's parser refuses the file
            i = end + 2;
        }
        else if (xml[i] == '\n')
            ++line;
        else if (xml[i] == '%')
            return line;
    }
    return 0;
}
}  // namespace

RobotModelPtr RobotModelBuilder::fromUrdf(const std::string &xml, const RobotModelOptions &options,
                                          const std::string &baseDirectory, const std::string &source)
{
    // urdfdom 3.0 hands the text of a value it cannot read ("[%n] to a double") to printf as the format of its error
    // message: a '%' there crashes the process, or worse (found by fuzz_urdf). No value of a model needs one.
    if (const int line = percentLine(xml))
        throw Exception("URDF '" + source + "', line " + std::to_string(line) +
                        ": '%' is not allowed outside comments (urdfdom would print it as a printf format when it "
                        "reports an error)");
    std::vector<std::string> messages;
    const urdf::ModelInterfaceSharedPtr urdfModel = parseCapturingErrors(xml, messages);
    if (!urdfModel)
        throw Exception("cannot parse URDF '" + source + "': " +
                        (messages.empty() ? std::string("malformed XML or invalid URDF") : join(messages)));
    // A link with two parent joints makes urdfdom's links own each other (child_links are shared pointers): break
    // those links on every way out, or the model leaks.
    struct ReleaseLinks
    {
        const urdf::ModelInterfaceSharedPtr &model;
        ~ReleaseLinks()
        {
            for (auto &entry : model->links_)
                if (entry.second)
                    entry.second->child_links.clear();
        }
    } releaseLinks{urdfModel};
    const std::string where = "URDF '" + source + "'";
    // A link that urdfdom stopped reading would silently lose its collision geometry.
    const std::string cutShort = linkCutShort(messages);
    if (!cutShort.empty())
        throw Exception(where + ", link '" + cutShort + "': an element cannot be read, so the link's collision " +
                        "geometry would be lost (urdfdom: " + join(messages) + ")");

    auto model = std::shared_ptr<RobotModel>(new RobotModel());
    model->name_ = urdfModel->getName();
    model->source_ = source;

    urdf::LinkConstSharedPtr base = urdfModel->getRoot();
    if (!options.baseLink.empty())
    {
        base = urdfModel->getLink(options.baseLink);
        if (!base)
            throw Exception(where + ": base link '" + options.baseLink + "' not found");
    }

    // A URDF is a tree: urdfdom accepts a link with two parent joints (a loop, or two branches that meet), which
    // would make the walk below go round for ever.
    std::map<std::string, std::vector<std::string>> parentJoints;
    for (const auto &[name, joint] : urdfModel->joints_)
        if (joint)
            parentJoints[joint->child_link_name].push_back(name);
    for (const auto &[child, joints] : parentJoints)
        if (joints.size() > 1)
            throw Exception(where + ", link '" + child + "': two parent joints, '" + joints[0] + "' and '" + joints[1] +
                            "' (the joints form a loop, or two branches meet; a URDF must be a tree)");

    // Walk the subtree below the base depth-first (urdfdom's maps are sorted by name, not tree order).
    std::map<std::string, int> jointIndex;
    std::map<std::string, std::shared_ptr<const TriangleMesh>> meshCache;
    struct Pending
    {
        urdf::LinkConstSharedPtr link;
        int parent;
    };
    std::vector<Pending> stack{{base, -1}};
    while (!stack.empty())
    {
        const Pending item = stack.back();
        stack.pop_back();
        const urdf::Link &ul = *item.link;
        Link link;
        link.name = ul.name;
        link.parent = item.parent;
        if (item.parent >= 0)
        {
            const urdf::Joint &uj = *ul.parent_joint;
            Joint joint;
            joint.name = uj.name;
            const std::string jwhere = where + ", joint '" + uj.name + "'";
            joint.origin = toIsometry(uj.parent_to_joint_origin_transform, jwhere);
            joint.type = jointType(uj, jwhere);
            if (joint.type != JointType::FIXED)
            {
                joint.axis = Eigen::Vector3d(uj.axis.x, uj.axis.y, uj.axis.z);
                if (!(joint.axis.allFinite() && joint.axis.norm() > 1e-12))
                    throw Exception(jwhere + ": axis must be a non-zero vector");
                joint.axis.normalize();
                if (joint.type == JointType::CONTINUOUS)
                {
                    if (!(std::isfinite(options.continuousJointRange) && options.continuousJointRange > 0.0))
                        throw Exception(jwhere + ": a continuous joint needs a positive, finite range (got "
                                        "RobotModelOptions::continuousJointRange = " +
                                        std::to_string(options.continuousJointRange) + ")");
                    joint.lower = -options.continuousJointRange;
                    joint.upper = options.continuousJointRange;
                    joint.maxVelocity = uj.limits ? uj.limits->velocity : 0.0;
                }
                else
                {
                    if (!uj.limits)  // urdfdom rejects this itself; kept for models built from other sources
                        throw Exception(jwhere + ": a revolute or prismatic joint needs <limit>");
                    joint.lower = uj.limits->lower;
                    joint.upper = uj.limits->upper;
                    joint.maxVelocity = uj.limits->velocity;
                    if (!(joint.lower <= joint.upper))
                        throw Exception(jwhere + ": lower limit " + std::to_string(joint.lower) +
                                        " is above upper limit " + std::to_string(joint.upper));
                }
                if (uj.mimic)
                    joint.mimicMultiplier = uj.mimic->multiplier, joint.mimicOffset = uj.mimic->offset;
            }
            jointIndex[uj.name] = static_cast<int>(model->joints_.size());
            link.joint = static_cast<int>(model->joints_.size());
            model->joints_.push_back(joint);
        }
        for (const auto &collision : ul.collision_array)
        {
            if (!collision || !collision->geometry)
                continue;
            CollisionElement element;
            const std::string gwhere = where + ", link '" + ul.name + "'";
            element.origin = toIsometry(collision->origin, gwhere + " collision");
            switch (collision->geometry->type)
            {
                case urdf::Geometry::SPHERE:
                    element.shape = Shape::sphere(static_cast<const urdf::Sphere &>(*collision->geometry).radius);
                    break;
                case urdf::Geometry::BOX:
                {
                    const auto &d = static_cast<const urdf::Box &>(*collision->geometry).dim;
                    element.shape = Shape::box(d.x, d.y, d.z);
                    break;
                }
                case urdf::Geometry::CYLINDER:
                {
                    const auto &c = static_cast<const urdf::Cylinder &>(*collision->geometry);
                    element.shape = Shape::cylinder(c.radius, c.length);
                    break;
                }
                case urdf::Geometry::MESH:
                {
                    const auto &m = static_cast<const urdf::Mesh &>(*collision->geometry);
                    const std::string path = resolveMesh(m.filename, ul.name, options, baseDirectory, source);
                    const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
                    std::ostringstream key;
                    // Full precision: scales that differ in the 7th digit are different meshes.
                    key << std::setprecision(17) << path << '|' << scale.x() << ' ' << scale.y() << ' ' << scale.z();
                    auto &cached = meshCache[key.str()];
                    if (!cached)
                    {
                        try
                        {
                            cached = loadMesh(path, scale);
                        }
                        catch (const Exception &e)
                        {
                            throw Exception(gwhere + ": " + e.what());
                        }
                    }
                    element.shape = Shape::fromMesh(cached);
                    break;
                }
                default:
                    throw Exception(gwhere + ": unsupported collision geometry type");
            }
            element.shape.validate(gwhere + " collision geometry");
            link.collision.push_back(element);
        }
        const int index = static_cast<int>(model->links_.size());
        model->links_.push_back(link);
        // Push children in reverse so they are visited in URDF order.
        for (auto it = ul.child_links.rbegin(); it != ul.child_links.rend(); ++it)
            stack.push_back({*it, index});
    }

    // Mimic joints follow a joint of the model.
    for (const auto &[name, index] : jointIndex)
    {
        const auto uj = urdfModel->getJoint(name);
        if (!uj->mimic)
            continue;
        const auto master = jointIndex.find(uj->mimic->joint_name);
        if (master == jointIndex.end())
            throw Exception(where + ", joint '" + name + "': mimics unknown joint '" + uj->mimic->joint_name + "'");
        if (urdfModel->getJoint(uj->mimic->joint_name)->mimic)
            throw Exception(where + ", joint '" + name + "': mimics joint '" + uj->mimic->joint_name +
                            "', which is itself a mimic joint (chains of mimic joints are not supported)");
        model->joints_[index].mimicJoint = master->second;
    }

    // Planning joints: explicit list, or the movable joints from base to tip.
    auto isPlannable = [&](const Joint &j) { return j.type != JointType::FIXED && j.mimicJoint < 0; };
    if (!options.joints.empty())
    {
        for (const std::string &name : options.joints)
        {
            const auto it = jointIndex.find(name);
            if (it == jointIndex.end() && !urdfModel->getJoint(name))
                throw Exception(where + ": planning joint '" + name + "' not found");
            if (it == jointIndex.end())
                throw Exception(where + ": planning joint '" + name + "' is not below base link '" +
                                model->links_[0].name + "'");
            const Joint &j = model->joints_[it->second];
            if (!isPlannable(j))
                throw Exception(where + ": joint '" + name + "' cannot be planned (it is fixed or a mimic joint)");
            if (std::find(model->variableJoints_.begin(), model->variableJoints_.end(), it->second) !=
                model->variableJoints_.end())
                throw Exception(where + ": planning joint '" + name + "' is listed twice");
            model->variableJoints_.push_back(it->second);
        }
        // The tool link: the child of the last planning joint, unless a tip is named.
        const int lastJoint = model->variableJoints_.back();
        for (std::size_t i = 0; i < model->links_.size(); ++i)
            if (model->links_[i].joint == lastJoint)
                model->tipLink_ = static_cast<int>(i);
    }
    int tip = -1;
    if (!options.tipLink.empty())
    {
        if (!urdfModel->getLink(options.tipLink))
            throw Exception(where + ": tip link '" + options.tipLink + "' not found");
        tip = model->findLinkIndex(options.tipLink);
        if (tip < 0)
            throw Exception(where + ": tip link '" + options.tipLink + "' is not below base link '" +
                            model->links_[0].name + "'");
    }
    else if (options.joints.empty())
    {
        // No tip given: the model must be a single chain of movable joints.
        for (std::size_t i = 1; i < model->links_.size(); ++i)
        {
            if (!isPlannable(model->joints_[model->links_[i].joint]))
                continue;
            if (tip >= 0)
            {
                int a = static_cast<int>(i);
                while (a >= 0 && a != tip)
                    a = model->links_[a].parent;
                if (a != tip)
                    throw Exception(where + ": the movable joints below '" + model->links_[0].name +
                                    "' branch; give a tip link or an explicit joint list");
            }
            tip = static_cast<int>(i);
        }
        if (tip < 0)
            throw Exception(where + ": no movable joint below base link '" + model->links_[0].name + "'");
    }
    if (tip >= 0)
    {
        model->tipLink_ = tip;
        if (options.joints.empty())
        {
            for (int l = tip; l > 0; l = model->links_[l].parent)
                if (isPlannable(model->joints_[model->links_[l].joint]))
                    model->variableJoints_.push_back(model->links_[l].joint);
            std::reverse(model->variableJoints_.begin(), model->variableJoints_.end());
            if (model->variableJoints_.empty())
                throw Exception(where + ": no movable joint between base link '" + model->links_[0].name +
                                "' and tip link '" + options.tipLink + "'");
        }
    }
    model->finalize(options);
    return model;
}

RobotModelPtr RobotModelBuilder::pointRobot(unsigned int dimension, double radius, const std::vector<double> &lower,
                                            const std::vector<double> &upper, double maxVelocity,
                                            double maxAcceleration)
{
    if (dimension < 1 || dimension > 3)
        throw Exception("point robot: dimension must be 1, 2 or 3 (got " + std::to_string(dimension) + ")");
    auto bound = [&](const std::vector<double> &v, unsigned int i, const char *which) {
        if (v.size() != 1 && v.size() != dimension)
            throw Exception(std::string("point robot: ") + which + " bounds need 1 or " + std::to_string(dimension) +
                            " values (got " + std::to_string(v.size()) + ")");
        return v[v.size() == 1 ? 0 : i];
    };
    auto model = std::shared_ptr<RobotModel>(new RobotModel());
    model->name_ = "point" + std::to_string(dimension) + "d";
    model->source_ = "built-in point robot";
    model->links_.push_back({"world", -1, -1, {}, {}, {}});
    const char *axes[] = {"x", "y", "z"};
    for (unsigned int i = 0; i < dimension; ++i)
    {
        Joint j;
        j.name = axes[i];
        j.type = JointType::PRISMATIC;
        j.axis = Eigen::Vector3d::Unit(static_cast<Eigen::Index>(i));
        j.lower = bound(lower, i, "lower");
        j.upper = bound(upper, i, "upper");
        j.maxVelocity = maxVelocity;
        model->joints_.push_back(j);
        model->variableJoints_.push_back(static_cast<int>(i));
        Link link;
        link.name = i + 1 == dimension ? std::string("point") : std::string(axes[i]) + "_slider";
        link.parent = static_cast<int>(i);
        link.joint = static_cast<int>(i);
        model->links_.push_back(link);
    }
    CollisionElement sphere{Shape::sphere(radius), Eigen::Isometry3d::Identity()};
    sphere.shape.validate("point robot");
    model->links_.back().collision.push_back(sphere);
    model->tipLink_ = static_cast<int>(model->links_.size()) - 1;
    RobotModelOptions options;
    options.maxAcceleration = {maxAcceleration};
    model->finalize(options);
    return model;
}

RobotModelPtr RobotModelBuilder::planarArm(unsigned int numLinks, double linkLength, double linkRadius,
                                           double jointRange, double maxVelocity, double maxAcceleration)
{
    if (numLinks < 1)
        throw Exception("planar arm: needs at least one link");
    if (!(linkLength > 0.0 && std::isfinite(linkLength)) || !(jointRange > 0.0 && std::isfinite(jointRange)))
        throw Exception("planar arm: link length and joint range must be positive and finite");
    auto model = std::shared_ptr<RobotModel>(new RobotModel());
    model->name_ = "planar_arm_" + std::to_string(numLinks);
    model->source_ = "built-in planar arm";
    model->links_.push_back({"base", -1, -1, {}, {}, {}});
    // Capsules lie along local z; turn them onto the link's x axis.
    CollisionElement capsule{Shape::capsule(linkRadius, linkLength), Eigen::Isometry3d::Identity()};
    capsule.shape.validate("planar arm link");
    capsule.origin.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    capsule.origin.translation() = Eigen::Vector3d(0.5 * linkLength, 0.0, 0.0);
    for (unsigned int i = 0; i < numLinks; ++i)
    {
        Joint j;
        j.name = "joint" + std::to_string(i + 1);
        j.type = JointType::REVOLUTE;
        j.axis = Eigen::Vector3d::UnitZ();
        j.origin.translation() = Eigen::Vector3d(i == 0 ? 0.0 : linkLength, 0.0, 0.0);
        j.lower = -jointRange;
        j.upper = jointRange;
        j.maxVelocity = maxVelocity;
        model->joints_.push_back(j);
        model->variableJoints_.push_back(static_cast<int>(i));
        model->links_.push_back(
            {"link" + std::to_string(i + 1), static_cast<int>(i), static_cast<int>(i), {capsule}, {}, {}});
    }
    Joint toolJoint;
    toolJoint.name = "tool_joint";
    toolJoint.origin.translation() = Eigen::Vector3d(linkLength, 0.0, 0.0);
    model->joints_.push_back(toolJoint);
    model->links_.push_back({"tool", static_cast<int>(numLinks), static_cast<int>(numLinks), {}, {}, {}});
    model->tipLink_ = static_cast<int>(model->links_.size()) - 1;
    RobotModelOptions options;
    options.maxAcceleration = {maxAcceleration};
    model->finalize(options);
    return model;
}

RobotModelPtr RobotModel::fromUrdfFile(const std::string &filename, const RobotModelOptions &options)
{
    requireRegularFile(filename, "URDF file", MAX_URDF_BYTES);
    std::ifstream in(filename);
    if (!in)
        throw Exception("cannot read URDF file '" + filename + "': it does not exist or is not readable");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw Exception("cannot read URDF file '" + filename + "'");
    return RobotModelBuilder::fromUrdf(text.str(), options, directoryOf(filename), filename);
}

RobotModelPtr RobotModel::fromUrdfString(const std::string &xml, const RobotModelOptions &options,
                                         const std::string &baseDirectory, const std::string &sourceName)
{
    return RobotModelBuilder::fromUrdf(xml, options, baseDirectory, sourceName);
}

RobotModelPtr RobotModel::makePointRobot(unsigned int dimension, double radius, const std::vector<double> &lower,
                                         const std::vector<double> &upper, double maxVelocity,
                                         double maxAcceleration)
{
    return RobotModelBuilder::pointRobot(dimension, radius, lower, upper, maxVelocity, maxAcceleration);
}

RobotModelPtr RobotModel::makePlanarArm(unsigned int numLinks, double linkLength, double linkRadius,
                                        double jointRange, double maxVelocity, double maxAcceleration)
{
    return RobotModelBuilder::planarArm(numLinks, linkLength, linkRadius, jointRange, maxVelocity, maxAcceleration);
}

RobotModelPtr RobotModel::makeDefaultArm(const RobotModelOptions &options)
{
    RobotModelOptions o = options;
    if (o.baseLink.empty())
        o.baseLink = "base_link";
    if (o.tipLink.empty() && o.joints.empty())
        o.tipLink = "tool0";
    return fromUrdfString(defaultArmUrdf(), o, "", "built-in ompl_replan_arm.urdf");
}
}  // namespace ompl_replan::robot
