// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The scenes of the conformance suite (ReplannerConformance.h).
#include "ompl_replan/testing/ReplannerConformance.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ompl_replan::test
{
namespace
{
const double *coordinates(const ob::State *state)
{
    return state->as<ob::RealVectorStateSpace::StateType>()->values;
}

std::string format(const std::vector<double> &values)
{
    std::ostringstream out;
    out.precision(17);
    out << "(";
    for (std::size_t i = 0; i < values.size(); ++i)
        out << (i == 0 ? "" : ", ") << values[i];
    out << ")";
    return out.str();
}
}  // namespace

// ---- Obstacle ----

Obstacle Obstacle::sphere(const std::array<double, 3> &center, double radius)
{
    Obstacle o;
    o.shape = Shape::SPHERE;
    o.center = center;
    o.radius = radius;
    return o;
}

Obstacle Obstacle::box(const std::array<double, 3> &center, const std::array<double, 3> &halfExtents)
{
    Obstacle o;
    o.shape = Shape::BOX;
    o.center = center;
    o.halfExtents = halfExtents;
    return o;
}

double Obstacle::distance(const double *point, unsigned int dim) const
{
    double squared = 0.0;
    if (shape == Shape::SPHERE)
    {
        for (unsigned int i = 0; i < dim; ++i)
            squared += (point[i] - center[i]) * (point[i] - center[i]);
        return std::max(0.0, std::sqrt(squared) - radius);
    }
    for (unsigned int i = 0; i < dim; ++i)
    {
        const double outside = std::max(0.0, std::abs(point[i] - center[i]) - halfExtents[i]);
        squared += outside * outside;
    }
    return std::sqrt(squared);
}

bool Obstacle::intersectsSegment(const double *a, const double *b, unsigned int dim) const
{
    if (shape == Shape::SPHERE)
    {
        // The point of the segment closest to the centre.
        double dd = 0.0;
        double dc = 0.0;
        for (unsigned int i = 0; i < dim; ++i)
        {
            dd += (b[i] - a[i]) * (b[i] - a[i]);
            dc += (b[i] - a[i]) * (center[i] - a[i]);
        }
        const double t = dd > 0.0 ? std::clamp(dc / dd, 0.0, 1.0) : 0.0;
        double squared = 0.0;
        for (unsigned int i = 0; i < dim; ++i)
        {
            const double p = a[i] + t * (b[i] - a[i]);
            squared += (p - center[i]) * (p - center[i]);
        }
        return squared <= radius * radius;
    }
    // Slab test on the parameter interval [0, 1].
    double enter = 0.0;
    double leave = 1.0;
    for (unsigned int i = 0; i < dim; ++i)
    {
        const double lo = center[i] - halfExtents[i];
        const double hi = center[i] + halfExtents[i];
        const double d = b[i] - a[i];
        if (d == 0.0)
        {
            if (a[i] < lo || a[i] > hi)
                return false;
            continue;
        }
        double t0 = (lo - a[i]) / d;
        double t1 = (hi - a[i]) / d;
        if (t0 > t1)
            std::swap(t0, t1);
        enter = std::max(enter, t0);
        leave = std::min(leave, t1);
        if (enter > leave)
            return false;
    }
    return true;
}

// ---- ObstacleValidityChecker ----

ObstacleValidityChecker::ObstacleValidityChecker(const ob::SpaceInformationPtr &si, double margin)
  : ob::StateValidityChecker(si)
  , dimension_(si->getStateDimension())
  , margin_(margin)
  , obstacles_(std::make_shared<const ObstacleSet>())
{
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool ObstacleValidityChecker::isValid(const ob::State *state) const
{
    checks_.fetch_add(1, std::memory_order_relaxed);
    if (!si_->satisfiesBounds(state))
        return false;
    const std::shared_ptr<const ObstacleSet> obstacles = std::atomic_load(&obstacles_);
    const double *p = coordinates(state);
    for (const Obstacle &o : *obstacles)
        if (o.distance(p, dimension_) <= margin_)
            return false;
    return true;
}

double ObstacleValidityChecker::clearance(const ob::State *state) const
{
    const std::shared_ptr<const ObstacleSet> obstacles = std::atomic_load(&obstacles_);
    const double *p = coordinates(state);
    double nearest = std::numeric_limits<double>::infinity();
    for (const Obstacle &o : *obstacles)
        nearest = std::min(nearest, o.distance(p, dimension_) - margin_);
    return nearest;
}

void ObstacleValidityChecker::setObstacles(ObstacleSet obstacles)
{
    std::atomic_store(&obstacles_,
                      std::shared_ptr<const ObstacleSet>(std::make_shared<ObstacleSet>(std::move(obstacles))));
    ++revision_;
}

std::shared_ptr<const ObstacleSet> ObstacleValidityChecker::getObstacles() const
{
    return std::atomic_load(&obstacles_);
}

std::uint64_t ObstacleValidityChecker::getRevision() const
{
    return revision_;
}

std::uint64_t ObstacleValidityChecker::getCheckCount() const
{
    return checks_.load(std::memory_order_relaxed);
}

// ---- PointScene ----

PointScene::PointScene(unsigned int dim, ObstacleSet obstacles) : dimension_(dim)
{
    auto space = std::make_shared<ob::RealVectorStateSpace>(dim);
    space->setBounds(0.0, 1.0);
    si_ = std::make_shared<ob::SpaceInformation>(space);
    checker_ = std::make_shared<ObstacleValidityChecker>(si_, MARGIN);
    checker_->setObstacles(std::move(obstacles));
    si_->setStateValidityChecker(checker_);
    si_->setStateValidityCheckingResolution(RESOLUTION);
    si_->setup();
}

void PointScene::setObstacles(ObstacleSet obstacles)
{
    checker_->setObstacles(std::move(obstacles));
}

ObstacleSet PointScene::getObstacles() const
{
    return *checker_->getObstacles();
}

void PointScene::addObstacle(const Obstacle &obstacle)
{
    ObstacleSet obstacles = getObstacles();
    obstacles.push_back(obstacle);
    setObstacles(std::move(obstacles));
}

std::uint64_t PointScene::getRevision() const
{
    return checker_->getRevision();
}

std::uint64_t PointScene::getCheckCount() const
{
    return checker_->getCheckCount();
}

ob::State *PointScene::allocState(const std::vector<double> &values) const
{
    ob::State *state = si_->allocState();
    auto *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (unsigned int i = 0; i < dimension_; ++i)
        v[i] = values.at(i);
    return state;
}

std::vector<double> PointScene::values(const ob::State *state) const
{
    const double *p = coordinates(state);
    return std::vector<double>(p, p + dimension_);
}

ob::ProblemDefinitionPtr PointScene::makeProblem(const std::vector<double> &start,
                                                 const std::vector<double> &goal) const
{
    auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
    ob::ScopedState<> s(si_), g(si_);
    for (unsigned int i = 0; i < dimension_; ++i)
    {
        s[i] = start.at(i);
        g[i] = goal.at(i);
    }
    pdef->setStartAndGoalStates(s, g);
    return pdef;
}

bool PointScene::stateFree(const double *point) const
{
    for (unsigned int i = 0; i < dimension_; ++i)
        if (!(point[i] >= 0.0 && point[i] <= 1.0))
            return false;
    for (const Obstacle &o : *checker_->getObstacles())
        if (o.distance(point, dimension_) <= 0.0)
            return false;
    return true;
}

bool PointScene::stateFree(const ob::State *state) const
{
    return stateFree(coordinates(state));
}

bool PointScene::segmentFree(const ob::State *a, const ob::State *b) const
{
    if (!stateFree(a) || !stateFree(b))
        return false;
    for (const Obstacle &o : *checker_->getObstacles())
        if (o.intersectsSegment(coordinates(a), coordinates(b), dimension_))
            return false;
    return true;
}

::testing::AssertionResult PointScene::pathFree(const og::PathGeometric &path) const
{
    if (path.getStateCount() == 0)
        return ::testing::AssertionFailure() << "empty path";
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        if (!stateFree(path.getState(i)))
            return ::testing::AssertionFailure() << "state " << i << " of " << path.getStateCount() << " "
                                                 << format(values(path.getState(i))) << " is in collision";
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        if (!segmentFree(path.getState(i), path.getState(i + 1)))
            return ::testing::AssertionFailure()
                   << "segment " << i << " " << format(values(path.getState(i))) << " -> "
                   << format(values(path.getState(i + 1))) << " of " << path.getStateCount() - 1 << " is in collision";
    return ::testing::AssertionSuccess();
}

double PointScene::obstacleDistance(const std::vector<double> &point) const
{
    double nearest = std::numeric_limits<double>::infinity();
    for (const Obstacle &o : *checker_->getObstacles())
        nearest = std::min(nearest, o.distance(point.data(), dimension_));
    return nearest;
}

// ---- standard scenes and helpers ----

std::vector<double> standardStart(unsigned int dim)
{
    return dim == 2 ? std::vector<double>{0.1, 0.5} : std::vector<double>{0.1, 0.5, 0.5};
}

std::vector<double> standardGoal(unsigned int dim)
{
    return dim == 2 ? std::vector<double>{0.9, 0.5} : std::vector<double>{0.9, 0.5, 0.5};
}

ObstacleSet standardObstacles(unsigned int dim)
{
    // A sphere on the straight line, and two walls in the way of the obvious detours.
    const double depth = dim == 3 ? 0.3 : 0.0;
    return {Obstacle::sphere({0.5, 0.5, 0.5}, 0.12), Obstacle::box({0.3, 0.27, 0.5}, {0.04, 0.12, depth}),
            Obstacle::box({0.7, 0.73, 0.5}, {0.04, 0.12, depth})};
}

ObstacleSet randomObstacles(unsigned int dim, std::mt19937 &gen)
{
    std::uniform_real_distribution<double> middle(0.3, 0.7);
    std::uniform_real_distribution<double> radius(0.05, 0.13);
    const int count = 4 + static_cast<int>(gen() % 4);
    ObstacleSet obstacles;
    for (int i = 0; i < count; ++i)
    {
        std::array<double, 3> center{middle(gen), middle(gen), dim == 3 ? middle(gen) : 0.5};
        obstacles.push_back(Obstacle::sphere(center, radius(gen)));
    }
    return obstacles;
}

ObstacleSet enclosure(const std::vector<double> &center, unsigned int dim, double inner, double wall)
{
    ObstacleSet walls;
    const double offset = inner + wall / 2.0;
    const double span = inner + wall;
    for (unsigned int axis = 0; axis < dim; ++axis)
        for (double side : {-1.0, 1.0})
        {
            std::array<double, 3> c{center[0], center[1], dim == 3 ? center[2] : 0.0};
            c[axis] += side * offset;
            std::array<double, 3> half{span, span, span};
            half[axis] = wall / 2.0;
            walls.push_back(Obstacle::box(c, half));
        }
    return walls;
}

std::vector<double> pointAlong(const PointScene &scene, const og::PathGeometric &path, double arcLength)
{
    const ob::SpaceInformationPtr &si = scene.getSpaceInformation();
    double remaining = std::max(0.0, arcLength);
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const double d = si->distance(path.getState(i), path.getState(i + 1));
        if (remaining <= d && d > 0.0)
        {
            ob::State *point = si->allocState();
            si->getStateSpace()->interpolate(path.getState(i), path.getState(i + 1), remaining / d, point);
            std::vector<double> result = scene.values(point);
            si->freeState(point);
            return result;
        }
        remaining -= d;
    }
    return scene.values(path.getState(path.getStateCount() - 1));
}

std::shared_ptr<og::PathGeometric> cutPath(const PointScene &scene, const og::PathGeometric &path, double arcLength)
{
    const ob::SpaceInformationPtr &si = scene.getSpaceInformation();
    auto cut = std::make_shared<og::PathGeometric>(si);
    double remaining = std::max(0.0, arcLength);
    std::size_t next = path.getStateCount();  // the first state after the cut point
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const double d = si->distance(path.getState(i), path.getState(i + 1));
        if (remaining < d)
        {
            ob::State *point = si->allocState();
            si->getStateSpace()->interpolate(path.getState(i), path.getState(i + 1), remaining / d, point);
            cut->append(point);
            si->freeState(point);
            next = i + 1;
            break;
        }
        remaining -= d;
    }
    if (next == path.getStateCount())
        cut->append(path.getState(path.getStateCount() - 1));  // past the end: the last state alone
    for (std::size_t i = next; i < path.getStateCount(); ++i)
        cut->append(path.getState(i));
    return cut;
}

