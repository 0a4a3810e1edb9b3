// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
//
// The conformance suite every replanner passes (OMPL's PlannerTest idea, as a typed GoogleTest suite), and the
// small scenes it runs on: a point in [0,1]^2 or [0,1]^3 among spheres and boxes. Installed with the library;
// the scenes are in the library ompl_replan::testing (CMake: find_package(ompl_replan COMPONENTS testing)).
//
// The one line that runs it on a replanner (a registered name, or anything callable with a SpaceInformationPtr
// that returns a ReplannerPtr), at namespace scope of a test .cpp:
//
//     OMPL_REPLAN_CONFORMANCE(MyReplanner, "MyReplanner", /*reusesNodes=*/true, /*budget=*/5000);
//     OMPL_REPLAN_CONFORMANCE(MyPlugin, ompl_replan::test::fromPlugin("my_plugin.so", "MyReplanner"), false, 5000);
//
// linked to ompl_replan::testing and ompl_replan::testing_main (a main() that fixes OMPL's seed and quietens its
// log, as the suite's success rates assume). The arguments are the traits described next.
//
// The long form, as the in-tree tests write it: a traits struct and one instantiation line
//
//     struct MyReplannerTraits
//     {
//         // Names the instantiation in test names (letters, digits and underscores).
//         static constexpr const char *NAME = "Default";
//         // Allocates the replanner under test, configured as it should be tested.
//         static ompl_replan::planners::ReplannerPtr allocate(const ompl::base::SpaceInformationPtr &si);
//         // True when replan() keeps tree or graph nodes from earlier calls: then the suite requires
//         // ReplanStatistics::nodesReused > 0 after a small change of the scene, else it requires 0.
//         static constexpr bool REUSES_NODES = true;
//         // The work one solve() or replan() may do in these scenes, in evaluations of the termination
//         // condition (one per iteration for OMPL's planners). Pick it so that the success rates hold; the
//         // suite never looks at the clock except as a guard against hangs.
//         static constexpr unsigned int BUDGET = 5000;
//         // Optional: whether replan() must hand at least one path to the problem definition's
//         // intermediate-solution callback before it returns a NEW_PATH (ReportsImprovingPaths); without it,
//         // what the replanner's specs say (canReportIntermediateSolutions).
//         static constexpr bool REPORTS_PATHS = true;
//         // Optional: the most state checks after the termination condition became true, when fewer than
//         // MAX_CHECKS_AFTER_TERMINATION (ReturnsSoonAfterTermination).
//         static constexpr unsigned int MAX_CHECKS_AFTER_TERMINATION = 100;
//     };
//     using MyTypes = ::testing::Types<MyReplannerTraits>;
//     INSTANTIATE_TYPED_TEST_SUITE_P(MyReplanner, ReplannerConformance, MyTypes, ConformanceNames);
//
// (inside namespace ompl_replan::test; in the tree, in a .cpp of tests/planners/ listed in its CMakeLists.txt).
#ifndef OMPL_REPLAN_TESTING_REPLANNER_CONFORMANCE_
#define OMPL_REPLAN_TESTING_REPLANNER_CONFORMANCE_

#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/Replanner.h"
#include "ompl_replan/planners/ReplannerRegistry.h"

#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

namespace ompl_replan::test
{
// ---- the scenes ----

/** \brief A sphere or an axis-aligned box; in [0,1]^2 only the first two coordinates count. */
struct Obstacle
{
    enum class Shape
    {
        SPHERE,
        BOX
    };
    Shape shape{Shape::SPHERE};
    std::array<double, 3> center{};
    /** Radius of a sphere. */
    double radius{0.0};
    /** Half sizes of a box. */
    std::array<double, 3> halfExtents{};

    static Obstacle sphere(const std::array<double, 3> &center, double radius);
    static Obstacle box(const std::array<double, 3> &center, const std::array<double, 3> &halfExtents);

    /** \brief Euclidean distance from \e point (\e dim coordinates) to the obstacle, 0 inside. */
    double distance(const double *point, unsigned int dim) const;
    /** \brief Exactly whether the segment from \e a to \e b meets the (closed) obstacle. */
    bool intersectsSegment(const double *a, const double *b, unsigned int dim) const;
};

using ObstacleSet = std::vector<Obstacle>;

/** \brief Valid: inside the bounds and farther than a margin from every obstacle. Thread-safe; the obstacle set
    can be replaced at any time (an atomically swapped shared pointer, read once per call). */
class ObstacleValidityChecker : public ompl::base::StateValidityChecker
{
public:
    ObstacleValidityChecker(const ompl::base::SpaceInformationPtr &si, double margin);

    bool isValid(const ompl::base::State *state) const override;
    double clearance(const ompl::base::State *state) const override;

    void setObstacles(ObstacleSet obstacles);
    std::shared_ptr<const ObstacleSet> getObstacles() const;
    /** \brief Bumped by every setObstacles(). */
    std::uint64_t getRevision() const;
    /** \brief isValid() calls so far: the work a planner did, whatever the clock says. */
    std::uint64_t getCheckCount() const;

private:
    unsigned int dimension_;
    double margin_;
    std::shared_ptr<const ObstacleSet> obstacles_;  // std::atomic_load / std::atomic_store only
    std::atomic<std::uint64_t> revision_{0};
    mutable std::atomic<std::uint64_t> checks_{0};
};

/** \brief A point robot in [0,1]^dim (dim 2 or 3) among obstacles.

    The planner's checker inflates the obstacles by MARGIN and checks motions every 0.005 of the space's
    extent (a step much shorter than 2 MARGIN), so a motion it accepts never touches an obstacle. The
    verification below is independent of that checker: exact segment-obstacle intersection, as if checked at
    infinitely fine resolution, against the obstacles themselves. */
class PointScene
{
public:
    static constexpr double MARGIN = 0.01;
    static constexpr double RESOLUTION = 0.005;

    explicit PointScene(unsigned int dim, ObstacleSet obstacles = {});

    const ompl::base::SpaceInformationPtr &getSpaceInformation() const
    {
        return si_;
    }
    unsigned int getDimension() const
    {
        return dimension_;
    }
    void setObstacles(ObstacleSet obstacles);
    ObstacleSet getObstacles() const;
    void addObstacle(const Obstacle &obstacle);
    std::uint64_t getRevision() const;
    /** \brief State checks the planner's checker has made so far (ObstacleValidityChecker::getCheckCount()). */
    std::uint64_t getCheckCount() const;

