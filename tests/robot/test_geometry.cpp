// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Collision geometry: URDF primitives, meshes through assimp (scale, relative paths, package://), Shape helpers.
#include "KdlOracle.h"
#include "TestUtils.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/robot/Geometry.h"
#include "ompl_replan/robot/RobotModel.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::robot;
using testing::HasSubstr;

namespace
{
std::string resource(const std::string &name)
{
    return test::resourcesDir() + "/robot/" + name;
}

/** URDF rpy: fixed axes X, then Y, then Z. */
Eigen::Isometry3d urdfPose(double x, double y, double z, double roll, double pitch, double yaw)
{
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, z);
    t.linear() =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    return t;
}

void expectIsometryNear(const Eigen::Isometry3d &expected, const Eigen::Isometry3d &actual, double tolerance)
{
    EXPECT_TRUE(expected.matrix().isApprox(actual.matrix(), tolerance) ||
                (expected.matrix() - actual.matrix()).cwiseAbs().maxCoeff() < tolerance)
        << "expected\n"
        << expected.matrix() << "\nactual\n"
        << actual.matrix();
}

void expectBoxNear(const Eigen::AlignedBox3d &box, const Eigen::Vector3d &min, const Eigen::Vector3d &max,
                   double tolerance)
{
    for (int i = 0; i < 3; ++i)
    {
        EXPECT_NEAR(box.min()[i], min[i], tolerance) << "min " << i;
        EXPECT_NEAR(box.max()[i], max[i], tolerance) << "max " << i;
    }
}