planners::ReplanRequest makeRequest(const PointScene &scene, std::shared_ptr<og::PathGeometric> path)
{
    const ob::SpaceInformationPtr &si = scene.getSpaceInformation();
    planners::ReplanRequest request;
    for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
    {
        const ob::State *a = path->getState(i);
        const ob::State *b = path->getState(i + 1);
        request.edgeCosts.push_back(si->isValid(a) && si->checkMotion(a, b) ? si->distance(a, b)
                                                                            : std::numeric_limits<double>::infinity());
    }
    request.snapshotRevision = scene.getRevision();
    request.path = std::move(path);
    return request;
}

bool blockerAcross(const PointScene &scene, const og::PathGeometric &path,
                   const std::vector<std::vector<double>> &keepClear, double radius, Obstacle &blocker)
{
    const unsigned int dim = scene.getDimension();
    const double gap = PointScene::MARGIN + 0.03;
    std::vector<std::vector<double>> clear = keepClear;
    clear.push_back(scene.values(path.getState(path.getStateCount() - 1)));
    const double length = path.length();
    for (double fraction : {0.5, 0.6, 0.4, 0.7, 0.3, 0.8})
    {
        const std::vector<double> c = pointAlong(scene, path, fraction * length);
        const Obstacle candidate = Obstacle::sphere({c[0], c[1], dim == 3 ? c[2] : 0.0}, radius);
        bool ok = true;
        for (const auto &point : clear)
            ok = ok && candidate.distance(point.data(), dim) > gap;
        if (ok)
        {
            blocker = candidate;
            return true;
        }
    }
    return false;
}

