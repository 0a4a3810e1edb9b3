// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_ROBOT_ROBOT_MODEL_
#define OMPL_REPLAN_ROBOT_ROBOT_MODEL_

#include "ompl_replan/robot/Geometry.h"
#include "ompl_replan/robot/SphereCover.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ompl_replan::robot
{
class RobotModel;
using RobotModelPtr = std::shared_ptr<RobotModel>;
using RobotModelConstPtr = std::shared_ptr<const RobotModel>;

/** \brief Acceleration limit used for every joint when the caller gives none (URDF has no acceleration
    limits): 3 rad/s^2 for revolute joints, 3 m/s^2 for prismatic ones. */
constexpr double DEFAULT_MAX_ACCELERATION = 3.0;

enum class JointType
{
    FIXED,
    REVOLUTE,
    CONTINUOUS,
    PRISMATIC
};

/** \brief A joint of the kinematic tree, as loaded from URDF. */
struct Joint
{
    std::string name;
    JointType type{JointType::FIXED};
    /** Unit axis in the joint frame. */
    Eigen::Vector3d axis{Eigen::Vector3d::UnitX()};
    /** Parent link frame to joint frame (URDF `<origin>`). */
    Eigen::Isometry3d origin{Eigen::Isometry3d::Identity()};
    double lower{0.0};
    double upper{0.0};
    double maxVelocity{0.0};
    double maxAcceleration{0.0};
    /** Index of this joint's value in a configuration vector, or -1 when it is not a planning joint. */
    int variable{-1};
    /** Index (into RobotModel::joints()) of the joint this one mimics, or -1. */
    int mimicJoint{-1};
    double mimicMultiplier{1.0};
    double mimicOffset{0.0};
    /** The position held by a movable joint that is neither planned nor mimicking a planned joint. */
    double fixedPosition{0.0};
};

/** \brief A link of the model. Links are stored parents first, the base link at index 0. */
struct Link
{
    std::string name;
    /** Index of the parent link in RobotModel::links(), -1 for the base link. */
    int parent{-1};
    /** Index in RobotModel::joints() of the joint from the parent to this link, -1 for the base link. */
    int joint{-1};
    std::vector<CollisionElement> collision;
    /** A conservative sphere cover of \e collision, in the link's frame, computed at load (coverShape() on each
        element, RobotModelOptions::spheresPerLink shared among them): whatever touches none of these spheres
        touches none of the link's collision geometry. Grouped by element, in element order. Empty without
        geometry. */
    std::vector<CollisionSphere> spheres;
    /** A finer cover of the same kind (RobotModelOptions::fineSpheresPerLink spheres), which the checker tests
        against a mesh before running an exact mesh test; empty when that option is 0. */
    std::vector<CollisionSphere> fineSpheres;
};

/** \brief How to turn a URDF into a planning model. */
struct RobotModelOptions
{
    /** Root of the model; every link below it is kept, with poses expressed in its frame. Empty: the URDF root. */
    std::string baseLink;
    /** The planning joints are the movable joints from baseLink down to tipLink. Empty: the model must have a
        single chain (one leaf) unless \e joints is given. */
    std::string tipLink;
    /** Explicit planning joints, in this order (instead of base-to-tip). */
    std::vector<std::string> joints;
    /** Directories searched for `package://NAME/rest`: the file is DIR/NAME/rest. Mesh paths that are not
        package URIs are resolved relative to the URDF file's folder. */
    std::vector<std::string> packagePaths;
    /** Acceleration limits: empty (DEFAULT_MAX_ACCELERATION), one value for every joint, or one per planning joint. */
    std::vector<double> maxAcceleration;
    /** Continuous joints have no URDF limits; planning bounds them to [-range, range] (range > 0). */
    double continuousJointRange{3.141592653589793};
    /** Link pairs never checked for self-collision, in addition to adjacent links. */
    std::vector<std::pair<std::string, std::string>> disabledCollisions;
    /** Configuration whose self-contacts are taken as allowed (pairs touching here never count as a
        collision). Empty: each joint at 0 clamped into its limits. Otherwise it must lie within the limits. */
    std::vector<double> referenceConfiguration;
    /** Spheres in each link's sphere cover (Link::spheres), shared evenly among its collision elements, at least
        one per element; a sphere element always gets exactly one. More spheres fit closer (fewer exact checks behind
        the checker's sphere filter) and cost more per sphere test. At least 1. */
    unsigned int spheresPerLink{DEFAULT_SPHERES_PER_LINK};
    /** Spheres in each link's finer cover (Link::fineSpheres), shared the same way; 0 for none. */
    unsigned int fineSpheresPerLink{DEFAULT_FINE_SPHERES_PER_LINK};
    /** Forward kinematics with AVX2 (a pose column per vector) where the build and the CPU have it and no joint
        is prismatic (an arm's); false keeps the scalar code. Both give the same poses but for rounding (a few units
        in the last place). */
    bool vectorKinematics{true};
};

/** \brief An immutable kinematic model of a robot: planning joints with their limits, forward kinematics of
    every link, and the links' collision geometry. Loaded from URDF with urdfdom, or built in code (point
    robot, planar arm). All methods are const and thread-safe; computeLinkTransforms() does not allocate. */
class RobotModel
{
public:
    /** \brief Loads a URDF file. Throws ompl_replan::Exception naming the file, link or joint on any error. */
    static RobotModelPtr fromUrdfFile(const std::string &filename, const RobotModelOptions &options = {});
    /** \brief Loads URDF text. Relative mesh paths resolve against \e baseDirectory. \e sourceName names the
        text in error messages. */
    static RobotModelPtr fromUrdfString(const std::string &xml, const RobotModelOptions &options = {},
                                        const std::string &baseDirectory = "",
                                        const std::string &sourceName = "<urdf string>");
    /** \brief A sphere of \e radius moving in R^dimension (dimension 1 to 3), bounds per axis (one value each, or
        one per axis). Its configuration is the centre's position. */
    static RobotModelPtr makePointRobot(unsigned int dimension, double radius, const std::vector<double> &lower,
                                        const std::vector<double> &upper, double maxVelocity = 1.0,
                                        double maxAcceleration = DEFAULT_MAX_ACCELERATION);
    /** \brief A planar arm of \e numLinks revolute joints about z, each link a capsule of \e linkLength along x.
        Joint limits [-jointRange, jointRange]. */
    static RobotModelPtr makePlanarArm(unsigned int numLinks, double linkLength = 0.3, double linkRadius = 0.03,
                                       double jointRange = 2.8, double maxVelocity = 1.5,
                                       double maxAcceleration = DEFAULT_MAX_ACCELERATION);
    /** \brief The project's own 6-axis arm (UR5-class dimensions, primitive shapes), embedded in the library. */
    static RobotModelPtr makeDefaultArm(const RobotModelOptions &options = {});
    /** \brief The URDF text of makeDefaultArm(). */
    static const std::string &defaultArmUrdf();

    const std::string &getName() const
    {
        return name_;
    }
    /** \brief The file or text name it was loaded from (for messages). */
    const std::string &getSource() const
    {
        return source_;
    }

    /** \brief Number of planning variables (the dimension of a configuration). */
    unsigned int getDimension() const
    {
        return static_cast<unsigned int>(variableJoints_.size());
    }
    const std::vector<Link> &getLinks() const
    {
        return links_;
    }
    const std::vector<Joint> &getJoints() const
    {
        return joints_;
    }
    /** \brief Indices into getJoints() of the planning joints, in configuration order. */
    const std::vector<int> &getVariableJoints() const
    {
        return variableJoints_;
    }
    const Joint &getVariableJoint(unsigned int variable) const
    {
        return joints_[variableJoints_[variable]];
    }
    std::vector<std::string> getVariableNames() const;

    /** \brief Index of a link by name; throws naming the link and the model if there is none. */
    int getLinkIndex(const std::string &name) const;
    /** \brief Index of a link by name, -1 if there is none. */
    int findLinkIndex(const std::string &name) const;
    /** \brief The tool link: the tip link of the chain (or the last planning joint's child link). */
    int getTipLink() const
    {
        return tipLink_;
    }

    Eigen::VectorXd getLowerLimits() const;
    Eigen::VectorXd getUpperLimits() const;
    Eigen::VectorXd getVelocityLimits() const;
    Eigen::VectorXd getAccelerationLimits() const;
    bool satisfiesBounds(const Eigen::Ref<const Eigen::VectorXd> &q) const;
    /** \brief Throws ompl_replan::Exception when \e q has the wrong size or a non-finite value; \e what names
        the configuration in the message. */
    void checkConfiguration(const Eigen::Ref<const Eigen::VectorXd> &q, const std::string &what) const;
    /** \brief The reference configuration for allowed self-contacts (see RobotModelOptions). */
    const Eigen::VectorXd &getReferenceConfiguration() const
    {
        return referenceConfiguration_;
    }

    /** \brief Forward kinematics: the pose of every link (in the base link's frame) for configuration \e q
        (getDimension() values). \e linkTransforms must hold getLinks().size() entries. No allocation. */
    void computeLinkTransforms(const double *q, Eigen::Isometry3d *linkTransforms) const;
    /** \brief Whether computeLinkTransforms() runs the vector code (RobotModelOptions::vectorKinematics, where the
        build and the CPU have AVX2 and no joint is prismatic). */
    bool hasVectorKinematics() const
    {
        return !chainSteps_.empty();
    }
    /** \brief Convenience form that resizes \e linkTransforms. */
    void computeLinkTransforms(const Eigen::Ref<const Eigen::VectorXd> &q,
                               std::vector<Eigen::Isometry3d> &linkTransforms) const;
    /** \brief Pose of one link (allocates; for tests and tools, not inner loops). */
    Eigen::Isometry3d computeLinkTransform(const Eigen::Ref<const Eigen::VectorXd> &q, int link) const;

    /** \brief True when the two links are never checked against each other: the same rigid body, adjacent
        (one movable joint apart, fixed joints folded), or disabled by the options. */
    bool isCollisionDisabled(int linkA, int linkB) const;
    /** \brief Link pairs (a < b), both with collision geometry, that self-collision checking considers
        before any reference-contact filtering. */
    std::vector<std::pair<int, int>> getSelfCollisionCandidatePairs() const;

private:
    RobotModel() = default;
    friend class RobotModelBuilder;

    void finalize(const RobotModelOptions &options);
    /** The position of \e joint at \e q (its variable, its mimic relation, or its fixed position). */
    double jointPosition(const Joint &joint, const double *q) const;

    std::string name_;
    std::string source_;
    std::vector<Link> links_;
    std::vector<Joint> joints_;
    std::vector<int> variableJoints_;
    int tipLink_{0};
    Eigen::VectorXd referenceConfiguration_;
    /** Rigid body index of each link (links joined only by fixed joints share one). */
    std::vector<int> body_;
    /** Row-major numLinks x numLinks matrix of disabled pairs. */
    std::vector<char> disabled_;
    /** The links whose joint turns about its frame's z axis, in order (computeLinkTransforms()). */
    std::vector<std::size_t> zJointLinks_;
    /** The vector forward kinematics (src/robot/ChainKernels.h): three values per link (parent, kind, angle
        index), the joint of each angle, each link's origin (16 column-major values) and axis frame (9); all empty
        when it is not used. */
    std::vector<int> chainSteps_;
    std::vector<int> chainAngleJoints_;
    std::vector<double> chainOrigins_;
    std::vector<double> chainAxisFrames_;
};
}  // namespace ompl_replan::robot

#endif
