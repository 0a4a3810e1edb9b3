// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// DRRT and Anytime DRRT: the conformance suite, plus tests of tree reuse, invalidation, path validity, anytime
// improvement and other state spaces.
#include "GoalRootedTreeChecks.h"
#include "ReplannerConformance.h"

#include "ompl_replan/planners/AnytimeDRRT.h"
#include "ompl_replan/planners/DRRT.h"
#include "ompl_replan/planners/ReplannerRegistry.h"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <thread>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using ompl_replan::planners::AnytimeDRRT;
using ompl_replan::planners::DRRT;
using ompl_replan::planners::ReplannerPtr;
using ompl_replan::planners::ReplanRequest;
using ompl_replan::planners::ReplanResult;
using ompl_replan::planners::ReplanStatus;
using ompl_replan::planners::ReplanTrigger;

namespace ompl_replan::test
{
namespace
{
struct DRRTTraits
{
    static constexpr const char *NAME = "DRRT";
    static constexpr bool REUSES_NODES = true;
    static constexpr unsigned int BUDGET = 5000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<DRRT>(si);
    }
};

/** Every edge re-checked, no shortcutting: the returned path is a tree branch. */
struct DRRTRecheckAllTraits
{
    static constexpr const char *NAME = "DRRTRecheckAll";
    static constexpr bool REUSES_NODES = true;
    static constexpr unsigned int BUDGET = 5000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        auto replanner = std::make_shared<DRRT>(si);
        replanner->setRecheckAll(true);
        replanner->setSimplify(false);
        return replanner;
    }
};

/** Anytime DRRT improves until the budget is spent, so its budget is smaller. */
struct AnytimeDRRTTraits
{
    static constexpr const char *NAME = "AnytimeDRRT";
    static constexpr bool REUSES_NODES = true;
    static constexpr unsigned int BUDGET = 3000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<AnytimeDRRT>(si);
    }
};
}  // namespace

using DRRTTypes = ::testing::Types<DRRTTraits, DRRTRecheckAllTraits, AnytimeDRRTTraits>;
INSTANTIATE_TYPED_TEST_SUITE_P(DRRT, ReplannerConformance, DRRTTypes, ConformanceNames);

namespace
{
/** The tree of a PlannerData: each vertex's parent (its one outgoing edge), or -1 for a root. */
struct Tree
{
    std::vector<std::vector<double>> values;
    std::vector<long> parent;
    std::vector<std::vector<unsigned int>> children;
    std::vector<bool> goal;
};

Tree treeOf(const PointScene &scene, const planners::Replanner &replanner)
{
    ob::PlannerData data(scene.getSpaceInformation());
    replanner.getPlannerData(data);
    Tree tree;
    const unsigned int n = data.numVertices();
    tree.parent.assign(n, -1);
    tree.children.resize(n);
    for (unsigned int v = 0; v < n; ++v)
    {
        tree.values.push_back(scene.values(data.getVertex(v).getState()));
        tree.goal.push_back(data.isGoalVertex(v));
        std::vector<unsigned int> out;
        data.getEdges(v, out);
        EXPECT_LE(out.size(), 1u) << "vertex " << v << " has several parents";
        if (!out.empty())
        {
            tree.parent[v] = out[0];
            tree.children[out[0]].push_back(v);
        }
    }
    return tree;
}

/** A tree: the parentless vertices are exactly the goal vertices, and every vertex reaches one of them. */
::testing::AssertionResult wellFormed(const Tree &tree)
{
    const std::size_t n = tree.parent.size();
    for (std::size_t v = 0; v < n; ++v)
    {
        if ((tree.parent[v] < 0) != tree.goal[v])
            return ::testing::AssertionFailure()
                   << "vertex " << v << ": root " << (tree.parent[v] < 0) << ", goal " << tree.goal[v];
        long at = static_cast<long>(v);
        std::size_t steps = 0;
        while (tree.parent[static_cast<std::size_t>(at)] >= 0 && steps <= n)
        {
            at = tree.parent[static_cast<std::size_t>(at)];
            ++steps;
        }
        if (steps > n)
            return ::testing::AssertionFailure() << "vertex " << v << " is on a cycle";
    }
    return ::testing::AssertionSuccess();
}

std::set<std::vector<double>> valueSet(const Tree &tree)
{
    return std::set<std::vector<double>>(tree.values.begin(), tree.values.end());
}

struct Problem
{
    std::unique_ptr<PointScene> scene;
    std::shared_ptr<DRRT> planner;
    ob::ProblemDefinitionPtr pdef;
};

template <typename P = DRRT>
Problem makeProblem(unsigned int dim, ObstacleSet obstacles)
{
    Problem p;
    p.scene = std::make_unique<PointScene>(dim, std::move(obstacles));
    p.planner = std::make_shared<P>(p.scene->getSpaceInformation());
    p.pdef = p.scene->makeProblem(standardStart(dim), standardGoal(dim));
    p.planner->setProblemDefinition(p.pdef);
    return p;
}
}  // namespace