ob::PlannerTerminationCondition workBudget(unsigned int evaluations, double guardSeconds)
{
    auto count = std::make_shared<std::atomic<unsigned int>>(0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(guardSeconds);
    return ob::PlannerTerminationCondition(
        [count, evaluations, deadline]
        { return count->fetch_add(1) >= evaluations || std::chrono::steady_clock::now() > deadline; });
}

namespace
{
ob::PlannerTerminationCondition probeCondition(std::shared_ptr<TerminationProbe::Shared> shared,
                                               const PointScene *scene, unsigned int evaluations, double guardSeconds)
{
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(guardSeconds);
    return ob::PlannerTerminationCondition(
        [shared = std::move(shared), scene, evaluations, deadline]
        {
            if (shared->triggered.load())
                return true;
            if (shared->evaluations.fetch_add(1) < evaluations && std::chrono::steady_clock::now() <= deadline)
                return false;
            const std::uint64_t now = scene->getCheckCount();
            if (!shared->triggered.exchange(true))  // the first thread to get here notes the count
                shared->checksAtTrigger.store(now);
            return true;
        });
}
}  // namespace

TerminationProbe::TerminationProbe(const PointScene &scene, unsigned int evaluations, double guardSeconds)
  : scene_(&scene)
  , shared_(std::make_shared<Shared>())
  , condition_(probeCondition(shared_, scene_, evaluations, guardSeconds))
{
}

bool TerminationProbe::triggered() const
{
    return shared_->triggered.load();
}

std::uint64_t TerminationProbe::checksAfter() const
{
    return triggered() ? scene_->getCheckCount() - shared_->checksAtTrigger.load() : 0;
}

::testing::AssertionResult validReplannedPath(const PointScene &scene, const planners::ReplanResult &result,
                                              const std::vector<double> &configuration, const ob::Goal &goal)
{
    if (result.status != planners::ReplanStatus::NEW_PATH)
        return ::testing::AssertionFailure() << "status " << toString(result.status) << ", not NEW_PATH";
    if (!result.path || result.path->getStateCount() == 0)
        return ::testing::AssertionFailure() << "NEW_PATH without a path";
    const og::PathGeometric &path = *result.path;
    const std::vector<double> first = scene.values(path.getState(0));
    if (first != configuration)
        return ::testing::AssertionFailure()
               << "the path starts at " << format(first) << ", not exactly at " << format(configuration);
    if (!goal.isSatisfied(path.getState(path.getStateCount() - 1)))
        return ::testing::AssertionFailure()
               << "the path ends at " << format(scene.values(path.getState(path.getStateCount() - 1)))
               << ", not in the goal";
    return scene.pathFree(path);
}

std::shared_ptr<og::PathGeometric> makePath(const PointScene &scene, const std::vector<std::vector<double>> &points)
{
    auto path = std::make_shared<og::PathGeometric>(scene.getSpaceInformation());
    for (const auto &p : points)
    {
        ob::State *s = scene.allocState(p);
        path->append(s);
        scene.getSpaceInformation()->freeState(s);
    }
    return path;
}

std::shared_ptr<og::PathGeometric> solutionPath(const ob::ProblemDefinitionPtr &pdef)
{
    auto path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
    return path ? std::make_shared<og::PathGeometric>(*path) : nullptr;
}

::testing::AssertionResult fineResolutionFree(const PointScene &scene, const og::PathGeometric &path)
{
    const ob::SpaceInformationPtr &si = scene.getSpaceInformation();
    ob::State *point = si->allocState();
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const double d = si->distance(path.getState(i), path.getState(i + 1));
        const auto steps = static_cast<unsigned int>(std::ceil(d / 1e-3));
        for (unsigned int j = 0; j <= steps; ++j)
        {
            si->getStateSpace()->interpolate(path.getState(i), path.getState(i + 1),
                                             steps == 0 ? 0.0 : static_cast<double>(j) / steps, point);
            if (!scene.stateFree(point))
            {
                si->freeState(point);
                return ::testing::AssertionFailure() << "segment " << i << " is in collision at step " << j;
            }
        }
    }
    si->freeState(point);
    return ::testing::AssertionSuccess();
}
}  // namespace ompl_replan::test