    /** \brief A new state of the scene's space with these coordinates (the first getDimension() of them). */
    ompl::base::State *allocState(const std::vector<double> &values) const;
    std::vector<double> values(const ompl::base::State *state) const;

    /** \brief A problem from \e start to \e goal (a GoalState). */
    ompl::base::ProblemDefinitionPtr makeProblem(const std::vector<double> &start,
                                                 const std::vector<double> &goal) const;

    /** \brief Independent checks (no margin, exact segments). */
    bool stateFree(const double *point) const;
    bool stateFree(const ompl::base::State *state) const;
    bool segmentFree(const ompl::base::State *a, const ompl::base::State *b) const;
    ::testing::AssertionResult pathFree(const ompl::geometric::PathGeometric &path) const;

    /** \brief Distance from \e point to the nearest obstacle (infinity when there is none). */
    double obstacleDistance(const std::vector<double> &point) const;

private:
    unsigned int dimension_;
    ompl::base::SpaceInformationPtr si_;
    std::shared_ptr<ObstacleValidityChecker> checker_;
};

/** \brief Start and goal of the standard problem: (0.1, 0.5[, 0.5]) to (0.9, 0.5[, 0.5]). */
std::vector<double> standardStart(unsigned int dim);
std::vector<double> standardGoal(unsigned int dim);

/** \brief A few fixed obstacles between the standard start and goal, leaving wide passages. */
ObstacleSet standardObstacles(unsigned int dim);

/** \brief 4 to 7 random spheres in the middle of the space, clear of the standard start and goal; the bands
    along the borders of the space stay free, so the standard problem stays solvable. */
ObstacleSet randomObstacles(unsigned int dim, std::mt19937 &gen);

/** \brief Boxes forming a closed shell around \e center (inner half size \e inner, walls \e wall thick). */
ObstacleSet enclosure(const std::vector<double> &center, unsigned int dim, double inner = 0.06, double wall = 0.03);

/** \brief The point at \e arcLength along \e path (clamped to its ends). */
std::vector<double> pointAlong(const PointScene &scene, const ompl::geometric::PathGeometric &path, double arcLength);

/** \brief \e path from the point at \e arcLength on: that point, then the later states. */
std::shared_ptr<ompl::geometric::PathGeometric> cutPath(const PointScene &scene,
                                                        const ompl::geometric::PathGeometric &path, double arcLength);

/** \brief A request as the manager builds it: \e path (starting at the replanning configuration), its edge
    costs by the scene's own motion check (length, or infinity), and the scene's revision. */
planners::ReplanRequest makeRequest(const PointScene &scene, std::shared_ptr<ompl::geometric::PathGeometric> path);

/** \brief A sphere of \e radius centred on \e path at one of a few fractions of its length, chosen so that it
    stays clear of \e keepClear (with a gap) and of the goal (the path's last state). Returns false when none
    of the fractions works. */
bool blockerAcross(const PointScene &scene, const ompl::geometric::PathGeometric &path,
                   const std::vector<std::vector<double>> &keepClear, double radius, Obstacle &blocker);

/** \brief The path through \e points. */
std::shared_ptr<ompl::geometric::PathGeometric> makePath(const PointScene &scene,
                                                         const std::vector<std::vector<double>> &points);

/** \brief A copy of the problem's solution path, or null. */
std::shared_ptr<ompl::geometric::PathGeometric> solutionPath(const ompl::base::ProblemDefinitionPtr &pdef);

/** \brief Every segment of \e path sampled every 1e-3, each sample checked exactly against the obstacles (no
    margin). */
::testing::AssertionResult fineResolutionFree(const PointScene &scene, const ompl::geometric::PathGeometric &path);

/** \brief A termination condition true after \e evaluations evaluations (thread-safe counter), or after
    \e guardSeconds of wall time, a guard against hangs that the tests never rely on. */
ompl::base::PlannerTerminationCondition workBudget(unsigned int evaluations, double guardSeconds = 30.0);

/** \brief A termination condition that a test controls by work: true from its \e evaluations-th evaluation on
    (thread-safe), or after \e guardSeconds of wall time (a guard against hangs). It notes the scene's state-check
    count when it first answers true, so that checksAfter() tells how much a planner checked after it was told to
    stop: the cost of returning late, counted the same on any machine. */
class TerminationProbe
{
public:
    TerminationProbe(const PointScene &scene, unsigned int evaluations, double guardSeconds = 30.0);

    const ompl::base::PlannerTerminationCondition &condition() const
    {
        return condition_;
    }
    /** \brief Whether the condition has answered true. */
    bool triggered() const;
    /** \brief State checks since the condition first answered true (0 before). */
    std::uint64_t checksAfter() const;

