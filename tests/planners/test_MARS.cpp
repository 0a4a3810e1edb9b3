// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// MARS: the conformance suite, plus tests of the alternative paths, path switching (against FromScratch under the
// same work budget), graph reuse, lazy checking, anytime improvement, fuzzing and other state spaces.
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/planners/FromScratch.h"
#include "ompl_replan/planners/MARS.h"
#include "ompl_replan/planners/ReplannerRegistry.h"
#include "ompl_replan/planners/mars/Graph.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <set>
#include <thread>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using ompl_replan::planners::FromScratch;
using ompl_replan::planners::MARS;
using ompl_replan::planners::ReplannerPtr;
using ompl_replan::planners::ReplanRequest;
using ompl_replan::planners::ReplanResult;
using ompl_replan::planners::ReplanStatus;
using ompl_replan::planners::ReplanTrigger;

namespace ompl_replan::test
{
namespace
{
struct MARSTraits
{
    static constexpr const char *NAME = "Default";
    static constexpr bool REUSES_NODES = true;
    static constexpr bool REPORTS_PATHS = true;
    static constexpr unsigned int BUDGET = 5000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<MARS>(si);
    }
};

/** The OpenMORE benchmark settings (start nodes reversed), no search of existing routes before path switching,
    three alternative paths, no shortcutting, and the ON_OBSTRUCTION trigger. */
struct MARSVariantTraits
{
    static constexpr const char *NAME = "ReversedNoNetSearch";
    static constexpr bool REUSES_NODES = true;
    static constexpr bool REPORTS_PATHS = true;
    static constexpr unsigned int BUDGET = 5000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        auto replanner = std::make_shared<MARS>(si);
        replanner->setReverseStartNodes(true);
        replanner->setFullNetSearch(false);
        replanner->setNumOtherPaths(3);
        replanner->setSimplify(false);
        replanner->setContinuous(false);
        return replanner;
    }
};
}  // namespace

using MARSTypes = ::testing::Types<MARSTraits, MARSVariantTraits>;
INSTANTIATE_TYPED_TEST_SUITE_P(MARS, ReplannerConformance, MARSTypes, ConformanceNames);

namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();

/** Distance from \e point to the polyline \e path (exact, R^dim). */
double distanceToPath(const PointScene &scene, const og::PathGeometric &path, const std::vector<double> &point)
{
    double best = INF;
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const std::vector<double> a = scene.values(path.getState(i));
        const std::vector<double> b = scene.values(path.getState(i + 1));
        double dd = 0.0;
        double dp = 0.0;
        for (std::size_t k = 0; k < a.size(); ++k)
        {
            dd += (b[k] - a[k]) * (b[k] - a[k]);
            dp += (b[k] - a[k]) * (point[k] - a[k]);
        }
        const double t = dd > 0.0 ? std::clamp(dp / dd, 0.0, 1.0) : 0.0;
        double squared = 0.0;
        for (std::size_t k = 0; k < a.size(); ++k)
        {
            const double c = a[k] + t * (b[k] - a[k]) - point[k];
            squared += c * c;
        }
        best = std::min(best, std::sqrt(squared));
    }
    return best;
}

/** Fraction of \e path's length (sampled every 0.005) closer than \e distance to \e other. */
double fractionNear(const PointScene &scene, const og::PathGeometric &path, const og::PathGeometric &other,
                    double distance)
{
    const double length = path.length();
    int near = 0;
    int total = 0;
    for (double s = 0.0; s <= length; s += 0.005)
    {
        ++total;
        if (distanceToPath(scene, other, pointAlong(scene, path, s)) < distance)
            ++near;
    }
    return total > 0 ? static_cast<double>(near) / total : 1.0;
}

// ---- the two-corridor scene ----

constexpr double CORRIDOR_LOW = 0.25;
constexpr double CORRIDOR_HIGH = 0.75;
constexpr double CORRIDOR_HALF_WIDTH = 0.03;

