// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The goal-rooted tree replanners (DRRT, Anytime DRRT, DRRT*) on the same tests: shared parameters, tree reuse,
// seeded obstacle fuzzing, results independent of heap addresses, success rates, queries and goals, requests and dead
// ends, termination from another thread. What only one of them does is tested in test_DRRT.cpp and test_DRRTstar.cpp.
#include "ChildProcess.h"
#include "GoalRootedTreeChecks.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include "ompl_replan/planners/AnytimeDRRT.h"
#include "ompl_replan/planners/DRRT.h"
#include "ompl_replan/planners/DRRTstar.h"
#include "ompl_replan/planners/ReplannerRegistry.h"

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using ompl_replan::planners::ReplannerPtr;
using ompl_replan::planners::ReplanRequest;
using ompl_replan::planners::ReplanResult;
using ompl_replan::planners::ReplanStatus;

namespace ompl_replan::test
{
namespace
{
#ifdef NDEBUG
constexpr bool RELEASE = true;
#else
constexpr bool RELEASE = false;
#endif

/** The budgets and checks of each replanner (those its own tests used before they were shared). */
struct DRRTTree
{
    using Planner = planners::DRRT;
    static constexpr const char *NAME = "DRRT";
    /** Improves free paths (ReplanTrigger::CONTINUOUS). */
    static constexpr bool CONTINUOUS = false;
    static constexpr unsigned int SOLVE_BUDGET = 5000;
    static constexpr unsigned int TERMINATE_SOLVE_BUDGET = 3000;
    static constexpr unsigned int SUCCESS_BUDGET = 5000;
    static constexpr unsigned int REUSE_BUDGET = 5000;
    static constexpr unsigned int REUSE_MAX_DIM = 2;
    /** The range in the reuse test (0: the default). */
    static constexpr double REUSE_RANGE = 0.1;
    static constexpr unsigned int FUZZ_SOLVE_BUDGET = 5000;
    static constexpr unsigned int FUZZ_REPLAN_BUDGET = 5000;
    static constexpr int FUZZ_STEPS = RELEASE ? 60 : 20;
    static constexpr int FUZZ_MIN_OBSTRUCTED = 5;
    static constexpr unsigned int FUZZ_SEED = 7;
    static constexpr int FUZZ_VARIANTS = 1;
    /** Seeded sequences of the heap test (per variant). */
    static constexpr unsigned int HEAP_SEQUENCES = 3;
    static constexpr unsigned int SPACES_SOLVE_BUDGET = 5000;
    static constexpr unsigned int SPACES_REPLAN_BUDGET = 8000;

    static std::string configure(Planner &, int)
    {
        return NAME;
    }
    static ::testing::AssertionResult consistent(const PointScene &scene, const Planner &planner)
    {
        return wellFormed(treeOf(scene, planner));
    }
    static void checkReuse(const Planner &, const ReplanResult &result, std::size_t before)
    {
        EXPECT_LT(result.statistics.nodesRemoved, before);
        // Without shortcutting the path is the branch, so the reused nodes are among its states.
        EXPECT_LE(result.statistics.nodesReused, result.path->getStateCount());
    }
    static void checkPlannerData(const PointScene &, const Planner &, ob::PlannerData &data, std::size_t grown)
    {
        EXPECT_EQ(data.numEdges(), grown - 1);
    }
    /** The planner settings each other state space is tried with. */
    static constexpr int SPACE_VARIANTS = 1;
    static std::string configureSpace(Planner &, int)
    {
        return "";
    }
    static void checkOtherSpace(const Planner &, const ReplanResult &, const std::string &)
    {
    }
};

struct AnytimeDRRTTree : DRRTTree
{
    using Planner = planners::AnytimeDRRT;
    static constexpr const char *NAME = "AnytimeDRRT";
    static constexpr bool CONTINUOUS = true;
    static constexpr unsigned int SOLVE_BUDGET = 3000;
    static constexpr unsigned int SUCCESS_BUDGET = 2500;  // it spends its whole budget improving
    static constexpr unsigned int FUZZ_REPLAN_BUDGET = 1500;
    static constexpr unsigned int FUZZ_SEED = 107;