/** The triangle count in a binary STL header (bytes 80..83, little endian). */
std::uint32_t stlTriangleCount(const std::string &file, std::size_t &fileSize)
{
    std::ifstream in(file, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    fileSize = bytes.size();
    if (bytes.size() < 84)
        return 0;
    const auto *p = reinterpret_cast<const unsigned char *>(bytes.data() + 80);
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

void expectValidMesh(const TriangleMesh &mesh)
{
    for (const auto &t : mesh.triangles)
        for (int i : t)
        {
            EXPECT_GE(i, 0);
            EXPECT_LT(i, static_cast<int>(mesh.vertices.size()));
        }
    for (const auto &v : mesh.vertices)
        EXPECT_TRUE(v.allFinite());
}

// The tetrahedron in meshes/tetra_ascii.stl.
const Eigen::Vector3d TETRA_MIN(-0.05, 0.01, -0.02);
const Eigen::Vector3d TETRA_MAX(0.05, 0.21, 0.28);
}  // namespace

TEST(RobotGeometry, PrimitivesFromUrdf)
{
    const auto model = RobotModel::fromUrdfFile(resource("primitives.urdf"));
    ASSERT_EQ(model->getDimension(), 3u);

    const Link &base = model->getLinks()[model->getLinkIndex("base")];
    ASSERT_EQ(base.collision.size(), 1u);
    EXPECT_EQ(base.collision[0].shape.type, ShapeType::BOX);
    EXPECT_TRUE(base.collision[0].shape.size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
    expectIsometryNear(urdfPose(0.1, 0.2, 0.3, 0.5, -0.3, 1.2), base.collision[0].origin, 1e-12);
    expectBoxNear(base.collision[0].shape.localBounds(), {-0.05, -0.1, -0.15}, {0.05, 0.1, 0.15}, 1e-15);

    const Link &sphere = model->getLinks()[model->getLinkIndex("sphere_link")];
    ASSERT_EQ(sphere.collision.size(), 1u);
    EXPECT_EQ(sphere.collision[0].shape.type, ShapeType::SPHERE);
    EXPECT_DOUBLE_EQ(sphere.collision[0].shape.radius, 0.05);
    expectIsometryNear(urdfPose(0, 0, 0.1, 0, 0, 0), sphere.collision[0].origin, 1e-15);
    expectBoxNear(sphere.collision[0].shape.localBounds(), Eigen::Vector3d::Constant(-0.05),
                  Eigen::Vector3d::Constant(0.05), 1e-15);

    const Link &cylinder = model->getLinks()[model->getLinkIndex("cylinder_link")];
    ASSERT_EQ(cylinder.collision.size(), 2u) << "every <collision> element of a link is kept";
    EXPECT_EQ(cylinder.collision[0].shape.type, ShapeType::CYLINDER);
    EXPECT_DOUBLE_EQ(cylinder.collision[0].shape.radius, 0.02);
    EXPECT_DOUBLE_EQ(cylinder.collision[0].shape.length, 0.3);
    expectIsometryNear(urdfPose(0.02, -0.01, 0.15, M_PI / 2, 0, 0.25), cylinder.collision[0].origin, 1e-12);
    // roll pi/2 then yaw 0.25: the cylinder's axis (local z) lies in the xy plane.
    const Eigen::Vector3d axis = cylinder.collision[0].origin.linear() * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(axis.z(), 0.0, 1e-12);
    EXPECT_NEAR(axis.x(), std::sin(0.25), 1e-12);
    EXPECT_NEAR(axis.y(), -std::cos(0.25), 1e-12);
    expectBoxNear(cylinder.collision[0].shape.localBounds(), {-0.02, -0.02, -0.15}, {0.02, 0.02, 0.15}, 1e-15);
    EXPECT_EQ(cylinder.collision[1].shape.type, ShapeType::SPHERE);
    EXPECT_DOUBLE_EQ(cylinder.collision[1].shape.radius, 0.03);
    expectIsometryNear(Eigen::Isometry3d::Identity(), cylinder.collision[1].origin, 0.0);
}

TEST(RobotGeometry, ScaledMeshRelativeToUrdfFile)
{
    const auto model = RobotModel::fromUrdfFile(resource("primitives.urdf"));
    const Link &link = model->getLinks()[model->getLinkIndex("mesh_link")];
    ASSERT_EQ(link.collision.size(), 1u);
    const Shape &shape = link.collision[0].shape;
    ASSERT_EQ(shape.type, ShapeType::MESH);
    ASSERT_TRUE(shape.mesh);
    EXPECT_EQ(shape.mesh->triangles.size(), 4u);
    expectValidMesh(*shape.mesh);
    EXPECT_THAT(shape.mesh->source, HasSubstr("tetra_ascii.stl"));
    const Eigen::Vector3d scale(2, 3, 0.5);
    expectBoxNear(shape.localBounds(), scale.cwiseProduct(TETRA_MIN), scale.cwiseProduct(TETRA_MAX), 1e-6);
    expectIsometryNear(urdfPose(0, 0, 0.05, 0, 0, 0), link.collision[0].origin, 1e-15);

    // The same URDF loaded from another working directory's point of view: from a string with the folder given.
    const auto fromString = RobotModel::fromUrdfString(test::readTextFile(resource("primitives.urdf")), {},
                                                       test::resourcesDir() + "/robot", "primitives (string)");
    const Shape &again = fromString->getLinks()[fromString->getLinkIndex("mesh_link")].collision[0].shape;
    expectBoxNear(again.localBounds(), scale.cwiseProduct(TETRA_MIN), scale.cwiseProduct(TETRA_MAX), 1e-6);
}

TEST(RobotGeometry, AsciiStl)
{
    const auto mesh = loadMesh(resource("meshes/tetra_ascii.stl"));
    ASSERT_TRUE(mesh);
    EXPECT_EQ(mesh->triangles.size(), 4u);
    expectValidMesh(*mesh);
    // The distinct vertices are exactly the tetrahedron's four corners (float precision: STL stores floats).
    std::set<std::tuple<long, long, long>> corners;
    for (const auto &v : mesh->vertices)
        corners.emplace(std::lround(v.x() * 1e5), std::lround(v.y() * 1e5), std::lround(v.z() * 1e5));
    const std::set<std::tuple<long, long, long>> expected{
        {-5000, 1000, -2000}, {5000, 1000, -2000}, {-5000, 21000, -2000}, {-5000, 1000, 28000}};
    EXPECT_EQ(corners, expected);
    Eigen::AlignedBox3d box = Shape::fromMesh(mesh).localBounds();
    expectBoxNear(box, TETRA_MIN, TETRA_MAX, 1e-7);
    // Each triangle is a real face (no degenerate one): the four face areas.
    double area = 0.0;
    for (const auto &t : mesh->triangles)
        area += 0.5 *
                (mesh->vertices[t[1]] - mesh->vertices[t[0]]).cross(mesh->vertices[t[2]] - mesh->vertices[t[0]]).norm();
    const double a = 0.1, b = 0.2, c = 0.3;
    const double expectedArea =
        0.5 * (a * b + a * c + b * c) + 0.5 * std::sqrt(a * a * b * b + a * a * c * c + b * b * c * c);
    EXPECT_NEAR(area, expectedArea, 1e-7);
}

TEST(RobotGeometry, LoadMeshScale)
{
    const auto unit = loadMesh(resource("meshes/tetra_ascii.stl"));
    const auto scaled = loadMesh(resource("meshes/tetra_ascii.stl"), Eigen::Vector3d(-1.0, 4.0, 0.1));
    ASSERT_EQ(unit->vertices.size(), scaled->vertices.size());
    for (std::size_t i = 0; i < unit->vertices.size(); ++i)
        EXPECT_TRUE(scaled->vertices[i].isApprox(unit->vertices[i].cwiseProduct(Eigen::Vector3d(-1.0, 4.0, 0.1))));
    // A negative scale mirrors the mesh.
    expectBoxNear(Shape::fromMesh(scaled).localBounds(), {-0.05, 0.04, -0.002}, {0.05, 0.84, 0.028}, 1e-7);
}

TEST(RobotGeometry, PackageUriThroughSearchPath)
{
    RobotModelOptions options;
    // The first folder lacks the package; the second has it.
    options.packagePaths = {test::resourcesDir(), test::resourcesDir() + "/robot/packages"};
    const auto model = RobotModel::fromUrdfFile(resource("package_mesh.urdf"), options);
    const Link &body = model->getLinks()[model->getLinkIndex("body")];
    ASSERT_EQ(body.collision.size(), 1u);
    const Shape &shape = body.collision[0].shape;
    ASSERT_EQ(shape.type, ShapeType::MESH);
    EXPECT_EQ(shape.mesh->triangles.size(), 4u);
    EXPECT_THAT(shape.mesh->source, HasSubstr("packages/test_pkg/meshes/tetra.stl"));
    // Binary STL corner tetrahedron of 0.1, scaled by 10.
    expectBoxNear(shape.localBounds(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 1e-6);
}

TEST(RobotGeometry, MeshesAreSharedWithinAModel)
{
    // One file used twice (same scale) is read once: both elements point to the same mesh.
    const std::string xml = R"(<robot name="twice">
      <link name="a"><collision><geometry><mesh filename="meshes/tetra_ascii.stl"/></geometry></collision></link>
      <link name="b"><collision><geometry><mesh filename="meshes/tetra_ascii.stl"/></geometry></collision>
                     <collision><geometry><mesh filename="meshes/tetra_ascii.stl" scale="2 2 2"/></geometry></collision>
      </link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>)";
    const auto model = RobotModel::fromUrdfString(xml, {}, test::resourcesDir() + "/robot");
    const auto &a = model->getLinks()[model->getLinkIndex("a")].collision;
    const auto &b = model->getLinks()[model->getLinkIndex("b")].collision;
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 2u);
    EXPECT_EQ(a[0].shape.mesh, b[0].shape.mesh);
    EXPECT_NE(a[0].shape.mesh, b[1].shape.mesh);
    expectBoxNear(b[1].shape.localBounds(), 2 * TETRA_MIN, 2 * TETRA_MAX, 1e-6);

    // Scales that differ only in the 7th significant digit are still different meshes.
    const std::string close = R"(<robot name="close">
      <link name="a"><collision><geometry><mesh filename="meshes/tetra_ascii.stl"/></geometry></collision></link>
      <link name="b">
        <collision><geometry><mesh filename="meshes/tetra_ascii.stl" scale="1.0000001 1 1"/></geometry></collision>
      </link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>)";
    const auto closeModel = RobotModel::fromUrdfString(close, {}, test::resourcesDir() + "/robot");
    const auto &unit = closeModel->getLinks()[closeModel->getLinkIndex("a")].collision.at(0).shape.mesh;
    const auto &scaled = closeModel->getLinks()[closeModel->getLinkIndex("b")].collision.at(0).shape.mesh;
    ASSERT_NE(unit, scaled);
    ASSERT_EQ(unit->vertices.size(), scaled->vertices.size());
    for (std::size_t i = 0; i < unit->vertices.size(); ++i)
        EXPECT_EQ(scaled->vertices[i].x(), unit->vertices[i].x() * 1.0000001);
}

