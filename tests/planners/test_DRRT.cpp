// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// DRRT and Anytime DRRT: the conformance suite, plus what only they do: exact and local invalidation, anytime
// improvement (the tests shared with DRRT* are in test_GoalRootedTree.cpp).
#include "GoalRootedTreeChecks.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include "ompl_replan/planners/AnytimeDRRT.h"
#include "ompl_replan/planners/DRRT.h"
#include "ompl_replan/planners/ReplannerRegistry.h"

#include <random>
#include <set>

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
    static constexpr bool REPORTS_PATHS = true;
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
    static constexpr bool REPORTS_PATHS = true;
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
    static constexpr bool REPORTS_PATHS = true;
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

// DRRT's own parameters and defaults (the shared ones: test_GoalRootedTree.cpp), and Anytime DRRT's.
TEST(DRRT, ParametersAndRegistry)
{
    PointScene scene(2);
    DRRT drrt(scene.getSpaceInformation());
    EXPECT_EQ(drrt.getTrigger(), ReplanTrigger::ON_OBSTRUCTION);
    EXPECT_TRUE(drrt.params().hasParam("recheck_all"));
    EXPECT_TRUE(drrt.getSimplify());
    EXPECT_FALSE(drrt.getRecheckAll());
    EXPECT_EQ(drrt.getRecheckRadius(), 0.5);
    ASSERT_TRUE(drrt.params().setParam("recheck_all", "1"));
    EXPECT_TRUE(drrt.getRecheckAll());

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
    p.planner->setSimplify(false);  // the path is a branch: the blocker across it cuts the tree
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
        // The first report is the first path (before any improvement round), each later one an improvement.
        if (reported.size() > 1)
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
}  // namespace ompl_replan::test