    /** \brief What the condition and the probe share (the condition may outlive the probe). */
    struct Shared
    {
        std::atomic<unsigned int> evaluations{0};
        std::atomic<bool> triggered{false};
        std::atomic<std::uint64_t> checksAtTrigger{0};
    };

private:
    const PointScene *scene_;
    std::shared_ptr<Shared> shared_;
    ompl::base::PlannerTerminationCondition condition_;
};

/** \brief The most state checks a replanner may make, over all its threads, after its termination condition became
    true: 5 ms of checking on the Panda among ten spheres (5.6 us a state, docs/benchmarks.md). A round of shortcut
    attempts begun just before the condition, and the re-check of its result, fit in it. */
constexpr unsigned int MAX_CHECKS_AFTER_TERMINATION = 900;

/** \brief Why \e nameAndType cannot be a planner or progress property in OMPL's benchmark log ("sub searches
    INTEGER"), or an empty string when it can: its words but the last must join with '_' to a column name that
    ompl_benchmark_statistics can add to its SQLite database unquoted (letters, digits and underscores, not starting
    with a digit, not an SQL keyword, not one of the columns that Benchmark or the script write themselves), and the
    last word must be one of the log's types (BOOLEAN, INTEGER, REAL, VARCHAR(n)). */
std::string benchmarkPropertyProblem(const std::string &nameAndType);

/** \brief The column that \e nameAndType makes in OMPL's benchmark database: its words but the last, joined by '_'. */
std::string benchmarkColumnName(const std::string &nameAndType);
/** \brief The type of \e nameAndType, its last word (empty for fewer than two words). */
std::string benchmarkPropertyType(const std::string &nameAndType);

/** \brief Why \e value cannot be logged as a property of type \e type (the last word of a property name), or an empty
    string when it can: INTEGER a whole number, REAL a number, inf or nan, BOOLEAN 0 or 1, VARCHAR(n) at most n
    characters without the log's separators. */
std::string benchmarkValueProblem(const std::string &type, const std::string &value);

/** \brief Every property \e planner reports to ompl::tools::Benchmark (its PlannerData's properties, and its progress
    properties sampled now) fits the log: benchmarkPropertyProblem() and benchmarkValueProblem() find nothing, and
    no two properties of a table make the same column. */
::testing::AssertionResult propertiesFitBenchmarkLog(const ompl::base::Planner &planner);

/** \brief Every parameter of \e planner can be read and set by name, as Benchmark's planner configurations and
    applyPlannerParameters() do: its name has no space, '=' or ';', and setParam(name, getParam(name)) is accepted
    and reads back the same. */
::testing::AssertionResult parametersSettableByName(ompl::base::Planner &planner);

/** \brief \e planner's PlannerData, stored and loaded with ompl::base::PlannerDataStorage, comes back with the same
    vertices (states and tags), start and goal vertices and weighted edges; printGraphML() writes a graph. */
::testing::AssertionResult plannerDataRoundTrip(const ompl::base::Planner &planner);

/** \brief \e planner (on \e scene's space) as an OMPL user runs it: set on ompl::geometric::SimpleSetup with the
    standard problem, solve() with \e budget evaluations, simplifySolution(), solve() again (it continues), clear()
    and solve(); every solution and simplified solution free and from the start to the goal. */
::testing::AssertionResult solvesThroughSimpleSetup(const PointScene &scene, const ompl::base::PlannerPtr &planner,
                                                    unsigned int budget);

/** \brief Checks a NEW_PATH result: a path that starts exactly at \e configuration, ends in \e goal and is
    free in \e scene. */
::testing::AssertionResult validReplannedPath(const PointScene &scene, const planners::ReplanResult &result,
                                              const std::vector<double> &configuration, const ompl::base::Goal &goal);

/** \brief Records what a replanner hands to the intermediate-solution callback of \e pdef (which it sets for its
    lifetime, and removes after): each path's states (copied), its cost, the scene's revision when it came, and
    whether it came outside a call (between endCall() and the next beginCall()). Thread-safe, as the callback must
    be for MPRRT's workers. */
class IntermediatePathRecorder
{
public:
    IntermediatePathRecorder(const PointScene &scene, ompl::base::ProblemDefinitionPtr pdef);
    ~IntermediatePathRecorder();
    IntermediatePathRecorder(const IntermediatePathRecorder &) = delete;
    IntermediatePathRecorder &operator=(const IntermediatePathRecorder &) = delete;

    /** \brief One reported path. */
    struct Report
    {
        std::vector<std::vector<double>> states;
        double cost{0.0};
        std::uint64_t revision{0};
    };

    /** \brief A call begins: the reports of the last one are forgotten. */
    void beginCall();
    /** \brief The call has returned: a report from now until the next beginCall() is late. */
    void endCall();
    /** \brief The reports of the current (or last) call, in the order they came. */
    std::vector<Report> reports() const;
    /** \brief Reports that came while no call ran, since construction. */
    std::size_t lateReports() const;

    /** \brief Checks the reports of the last call, of a replanner that plans on \e scene from \e configuration to
        \e goal on the snapshot of \e revision: each starts exactly at \e configuration, ends in \e goal, is free
        (PointScene::pathFree()), came with the revision \e revision and with its length as its cost (the problems
        of the suite have no objective), and is shorter than \e bound and than the report before it; when \e final
        is given (the call's result: a NEW_PATH one, or solve()'s solution), it is no longer than the last report,
        and with \e mustReport there is a report before it. */
    ::testing::AssertionResult checkCall(const std::vector<double> &configuration, const ompl::base::Goal &goal,
                                         std::uint64_t revision, double bound,
                                         const ompl::geometric::PathGeometric *final, bool mustReport) const;

private:
    const PointScene &scene_;
    ompl::base::ProblemDefinitionPtr pdef_;
    mutable std::mutex mutex_;
    std::vector<Report> reports_;
    bool running_{false};
    std::size_t late_{0};
};

/** \brief The most state checks a replanner may make after its termination condition became true:
    Traits::MAX_CHECKS_AFTER_TERMINATION when the traits have it (a replanner that can promise less), else
    MAX_CHECKS_AFTER_TERMINATION. */
template <typename Traits, typename = void>
struct ChecksAfterTermination
{
    static constexpr unsigned int value = MAX_CHECKS_AFTER_TERMINATION;
};
template <typename Traits>
struct ChecksAfterTermination<Traits, std::void_t<decltype(Traits::MAX_CHECKS_AFTER_TERMINATION)>>
{
    static constexpr unsigned int value = Traits::MAX_CHECKS_AFTER_TERMINATION;
};

/** \brief Whether a replanner must hand at least one intermediate path to the callback before it returns a new
    path: Traits::REPORTS_PATHS when the traits have it, else what the replanner's specs say
    (canReportIntermediateSolutions). */
template <typename Traits, typename = void>
struct MustReportPaths
{
    static bool get(const planners::Replanner &replanner)
    {
        return replanner.getSpecs().canReportIntermediateSolutions;
    }
};
template <typename Traits>
struct MustReportPaths<Traits, std::void_t<decltype(Traits::REPORTS_PATHS)>>
{
    static bool get(const planners::Replanner & /*replanner*/)
    {
        return Traits::REPORTS_PATHS;
    }
};

// ---- the suite ----

/** \brief Names the instantiations after Traits::NAME. */
struct ConformanceNames
{
    template <typename Traits>
    static std::string GetName(int /*index*/)
    {
        return Traits::NAME;
    }
};

/** \brief Fixture of the conformance suite; \e Traits as described at the top of this file. */
template <typename Traits>
class ReplannerConformance : public ::testing::Test
{
protected:
    /** A scene, a replanner on it, and the standard problem set. */
    struct Case
    {
        std::unique_ptr<PointScene> scene;
        planners::ReplannerPtr replanner;
        ompl::base::ProblemDefinitionPtr pdef;
    };