/** A wall across the space at x = 0.5 (0.2 thick) with two narrow gaps, around y = 0.25 and y = 0.75. */
ObstacleSet corridorWall()
{
    const double lowTop = CORRIDOR_LOW - CORRIDOR_HALF_WIDTH;
    const double midBottom = CORRIDOR_LOW + CORRIDOR_HALF_WIDTH;
    const double midTop = CORRIDOR_HIGH - CORRIDOR_HALF_WIDTH;
    const double highBottom = CORRIDOR_HIGH + CORRIDOR_HALF_WIDTH;
    return {Obstacle::box({0.5, lowTop / 2.0, 0.0}, {0.1, lowTop / 2.0, 0.0}),
            Obstacle::box({0.5, (midBottom + midTop) / 2.0, 0.0}, {0.1, (midTop - midBottom) / 2.0, 0.0}),
            Obstacle::box({0.5, (highBottom + 1.0) / 2.0, 0.0}, {0.1, (1.0 - highBottom) / 2.0, 0.0})};
}

/** The corridor \e path crosses the wall in (CORRIDOR_LOW or CORRIDOR_HIGH), or -1. */
double corridorOf(const PointScene &scene, const og::PathGeometric &path)
{
    for (double s = 0.0; s <= path.length(); s += 0.005)
    {
        const std::vector<double> p = pointAlong(scene, path, s);
        if (std::abs(p[0] - 0.5) < 0.1)
            return p[1] < 0.5 ? CORRIDOR_LOW : CORRIDOR_HIGH;
    }
    return -1.0;
}

/** A box that plugs the corridor at \e y. */
Obstacle plug(double y)
{
    return Obstacle::box({0.5, y, 0.0}, {0.11, CORRIDOR_HALF_WIDTH + 0.02, 0.0});
}

/** Counts the checker's motion checks (through a wrapper of the scene's state validity checker). */
class CountingChecker : public ob::StateValidityChecker
{
public:
    CountingChecker(const ob::SpaceInformationPtr &si, ob::StateValidityCheckerPtr inner)
      : ob::StateValidityChecker(si), inner_(std::move(inner))
    {
    }
    bool isValid(const ob::State *state) const override
    {
        ++count_;
        return inner_->isValid(state);
    }
    std::size_t count() const
    {
        return count_.load();
    }

private:
    ob::StateValidityCheckerPtr inner_;
    mutable std::atomic<std::size_t> count_{0};
};
}  // namespace

TEST(MARS, ParametersAndDefaults)
{
    PointScene scene(2);
    MARS mars(scene.getSpaceInformation());
    for (const char *name :
         {"inner_planner", "n_other_paths", "full_net_search", "reverse_start_nodes", "connection_iterations", "range",
          "alternative_separation", "alternative_time", "min_improvement", "simplify", "continuous"})
        EXPECT_TRUE(mars.params().hasParam(name)) << name;
    EXPECT_EQ(mars.getName(), "MARS");
    EXPECT_EQ(mars.getInnerPlannerName(), "RRTConnect");
    EXPECT_EQ(mars.getNumOtherPaths(), 2u);
    EXPECT_TRUE(mars.getFullNetSearch());
    EXPECT_FALSE(mars.getReverseStartNodes());
    EXPECT_EQ(mars.getConnectionIterations(), 100u);
    EXPECT_TRUE(mars.getSimplify());
    EXPECT_EQ(mars.getTrigger(), ReplanTrigger::CONTINUOUS);
    EXPECT_TRUE(mars.getSpecs().optimizingPaths);

    ASSERT_TRUE(mars.params().setParam("inner_planner", "RRT"));
    EXPECT_EQ(mars.getInnerPlannerName(), "RRT");
    ASSERT_TRUE(mars.params().setParam("n_other_paths", "3"));
    EXPECT_EQ(mars.getNumOtherPaths(), 3u);
    ASSERT_TRUE(mars.params().setParam("reverse_start_nodes", "1"));
    EXPECT_TRUE(mars.getReverseStartNodes());
    ASSERT_TRUE(mars.params().setParam("continuous", "0"));
    EXPECT_EQ(mars.getTrigger(), ReplanTrigger::ON_OBSTRUCTION);
    ASSERT_TRUE(mars.params().setParam("range", "0.3"));
    EXPECT_EQ(mars.getRange(), 0.3);

    EXPECT_THROW(mars.setInnerPlanner("NoSuchPlanner"), ompl_replan::Exception);
    EXPECT_EQ(mars.getInnerPlannerName(), "RRT");
    EXPECT_THROW(mars.setRange(-1.0), ompl_replan::Exception);
    EXPECT_THROW(mars.setConnectionIterations(0), ompl_replan::Exception);
    EXPECT_THROW(mars.setAlternativeSeparation(-0.1), ompl_replan::Exception);
    EXPECT_THROW(mars.setMinImprovement(1.0), ompl_replan::Exception);
    EXPECT_EQ(mars.getMinImprovement(), 0.0);

    ReplannerPtr registered = planners::allocateReplanner("MARS", scene.getSpaceInformation());
    EXPECT_NE(std::dynamic_pointer_cast<MARS>(registered), nullptr);
}

