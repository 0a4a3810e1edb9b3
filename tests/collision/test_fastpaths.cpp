// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The checker's own closed-form narrowphase (mesh against sphere and against capsule through the mesh's OBBRSS
// tree, capsule against capsule) against FCL itself: the same contacts and the same distances on many random poses.
#include "TestUtils.h"

#include "ompl_replan/collision/SpaceInformation.h"

#include <ompl/util/RandomNumbers.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::collision;

namespace
{
std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> toFcl(const robot::TriangleMesh &mesh)
{
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
    std::vector<fcl::Triangle> triangles;
    for (const auto &t : mesh.triangles)
        triangles.emplace_back(t[0], t[1], t[2]);
    model->beginModel();
    model->addSubModel(vertices, triangles);
    model->endModel();
    return model;
}

/** Contacts and clearances of the Panda's link meshes against random obstacles of \e type (12 spheres or 6
    capsules, randomly turned) on random configurations: the checker's closed forms against FCL. */
void compareMeshAgainstFcl(robot::ShapeType type, std::uint32_t seed)
{
    auto panda = test::loadPanda();
    ompl::RNG rng(seed);
    std::vector<Obstacle> obstacles;
    std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometries;
    const bool spheres = type == robot::ShapeType::SPHERE;
    for (int i = 0; i < (spheres ? 12 : 6); ++i)
    {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        // Capsules above the base's links (which barely move): one there would touch at every configuration.
        pose.translation() = Eigen::Vector3d(rng.uniformReal(-0.6, 0.6), rng.uniformReal(-0.6, 0.6),
                                             rng.uniformReal(spheres ? 0.0 : 0.45, 1.1));
        const double radius = spheres ? rng.uniformReal(0.02, 0.12) : rng.uniformReal(0.02, 0.06);
        if (spheres)
        {
            obstacles.push_back({"s" + std::to_string(i), robot::Shape::sphere(radius), pose});
            geometries.push_back(std::make_shared<fcl::Sphered>(radius));
            continue;
        }
        double turn[4];
        rng.quaternion(turn);
        pose.linear() = Eigen::Quaterniond(turn[3], turn[0], turn[1], turn[2]).toRotationMatrix();
        const double length = rng.uniformReal(0.05, 0.3);
        obstacles.push_back({"c" + std::to_string(i), robot::Shape::capsule(radius, length), pose});
        geometries.push_back(std::make_shared<fcl::Capsuled>(radius, length));
    }
    // The snapshot sorts by id: the FCL geometries in the same order.
    auto snapshot = SceneSnapshot::create(obstacles);
    std::vector<std::shared_ptr<fcl::CollisionGeometryd>> sorted;
    for (const auto &o : snapshot->getObstacles())
        for (std::size_t k = 0; k < obstacles.size(); ++k)
            if (obstacles[k].id == o.id)
                sorted.push_back(geometries[k]);
    SpaceInformationOptions options;
    options.checker.selfCollision = false;
    auto cs = makeSpaceInformation(panda, snapshot, options);

    // The reference: FCL on each link mesh against each obstacle.
    const auto &links = panda->getLinks();
    std::vector<std::pair<int, std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>>> meshes;
    for (std::size_t l = 0; l < links.size(); ++l)
        for (const auto &ce : links[l].collision)
        {
            ASSERT_EQ(ce.shape.type, robot::ShapeType::MESH);
            meshes.emplace_back(static_cast<int>(l), toFcl(*ce.shape.mesh));
        }

    const Eigen::VectorXd lo = panda->getLowerLimits(), hi = panda->getUpperLimits();
    int contacts = 0, compared = 0;
    for (int k = 0; k < 120; ++k)
    {
        Eigen::VectorXd q(panda->getDimension());
        for (Eigen::Index i = 0; i < q.size(); ++i)
            q[i] = rng.uniformReal(lo[i], hi[i]);
        std::vector<Eigen::Isometry3d> poses;
        panda->computeLinkTransforms(q, poses);
        std::set<std::pair<int, std::string>> expected;
        for (const auto &[link, mesh] : meshes)
        {
            const Eigen::Isometry3d pose = poses[link] * links[link].collision[0].origin;
            for (std::size_t o = 0; o < sorted.size(); ++o)
            {
                fcl::CollisionRequestd request;
                fcl::CollisionResultd result;
                fcl::collide(mesh.get(), pose, sorted[o].get(), snapshot->getObstacles()[o].pose, request, result);
                if (result.isCollision())
                    expected.emplace(link, snapshot->getObstacles()[o].id);
            }
        }
        const double clearance = cs.checker->clearance(q);
        if (expected.empty() && clearance < 1e-7)
            continue;  // a near-touch, where the two overlap tests may round differently
        ++compared;
        std::set<std::pair<int, std::string>> found;
        for (const Contact &c : cs.checker->check(q, *snapshot).contacts)
            found.emplace(c.link, c.obstacle);
        EXPECT_EQ(found, expected) << "at " << q.transpose();
        EXPECT_EQ(cs.checker->isValid(q), expected.empty());
        contacts += expected.empty() ? 0 : 1;
        if (!expected.empty() || k % 3 != 0)
            continue;
        // FCL's distances are slow on meshes: compare the clearance on a third of the free states.
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto &[link, mesh] : meshes)
            for (std::size_t o = 0; o < sorted.size(); ++o)
            {
                fcl::DistanceRequestd request;
                fcl::DistanceResultd result;
                nearest = std::min(
                    nearest, fcl::distance(mesh.get(), poses[link] * links[link].collision[0].origin, sorted[o].get(),
                                           snapshot->getObstacles()[o].pose, request, result));
            }
        // FCL measures a capsule against a triangle with GJK, to about 1e-6; the closed form is exact.
        EXPECT_NEAR(clearance, nearest, spheres ? 1e-9 : 1e-5) << "at " << q.transpose();
    }
    EXPECT_GT(compared, 100);
    EXPECT_GT(contacts, 10);
    EXPECT_LT(contacts, compared - 10);
}
}  // namespace

TEST(FastPaths, MeshAgainstSpheresMatchesFcl)
{
    OMPL_REPLAN_REQUIRE_ROBOTS();
    compareMeshAgainstFcl(robot::ShapeType::SPHERE, 31);
}

TEST(FastPaths, MeshAgainstCapsulesMatchesFcl)
{
    // Capsule obstacles (people's bodies, the sweeps of moving obstacles) against the link meshes: the closed-form
    // segment-triangle test and distance against FCL's GJK.
    OMPL_REPLAN_REQUIRE_ROBOTS();
    compareMeshAgainstFcl(robot::ShapeType::CAPSULE, 33);
}
