// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Collision checking throughput: FCLStateValidityChecker against the fastest bare FK + FCL loops we could write
// (same geometry, same pairs, same order, AABB prefilter then narrowphase: FCL's throughout, or with the checker's
// closed-form mesh-sphere test) and against naive pairwise FCL calls; Panda (collision meshes) with self-collision
// against 1, 10 and 100 spheres. The sphere filter against the exact check alone on free states (BM_IsValidExact,
// BM_IsValidFast: 10 and 100 spheres; ...Boxes: 10 boxes), how often it leaves a state to the exact check, and
// their agreement on 10^6 random states per scene. Plus clearance, motion checks and snapshot build times. See
// docs/benchmarks.md
// ("Collision checking") for how to run it and the figures.
#include "collision/CheckerCore.h"
#include "ompl_replan/collision/ContinuousMotionValidator.h"
#include "ompl_replan/collision/DiscreteMotionValidator.h"
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/robot/RobotModel.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace ob = ompl::base;
using namespace ompl_replan;

namespace
{
constexpr int NUM_STATES = 1024;

Eigen::Isometry3d at(double x, double y, double z)
{
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, z);
    return pose;
}

robot::RobotModelConstPtr panda()
{
    static robot::RobotModelConstPtr model = []() -> robot::RobotModelConstPtr
    {
        const std::string file = std::string(OMPL_REPLAN_TEST_ROBOTS_DIR) + "/panda/panda.urdf";
        if (!std::ifstream(file))
            return nullptr;
        robot::RobotModelOptions options;
        options.baseLink = "panda_link0";
        options.tipLink = "panda_link8";
        // The default reference (joints at 0, clamped) folds link7 onto link5, which would drop that pair.
        options.referenceConfiguration = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
        return robot::RobotModel::fromUrdfFile(file, options);
    }();
    return model;
}

/** Random configurations within the limits (fixed seed). */
const std::vector<Eigen::VectorXd> &states()
{
    static const std::vector<Eigen::VectorXd> qs = []
    {
        std::mt19937 rng(1);
        const auto model = panda();
        const Eigen::VectorXd lo = model->getLowerLimits(), hi = model->getUpperLimits();
        std::vector<Eigen::VectorXd> v(NUM_STATES, Eigen::VectorXd(model->getDimension()));
        for (auto &q : v)
            for (Eigen::Index i = 0; i < q.size(); ++i)
                q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
        return v;
    }();
    return qs;
}

/** n spheres (radius 4 cm) spread over the Panda's workspace (fixed seed). */
std::vector<collision::Obstacle> spheres(int n)
{
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> xy(-0.8, 0.8), z(0.0, 1.2);
    std::vector<collision::Obstacle> obstacles;
    for (int i = 0; i < n; ++i)
        obstacles.push_back({"s" + std::to_string(i), robot::Shape::sphere(0.04), at(xy(rng), xy(rng), z(rng))});
    return obstacles;
}

/** n boxes (sides 4 to 16 cm, random orientations) over the same workspace (fixed seed). */
std::vector<collision::Obstacle> boxes(int n)
{
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> xy(-0.8, 0.8), z(0.0, 1.2), side(0.04, 0.16), angle(-M_PI, M_PI);
    std::vector<collision::Obstacle> obstacles;
    for (int i = 0; i < n; ++i)
    {
        Eigen::Isometry3d pose = at(xy(rng), xy(rng), z(rng));
        pose.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
        obstacles.push_back({"b" + std::to_string(i), robot::Shape::box(side(rng), side(rng), side(rng)), pose});
    }
    return obstacles;
}

/** The Panda's own link meshes (links 1 to 6) as obstacles at random poses, plus 4 spheres (fixed seed). */
std::vector<collision::Obstacle> meshes()
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> xy(-0.7, 0.7), z(0.0, 1.1), angle(-M_PI, M_PI);
    std::vector<collision::Obstacle> obstacles = spheres(4);
    for (int i = 1; i <= 6; ++i)
    {
        Eigen::Isometry3d pose = at(xy(rng), xy(rng), z(rng));
        pose.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()))
                            .toRotationMatrix();
        const std::string file =
            std::string(OMPL_REPLAN_TEST_ROBOTS_DIR) + "/panda/meshes/link" + std::to_string(i) + ".stl";
        obstacles.push_back({"m" + std::to_string(i), robot::Shape::fromMesh(robot::loadMesh(file)), pose});
    }
    return obstacles;
}

