// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Bad input to the robot layer: each case throws ompl_replan::Exception whose message names what is wrong.
#include "KdlOracle.h"
#include "TestUtils.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/robot/Geometry.h"
#include "ompl_replan/robot/RobotModel.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::robot;
using testing::AllOf;
using testing::HasSubstr;

namespace
{
using ompl_replan::test::errorOf;

std::string resource(const std::string &name)
{
    return test::resourcesDir() + "/robot/" + name;
}

const std::string LIMIT = R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)";

/** base -> (joint "elbow" of \e type, with \e body) -> arm, \e armXml inside link arm. */
std::string twoLinks(const std::string &type, const std::string &body, const std::string &armXml = "")
{
    return R"(<robot name="bad"><link name="base"/><link name="arm">)" + armXml +
           R"(</link><joint name="elbow" type=")" + type + R"("><parent link="base"/><child link="arm"/>)" + body +
           "</joint></robot>";
}

std::string collision(const std::string &geometry)
{
    return "<collision><geometry>" + geometry + "</geometry></collision>";
}

RobotModelPtr load(const std::string &xml, const RobotModelOptions &options = {})
{
    return RobotModel::fromUrdfString(xml, options, test::resourcesDir() + "/robot", "test.urdf");
}

/** base -> j1 -> l1 -> j2 -> l2, plus a fixed joint f from l1 to side; all movable joints revolute. */
const std::string CHAIN = R"(<robot name="chain">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="side"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="l1"/><child link="side"/></joint>
</robot>)";
}  // namespace

TEST(RobotBadInput, MissingFile)
{
    EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile("/nonexistent/robot.urdf"); }),
                AllOf(HasSubstr("/nonexistent/robot.urdf"), HasSubstr("does not exist")));
}

TEST(RobotBadInput, DirectoryInsteadOfFile)
{
    const std::string dir = test::resourcesDir() + "/robot";
    EXPECT_THAT(errorOf([&] { RobotModel::fromUrdfFile(dir); }), AllOf(HasSubstr(dir), HasSubstr("directory")));
}

// A device or a pipe is not a model: /dev/zero would be read until memory ran out.
TEST(RobotBadInput, DeviceInsteadOfFile)
{
    EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile("/dev/zero"); }),
                AllOf(HasSubstr("/dev/zero"), HasSubstr("not a regular file")));
    const std::string xml = twoLinks("revolute", LIMIT, collision(R"(<mesh filename="/dev/zero"/>)"));
    EXPECT_THAT(errorOf([&] { load(xml); }),
                AllOf(HasSubstr("'arm'"), HasSubstr("/dev/zero"), HasSubstr("not a regular file")));
}

// urdfdom prints a value it cannot read through printf as the format: "%n" there crashed the process (found by
// fuzz_urdf). A '%' outside comments is refused before urdfdom sees the text; one in a comment is harmless.
TEST(RobotBadInput, PercentOutsideComments)
{
    EXPECT_THAT(
        errorOf(
            [] {
                load("<robot name=\"a\">\n<link name=\"b\"/>\n<joint name=\"j\"><origin xyz=\"%n\"/></joint></robot>");
            }),
        AllOf(HasSubstr("test.urdf"), HasSubstr("line 3"), HasSubstr("'%'")));
    EXPECT_THAT(errorOf([] { load(R"(<robot name=><link/><joint name=><origin xyz=%n/></joint></robot>)"); }),
                HasSubstr("'%'"));
    // In a comment: read as usual (and refused for what it is, a model without a movable joint).
    EXPECT_THAT(errorOf([] { load("<!-- 100% of the links -->\n<robot name=\"a\"><link name=\"b\"/></robot>"); }),
                HasSubstr("no movable joint"));
}

TEST(RobotBadInput, MalformedXml)
{
    EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile(resource("malformed.urdf")); }),
                AllOf(HasSubstr("malformed.urdf"), HasSubstr("parse")));
    EXPECT_THAT(errorOf([] { load("this is not XML at all"); }), HasSubstr("test.urdf"));
    EXPECT_THAT(errorOf([] { load(""); }), HasSubstr("test.urdf"));
    EXPECT_THAT(errorOf([] { load("<robot name=\"empty\"/>"); }), HasSubstr("test.urdf"));
}

