// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// DRRT*: the conformance suite, plus tests of tree reuse, local rewiring (the tree stays a tree with consistent
// costs), verification of returned paths, the detached forest, anytime improvement and other state spaces.
#include "GoalRootedTreeChecks.h"
#include "ReplannerConformance.h"

#include "ompl_replan/planners/DRRTstar.h"
#include "ompl_replan/planners/ReplannerRegistry.h"

#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <thread>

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

/** DRRTstar with a check of its internal tree. */
class InspectableDRRTstar : public DRRTstar
{
public:
    using DRRTstar::DRRTstar;

    /** Every node's parent chain ends at a goal root exactly when its cost is finite (else at a detached root);
        parent and child links agree; an attached node's cost is its parent's plus the edge length (1e-9). */
    ::testing::AssertionResult treeIsConsistent() const
    {
        const std::size_t n = motions_.size();
        if (treeSize() != n)
            return ::testing::AssertionFailure() << "treeSize() " << treeSize() << " for " << n << " nodes";
        if (nn_ && nn_->size() != n)
            return ::testing::AssertionFailure() << "the nearest-neighbour structure holds " << nn_->size() << " of "
                                                 << n << " nodes";
        std::size_t goalRoots = 0;
        for (std::size_t i = 0; i < n; ++i)
        {
            const Motion *m = motions_[i].get();
            if (m->index != i)
                return ::testing::AssertionFailure() << "node " << i << " has index " << m->index;
            for (const Motion *child : m->children)
                if (child->parent != m)
                    return ::testing::AssertionFailure() << "node " << i << " lists a child of another node";
            if (m->parent != nullptr)
            {
                const auto &siblings = m->parent->children;
                if (std::count(siblings.begin(), siblings.end(), m) != 1)
                    return ::testing::AssertionFailure() << "node " << i << " is not once among its parent's children";
                if (m->goalRoot)
                    return ::testing::AssertionFailure() << "goal root " << i << " has a parent";
            }
            const Motion *top = m;
            std::size_t steps = 0;
            while (top->parent != nullptr && steps <= n)
            {
                top = top->parent;
                ++steps;
            }
            if (steps > n)
                return ::testing::AssertionFailure() << "node " << i << " is on a cycle";
            const bool attached = top->goalRoot;
            if (attached != (m->cost < INF))
                return ::testing::AssertionFailure() << "node " << i << ": chain to a goal root " << attached
                                                     << ", cost " << m->cost;
            if (m->goalRoot)
            {
                ++goalRoots;
                if (m->cost != 0.0)
                    return ::testing::AssertionFailure() << "goal root " << i << " has cost " << m->cost;
            }
            else if (m->parent != nullptr)
            {
                const double d = si_->distance(m->state, m->parent->state);
                if (std::abs(m->incCost - d) > 1e-12)
                    return ::testing::AssertionFailure() << "node " << i << ": edge cost " << m->incCost
                                                         << ", length " << d;
                if (attached && std::abs(m->cost - (m->parent->cost + d)) > 1e-9)
                    return ::testing::AssertionFailure() << "node " << i << ": cost " << m->cost << ", parent "
                                                         << m->parent->cost << " + edge " << d;
            }
        }
        if (goalRoots != roots_.size())
            return ::testing::AssertionFailure() << goalRoots << " goal roots, " << roots_.size() << " listed";
        return ::testing::AssertionSuccess();
    }

    std::size_t detachedCount() const
    {
        return static_cast<std::size_t>(std::count_if(motions_.begin(), motions_.end(),
                                                      [](const auto &m) { return !(m->cost < INF); }));
    }

    /** Whether a node at exactly these coordinates is in the tree and attached. */
    bool attachedAt(const ob::State *state) const
    {
        for (const auto &m : motions_)
            if (si_->distance(m->state, state) == 0.0)
                return m->cost < INF;
        return false;
    }
};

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