    static std::string configure(Planner &, int)
    {
        return NAME;
    }
};

struct DRRTstarTree
{
    using Planner = InspectableDRRTstar;
    static constexpr const char *NAME = "DRRTstar";
    static constexpr bool CONTINUOUS = false;
    static constexpr unsigned int SOLVE_BUDGET = 1500;
    static constexpr unsigned int TERMINATE_SOLVE_BUDGET = 1500;
    static constexpr unsigned int SUCCESS_BUDGET = 2000;
    static constexpr unsigned int REUSE_BUDGET = 2500;
    static constexpr unsigned int REUSE_MAX_DIM = 3;
    static constexpr double REUSE_RANGE = 0.0;
    static constexpr unsigned int FUZZ_SOLVE_BUDGET = 2000;
    static constexpr unsigned int FUZZ_REPLAN_BUDGET = 3000;
    static constexpr int FUZZ_STEPS = RELEASE ? 50 : 16;
    static constexpr int FUZZ_MIN_OBSTRUCTED = 3;
    static constexpr unsigned int FUZZ_SEED = 17;
    /** With the detached forest kept between calls, and without. */
    static constexpr int FUZZ_VARIANTS = 2;
    static constexpr unsigned int HEAP_SEQUENCES = 1;  // slower
    static constexpr unsigned int SPACES_SOLVE_BUDGET = 3000;
    static constexpr unsigned int SPACES_REPLAN_BUDGET = 5000;