TEST(RobotBadInput, UnknownBaseAndTipLinks)
{
    RobotModelOptions options;
    options.baseLink = "no_such_base";
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("no_such_base"), HasSubstr("not found")));
    options.baseLink = "";
    options.tipLink = "no_such_tip";
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("no_such_tip"), HasSubstr("not found")));
}

TEST(RobotBadInput, TipNotBelowBase)
{
    RobotModelOptions options;
    options.baseLink = "l1";
    options.tipLink = "base";
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("'base'"), HasSubstr("not below")));
    // Tip equal to the base, or a tip reached through fixed joints only: no movable joint in between.
    options.tipLink = "l1";
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("l1"), HasSubstr("no movable joint")));
    options.tipLink = "side";
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("side"), HasSubstr("no movable joint")));
}

TEST(RobotBadInput, NoMovableJointOrBranchingWithoutTip)
{
    EXPECT_THAT(errorOf([] { load(twoLinks("fixed", "")); }), HasSubstr("no movable joint"));
    const std::string branching = R"(<robot name="fork">
      <link name="base"/><link name="a"/><link name="b"/>
      <joint name="ja" type="revolute"><parent link="base"/><child link="a"/>)" +
                                  LIMIT + R"(</joint>
      <joint name="jb" type="revolute"><parent link="base"/><child link="b"/>)" +
                                  LIMIT + R"(</joint></robot>)";
    EXPECT_THAT(errorOf([&] { load(branching); }), AllOf(HasSubstr("branch"), HasSubstr("tip")));
    // With a tip, or with an explicit joint list, the same tree is fine.
    RobotModelOptions options;
    options.tipLink = "b";
    EXPECT_EQ(load(branching, options)->getVariableNames(), std::vector<std::string>{"jb"});
    options.tipLink = "";
    options.joints = {"jb", "ja"};
    EXPECT_EQ(load(branching, options)->getDimension(), 2u);
}

TEST(RobotBadInput, JointsWithoutLimits)
{
    EXPECT_THAT(errorOf([] { load(twoLinks("revolute", R"(<axis xyz="0 0 1"/>)")); }), HasSubstr("elbow"));
    EXPECT_THAT(errorOf([] { load(twoLinks("prismatic", R"(<axis xyz="0 0 1"/>)")); }), HasSubstr("elbow"));
    // A continuous joint needs no position limits, but planning needs its velocity limit.
    EXPECT_THAT(errorOf([] { load(twoLinks("continuous", R"(<axis xyz="0 0 1"/>)")); }),
                AllOf(HasSubstr("elbow"), HasSubstr("velocity")));
    EXPECT_THAT(errorOf([] { load(twoLinks("revolute", R"(<limit lower="-1" upper="1" effort="1" velocity="0"/>)")); }),
                AllOf(HasSubstr("elbow"), HasSubstr("velocity")));
}

// A link with two parent joints (urdfdom accepts it): the joints form a loop, or two branches share a link. Either
// way the model is refused at once, naming the link and both joints (the tree walk used to run forever).
TEST(RobotBadInput, LinkWithTwoParentJoints)
{
    const std::string revolute = R"(type="revolute"><axis xyz="0 0 1"/>)" + LIMIT;
    const auto joint = [&](const std::string &name, const std::string &parent, const std::string &child)
    {
        return "<joint name=\"" + name + "\" " + revolute + "<parent link=\"" + parent + "\"/><child link=\"" + child +
               "\"/></joint>";
    };
    const std::string loop = R"(<robot name="loop"><link name="base"/><link name="l1"/><link name="l2"/>)" +
                             joint("j1", "base", "l1") + joint("j2", "l1", "l2") + joint("j3", "l2", "l1") + "</robot>";
    EXPECT_THAT(errorOf([&] { load(loop); }), AllOf(HasSubstr("test.urdf"), HasSubstr("link 'l1'"), HasSubstr("'j1'"),
                                                    HasSubstr("'j3'"), HasSubstr("two parent joints")));
    const std::string diamond = R"(<robot name="diamond"><link name="base"/><link name="a"/><link name="b"/>)"
                                R"(<link name="c"/>)" +
                                joint("ja", "base", "a") + joint("jb", "base", "b") + joint("jc1", "a", "c") +
                                joint("jc2", "b", "c") + "</robot>";
    EXPECT_THAT(errorOf([&] { load(diamond); }), AllOf(HasSubstr("link 'c'"), HasSubstr("'jc1'"), HasSubstr("'jc2'")));
}