std::size_t detachedVertices(const PointScene &scene, const planners::Replanner &replanner)
{
    ob::PlannerData data(scene.getSpaceInformation());
    replanner.getPlannerData(data);
    std::size_t detached = 0;
    for (unsigned int v = 0; v < data.numVertices(); ++v)
        if (data.getVertex(v).getTag() == DRRTstar::DETACHED_VERTEX_TAG)
            ++detached;
    return detached;
}
}  // namespace

TEST(DRRTstar, ParametersAndRegistry)
{
    PointScene scene(2);
    DRRTstar planner(scene.getSpaceInformation());
    EXPECT_EQ(planner.getName(), "DRRTstar");
    EXPECT_EQ(planner.getTrigger(), ReplanTrigger::ON_OBSTRUCTION);
    for (const char *name : {"range", "goal_bias", "rewire_factor", "use_k_nearest", "local_bias", "local_radius",
                             "recheck_radius", "improvement_iterations", "simplify", "keep_detached", "continuous"})
        EXPECT_TRUE(planner.params().hasParam(name)) << name;
    EXPECT_EQ(planner.getGoalBias(), 0.05);
    EXPECT_EQ(planner.getRewireFactor(), 1.1);
    EXPECT_TRUE(planner.getKNearest());
    EXPECT_EQ(planner.getLocalBias(), 0.5);
    EXPECT_EQ(planner.getLocalRadius(), 1.0);
    EXPECT_EQ(planner.getRecheckRadius(), 1.0);
    EXPECT_EQ(planner.getImprovementIterations(), 0u);
    EXPECT_FALSE(planner.getSimplify());
    EXPECT_TRUE(planner.getKeepDetached());
    EXPECT_FALSE(planner.getContinuous());
    EXPECT_TRUE(planner.getSpecs().optimizingPaths);
    EXPECT_TRUE(planner.getSpecs().canReportIntermediateSolutions);
    EXPECT_FALSE(planner.getSpecs().approximateSolutions);
    EXPECT_EQ(planner.getSpecs().recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);

    ASSERT_TRUE(planner.params().setParam("range", "0.15"));
    EXPECT_EQ(planner.getRange(), 0.15);
    ASSERT_TRUE(planner.params().setParam("use_k_nearest", "0"));
    EXPECT_FALSE(planner.getKNearest());
    ASSERT_TRUE(planner.params().setParam("rewire_factor", "1.5"));
    EXPECT_EQ(planner.getRewireFactor(), 1.5);
    ASSERT_TRUE(planner.params().setParam("improvement_iterations", "25"));
    EXPECT_EQ(planner.getImprovementIterations(), 25u);
    ASSERT_TRUE(planner.params().setParam("continuous", "1"));
    EXPECT_EQ(planner.getTrigger(), ReplanTrigger::CONTINUOUS);
    EXPECT_THROW(planner.setRange(-1.0), ompl_replan::Exception);
    EXPECT_THROW(planner.setGoalBias(1.5), ompl_replan::Exception);
    EXPECT_THROW(planner.setRewireFactor(0.0), ompl_replan::Exception);
    EXPECT_THROW(planner.setLocalBias(-0.1), ompl_replan::Exception);
    EXPECT_THROW(planner.setLocalRadius(-1.0), ompl_replan::Exception);
    EXPECT_THROW(planner.setRecheckRadius(-0.1), ompl_replan::Exception);
    planner.setup();
    EXPECT_EQ(planner.getRange(), 0.15) << "a range that was set is kept by setup()";

    ReplannerPtr replanner = planners::allocateReplanner("DRRTstar", scene.getSpaceInformation());
    ASSERT_TRUE(replanner);
    EXPECT_EQ(replanner->getName(), "DRRTstar");
    EXPECT_TRUE(std::dynamic_pointer_cast<DRRTstar>(replanner));
}