    static Case makeCase(unsigned int dim, ObstacleSet obstacles)
    {
        Case c;
        c.scene = std::make_unique<PointScene>(dim, std::move(obstacles));
        c.replanner = Traits::allocate(c.scene->getSpaceInformation());
        c.pdef = c.scene->makeProblem(standardStart(dim), standardGoal(dim));
        c.replanner->setProblemDefinition(c.pdef);
        return c;
    }

    static ompl::base::PlannerTerminationCondition budget()
    {
        return workBudget(Traits::BUDGET);
    }

    /** solve() with the budget; the exact solution path, or null. */
    static std::shared_ptr<ompl::geometric::PathGeometric> solveExact(Case &c)
    {
        const ompl::base::PlannerStatus status = c.replanner->solve(budget());
        if (status != ompl::base::PlannerStatus::EXACT_SOLUTION || !c.pdef->hasExactSolution())
            return nullptr;
        auto path = std::dynamic_pointer_cast<ompl::geometric::PathGeometric>(c.pdef->getSolutionPath());
        return path ? std::make_shared<ompl::geometric::PathGeometric>(*path) : nullptr;
    }

    /** Puts a sphere across \e path after \e confArcLength and returns the request from there (null when no
        blocker could be placed, which the standard scenes never cause). */
    static std::shared_ptr<planners::ReplanRequest> obstruct(Case &c, const ompl::geometric::PathGeometric &path,
                                                             double confArcLength, double radius)
    {
        const std::vector<double> configuration = pointAlong(*c.scene, path, confArcLength);
        Obstacle blocker;
        if (!blockerAcross(*c.scene, path, {configuration, standardStart(c.scene->getDimension())}, radius, blocker))
            return nullptr;
        c.scene->addObstacle(blocker);
        return std::make_shared<planners::ReplanRequest>(makeRequest(*c.scene, cutPath(*c.scene, path, confArcLength)));
    }
};

TYPED_TEST_SUITE_P(ReplannerConformance);

// Plain OMPL use: solve, solve again (resume), clear, solve again.
TYPED_TEST_P(ReplannerConformance, SolveResumeClearSolve)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto c = this->makeCase(dim, standardObstacles(dim));
        auto first = this->solveExact(c);
        ASSERT_TRUE(first) << "dim " << dim;
        EXPECT_TRUE(c.scene->pathFree(*first)) << "dim " << dim;
        EXPECT_EQ(c.scene->values(first->getState(0)), standardStart(dim));
        EXPECT_TRUE(c.pdef->getGoal()->isSatisfied(first->getState(first->getStateCount() - 1)));

        auto resumed = this->solveExact(c);
        ASSERT_TRUE(resumed) << "dim " << dim;
        EXPECT_TRUE(c.scene->pathFree(*resumed)) << "dim " << dim;

        c.replanner->clear();
        c.pdef->clearSolutionPaths();
        auto again = this->solveExact(c);
        ASSERT_TRUE(again) << "dim " << dim;
        EXPECT_TRUE(c.scene->pathFree(*again)) << "dim " << dim;
    }
}

// A budget that is already spent: solve() and replan() return at once with a status, and the replanner works
// afterwards.
TYPED_TEST_P(ReplannerConformance, TinyBudgetReturnsStatus)
{
    const unsigned int dim = 2;
    auto c = this->makeCase(dim, standardObstacles(dim));
    const ompl::base::PlannerStatus status = c.replanner->solve(ompl::base::plannerAlwaysTerminatingCondition());
    EXPECT_TRUE(status == ompl::base::PlannerStatus::TIMEOUT ||
                status == ompl::base::PlannerStatus::APPROXIMATE_SOLUTION ||
                status == ompl::base::PlannerStatus::EXACT_SOLUTION)
        << status.asString();
    if (status == ompl::base::PlannerStatus::EXACT_SOLUTION)
    {
        auto path = std::dynamic_pointer_cast<ompl::geometric::PathGeometric>(c.pdef->getSolutionPath());
        ASSERT_TRUE(path);
        EXPECT_TRUE(c.scene->pathFree(*path));
    }

    auto path = this->solveExact(c);
    ASSERT_TRUE(path);
    auto request = this->obstruct(c, *path, 0.1, 0.1);
    ASSERT_TRUE(request);
    const std::vector<double> configuration = c.scene->values(request->configuration());
    planners::ReplanResult tiny = c.replanner->replan(*request, ompl::base::plannerAlwaysTerminatingCondition());
    EXPECT_NE(tiny.status, planners::ReplanStatus::KEPT_PATH) << "the request's path is obstructed";
    if (tiny.status == planners::ReplanStatus::NEW_PATH)
    {
        EXPECT_TRUE(validReplannedPath(*c.scene, tiny, configuration, *c.pdef->getGoal()));
    }

    planners::ReplanResult next = c.replanner->replan(*request, this->budget());
    ASSERT_EQ(next.status, planners::ReplanStatus::NEW_PATH) << toString(next.status);
    EXPECT_TRUE(validReplannedPath(*c.scene, next, configuration, *c.pdef->getGoal()));
}

// getPlannerData() after solve(): a non-empty graph whose edges join valid states.
TYPED_TEST_P(ReplannerConformance, PlannerDataIsConsistent)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto c = this->makeCase(dim, standardObstacles(dim));
        ASSERT_TRUE(this->solveExact(c));
        ompl::base::PlannerData data(c.scene->getSpaceInformation());
        c.replanner->getPlannerData(data);
        EXPECT_GT(data.numVertices(), 0u);
        EXPECT_GT(data.numEdges(), 0u);
        EXPECT_GE(data.numStartVertices(), 1u);
        for (unsigned int v = 0; v < data.numVertices(); ++v)
        {
            std::vector<unsigned int> out;
            data.getEdges(v, out);
            for (unsigned int w : out)
            {
                ASSERT_LT(w, data.numVertices());
                EXPECT_TRUE(c.scene->stateFree(data.getVertex(v).getState())) << "vertex " << v;
                EXPECT_TRUE(c.scene->stateFree(data.getVertex(w).getState())) << "vertex " << w;
            }
        }
    }
}

