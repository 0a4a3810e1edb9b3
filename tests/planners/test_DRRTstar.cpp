// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// DRRT*: the conformance suite, plus what only DRRT* does: local rewiring (the tree stays a tree with consistent
// costs), verification of returned paths, the detached forest, anytime improvement, continuous replanning (the
// tests shared with DRRT are in test_GoalRootedTree.cpp).
#include "GoalRootedTreeChecks.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/planners/DRRTstar.h"
#include "ompl_replan/planners/ReplannerRegistry.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <iostream>
#include <limits>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using ompl_replan::planners::DRRTstar;
using ompl_replan::planners::ReplannerPtr;
using ompl_replan::planners::ReplanRequest;
using ompl_replan::planners::ReplanResult;
using ompl_replan::planners::ReplanStatus;
using ompl_replan::planners::ReplanTrigger;

namespace ompl_replan::test
{
namespace
{
/** The default configuration: improvement until the budget is spent. */
struct DRRTstarTraits
{
    static constexpr const char *NAME = "DRRTstar";
    static constexpr bool REUSES_NODES = true;
    static constexpr bool REPORTS_PATHS = true;
    // Every check is preceded by an evaluation of the condition, and nothing but bookkeeping follows the loop.
    static constexpr unsigned int MAX_CHECKS_AFTER_TERMINATION = 2;
    static constexpr unsigned int BUDGET = 2500;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<DRRTstar>(si);
    }
};

/** r-disc neighbourhoods, a bounded improvement, shortcut paths, no detached forest. */
struct DRRTstarRDiscTraits
{
    static constexpr const char *NAME = "DRRTstarRDiscSimplified";
    static constexpr bool REUSES_NODES = true;
    static constexpr bool REPORTS_PATHS = true;
    // Every check is preceded by an evaluation of the condition, and nothing but bookkeeping follows the loop.
    static constexpr unsigned int MAX_CHECKS_AFTER_TERMINATION = 2;
    static constexpr unsigned int BUDGET = 5000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        auto replanner = std::make_shared<DRRTstar>(si);
        replanner->setKNearest(false);
        replanner->setImprovementIterations(100);
        replanner->setSimplify(true);
        replanner->setKeepDetached(false);
        return replanner;
    }
};
}  // namespace

using DRRTstarTypes = ::testing::Types<DRRTstarTraits, DRRTstarRDiscTraits>;
INSTANTIATE_TYPED_TEST_SUITE_P(DRRTstar, ReplannerConformance, DRRTstarTypes, ConformanceNames);

namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();

struct Problem
{
    std::unique_ptr<PointScene> scene;
    std::shared_ptr<InspectableDRRTstar> planner;
    ob::ProblemDefinitionPtr pdef;
};

Problem makeProblem(unsigned int dim, ObstacleSet obstacles)
{
    Problem p;
    p.scene = std::make_unique<PointScene>(dim, std::move(obstacles));
    p.planner = std::make_shared<InspectableDRRTstar>(p.scene->getSpaceInformation());
    p.pdef = p.scene->makeProblem(standardStart(dim), standardGoal(dim));
    p.planner->setProblemDefinition(p.pdef);
    return p;
}

/** Adds a blocker across \e path just past the point at 5 % of its length, the replanning \e configuration, and
    makes the \e request from there; false when no blocker fits or the request is not obstructed. */
bool obstructNearStart(Problem &p, std::shared_ptr<og::PathGeometric> path, std::vector<double> &configuration,
                       ReplanRequest &request)
{
    configuration = pointAlong(*p.scene, *path, 0.05);
    Obstacle blocker;
    if (!blockerAcross(*p.scene, *path, {configuration}, 0.05, blocker))
        return false;
    p.scene->addObstacle(blocker);
    request = makeRequest(*p.scene, cutPath(*p.scene, *path, 0.05));
    return request.obstructed();
}

}  // namespace

