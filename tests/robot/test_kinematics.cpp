// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Forward kinematics of RobotModel against an independent KDL oracle, and the FK of the built-in robots.
#include "KdlOracle.h"
#include "TestUtils.h"

#include "ompl_replan/robot/RobotModel.h"
#include "robot/ChainKernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::robot;
using ompl_replan::test::KdlOracle;

namespace
{
constexpr double FK_TOLERANCE = 1e-9;
constexpr int SAMPLES = 200;

Eigen::VectorXd randomConfiguration(const RobotModel &model, std::mt19937 &rng)
{
    Eigen::VectorXd q(model.getDimension());
    for (unsigned int i = 0; i < model.getDimension(); ++i)
    {
        const Joint &j = model.getVariableJoint(i);
        q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    return q;
}

void expectPoseNear(const Eigen::Isometry3d &expected, const Eigen::Isometry3d &actual, double tolerance,
                    const std::string &what)
{
    for (int r = 0; r < 3; ++r)
    {
        EXPECT_NEAR(expected.translation()[r], actual.translation()[r], tolerance) << what << ", translation " << r;
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(expected.linear()(r, c), actual.linear()(r, c), tolerance)
                << what << ", R(" << r << "," << c << ")";
    }
}

/** Every link pose of \e model for SAMPLES random configurations against KDL's tree FK, and the tip pose
    against KDL's chain FK. Returns the number of link poses compared. */
int compareWithKdl(const RobotModel &model, const std::string &xml, const std::string &baseLink,
                   const std::string &tipLink, unsigned int seed)
{
    const KdlOracle oracle(xml, baseLink);
    // The oracle and the model see the same links below the base (KDL's tree has a root segment too).
    EXPECT_EQ(oracle.tree().getNrOfSegments() + 1, model.getLinks().size()) << model.getName();
    EXPECT_EQ(model.getLinks()[0].name, baseLink);
    EXPECT_EQ(model.getLinks()[model.getTipLink()].name, tipLink);

    std::mt19937 rng(seed);
    std::vector<Eigen::Isometry3d> transforms;
    int compared = 0;
    for (int s = 0; s < SAMPLES; ++s)
    {
        const Eigen::VectorXd q = randomConfiguration(model, rng);
        model.computeLinkTransforms(q, transforms);
        EXPECT_EQ(transforms.size(), model.getLinks().size());
        const KDL::JntArray values = oracle.jointValues(model, q);
        for (std::size_t l = 0; l < model.getLinks().size(); ++l)
        {
            const std::string &name = model.getLinks()[l].name;
            expectPoseNear(oracle.linkPose(values, name), transforms[l], FK_TOLERANCE,
                           model.getName() + " link " + name + " sample " + std::to_string(s));
            ++compared;
        }
        expectPoseNear(oracle.chainPose(values, tipLink), transforms[model.getTipLink()], FK_TOLERANCE,
                       model.getName() + " chain tip " + tipLink + " sample " + std::to_string(s));
        if (testing::Test::HasFailure())
            break;  // one broken sample says enough
    }
    return compared;
}
}  // namespace

TEST(RobotKinematics, PandaMatchesKdl)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto model = test::loadPanda();
    ASSERT_EQ(model->getDimension(), 7u);
    const std::string xml = test::readTextFile(test::robotsDir() + "/panda/panda.urdf");
    EXPECT_EQ(compareWithKdl(*model, xml, "panda_link0", "panda_link8", 1), SAMPLES * 9);
}

TEST(RobotKinematics, UR5eMatchesKdl)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto model = test::loadUR5e();
    ASSERT_EQ(model->getDimension(), 6u);
    const std::string xml = test::readTextFile(test::robotsDir() + "/ur5e/ur5e.urdf");
    // base_link and below: 12 links (world is above the base), including the side frames base and ft_frame.
    EXPECT_EQ(compareWithKdl(*model, xml, "base_link", "tool0", 2), SAMPLES * 12);
}

TEST(RobotKinematics, IiwaMatchesKdl)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto model = test::loadIiwa();
    ASSERT_EQ(model->getDimension(), 7u);
    const std::string xml = test::readTextFile(test::robotsDir() + "/iiwa14/iiwa14.urdf");
    EXPECT_EQ(compareWithKdl(*model, xml, "base_link", "tool0", 3), SAMPLES * 10);
}