// solve() keeps the initial path and two alternatives, each valid and apart from the others.
TEST(MARS, AlternativePathsAreValidAndDistinct)
{
    for (unsigned int dim : {2u, 3u})
    {
        PointScene scene(dim, standardObstacles(dim));
        auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
        auto pdef = scene.makeProblem(standardStart(dim), standardGoal(dim));
        mars->setProblemDefinition(pdef);
        ASSERT_EQ(mars->solve(workBudget(50000)), ob::PlannerStatus::EXACT_SOLUTION) << "dim " << dim;
        auto initial = mars->getInitialPath();
        auto alternatives = mars->getAlternativePaths();
        ASSERT_EQ(alternatives.size(), 2u) << "dim " << dim;
        std::vector<std::shared_ptr<og::PathGeometric>> all{initial};
        all.insert(all.end(), alternatives.begin(), alternatives.end());
        for (const auto &p : all)
        {
            EXPECT_TRUE(scene.pathFree(*p)) << "dim " << dim;
            EXPECT_EQ(scene.values(p->getState(0)), standardStart(dim));
            EXPECT_EQ(scene.values(p->getState(p->getStateCount() - 1)), standardGoal(dim));
        }
        // Not mostly along another path: most of each alternative runs farther than 0.03 from every earlier one.
        for (std::size_t k = 1; k < all.size(); ++k)
            for (std::size_t j = 0; j < k; ++j)
                EXPECT_LT(fractionNear(scene, *all[k], *all[j], 0.03), 0.5)
                    << "dim " << dim << " paths " << j << ", " << k;

        // The solution is the shortest route of the graph, and starts exactly at the start.
        auto solution = solutionPath(pdef);
        ASSERT_TRUE(solution);
        EXPECT_TRUE(scene.pathFree(*solution));
        EXPECT_EQ(scene.values(solution->getState(0)), standardStart(dim));
        for (const auto &p : all)
            EXPECT_LE(solution->length(), p->length() + 1e-9);

        ob::PlannerData data(scene.getSpaceInformation());
        mars->getPlannerData(data);
        EXPECT_EQ(data.numVertices(), mars->numGraphNodes());
        EXPECT_EQ(data.properties["alternative paths INTEGER"], "2");
        std::set<int> tags;
        for (unsigned int v = 0; v < data.numVertices(); ++v)
            tags.insert(data.getVertex(v).getTag());
        EXPECT_TRUE(tags.count(1) && tags.count(2) && tags.count(3));
    }
}