// DRRT*'s own parameters and defaults (the shared ones: test_GoalRootedTree.cpp).
TEST(DRRTstar, ParametersAndRegistry)
{
    PointScene scene(2);
    DRRTstar planner(scene.getSpaceInformation());
    EXPECT_EQ(planner.getTrigger(), ReplanTrigger::ON_OBSTRUCTION);
    for (const char *name :
         {"range", "goal_bias", "rewire_factor", "use_k_nearest", "local_bias", "local_radius", "recheck_radius",
          "improvement_iterations", "simplify", "keep_detached", "continuous", "connect_first"})
        EXPECT_TRUE(planner.params().hasParam(name)) << name;
    EXPECT_EQ(planner.getRewireFactor(), 1.1);
    EXPECT_TRUE(planner.getKNearest());
    EXPECT_EQ(planner.getLocalBias(), 0.5);
    EXPECT_EQ(planner.getLocalRadius(), 1.0);
    EXPECT_EQ(planner.getRecheckRadius(), 1.0);
    EXPECT_EQ(planner.getImprovementIterations(), 0u);
    EXPECT_FALSE(planner.getSimplify());
    EXPECT_TRUE(planner.getKeepDetached());
    EXPECT_FALSE(planner.getContinuous());
    EXPECT_EQ(planner.getConnectFirst(), 1000u);
    EXPECT_TRUE(planner.getSpecs().optimizingPaths);
    EXPECT_TRUE(planner.getSpecs().canReportIntermediateSolutions);

    ASSERT_TRUE(planner.params().setParam("use_k_nearest", "0"));
    EXPECT_FALSE(planner.getKNearest());
    ASSERT_TRUE(planner.params().setParam("rewire_factor", "1.5"));
    EXPECT_EQ(planner.getRewireFactor(), 1.5);
    ASSERT_TRUE(planner.params().setParam("improvement_iterations", "25"));
    EXPECT_EQ(planner.getImprovementIterations(), 25u);
    ASSERT_TRUE(planner.params().setParam("connect_first", "0"));
    EXPECT_EQ(planner.getConnectFirst(), 0u);
    ASSERT_TRUE(planner.params().setParam("continuous", "1"));
    EXPECT_EQ(planner.getTrigger(), ReplanTrigger::CONTINUOUS);
    EXPECT_THROW(planner.setRewireFactor(0.0), ompl_replan::Exception);
    EXPECT_THROW(planner.setLocalBias(-0.1), ompl_replan::Exception);
    EXPECT_THROW(planner.setLocalRadius(-1.0), ompl_replan::Exception);

    ReplannerPtr replanner = planners::allocateReplanner("DRRTstar", scene.getSpaceInformation());
    EXPECT_TRUE(std::dynamic_pointer_cast<DRRTstar>(replanner));
}