TEST(RobotKinematics, UR5eFromWorldRootMatchesKdl)
{
    // Without a base link the URDF root (world) is the base; the fixed world->base_link joint is kept.
    OMPL_REPLAN_REQUIRE_ROBOTS();
    RobotModelOptions options;
    options.tipLink = "tool0";
    const auto model = RobotModel::fromUrdfFile(test::robotsDir() + "/ur5e/ur5e.urdf", options);
    const std::string xml = test::readTextFile(test::robotsDir() + "/ur5e/ur5e.urdf");
    EXPECT_EQ(compareWithKdl(*model, xml, "world", "tool0", 4), SAMPLES * 13);
}

TEST(RobotKinematics, DefaultArmMatchesKdl)
{
    const auto model = RobotModel::makeDefaultArm();
    ASSERT_EQ(model->getDimension(), 6u);
    EXPECT_EQ(compareWithKdl(*model, RobotModel::defaultArmUrdf(), "base_link", "tool0", 5), SAMPLES * 8);
}

TEST(RobotKinematics, PandaWithHandFingersHeldWhenNotPlanned)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const std::string file = test::robotsDir() + "/panda/panda_with_hand.urdf";
    RobotModelOptions options;
    options.baseLink = "panda_link0";
    options.tipLink = "panda_link8";
    const auto model = RobotModel::fromUrdfFile(file, options);
    ASSERT_EQ(model->getDimension(), 7u);
    for (const char *name : {"panda_finger_joint1", "panda_finger_joint2"})
    {
        bool found = false;
        for (const Joint &j : model->getJoints())
        {
            if (j.name != name)
                continue;
            found = true;
            EXPECT_EQ(j.type, JointType::PRISMATIC);
            EXPECT_EQ(j.variable, -1) << name << " is not a planning joint";
            EXPECT_DOUBLE_EQ(j.lower, 0.0);
            EXPECT_DOUBLE_EQ(j.upper, 0.04);
            EXPECT_GE(j.fixedPosition, j.lower);
            EXPECT_LE(j.fixedPosition, j.upper);
        }
        EXPECT_TRUE(found) << name;
    }
    // The fingers do not move with the configuration: hand-to-finger transforms are constant.
    const int hand = model->getLinkIndex("panda_hand");
    const int left = model->getLinkIndex("panda_leftfinger");
    const int right = model->getLinkIndex("panda_rightfinger");
    std::mt19937 rng(6);
    Eigen::Isometry3d leftInHand0, rightInHand0;
    for (int s = 0; s < 20; ++s)
    {
        std::vector<Eigen::Isometry3d> t;
        model->computeLinkTransforms(randomConfiguration(*model, rng), t);
        const Eigen::Isometry3d leftInHand = t[hand].inverse() * t[left];
        const Eigen::Isometry3d rightInHand = t[hand].inverse() * t[right];
        if (s == 0)
        {
            leftInHand0 = leftInHand;
            rightInHand0 = rightInHand;
            // Both fingers at the held position d: left at +d, right at -d along the hand's y axis.
            const double d = model->getJoints()[model->getLinks()[left].joint].fixedPosition;
            EXPECT_NEAR(leftInHand.translation().y(), d, 1e-12);
            EXPECT_NEAR(rightInHand.translation().y(), -d, 1e-12);
            EXPECT_NEAR(leftInHand.translation().z(), 0.0584, 1e-12);
        }
        expectPoseNear(leftInHand0, leftInHand, 1e-12, "left finger in hand");
        expectPoseNear(rightInHand0, rightInHand, 1e-12, "right finger in hand");
    }
    EXPECT_EQ(compareWithKdl(*model, test::readTextFile(file), "panda_link0", "panda_link8", 7), SAMPLES * 13);
}