// An obstacle put across the current path: the new path starts exactly at the replanning configuration, ends at
// the goal and is free of the new obstacle set; then once more from the new path.
TYPED_TEST_P(ReplannerConformance, ReplanAfterObstruction)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto c = this->makeCase(dim, standardObstacles(dim));
        auto path = this->solveExact(c);
        ASSERT_TRUE(path);
        for (int round = 0; round < 2; ++round)
        {
            auto request = this->obstruct(c, *path, 0.12, 0.1);
            ASSERT_TRUE(request);
            ASSERT_TRUE(request->obstructed());
            const std::vector<double> configuration = c.scene->values(request->configuration());
            planners::ReplanResult result = c.replanner->replan(*request, this->budget());
            request.reset();  // the result must not refer to the request
            ASSERT_EQ(result.status, planners::ReplanStatus::NEW_PATH)
                << "dim " << dim << " round " << round << ": " << toString(result.status);
            EXPECT_TRUE(validReplannedPath(*c.scene, result, configuration, *c.pdef->getGoal()))
                << "dim " << dim << " round " << round;
            path = result.path;
        }
    }
}

// A replanning configuration inside an obstacle: FAILED.
TYPED_TEST_P(ReplannerConformance, InvalidConfigurationFails)
{
    const unsigned int dim = 2;
    auto c = this->makeCase(dim, standardObstacles(dim));
    auto path = this->solveExact(c);
    ASSERT_TRUE(path);
    auto cut = cutPath(*c.scene, *path, 0.15);
    const std::vector<double> configuration = c.scene->values(cut->getState(0));
    c.scene->addObstacle(Obstacle::sphere({configuration[0], configuration[1], 0.0}, 0.03));
    planners::ReplanRequest request = makeRequest(*c.scene, cut);
    planners::ReplanResult result = c.replanner->replan(request, this->budget());
    EXPECT_EQ(result.status, planners::ReplanStatus::FAILED) << toString(result.status);
}

// Misuse: replan() without a problem definition throws ompl_replan::Exception.
TYPED_TEST_P(ReplannerConformance, ReplanWithoutProblemThrows)
{
    PointScene scene(2, standardObstacles(2));
    planners::ReplannerPtr replanner = TypeParam::allocate(scene.getSpaceInformation());
    auto path = std::make_shared<ompl::geometric::PathGeometric>(scene.getSpaceInformation());
    ompl::base::State *start = scene.allocState(standardStart(2));
    ompl::base::State *goal = scene.allocState(standardGoal(2));
    path->append(start);
    path->append(goal);
    scene.getSpaceInformation()->freeState(start);
    scene.getSpaceInformation()->freeState(goal);
    EXPECT_THROW(replanner->replan(makeRequest(scene, path), this->budget()), ompl_replan::Exception);
}

// The goal enclosed by obstacles: FAILED or TIMEOUT within the budget; once the enclosure is gone the next
// replan succeeds.
TYPED_TEST_P(ReplannerConformance, EnclosedGoalFailsThenRecovers)
{
    for (unsigned int dim : {2u, 3u})
    {
        auto c = this->makeCase(dim, standardObstacles(dim));
        auto path = this->solveExact(c);
        ASSERT_TRUE(path);
        const ObstacleSet open = c.scene->getObstacles();
        ObstacleSet closed = open;
        for (const Obstacle &wall : enclosure(standardGoal(dim), dim))
            closed.push_back(wall);
        c.scene->setObstacles(closed);

        auto cut = cutPath(*c.scene, *path, 0.1);
        const std::vector<double> configuration = c.scene->values(cut->getState(0));
        ASSERT_TRUE(c.scene->stateFree(cut->getState(0)));
        planners::ReplanRequest request = makeRequest(*c.scene, cut);
        ASSERT_TRUE(request.obstructed());
        planners::ReplanResult blocked = c.replanner->replan(request, this->budget());
        EXPECT_TRUE(blocked.status == planners::ReplanStatus::FAILED ||
                    blocked.status == planners::ReplanStatus::TIMEOUT)
            << "dim " << dim << ": " << toString(blocked.status);

        c.scene->setObstacles(open);
        request = makeRequest(*c.scene, cut);
        planners::ReplanResult freed = c.replanner->replan(request, this->budget());
        // The cut path is free again: keeping it is as good as a new path.
        ASSERT_TRUE(freed.status == planners::ReplanStatus::NEW_PATH ||
                    freed.status == planners::ReplanStatus::KEPT_PATH)
            << "dim " << dim << ": " << toString(freed.status);
        if (freed.status == planners::ReplanStatus::NEW_PATH)
        {
            EXPECT_TRUE(validReplannedPath(*c.scene, freed, configuration, *c.pdef->getGoal())) << "dim " << dim;
        }

        // Obstructed once more by a sphere: a new path must come.
        auto again = this->obstruct(c, *cut, 0.0, 0.1);
        ASSERT_TRUE(again);
        planners::ReplanResult recovered = c.replanner->replan(*again, this->budget());
        ASSERT_EQ(recovered.status, planners::ReplanStatus::NEW_PATH)
            << "dim " << dim << ": " << toString(recovered.status);
        EXPECT_TRUE(validReplannedPath(*c.scene, recovered, configuration, *c.pdef->getGoal())) << "dim " << dim;
    }
}