// Local rewiring around a new obstacle on a dense tree: the branch cut off behind the obstacle (the robot's side)
// is re-attached instead of regrown, the old nodes stay, and the tree stays consistent.
TEST(DRRTstar, LocalRewiringReattachesTheCutBranch)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto p = makeProblem(dim, {});
        p.planner->setRange(0.05);  // short edges: a dense tree along the path
        p.planner->setImprovementIterations(1);
        p.planner->setConnectFirst(0);  // the repair itself
        ASSERT_EQ(p.planner->solve(workBudget(dim == 2 ? 3000 : 4000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto path = solutionPath(p.pdef);
        ASSERT_TRUE(path);
        ASSERT_GT(path->getStateCount(), 10u) << "the solution is a branch of short edges";
        const std::size_t before = p.planner->treeSize();

        std::vector<double> configuration;
        ReplanRequest request;
        ASSERT_TRUE(obstructNearStart(p, path, configuration, request));
        const ReplanResult result = p.planner->replan(request, workBudget(4000));
        ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "dim " << dim << ": " << toString(result.status);
        EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
        EXPECT_TRUE(fineResolutionFree(*p.scene, *result.path));
        ASSERT_TRUE(p.planner->treeIsConsistent()) << "dim " << dim;

        // The old branch between the configuration and the obstacle was cut off with the blocked edge; its nodes
        // that are still free are attached again.
        std::size_t behind = 0;
        std::size_t reattached = 0;
        const double blockerAt = [&]
        {
            double along = 0.0;
            for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
            {
                if (!p.scene->segmentFree(path->getState(i), path->getState(i + 1)))
                    return along;
                along += p.scene->getSpaceInformation()->distance(path->getState(i), path->getState(i + 1));
            }
            return along;
        }();
        double along = 0.0;
        for (std::size_t i = 1; i + 1 < path->getStateCount(); ++i)
        {
            along += p.scene->getSpaceInformation()->distance(path->getState(i - 1), path->getState(i));
            if (along > 0.05 && along < blockerAt - 0.05 && p.scene->stateFree(path->getState(i)))
            {
                ++behind;
                reattached += p.planner->attachedAt(path->getState(i)) ? 1 : 0;
            }
        }
        ASSERT_GE(behind, 3u) << "dim " << dim;
        EXPECT_GE(reattached, behind * 8 / 10) << "dim " << dim << ": " << reattached << " of " << behind;
        EXPECT_GT(result.statistics.nodesReused, reattached) << "re-attached nodes count as reused";
        EXPECT_LE(result.statistics.nodesRemoved, before / 10) << "dim " << dim;
    }
}

// In an obstructed call the bidirectional search of connect_first hands out a path before the tree is repaired
// (the robot waits for it), and the path becomes a branch of the tree, which the rest of the call improves on.
TEST(DRRTstar, ConnectFirstHandsOutAPathBeforeTheRepair)
{
    for (unsigned int dim : {2u, 3u})
    {
        std::uint64_t checksToFirstPath[2] = {0, 0};
        for (const unsigned int connectFirst : {0u, 1000u})
        {
            auto p = makeProblem(dim, {});
            p.planner->setRange(0.05);  // short edges: a dense tree, a long re-check around the obstruction
            p.planner->setConnectFirst(connectFirst);
            ASSERT_EQ(p.planner->solve(workBudget(dim == 2 ? 3000 : 4000)), ob::PlannerStatus::EXACT_SOLUTION);
            auto path = solutionPath(p.pdef);
            ASSERT_TRUE(path);
            std::vector<double> configuration;
            ReplanRequest request;
            ASSERT_TRUE(obstructNearStart(p, path, configuration, request));
            std::uint64_t &first = checksToFirstPath[connectFirst > 0 ? 1 : 0];
            const std::uint64_t before = p.scene->getCheckCount();
            p.pdef->setIntermediateSolutionCallback(
                [&](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost)
                {
                    if (first == 0)
                        first = p.scene->getCheckCount() - before;
                });
            const ReplanResult result = p.planner->replan(request, workBudget(6000));
            const std::string label = "dim " + std::to_string(dim) + ", connect_first " + std::to_string(connectFirst);
            ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << label << ": " << toString(result.status);
            EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal())) << label;
            EXPECT_TRUE(fineResolutionFree(*p.scene, *result.path)) << label;
            ASSERT_GT(first, 0u) << label << ": no path was reported during the call";
            EXPECT_TRUE(p.planner->treeIsConsistent()) << label;
            EXPECT_TRUE(p.planner->attachedAt(request.configuration()))
                << label << ": the configuration has a branch to the goal";
        }
        EXPECT_LT(3 * checksToFirstPath[1], checksToFirstPath[0])
            << "dim " << dim << ": " << checksToFirstPath[1] << " checks to the first path with connect_first, "
            << checksToFirstPath[0] << " without";
    }
}

