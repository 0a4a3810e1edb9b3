// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/robot/RobotModel.h"

#include "ChainKernels.h"
#include "ompl_replan/Exception.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#if __has_include(<xsimd/xsimd.hpp>) && !defined(OMPL_REPLAN_NO_XSIMD)
#include <xsimd/xsimd.hpp>
#define OMPL_REPLAN_FK_WITH_XSIMD 1
#endif

namespace ompl_replan::robot
{
namespace
{
/** cos and sin of angles[0, n), by lanes of the build's vector width where xsimd is there. */
void batchSinCos(const double *angles, std::size_t n, double *cosines, double *sines)
{
    std::size_t k = 0;
#ifdef OMPL_REPLAN_FK_WITH_XSIMD
    using Batch = xsimd::batch<double>;
    // Past 2^20 pi/2 xsimd reduces each lane with code that shifts negative values (undefined behaviour): lanes
    // that large go to the C library.
    constexpr double XSIMD_MEDIUM_RANGE = 8e5;
    for (; k + Batch::size <= n; k += Batch::size)
    {
        const Batch x = Batch::load_unaligned(angles + k);
        if (xsimd::any(xsimd::abs(x) > Batch(XSIMD_MEDIUM_RANGE)))
            break;
        const auto [s, c] = xsimd::sincos(x);
        s.store_unaligned(sines + k);
        c.store_unaligned(cosines + k);
    }
#endif
    for (; k < n; ++k)
    {
        cosines[k] = std::cos(angles[k]);
        sines[k] = std::sin(angles[k]);
    }
}

bool movable(JointType t)
{
    return t != JointType::FIXED;
}

/** The \e field of each variable joint of \e model, in variable order. */
Eigen::VectorXd variableJointValues(const RobotModel &model, double Joint::*field)
{
    Eigen::VectorXd v(model.getDimension());
    for (unsigned int i = 0; i < model.getDimension(); ++i)
        v[i] = model.getVariableJoint(i).*field;
    return v;
}
}  // namespace

std::vector<std::string> RobotModel::getVariableNames() const
{
    std::vector<std::string> names;
    names.reserve(variableJoints_.size());
    for (int j : variableJoints_)
        names.push_back(joints_[j].name);
    return names;
}

int RobotModel::findLinkIndex(const std::string &name) const
{
    for (std::size_t i = 0; i < links_.size(); ++i)
        if (links_[i].name == name)
            return static_cast<int>(i);
    return -1;
}

int RobotModel::getLinkIndex(const std::string &name) const
{
    const int i = findLinkIndex(name);
    if (i < 0)
        throw Exception("robot '" + name_ + "' (" + source_ + ") has no link '" + name + "' below its base link");
    return i;
}

Eigen::VectorXd RobotModel::getLowerLimits() const
{
    return variableJointValues(*this, &Joint::lower);
}

Eigen::VectorXd RobotModel::getUpperLimits() const
{
    return variableJointValues(*this, &Joint::upper);
}

Eigen::VectorXd RobotModel::getVelocityLimits() const
{
    return variableJointValues(*this, &Joint::maxVelocity);
}

Eigen::VectorXd RobotModel::getAccelerationLimits() const
{
    return variableJointValues(*this, &Joint::maxAcceleration);
}

bool RobotModel::satisfiesBounds(const Eigen::Ref<const Eigen::VectorXd> &q) const
{
    if (q.size() != static_cast<Eigen::Index>(getDimension()))
        return false;
    for (unsigned int i = 0; i < getDimension(); ++i)
    {
        const Joint &j = getVariableJoint(i);
        if (!(q[i] >= j.lower && q[i] <= j.upper))
            return false;
    }
    return true;
}

void RobotModel::checkConfiguration(const Eigen::Ref<const Eigen::VectorXd> &q, const std::string &what) const
{
    if (q.size() != static_cast<Eigen::Index>(getDimension()))
        throw Exception(what + " has " + std::to_string(q.size()) + " values but robot '" + name_ + "' has " +
                        std::to_string(getDimension()) + " planning joints");
    for (unsigned int i = 0; i < getDimension(); ++i)
        if (!std::isfinite(q[i]))
            throw Exception(what + ": value of joint '" + getVariableJoint(i).name + "' is not finite");
}

double RobotModel::jointPosition(const Joint &joint, const double *q) const
{
    if (joint.variable >= 0)
        return q[joint.variable];
    if (joint.mimicJoint >= 0)
    {
        const Joint &master = joints_[joint.mimicJoint];
        const double masterValue = master.variable >= 0 ? q[master.variable] : master.fixedPosition;
        return joint.mimicMultiplier * masterValue + joint.mimicOffset;
    }
    return joint.fixedPosition;
}

void RobotModel::computeLinkTransforms(const double *q, Eigen::Isometry3d *linkTransforms) const
{
    if (!chainSteps_.empty())
    {
        double angles[detail::MAX_CHAIN_ANGLES];
        for (std::size_t k = 0; k < chainAngleJoints_.size(); ++k)
            angles[k] = jointPosition(joints_[chainAngleJoints_[k]], q);
        linkTransforms[0].setIdentity();
        static_assert(sizeof(Eigen::Isometry3d) == 16 * sizeof(double), "a pose is its 4 x 4 matrix");
        detail::vectorChainKernel()(chainSteps_.data(), chainOrigins_.data(), chainAxisFrames_.data(), links_.size(),
                                    angles, chainAngleJoints_.size(), linkTransforms[0].matrix().data());
        return;
    }
    // The cosines and sines of the z-axis joints (most of an arm's), two at a time (a vector sincos costs about as
    // much as one scalar call): FK is a large part of a filtered collision check.
    constexpr std::size_t MAX_BATCHED = 64;
    double angles[MAX_BATCHED], cosines[MAX_BATCHED], sines[MAX_BATCHED];
    const std::size_t batched = std::min(zJointLinks_.size(), MAX_BATCHED);
    for (std::size_t k = 0; k < batched; ++k)
        angles[k] = jointPosition(joints_[links_[zJointLinks_[k]].joint], q);
    batchSinCos(angles, batched, cosines, sines);
    std::size_t nextBatched = 0;
    linkTransforms[0].setIdentity();
    for (std::size_t i = 1; i < links_.size(); ++i)
    {
        const Link &link = links_[i];
        const Joint &joint = joints_[link.joint];
        const Eigen::Isometry3d &parent = linkTransforms[link.parent];
        Eigen::Isometry3d &t = linkTransforms[i];
        if (joint.type == JointType::FIXED)
        {
            t = parent * joint.origin;
            continue;
        }
        t.makeAffine();
        t.translation() = parent.linear() * joint.origin.translation() + parent.translation();
        const Eigen::Matrix3d &o = joint.origin.linear();
        if (joint.type == JointType::PRISMATIC)
        {
            t.linear() = parent.linear() * o;
            t.translation() += t.linear() * (joint.axis * jointPosition(joint, q));
        }
        else if (joint.axis == Eigen::Vector3d::UnitZ())
        {
            // Most arms turn about their joint frames' z: origin * Rz(value) is two columns mixed.
            double c, s;
            if (nextBatched < batched && zJointLinks_[nextBatched] == i)
            {
                c = cosines[nextBatched];
                s = sines[nextBatched];
                ++nextBatched;
            }
            else
            {
                const double value = jointPosition(joint, q);
                c = std::cos(value);
                s = std::sin(value);
            }
            Eigen::Matrix3d m;
            m.col(0) = c * o.col(0) + s * o.col(1);
            m.col(1) = c * o.col(1) - s * o.col(0);
            m.col(2) = o.col(2);
            t.linear() = parent.linear() * m;
        }
        else
            t.linear() =
                parent.linear() * (o * Eigen::AngleAxisd(jointPosition(joint, q), joint.axis).toRotationMatrix());
    }
}

void RobotModel::computeLinkTransforms(const Eigen::Ref<const Eigen::VectorXd> &q,
                                       std::vector<Eigen::Isometry3d> &linkTransforms) const
{
    checkConfiguration(q, "configuration");
    linkTransforms.resize(links_.size());
    computeLinkTransforms(q.data(), linkTransforms.data());
}

Eigen::Isometry3d RobotModel::computeLinkTransform(const Eigen::Ref<const Eigen::VectorXd> &q, int link) const
{
    if (link < 0 || static_cast<std::size_t>(link) >= links_.size())
        throw Exception("robot '" + name_ + "': link index " + std::to_string(link) + " out of range");
    std::vector<Eigen::Isometry3d> transforms;
    computeLinkTransforms(q, transforms);
    return transforms[link];
}

bool RobotModel::isCollisionDisabled(int linkA, int linkB) const
{
    const std::size_t n = links_.size();
    return disabled_[static_cast<std::size_t>(linkA) * n + static_cast<std::size_t>(linkB)] != 0;
}

std::vector<std::pair<int, int>> RobotModel::getSelfCollisionCandidatePairs() const
{
    std::vector<std::pair<int, int>> pairs;
    const int n = static_cast<int>(links_.size());
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            if (!links_[a].collision.empty() && !links_[b].collision.empty() && !isCollisionDisabled(a, b))
                pairs.emplace_back(a, b);
    return pairs;
}

void RobotModel::finalize(const RobotModelOptions &options)
{
    const std::size_t n = links_.size();
    zJointLinks_.clear();
    for (std::size_t i = 1; i < n; ++i)
    {
        const Joint &joint = joints_[links_[i].joint];
        if (joint.type != JointType::FIXED && joint.type != JointType::PRISMATIC &&
            joint.axis == Eigen::Vector3d::UnitZ())
            zJointLinks_.push_back(i);
    }
    const std::string where = "robot '" + name_ + "' (" + source_ + ")";

    // The vector forward kinematics, where no joint slides (computeLinkTransforms()).
    chainSteps_.clear();
    chainAngleJoints_.clear();
    chainOrigins_.clear();
    chainAxisFrames_.clear();
    bool chain = options.vectorKinematics && detail::vectorChainKernel() != nullptr;
    for (std::size_t i = 1; i < n && chain; ++i)
        chain = joints_[links_[i].joint].type != JointType::PRISMATIC;
    if (chain)
    {
        chainSteps_.assign(3 * n, 0);
        chainOrigins_.assign(16 * n, 0.0);
        chainAxisFrames_.assign(9 * n, 0.0);
        for (std::size_t i = 1; i < n; ++i)
        {
            const Joint &joint = joints_[links_[i].joint];
            Eigen::Isometry3d origin = joint.origin;
            int kind = detail::CHAIN_FIXED;
            if (joint.type != JointType::FIXED)
            {
                kind = joint.axis == Eigen::Vector3d::UnitZ() ? detail::CHAIN_ABOUT_Z : detail::CHAIN_ABOUT_AXIS;
                chainSteps_[3 * i + 2] = static_cast<int>(chainAngleJoints_.size());
                chainAngleJoints_.push_back(links_[i].joint);
            }
            if (kind == detail::CHAIN_ABOUT_AXIS)
            {
                // Q = [u v a], right-handed: Rot(a, angle) = Q Rz(angle) Q^T.
                const Eigen::Vector3d a = joint.axis.normalized();
                const Eigen::Vector3d u =
                    a.cross(std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).normalized();
                Eigen::Matrix3d q;
                q << u, a.cross(u), a;
                origin.linear() = origin.linear() * q;
                Eigen::Map<Eigen::Matrix3d> axisFrame(&chainAxisFrames_[9 * i]);
                axisFrame = q.transpose();
            }
            chainSteps_[3 * i] = links_[i].parent;
            chainSteps_[3 * i + 1] = kind;
            Eigen::Map<Eigen::Matrix4d> originMatrix(&chainOrigins_[16 * i]);
            originMatrix = origin.matrix();
        }
        if (chainAngleJoints_.size() > detail::MAX_CHAIN_ANGLES)
        {
            chainSteps_.clear();
            chainAngleJoints_.clear();
            chainOrigins_.clear();
            chainAxisFrames_.clear();
        }
    }

    // The sphere cover of every link's collision geometry.
    if (options.spheresPerLink == 0)
        throw Exception(where + ": spheresPerLink must be at least 1");
    auto cover = [](const Link &link, unsigned int perLink)
    {
        std::vector<CollisionSphere> spheres;
        const std::size_t elements = link.collision.size();
        for (std::size_t e = 0; e < elements && perLink > 0; ++e)
        {
            const CollisionElement &ce = link.collision[e];
            const auto share = static_cast<unsigned int>(std::max<std::size_t>(1, perLink / elements));
            for (const Ball &b : coverShape(ce.shape, share))
                spheres.push_back({ce.origin * b.center, b.radius, static_cast<int>(e)});
        }
        return spheres;
    };
    for (Link &link : links_)
    {
        link.spheres = cover(link, options.spheresPerLink);
        link.fineSpheres = cover(link, options.fineSpheresPerLink);
    }

    // Acceleration limits: URDF has none, so they come from the caller.
    const auto &acc = options.maxAcceleration;
    if (!acc.empty() && acc.size() != 1 && acc.size() != variableJoints_.size())
        throw Exception(where + ": maxAcceleration has " + std::to_string(acc.size()) +
                        " values; give one for every joint or one per planning joint (" +
                        std::to_string(variableJoints_.size()) + ")");
    for (std::size_t i = 0; i < variableJoints_.size(); ++i)
    {
        Joint &j = joints_[variableJoints_[i]];
        j.variable = static_cast<int>(i);
        const double a = acc.empty() ? DEFAULT_MAX_ACCELERATION : acc[acc.size() == 1 ? 0 : i];
        if (!(std::isfinite(a) && a > 0.0))
            throw Exception(where + ": acceleration limit of joint '" + j.name + "' must be positive and finite");
        j.maxAcceleration = a;
        if (!(std::isfinite(j.maxVelocity) && j.maxVelocity > 0.0))
            throw Exception(where + ": joint '" + j.name + "' has no positive velocity limit");
        if (!(j.lower <= j.upper) || !std::isfinite(j.lower) || !std::isfinite(j.upper))
            throw Exception(where + ": joint '" + j.name + "' has invalid position limits [" + std::to_string(j.lower) +
                            ", " + std::to_string(j.upper) + "]");
    }
    // Movable joints that are not planned hold a position inside their limits.
    for (Joint &j : joints_)
        if (movable(j.type) && j.variable < 0 && j.mimicJoint < 0)
            j.fixedPosition = std::clamp(0.0, j.lower, j.upper);

    // Reference configuration: where self-contacts are taken as allowed.
    if (options.referenceConfiguration.empty())
    {
        referenceConfiguration_.resize(getDimension());
        for (unsigned int i = 0; i < getDimension(); ++i)
            referenceConfiguration_[i] = std::clamp(0.0, getVariableJoint(i).lower, getVariableJoint(i).upper);
    }
    else
    {
        referenceConfiguration_ = Eigen::Map<const Eigen::VectorXd>(
            options.referenceConfiguration.data(), static_cast<Eigen::Index>(options.referenceConfiguration.size()));
        checkConfiguration(referenceConfiguration_, where + ": reference configuration");
        for (unsigned int i = 0; i < getDimension(); ++i)
        {
            const Joint &j = getVariableJoint(i);
            const double v = referenceConfiguration_[i];
            if (v < j.lower || v > j.upper)
            {
                std::ostringstream os;
                os << where << ": reference configuration: value " << v << " of joint '" << j.name
                   << "' is outside its limits [" << j.lower << ", " << j.upper << "]";
                throw Exception(os.str());
            }
        }
    }

    // Rigid bodies: a link joined to its parent by a fixed joint (or by a movable joint that is neither
    // planned nor mimicking a planned one) moves with it.
    auto rigid = [&](const Joint &j)
    {
        if (!movable(j.type))
            return true;
        if (j.variable >= 0)
            return false;
        return j.mimicJoint < 0 || joints_[j.mimicJoint].variable < 0;
    };
    body_.assign(n, 0);
    int bodies = 1;
    for (std::size_t i = 1; i < n; ++i)
        body_[i] = rigid(joints_[links_[i].joint]) ? body_[links_[i].parent] : bodies++;
    std::vector<char> adjacentBodies(static_cast<std::size_t>(bodies * bodies), 0);
    for (std::size_t i = 1; i < n; ++i)
    {
        const int a = body_[i], b = body_[links_[i].parent];
        adjacentBodies[a * bodies + b] = adjacentBodies[b * bodies + a] = 1;
    }
    disabled_.assign(n * n, 0);
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = 0; b < n; ++b)
            disabled_[a * n + b] = a == b || body_[a] == body_[b] || adjacentBodies[body_[a] * bodies + body_[b]];
    for (const auto &[first, second] : options.disabledCollisions)
    {
        const int a = findLinkIndex(first), b = findLinkIndex(second);
        if (a < 0 || b < 0)
            throw Exception(where + ": disabled collision pair (" + first + ", " + second + ") names unknown link '" +
                            (a < 0 ? first : second) + "'");
        disabled_[a * n + b] = disabled_[b * n + a] = 1;
    }
}
}  // namespace ompl_replan::robot