std::vector<collision::Obstacle> scene(int kind, int n)
{
    return kind == 0 ? spheres(n) : kind == 1 ? boxes(n) : meshes();
}

// ---------------------------------------------------------------------------------------------------------------
// The bare loop: FK, world AABB per collision element, AABB test against every obstacle box then FCL narrowphase
// (geometry-pointer overload), then the self pairs likewise. No OMPL, no snapshot, no pool.

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

struct BareElement
{
    int link;
    Geometry geometry;
    Eigen::Isometry3d origin;
    bool identity;
    Eigen::Vector3d center, half;
};

struct BareRobot
{
    robot::RobotModelConstPtr model;
    std::vector<BareElement> elements;
    std::vector<std::pair<int, int>> selfPairs;  // element pairs
    Eigen::VectorXd lower, upper;
};

struct BareScene
{
    std::vector<Geometry> geometry;
    std::vector<double> radius;
    std::vector<Eigen::Isometry3d> pose;
    std::vector<Eigen::Vector3d> lo, hi;
};

struct BareBuffers
{
    std::vector<Eigen::Isometry3d> links, poses;
    std::vector<Eigen::Vector3d> lo, hi;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
};

Geometry toFcl(const robot::Shape &shape)
{
    if (shape.type == robot::ShapeType::SPHERE)
        return std::make_shared<fcl::Sphered>(shape.radius);
    auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Vector3d> vertices(shape.mesh->vertices.begin(), shape.mesh->vertices.end());
    std::vector<fcl::Triangle> triangles;
    for (const auto &t : shape.mesh->triangles)
        triangles.emplace_back(t[0], t[1], t[2]);
    mesh->beginModel();
    mesh->addSubModel(vertices, triangles);
    mesh->endModel();
    mesh->computeLocalAABB();
    return mesh;
}

bool collide(const fcl::CollisionGeometryd *a, const Eigen::Isometry3d &ta, const fcl::CollisionGeometryd *b,
             const Eigen::Isometry3d &tb, BareBuffers &buf)
{
    buf.result.clear();
    fcl::collide(a, ta, b, tb, buf.request, buf.result);
    return buf.result.isCollision();
}

// The closed-form mesh-sphere test the checker uses (FCL 0.7 fits an OBBRSS around the sphere and allocates on every
// mesh-sphere call), so that the fastest bare loop has it too.
using Mesh = fcl::BVHModel<fcl::OBBRSSd>;
using ompl_replan::collision::detail::sphereHitsMesh;

bool overlap(const Eigen::Vector3d &alo, const Eigen::Vector3d &ahi, const Eigen::Vector3d &blo,
             const Eigen::Vector3d &bhi)
{
    return (alo.array() <= bhi.array()).all() && (blo.array() <= ahi.array()).all();
}

void bareFk(const BareRobot &r, const double *q, BareBuffers &buf)
{
    r.model->computeLinkTransforms(q, buf.links.data());
    for (std::size_t e = 0; e < r.elements.size(); ++e)
    {
        const BareElement &el = r.elements[e];
        buf.poses[e] = el.identity ? buf.links[el.link] : buf.links[el.link] * el.origin;
        const Eigen::Vector3d c = buf.poses[e] * el.center;
        const Eigen::Vector3d h = buf.poses[e].linear().cwiseAbs() * el.half;
        buf.lo[e] = c - h;
        buf.hi[e] = c + h;
    }
}