// Origins of joints and collision elements must be finite (urdfdom refuses nan and inf itself) and of a robot's
// size: FCL's trees fail on huge coordinates.
TEST(RobotBadInput, NonFiniteOrHugeOrigins)
{
    for (const std::string xyz : {"nan 0 0", "0 inf 0", "1e200 0 0", "0 0 -2e3"})
    {
        const std::string bad = R"(<origin xyz=")" + xyz + R"("/>)";
        EXPECT_THAT(errorOf([&] { load(twoLinks("revolute", R"(<axis xyz="0 0 1"/>)" + LIMIT + bad)); }),
                    AllOf(HasSubstr("test.urdf"), HasSubstr("elbow"), HasSubstr("origin")))
            << xyz;
        const std::string element = "<collision>" + bad + R"(<geometry><sphere radius="0.1"/></geometry></collision>)";
        EXPECT_THAT(errorOf([&] { load(twoLinks("revolute", R"(<axis xyz="0 0 1"/>)" + LIMIT, element)); }),
                    AllOf(HasSubstr("test.urdf"), HasSubstr("arm"), HasSubstr("collision")))
            << xyz;
    }
    EXPECT_THAT(
        errorOf([&] { load(twoLinks("revolute", R"(<axis xyz="0 0 1"/>)" + LIMIT + R"(<origin xyz="1e200 0 0"/>)")); }),
        HasSubstr("beyond 1000 m"));
    EXPECT_THAT(
        errorOf([&] { load(twoLinks("revolute", R"(<axis xyz="0 0 1"/>)" + LIMIT + R"(<origin rpy="nan 0 0"/>)")); }),
        AllOf(HasSubstr("elbow"), HasSubstr("origin")));
}