// A free straight initial path: the alternatives still keep away from it (and from each other).
TEST(MARS, AlternativesOfAStraightPathAreDistinct)
{
    for (unsigned int dim : {2u, 3u})
    {
        PointScene scene(dim);
        auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
        auto pdef = scene.makeProblem(standardStart(dim), standardGoal(dim));
        mars->setProblemDefinition(pdef);
        ASSERT_EQ(mars->solve(workBudget(50000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto initial = mars->getInitialPath();
        EXPECT_EQ(initial->getStateCount(), 2u);
        auto alternatives = mars->getAlternativePaths();
        ASSERT_EQ(alternatives.size(), 2u) << "dim " << dim;
        EXPECT_LT(fractionNear(scene, *alternatives[0], *initial, 0.03), 0.5) << "dim " << dim;
        EXPECT_LT(fractionNear(scene, *alternatives[1], *initial, 0.03), 0.5) << "dim " << dim;
        EXPECT_LT(fractionNear(scene, *alternatives[1], *alternatives[0], 0.03), 0.5) << "dim " << dim;
        // The shortest route of the graph is the straight line.
        EXPECT_NEAR(solutionPath(pdef)->length(), 0.8, 1e-9);
    }
}

// Blocking the corridor the robot is heading for: MARS switches to the other corridor within a small work budget
// (its alternative path is there already), where FromScratch under the same budget succeeds less often.
TEST(MARS, SwitchesCorridorWithinSmallBudgetMoreOftenThanFromScratch)
{
    constexpr int TRIALS = 12;  // a few milliseconds each
    constexpr unsigned int SMALL_BUDGET = 100;
    int attempted = 0;
    int marsSwitched = 0;
    int scratchSolved = 0;
    for (int trial = 0; trial < TRIALS; ++trial)
    {
        PointScene scene(2, corridorWall());
        auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
        mars->setNumOtherPaths(1);
        auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
        mars->setProblemDefinition(pdef);
        if (mars->solve(workBudget(100000)) != ob::PlannerStatus::EXACT_SOLUTION)
            continue;
        auto path = solutionPath(pdef);
        const double corridor = corridorOf(scene, *path);
        // The graph holds a stored path through the other corridor.
        bool otherCorridor = corridorOf(scene, *mars->getInitialPath()) != corridor;
        for (const auto &alternative : mars->getAlternativePaths())
            otherCorridor = otherCorridor || corridorOf(scene, *alternative) != corridor;
        if (corridor < 0.0 || !otherCorridor)
        {
            ADD_FAILURE() << "trial " << trial << ": no stored path through the other corridor ("
                          << mars->getAlternativePaths().size() << " alternatives; " << corridor << " "
                          << corridorOf(scene, *mars->getInitialPath()) << ")";
            continue;
        }
        ++attempted;
        scene.addObstacle(plug(corridor));
        const auto cut = cutPath(scene, *path, 0.1);
        const ReplanRequest request = makeRequest(scene, cut);
        ASSERT_TRUE(request.obstructed());
        const std::vector<double> configuration = scene.values(request.configuration());

        const ReplanResult switched = mars->replan(request, workBudget(SMALL_BUDGET));
        if (switched.status == ReplanStatus::NEW_PATH)
        {
            EXPECT_TRUE(validReplannedPath(scene, switched, configuration, *pdef->getGoal())) << "trial " << trial;
            EXPECT_NE(corridorOf(scene, *switched.path), corridor) << "trial " << trial;
            EXPECT_GT(switched.statistics.nodesReused, 0u);
            ++marsSwitched;
        }

        FromScratch scratch(scene.getSpaceInformation());
        scratch.setProblemDefinition(scene.makeProblem(standardStart(2), standardGoal(2)));
        const ReplanResult fresh = scratch.replan(request, workBudget(SMALL_BUDGET));
        if (fresh.status == ReplanStatus::NEW_PATH)
        {
            EXPECT_TRUE(validReplannedPath(scene, fresh, configuration, *pdef->getGoal())) << "trial " << trial;
            ++scratchSolved;
        }
    }
    EXPECT_EQ(attempted, TRIALS);
    EXPECT_GE(marsSwitched, attempted - attempted / 10) << "MARS switched in " << marsSwitched << "/" << attempted;
    EXPECT_LT(scratchSolved, marsSwitched)
        << "FromScratch " << scratchSolved << "/" << attempted << ", MARS " << marsSwitched << "/" << attempted;
    std::cout << "[ MARS     ] corridor switch within " << SMALL_BUDGET << " evaluations: MARS " << marsSwitched << "/"
              << attempted << ", FromScratch " << scratchSolved << "/" << attempted << std::endl;
}

// A small change: the next replan reuses graph nodes, and the graph (alternatives and connections) persists.
TEST(MARS, GraphPersistsAndIsReusedAcrossCalls)
{
    PointScene scene(2, standardObstacles(2));
    auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    mars->setProblemDefinition(pdef);
    ASSERT_EQ(mars->solve(workBudget(50000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(pdef);
    const std::size_t stored = mars->numGraphNodes();

    double along = 0.1;
    for (int round = 0; round < 4; ++round)
    {
        const std::vector<double> configuration = pointAlong(scene, *path, along);
        Obstacle blocker;
        ASSERT_TRUE(blockerAcross(scene, *path, {configuration}, 0.05, blocker));
        scene.addObstacle(blocker);
        const ReplanRequest request = makeRequest(scene, cutPath(scene, *path, along));
        ASSERT_TRUE(request.obstructed());
        const ReplanResult result = mars->replan(request, workBudget(3000));
        ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "round " << round << ": " << toString(result.status);
        EXPECT_TRUE(validReplannedPath(scene, result, configuration, *pdef->getGoal())) << "round " << round;
        EXPECT_GT(result.statistics.nodesReused, 0u) << "round " << round;
        EXPECT_GE(mars->numGraphNodes(), stored) << "the stored paths stay";
        path = result.path;
        along = 0.05;
    }
    EXPECT_EQ(mars->getAlternativePaths().size(), 2u);
    EXPECT_EQ(mars->numReplans(), 4u);
}

// Lazy checks: replanning around a small obstruction checks far fewer states than the graph holds edges' worth
// of motions; the returned path is still valid on the new scene.
TEST(MARS, ChecksLazily)
{
    PointScene scene(2, standardObstacles(2));
    const ob::SpaceInformationPtr &si = scene.getSpaceInformation();
    auto counting = std::make_shared<CountingChecker>(si, si->getStateValidityChecker());
    si->setStateValidityChecker(counting);
    si->setup();

    auto mars = std::make_shared<MARS>(si);
    mars->setNumOtherPaths(2);
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    mars->setProblemDefinition(pdef);
    ASSERT_EQ(mars->solve(workBudget(50000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(pdef);

    // Checking every stored path once on the new scene would cost this many state checks.
    std::size_t everything = 0;
    std::vector<std::shared_ptr<og::PathGeometric>> stored = mars->getAlternativePaths();
    stored.push_back(mars->getInitialPath());
    for (const auto &p : stored)
        for (std::size_t i = 0; i + 1 < p->getStateCount(); ++i)
            everything += si->getStateSpace()->validSegmentCount(p->getState(i), p->getState(i + 1));

    const std::vector<double> configuration = pointAlong(scene, *path, 0.1);
    Obstacle blocker;
    ASSERT_TRUE(blockerAcross(scene, *path, {configuration}, 0.05, blocker));
    scene.addObstacle(blocker);
    const ReplanRequest request = makeRequest(scene, cutPath(scene, *path, 0.1));
    const std::size_t before = counting->count();
    // A budget just large enough for the first route: the search stops as soon as it is reached.
    mars->setConnectionIterations(1);
    const ReplanResult result = mars->replan(request, workBudget(20));
    const std::size_t used = counting->count() - before;
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << toString(result.status);
    EXPECT_TRUE(validReplannedPath(scene, result, configuration, *pdef->getGoal()));
    EXPECT_LT(used, everything) << "state checks " << used << " vs " << everything;
}

// Anytime: on a static scene the cost of the path never increases over calls, and improves.
TEST(MARS, AnytimeCostNeverIncreases)
{
    for (unsigned int dim : {2u, 3u})
    {
        PointScene scene(dim, standardObstacles(dim));
        auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
        mars->setSimplify(false);  // leave room for improvement
        mars->setNumOtherPaths(1);
        auto pdef = scene.makeProblem(standardStart(dim), standardGoal(dim));
        mars->setProblemDefinition(pdef);
        ASSERT_EQ(mars->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto current = solutionPath(pdef);
        const double initial = current->length();
        double cost = initial;
        int improvements = 0;
        for (int call = 0; call < 8; ++call)
        {
            const ReplanRequest request = makeRequest(scene, current);
            ASSERT_FALSE(request.obstructed());
            const ReplanResult result = mars->replan(request, workBudget(1500));
            ASSERT_TRUE(result.status == ReplanStatus::NEW_PATH || result.status == ReplanStatus::KEPT_PATH)
                << toString(result.status);
            if (result.status == ReplanStatus::NEW_PATH)
            {
                EXPECT_TRUE(validReplannedPath(scene, result, standardStart(dim), *pdef->getGoal()));
                EXPECT_LT(result.path->length(), cost);
                current = result.path;
                ++improvements;
            }
            EXPECT_LE(current->length(), cost + 1e-12);
            cost = current->length();
        }
        EXPECT_GE(improvements, 1) << "dim " << dim;
        EXPECT_LT(cost, initial) << "dim " << dim;
        // A straight free path cannot be improved: kept.
        std::vector<double> near = standardGoal(dim);
        near[0] = 0.8;
        const ReplanResult straight =
            mars->replan(makeRequest(scene, makePath(scene, {near, standardGoal(dim)})), workBudget(100));
        EXPECT_EQ(straight.status, ReplanStatus::KEPT_PATH) << toString(straight.status);
    }
}

// Random insertions and removals of obstacles, replanning every step from a configuration moving along the path:
// never an invalid path, the graph stays small, getPlannerData() stays consistent.
TEST(MARS, FuzzGraphStaysConsistent)
{
#ifdef NDEBUG
    constexpr int STEPS = 60;
#else
    constexpr int STEPS = 20;
#endif
    for (unsigned int dim : {2u, 3u})
    {
        PointScene scene(dim, standardObstacles(dim));
        auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
        auto pdef = scene.makeProblem(standardStart(dim), standardGoal(dim));
        mars->setProblemDefinition(pdef);
        ASSERT_EQ(mars->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
        auto current = solutionPath(pdef);
        std::mt19937 gen(77 + dim);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        ObstacleSet moving;
        int newPaths = 0;
        for (int step = 0; step < STEPS; ++step)
        {
            if (current->length() < 0.1)
                current = makePath(scene, {standardStart(dim), standardGoal(dim)});
            const std::vector<double> here = scene.values(current->getState(0));
            if (gen() % 2 == 0 && moving.size() < 5)
            {
                std::array<double, 3> center{0.2 + 0.6 * unit(gen), 0.2 + 0.6 * unit(gen),
                                             dim == 3 ? 0.2 + 0.6 * unit(gen) : 0.0};
                const Obstacle o = gen() % 2 == 0 ?
                                       Obstacle::sphere(center, 0.03 + 0.07 * unit(gen)) :
                                       Obstacle::box(center, {0.02 + 0.06 * unit(gen), 0.02 + 0.06 * unit(gen),
                                                              0.02 + 0.06 * unit(gen)});
                bool clear = true;
                for (const auto &p : {here, standardStart(dim), standardGoal(dim)})
                    clear = clear && o.distance(p.data(), dim) > 0.05;
                if (clear)
                    moving.push_back(o);
            }
            else if (!moving.empty())
                moving.erase(moving.begin() + static_cast<long>(gen() % moving.size()));
            ObstacleSet all = standardObstacles(dim);
            all.insert(all.end(), moving.begin(), moving.end());
            scene.setObstacles(all);

            // Move on along the path only when the stretch ahead is free (exactly: a motion check of a piece of
            // an edge that passed one may fail, its points sampled elsewhere near an obstacle).
            const std::vector<double> ahead = pointAlong(scene, *current, 0.04);
            ob::State *a = scene.allocState(here);
            ob::State *b = scene.allocState(ahead);
            const bool canMove = scene.segmentFree(a, b);
            scene.getSpaceInformation()->freeState(a);
            scene.getSpaceInformation()->freeState(b);
            const auto cut = cutPath(scene, *current, canMove ? 0.04 : 0.0);
            const ReplanRequest request = makeRequest(scene, cut);
            const std::vector<double> configuration = scene.values(request.configuration());
            if (!scene.stateFree(request.configuration()))
            {
                current = cut;
                continue;
            }
            const ReplanResult result = mars->replan(request, workBudget(1500));
            if (result.status == ReplanStatus::NEW_PATH)
            {
                ASSERT_TRUE(validReplannedPath(scene, result, configuration, *pdef->getGoal()))
                    << "dim " << dim << " step " << step;
                current = result.path;
                ++newPaths;
            }
            else
            {
                if (result.status == ReplanStatus::KEPT_PATH)
                {
                    EXPECT_FALSE(request.obstructed());
                }
                current = cut;
            }
            EXPECT_LT(mars->numGraphNodes(), 400u) << "dim " << dim << " step " << step;
        }
        EXPECT_GE(newPaths, 3);
        ob::PlannerData data(scene.getSpaceInformation());
        mars->getPlannerData(data);
        EXPECT_EQ(data.numVertices(), mars->numGraphNodes());
        EXPECT_GE(data.numStartVertices(), 1u);
        EXPECT_GE(data.numGoalVertices(), 1u);
    }
}

// replan() without a solve() first: the request's path is the whole graph, and MARS still finds a way around.
TEST(MARS, ReplanWithoutSolve)
{
    PointScene scene(2, {Obstacle::sphere({0.5, 0.5, 0.0}, 0.1)});
    auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    mars->setProblemDefinition(pdef);
    const ReplanRequest request = makeRequest(scene, makePath(scene, {{0.2, 0.5}, {0.5, 0.5}, standardGoal(2)}));
    ASSERT_TRUE(request.obstructed());
    const ReplanResult result = mars->replan(request, workBudget(5000));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << toString(result.status);
    EXPECT_TRUE(validReplannedPath(scene, result, {0.2, 0.5}, *pdef->getGoal()));
    EXPECT_TRUE(mars->getAlternativePaths().empty());
}

// A new problem definition drops the graph; clear() frees everything; solve works after either.
TEST(MARS, NewProblemAndClearDropTheGraph)
{
    PointScene scene(2, standardObstacles(2));
    auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    mars->setProblemDefinition(pdef);
    ASSERT_EQ(mars->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_GT(mars->numGraphNodes(), 0u);

    auto other = scene.makeProblem({0.1, 0.1}, {0.9, 0.9});
    mars->setProblemDefinition(other);
    EXPECT_EQ(mars->numGraphNodes(), 0u);
    ASSERT_EQ(mars->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(other);
    ASSERT_TRUE(path);
    EXPECT_EQ(scene.values(path->getState(0)), (std::vector<double>{0.1, 0.1}));
    EXPECT_TRUE(scene.pathFree(*path));

    mars->clear();
    EXPECT_EQ(mars->numGraphNodes(), 0u);
    EXPECT_EQ(mars->numReplans(), 0u);
    other->clearSolutionPaths();
    ASSERT_EQ(mars->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(scene.pathFree(*solutionPath(other)));
}

// ptc.terminate() from another thread stops a replan() that would otherwise run on (the goal is enclosed).
TEST(MARS, TerminateFromAnotherThreadStopsReplan)
{
    PointScene scene(2, standardObstacles(2));
    auto mars = std::make_shared<MARS>(scene.getSpaceInformation());
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    mars->setProblemDefinition(pdef);
    ASSERT_EQ(mars->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(pdef);
    ObstacleSet closed = standardObstacles(2);
    for (const Obstacle &wall : enclosure(standardGoal(2), 2))
        closed.push_back(wall);
    scene.setObstacles(closed);
    const ReplanRequest request = makeRequest(scene, cutPath(scene, *path, 0.1));
    ASSERT_TRUE(request.obstructed());

    const ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
    std::thread stopper(
        [&ptc]
        {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            ptc.terminate();
        });
    const ReplanResult result = mars->replan(request, ptc);
    stopper.join();
    EXPECT_EQ(result.status, ReplanStatus::TIMEOUT) << toString(result.status);
}

namespace
{
/** A point with a heading in [0,1]^2 x SO(2) among discs (the heading does not matter for collisions). */
struct PlanarScene
{
    ob::SpaceInformationPtr si;
    std::shared_ptr<std::atomic<int>> discs = std::make_shared<std::atomic<int>>(1);

    explicit PlanarScene(bool se2)
    {
        ob::StateSpacePtr space;
        if (se2)
        {
            auto s = std::make_shared<ob::SE2StateSpace>();
            ob::RealVectorBounds bounds(2);
            bounds.setLow(0.0);
            bounds.setHigh(1.0);
            s->setBounds(bounds);
            space = s;
        }
        else
        {
            // A compound space of unknown type: informed sampling falls back to rejection sampling.
            auto position = std::make_shared<ob::RealVectorStateSpace>(2);
            position->setBounds(0.0, 1.0);
            auto compound = std::make_shared<ob::CompoundStateSpace>();
            compound->addSubspace(position, 1.0);
            compound->addSubspace(std::make_shared<ob::SO2StateSpace>(), 0.2);
            space = compound;
        }
        si = std::make_shared<ob::SpaceInformation>(space);
        auto count = discs;
        const bool isSE2 = se2;
        ob::SpaceInformation *raw = si.get();
        si->setStateValidityChecker(
            [count, isSE2, raw](const ob::State *state)
            {
                if (!raw->satisfiesBounds(state))
                    return false;
                double x, y;
                if (isSE2)
                {
                    x = state->as<ob::SE2StateSpace::StateType>()->getX();
                    y = state->as<ob::SE2StateSpace::StateType>()->getY();
                }
                else
                {
                    const auto *p = state->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0);
                    x = p->values[0];
                    y = p->values[1];
                }
                const double centers[2][2] = {{0.5, 0.5}, {0.5, 0.75}};
                for (int i = 0; i < count->load(); ++i)
                    if (std::hypot(x - centers[i][0], y - centers[i][1]) < 0.12)
                        return false;
                return true;
            });
        si->setStateValidityCheckingResolution(0.005);
        si->setup();
    }

    ob::ScopedState<> state(double x, double y, double yaw) const
    {
        ob::ScopedState<> s(si);
        if (si->getStateSpace()->getType() == ob::STATE_SPACE_SE2)
        {
            s->as<ob::SE2StateSpace::StateType>()->setXY(x, y);
            s->as<ob::SE2StateSpace::StateType>()->setYaw(yaw);
        }
        else
        {
            s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values[0] = x;
            s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0)->values[1] = y;
            s->as<ob::CompoundState>()->as<ob::SO2StateSpace::StateType>(1)->value = yaw;
        }
        return s;
    }
};
}  // namespace

// MARS needs nothing of the space but its SpaceInformation: SE(2) (direct informed sampling) and a compound space
// of unknown type (rejection sampling).
TEST(MARS, WorksOnOtherStateSpaces)
{
    for (bool se2 : {true, false})
    {
        PlanarScene scene(se2);
        auto mars = std::make_shared<MARS>(scene.si);
        auto pdef = std::make_shared<ob::ProblemDefinition>(scene.si);
        pdef->setStartAndGoalStates(scene.state(0.1, 0.5, 0.0), scene.state(0.9, 0.5, 1.0));
        mars->setProblemDefinition(pdef);
        ASSERT_EQ(mars->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION) << "se2 " << se2;
        auto path = solutionPath(pdef);
        ASSERT_TRUE(path);
        EXPECT_TRUE(path->check());

        // Obstruct the path near where it passes the first disc, and replan from a bit along it.
        scene.discs->store(2);
        auto cut = std::make_shared<og::PathGeometric>(*path);
        ReplanRequest request;
        for (std::size_t i = 0; i + 1 < cut->getStateCount(); ++i)
            request.edgeCosts.push_back(scene.si->checkMotion(cut->getState(i), cut->getState(i + 1)) ?
                                            scene.si->distance(cut->getState(i), cut->getState(i + 1)) :
                                            INF);
        request.path = cut;
        request.snapshotRevision = 7;
        const ReplanResult result = mars->replan(request, workBudget(5000));
        if (request.obstructed())
        {
            ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << "se2 " << se2 << ": " << toString(result.status);
        }
        if (result.status == ReplanStatus::NEW_PATH)
        {
            EXPECT_TRUE(scene.si->getStateSpace()->equalStates(result.path->getState(0), cut->getState(0)));
            EXPECT_TRUE(pdef->getGoal()->isSatisfied(result.path->getState(result.path->getStateCount() - 1)));
            for (std::size_t i = 0; i + 1 < result.path->getStateCount(); ++i)
                EXPECT_TRUE(scene.si->checkMotion(result.path->getState(i), result.path->getState(i + 1)));
        }
        EXPECT_EQ(mars->getAlternativePaths().size(), 2u) << "se2 " << se2;
    }
}
// A check that the checker refused at the end of the budget answers invalid; the graph must not take it for a
// blocked node or edge, which it would keep for every later call on the same scene.
TEST(MARS, GraphDoesNotRecordRefusedChecks)
{
    auto space = collision::makeSpaceInformation(robot::RobotModel::makePointRobot(2, 0.05, {-1.0}, {1.0}),
                                                 collision::SceneSnapshot::create({}));
    planners::mars::Graph graph(space.si);
    ob::ScopedState<> a(space.si);
    ob::ScopedState<> b(space.si);
    a[0] = -0.5;
    a[1] = 0.0;
    b[0] = 0.5;
    b[1] = 0.0;
    const auto from = graph.addNode(a.get());
    const auto to = graph.addNode(b.get());
    const auto edge = graph.addEdge(from, to);
    graph.beginCall(1, {7, true});
    collision::FCLStateValidityChecker &checker = *space.checker;
    // The budget is spent; the condition turns true with the first refusal, as a deadline passing mid-check would.
    checker.setCheckBudget(0);
    const ob::PlannerTerminationCondition ptc([&checker] { return checker.getRefusedCheckCount() > 0; });
    std::size_t checks = 0;
    EXPECT_EQ(graph.checkRoute({from, to}, ptc, checks), planners::mars::RouteCheck::INTERRUPTED);
    EXPECT_FALSE(graph.nodeBlocked(from));
    EXPECT_FALSE(graph.checkNode(to, ptc)) << "refused";
    EXPECT_FALSE(graph.nodeBlocked(to));
    EXPECT_FALSE(graph.edgeBlocked(edge));

    checker.resetCheckCount();
    EXPECT_EQ(graph.checkRoute({from, to}, ob::plannerNonTerminatingCondition(), checks),
              planners::mars::RouteCheck::VALID);
    graph.clear();
}
}  // namespace ompl_replan::test