TEST(RobotGeometry, PandaMeshTriangleCounts)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    for (const char *name : {"link0", "link1", "link4", "link7", "hand"})
    {
        const std::string file = test::robotsDir() + "/panda/meshes/" + name + ".stl";
        std::size_t size = 0;
        const std::uint32_t n = stlTriangleCount(file, size);
        ASSERT_EQ(size, 84u + 50u * n) << file << " is a binary STL";
        const auto mesh = loadMesh(file);
        EXPECT_EQ(mesh->triangles.size(), n) << file;
        EXPECT_GT(mesh->vertices.size(), 3u);
        EXPECT_LE(mesh->vertices.size(), 3u * n) << file;
        expectValidMesh(*mesh);
        EXPECT_EQ(mesh->source, file);
    }
    // The README: link1..5 hold 300 triangles, link0/6/7/hand 200.
    EXPECT_EQ(loadMesh(test::robotsDir() + "/panda/meshes/link3.stl")->triangles.size(), 300u);
    EXPECT_EQ(loadMesh(test::robotsDir() + "/panda/meshes/link6.stl")->triangles.size(), 200u);

    // A scaled Panda mesh: its AABB is the unscaled one, scaled.
    const std::string file = test::robotsDir() + "/panda/meshes/link4.stl";
    const Eigen::AlignedBox3d box = Shape::fromMesh(loadMesh(file)).localBounds();
    const Eigen::Vector3d scale(1.5, 0.5, 2.0);
    const Eigen::AlignedBox3d scaled = Shape::fromMesh(loadMesh(file, scale)).localBounds();
    expectBoxNear(scaled, box.min().cwiseProduct(scale), box.max().cwiseProduct(scale), 1e-9);
    EXPECT_GT(box.sizes().minCoeff(), 0.05) << "a Panda link is several centimetres in every direction (metres)";
    EXPECT_LT(box.sizes().maxCoeff(), 0.5);
}