/** \e closedForm: mesh-sphere pairs through sphereHitsMesh() instead of fcl::collide(). */
bool bareIsValid(const BareRobot &r, const BareScene &s, const double *q, BareBuffers &buf, bool closedForm)
{
    for (Eigen::Index i = 0; i < r.lower.size(); ++i)
        if (!(q[i] >= r.lower[i] && q[i] <= r.upper[i]))
            return false;
    bareFk(r, q, buf);
    for (std::size_t e = 0; e < r.elements.size(); ++e)
        for (std::size_t o = 0; o < s.geometry.size(); ++o)
        {
            if (!overlap(buf.lo[e], buf.hi[e], s.lo[o], s.hi[o]))
                continue;
            if (closedForm)
            {
                const Eigen::Vector3d centre =
                    buf.poses[e].linear().transpose() * (s.pose[o].translation() - buf.poses[e].translation());
                if (sphereHitsMesh(static_cast<const Mesh &>(*r.elements[e].geometry), 0, centre, s.radius[o]))
                    return false;
            }
            else if (collide(r.elements[e].geometry.get(), buf.poses[e], s.geometry[o].get(), s.pose[o], buf))
                return false;
        }
    for (const auto &[a, b] : r.selfPairs)
        if (overlap(buf.lo[a], buf.hi[a], buf.lo[b], buf.hi[b]) &&
            collide(r.elements[a].geometry.get(), buf.poses[a], r.elements[b].geometry.get(), buf.poses[b], buf))
            return false;
    return true;
}

BareBuffers makeBuffers(const BareRobot &r)
{
    BareBuffers buf;
    buf.links.resize(r.model->getLinks().size());
    buf.poses.resize(r.elements.size());
    buf.lo.resize(r.elements.size());
    buf.hi.resize(r.elements.size());
    return buf;
}

/** The same pairs as the checker: candidates minus pairs touching at the reference configuration. */
const BareRobot &bareRobot()
{
    static const BareRobot robot = []
    {
        BareRobot r;
        r.model = panda();
        r.lower = r.model->getLowerLimits();
        r.upper = r.model->getUpperLimits();
        std::map<int, std::vector<int>> byLink;
        const auto &links = r.model->getLinks();
        for (std::size_t l = 0; l < links.size(); ++l)
            for (const auto &ce : links[l].collision)
            {
                const Eigen::AlignedBox3d box = ce.shape.localBounds();
                byLink[static_cast<int>(l)].push_back(static_cast<int>(r.elements.size()));
                r.elements.push_back({static_cast<int>(l), toFcl(ce.shape), ce.origin,
                                      ce.origin.matrix().isIdentity(0.0), box.center(), 0.5 * box.sizes()});
            }
        BareBuffers buf = makeBuffers(r);
        bareFk(r, r.model->getReferenceConfiguration().data(), buf);
        for (const auto &[a, b] : r.model->getSelfCollisionCandidatePairs())
        {
            bool touching = false;
            for (int ea : byLink[a])
                for (int eb : byLink[b])
                    touching = touching || collide(r.elements[ea].geometry.get(), buf.poses[ea],
                                                   r.elements[eb].geometry.get(), buf.poses[eb], buf);
            if (!touching)
                for (int ea : byLink[a])
                    for (int eb : byLink[b])
                        r.selfPairs.emplace_back(ea, eb);
        }
        return r;
    }();
    return robot;
}

BareScene bareScene(const std::vector<collision::Obstacle> &obstacles)
{
    BareScene s;
    for (const auto &o : obstacles)
    {
        s.geometry.push_back(toFcl(o.shape));
        s.radius.push_back(o.shape.radius);
        s.pose.push_back(o.pose);
        s.lo.push_back(o.pose.translation().array() - o.shape.radius);
        s.hi.push_back(o.pose.translation().array() + o.shape.radius);
    }
    return s;
}

bool skipWithoutPanda(benchmark::State &state)
{
    if (panda())
        return false;
    state.SkipWithError("Panda model not found in " OMPL_REPLAN_TEST_ROBOTS_DIR);
    return true;
}

void reportValidFraction(benchmark::State &state, std::int64_t valid, std::int64_t checks)
{
    state.SetItemsProcessed(checks);
    state.counters["valid_fraction"] = benchmark::Counter(
        checks ? static_cast<double>(valid) / static_cast<double>(checks) : 0.0, benchmark::Counter::kAvgThreads);
}

// ---------------------------------------------------------------------------------------------------------------