// The request shows only where the new obstacles meet the path; one that the request does not report (a stale
// edge cost) cuts the tree far from the reported one. The returned branch is verified edge by edge, so the path
// is still valid.
TEST(DRRTstar, UnreportedObstructionsAreCaughtByVerification)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto p = makeProblem(dim, {});
        p.planner->setRecheckRadius(0.0);
        ASSERT_EQ(p.planner->solve(workBudget(2500)), ob::PlannerStatus::EXACT_SOLUTION);
        auto path = solutionPath(p.pdef);
        ASSERT_TRUE(path);
        const double length = path->length();
        const std::vector<double> near = pointAlong(*p.scene, *path, 0.3 * length);
        const std::vector<double> far = pointAlong(*p.scene, *path, 0.7 * length);
        ObstacleSet obstacles{Obstacle::sphere({near[0], near[1], dim == 3 ? near[2] : 0.0}, 0.06),
                              Obstacle::sphere({far[0], far[1], dim == 3 ? far[2] : 0.0}, 0.06)};
        p.scene->setObstacles(obstacles);

        ReplanRequest request = makeRequest(*p.scene, cutPath(*p.scene, *path, 0.0));
        // Report only the first obstruction.
        const og::PathGeometric &cut = *request.path;
        double at = 0.0;
        bool reported = false;
        for (std::size_t i = 0; i < request.edgeCosts.size(); ++i)
        {
            const double d = p.scene->getSpaceInformation()->distance(cut.getState(i), cut.getState(i + 1));
            if (request.edgeCosts[i] == INF && at > 0.5 * length)
                request.edgeCosts[i] = d;
            reported = reported || (request.edgeCosts[i] == INF);
            at += d;
        }
        ASSERT_TRUE(reported);
        const ReplanResult result = p.planner->replan(request, workBudget(3000));
        ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "dim " << dim << ": " << toString(result.status);
        EXPECT_TRUE(validReplannedPath(*p.scene, result, standardStart(dim), *p.pdef->getGoal()));
        EXPECT_TRUE(fineResolutionFree(*p.scene, *result.path)) << "dim " << dim;
        EXPECT_TRUE(p.planner->treeIsConsistent());
    }
}