// Seeded random insertions and removals of obstacles while the configuration moves along the path, replanning
// as the manager would (when obstructed, or every step for the CONTINUOUS trigger): no crash, no invalid path,
// and paths keep coming.
TYPED_TEST_P(ReplannerConformance, FuzzObstacleChanges)
{
    constexpr double STEP = 0.05;
#ifdef NDEBUG
    constexpr int STEPS = 30;
#else
    constexpr int STEPS = 12;  // a plugin's tests built without optimization
#endif
    for (unsigned int dim : {2u, 3u})
    {
        auto c = this->makeCase(dim, standardObstacles(dim));
        const ObstacleSet fixed = c.scene->getObstacles();
        auto current = this->solveExact(c);
        ASSERT_TRUE(current);
        std::mt19937 gen(1000 + dim);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        ObstacleSet moving;
        int newPaths = 0;
        const std::vector<double> start = standardStart(dim);
        const std::vector<double> goal = standardGoal(dim);
        for (int step = 0; step < STEPS; ++step)
        {
            // Where the robot is now, and where it will be after this step when its path ahead is free.
            const std::vector<double> here = c.scene->values(current->getState(0));
            const std::vector<double> ahead = pointAlong(*c.scene, *current, STEP);

            // Insert a sphere anywhere, or across the path ahead, or remove one.
            const unsigned int op = gen() % 3;
            if (op < 2 && moving.size() < 4)
            {
                for (int attempt = 0; attempt < 20; ++attempt)
                {
                    std::array<double, 3> center{0.15 + 0.7 * unit(gen), 0.15 + 0.7 * unit(gen),
                                                 dim == 3 ? 0.15 + 0.7 * unit(gen) : 0.0};
                    if (op == 1)
                    {
                        const std::vector<double> onPath =
                            pointAlong(*c.scene, *current, (0.2 + 0.6 * unit(gen)) * current->length());
                        for (unsigned int i = 0; i < dim; ++i)
                            center[i] = onPath[i] + 0.1 * (unit(gen) - 0.5);
                    }
                    const Obstacle sphere = Obstacle::sphere(center, 0.04 + 0.08 * unit(gen));
                    const double gap = PointScene::MARGIN + 0.03;
                    bool clear = true;
                    for (const auto &point : {here, ahead, start, goal})
                        clear = clear && sphere.distance(point.data(), dim) > gap;
                    if (clear)
                    {
                        moving.push_back(sphere);
                        break;
                    }
                }
            }
            else if (!moving.empty())
                moving.erase(moving.begin() + static_cast<long>(gen() % moving.size()));
            ObstacleSet all = fixed;
            all.insert(all.end(), moving.begin(), moving.end());
            c.scene->setObstacles(all);

            std::shared_ptr<ompl::geometric::PathGeometric> cut;
            if (current->length() < 2.0 * STEP)
            {
                // At the goal: start over from the start along the straight line, obstructed or not.
                cut = std::make_shared<ompl::geometric::PathGeometric>(c.scene->getSpaceInformation());
                ompl::base::State *s = c.scene->allocState(start);
                ompl::base::State *g = c.scene->allocState(goal);
                cut->append(s);
                cut->append(g);
                c.scene->getSpaceInformation()->freeState(s);
                c.scene->getSpaceInformation()->freeState(g);
            }
            else
            {
                // Move only when the stretch ahead is free.
                ompl::base::State *a = c.scene->allocState(here);
                ompl::base::State *b = c.scene->allocState(ahead);
                const bool canMove = c.scene->getSpaceInformation()->checkMotion(a, b);
                c.scene->getSpaceInformation()->freeState(a);
                c.scene->getSpaceInformation()->freeState(b);
                cut = cutPath(*c.scene, *current, canMove ? STEP : 0.0);
            }
            const planners::ReplanRequest request = makeRequest(*c.scene, cut);
            const std::vector<double> configuration = c.scene->values(request.configuration());
            if (c.replanner->getTrigger() == planners::ReplanTrigger::ON_OBSTRUCTION && !request.obstructed())
            {
                current = cut;
                continue;
            }
            const planners::ReplanResult result = c.replanner->replan(request, this->budget());
            switch (result.status)
            {
                case planners::ReplanStatus::NEW_PATH:
                    ASSERT_TRUE(validReplannedPath(*c.scene, result, configuration, *c.pdef->getGoal()))
                        << "dim " << dim << " step " << step;
                    current = result.path;
                    ++newPaths;
                    break;
                case planners::ReplanStatus::KEPT_PATH:
                    EXPECT_FALSE(request.obstructed()) << "dim " << dim << " step " << step;
                    current = cut;
                    break;
                case planners::ReplanStatus::FAILED:
                case planners::ReplanStatus::TIMEOUT:
                    current = cut;
                    break;
            }
        }
        EXPECT_GE(newPaths, STEPS / 10) << "dim " << dim << ", " << STEPS << " steps";  // 3 of 30 steps
    }
}

// Success rates over fixed seeds on random small scenes: solve(), then replan() after an obstruction. Only the
// counts are asserted.
TYPED_TEST_P(ReplannerConformance, SuccessRates)
{
#ifdef NDEBUG
    constexpr int TRIALS = 20;
#else
    constexpr int TRIALS = 6;
#endif
    constexpr double MIN_RATE = 0.9;
    int solved = 0;
    int replanned = 0;
    int attempted = 0;
    for (int trial = 0; trial < TRIALS; ++trial)
    {
        const unsigned int dim = trial % 2 == 0 ? 2 : 3;
        std::mt19937 gen(static_cast<std::mt19937::result_type>(trial));
        auto c = this->makeCase(dim, randomObstacles(dim, gen));
        auto path = this->solveExact(c);
        if (!path)
            continue;
        EXPECT_TRUE(c.scene->pathFree(*path)) << "trial " << trial;
        ++solved;
        auto request = this->obstruct(c, *path, 0.12, 0.08);
        if (!request)
            continue;
        ++attempted;
        const std::vector<double> configuration = c.scene->values(request->configuration());
        const planners::ReplanResult result = c.replanner->replan(*request, this->budget());
        if (result.status == planners::ReplanStatus::NEW_PATH)
        {
            EXPECT_TRUE(validReplannedPath(*c.scene, result, configuration, *c.pdef->getGoal())) << "trial " << trial;
            ++replanned;
        }
    }
    this->RecordProperty("solved", solved);
    this->RecordProperty("attempted", attempted);
    this->RecordProperty("replanned", replanned);
    EXPECT_GE(solved, static_cast<int>(MIN_RATE * TRIALS)) << "solve() succeeded " << solved << "/" << TRIALS;
    EXPECT_GE(attempted, static_cast<int>(MIN_RATE * solved)) << "blockers placed " << attempted << "/" << solved;
    EXPECT_GE(replanned, static_cast<int>(MIN_RATE * attempted))
        << "replan() succeeded " << replanned << "/" << attempted;
}