// The tree survives replanning: after a first obstruction and a second, small one, the second replan returns a
// branch with nodes from before, the node counts add up and the tree stays consistent.
TEST(DRRTstar, SecondReplanReusesTheTree)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto p = makeProblem(dim, standardObstacles(dim));
        ASSERT_EQ(p.planner->solve(workBudget(2500)), ob::PlannerStatus::EXACT_SOLUTION);
        ASSERT_TRUE(p.planner->treeIsConsistent());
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
            const ReplanResult result = p.planner->replan(request, workBudget(2500));
            ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "round " << round << ": " << toString(result.status);
            EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
            EXPECT_TRUE(fineResolutionFree(*p.scene, *result.path));
            EXPECT_TRUE(p.planner->treeIsConsistent()) << "dim " << dim << " round " << round;
            EXPECT_GT(result.statistics.nodesReused, 1u) << "round " << round << ": more than the root is reused";
            EXPECT_LT(result.statistics.nodesRemoved, before / 10) << "round " << round << ": the tree is kept";
            EXPECT_GT(result.statistics.iterations, 0u);
            EXPECT_EQ(p.planner->treeSize(), before - result.statistics.nodesRemoved + result.statistics.nodesAdded);
            EXPECT_NEAR(p.planner->getBestCost(), result.path->length(), 1e-9);
            path = result.path;
        }
        EXPECT_EQ(p.planner->numReplans(), 2u);
    }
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
        ASSERT_EQ(p.planner->solve(workBudget(dim == 2 ? 3000 : 4000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto path = solutionPath(p.pdef);
        ASSERT_TRUE(path);
        ASSERT_GT(path->getStateCount(), 10u) << "the solution is a branch of short edges";
        const std::size_t before = p.planner->treeSize();

        const std::vector<double> configuration = pointAlong(*p.scene, *path, 0.05);
        Obstacle blocker;
        ASSERT_TRUE(blockerAcross(*p.scene, *path, {configuration}, 0.05, blocker));
        p.scene->addObstacle(blocker);
        const ReplanRequest request = makeRequest(*p.scene, cutPath(*p.scene, *path, 0.05));
        ASSERT_TRUE(request.obstructed());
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

// Seeded obstacle insertions and removals (spheres and boxes, on the path and off it), replanning whenever the
// path ahead is obstructed: no crash, every path valid at a fine resolution, the tree consistent after every
// call, paths keep coming. Both with the detached forest kept and dropped.
TEST(DRRTstar, FuzzInsertionsAndRemovals)
{
#ifdef NDEBUG
    constexpr int STEPS = 50;
#else
    constexpr int STEPS = 16;
#endif
    constexpr double STEP = 0.04;
    for (bool keep : {true, false})
        for (unsigned int dim : {2u, 3u})
        {
            auto p = makeProblem(dim, standardObstacles(dim));
            p.planner->setKeepDetached(keep);
            const std::string label = std::string(keep ? "kept" : "dropped") + " dim " + std::to_string(dim);
            ASSERT_EQ(p.planner->solve(workBudget(2000)), ob::PlannerStatus::EXACT_SOLUTION) << label;
            auto current = solutionPath(p.pdef);
            ASSERT_TRUE(current);
            const ObstacleSet fixed = p.scene->getObstacles();
            ObstacleSet moving;
            std::mt19937 gen(17 + dim + (keep ? 0 : 100));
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
                if (!request.obstructed())
                {
                    current = cut;
                    continue;
                }
                ++obstructed;
                const std::vector<double> configuration = p.scene->values(request.configuration());
                const ReplanResult result = p.planner->replan(request, workBudget(3000));
                ASSERT_TRUE(p.planner->treeIsConsistent()) << label << " step " << step;
                if (!keep)
                {
                    EXPECT_EQ(p.planner->detachedCount(), 0u) << label << " step " << step;
                }
                if (result.status == ReplanStatus::NEW_PATH)
                {
                    ASSERT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()))
                        << label << " step " << step;
                    ASSERT_TRUE(fineResolutionFree(*p.scene, *result.path)) << label << " step " << step;
                    current = result.path;
                    ++newPaths;
                }
                else
                {
                    EXPECT_NE(result.status, ReplanStatus::KEPT_PATH) << label << " step " << step;
                    current = cut;
                }
            }
            EXPECT_GE(obstructed, 3) << label << ": the fuzz obstructs the path";
            EXPECT_GE(newPaths, obstructed * 8 / 10) << label << ": " << newPaths << " of " << obstructed;
        }
}