void BM_CheckerIsValid(benchmark::State &state)
{
    if (skipWithoutPanda(state))
        return;
    static std::map<int, collision::CollisionSpaceInformation> cache;  // one checker shared by all threads
    static std::mutex cacheMutex;
    const int n = static_cast<int>(state.range(0));
    collision::CollisionSpaceInformation cs;
    {
        std::lock_guard<std::mutex> lock(cacheMutex);
        auto it = cache.find(n);
        if (it == cache.end())
        {
            auto snapshot = collision::SceneSnapshot::create(spheres(n));
            it = cache.emplace(n, collision::makeSpaceInformation(panda(), snapshot)).first;
        }
        cs = it->second;
    }
    std::vector<ob::ScopedState<>> qs;
    for (const auto &q : states())
    {
        qs.emplace_back(cs.si->getStateSpace());
        for (Eigen::Index i = 0; i < q.size(); ++i)
            qs.back()[static_cast<unsigned int>(i)] = q[i];
    }
    std::int64_t valid = 0, checks = 0;
    std::size_t i = static_cast<std::size_t>(state.thread_index()) * 97;
    for (auto _ : state)
    {
        const bool v = cs.si->isValid(qs[i++ % NUM_STATES].get());
        benchmark::DoNotOptimize(v);
        valid += v;
        ++checks;
    }
    reportValidFraction(state, valid, checks);
}

void BM_BareLoopIsValid(benchmark::State &state)
{
    // range(1): 0 FCL narrowphase throughout, 1 the closed-form mesh-sphere test.
    if (skipWithoutPanda(state))
        return;
    const BareRobot &robot = bareRobot();
    const BareScene scene = bareScene(spheres(static_cast<int>(state.range(0))));
    BareBuffers buf = makeBuffers(robot);
    const bool closedForm = state.range(1) != 0;
    std::int64_t valid = 0, checks = 0;
    std::size_t i = 0;
    for (auto _ : state)
    {
        const bool v = bareIsValid(robot, scene, states()[i++ % NUM_STATES].data(), buf, closedForm);
        benchmark::DoNotOptimize(v);
        valid += v;
        ++checks;
    }
    reportValidFraction(state, valid, checks);
}

void BM_NaivePairwiseIsValid(benchmark::State &state)
{
    // No prefilter: one long-lived CollisionObject per element and obstacle, setTransform per state, then
    // fcl::collide on every element-obstacle pair and every self pair.
    if (skipWithoutPanda(state))
        return;
    const BareRobot &robot = bareRobot();
    const auto obstacles = spheres(static_cast<int>(state.range(0)));
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> links, env;
    for (const auto &el : robot.elements)  // private geometry copies: the constructor writes the geometry
        links.push_back(std::make_unique<fcl::CollisionObjectd>(
            std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>(
                static_cast<const fcl::BVHModel<fcl::OBBRSSd> &>(*el.geometry))));
    for (const auto &o : obstacles)
        env.push_back(std::make_unique<fcl::CollisionObjectd>(toFcl(o.shape), o.pose));
    BareBuffers buf = makeBuffers(robot);
    std::int64_t valid = 0, checks = 0;
    std::size_t i = 0;
    for (auto _ : state)
    {
        const double *q = states()[i++ % NUM_STATES].data();
        bool v = true;
        for (Eigen::Index j = 0; j < robot.lower.size(); ++j)
            v = v && q[j] >= robot.lower[j] && q[j] <= robot.upper[j];
        if (v)
        {
            robot.model->computeLinkTransforms(q, buf.links.data());
            for (std::size_t e = 0; e < robot.elements.size(); ++e)
                links[e]->setTransform(robot.elements[e].identity ? buf.links[robot.elements[e].link] :
                                                                     buf.links[robot.elements[e].link] *
                                                                         robot.elements[e].origin);
            for (std::size_t e = 0; v && e < links.size(); ++e)
                for (std::size_t o = 0; v && o < env.size(); ++o)
                {
                    buf.result.clear();
                    v = fcl::collide(links[e].get(), env[o].get(), buf.request, buf.result) == 0;
                }
            for (std::size_t p = 0; v && p < robot.selfPairs.size(); ++p)
            {
                buf.result.clear();
                v = fcl::collide(links[robot.selfPairs[p].first].get(), links[robot.selfPairs[p].second].get(),
                                 buf.request, buf.result) == 0;
            }
        }
        benchmark::DoNotOptimize(v);
        valid += v;
        ++checks;
    }
    reportValidFraction(state, valid, checks);
}