TEST(RobotKinematics, PandaWithHandMimicFingerFollows)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const std::string file = test::robotsDir() + "/panda/panda_with_hand.urdf";
    RobotModelOptions options;
    options.baseLink = "panda_link0";
    options.joints = {"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                      "panda_joint5", "panda_joint6", "panda_joint7", "panda_finger_joint1"};
    options.tipLink = "panda_hand_tcp";
    const auto model = RobotModel::fromUrdfFile(file, options);
    ASSERT_EQ(model->getDimension(), 8u);
    EXPECT_EQ(model->getVariableNames().back(), "panda_finger_joint1");
    EXPECT_EQ(model->getLinks()[model->getTipLink()].name, "panda_hand_tcp");

    const int finger2 = model->getLinks()[model->getLinkIndex("panda_rightfinger")].joint;
    const Joint &mimic = model->getJoints()[finger2];
    EXPECT_EQ(mimic.variable, -1);
    ASSERT_GE(mimic.mimicJoint, 0);
    EXPECT_EQ(model->getJoints()[mimic.mimicJoint].name, "panda_finger_joint1");
    EXPECT_DOUBLE_EQ(mimic.mimicMultiplier, 1.0);
    EXPECT_DOUBLE_EQ(mimic.mimicOffset, 0.0);

    const int hand = model->getLinkIndex("panda_hand");
    const int right = model->getLinkIndex("panda_rightfinger");
    const int left = model->getLinkIndex("panda_leftfinger");
    std::mt19937 rng(8);
    for (int s = 0; s < 20; ++s)
    {
        const Eigen::VectorXd q = randomConfiguration(*model, rng);
        std::vector<Eigen::Isometry3d> t;
        model->computeLinkTransforms(q, t);
        // finger2 = 1 * finger1 + 0, along its axis (0 -1 0).
        EXPECT_NEAR((t[hand].inverse() * t[right]).translation().y(), -q[7], 1e-12);
        EXPECT_NEAR((t[hand].inverse() * t[left]).translation().y(), q[7], 1e-12);
    }
    EXPECT_EQ(compareWithKdl(*model, test::readTextFile(file), "panda_link0", "panda_hand_tcp", 9), SAMPLES * 13);
}

TEST(RobotKinematics, MimicMultiplierAndOffset)
{
    // mimic_chain.urdf: j1 (revolute), j2 mimics j1 with multiplier -2 and offset 0.1, j3 (prismatic) planned,
    // j4 (prismatic) mimics j3 with multiplier 0.5 and offset 0.01.
    const std::string file = test::resourcesDir() + "/robot/mimic_chain.urdf";
    RobotModelOptions options;
    options.tipLink = "tip";
    const auto model = RobotModel::fromUrdfFile(file, options);
    ASSERT_EQ(model->getDimension(), 2u);
    EXPECT_EQ(model->getVariableNames(), (std::vector<std::string>{"j1", "j3"}));
    const int l1 = model->getLinkIndex("l1"), l2 = model->getLinkIndex("l2");
    const int l3 = model->getLinkIndex("l3"), l4 = model->getLinkIndex("l4");
    std::mt19937 rng(10);
    for (int s = 0; s < 50; ++s)
    {
        const Eigen::VectorXd q = randomConfiguration(*model, rng);
        std::vector<Eigen::Isometry3d> t;
        model->computeLinkTransforms(q, t);
        // j2 turns about z of l1: the relative rotation angle is -2 q1 + 0.1.
        const Eigen::Matrix3d r12 = t[l1].linear().transpose() * t[l2].linear();
        const double angle2 = std::atan2(r12(1, 0), r12(0, 0));
        EXPECT_NEAR(std::remainder(angle2 - (-2.0 * q[0] + 0.1), 2 * M_PI), 0.0, 1e-12);
        // j4 slides along x of l3 from its origin (0.2 0 0): 0.5 q3 + 0.01.
        EXPECT_NEAR((t[l3].inverse() * t[l4]).translation().x(), 0.2 + 0.5 * q[1] + 0.01, 1e-12);
    }
    EXPECT_EQ(compareWithKdl(*model, test::readTextFile(file), "base", "tip", 11), SAMPLES * 6);
}