TEST(RobotGeometry, RealRobotsLoadTheirMeshes)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    // Every link with a mesh in the URDF has it, with the triangle count the README gives.
    const auto ur5e = test::loadUR5e();
    const Link &upper = ur5e->getLinks()[ur5e->getLinkIndex("upper_arm_link")];
    ASSERT_EQ(upper.collision.size(), 1u);
    EXPECT_EQ(upper.collision[0].shape.mesh->triangles.size(), 1992u);
    const auto iiwa = test::loadIiwa();
    EXPECT_EQ(iiwa->getLinks()[iiwa->getLinkIndex("link_5")].collision.at(0).shape.mesh->triangles.size(), 716u);
    const auto panda = test::loadPanda();
    int withMesh = 0;
    for (const Link &l : panda->getLinks())
        for (const CollisionElement &c : l.collision)
            withMesh += c.shape.type == ShapeType::MESH;
    EXPECT_EQ(withMesh, 8);
}

TEST(RobotGeometry, PandaWithHandElementCount)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    RobotModelOptions options;
    options.tipLink = "panda_hand_tcp";
    const auto model = RobotModel::fromUrdfFile(test::robotsDir() + "/panda/panda_with_hand.urdf", options);
    int meshes = 0, boxes = 0;
    for (const Link &l : model->getLinks())
        for (const CollisionElement &c : l.collision)
        {
            meshes += c.shape.type == ShapeType::MESH;
            boxes += c.shape.type == ShapeType::BOX;
        }
    EXPECT_EQ(meshes, 9);
    EXPECT_EQ(boxes, 8);
    // The diagonal finger box is rotated by 30 degrees about x.
    const Link &left = model->getLinks()[model->getLinkIndex("panda_leftfinger")];
    ASSERT_EQ(left.collision.size(), 4u);
    expectIsometryNear(urdfPose(0, 15.9e-3, 28.35e-3, M_PI / 6, 0, 0), left.collision[2].origin, 1e-12);
    EXPECT_TRUE(left.collision[2].shape.size.isApprox(Eigen::Vector3d(17.5e-3, 7e-3, 23.5e-3)));
}