TEST(DRRT, ParametersAndRegistry)
{
    PointScene scene(2);
    DRRT drrt(scene.getSpaceInformation());
    EXPECT_EQ(drrt.getName(), "DRRT");
    EXPECT_EQ(drrt.getTrigger(), ReplanTrigger::ON_OBSTRUCTION);
    for (const char *name : {"range", "goal_bias", "simplify", "recheck_all", "recheck_radius"})
        EXPECT_TRUE(drrt.params().hasParam(name)) << name;
    EXPECT_EQ(drrt.getGoalBias(), 0.05);
    EXPECT_TRUE(drrt.getSimplify());
    EXPECT_FALSE(drrt.getRecheckAll());
    EXPECT_EQ(drrt.getRecheckRadius(), 0.5);
    EXPECT_FALSE(drrt.getSpecs().approximateSolutions);
    EXPECT_EQ(drrt.getSpecs().recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);
    ASSERT_TRUE(drrt.params().setParam("range", "0.15"));
    EXPECT_EQ(drrt.getRange(), 0.15);
    ASSERT_TRUE(drrt.params().setParam("recheck_all", "1"));
    EXPECT_TRUE(drrt.getRecheckAll());
    EXPECT_THROW(drrt.setRange(-1.0), ompl_replan::Exception);
    EXPECT_THROW(drrt.setGoalBias(1.5), ompl_replan::Exception);
    EXPECT_THROW(drrt.setRecheckRadius(-0.1), ompl_replan::Exception);
    drrt.setup();
    EXPECT_EQ(drrt.getRange(), 0.15) << "a range that was set is kept by setup()";

    AnytimeDRRT anytime(scene.getSpaceInformation());
    EXPECT_EQ(anytime.getName(), "AnytimeDRRT");
    EXPECT_EQ(anytime.getTrigger(), ReplanTrigger::CONTINUOUS);
    EXPECT_TRUE(anytime.getSpecs().optimizingPaths);
    EXPECT_TRUE(anytime.getSpecs().canReportIntermediateSolutions);
    for (const char *name :
         {"range", "goal_bias", "simplify", "recheck_all", "recheck_radius", "cost_improvement", "distance_bias",
          "bias_delta", "min_distance_bias", "neighbors", "max_failed_rounds", "round_iterations"})
        EXPECT_TRUE(anytime.params().hasParam(name)) << name;
    EXPECT_EQ(anytime.getCostImprovement(), 0.1);
    EXPECT_EQ(anytime.getDistanceBias(), 0.9);
    EXPECT_EQ(anytime.getBiasDelta(), 0.1);
    EXPECT_EQ(anytime.getMinDistanceBias(), 0.1);
    EXPECT_EQ(anytime.getMaxFailedRounds(), 3u);
    EXPECT_EQ(anytime.getRoundIterations(), 10000u);
    ASSERT_TRUE(anytime.params().setParam("cost_improvement", "0.2"));
    EXPECT_EQ(anytime.getCostImprovement(), 0.2);
    EXPECT_THROW(anytime.setCostImprovement(0.0), ompl_replan::Exception);
    EXPECT_THROW(anytime.setCostImprovement(1.0), ompl_replan::Exception);
    EXPECT_THROW(anytime.setDistanceBias(1.1), ompl_replan::Exception);
    EXPECT_THROW(anytime.setNeighbors(0), ompl_replan::Exception);
    EXPECT_THROW(anytime.setMaxFailedRounds(0), ompl_replan::Exception);

    for (const char *name : {"DRRT", "AnytimeDRRT"})
    {
        ReplannerPtr replanner = planners::allocateReplanner(name, scene.getSpaceInformation());
        ASSERT_TRUE(replanner) << name;
        EXPECT_EQ(replanner->getName(), name);
    }
}