// solve() is anytime: the reported intermediate solutions get shorter, the last one is the solution, and a
// resumed solve() never returns a longer path.
TEST(DRRTstar, SolveImprovesAndResumes)
{
    auto p = makeProblem(2, standardObstacles(2));
    std::vector<double> reported;
    p.pdef->setIntermediateSolutionCallback(
        [&reported](const ob::Planner *, const std::vector<const ob::State *> &states, const ob::Cost &cost)
        {
            EXPECT_GE(states.size(), 2u);
            reported.push_back(cost.value());
        });
    ASSERT_EQ(p.planner->solve(workBudget(1000)), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_FALSE(reported.empty());
    for (std::size_t i = 1; i < reported.size(); ++i)
        EXPECT_LT(reported[i], reported[i - 1]);
    const double first = solutionPath(p.pdef)->length();
    EXPECT_NEAR(reported.back(), first, 1e-9);
    EXPECT_GE(reported.size(), 2u) << "the first path is improved on";

    p.pdef->clearSolutionPaths();
    ASSERT_EQ(p.planner->solve(workBudget(4000)), ob::PlannerStatus::EXACT_SOLUTION);
    const double resumed = solutionPath(p.pdef)->length();
    EXPECT_LE(resumed, first + 1e-12);
    EXPECT_TRUE(p.scene->pathFree(*solutionPath(p.pdef)));
    EXPECT_TRUE(p.planner->treeIsConsistent());

    // An objective whose threshold any path meets ends solve() at the first path.
    auto q = makeProblem(2, standardObstacles(2));
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(q.scene->getSpaceInformation());
    objective->setCostThreshold(ob::Cost(INF));
    q.pdef->setOptimizationObjective(objective);
    ASSERT_EQ(q.planner->solve(workBudget(1000000)), ob::PlannerStatus::EXACT_SOLUTION);
    ob::PlannerData data(q.scene->getSpaceInformation());
    q.planner->getPlannerData(data);
    EXPECT_LT(std::stoul(data.properties["iterations INTEGER"]), 100000u);
}

// The detached forest: with the goal enclosed, the tree outside is cut off but kept; once the enclosure is gone,
// the next replan adopts it again instead of regrowing it.
TEST(DRRTstar, DetachedForestComesBack)
{
    auto p = makeProblem(2, standardObstacles(2));
    ASSERT_EQ(p.planner->solve(workBudget(1500)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(p.pdef);
    const ObstacleSet open = p.scene->getObstacles();
    ObstacleSet closed = open;
    for (const Obstacle &wall : enclosure(standardGoal(2), 2))
        closed.push_back(wall);
    p.scene->setObstacles(closed);
    auto cut = cutPath(*p.scene, *path, 0.1);
    const ReplanResult blocked = p.planner->replan(makeRequest(*p.scene, cut), workBudget(1500));
    EXPECT_TRUE(blocked.status == ReplanStatus::TIMEOUT || blocked.status == ReplanStatus::FAILED);
    ASSERT_TRUE(p.planner->treeIsConsistent());
    const std::size_t detached = p.planner->detachedCount();
    EXPECT_GT(detached, p.planner->treeSize() / 2) << "the tree outside the enclosure is detached, not deleted";
    EXPECT_EQ(detachedVertices(*p.scene, *p.planner), detached);

    p.scene->setObstacles(open);
    const std::vector<double> configuration = p.scene->values(cut->getState(0));
    Obstacle blocker;
    ASSERT_TRUE(blockerAcross(*p.scene, *cut, {configuration}, 0.05, blocker));
    p.scene->addObstacle(blocker);
    const ReplanResult result = p.planner->replan(makeRequest(*p.scene, cut), workBudget(2500));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << toString(result.status);
    EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
    EXPECT_TRUE(p.planner->treeIsConsistent());
    EXPECT_GT(result.statistics.nodesReused, detached / 2) << "the detached forest is adopted";
    EXPECT_LT(p.planner->detachedCount(), detached / 4);
}

// Under the CONTINUOUS trigger a free detour is improved on (a shorter NEW_PATH) and a free straight path is kept
// at once.
TEST(DRRTstar, ContinuousImprovesFreePaths)
{
    auto p = makeProblem(2, {});
    p.planner->setContinuous(true);
    ASSERT_EQ(p.planner->solve(workBudget(500)), ob::PlannerStatus::EXACT_SOLUTION);

    const ReplanRequest straight = makeRequest(*p.scene, makePath(*p.scene, {{0.2, 0.5}, standardGoal(2)}));
    const ReplanResult kept = p.planner->replan(straight, workBudget(1500));
    EXPECT_EQ(kept.status, ReplanStatus::KEPT_PATH) << toString(kept.status);
    EXPECT_EQ(kept.statistics.iterations, 0u) << "nothing can be shorter than the straight line";

    const ReplanRequest detour =
        makeRequest(*p.scene, makePath(*p.scene, {{0.2, 0.5}, {0.3, 0.9}, {0.6, 0.1}, standardGoal(2)}));
    ASSERT_FALSE(detour.obstructed());
    const ReplanResult shorter = p.planner->replan(detour, workBudget(1500));
    ASSERT_EQ(shorter.status, ReplanStatus::NEW_PATH) << toString(shorter.status);
    EXPECT_LT(shorter.path->length(), detour.cost());
    EXPECT_TRUE(validReplannedPath(*p.scene, shorter, {0.2, 0.5}, *p.pdef->getGoal()));
    EXPECT_TRUE(p.planner->treeIsConsistent());
}

namespace
{
/** The point space of the suite's scenes, counting its distance computations: nearest-neighbour queries are made
    of them, so they count the work of a query as state checks count the work of collision checking. */
class CountingSpace : public ob::RealVectorStateSpace
{
public:
    explicit CountingSpace(unsigned int dim) : ob::RealVectorStateSpace(dim)
    {
    }
    double distance(const ob::State *a, const ob::State *b) const override
    {
        distances_.fetch_add(1, std::memory_order_relaxed);
        return ob::RealVectorStateSpace::distance(a, b);
    }
    std::uint64_t distances() const
    {
        return distances_.load();
    }

private:
    mutable std::atomic<std::uint64_t> distances_{0};
};

/** A termination condition true from its \e evaluations-th evaluation on that notes the longest stretch of
    distance computations between two of its evaluations, and how many came after it first answered true. */
struct DistanceProbe
{
    const CountingSpace *space;
    unsigned int evaluations;
    unsigned int evaluated{0};
    std::uint64_t last{0};
    std::uint64_t longest{0};
    bool triggered{false};
    std::uint64_t atTrigger{0};

    ob::PlannerTerminationCondition condition()
    {
        last = space->distances();
        return ob::PlannerTerminationCondition(
            [this]
            {
                const std::uint64_t now = space->distances();
                longest = std::max(longest, now - last);
                last = now;
                if (!triggered && evaluated++ < evaluations)
                    return false;
                if (!triggered)
                    atTrigger = now;
                triggered = true;
                return true;
            });
    }
    std::uint64_t after() const
    {
        return triggered ? space->distances() - atTrigger : 0;
    }
};
}  // namespace

// The overrun of the shipped scenes, without a clock: a tree of 7000 nodes, many of them cut or removed at once by
// an obstacle over its middle, and replan() under three budgets. Nearest-neighbour work, counted in distance
// computations, stays bounded between two evaluations of the termination condition and after the last one. The
// largest stretch left is one query point of the re-check region (its ball holds most of this small space's tree,
// and each node found costs the distances to its edges): about 42000 distances (a millisecond here). Before the
// termination condition was looked at between the points, the whole region went at once: about 125000.
TEST(DRRTstar, BoundedNeighbourWorkPerTerminationCheck)
{
    constexpr std::uint64_t MAX_DISTANCES_PER_CHECK = 64000;
    const unsigned int dim = 3;
    auto space = std::make_shared<CountingSpace>(dim);
    space->setBounds(0.0, 1.0);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto checker = std::make_shared<ObstacleValidityChecker>(si, PointScene::MARGIN);
    checker->setObstacles(standardObstacles(dim));
    si->setStateValidityChecker(checker);
    si->setStateValidityCheckingResolution(PointScene::RESOLUTION);
    si->setup();

    unsigned int interrupted = 0;
    for (unsigned int evaluations : {200u, 2000u, 20000u})
    {
        DRRTstar planner(si);
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        ob::ScopedState<> start(si);
        ob::ScopedState<> goal(si);
        for (unsigned int i = 0; i < dim; ++i)
        {
            start[i] = standardStart(dim)[i];
            goal[i] = standardGoal(dim)[i];
        }
        pdef->setStartAndGoalStates(start, goal);
        planner.setProblemDefinition(pdef);
        ASSERT_EQ(planner.solve(workBudget(60000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto solution = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
        ASSERT_TRUE(solution);
        const std::size_t grown = planner.treeSize();

        // An obstacle over the middle of the space, across the solution; the request from near the start.
        ObstacleSet obstacles = standardObstacles(dim);
        obstacles.push_back(Obstacle::sphere({0.5, 0.5, 0.5}, 0.22));
        checker->setObstacles(obstacles);
        auto path = std::make_shared<og::PathGeometric>(*solution);
        ReplanRequest request;
        request.path = path;
        for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
            request.edgeCosts.push_back(si->checkMotion(path->getState(i), path->getState(i + 1))
                                            ? si->distance(path->getState(i), path->getState(i + 1))
                                            : INF);
        ASSERT_TRUE(request.obstructed());

        DistanceProbe probe{space.get(), evaluations};
        const ReplanResult result = planner.replan(request, probe.condition());
        interrupted += probe.triggered ? 1 : 0;
        std::cout << "[ DRRTstar ] tree of " << grown << " nodes, " << evaluations << " evaluations: " << probe.longest
                  << " distances at most between two checks, " << probe.after() << " after the last, "
                  << toString(result.status) << std::endl;
        EXPECT_LE(probe.longest, MAX_DISTANCES_PER_CHECK) << evaluations << " evaluations, a tree of " << grown;
        EXPECT_LE(probe.after(), MAX_DISTANCES_PER_CHECK) << evaluations << " evaluations, a tree of " << grown;
        checker->setObstacles(standardObstacles(dim));
    }
    EXPECT_GT(interrupted, 0u);
}
// What a call checked stays known to the next calls on the same snapshot revision: a repair that one call's budget
// cannot finish goes on where it stopped, so that small budgets still get a path after a few calls (each call
// checking the same nearest edges again, it never did).
TEST(DRRTstar, ARepairCutShortGoesOnInTheNextCall)
{
    auto p = makeProblem(2, {});
    p.planner->setRange(0.05);      // short edges: many of them near the obstacle
    p.planner->setConnectFirst(0);  // the repair itself
    ASSERT_EQ(p.planner->solve(workBudget(3000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(p.pdef);
    ASSERT_TRUE(path);
    std::vector<double> configuration;
    ReplanRequest request;
    ASSERT_TRUE(obstructNearStart(p, path, configuration, request));

    // The premise: one call of this budget does not finish (the re-check is cut short).
    constexpr unsigned int SMALL = 100;
    ReplanResult result = p.planner->replan(request, workBudget(SMALL));
    ASSERT_NE(result.status, ReplanStatus::NEW_PATH);
    std::size_t calls = 1;
    for (; calls < 100 && result.status != ReplanStatus::NEW_PATH; ++calls)
        result = p.planner->replan(request, workBudget(SMALL));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "no path after " << calls << " calls of " << SMALL;
    EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
    ASSERT_TRUE(p.planner->treeIsConsistent());
}

// A check refused because the budget ran out (FCLStateValidityChecker) answers invalid. In a free scene every check
// that is made passes, so whatever budget cuts a repair short, nothing may be cut off or deleted: a refusal taken
// for a collision would detach a valid branch, or delete a valid node, for the calls that follow.
TEST(DRRTstar, ARefusedCheckCutsNothing)
{
    auto space = collision::makeSpaceInformation(robot::RobotModel::makePointRobot(2, 0.01, {-1.0}, {1.0}),
                                                 collision::SceneSnapshot::create({}));
    collision::FCLStateValidityChecker &checker = *space.checker;
    for (std::size_t budget = 1; budget <= 60; ++budget)
    {
        auto planner = std::make_shared<DRRTstar>(space.si);
        planner->setRange(0.1);  // many short edges along the path
        auto pdef = std::make_shared<ob::ProblemDefinition>(space.si);
        ob::ScopedState<> start(space.si);
        ob::ScopedState<> goal(space.si);
        start[0] = -0.9;
        start[1] = -0.9;
        goal[0] = 0.9;
        goal[1] = 0.9;
        pdef->setStartAndGoalStates(start, goal, 1e-3);
        planner->setProblemDefinition(pdef);
        ASSERT_EQ(planner->solve(workBudget(2000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto path = std::make_shared<og::PathGeometric>(*pdef->getSolutionPath()->as<og::PathGeometric>());
        path->interpolate(8);
        // The request says its middle edge is obstructed; the scene does not: every edge re-checked is valid.
        ReplanRequest request;
        for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
            request.edgeCosts.push_back(space.si->distance(path->getState(i), path->getState(i + 1)));
        request.edgeCosts[request.edgeCosts.size() / 2] = INF;
        request.snapshotRevision = 1;
        request.path = path;

        checker.setCheckBudget(budget);
        const ReplanResult result = planner->replan(
            request, ob::PlannerTerminationCondition([&checker] { return checker.checkBudgetSpent(); }));
        const std::size_t refused = checker.getRefusedCheckCount();
        checker.resetCheckCount();
        EXPECT_EQ(result.statistics.nodesRemoved, 0u) << "budget " << budget << ", " << refused << " refused";
        ob::PlannerData data(space.si);
        planner->getPlannerData(data);
        EXPECT_EQ(data.properties["detached nodes INTEGER"], "0")
            << "budget " << budget << ", " << refused << " refused";
    }
}
}  // namespace ompl_replan::test