void BM_CheckerClearance(benchmark::State &state)
{
    if (skipWithoutPanda(state))
        return;
    collision::SpaceInformationOptions options;
    options.checker.clearance =
        state.range(1) ? ob::StateValidityCheckerSpecs::APPROXIMATE : ob::StateValidityCheckerSpecs::EXACT;
    auto cs = collision::makeSpaceInformation(
        panda(), collision::SceneSnapshot::create(spheres(static_cast<int>(state.range(0)))), options);
    std::size_t i = 0;
    for (auto _ : state)
        benchmark::DoNotOptimize(cs.checker->clearance(states()[i++ % NUM_STATES]));
    state.SetItemsProcessed(state.iterations());
}

void BM_MotionCheck(benchmark::State &state)
{
    // Segments of 0.2 rad per joint from the valid random states; range(1): 0 discrete (OMPL's 1 % resolution),
    // 1 continuous; range(2): 1 with the sphere filter, 0 the exact check alone.
    if (skipWithoutPanda(state))
        return;
    collision::SpaceInformationOptions options;
    options.motionCheck = state.range(1) ? collision::MotionCheck::CONTINUOUS : collision::MotionCheck::DISCRETE;
    options.checker.sphereFilter = state.range(2) != 0;
    auto cs = collision::makeSpaceInformation(
        panda(), collision::SceneSnapshot::create(spheres(static_cast<int>(state.range(0)))), options);
    std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> segments;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> step(-0.2, 0.2);
    const Eigen::VectorXd lo = panda()->getLowerLimits(), hi = panda()->getUpperLimits();
    for (const auto &q : states())
        if (cs.checker->isValid(q))
        {
            Eigen::VectorXd q2 = q;
            for (Eigen::Index j = 0; j < q2.size(); ++j)
                q2[j] = std::clamp(q2[j] + step(rng), lo[j], hi[j]);
            segments.emplace_back(q, q2);
        }
    const auto snapshot = cs.checker->getSnapshot();
    std::int64_t valid = 0, checks = 0;
    std::size_t i = 0;
    for (auto _ : state)
    {
        const auto &s = segments[i++ % segments.size()];
        const bool v = cs.motionValidator->checkMotion(s.first, s.second, *snapshot);
        benchmark::DoNotOptimize(v);
        valid += v;
        ++checks;
    }
    reportValidFraction(state, valid, checks);
}

/** A checker with the sphere filter on or off, and NUM_STATES random states it finds free (fixed seed). */
struct FreeStates
{
    collision::CollisionSpaceInformation cs;
    std::vector<ob::ScopedState<>> states;
    double freeFraction{0.0};
};

const FreeStates &freeStates(int kind, int n, bool filter, const std::string &kernels = "")
{
    static std::map<std::tuple<int, int, bool, std::string>, FreeStates> cache;
    static std::mutex cacheMutex;
    std::lock_guard<std::mutex> lock(cacheMutex);
    auto it = cache.find({kind, n, filter, kernels});
    if (it != cache.end())
        return it->second;
    FreeStates f;
    collision::SpaceInformationOptions options;
    options.checker.sphereFilter = filter;
    options.checker.sphereKernels = kernels;
    f.cs = collision::makeSpaceInformation(panda(), collision::SceneSnapshot::create(scene(kind, n)), options);
    // The exact check picks the free states, so both checkers get the same ones.
    options.checker.sphereFilter = false;
    options.checker.sphereKernels.clear();
    auto exact = collision::makeSpaceInformation(panda(), f.cs.checker->getSnapshot(), options);
    std::mt19937 rng(11);
    const Eigen::VectorXd lo = panda()->getLowerLimits(), hi = panda()->getUpperLimits();
    int tried = 0;
    while (f.states.size() < NUM_STATES)
    {
        Eigen::VectorXd q(lo.size());
        for (Eigen::Index i = 0; i < q.size(); ++i)
            q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
        ++tried;
        if (!exact.checker->isValid(q, *exact.checker->getSnapshot()))
            continue;
        f.states.emplace_back(f.cs.si->getStateSpace());
        for (Eigen::Index i = 0; i < q.size(); ++i)
            f.states.back()[static_cast<unsigned int>(i)] = q[i];
    }
    f.freeFraction = static_cast<double>(NUM_STATES) / tried;
    return cache.emplace(std::make_tuple(kind, n, filter, kernels), std::move(f)).first->second;
}