// Tree reuse: after a small change, a replanner that says it reuses nodes reports some; one that does not
// reports none.
TYPED_TEST_P(ReplannerConformance, TreeReuse)
{
    const unsigned int dim = 2;
    auto c = this->makeCase(dim, standardObstacles(dim));
    auto path = this->solveExact(c);
    ASSERT_TRUE(path);
    auto request = this->obstruct(c, *path, 0.12, 0.05);
    ASSERT_TRUE(request);
    const std::vector<double> configuration = c.scene->values(request->configuration());
    const planners::ReplanResult result = c.replanner->replan(*request, this->budget());
    ASSERT_EQ(result.status, planners::ReplanStatus::NEW_PATH) << toString(result.status);
    EXPECT_TRUE(validReplannedPath(*c.scene, result, configuration, *c.pdef->getGoal()));
    if (TypeParam::REUSES_NODES)
    {
        EXPECT_GT(result.statistics.nodesReused, 0u);
    }
    else
    {
        EXPECT_EQ(result.statistics.nodesReused, 0u);
    }
}

// The termination condition is obeyed at once: after it first answers true, solve() and replan() make at most
// MAX_CHECKS_AFTER_TERMINATION state checks (or the traits' own, ChecksAfterTermination) before they return (final
// simplification and cleanup included), whichever phase the condition interrupts. Counted in checks, not seconds, so
// that no machine is too slow for it.
TYPED_TEST_P(ReplannerConformance, ReturnsSoonAfterTermination)
{
    const unsigned int dim = 2;
    unsigned int interrupted = 0;
    for (unsigned int evaluations :
         {1u, 3u, 10u, 30u, 100u, TypeParam::BUDGET / 20, TypeParam::BUDGET / 5, TypeParam::BUDGET})
    {
        auto c = this->makeCase(dim, standardObstacles(dim));
        const TerminationProbe solving(*c.scene, evaluations);
        c.replanner->solve(solving.condition());
        if (solving.triggered())
        {
            ++interrupted;
            EXPECT_LE(solving.checksAfter(), ChecksAfterTermination<TypeParam>::value)
                << "solve() stopped after " << evaluations << " evaluations";
        }
        c.pdef->clearSolutionPaths();
        auto path = this->solveExact(c);
        ASSERT_TRUE(path);
        auto request = this->obstruct(c, *path, 0.12, 0.1);
        ASSERT_TRUE(request);
        const TerminationProbe replanning(*c.scene, evaluations);
        c.replanner->replan(*request, replanning.condition());
        if (replanning.triggered())
        {
            ++interrupted;
            EXPECT_LE(replanning.checksAfter(), ChecksAfterTermination<TypeParam>::value)
                << "replan() stopped after " << evaluations << " evaluations";
        }
    }
    EXPECT_GT(interrupted, 0u) << "no call ran until its condition";
}

// Intermediate paths (IntermediatePaths, OMPL's intermediate-solution callback): every path a replanner hands out
// during solve() and replan() starts exactly at the configuration (the start), ends in the goal, is free on the
// snapshot the request cites and is shorter than the one before it (and, on a free request, than the current
// path); a NEW_PATH result is no longer than the last report, and a replanner that reports (MustReportPaths) has
// reported before it returns one. No report comes after a call has returned.
TYPED_TEST_P(ReplannerConformance, ReportsImprovingPaths)
{
    constexpr double INF = std::numeric_limits<double>::infinity();
    unsigned int newPaths = 0;
    std::size_t reported = 0;
    for (unsigned int dim : {2u, 3u})
    {
        auto c = this->makeCase(dim, standardObstacles(dim));
        const bool mustReport = MustReportPaths<TypeParam>::get(*c.replanner);
        IntermediatePathRecorder recorder(*c.scene, c.pdef);
        const ompl::base::Goal &goal = *c.pdef->getGoal();

        recorder.beginCall();
        auto path = this->solveExact(c);
        recorder.endCall();
        ASSERT_TRUE(path) << "dim " << dim;
        EXPECT_TRUE(recorder.checkCall(standardStart(dim), goal, c.scene->getRevision(), INF, path.get(), false))
            << "dim " << dim << ", solve()";
        reported += recorder.reports().size();

        for (int round = 0; round < 2; ++round)
        {
            auto request = this->obstruct(c, *path, 0.12, 0.1);
            ASSERT_TRUE(request);
            ASSERT_TRUE(request->obstructed());
            const std::vector<double> configuration = c.scene->values(request->configuration());
            recorder.beginCall();
            const planners::ReplanResult result = c.replanner->replan(*request, this->budget());
            recorder.endCall();
            const bool isNew = result.status == planners::ReplanStatus::NEW_PATH && result.path;
            EXPECT_TRUE(recorder.checkCall(configuration, goal, request->snapshotRevision, INF,
                                           isNew ? result.path.get() : nullptr, mustReport))
                << "dim " << dim << " round " << round << ", obstructed: " << toString(result.status);
            reported += recorder.reports().size();
            if (!isNew)
                break;
            ++newPaths;
            path = result.path;
        }

        // A free request: only paths shorter than the current one may come (the others are no result).
        if (c.replanner->getTrigger() == planners::ReplanTrigger::CONTINUOUS)
        {
            const planners::ReplanRequest request = makeRequest(*c.scene, cutPath(*c.scene, *path, 0.05));
            if (!request.obstructed())
            {
                const std::vector<double> configuration = c.scene->values(request.configuration());
                recorder.beginCall();
                const planners::ReplanResult result = c.replanner->replan(request, this->budget());
                recorder.endCall();
                const bool isNew = result.status == planners::ReplanStatus::NEW_PATH && result.path;
                EXPECT_TRUE(recorder.checkCall(configuration, goal, request.snapshotRevision, request.cost(),
                                               isNew ? result.path.get() : nullptr, mustReport))
                    << "dim " << dim << ", free: " << toString(result.status);
                reported += recorder.reports().size();
            }
        }
        EXPECT_EQ(recorder.lateReports(), 0u) << "dim " << dim << ": paths reported after a call returned";
    }
    this->RecordProperty("reported", static_cast<int>(reported));
    EXPECT_GT(newPaths, 0u);
}