TEST(RobotGeometry, ShapeValidateAndBounds)
{
    EXPECT_NO_THROW(Shape::sphere(0.1).validate("ok"));
    EXPECT_NO_THROW(Shape::box(0.1, 0.2, 0.3).validate("ok"));
    EXPECT_NO_THROW(Shape::cylinder(0.1, 0.2).validate("ok"));
    EXPECT_NO_THROW(Shape::capsule(0.1, 0.0).validate("a capsule of no length is a sphere"));
    const std::vector<std::pair<Shape, std::string>> bad{
        {Shape::sphere(0.0), "radius"},
        {Shape::sphere(-1.0), "radius"},
        {Shape::sphere(std::nan("")), "radius"},
        {Shape::sphere(INFINITY), "radius"},
        {Shape::box(0.1, 0.0, 0.3), "sizes"},
        {Shape::box(0.1, 0.2, -0.3), "sizes"},
        {Shape::box(std::nan(""), 0.2, 0.3), "sizes"},
        {Shape::cylinder(0.0, 0.2), "radius"},
        {Shape::cylinder(0.1, 0.0), "length"},
        {Shape::cylinder(0.1, std::nan("")), "length"},
        {Shape::capsule(0.1, -0.1), "length"},
        {Shape::capsule(-0.1, 0.1), "radius"},
        {Shape::fromMesh(nullptr), "no triangles"},
        {Shape::fromMesh(std::make_shared<TriangleMesh>()), "no triangles"},
    };
    for (const auto &[shape, what] : bad)
    {
        try
        {
            shape.validate("link 'L'");
            ADD_FAILURE() << toString(shape.type) << " should be rejected (" << what << ")";
        }
        catch (const Exception &e)
        {
            EXPECT_THAT(e.what(), HasSubstr("link 'L'"));
            EXPECT_THAT(e.what(), HasSubstr(toString(shape.type)));
            EXPECT_THAT(e.what(), HasSubstr(what));
        }
    }
    auto broken = std::make_shared<TriangleMesh>();
    broken->vertices = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
    broken->triangles = {{0, 1, 3}};
    broken->source = "broken.stl";
    EXPECT_THROW(Shape::fromMesh(broken).validate("x"), Exception);
    broken->triangles = {{0, 1, 2}};
    EXPECT_NO_THROW(Shape::fromMesh(broken).validate("x"));
    broken->vertices[1].x() = std::nan("");
    EXPECT_THROW(Shape::fromMesh(broken).validate("x"), Exception);

    expectBoxNear(Shape::capsule(0.1, 0.4).localBounds(), {-0.1, -0.1, -0.3}, {0.1, 0.1, 0.3}, 1e-15);
    EXPECT_STREQ(toString(ShapeType::CAPSULE), "capsule");
    EXPECT_STREQ(toString(ShapeType::MESH), "mesh");
}