TEST(RobotKinematics, RawPointerOverloadIsIdentical)
{
    std::vector<RobotModelPtr> models{RobotModel::makeDefaultArm(), RobotModel::makePlanarArm(4),
                                      RobotModel::makePointRobot(3, 0.1, {-1.0}, {1.0})};
    if (test::haveRealRobots())
        models.push_back(test::loadPanda());
    std::mt19937 rng(12);
    for (const auto &model : models)
    {
        std::vector<Eigen::Isometry3d> raw(model->getLinks().size());
        std::vector<Eigen::Isometry3d> viaEigen;
        for (int s = 0; s < 20; ++s)
        {
            const Eigen::VectorXd q = randomConfiguration(*model, rng);
            // Poison the output so a link the raw overload forgets to write shows up.
            for (auto &t : raw)
                t.matrix().setConstant(std::nan(""));
            model->computeLinkTransforms(q.data(), raw.data());
            model->computeLinkTransforms(q, viaEigen);
            ASSERT_EQ(viaEigen.size(), raw.size());
            for (std::size_t l = 0; l < raw.size(); ++l)
            {
                EXPECT_TRUE(raw[l].matrix() == viaEigen[l].matrix()) << model->getName() << " link " << l;
                EXPECT_TRUE(raw[l].matrix().allFinite());
                EXPECT_TRUE(viaEigen[l].matrix() == model->computeLinkTransform(q, static_cast<int>(l)).matrix());
            }
        }
    }
}

namespace
{
/** The link poses of \e vector and \e scalar (one robot loaded both ways) at \e q: the same to rounding, each with
    the last row 0 0 0 1. */
void expectSamePoses(const RobotModel &vector, const RobotModel &scalar, const Eigen::VectorXd &q,
                     const std::string &what)
{
    std::vector<Eigen::Isometry3d> a, b;
    vector.computeLinkTransforms(q, a);
    scalar.computeLinkTransforms(q, b);
    for (std::size_t l = 0; l < a.size(); ++l)
    {
        expectPoseNear(b[l], a[l], 1e-13, what + " link " + std::to_string(l));
        EXPECT_EQ(a[l].matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1)) << what << " link " << l;
    }
}

/** expectSamePoses() on SAMPLES random configurations drawn with \e seed. */
void expectSameKinematics(const RobotModel &vector, const RobotModel &scalar, unsigned int seed,
                          const std::string &what)
{
    std::mt19937 rng(seed);
    for (int s = 0; s < SAMPLES; ++s)
        expectSamePoses(vector, scalar, randomConfiguration(vector, rng), what);
}
}  // namespace

TEST(RobotKinematics, ScalarAndVectorKinematicsAgree)
{
    // The AVX2 forward kinematics (where the CPU has it) and the scalar code, both against KDL and against each
    // other to rounding, on the arms whose joints all turn about z.
    struct Arm
    {
        std::string urdf, base, tip;
    };
    std::vector<Arm> arms;
    if (test::haveRealRobots())
        arms = {{"panda/panda.urdf", "panda_link0", "panda_link8"},
                {"ur5e/ur5e.urdf", "base_link", "tool0"},
                {"iiwa14/iiwa14.urdf", "base_link", "tool0"}};
    unsigned int seed = 30;
    for (const Arm &arm : arms)
    {
        RobotModelOptions options;
        options.baseLink = arm.base;
        options.tipLink = arm.tip;
        const std::string file = test::robotsDir() + "/" + arm.urdf;
        const auto vector = RobotModel::fromUrdfFile(file, options);
        options.vectorKinematics = false;
        const auto scalar = RobotModel::fromUrdfFile(file, options);
        EXPECT_EQ(vector->hasVectorKinematics(), robot::detail::vectorChainKernel() != nullptr) << arm.urdf;
        EXPECT_FALSE(scalar->hasVectorKinematics());
        const std::string xml = test::readTextFile(file);
        compareWithKdl(*scalar, xml, arm.base, arm.tip, ++seed);
        expectSameKinematics(*vector, *scalar, ++seed, arm.urdf);
    }
    // The default arm (built in, no meshes) the same way.
    RobotModelOptions options;
    options.vectorKinematics = false;
    const auto vector = RobotModel::makeDefaultArm(), scalar = RobotModel::makeDefaultArm(options);
    EXPECT_EQ(vector->hasVectorKinematics(), robot::detail::vectorChainKernel() != nullptr);
    // Prismatic joints (the point robot's) keep the scalar code.
    EXPECT_FALSE(RobotModel::makePointRobot(3, 0.1, {-1.0}, {1.0})->hasVectorKinematics());
    expectSameKinematics(*vector, *scalar, ++seed, "default arm");
}