    static std::string configure(Planner &planner, int variant)
    {
        planner.setKeepDetached(variant == 0);
        return std::string(NAME) + (variant == 0 ? " kept" : " dropped");
    }
    static ::testing::AssertionResult consistent(const PointScene &, const Planner &planner)
    {
        if (!planner.getKeepDetached() && planner.detachedCount() != 0)
            return ::testing::AssertionFailure() << planner.detachedCount() << " detached nodes kept";
        return planner.treeIsConsistent();
    }
    static void checkReuse(const Planner &planner, const ReplanResult &result, std::size_t before)
    {
        EXPECT_LT(result.statistics.nodesRemoved, before / 10) << "the tree is kept";
        EXPECT_GT(result.statistics.iterations, 0u);
        EXPECT_NEAR(planner.getBestCost(), result.path->length(), 1e-9);
    }
    /** With the first path of the bidirectional search (the default), and with the tree's repair alone. */
    static constexpr int SPACE_VARIANTS = 2;
    static std::string configureSpace(Planner &planner, int variant)
    {
        if (variant == 0)
            return "";
        planner.setConnectFirst(0);
        return ", connect_first 0";
    }
    static void checkOtherSpace(const Planner &planner, const ReplanResult &result, const std::string &label)
    {
        EXPECT_TRUE(planner.treeIsConsistent()) << label;
        if (planner.getConnectFirst() == 0)  // else the path may be the bidirectional search's, all new nodes
        {
            EXPECT_GT(result.statistics.nodesReused, 1u) << label;
        }
    }
    static void checkPlannerData(const PointScene &scene, const Planner &planner, ob::PlannerData &data,
                                 std::size_t)
    {
        EXPECT_EQ(std::to_string(detachedVertices(scene, planner)), data.properties["detached nodes INTEGER"]);
        for (unsigned int v = 0; v < data.numVertices(); ++v)
        {
            std::vector<unsigned int> out;
            data.getEdges(v, out);
            ASSERT_LE(out.size(), 1u) << "a forest: one parent at most";
            if (out.empty())
            {
                EXPECT_TRUE(data.isGoalVertex(v) ||
                            data.getVertex(v).getTag() == planners::DRRTstar::DETACHED_VERTEX_TAG)
                    << v;
            }
            for (unsigned int w : out)
            {
                ob::Cost weight;
                ASSERT_TRUE(data.getEdgeWeight(v, w, &weight));
                EXPECT_NEAR(weight.value(),
                            scene.getSpaceInformation()->distance(data.getVertex(v).getState(),
                                                                  data.getVertex(w).getState()),
                            1e-12);
            }
        }
    }
};

template <typename Traits>
struct Problem
{
    std::unique_ptr<PointScene> scene;
    std::shared_ptr<typename Traits::Planner> planner;
    ob::ProblemDefinitionPtr pdef;
};

template <typename Traits>
Problem<Traits> makeProblem(unsigned int dim, ObstacleSet obstacles)
{
    Problem<Traits> p;
    p.scene = std::make_unique<PointScene>(dim, std::move(obstacles));
    p.planner = std::make_shared<typename Traits::Planner>(p.scene->getSpaceInformation());
    p.pdef = p.scene->makeProblem(standardStart(dim), standardGoal(dim));
    p.planner->setProblemDefinition(p.pdef);
    return p;
}

/** The request of \e path on the current validity checker of \e si. */
ReplanRequest requestFor(const ob::SpaceInformationPtr &si, const og::PathGeometric &path)
{
    auto cut = std::make_shared<og::PathGeometric>(path);
    ReplanRequest request;
    for (std::size_t i = 0; i + 1 < cut->getStateCount(); ++i)
        request.edgeCosts.push_back(si->isValid(cut->getState(i)) &&
                                            si->checkMotion(cut->getState(i), cut->getState(i + 1)) ?
                                        si->distance(cut->getState(i), cut->getState(i + 1)) :
                                        std::numeric_limits<double>::infinity());
    request.path = cut;
    return request;
}

/** Solves, switches the obstacle on, and replans from the start with \e planner; every path must be valid. */
template <typename Traits>
void solveAndReplanWith(const std::shared_ptr<typename Traits::Planner> &planner, const ob::SpaceInformationPtr &si,
                        const ob::ProblemDefinitionPtr &pdef, const std::shared_ptr<std::atomic<bool>> &obstacle,
                        const std::string &label)
{
    planner->setProblemDefinition(pdef);
    ASSERT_EQ(planner->solve(workBudget(Traits::SPACES_SOLVE_BUDGET)), ob::PlannerStatus::EXACT_SOLUTION) << label;
    auto path = solutionPath(pdef);
    ASSERT_TRUE(path);
    path->interpolate();
    ASSERT_TRUE(path->check()) << label;
    obstacle->store(true);
    const ReplanRequest request = requestFor(si, *path);
    ASSERT_TRUE(request.obstructed()) << label << ": the obstacle lies across the path";
    const ReplanResult result = planner->replan(request, workBudget(Traits::SPACES_REPLAN_BUDGET));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << label << ": " << toString(result.status);
    EXPECT_TRUE(si->getStateSpace()->equalStates(result.path->getState(0), path->getState(0))) << label;
    EXPECT_TRUE(pdef->getGoal()->isSatisfied(result.path->getState(result.path->getStateCount() - 1))) << label;
    og::PathGeometric fine(*result.path);
    fine.interpolate();
    EXPECT_TRUE(fine.check()) << label;
    for (std::size_t i = 0; i < fine.getStateCount(); ++i)
        ASSERT_TRUE(si->isValid(fine.getState(i))) << label;
    Traits::checkOtherSpace(*planner, result, label);
}

/** solveAndReplanWith() with a new planner in each of the traits' settings, the obstacle off at each start. */
template <typename Traits>
void solveAndReplan(const ob::SpaceInformationPtr &si, const ob::ProblemDefinitionPtr &pdef,
                    const std::shared_ptr<std::atomic<bool>> &obstacle, const std::string &name)
{
    for (int variant = 0; variant < Traits::SPACE_VARIANTS; ++variant)
    {
        obstacle->store(false);
        pdef->clearSolutionPaths();
        auto planner = std::make_shared<typename Traits::Planner>(si);
        const std::string label = name + Traits::configureSpace(*planner, variant);
        solveAndReplanWith<Traits>(planner, si, pdef, obstacle, label);
    }
}

/** A step of the obstacle fuzz: a seeded insertion (half of them across \e current, clear of the configuration,
    the point \e step ahead, the start and the goal) or removal among \e moving, the scene set to \e fixed and
    \e moving, and the path ahead: \e current from \e step on if the configuration can get there, else from the
    configuration (from the start again at the goal). */
std::shared_ptr<og::PathGeometric> fuzzStep(PointScene &scene, const ObstacleSet &fixed, ObstacleSet &moving,
                                            const og::PathGeometric &current, double step, std::mt19937 &gen)
{
    const unsigned int dim = scene.getDimension();
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::vector<double> here = scene.values(current.getState(0));
    const std::vector<double> ahead = pointAlong(scene, current, step);
    const unsigned int op = gen() % 4;
    if (op < 3 && moving.size() < 5)
    {
        for (int attempt = 0; attempt < 30; ++attempt)
        {
            // Half of the insertions go across the current path.
            std::vector<double> c(3, 0.0);
            if (op == 0 && current.length() > 0.3)
                c = pointAlong(scene, current, (0.3 + 0.5 * unit(gen)) * current.length());
            else
                for (unsigned int i = 0; i < dim; ++i)
                    c[i] = 0.1 + 0.8 * unit(gen);
            c.resize(3, 0.0);
            const Obstacle o =
                gen() % 3 == 0 ?
                    Obstacle::box({c[0], c[1], dim == 3 ? c[2] : 0.0},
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
    scene.setObstacles(all);

    if (current.length() < 2.0 * step)
        return makePath(scene, {standardStart(dim), standardGoal(dim)});  // at the goal: start over
    ob::State *a = scene.allocState(here);
    ob::State *b = scene.allocState(ahead);
    const bool canMove = scene.getSpaceInformation()->checkMotion(a, b);
    scene.getSpaceInformation()->freeState(a);
    scene.getSpaceInformation()->freeState(b);
    return cutPath(scene, current, canMove ? step : 0.0);
}

/** Runs \e run in a forked child, a copy of this process (the same OMPL seeds, the same heap), and returns what it
    returned, or nothing when the child failed. With a \e perturbation above 0 the child first allocates a few
    thousand blocks of varied sizes (a pattern per perturbation) and frees every other one, so that what it allocates
    afterwards lands elsewhere and in another address order. */
std::vector<double> runInChild(const std::function<std::vector<double>()> &run, unsigned int perturbation)
{
    return numbersFromChild(
               [&]
               {
                   if (perturbation > 0)
                   {
                       auto *kept = new std::vector<volatile char *>();  // never freed: the holes must stay
                       for (std::size_t i = 0; i < 6000; ++i)
                       {
                           const std::size_t size =
                               8 + (i * 7919 + perturbation * 104729) % (400 + 400 * perturbation);
                           auto *block = static_cast<volatile char *>(std::malloc(size));
                           block[0] = static_cast<char>(i);
                           kept->push_back(block);
                       }
                       for (std::size_t i = perturbation % 2; i < kept->size(); i += 2)
                           std::free(const_cast<char *>((*kept)[i]));
                   }
                   return run();
               })
        .value_or(std::vector<double>());
}

/** A seeded sequence of calls in 3D as in the fuzz test, the robot standing still as the manager holds it at an
    obstruction: solve(), then at every step an obstacle inserted or removed, and replan() from the same
    configuration whenever the path is obstructed (at every step for a continuous replanner), which prunes the tree
    and reuses it. Its record, per call: the record's length, then the status, the nodes added, removed and reused,
    the iterations, the tree size, and the path's states (coordinates). */
template <typename Traits>
std::vector<double> seededReplans(int variant, unsigned int seed)
{
    constexpr unsigned int DIM = 3;
    auto p = makeProblem<Traits>(DIM, standardObstacles(DIM));
    Traits::configure(*p.planner, variant);
    std::vector<double> record;
    const auto add = [&](double status, const ReplanResult &result, const og::PathGeometric *path)
    {
        const std::size_t begin = record.size();
        record.push_back(0.0);
        record.insert(record.end(), {status, static_cast<double>(result.statistics.nodesAdded),
                                     static_cast<double>(result.statistics.nodesRemoved),
                                     static_cast<double>(result.statistics.nodesReused),
                                     static_cast<double>(result.statistics.iterations),
                                     static_cast<double>(p.planner->treeSize())});
        for (std::size_t i = 0; path != nullptr && i < path->getStateCount(); ++i)
        {
            const std::vector<double> values = p.scene->values(path->getState(i));
            record.insert(record.end(), values.begin(), values.end());
        }
        record[begin] = static_cast<double>(record.size() - begin - 1);
    };
    const ob::PlannerStatus solved = p.planner->solve(workBudget(Traits::FUZZ_SOLVE_BUDGET));
    auto current = solutionPath(p.pdef);
    add(static_cast<double>(ob::PlannerStatus::StatusType(solved)), ReplanResult(), current.get());
    if (!current)
        return record;
    const ObstacleSet fixed = p.scene->getObstacles();
    ObstacleSet moving;
    std::mt19937 gen(Traits::FUZZ_SEED + 1000 + 100 * variant + seed);
    for (int step = 0; step < Traits::FUZZ_STEPS; ++step)
    {
        const auto cut = fuzzStep(*p.scene, fixed, moving, *current, 0.0, gen);
        const ReplanRequest request = makeRequest(*p.scene, cut);
        if (!Traits::CONTINUOUS && !request.obstructed())
        {
            current = cut;
            continue;
        }
        const ReplanResult result = p.planner->replan(request, workBudget(Traits::FUZZ_REPLAN_BUDGET));
        add(static_cast<double>(result.status), result, result.path.get());
        current = result.status == ReplanStatus::NEW_PATH ? result.path : cut;
    }
    return record;
}

/** Splits the record of seededReplans() into its calls. */
std::vector<std::vector<double>> calls(const std::vector<double> &record)
{
    std::vector<std::vector<double>> out;
    for (std::size_t i = 0; i + 1 < record.size();)
    {
        const auto length = static_cast<std::size_t>(record[i]);
        out.emplace_back(record.begin() + static_cast<long>(i + 1),
                         record.begin() + static_cast<long>(std::min(record.size(), i + 1 + length)));
        i += 1 + length;
    }
    return out;
}

struct TreeNames
{
    template <typename T>
    static std::string GetName(int)
    {
        return T::NAME;
    }
};
}  // namespace

template <typename Traits>
class GoalRootedTree : public ::testing::Test
{
};

using GoalRootedTreeTypes = ::testing::Types<DRRTTree, AnytimeDRRTTree, DRRTstarTree>;
TYPED_TEST_SUITE(GoalRootedTree, GoalRootedTreeTypes, TreeNames);

// The parameters, specifications and registry entry the goal-rooted tree gives every replanner.
TYPED_TEST(GoalRootedTree, SharedParametersAndRegistry)
{
    PointScene scene(2);
    typename TypeParam::Planner planner(scene.getSpaceInformation());
    EXPECT_EQ(planner.getName(), TypeParam::NAME);
    for (const char *name : {"range", "goal_bias", "simplify", "recheck_radius"})
        EXPECT_TRUE(planner.params().hasParam(name)) << name;
    EXPECT_EQ(planner.getGoalBias(), 0.05);
    EXPECT_FALSE(planner.getSpecs().approximateSolutions);
    EXPECT_EQ(planner.getSpecs().recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);
    ASSERT_TRUE(planner.params().setParam("range", "0.15"));
    EXPECT_EQ(planner.getRange(), 0.15);
    EXPECT_THROW(planner.setRange(-1.0), ompl_replan::Exception);
    EXPECT_THROW(planner.setGoalBias(1.5), ompl_replan::Exception);
    EXPECT_THROW(planner.setRecheckRadius(-0.1), ompl_replan::Exception);
    planner.setup();
    EXPECT_EQ(planner.getRange(), 0.15) << "a range that was set is kept by setup()";
    EXPECT_EQ(planner.treeSize(), 0u);
    EXPECT_EQ(planner.numReplans(), 0u);

    ReplannerPtr replanner = planners::allocateReplanner(TypeParam::NAME, scene.getSpaceInformation());
    ASSERT_TRUE(replanner);
    EXPECT_EQ(replanner->getName(), TypeParam::NAME);
}

// The tree survives replanning: after a first obstruction and a second, small one, the second replan returns a
// branch made mostly of nodes from before, the node counts add up and the tree stays consistent.
TYPED_TEST(GoalRootedTree, SecondReplanReusesTheTree)
{
    if (TypeParam::CONTINUOUS)
        GTEST_SKIP() << "improves its paths: reuse is not what it is for";
    for (unsigned int dim = 2; dim <= TypeParam::REUSE_MAX_DIM; ++dim)
    {
        auto p = makeProblem<TypeParam>(dim, standardObstacles(dim));
        p.planner->setSimplify(false);
        if (TypeParam::REUSE_RANGE > 0.0)
            p.planner->setRange(TypeParam::REUSE_RANGE);
        ASSERT_EQ(p.planner->solve(workBudget(TypeParam::REUSE_BUDGET)), ob::PlannerStatus::EXACT_SOLUTION);
        ASSERT_TRUE(TypeParam::consistent(*p.scene, *p.planner));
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
            const ReplanResult result = p.planner->replan(request, workBudget(TypeParam::REUSE_BUDGET));
            ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "round " << round << ": " << toString(result.status);
            EXPECT_TRUE(validReplannedPath(*p.scene, result, configuration, *p.pdef->getGoal()));
            EXPECT_TRUE(fineResolutionFree(*p.scene, *result.path));
            EXPECT_TRUE(TypeParam::consistent(*p.scene, *p.planner)) << "dim " << dim << " round " << round;
            EXPECT_GT(result.statistics.nodesReused, 1u) << "round " << round << ": more than the root is reused";
            EXPECT_EQ(p.planner->treeSize(), before - result.statistics.nodesRemoved + result.statistics.nodesAdded);
            TypeParam::checkReuse(*p.planner, result, before);
            path = result.path;
        }
        EXPECT_EQ(p.planner->numReplans(), 2u);
    }
}

// Seeded obstacle insertions and removals (spheres and boxes, on the path and off it), replanning whenever the
// path ahead is obstructed (at every step for a continuous replanner): no crash, every path valid at a fine
// resolution, the tree consistent, paths keep coming.
TYPED_TEST(GoalRootedTree, FuzzInsertionsAndRemovals)
{
    constexpr double STEP = 0.04;
    for (int variant = 0; variant < TypeParam::FUZZ_VARIANTS; ++variant)
        for (unsigned int dim : {2u, 3u})
        {
            auto p = makeProblem<TypeParam>(dim, standardObstacles(dim));
            const std::string label = TypeParam::configure(*p.planner, variant) + " dim " + std::to_string(dim);
            ASSERT_EQ(p.planner->solve(workBudget(TypeParam::FUZZ_SOLVE_BUDGET)), ob::PlannerStatus::EXACT_SOLUTION)
                << label;
            auto current = solutionPath(p.pdef);
            ASSERT_TRUE(current);
            const ObstacleSet fixed = p.scene->getObstacles();
            ObstacleSet moving;
            std::mt19937 gen(TypeParam::FUZZ_SEED + dim + 100 * variant);
            int newPaths = 0;
            int obstructed = 0;
            for (int step = 0; step < TypeParam::FUZZ_STEPS; ++step)
            {
                const auto cut = fuzzStep(*p.scene, fixed, moving, *current, STEP, gen);
                const ReplanRequest request = makeRequest(*p.scene, cut);
                if (request.obstructed())
                    ++obstructed;
                if (!TypeParam::CONTINUOUS && !request.obstructed())
                {
                    current = cut;
                    continue;
                }
                const std::vector<double> configuration = p.scene->values(request.configuration());
                const ReplanResult result = p.planner->replan(request, workBudget(TypeParam::FUZZ_REPLAN_BUDGET));
                ASSERT_TRUE(TypeParam::consistent(*p.scene, *p.planner)) << label << " step " << step;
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
            EXPECT_GE(obstructed, TypeParam::FUZZ_MIN_OBSTRUCTED) << label << ": the fuzz obstructs the path";
            EXPECT_GE(newPaths, obstructed * 8 / 10) << label << ": " << newPaths << " of " << obstructed;
        }
}

// The replanner's results do not depend on where its nodes lie in memory: seeded sequences of calls (the tree pruned
// and reused) give exactly the same paths, state by state, and the same node counts when the heap was perturbed
// first. Each run is a child forked from this process, so that both start from the same OMPL seeds.
TYPED_TEST(GoalRootedTree, ResultsIndependentOfHeapAddresses)
{
    constexpr unsigned int HEAP_PERTURBATIONS = 3;
    for (int variant = 0; variant < TypeParam::FUZZ_VARIANTS; ++variant)
        for (unsigned int seed = 0; seed < TypeParam::HEAP_SEQUENCES; ++seed)
        {
            const std::string label = "variant " + std::to_string(variant) + " seed " + std::to_string(seed);
            const auto run = [variant, seed] { return seededReplans<TypeParam>(variant, seed); };
            const std::vector<std::vector<double>> plain = calls(runInChild(run, 0));
            ASSERT_FALSE(plain.empty()) << label << ": the child failed";
            ASSERT_EQ(plain.front()[0], static_cast<double>(ob::PlannerStatus::EXACT_SOLUTION)) << label;
            std::size_t newPaths = 0;
            std::size_t removed = 0;
            std::size_t reused = 0;
            for (std::size_t i = 1; i < plain.size(); ++i)
            {
                newPaths += plain[i][0] == static_cast<double>(ReplanStatus::NEW_PATH) ? 1 : 0;
                removed += static_cast<std::size_t>(plain[i][2]);
                reused += static_cast<std::size_t>(plain[i][3]);
            }
            EXPECT_GE(newPaths, static_cast<std::size_t>(TypeParam::FUZZ_MIN_OBSTRUCTED)) << label;
            EXPECT_GT(removed, 0u) << label << ": the tree is pruned";
            EXPECT_GT(reused, 0u) << label << ": the tree is reused";
            for (unsigned int perturbation = 1; perturbation <= HEAP_PERTURBATIONS; ++perturbation)
            {
                const std::vector<std::vector<double>> perturbed = calls(runInChild(run, perturbation));
                ASSERT_EQ(plain.size(), perturbed.size()) << label << ", perturbation " << perturbation;
                for (std::size_t i = 0; i < plain.size(); ++i)
                    ASSERT_EQ(plain[i], perturbed[i])
                        << label << ", perturbation " << perturbation << ", call " << i << " of " << plain.size();
            }
        }
}

// Repeated obstructions over fixed seeds: each of three successive replans finds a path in at least 90 % of the
// cases.
TYPED_TEST(GoalRootedTree, SuccessRateOfSuccessiveReplans)
{
    constexpr int TRIALS = RELEASE ? 12 : 4;
    const unsigned int budget = TypeParam::SUCCESS_BUDGET;
    int attempted = 0;
    int succeeded = 0;
    for (int trial = 0; trial < TRIALS; ++trial)
    {
        const unsigned int dim = trial % 2 == 0 ? 2 : 3;
        std::mt19937 gen(static_cast<std::mt19937::result_type>(500 + trial));
        auto p = makeProblem<TypeParam>(dim, randomObstacles(dim, gen));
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
    EXPECT_GE(attempted, 2 * TRIALS);
    EXPECT_GE(succeeded, static_cast<int>(0.9 * attempted)) << succeeded << "/" << attempted;
}

// solve/clear/solve, clearQuery() keeping the tree for a new start, a new goal rooting a new tree, and the planner
// data of each.
TYPED_TEST(GoalRootedTree, QueriesGoalsAndPlannerData)
{
    if (TypeParam::CONTINUOUS)
        GTEST_SKIP() << "prunes its tree while it improves: the tree need not grow with a new start";
    auto p = makeProblem<TypeParam>(2, standardObstacles(2));
    ASSERT_EQ(p.planner->solve(workBudget(TypeParam::SOLVE_BUDGET)), ob::PlannerStatus::EXACT_SOLUTION);
    const std::size_t grown = p.planner->treeSize();
    ASSERT_GT(grown, 1u);
    ob::PlannerData data(p.scene->getSpaceInformation());
    p.planner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), grown);
    ASSERT_EQ(data.numGoalVertices(), 1u);
    EXPECT_EQ(p.scene->values(data.getGoalVertex(0).getState()), standardGoal(2));
    ASSERT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(p.scene->values(data.getStartVertex(0).getState()), standardStart(2));
    EXPECT_EQ(data.properties["tree size INTEGER"], std::to_string(grown));
    TypeParam::checkPlannerData(*p.scene, *p.planner, data, grown);

    checkQueriesAndGoals(*p.scene, *p.planner, p.pdef, grown, TypeParam::SOLVE_BUDGET);
}

// A goal of several states roots the tree at each valid one; paths end at one of them.
TYPED_TEST(GoalRootedTree, SeveralGoalStates)
{
    checkSeveralGoalStates<typename TypeParam::Planner>(
        TypeParam::SOLVE_BUDGET, [](const PointScene &scene, typename TypeParam::Planner &planner)
        { EXPECT_TRUE(TypeParam::consistent(scene, planner)); });
}

// Misuse and dead ends: malformed requests throw, a free request is kept, a configuration at the goal gives the
// one-state path, a goal inside an obstacle fails without waiting for the budget.
TYPED_TEST(GoalRootedTree, RequestsAndDeadEnds)
{
    if (TypeParam::CONTINUOUS)
        GTEST_SKIP() << "improves free requests instead of keeping them";
    auto p = makeProblem<TypeParam>(2, standardObstacles(2));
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
TYPED_TEST(GoalRootedTree, TerminateFromAnotherThreadStopsReplan)
{
    auto p = makeProblem<TypeParam>(2, standardObstacles(2));
    ASSERT_EQ(p.planner->solve(workBudget(TypeParam::TERMINATE_SOLVE_BUDGET)), ob::PlannerStatus::EXACT_SOLUTION);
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
    EXPECT_TRUE(TypeParam::consistent(*p.scene, *p.planner));
}

// A torus (SO(2) x SO(2): no informed sampler, rejection sampling, wrap-around distances) and SE(2) (the direct
// informed sampler): the replanner solves and replans around a new obstacle.
TYPED_TEST(GoalRootedTree, OtherStateSpaces)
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
        solveAndReplan<TypeParam>(si, pdef, on, std::string("torus ") + TypeParam::NAME);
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
        solveAndReplan<TypeParam>(si, pdef, on, std::string("SE2 ") + TypeParam::NAME);
    }
}
}  // namespace ompl_replan::test