// Repeated obstructions over fixed seeds: each of three successive replans finds a path in at least 90 % of the
// cases.
TEST(DRRTstar, SuccessRateOfSuccessiveReplans)
{
#ifdef NDEBUG
    constexpr int TRIALS = 12;
#else
    constexpr int TRIALS = 4;
#endif
    int attempted = 0;
    int succeeded = 0;
    for (int trial = 0; trial < TRIALS; ++trial)
    {
        const unsigned int dim = trial % 2 == 0 ? 2 : 3;
        std::mt19937 gen(static_cast<std::mt19937::result_type>(500 + trial));
        auto p = makeProblem(dim, randomObstacles(dim, gen));
        if (p.planner->solve(workBudget(2000)) != ob::PlannerStatus::EXACT_SOLUTION)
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
                p.planner->replan(makeRequest(*p.scene, cutPath(*p.scene, *path, 0.08)), workBudget(2000));
            if (result.status != ReplanStatus::NEW_PATH)
                break;
            EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
            ++succeeded;
            path = result.path;
        }
    }
    EXPECT_GE(attempted, 2 * TRIALS);
    EXPECT_GE(succeeded, static_cast<int>(0.9 * attempted)) << succeeded << "/" << attempted;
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

// solve/clear/solve, clearQuery() keeping the tree for a new start, a new goal rooting a new tree, and the planner
// data of each.
TEST(DRRTstar, QueriesGoalsAndPlannerData)
{
    auto p = makeProblem(2, standardObstacles(2));
    ASSERT_EQ(p.planner->solve(workBudget(1500)), ob::PlannerStatus::EXACT_SOLUTION);
    const std::size_t grown = p.planner->treeSize();
    ASSERT_GT(grown, 1u);
    ob::PlannerData data(p.scene->getSpaceInformation());
    p.planner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), grown);
    EXPECT_EQ(std::to_string(detachedVertices(*p.scene, *p.planner)), data.properties["detached nodes INTEGER"]);
    ASSERT_EQ(data.numGoalVertices(), 1u);
    EXPECT_EQ(p.scene->values(data.getGoalVertex(0).getState()), standardGoal(2));
    ASSERT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(p.scene->values(data.getStartVertex(0).getState()), standardStart(2));
    EXPECT_EQ(data.properties["tree size INTEGER"], std::to_string(grown));
    for (unsigned int v = 0; v < data.numVertices(); ++v)
    {
        std::vector<unsigned int> out;
        data.getEdges(v, out);
        ASSERT_LE(out.size(), 1u) << "a forest: one parent at most";
        if (out.empty())
        {
            EXPECT_TRUE(data.isGoalVertex(v) || data.getVertex(v).getTag() == DRRTstar::DETACHED_VERTEX_TAG) << v;
        }
        for (unsigned int w : out)
        {
            ob::Cost weight;
            ASSERT_TRUE(data.getEdgeWeight(v, w, &weight));
            EXPECT_NEAR(weight.value(),
                        p.scene->getSpaceInformation()->distance(data.getVertex(v).getState(),
                                                                 data.getVertex(w).getState()),
                        1e-12);
        }
    }

    checkQueriesAndGoals(*p.scene, *p.planner, p.pdef, grown, 1500);
}

// A goal of several states roots the tree at each valid one; paths end at one of them.
TEST(DRRTstar, SeveralGoalStates)
{
    checkSeveralGoalStates<InspectableDRRTstar>(1500, [](InspectableDRRTstar &planner)
                                                { EXPECT_TRUE(planner.treeIsConsistent()); });
}