namespace
{
/** An axis-aligned box as a closed 12-triangle mesh, centred on \e c with full sides \e size. */
std::shared_ptr<TriangleMesh> boxMesh(const Eigen::Vector3d &c, const Eigen::Vector3d &size)
{
    auto mesh = std::make_shared<TriangleMesh>();
    for (int i = 0; i < 8; ++i)
        mesh->vertices.push_back(c + 0.5 * Eigen::Vector3d((i & 1) ? size.x() : -size.x(),
                                                           (i & 2) ? size.y() : -size.y(),
                                                           (i & 4) ? size.z() : -size.z()));
    mesh->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                       {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    mesh->source = "box.stl";
    return mesh;
}
}  // namespace

TEST(RobotGeometry, PaddedPrimitives)
{
    const Shape sphere = Shape::sphere(0.3).padded(0.1);
    EXPECT_EQ(sphere.type, ShapeType::SPHERE);
    EXPECT_DOUBLE_EQ(sphere.radius, 0.4);

    const Shape capsule = Shape::capsule(0.2, 1.0).padded(0.1);
    EXPECT_EQ(capsule.type, ShapeType::CAPSULE);
    EXPECT_DOUBLE_EQ(capsule.radius, 0.3);
    EXPECT_DOUBLE_EQ(capsule.length, 1.0) << "the hemispherical ends already carry the padding";

    const Shape cylinder = Shape::cylinder(0.2, 1.0).padded(0.1);
    EXPECT_EQ(cylinder.type, ShapeType::CYLINDER);
    EXPECT_DOUBLE_EQ(cylinder.radius, 0.3);
    EXPECT_DOUBLE_EQ(cylinder.length, 1.2);

    const Shape box = Shape::box(1.0, 2.0, 3.0).padded(0.1);
    EXPECT_EQ(box.type, ShapeType::BOX);
    EXPECT_DOUBLE_EQ(box.size.x(), 1.2);
    EXPECT_DOUBLE_EQ(box.size.y(), 2.2);
    EXPECT_DOUBLE_EQ(box.size.z(), 3.2);

    const Shape same = Shape::cylinder(0.2, 1.0).padded(0.0);
    EXPECT_DOUBLE_EQ(same.radius, 0.2);
    EXPECT_DOUBLE_EQ(same.length, 1.0);
}

TEST(RobotGeometry, PaddedBoxMeshContainsTheOffsetBox)
{
    const Eigen::Vector3d c(1.0, -2.0, 0.5);
    const auto original = boxMesh(c, {0.4, 1.0, 2.0});
    const Shape mesh = Shape::fromMesh(original);
    const double p = 0.05;
    const Shape padded = mesh.padded(p);
    ASSERT_EQ(padded.type, ShapeType::MESH);
    ASSERT_TRUE(padded.mesh);
    EXPECT_NE(padded.mesh, mesh.mesh) << "copied, not changed in place";
    EXPECT_EQ(padded.mesh->source, "box.stl");
    EXPECT_EQ(padded.mesh->triangles, original->triangles);
    ASSERT_EQ(padded.mesh->vertices.size(), original->vertices.size());
    // Every corner moves out by p along each axis: the mesh of the padded box.
    for (std::size_t i = 0; i < original->vertices.size(); ++i)
    {
        const Eigen::Vector3d &v = original->vertices[i];
        const Eigen::Vector3d out = v + p * (v - c).cwiseSign();
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(padded.mesh->vertices[i][a], out[a], 1e-12) << "vertex " << i << " axis " << a;
    }
    EXPECT_EQ(original->vertices[0], c - Eigen::Vector3d(0.2, 0.5, 1.0)) << "the original is untouched";
    // Every point within p of the original (each corner pushed out by p along any direction) is inside.
    const Eigen::AlignedBox3d bounds = padded.localBounds();
    const Eigen::AlignedBox3d tolerant(bounds.min() - Eigen::Vector3d::Constant(1e-12),
                                       bounds.max() + Eigen::Vector3d::Constant(1e-12));
    for (const Eigen::Vector3d &v : original->vertices)
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz)
                {
                    if (dx == 0 && dy == 0 && dz == 0)
                        continue;
                    const Eigen::Vector3d d = Eigen::Vector3d(dx, dy, dz).normalized();
                    EXPECT_TRUE(tolerant.contains(v + p * d)) << (v + p * d).transpose();
                }
    expectBoxNear(bounds, c - Eigen::Vector3d(0.25, 0.55, 1.05), c + Eigen::Vector3d(0.25, 0.55, 1.05), 1e-12);
    EXPECT_EQ(mesh.padded(0.0).mesh, mesh.mesh) << "padding 0 keeps the shape";
}

TEST(RobotGeometry, PaddedMeshGrowsItsBoundingBox)
{
    // Any mesh: the bounding box grows by p on every side (the guarantee that holds beyond convex centred meshes).
    auto tetra = std::make_shared<TriangleMesh>();
    tetra->vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}};
    tetra->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    const Shape padded = Shape::fromMesh(tetra).padded(0.1);
    expectBoxNear(padded.localBounds(), {-0.1, -0.1, -0.1}, {1.1, 1.1, 2.1}, 1e-12);
    // A flat mesh stays flat: the rule scales, and a zero extent has nothing to scale.
    auto quad = std::make_shared<TriangleMesh>();
    quad->vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad->triangles = {{0, 1, 2}, {0, 2, 3}};
    expectBoxNear(Shape::fromMesh(quad).padded(0.1).localBounds(), {-0.1, -0.1, 0.0}, {1.1, 1.1, 0.0}, 1e-12);
}

TEST(RobotGeometry, PaddedRejectsBadPadding)
{
    for (double bad : {-0.01, std::nan(""), std::numeric_limits<double>::infinity(),
                       -std::numeric_limits<double>::infinity()})
    {
        try
        {
            (void)Shape::sphere(0.1).padded(bad);
            ADD_FAILURE() << "padding " << bad << " should be rejected";
        }
        catch (const Exception &e)
        {
            EXPECT_THAT(e.what(), HasSubstr("padding"));
        }
    }
    Shape noMesh;
    noMesh.type = ShapeType::MESH;
    EXPECT_THROW((void)noMesh.padded(0.1), Exception);
}