TEST(RobotKinematics, VectorKinematicsAtQuadrantEdgesAndLargeAngles)
{
    // The AVX2 kernel's own sine and cosine reduce by pi/2 and pick the quadrant: angles on and beside the quadrant
    // edges, past the joint limits, and above the reduction's range (computed by the C library there), every joint
    // of the built-in arm at once so that each lane of the vector sees them.
    RobotModelOptions options;
    options.vectorKinematics = false;
    const auto vector = RobotModel::makeDefaultArm(), scalar = RobotModel::makeDefaultArm(options);
    std::vector<double> angles{0.0, 1e-300, 1e5, -1e5, 1.0000001e5, 5e5, -2e6};
    for (int k = -16; k <= 16; ++k)
        for (double offset : {0.0, 1e-12, -1e-12, 0.3})
            angles.push_back(k * M_PI / 4 + offset);
    const unsigned int n = vector->getDimension();
    for (std::size_t i = 0; i < angles.size(); ++i)
    {
        Eigen::VectorXd q(n);
        for (unsigned int j = 0; j < n; ++j)
            q[j] = angles[(i + j) % angles.size()];
        std::ostringstream what;
        what << "angles from " << angles[i];
        expectSamePoses(*vector, *scalar, q, what.str());
    }
}

TEST(RobotKinematics, VectorKernelSinesAndCosinesWithinAnUlp)
{
    // The kernel's own sincos through a one-joint chain (its pose's first column is cos, sin): within 2 ulp of
    // the C library's, over the range it reduces itself and at the quadrant edges, whatever the compiler fused.
    const robot::detail::ChainKernel kernel = robot::detail::vectorChainKernel();
    if (kernel == nullptr)
        GTEST_SKIP() << "no AVX2 kernel on this CPU or build";
    const int steps[6] = {0, 0, 0, 0, robot::detail::CHAIN_ABOUT_Z, 0};
    double origins[32] = {};
    for (int i = 0; i < 4; ++i)
        origins[5 * i] = origins[16 + 5 * i] = 1.0;
    const double axisFrames[18] = {};
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> small(-10.0, 10.0), large(-1e5, 1e5), jitter(-1e-9, 1e-9);
    std::uniform_int_distribution<int> edge(-400, 400);
    double worst = 0.0, worstAngle = 0.0;
    for (int n = 0; n < 300000; ++n)
    {
        const double angle = n % 3 == 0 ? small(rng) : n % 3 == 1 ? large(rng) : edge(rng) * M_PI / 4 + jitter(rng);
        double poses[32] = {};
        for (int i = 0; i < 4; ++i)
            poses[5 * i] = 1.0;
        kernel(steps, origins, axisFrames, 2, &angle, 1, poses);
        const double error = std::max(std::abs(poses[16] - std::cos(angle)), std::abs(poses[17] - std::sin(angle)));
        if (error > worst)
            worst = error, worstAngle = angle;
    }
    EXPECT_LE(worst, 4.5e-16) << "at " << worstAngle << " rad";
}

TEST(RobotKinematics, DefaultArmZeroPoseIsUR5)
{
    const auto model = RobotModel::makeDefaultArm();
    const Eigen::Isometry3d tool0 = model->computeLinkTransform(Eigen::VectorXd::Zero(6), model->getLinkIndex("tool0"));
    EXPECT_NEAR(tool0.translation().x(), 0.81725, 1e-6);
    EXPECT_NEAR(tool0.translation().y(), 0.19145, 1e-6);
    EXPECT_NEAR(tool0.translation().z(), -0.005491, 1e-6);
    EXPECT_EQ(model->getLinks()[model->getTipLink()].name, "tool0");
    // UR's zero pose: tool z along base +y (the flange faces sideways), tool x along -x.
    EXPECT_NEAR(tool0.linear()(1, 2), 1.0, 1e-6);
    EXPECT_NEAR(tool0.linear()(0, 0), -1.0, 1e-6);
}