TEST(RobotBadInput, LowerAboveUpper)
{
    EXPECT_THAT(errorOf([] { load(twoLinks("revolute", R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)")); }),
                AllOf(HasSubstr("elbow"), HasSubstr("lower limit")));
    EXPECT_THAT(
        errorOf([] { load(twoLinks("prismatic", R"(<limit lower="0.5" upper="0.4" effort="1" velocity="1"/>)")); }),
        AllOf(HasSubstr("elbow"), HasSubstr("lower limit")));
}

TEST(RobotBadInput, FloatingAndPlanarJoints)
{
    for (const char *type : {"floating", "planar"})
        EXPECT_THAT(errorOf([&] { load(twoLinks(type, LIMIT)); }), AllOf(HasSubstr("elbow"), HasSubstr("supported")))
            << type;
}

TEST(RobotBadInput, ZeroAxis)
{
    EXPECT_THAT(errorOf([] { load(twoLinks("revolute", R"(<axis xyz="0 0 0"/>)" + LIMIT)); }),
                AllOf(HasSubstr("elbow"), HasSubstr("axis")));
    EXPECT_THAT(errorOf([] { load(twoLinks("prismatic", R"(<axis xyz="0 0 0"/>)" + LIMIT)); }),
                AllOf(HasSubstr("elbow"), HasSubstr("axis")));
    // A non-unit axis is normalised.
    const auto model = load(twoLinks("prismatic", R"(<axis xyz="0 0 2"/>)" + LIMIT));
    EXPECT_TRUE(model->getVariableJoint(0).axis.isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(model->computeLinkTransform(Eigen::VectorXd::Constant(1, 0.5), 1).translation().z(), 0.5, 1e-15);
}

TEST(RobotBadInput, BadPrimitiveSizes)
{
    const std::vector<std::string> bad{
        R"(<box size="0 0.1 0.1"/>)",
        R"(<box size="0.1 -0.1 0.1"/>)",
        R"(<box size="0.1 0.1 nan"/>)",
        R"(<sphere radius="0"/>)",
        R"(<sphere radius="-0.1"/>)",
        R"(<sphere radius="nan"/>)",
        R"(<cylinder radius="0" length="0.1"/>)",
        R"(<cylinder radius="0.1" length="0"/>)",
        R"(<cylinder radius="0.1" length="-1"/>)",
        R"(<cylinder radius="nan" length="0.1"/>)",
        R"(<box size="0.1 0.1 inf"/>)",
    };
    for (const std::string &geometry : bad)
        EXPECT_THAT(errorOf([&] { load(twoLinks("revolute", LIMIT, collision(geometry))); }),
                    AllOf(HasSubstr("test.urdf"), HasSubstr("'arm'")))
            << geometry;
    EXPECT_NO_THROW(load(twoLinks("revolute", LIMIT, collision(R"(<box size="0.1 0.2 0.3"/>)"))));
}

TEST(RobotBadInput, UnsupportedGeometryIsNotDroppedSilently)
{
    // urdfdom 3 does not know <capsule>: a model that loses collision geometry must not load quietly.
    EXPECT_THAT(
        errorOf([] { load(twoLinks("revolute", LIMIT, collision(R"(<capsule radius="0.1" length="0.2"/>)"))); }),
        AllOf(HasSubstr("link 'arm'"), HasSubstr("capsule")));
    // urdfdom drops every collision element of such a link, the good ones too: still an error.
    EXPECT_THAT(errorOf([] {
                    load(twoLinks("revolute", LIMIT,
                                  collision(R"(<sphere radius="0.1"/>)") + collision(R"(<sphere radius="x"/>)")));
                }),
                AllOf(HasSubstr("link 'arm'"), HasSubstr("radius")));
    // urdfdom stops reading a link at a bad <visual> or <inertial> too, before its collision elements: an error
    // as well, even though visuals are not used.
    EXPECT_THAT(errorOf([] {
                    load(twoLinks("revolute", LIMIT,
                                  R"(<visual><geometry><capsule radius="0.1" length="0.2"/></geometry></visual>)" +
                                      collision(R"(<sphere radius="0.1"/>)")));
                }),
                AllOf(HasSubstr("link 'arm'"), HasSubstr("visual"), HasSubstr("capsule")));
    EXPECT_THAT(errorOf([] {
                    load(twoLinks("revolute", LIMIT,
                                  R"(<inertial><mass value="heavy"/></inertial>)" +
                                      collision(R"(<sphere radius="0.1"/>)")));
                }),
                AllOf(HasSubstr("link 'arm'"), HasSubstr("inertial")));
    // A good visual is ignored and the collision geometry kept.
    const auto model = load(twoLinks("revolute", LIMIT,
                                     R"(<visual><geometry><box size="1 1 1"/></geometry></visual>)" +
                                         collision(R"(<sphere radius="0.1"/>)")));
    EXPECT_EQ(model->getLinks()[model->getLinkIndex("arm")].collision.size(), 1u);
}

TEST(RobotBadInput, MissingMesh)
{
    const std::string xml = twoLinks("revolute", LIMIT, collision(R"(<mesh filename="meshes/no_such_mesh.stl"/>)"));
    EXPECT_THAT(errorOf([&] { load(xml); }),
                AllOf(HasSubstr("'arm'"), HasSubstr("meshes/no_such_mesh.stl"), HasSubstr("not found"),
                      HasSubstr(test::resourcesDir() + "/robot/meshes/no_such_mesh.stl")));
    EXPECT_THAT(
        errorOf([] { load(twoLinks("revolute", LIMIT, collision(R"(<mesh filename="/nonexistent/abs.stl"/>)"))); }),
        AllOf(HasSubstr("'arm'"), HasSubstr("/nonexistent/abs.stl")));
    EXPECT_THAT(errorOf([] { load(twoLinks("revolute", LIMIT, collision(R"(<mesh filename=""/>)"))); }),
                HasSubstr("'arm'"));
}

TEST(RobotBadInput, FileThatIsNotAMesh)
{
    for (const char *file : {"not_a_mesh.stl", "malformed.urdf", "meshes/empty_solid.stl", "meshes"})
    {
        const std::string xml =
            twoLinks("revolute", LIMIT, collision(std::string("<mesh filename=\"") + file + "\"/>"));
        EXPECT_THAT(errorOf([&] { load(xml); }), AllOf(HasSubstr("'arm'"), HasSubstr(file))) << file;
        EXPECT_THAT(errorOf([&] { loadMesh(resource(file)); }), HasSubstr(file)) << file;
    }
    EXPECT_THAT(errorOf([] { loadMesh("/nonexistent/mesh.stl"); }), HasSubstr("/nonexistent/mesh.stl"));
}

TEST(RobotBadInput, BadMeshScale)
{
    const std::string xml =
        twoLinks("revolute", LIMIT, collision(R"(<mesh filename="meshes/tetra_ascii.stl" scale="1 0 1"/>)"));
    EXPECT_THAT(errorOf([&] { load(xml); }), AllOf(HasSubstr("'arm'"), HasSubstr("scale")));
    EXPECT_THAT(errorOf([] { loadMesh(resource("meshes/tetra_ascii.stl"), Eigen::Vector3d(1, 1, std::nan(""))); }),
                AllOf(HasSubstr("tetra_ascii.stl"), HasSubstr("scale")));
}

TEST(RobotBadInput, PackageUris)
{
    const std::string xml = test::readTextFile(resource("package_mesh.urdf"));
    EXPECT_THAT(
        errorOf([&] { load(xml); }),
        AllOf(HasSubstr("'body'"), HasSubstr("package://test_pkg/meshes/tetra.stl"), HasSubstr("packagePaths")));
    RobotModelOptions options;
    options.packagePaths = {"/nonexistent", test::resourcesDir()};
    EXPECT_THAT(errorOf([&] { load(xml, options); }), AllOf(HasSubstr("'body'"), HasSubstr("not found"),
                                                            HasSubstr("/nonexistent/test_pkg/meshes/tetra.stl")));
    EXPECT_THAT(errorOf([&] {
                    load(twoLinks("revolute", LIMIT, collision(R"(<mesh filename="package://only_a_name"/>)")),
                         options);
                }),
                AllOf(HasSubstr("'arm'"), HasSubstr("package://only_a_name")));
}

TEST(RobotBadInput, BadAccelerationOptions)
{
    RobotModelOptions options;
    options.maxAcceleration = {1.0, 2.0, 3.0};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }),
                AllOf(HasSubstr("maxAcceleration"), HasSubstr("3 values"), HasSubstr("(2)")));
    for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    {
        options.maxAcceleration = {bad};
        EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("j1"), HasSubstr("acceleration"))) << bad;
        options.maxAcceleration = {1.0, bad};
        EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("j2"), HasSubstr("acceleration"))) << bad;
    }
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, 0.1, {0.0}, {1.0}, 1.0, 0.0); }), HasSubstr("acceleration"));
    EXPECT_THAT(errorOf([] { RobotModel::makePlanarArm(2, 0.3, 0.03, 2.0, 1.0, -3.0); }), HasSubstr("acceleration"));
}