/** isValid() on free states, with the sphere filter (\e filter; its kernel set \e kernels, empty: the default)
    or the exact check alone. range(0): obstacles. */
void isValidFree(benchmark::State &state, int kind, bool filter, const std::string &kernels = "")
{
    if (skipWithoutPanda(state))
        return;
    const FreeStates &f = freeStates(kind, static_cast<int>(state.range(0)), filter, kernels);
    std::int64_t valid = 0, checks = 0;
    std::size_t i = 0;
    for (auto _ : state)
    {
        const bool v = f.cs.si->isValid(f.states[i++ % NUM_STATES].get());
        benchmark::DoNotOptimize(v);
        valid += v;
        ++checks;
    }
    reportValidFraction(state, valid, checks);
}

void BM_IsValidExact(benchmark::State &state)
{
    isValidFree(state, 0, false);
}
void BM_IsValidFast(benchmark::State &state)
{
    isValidFree(state, 0, true);
}
void BM_IsValidExactBoxes(benchmark::State &state)
{
    isValidFree(state, 1, false);
}
void BM_IsValidFastBoxes(benchmark::State &state)
{
    isValidFree(state, 1, true);
}

/** BM_IsValidFast with each of the filter's kernel sets this build and CPU have (range(1): index in
    collision::detail::availableSphereKernels(), 0 the scalar set), named in the label. */
void BM_IsValidFastKernels(benchmark::State &state)
{
    const auto tables = collision::detail::availableSphereKernels();
    const auto k = static_cast<std::size_t>(state.range(1));
    if (k >= tables.size())
    {
        state.SkipWithError("this build or CPU has no such kernel set");
        return;
    }
    state.SetLabel(tables[k]->name);
    isValidFree(state, 0, true, tables[k]->name);
}

/** RobotModel::computeLinkTransforms() of the Panda on random configurations: range(0) 0 the scalar code, 1 the
    vector code (RobotModelOptions::vectorKinematics; skipped where the build or CPU lacks it). */
void BM_ForwardKinematics(benchmark::State &state)
{
    if (skipWithoutPanda(state))
        return;
    robot::RobotModelOptions options;
    options.baseLink = "panda_link0";
    options.tipLink = "panda_link8";
    options.vectorKinematics = state.range(0) != 0;
    const auto model =
        robot::RobotModel::fromUrdfFile(std::string(OMPL_REPLAN_TEST_ROBOTS_DIR) + "/panda/panda.urdf", options);
    if (options.vectorKinematics && !model->hasVectorKinematics())
    {
        state.SkipWithError("this build or CPU has no vector forward kinematics");
        return;
    }
    std::vector<Eigen::Isometry3d> poses(model->getLinks().size());
    std::size_t i = 0;
    for (auto _ : state)
    {
        model->computeLinkTransforms(states()[i++ % NUM_STATES].data(), poses.data());
        benchmark::DoNotOptimize(poses.data());
        benchmark::ClobberMemory();
    }
}

/** How often the filter leaves a free state to the exact check (range(0) obstacles, range(1) scene kind). */
void BM_FilterConfirmations(benchmark::State &state)
{
    if (skipWithoutPanda(state))
        return;
    const int kind = static_cast<int>(state.range(1));
    const FreeStates &f = freeStates(kind, static_cast<int>(state.range(0)), true);
    const auto &core = f.cs.checker->getCore();
    const auto &data = f.cs.checker->getSnapshot()->getData();
    std::int64_t touched = 0, checks = 0, hits = 0;
    std::size_t i = 0;
    collision::detail::CheckerCore::Lease c(core);
    for (auto _ : state)
    {
        const double *q = f.states[i++ % NUM_STATES]->as<ob::RealVectorStateSpace::StateType>()->values;
        const bool t = core.sphereStage(q, *c, data);
        benchmark::DoNotOptimize(t);
        touched += t;
        hits += static_cast<std::int64_t>(c->hits.size());
        ++checks;
    }
    state.counters["confirmed_fraction"] = static_cast<double>(touched) / static_cast<double>(checks);
    state.counters["hits_per_state"] = static_cast<double>(hits) / static_cast<double>(checks);
    state.counters["free_fraction"] = f.freeFraction;
}