// The tree survives replanning: after a first obstruction and a second, small one, the second replan returns a
// branch made mostly of nodes from before, and the node counts add up.
TEST(DRRT, SecondReplanReusesTheTree)
{
    auto p = makeProblem(2, standardObstacles(2));
    p.planner->setSimplify(false);
    ASSERT_EQ(p.planner->solve(workBudget(5000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(p.pdef);
    ASSERT_TRUE(path);
    for (int round = 0; round < 2; ++round)
    {
        const std::vector<double> configuration = pointAlong(*p.scene, *path, 0.1);
        Obstacle blocker;
        ASSERT_TRUE(blockerAcross(*p.scene, *path, {configuration}, round == 0 ? 0.06 : 0.03, blocker));
        p.scene->addObstacle(blocker);
        const std::size_t before = p.planner->treeSize();
        const ReplanRequest request = makeRequest(*p.scene, cutPath(*p.scene, *path, 0.1));
        ASSERT_TRUE(request.obstructed());
        const ReplanResult result = p.planner->replan(request, workBudget(5000));
        ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "round " << round << ": " << toString(result.status);
        EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
        EXPECT_GT(result.statistics.nodesReused, 1u) << "round " << round << ": more than the root is reused";
        EXPECT_LT(result.statistics.nodesRemoved, before) << "round " << round;
        EXPECT_EQ(p.planner->treeSize(), before - result.statistics.nodesRemoved + result.statistics.nodesAdded);
        // Without shortcutting the path is the branch, so the reused nodes are among its states.
        EXPECT_LE(result.statistics.nodesReused, result.path->getStateCount());
        path = result.path;
    }
    EXPECT_EQ(p.planner->numReplans(), 2u);
}

// Invalidation removes exactly the subtrees under the edges the new obstacle makes invalid (every edge
// re-checked), and nothing else.
TEST(DRRT, InvalidationRemovesExactlyTheSubtreesUnderInvalidEdges)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto p = makeProblem(dim, {});
        p.planner->setRecheckAll(true);
        p.planner->setSimplify(false);
        p.planner->setRange(0.05);  // short edges: a larger tree
        ASSERT_EQ(p.planner->solve(workBudget(5000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto path = solutionPath(p.pdef);
        ASSERT_TRUE(path);
        const Tree before = treeOf(*p.scene, *p.planner);
        ASSERT_TRUE(wellFormed(before));
        ASSERT_GT(before.values.size(), 50u);

        const std::vector<double> configuration = pointAlong(*p.scene, *path, 0.1);
        Obstacle blocker;
        ASSERT_TRUE(blockerAcross(*p.scene, *path, {configuration}, 0.12, blocker));
        p.scene->addObstacle(blocker);

        // The expected removals, by the planner's own checks on the new scene.
        const ob::SpaceInformationPtr &si = p.scene->getSpaceInformation();
        std::vector<unsigned int> stack;
        for (unsigned int v = 0; v < before.values.size(); ++v)
        {
            ob::State *child = p.scene->allocState(before.values[v]);
            bool valid = si->isValid(child);
            if (valid && before.parent[v] >= 0)
            {
                ob::State *parent = p.scene->allocState(before.values[static_cast<std::size_t>(before.parent[v])]);
                valid = si->checkMotion(child, parent);
                si->freeState(parent);
            }
            si->freeState(child);
            if (!valid)
                stack.push_back(v);
        }
        ASSERT_FALSE(stack.empty()) << "dim " << dim << ": the obstacle cuts the tree";
        std::set<unsigned int> expected;
        while (!stack.empty())
        {
            const unsigned int v = stack.back();
            stack.pop_back();
            if (expected.insert(v).second)
                stack.insert(stack.end(), before.children[v].begin(), before.children[v].end());
        }
        ASSERT_LT(expected.size(), before.values.size());
        std::set<std::vector<double>> kept;
        for (unsigned int v = 0; v < before.values.size(); ++v)
            if (expected.count(v) == 0)
                kept.insert(before.values[v]);

        const ReplanResult result =
            p.planner->replan(makeRequest(*p.scene, cutPath(*p.scene, *path, 0.1)), workBudget(5000));
        ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "dim " << dim << ": " << toString(result.status);
        EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
        EXPECT_EQ(result.statistics.nodesRemoved, expected.size()) << "dim " << dim;

        const Tree after = treeOf(*p.scene, *p.planner);
        EXPECT_TRUE(wellFormed(after));
        std::set<std::vector<double>> survivors;
        const std::set<std::vector<double>> old = valueSet(before);
        for (const auto &v : after.values)
            if (old.count(v) != 0)
                survivors.insert(v);
        EXPECT_EQ(survivors, kept) << "dim " << dim;
        EXPECT_EQ(after.values.size(), before.values.size() - expected.size() + result.statistics.nodesAdded);
    }
}

// With the default, local re-check, nothing but invalid subtrees goes either, and the path is valid even though
// some stale edges far from the obstruction may stay in the tree until a branch through them is verified.
TEST(DRRT, LocalRecheckRemovesOnlyInvalidSubtrees)
{
    auto p = makeProblem(2, standardObstacles(2));
    p.planner->setRecheckRadius(0.0);
    ASSERT_EQ(p.planner->solve(workBudget(5000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(p.pdef);
    ASSERT_TRUE(path);
    const Tree before = treeOf(*p.scene, *p.planner);

    // A blocker on the path and a wall somewhere else, which the request does not show.
    const std::vector<double> configuration = pointAlong(*p.scene, *path, 0.1);
    Obstacle blocker;
    ASSERT_TRUE(blockerAcross(*p.scene, *path, {configuration}, 0.06, blocker));
    ObstacleSet obstacles = p.scene->getObstacles();
    obstacles.push_back(blocker);
    obstacles.push_back(Obstacle::box({0.5, 0.95, 0.5}, {0.3, 0.04, 0.3}));
    p.scene->setObstacles(obstacles);

    const ob::SpaceInformationPtr &si = p.scene->getSpaceInformation();
    std::set<unsigned int> invalidSubtrees;
    std::vector<unsigned int> stack;
    for (unsigned int v = 0; v < before.values.size(); ++v)
    {
        ob::State *child = p.scene->allocState(before.values[v]);
        bool valid = si->isValid(child);
        if (valid && before.parent[v] >= 0)
        {
            ob::State *parent = p.scene->allocState(before.values[static_cast<std::size_t>(before.parent[v])]);
            valid = si->checkMotion(child, parent);
            si->freeState(parent);
        }
        si->freeState(child);
        if (!valid)
            stack.push_back(v);
    }
    while (!stack.empty())
    {
        const unsigned int v = stack.back();
        stack.pop_back();
        if (invalidSubtrees.insert(v).second)
            stack.insert(stack.end(), before.children[v].begin(), before.children[v].end());
    }

    const ReplanResult result =
        p.planner->replan(makeRequest(*p.scene, cutPath(*p.scene, *path, 0.1)), workBudget(5000));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << toString(result.status);
    EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
    EXPECT_TRUE(fineResolutionFree(*p.scene, *result.path));
    EXPECT_GT(result.statistics.nodesRemoved, 0u);

    // Every old node that went was under an invalid edge.
    const std::set<std::vector<double>> now = valueSet(treeOf(*p.scene, *p.planner));
    for (unsigned int v = 0; v < before.values.size(); ++v)
    {
        EXPECT_TRUE(now.count(before.values[v]) == 1 || invalidSubtrees.count(v) == 1)
            << "vertex " << v << " was removed but its branch is valid";
    }
}

// Seeded obstacle insertions and removals (spheres and boxes, on the path and off it), replanning whenever the
// path ahead is obstructed: no crash, every path valid at a fine resolution, the tree well formed, paths keep
// coming. Anytime DRRT replans at every step.
TEST(DRRT, FuzzInsertionsAndRemovals)
{
#ifdef NDEBUG
    constexpr int STEPS = 60;
#else
    constexpr int STEPS = 20;
#endif
    constexpr double STEP = 0.04;
    for (bool anytime : {false, true})
        for (unsigned int dim : {2u, 3u})
        {
            auto p = anytime ? makeProblem<AnytimeDRRT>(dim, standardObstacles(dim)) :
                               makeProblem<DRRT>(dim, standardObstacles(dim));
            const std::string label = std::string(anytime ? "AnytimeDRRT" : "DRRT") + " dim " + std::to_string(dim);
            ASSERT_EQ(p.planner->solve(workBudget(5000)), ob::PlannerStatus::EXACT_SOLUTION) << label;
            auto current = solutionPath(p.pdef);
            ASSERT_TRUE(current);
            const ObstacleSet fixed = p.scene->getObstacles();
            ObstacleSet moving;
            std::mt19937 gen(7 + dim + (anytime ? 100 : 0));
            std::uniform_real_distribution<double> unit(0.0, 1.0);
            int newPaths = 0;
            int obstructed = 0;
            for (int step = 0; step < STEPS; ++step)
            {
                const std::vector<double> here = p.scene->values(current->getState(0));
                const std::vector<double> ahead = pointAlong(*p.scene, *current, STEP);
                const unsigned int op = gen() % 4;
                if (op < 3 && moving.size() < 5)
                {
                    for (int attempt = 0; attempt < 30; ++attempt)
                    {
                        // Half of the insertions go across the current path.
                        std::vector<double> c(3, 0.0);
                        if (op == 0 && current->length() > 0.3)
                            c = pointAlong(*p.scene, *current, (0.3 + 0.5 * unit(gen)) * current->length());
                        else
                            for (unsigned int i = 0; i < dim; ++i)
                                c[i] = 0.1 + 0.8 * unit(gen);
                        c.resize(3, 0.0);
                        const Obstacle o =
                            gen() % 3 == 0 ?
                                Obstacle::box(
                                    {c[0], c[1], dim == 3 ? c[2] : 0.0},
                                    {0.02 + 0.06 * unit(gen), 0.02 + 0.06 * unit(gen), 0.02 + 0.06 * unit(gen)}) :
                                Obstacle::sphere({c[0], c[1], dim == 3 ? c[2] : 0.0}, 0.03 + 0.07 * unit(gen));
                        bool clear = true;
                        for (const auto &point : {here, ahead, standardStart(dim), standardGoal(dim)})
                            clear = clear && o.distance(point.data(), dim) > PointScene::MARGIN + 0.03;
                        if (clear)
                        {
                            moving.push_back(o);
                            break;
                        }
                    }
                }
                else if (!moving.empty())
                    moving.erase(moving.begin() + static_cast<long>(gen() % moving.size()));
                ObstacleSet all = fixed;
                all.insert(all.end(), moving.begin(), moving.end());
                p.scene->setObstacles(all);

                std::shared_ptr<og::PathGeometric> cut;
                if (current->length() < 2.0 * STEP)
                    cut = makePath(*p.scene, {standardStart(dim), standardGoal(dim)});  // at the goal: start over
                else
                {
                    ob::State *a = p.scene->allocState(here);
                    ob::State *b = p.scene->allocState(ahead);
                    const bool canMove = p.scene->getSpaceInformation()->checkMotion(a, b);
                    p.scene->getSpaceInformation()->freeState(a);
                    p.scene->getSpaceInformation()->freeState(b);
                    cut = cutPath(*p.scene, *current, canMove ? STEP : 0.0);
                }
                const ReplanRequest request = makeRequest(*p.scene, cut);
                if (request.obstructed())
                    ++obstructed;
                if (!anytime && !request.obstructed())
                {
                    current = cut;
                    continue;
                }
                const std::vector<double> configuration = p.scene->values(request.configuration());
                const ReplanResult result = p.planner->replan(request, workBudget(anytime ? 1500 : 5000));
                ASSERT_TRUE(wellFormed(treeOf(*p.scene, *p.planner))) << label << " step " << step;
                if (result.status == ReplanStatus::NEW_PATH)
                {
                    ASSERT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()))
                        << label << " step " << step;
                    ASSERT_TRUE(fineResolutionFree(*p.scene, *result.path)) << label << " step " << step;
                    if (!request.obstructed())
                    {
                        EXPECT_LT(result.path->length(), request.cost()) << label << " step " << step;
                    }
                    current = result.path;
                    ++newPaths;
                }
                else
                {
                    EXPECT_FALSE(result.status == ReplanStatus::KEPT_PATH && request.obstructed())
                        << label << " step " << step;
                    current = cut;
                }
            }
            EXPECT_GE(obstructed, 5) << label << ": the fuzz obstructs the path";
            EXPECT_GE(newPaths, obstructed * 8 / 10) << label;
        }
}

// Repeated obstructions over fixed seeds: each of three successive replans finds a path in at least 90 % of
// the cases.
TEST(DRRT, SuccessRateOfSuccessiveReplans)
{
#ifdef NDEBUG
    constexpr int TRIALS = 12;
#else
    constexpr int TRIALS = 4;
#endif
    for (bool anytime : {false, true})
    {
        // Anytime DRRT spends its whole budget improving: a smaller one.
        const unsigned int budget = anytime ? 2500 : 5000;
        int attempted = 0;
        int succeeded = 0;
        for (int trial = 0; trial < TRIALS; ++trial)
        {
            const unsigned int dim = trial % 2 == 0 ? 2 : 3;
            std::mt19937 gen(static_cast<std::mt19937::result_type>(500 + trial));
            auto p = anytime ? makeProblem<AnytimeDRRT>(dim, randomObstacles(dim, gen)) :
                               makeProblem<DRRT>(dim, randomObstacles(dim, gen));
            if (p.planner->solve(workBudget(budget)) != ob::PlannerStatus::EXACT_SOLUTION)
                continue;
            auto path = solutionPath(p.pdef);
            for (int round = 0; round < 3 && path; ++round)
            {
                const std::vector<double> configuration = pointAlong(*p.scene, *path, 0.08);
                Obstacle blocker;
                if (!blockerAcross(*p.scene, *path, {configuration, standardStart(dim)}, 0.07, blocker))
                    break;
                p.scene->addObstacle(blocker);
                ++attempted;
                const ReplanResult result =
                    p.planner->replan(makeRequest(*p.scene, cutPath(*p.scene, *path, 0.08)), workBudget(budget));
                if (result.status != ReplanStatus::NEW_PATH)
                    break;
                EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
                ++succeeded;
                path = result.path;
            }
        }
        EXPECT_GE(attempted, 2 * TRIALS) << (anytime ? "AnytimeDRRT" : "DRRT");
        EXPECT_GE(succeeded, static_cast<int>(0.9 * attempted))
            << (anytime ? "AnytimeDRRT" : "DRRT") << ": " << succeeded << "/" << attempted;
    }
}

// solve/clear/solve, clearQuery() keeping the tree for a new start, a new goal rooting a new tree, and the
// planner data of each.
TEST(DRRT, QueriesGoalsAndPlannerData)
{
    auto p = makeProblem(2, standardObstacles(2));
    ASSERT_EQ(p.planner->solve(workBudget(5000)), ob::PlannerStatus::EXACT_SOLUTION);
    const std::size_t grown = p.planner->treeSize();
    ASSERT_GT(grown, 1u);
    ob::PlannerData data(p.scene->getSpaceInformation());
    p.planner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), grown);
    EXPECT_EQ(data.numEdges(), grown - 1);
    ASSERT_EQ(data.numGoalVertices(), 1u);
    EXPECT_EQ(p.scene->values(data.getGoalVertex(0).getState()), standardGoal(2));
    ASSERT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(p.scene->values(data.getStartVertex(0).getState()), standardStart(2));
    EXPECT_EQ(data.properties["tree size INTEGER"], std::to_string(grown));

    checkQueriesAndGoals(*p.scene, *p.planner, p.pdef, grown, 5000);
}

// A goal of several states roots the tree at each valid one; paths end at one of them.
TEST(DRRT, SeveralGoalStates)
{
    checkSeveralGoalStates<DRRT>(5000);
}

// Misuse and dead ends: malformed requests throw, a free request is kept, a start at the goal gives the
// one-state path, an invalid goal fails.
TEST(DRRT, RequestsAndDeadEnds)
{
    auto p = makeProblem(2, standardObstacles(2));
    ReplanRequest request =
        makeRequest(*p.scene, makePath(*p.scene, {standardStart(2), {0.1, 0.05}, {0.9, 0.05}, standardGoal(2)}));
    ASSERT_FALSE(request.obstructed());
    EXPECT_EQ(p.planner->replan(request, workBudget(100)).status, ReplanStatus::KEPT_PATH);
    request.edgeCosts.push_back(1.0);
    EXPECT_THROW(p.planner->replan(request, workBudget(100)), ompl_replan::Exception);
    request.path.reset();
    EXPECT_THROW(p.planner->replan(request, workBudget(100)), ompl_replan::Exception);

    const ReplanRequest there = makeRequest(*p.scene, makePath(*p.scene, {standardGoal(2)}));
    const ReplanResult arrived = p.planner->replan(there, workBudget(100));
    ASSERT_EQ(arrived.status, ReplanStatus::NEW_PATH);
    EXPECT_EQ(arrived.path->getStateCount(), 1u);

    // The goal inside an obstacle: no root, FAILED (not a wait for the budget).
    ObstacleSet obstacles = standardObstacles(2);
    obstacles.push_back(Obstacle::sphere({0.9, 0.5, 0.0}, 0.05));
    p.scene->setObstacles(obstacles);
    const ReplanRequest blocked = makeRequest(*p.scene, makePath(*p.scene, {standardStart(2), standardGoal(2)}));
    ASSERT_TRUE(blocked.obstructed());
    EXPECT_EQ(p.planner->replan(blocked, workBudget(100000)).status, ReplanStatus::FAILED);
    p.pdef->clearSolutionPaths();
    p.planner->clear();
    EXPECT_EQ(p.planner->solve(workBudget(1000)), ob::PlannerStatus::INVALID_GOAL);
}

// ptc.terminate() from another thread stops a replan() that would otherwise run on (the goal is enclosed).
TEST(DRRT, TerminateFromAnotherThreadStopsReplan)
{
    for (bool anytime : {false, true})
    {
        auto p =
            anytime ? makeProblem<AnytimeDRRT>(2, standardObstacles(2)) : makeProblem<DRRT>(2, standardObstacles(2));
        ASSERT_EQ(p.planner->solve(workBudget(3000)), ob::PlannerStatus::EXACT_SOLUTION);
        ObstacleSet closed = standardObstacles(2);
        for (const Obstacle &wall : enclosure(standardGoal(2), 2))
            closed.push_back(wall);
        p.scene->setObstacles(closed);
        const ReplanRequest request = makeRequest(*p.scene, makePath(*p.scene, {standardStart(2), standardGoal(2)}));
        const ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
        std::thread stopper(
            [&ptc]
            {
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
                ptc.terminate();
            });
        const ReplanResult result = p.planner->replan(request, ptc);
        stopper.join();
        EXPECT_EQ(result.status, ReplanStatus::TIMEOUT) << toString(result.status);
    }
}

// ---- Anytime DRRT ----

// A free detour is improved (a shorter NEW_PATH); a free straight path cannot be and is kept at once.
TEST(AnytimeDRRT, ImprovesFreePathsAndKeepsOptimalOnes)
{
    auto p = makeProblem<AnytimeDRRT>(2, {});
    p.planner->setSimplify(false);  // the improvement comes from the tree alone
    ASSERT_EQ(p.planner->solve(workBudget(3000)), ob::PlannerStatus::EXACT_SOLUTION);

    const ReplanRequest straight = makeRequest(*p.scene, makePath(*p.scene, {{0.2, 0.5}, standardGoal(2)}));
    const ReplanResult kept = p.planner->replan(straight, workBudget(3000));
    EXPECT_EQ(kept.status, ReplanStatus::KEPT_PATH) << toString(kept.status);
    EXPECT_EQ(kept.statistics.iterations, 0u) << "nothing can be shorter than the straight line";

    const ReplanRequest detour =
        makeRequest(*p.scene, makePath(*p.scene, {{0.2, 0.5}, {0.3, 0.9}, {0.6, 0.1}, standardGoal(2)}));
    ASSERT_FALSE(detour.obstructed());
    const ReplanResult shorter = p.planner->replan(detour, workBudget(3000));
    ASSERT_EQ(shorter.status, ReplanStatus::NEW_PATH) << toString(shorter.status);
    EXPECT_LT(shorter.path->length(), (1.0 - p.planner->as<AnytimeDRRT>()->getCostImprovement()) * detour.cost());
    EXPECT_TRUE(validReplannedPath(*p.scene, shorter, {0.2, 0.5}, *p.pdef->getGoal()));
    EXPECT_EQ(p.planner->as<AnytimeDRRT>()->getBestCost(), shorter.path->length());
}

// Over fixed seeds, Anytime DRRT's solve() gives shorter paths than DRRT's with the same budget (no
// shortcutting for either), reports improving intermediate solutions, and shifts its selection bias.
TEST(AnytimeDRRT, SolveImprovesOnDRRT)
{
#ifdef NDEBUG
    constexpr int TRIALS = 8;
#else
    constexpr int TRIALS = 3;
#endif
    double drrtTotal = 0.0;
    double anytimeTotal = 0.0;
    int improvedRuns = 0;
    for (int trial = 0; trial < TRIALS; ++trial)
    {
        std::mt19937 gen(static_cast<std::mt19937::result_type>(900 + trial));
        const ObstacleSet obstacles = randomObstacles(2, gen);

        auto d = makeProblem<DRRT>(2, obstacles);
        d.planner->setSimplify(false);
        ASSERT_EQ(d.planner->solve(workBudget(4000)), ob::PlannerStatus::EXACT_SOLUTION) << trial;
        drrtTotal += solutionPath(d.pdef)->length();

        auto a = makeProblem<AnytimeDRRT>(2, obstacles);
        a.planner->setSimplify(false);
        std::vector<double> reported;
        a.pdef->setIntermediateSolutionCallback(
            [&reported](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost &cost)
            { reported.push_back(cost.value()); });
        ASSERT_EQ(a.planner->solve(workBudget(4000)), ob::PlannerStatus::EXACT_SOLUTION) << trial;
        auto path = solutionPath(a.pdef);
        ASSERT_TRUE(path);
        EXPECT_TRUE(a.scene->pathFree(*path));
        anytimeTotal += path->length();
        for (std::size_t i = 1; i < reported.size(); ++i)
            EXPECT_LT(reported[i], (1.0 - 0.1) * reported[i - 1] + 1e-12) << trial;
        if (!reported.empty())
        {
            ++improvedRuns;
            EXPECT_NEAR(reported.back(), path->length(), 1e-9) << trial;
            EXPECT_LT(a.planner->as<AnytimeDRRT>()->getCurrentDistanceBias(), 0.9) << trial;
        }
    }
    EXPECT_GE(improvedRuns, TRIALS / 2);
    EXPECT_LT(anytimeTotal, 0.9 * drrtTotal)
        << "mean lengths " << anytimeTotal / TRIALS << " vs " << drrtTotal / TRIALS;
}

// Replanning every period along a free but long path: the first call shortens it, the returned paths never get
// longer, and after an obstruction the repaired path reuses the tree.
TEST(AnytimeDRRT, ContinuousImprovementIsMonotone)
{
    auto p = makeProblem<AnytimeDRRT>(2, standardObstacles(2));
    auto *planner = p.planner->as<AnytimeDRRT>();
    ASSERT_EQ(planner->solve(workBudget(1000)), ob::PlannerStatus::EXACT_SOLUTION);
    std::shared_ptr<og::PathGeometric> current =
        makePath(*p.scene, {standardStart(2), {0.1, 0.95}, {0.9, 0.95}, standardGoal(2)});
    int newPaths = 0;
    for (int step = 0; step < 8; ++step)
    {
        auto cut = cutPath(*p.scene, *current, step == 0 ? 0.0 : 0.02);
        const ReplanRequest request = makeRequest(*p.scene, cut);
        ASSERT_FALSE(request.obstructed());
        const ReplanResult result = planner->replan(request, workBudget(1500));
        if (result.status == ReplanStatus::NEW_PATH)
        {
            EXPECT_TRUE(validReplannedPath(*p.scene, result, p.scene->values(cut->getState(0)), *p.pdef->getGoal()));
            EXPECT_LT(result.path->length(), request.cost());
            current = result.path;
            ++newPaths;
        }
        else
        {
            ASSERT_EQ(result.status, ReplanStatus::KEPT_PATH) << toString(result.status);
            EXPECT_EQ(step == 0, false) << "the detour is improved at once";
            current = cut;
        }
    }
    EXPECT_GE(newPaths, 1);
    EXPECT_LT(current->length(), 1.2);

    const std::vector<double> configuration = pointAlong(*p.scene, *current, 0.02);
    Obstacle blocker;
    ASSERT_TRUE(blockerAcross(*p.scene, *current, {configuration}, 0.05, blocker));
    p.scene->addObstacle(blocker);
    const ReplanResult repaired =
        planner->replan(makeRequest(*p.scene, cutPath(*p.scene, *current, 0.02)), workBudget(3000));
    ASSERT_EQ(repaired.status, ReplanStatus::NEW_PATH) << toString(repaired.status);
    EXPECT_TRUE(validReplannedPath(*p.scene, repaired, configuration, *p.pdef->getGoal()));
    EXPECT_GT(repaired.statistics.nodesReused, 0u);
}

// ---- other state spaces ----

namespace
{
/** A validity checker whose obstacle can be switched on from the test. */
struct SwitchableObstacle
{
    std::shared_ptr<std::atomic<bool>> on = std::make_shared<std::atomic<bool>>(false);
};

ReplanRequest requestFor(const ob::SpaceInformationPtr &si, const og::PathGeometric &path, std::size_t from)
{
    auto cut = std::make_shared<og::PathGeometric>(si);
    for (std::size_t i = from; i < path.getStateCount(); ++i)
        cut->append(path.getState(i));
    ReplanRequest request;
    for (std::size_t i = 0; i + 1 < cut->getStateCount(); ++i)
        request.edgeCosts.push_back(si->isValid(cut->getState(i)) &&
                                            si->checkMotion(cut->getState(i), cut->getState(i + 1)) ?
                                        si->distance(cut->getState(i), cut->getState(i + 1)) :
                                        std::numeric_limits<double>::infinity());
    request.path = cut;
    return request;
}

/** Solves, switches the obstacle on, and replans from the first state of the path whose edge ahead is blocked
    or from the start; every path must be valid. */
void solveAndReplan(const ob::SpaceInformationPtr &si, const ob::ProblemDefinitionPtr &pdef,
                    const std::shared_ptr<DRRT> &planner, SwitchableObstacle &obstacle, const std::string &label)
{
    planner->setProblemDefinition(pdef);
    ASSERT_EQ(planner->solve(workBudget(5000)), ob::PlannerStatus::EXACT_SOLUTION) << label;
    auto path = solutionPath(pdef);
    ASSERT_TRUE(path);
    path->interpolate();
    ASSERT_TRUE(path->check()) << label;
    obstacle.on->store(true);
    const ReplanRequest request = requestFor(si, *path, 0);
    ASSERT_TRUE(request.obstructed()) << label << ": the obstacle lies across the path";
    const ReplanResult result = planner->replan(request, workBudget(8000));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << label << ": " << toString(result.status);
    EXPECT_TRUE(si->getStateSpace()->equalStates(result.path->getState(0), path->getState(0))) << label;
    EXPECT_TRUE(pdef->getGoal()->isSatisfied(result.path->getState(result.path->getStateCount() - 1))) << label;
    og::PathGeometric fine(*result.path);
    fine.interpolate();
    EXPECT_TRUE(fine.check()) << label;
    for (std::size_t i = 0; i < fine.getStateCount(); ++i)
        ASSERT_TRUE(si->isValid(fine.getState(i))) << label;
}
}  // namespace

// A torus (SO(2) x SO(2), no informed sampler: rejection sampling) and SE(2) (the direct informed sampler):
// both replanners solve, replan around a new obstacle, and Anytime DRRT improves.
TEST(DRRT, OtherStateSpaces)
{
    for (bool anytime : {false, true})
    {
        // Torus: the band |a| < 0.4 of the first angle is crossed through passages of the second angle, near
        // b = +-pi/2 before the change and near b = pi after it; the band around a = pi is closed.
        {
            auto space = std::make_shared<ob::CompoundStateSpace>();
            space->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
            space->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
            auto si = std::make_shared<ob::SpaceInformation>(space);
            SwitchableObstacle obstacle;
            si->setStateValidityChecker(
                [on = obstacle.on](const ob::State *state)
                {
                    const auto *c = state->as<ob::CompoundState>();
                    const double a = c->as<ob::SO2StateSpace::StateType>(0)->value;
                    const double b = c->as<ob::SO2StateSpace::StateType>(1)->value;
                    if (std::abs(a) > M_PI - 0.4)
                        return false;
                    if (std::abs(a) >= 0.4)
                        return true;
                    if (on->load())
                        return std::abs(b) > M_PI - 0.3;
                    return std::abs(b - M_PI / 2) < 0.3 || std::abs(b + M_PI / 2) < 0.3;
                });
            si->setStateValidityCheckingResolution(0.002);
            si->setup();
            auto pdef = std::make_shared<ob::ProblemDefinition>(si);
            ob::ScopedState<ob::CompoundStateSpace> start(space), goal(space);
            start->as<ob::SO2StateSpace::StateType>(0)->value = -1.0;
            start->as<ob::SO2StateSpace::StateType>(1)->value = 0.0;
            goal->as<ob::SO2StateSpace::StateType>(0)->value = 1.0;
            goal->as<ob::SO2StateSpace::StateType>(1)->value = 0.0;
            pdef->setStartAndGoalStates(start, goal);
            std::shared_ptr<DRRT> planner = anytime ? std::make_shared<AnytimeDRRT>(si) : std::make_shared<DRRT>(si);
            solveAndReplan(si, pdef, planner, obstacle, std::string("torus ") + planner->getName());
        }
        // SE(2): a disc obstacle on the straight line appears.
        {
            auto space = std::make_shared<ob::SE2StateSpace>();
            ob::RealVectorBounds bounds(2);
            bounds.setLow(0.0);
            bounds.setHigh(1.0);
            space->setBounds(bounds);
            auto si = std::make_shared<ob::SpaceInformation>(space);
            SwitchableObstacle obstacle;
            si->setStateValidityChecker(
                [si_ = si.get(), on = obstacle.on](const ob::State *state)
                {
                    const auto *s = state->as<ob::SE2StateSpace::StateType>();
                    const double dx = s->getX() - 0.5;
                    const double dy = s->getY() - 0.5;
                    return si_->satisfiesBounds(state) && std::hypot(dx, dy) > 0.1 + (on->load() ? 0.15 : 0.0) &&
                           !(std::abs(s->getX() - 0.5) < 0.05 && s->getY() > 0.8);
                });
            si->setStateValidityCheckingResolution(0.005);
            si->setup();
            auto pdef = std::make_shared<ob::ProblemDefinition>(si);
            ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
            start->setXY(0.1, 0.5);
            start->setYaw(0.0);
            goal->setXY(0.9, 0.5);
            goal->setYaw(1.0);
            pdef->setStartAndGoalStates(start, goal);
            std::shared_ptr<DRRT> planner = anytime ? std::make_shared<AnytimeDRRT>(si) : std::make_shared<DRRT>(si);
            solveAndReplan(si, pdef, planner, obstacle, std::string("SE2 ") + planner->getName());
        }
    }
}
}  // namespace ompl_replan::test
