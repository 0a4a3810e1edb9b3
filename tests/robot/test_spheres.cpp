// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The sphere cover: every sampled point of a shape (volume and surface for primitives, surface for meshes, as FCL
// sees them) lies in one of its spheres, for several sphere counts, on primitives and on the real robots' meshes;
// deterministic; within its count; bad counts rejected.
#include "TestUtils.h"

#include "ompl_replan/Exception.h"
#include "ompl_replan/robot/RobotModel.h"
#include "ompl_replan/robot/SphereCover.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::robot;
using testing::HasSubstr;

namespace
{
/** How far \e p lies outside the union of \e balls (negative inside). */
double outside(const std::vector<Ball> &balls, const Eigen::Vector3d &p)
{
    double best = std::numeric_limits<double>::infinity();
    for (const Ball &b : balls)
        best = std::min(best, (p - b.center).norm() - b.radius);
    return best;
}

/** Dense samples of a shape: its volume and surface for primitives, every triangle (vertices, edges, inside) for
    meshes. */
std::vector<Eigen::Vector3d> samples(const Shape &shape, std::mt19937 &rng)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Eigen::Vector3d> points;
    const int n = 4000;
    switch (shape.type)
    {
        case ShapeType::SPHERE:
        case ShapeType::CAPSULE:
        {
            const double h = shape.type == ShapeType::CAPSULE ? 0.5 * shape.length : 0.0;
            for (int i = 0; i < n; ++i)
            {
                Eigen::Vector3d d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
                d.normalize();
                const double r = i % 2 ? shape.radius : shape.radius * std::cbrt(u(rng));
                points.push_back(Eigen::Vector3d(0, 0, (2 * u(rng) - 1) * h) + r * d);
            }
            break;
        }
        case ShapeType::CYLINDER:
            for (int i = 0; i < n; ++i)
            {
                const double a = 2 * M_PI * u(rng), h = 0.5 * shape.length;
                const double r = i % 3 == 0 ? shape.radius : shape.radius * std::sqrt(u(rng));
                const double z = i % 3 == 1 ? (i % 2 ? h : -h) : (2 * u(rng) - 1) * h;
                points.emplace_back(r * std::cos(a), r * std::sin(a), z);
            }
            break;
        case ShapeType::BOX:
            for (int i = 0; i < n; ++i)
            {
                Eigen::Vector3d p(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
                if (i % 2)
                    p[i % 3] = (i / 2) % 2 ? 0.5 : -0.5;  // on a face
                if (i % 7 == 0)
                    p = Eigen::Vector3d(i % 2 ? 0.5 : -0.5, (i / 2) % 2 ? 0.5 : -0.5, (i / 4) % 2 ? 0.5 : -0.5);
                points.push_back(p.cwiseProduct(shape.size));
            }
            break;
        case ShapeType::MESH:
            for (const auto &t : shape.mesh->triangles)
            {
                const Eigen::Vector3d &a = shape.mesh->vertices[t[0]], &b = shape.mesh->vertices[t[1]],
                                      &c = shape.mesh->vertices[t[2]];
                points.insert(points.end(), {a, b, c, 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)});
                // About one sample per 3 mm square, at least 4 per triangle.
                const int k = 4 + static_cast<int>(0.5 * (b - a).cross(c - a).norm() / 1e-5);
                for (int i = 0; i < std::min(k, 400); ++i)
                {
                    double s = u(rng), r = u(rng);
                    if (s + r > 1.0)
                    {
                        s = 1.0 - s;
                        r = 1.0 - r;
                    }
                    points.push_back(a + s * (b - a) + r * (c - a));
                }
            }
            break;
    }
    return points;
}

void expectCovered(const Shape &shape, const std::vector<Ball> &balls, const std::string &what)
{
    std::mt19937 rng(7);
    double worst = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d at = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d &p : samples(shape, rng))
    {
        const double d = outside(balls, p);
        if (d > worst)
        {
            worst = d;
            at = p;
        }
    }
    EXPECT_LE(worst, 1e-12) << what << ": point " << at.transpose() << " lies outside every sphere";
}
}  // namespace

TEST(SphereCover, PrimitivesAreCoveredWholly)
{
    const std::vector<Shape> shapes = {
        Shape::sphere(0.1),         Shape::box(0.3, 0.1, 0.05), Shape::box(0.2, 0.2, 0.2), Shape::box(0.01, 0.4, 0.3),
        Shape::cylinder(0.05, 0.4), Shape::cylinder(0.2, 0.02), Shape::capsule(0.04, 0.3), Shape::capsule(0.1, 0.01)};
    for (const Shape &shape : shapes)
        for (unsigned int count : {1u, 2u, 3u, 5u, 8u, 16u})
        {
            const auto balls = coverShape(shape, count);
            ASSERT_FALSE(balls.empty());
            EXPECT_LE(balls.size(), count);
            expectCovered(shape, balls, std::string(toString(shape.type)) + " with " + std::to_string(count));
        }
    // Closed forms: a capsule's cover with 8 spheres stays close to it.
    for (const Ball &b : coverShape(Shape::capsule(0.04, 0.3), 8))
        EXPECT_LT(b.radius, 0.04 * 1.15);
    EXPECT_EQ(coverShape(Shape::sphere(0.1), 8).size(), 1u);
}