/** 10^6 random states (not only free ones): the filtered check against the exact one; range(0) the scene (0 10
    spheres, 1 10 boxes, 2 meshes and spheres). Reports the disagreements (must be 0) and the free fraction. */
void BM_FastAgreesWithExact(benchmark::State &state)
{
    if (skipWithoutPanda(state))
        return;
    const int kind = static_cast<int>(state.range(0));
    const auto snapshot = collision::SceneSnapshot::create(scene(kind, 10));
    collision::SpaceInformationOptions options;
    const auto fast = collision::makeSpaceInformation(panda(), snapshot, options);
    options.checker.sphereFilter = false;
    const auto exact = collision::makeSpaceInformation(panda(), snapshot, options);
    const Eigen::VectorXd lo = panda()->getLowerLimits(), hi = panda()->getUpperLimits();
    std::int64_t disagreements = 0, free = 0, states = 0;
    for (auto _ : state)
    {
        std::mt19937 rng(100 + kind);
        Eigen::VectorXd q(lo.size());
        for (int k = 0; k < 1000000; ++k)
        {
            for (Eigen::Index i = 0; i < q.size(); ++i)
                q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
            const bool a = fast.checker->isValid(q, *snapshot), b = exact.checker->isValid(q, *snapshot);
            disagreements += a != b;
            free += b;
            ++states;
        }
    }
    state.counters["states"] = static_cast<double>(states);
    state.counters["disagreements"] = static_cast<double>(disagreements);
    state.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(states);
}

void BM_SnapshotAfterMove(benchmark::State &state)
{
    // What the runtime pays per scene update: move one obstacle, take the snapshot (broadphase rebuilt).
    collision::Scene scene;
    const auto obstacles = spheres(static_cast<int>(state.range(0)));
    for (const auto &o : obstacles)
        scene.addObstacle(o);
    int k = 0;
    for (auto _ : state)
    {
        const auto &o = obstacles[k % obstacles.size()];
        scene.moveObstacle(o.id, at(o.pose.translation().x(), o.pose.translation().y(), 0.001 * (k++ % 100)));
        benchmark::DoNotOptimize(scene.snapshot());
    }
    state.SetItemsProcessed(state.iterations());
}

void BM_SnapshotCreate(benchmark::State &state)
{
    // A snapshot from scratch: FCL geometry, collision objects and broadphase for every obstacle.
    const auto obstacles = spheres(static_cast<int>(state.range(0)));
    for (auto _ : state)
        benchmark::DoNotOptimize(collision::SceneSnapshot::create(obstacles));
    state.SetItemsProcessed(state.iterations());
}
}  // namespace

BENCHMARK(BM_CheckerIsValid)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareLoopIsValid)->ArgsProduct({{1, 10, 100}, {0, 1}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NaivePairwiseIsValid)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckerIsValid)->Arg(10)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckerClearance)->Args({10, 0})->Args({10, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MotionCheck)->Args({10, 0, 0})->Args({10, 0, 1})->Args({10, 1, 1})->Unit(benchmark::kMicrosecond);
// The sphere filter against the exact check, on free states (fixed names: compare runs by them).
BENCHMARK(BM_IsValidExact)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IsValidFast)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IsValidExactBoxes)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IsValidFastBoxes)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IsValidFastKernels)->ArgsProduct({{10}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForwardKinematics)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterConfirmations)->Args({10, 0})->Args({100, 0})->Args({10, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FastAgreesWithExact)->Arg(0)->Arg(1)->Arg(2)->Iterations(1)->Repetitions(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_SnapshotAfterMove)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SnapshotCreate)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

int main(int argc, char **argv)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