// Misuse and dead ends: malformed requests throw, a free request is kept, a configuration at the goal gives the
// one-state path, a goal inside an obstacle fails without waiting for the budget.
TEST(DRRTstar, RequestsAndDeadEnds)
{
    auto p = makeProblem(2, standardObstacles(2));
    ReplanRequest request = makeRequest(*p.scene, makePath(*p.scene, {standardStart(2), {0.1, 0.95}, {0.9, 0.95}, standardGoal(2)}));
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
TEST(DRRTstar, TerminateFromAnotherThreadStopsReplan)
{
    auto p = makeProblem(2, standardObstacles(2));
    ASSERT_EQ(p.planner->solve(workBudget(1500)), ob::PlannerStatus::EXACT_SOLUTION);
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
    EXPECT_TRUE(p.planner->treeIsConsistent());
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

// ---- other state spaces ----

namespace
{
ReplanRequest requestFor(const ob::SpaceInformationPtr &si, const og::PathGeometric &path)
{
    auto cut = std::make_shared<og::PathGeometric>(path);
    ReplanRequest request;
    for (std::size_t i = 0; i + 1 < cut->getStateCount(); ++i)
        request.edgeCosts.push_back(si->isValid(cut->getState(i)) &&
                                            si->checkMotion(cut->getState(i), cut->getState(i + 1)) ?
                                        si->distance(cut->getState(i), cut->getState(i + 1)) :
                                        INF);
    request.path = cut;
    return request;
}

/** Solves, switches the obstacle on, and replans from the start; every path must be valid. */
void solveAndReplan(const ob::SpaceInformationPtr &si, const ob::ProblemDefinitionPtr &pdef,
                    const std::shared_ptr<std::atomic<bool>> &obstacle, const std::string &label)
{
    auto planner = std::make_shared<InspectableDRRTstar>(si);
    planner->setProblemDefinition(pdef);
    ASSERT_EQ(planner->solve(workBudget(3000)), ob::PlannerStatus::EXACT_SOLUTION) << label;
    auto path = solutionPath(pdef);
    ASSERT_TRUE(path);
    path->interpolate();
    ASSERT_TRUE(path->check()) << label;
    obstacle->store(true);
    const ReplanRequest request = requestFor(si, *path);
    ASSERT_TRUE(request.obstructed()) << label << ": the obstacle lies across the path";
    const ReplanResult result = planner->replan(request, workBudget(5000));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << label << ": " << toString(result.status);
    EXPECT_TRUE(si->getStateSpace()->equalStates(result.path->getState(0), path->getState(0))) << label;
    EXPECT_TRUE(pdef->getGoal()->isSatisfied(result.path->getState(result.path->getStateCount() - 1))) << label;
    og::PathGeometric fine(*result.path);
    fine.interpolate();
    EXPECT_TRUE(fine.check()) << label;
    EXPECT_TRUE(planner->treeIsConsistent()) << label;
    EXPECT_GT(result.statistics.nodesReused, 1u) << label;
}
}  // namespace

// A torus (SO(2) x SO(2): no informed sampler, rejection sampling, wrap-around distances) and SE(2) (the direct
// informed sampler): DRRT* solves and replans around a new obstacle.
TEST(DRRTstar, OtherStateSpaces)
{
    // Torus: the band |a| < 0.4 of the first angle is crossed through passages of the second angle, near
    // b = +-pi/2 before the change and near b = pi after it; the band around a = pi is closed.
    {
        auto space = std::make_shared<ob::CompoundStateSpace>();
        space->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
        space->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
        auto si = std::make_shared<ob::SpaceInformation>(space);
        auto on = std::make_shared<std::atomic<bool>>(false);
        si->setStateValidityChecker(
            [on](const ob::State *state)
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
        solveAndReplan(si, pdef, on, "torus");
    }
    // SE(2): a disc obstacle on the straight line grows.
    {
        auto space = std::make_shared<ob::SE2StateSpace>();
        ob::RealVectorBounds bounds(2);
        bounds.setLow(0.0);
        bounds.setHigh(1.0);
        space->setBounds(bounds);
        auto si = std::make_shared<ob::SpaceInformation>(space);
        auto on = std::make_shared<std::atomic<bool>>(false);
        si->setStateValidityChecker(
            [si_ = si.get(), on](const ob::State *state)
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
        solveAndReplan(si, pdef, on, "SE2");
    }
}
}  // namespace ompl_replan::test