TEST(RobotBadInput, BadExplicitJointList)
{
    RobotModelOptions options;
    options.joints = {"j1", "f"};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("'f'"), HasSubstr("fixed")));
    options.joints = {"j1", "no_such_joint"};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("no_such_joint"), HasSubstr("not found")));
    options.joints = {"j1", "j2", "j1"};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("'j1'"), HasSubstr("twice")));
    // A joint above the base link exists but is not part of the model.
    options.joints = {"j1", "j2"};
    options.baseLink = "l1";
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), AllOf(HasSubstr("'j1'"), HasSubstr("not below")));
}

TEST(RobotBadInput, MimicJoints)
{
    const std::string xml = test::readTextFile(resource("mimic_chain.urdf"));
    RobotModelOptions options;
    options.joints = {"j1", "j2"};
    EXPECT_THAT(errorOf([&] { load(xml, options); }), AllOf(HasSubstr("'j2'"), HasSubstr("mimic")));
    const std::string unknownMaster =
        twoLinks("revolute", LIMIT + R"(<mimic joint="nobody" multiplier="1" offset="0"/>)");
    EXPECT_THAT(errorOf([&] { load(unknownMaster); }), AllOf(HasSubstr("elbow"), HasSubstr("nobody")));
    const std::string self = twoLinks("revolute", LIMIT + R"(<mimic joint="elbow"/>)");
    EXPECT_THAT(errorOf([&] { load(self); }), HasSubstr("elbow"));
}

TEST(RobotBadInput, BadReferenceConfiguration)
{
    RobotModelOptions options;
    options.referenceConfiguration = {0.0, 0.0, 0.0};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }),
                AllOf(HasSubstr("reference configuration"), HasSubstr("3 values"), HasSubstr("2 planning joints")));
    options.referenceConfiguration = {0.0, std::nan("")};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }),
                AllOf(HasSubstr("reference configuration"), HasSubstr("j2"), HasSubstr("not finite")));
    options.referenceConfiguration = {0.0, 5.0};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }),
                AllOf(HasSubstr("reference configuration"), HasSubstr("j2"), HasSubstr("limits")));
}