TEST(RobotKinematics, PlanarArmGeometry)
{
    const unsigned int n = 5;
    const double length = 0.25;
    const auto model = RobotModel::makePlanarArm(n, length);
    ASSERT_EQ(model->getDimension(), n);
    const int tool = model->getTipLink();
    EXPECT_EQ(model->getLinks()[tool].name, "tool");

    // Straight: the tool at n*L on x.
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    Eigen::Isometry3d t = model->computeLinkTransform(q, tool);
    EXPECT_NEAR(t.translation().x(), n * length, 1e-12);
    EXPECT_NEAR(t.translation().y(), 0.0, 1e-12);
    EXPECT_NEAR(t.translation().z(), 0.0, 1e-12);

    // Straight but turned at the shoulder by 0.7: the whole arm rotates about z.
    q[0] = 0.7;
    t = model->computeLinkTransform(q, tool);
    EXPECT_NEAR(t.translation().x(), n * length * std::cos(0.7), 1e-12);
    EXPECT_NEAR(t.translation().y(), n * length * std::sin(0.7), 1e-12);
    EXPECT_TRUE(t.linear().isApprox(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));

    // Any configuration: the closed form of a planar chain.
    std::mt19937 rng(13);
    for (int s = 0; s < 50; ++s)
    {
        q = randomConfiguration(*model, rng);
        std::vector<Eigen::Isometry3d> transforms;
        model->computeLinkTransforms(q, transforms);
        double x = 0.0, y = 0.0, angle = 0.0;
        for (unsigned int i = 0; i < n; ++i)
        {
            // Link i+1's frame sits at the end of link i, turned by the sum of the angles so far.
            angle += q[i];
            const Eigen::Isometry3d &li = transforms[model->getLinkIndex("link" + std::to_string(i + 1))];
            EXPECT_NEAR(li.translation().x(), x, 1e-12);
            EXPECT_NEAR(li.translation().y(), y, 1e-12);
            EXPECT_NEAR(std::remainder(std::atan2(li.linear()(1, 0), li.linear()(0, 0)) - angle, 2 * M_PI), 0.0, 1e-12);
            x += length * std::cos(angle);
            y += length * std::sin(angle);
        }
        EXPECT_NEAR(transforms[tool].translation().x(), x, 1e-12);
        EXPECT_NEAR(transforms[tool].translation().y(), y, 1e-12);
        EXPECT_NEAR(transforms[tool].translation().z(), 0.0, 1e-12);
    }

    // Each link carries one capsule of the link's length, centred half-way along the link's x axis.
    for (unsigned int i = 1; i <= n; ++i)
    {
        const Link &link = model->getLinks()[model->getLinkIndex("link" + std::to_string(i))];
        ASSERT_EQ(link.collision.size(), 1u);
        const CollisionElement &c = link.collision[0];
        EXPECT_EQ(c.shape.type, ShapeType::CAPSULE);
        EXPECT_DOUBLE_EQ(c.shape.length, length);
        EXPECT_DOUBLE_EQ(c.shape.radius, 0.03);
        EXPECT_TRUE(c.origin.translation().isApprox(Eigen::Vector3d(0.5 * length, 0, 0), 1e-12));
        // The capsule's axis (local z) lies along the link's x axis.
        EXPECT_NEAR(std::abs((c.origin.linear() * Eigen::Vector3d::UnitZ()).x()), 1.0, 1e-12);
    }
}

TEST(RobotKinematics, PointRobotIsIdentityMap)
{
    std::mt19937 rng(14);
    for (unsigned int dim = 1; dim <= 3; ++dim)
    {
        const auto model = RobotModel::makePointRobot(dim, 0.05, {-2.0}, {3.0});
        ASSERT_EQ(model->getDimension(), dim);
        const int point = model->getTipLink();
        EXPECT_EQ(model->getLinks()[point].name, "point");
        ASSERT_EQ(model->getLinks()[point].collision.size(), 1u);
        EXPECT_EQ(model->getLinks()[point].collision[0].shape.type, ShapeType::SPHERE);
        EXPECT_DOUBLE_EQ(model->getLinks()[point].collision[0].shape.radius, 0.05);
        for (int s = 0; s < 20; ++s)
        {
            const Eigen::VectorXd q = randomConfiguration(*model, rng);
            const Eigen::Isometry3d t = model->computeLinkTransform(q, point);
            Eigen::Vector3d expected = Eigen::Vector3d::Zero();
            expected.head(dim) = q;
            EXPECT_TRUE(t.translation().isApprox(expected, 1e-15) || (t.translation() - expected).norm() < 1e-15)
                << "dimension " << dim << ": " << t.translation().transpose() << " vs " << expected.transpose();
            EXPECT_TRUE(t.linear().isIdentity(1e-15));
        }
    }
}