// What ompl::tools::Benchmark and ompl_benchmark_statistics read from a replanner: properties that make valid
// columns with values of their type, after solve() and after replan(); parameters settable by name.
TYPED_TEST_P(ReplannerConformance, FitsOMPLBenchmark)
{
    const unsigned int dim = 2;
    auto c = this->makeCase(dim, standardObstacles(dim));
    EXPECT_TRUE(propertiesFitBenchmarkLog(*c.replanner));  // before any call
    auto path = this->solveExact(c);
    ASSERT_TRUE(path);
    EXPECT_TRUE(propertiesFitBenchmarkLog(*c.replanner));
    auto request = this->obstruct(c, *path, 0.12, 0.1);
    ASSERT_TRUE(request);
    c.replanner->replan(*request, this->budget());
    EXPECT_TRUE(propertiesFitBenchmarkLog(*c.replanner));
    EXPECT_TRUE(parametersSettableByName(*c.replanner));
}

// OMPL's contract for solve(): called again without clear(), a planner goes on from where it stopped. After two
// calls cut short before they found a solution, the second has kept every vertex of the first (a restart would lose
// them).
TYPED_TEST_P(ReplannerConformance, RepeatedSolveContinues)
{
    unsigned int cutShort = 0;
    for (unsigned int dim : {2u, 3u})
        for (unsigned int evaluations : {5u, 20u, 60u})
        {
            auto c = this->makeCase(dim, standardObstacles(dim));
            const ompl::base::PlannerStatus first = c.replanner->solve(workBudget(evaluations));
            if (first == ompl::base::PlannerStatus::EXACT_SOLUTION)
                continue;
            ++cutShort;
            ompl::base::PlannerData before(c.scene->getSpaceInformation());
            c.replanner->getPlannerData(before);
            std::vector<std::vector<double>> kept;
            for (unsigned int v = 0; v < before.numVertices(); ++v)
                kept.push_back(c.scene->values(before.getVertex(v).getState()));
            if (c.replanner->solve(workBudget(evaluations)) == ompl::base::PlannerStatus::EXACT_SOLUTION)
                continue;
            ompl::base::PlannerData after(c.scene->getSpaceInformation());
            c.replanner->getPlannerData(after);
            std::vector<std::vector<double>> now;
            for (unsigned int v = 0; v < after.numVertices(); ++v)
                now.push_back(c.scene->values(after.getVertex(v).getState()));
            std::sort(now.begin(), now.end());
            std::size_t lost = 0;
            for (const auto &vertex : kept)
                lost += std::binary_search(now.begin(), now.end(), vertex) ? 0 : 1;
            EXPECT_EQ(lost, 0u) << "dim " << dim << ", " << evaluations << " evaluations: " << lost << " of "
                                << kept.size() << " vertices gone after the second solve()";
        }
    if (cutShort == 0)
        GTEST_SKIP() << "every first solve() found a solution";
}

// The rest of an OMPL user's path: SimpleSetup, and the tree or graph through PlannerDataStorage and GraphML.
TYPED_TEST_P(ReplannerConformance, WorksWithOMPLTools)
{
    for (unsigned int dim : {2u, 3u})
    {
        PointScene scene(dim, standardObstacles(dim));
        EXPECT_TRUE(
            solvesThroughSimpleSetup(scene, TypeParam::allocate(scene.getSpaceInformation()), TypeParam::BUDGET))
            << "dim " << dim;
        auto c = this->makeCase(dim, standardObstacles(dim));
        auto path = this->solveExact(c);
        ASSERT_TRUE(path);
        EXPECT_TRUE(plannerDataRoundTrip(*c.replanner)) << "dim " << dim << ", after solve()";
        auto request = this->obstruct(c, *path, 0.12, 0.1);
        ASSERT_TRUE(request);
        c.replanner->replan(*request, this->budget());
        EXPECT_TRUE(plannerDataRoundTrip(*c.replanner)) << "dim " << dim << ", after replan()";
    }
}

REGISTER_TYPED_TEST_SUITE_P(ReplannerConformance, SolveResumeClearSolve, TinyBudgetReturnsStatus,
                            PlannerDataIsConsistent, ReplanAfterObstruction, InvalidConfigurationFails,
                            ReplanWithoutProblemThrows, EnclosedGoalFailsThenRecovers, FuzzObstacleChanges,
                            SuccessRates, TreeReuse, ReturnsSoonAfterTermination, FitsOMPLBenchmark,
                            RepeatedSolveContinues, WorksWithOMPLTools, ReportsImprovingPaths);

// ---- the one-line form ----

/** \brief An allocator that loads the plugin \e file (planners::loadReplannerPlugin(), once) and allocates its
    replanner \e name; for OMPL_REPLAN_CONFORMANCE(). A plugin that cannot be loaded fails the test that
    allocates, with the loader's message. */
planners::ReplannerAllocator fromPlugin(const std::string &file, const std::string &name);

/** \brief The replanner \e replanner stands for: allocateReplanner(\e replanner, \e si) for a name, else
    \e replanner(\e si). */
template <typename R>
planners::ReplannerPtr allocateForConformance(const R &replanner, const ompl::base::SpaceInformationPtr &si)
{
    if constexpr (std::is_convertible_v<const R &, std::string>)
        return planners::allocateReplanner(replanner, si);
    else
        return replanner(si);
}
}  // namespace ompl_replan::test

/** \brief Runs the conformance suite on a replanner, at namespace scope: \e Name names the tests (letters, digits,
    underscores), \e replanner is a registered name or a callable (const ompl::base::SpaceInformationPtr &) ->
    ReplannerPtr, \e reusesNodes and \e budget are the traits REUSES_NODES and BUDGET described at the top. */
#define OMPL_REPLAN_CONFORMANCE(Name, replanner, reusesNodes, budget)                                             \
    namespace ompl_replan::test                                                                                    \
    {                                                                                                              \
    struct ConformanceTraits_##Name                                                                                \
    {                                                                                                              \
        static constexpr const char *NAME = #Name;                                                                 \
        static constexpr bool REUSES_NODES = (reusesNodes);                                                        \
        static constexpr unsigned int BUDGET = (budget);                                                           \
        static planners::ReplannerPtr allocate(const ompl::base::SpaceInformationPtr &si)                          \
        {                                                                                                          \
            return allocateForConformance((replanner), si);                                                        \
        }                                                                                                          \
    };                                                                                                             \
    INSTANTIATE_TYPED_TEST_SUITE_P(Name, ReplannerConformance, ::testing::Types<ConformanceTraits_##Name>,         \
                                   ConformanceNames);                                                              \
    }                                                                                                              \
    static_assert(true, "a semicolon after OMPL_REPLAN_CONFORMANCE()")

#endif