TEST(RobotBadInput, BadDisabledCollisionPair)
{
    RobotModelOptions options;
    options.disabledCollisions = {{"l1", "nowhere"}};
    EXPECT_THAT(errorOf([&] { load(CHAIN, options); }), HasSubstr("'nowhere'"));
}

TEST(RobotBadInput, BadContinuousJointRange)
{
    const std::string xml = twoLinks("continuous", R"(<axis xyz="0 0 1"/><limit effort="1" velocity="1"/>)");
    for (double range : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    {
        RobotModelOptions options;
        options.continuousJointRange = range;
        EXPECT_THAT(errorOf([&] { load(xml, options); }), AllOf(HasSubstr("elbow"), HasSubstr("continuousJointRange")))
            << range;
    }
}

TEST(RobotBadInput, BadPointRobot)
{
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(0, 0.1, {0.0}, {1.0}); }), HasSubstr("dimension"));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(4, 0.1, {0.0}, {1.0}); }), HasSubstr("dimension"));
    EXPECT_THAT(errorOf([] {
                    RobotModel::makePointRobot(3, 0.1, {0.0, 0.0}, {1.0});
                }),
                AllOf(HasSubstr("lower"), HasSubstr("2")));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, 0.1, {0.0}, {}); }), HasSubstr("upper"));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, 0.1, {0.0, 2.0}, {1.0}); }), HasSubstr("'y'"));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, 0.1, {std::nan("")}, {1.0}); }), HasSubstr("'x'"));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, 0.1, {-INFINITY}, {1.0}); }), HasSubstr("'x'"));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, 0.0, {0.0}, {1.0}); }), HasSubstr("radius"));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, std::nan(""), {0.0}, {1.0}); }), HasSubstr("radius"));
    EXPECT_THAT(errorOf([] { RobotModel::makePointRobot(2, 0.1, {0.0}, {1.0}, 0.0); }), HasSubstr("velocity"));
}

TEST(RobotBadInput, BadPlanarArm)
{
    EXPECT_THAT(errorOf([] { RobotModel::makePlanarArm(0); }), HasSubstr("planar arm"));
    EXPECT_THAT(errorOf([] { RobotModel::makePlanarArm(2, 0.0); }), HasSubstr("length"));
    EXPECT_THAT(errorOf([] { RobotModel::makePlanarArm(2, 0.3, 0.0); }), HasSubstr("radius"));
    EXPECT_THAT(errorOf([] { RobotModel::makePlanarArm(2, 0.3, 0.03, -1.0); }), HasSubstr("range"));
    EXPECT_THAT(errorOf([] { RobotModel::makePlanarArm(2, 0.3, 0.03, 1.0, std::nan("")); }), HasSubstr("velocity"));
}

TEST(RobotBadInput, BadConfigurations)
{
    const auto arm = RobotModel::makeDefaultArm();
    std::vector<Eigen::Isometry3d> transforms;
    EXPECT_THAT(errorOf([&] { arm->computeLinkTransforms(Eigen::VectorXd::Zero(5), transforms); }),
                AllOf(HasSubstr("5 values"), HasSubstr("6 planning joints"), HasSubstr("ompl_replan_arm")));
    EXPECT_THAT(errorOf([&] { arm->computeLinkTransforms(Eigen::VectorXd::Zero(7), transforms); }),
                HasSubstr("7 values"));
    EXPECT_THAT(errorOf([&] { arm->computeLinkTransform(Eigen::VectorXd::Zero(0), 1); }), HasSubstr("0 values"));
    EXPECT_THAT(errorOf([&] { arm->checkConfiguration(Eigen::VectorXd::Zero(3), "the start"); }),
                AllOf(HasSubstr("the start"), HasSubstr("3 values")));
    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    q[2] = std::nan("");
    EXPECT_THAT(errorOf([&] { arm->checkConfiguration(q, "the goal"); }),
                AllOf(HasSubstr("the goal"), HasSubstr("elbow_joint"), HasSubstr("not finite")));
    EXPECT_THAT(errorOf([&] { arm->computeLinkTransforms(q, transforms); }), HasSubstr("elbow_joint"));
    q[2] = -std::numeric_limits<double>::infinity();
    EXPECT_THAT(errorOf([&] { arm->computeLinkTransform(q, 2); }), HasSubstr("elbow_joint"));
    q[2] = 0.0;
    EXPECT_NO_THROW(arm->checkConfiguration(q, "fine"));
}