TEST(SphereCover, RealRobotMeshesAreCoveredOnEveryTriangle)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    for (const auto &model : {test::loadPanda(), test::loadUR5e(), test::loadIiwa()})
    {
        for (const Link &link : model->getLinks())
        {
            std::vector<std::vector<Ball>> byElement(link.collision.size()), fineByElement(link.collision.size());
            for (const CollisionSphere &s : link.fineSpheres)
                fineByElement[s.element].push_back({link.collision[s.element].origin.inverse() * s.center, s.radius});
            for (const CollisionSphere &s : link.spheres)
            {
                ASSERT_GE(s.element, 0);
                ASSERT_LT(s.element, static_cast<int>(link.collision.size()));
                // Back into the element's frame.
                byElement[s.element].push_back({link.collision[s.element].origin.inverse() * s.center, s.radius});
            }
            EXPECT_LE(link.spheres.size(), std::max<std::size_t>(DEFAULT_SPHERES_PER_LINK, link.collision.size()));
            for (std::size_t e = 0; e < link.collision.size(); ++e)
            {
                ASSERT_FALSE(byElement[e].empty()) << link.name;
                expectCovered(link.collision[e].shape, byElement[e], model->getName() + "/" + link.name);
                ASSERT_FALSE(fineByElement[e].empty()) << link.name;
                expectCovered(link.collision[e].shape, fineByElement[e], model->getName() + "/" + link.name + " fine");
            }
        }
    }
}

TEST(SphereCover, CountIsTunableAndEveryCountCovers)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto panda = test::loadPanda();
    for (unsigned int count : {1u, 3u, 16u})
        for (const Link &link : panda->getLinks())
        {
            if (link.collision.empty())
                continue;
            const auto balls = coverShape(link.collision[0].shape, count);
            EXPECT_LE(balls.size(), count);
            EXPECT_GE(balls.size(), 1u);
            expectCovered(link.collision[0].shape, balls, link.name + " with " + std::to_string(count));
        }

    // Through the options: more spheres, smaller ones.
    RobotModelOptions options;
    options.baseLink = "panda_link0";
    options.tipLink = "panda_link8";
    options.spheresPerLink = 16;
    const auto fine = RobotModel::fromUrdfFile(test::robotsDir() + "/panda/panda.urdf", options);
    for (std::size_t l = 0; l < fine->getLinks().size(); ++l)
    {
        const auto &coarse = panda->getLinks()[l].spheres;
        const auto &many = fine->getLinks()[l].spheres;
        if (coarse.empty())
            continue;
        EXPECT_GT(many.size(), coarse.size()) << fine->getLinks()[l].name;
        double largestCoarse = 0.0, largestFine = 0.0;
        for (const auto &s : coarse)
            largestCoarse = std::max(largestCoarse, s.radius);
        for (const auto &s : many)
            largestFine = std::max(largestFine, s.radius);
        EXPECT_LT(largestFine, largestCoarse) << fine->getLinks()[l].name;
    }
}

TEST(SphereCover, Deterministic)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    const auto a = test::loadPanda(), b = test::loadPanda();
    ASSERT_EQ(a->getLinks().size(), b->getLinks().size());
    std::size_t total = 0;
    for (std::size_t l = 0; l < a->getLinks().size(); ++l)
    {
        const auto &sa = a->getLinks()[l].spheres, &sb = b->getLinks()[l].spheres;
        ASSERT_EQ(sa.size(), sb.size());
        for (std::size_t i = 0; i < sa.size(); ++i)
        {
            EXPECT_EQ(sa[i].center, sb[i].center);
            EXPECT_EQ(sa[i].radius, sb[i].radius);
            EXPECT_EQ(sa[i].element, sb[i].element);
        }
        total += sa.size();
    }
    EXPECT_GT(total, 0u);
}

TEST(SphereCover, PrimitiveRobotsAndEnclosingBall)
{
    const auto arm = RobotModel::makePlanarArm(3);
    for (const Link &link : arm->getLinks())
        EXPECT_EQ(link.spheres.size(), link.collision.empty() ? 0u : DEFAULT_SPHERES_PER_LINK) << link.name;
    const auto point = RobotModel::makePointRobot(2, 0.1, {-1.0}, {1.0});
    ASSERT_EQ(point->getLinks().back().spheres.size(), 1u);
    EXPECT_EQ(point->getLinks().back().spheres[0].radius, 0.1);

    const std::vector<Ball> balls = {
        {Eigen::Vector3d(0, 0, 0), 0.1}, {Eigen::Vector3d(1, 0, 0), 0.2}, {Eigen::Vector3d(0.5, 0.5, 0), 0.05}};
    const Ball all = enclosingBall(balls);
    for (const Ball &b : balls)
        EXPECT_LE((b.center - all.center).norm() + b.radius, all.radius + 1e-12);
    EXPECT_LT(all.radius, 0.8);  // the smallest is 0.65
}

TEST(SphereCover, BadCountsAreRejected)
{
    EXPECT_THAT([] { coverShape(Shape::box(0.1, 0.1, 0.1), 0); },
                testing::ThrowsMessage<Exception>(HasSubstr("at least 1")));
    EXPECT_THAT([] { enclosingBall({}); }, testing::ThrowsMessage<Exception>(HasSubstr("no balls")));
    RobotModelOptions options;
    options.spheresPerLink = 0;
    EXPECT_THAT([&] { RobotModel::makeDefaultArm(options); },
                testing::ThrowsMessage<Exception>(HasSubstr("spheresPerLink must be at least 1")));
}
