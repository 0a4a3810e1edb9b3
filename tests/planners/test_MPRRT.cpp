// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
//
// MPRRT: the conformance suite, plus what its threads add: the result is the best of the threads' results,
// statistics merged after the join, paths valid at a fine resolution, fuzzing across thread counts, success
// rates, preemption from another thread with no thread left behind, exceptions from workers, shared goals,
// other state spaces. Built twice: into test_planners (suite MPRRT, label "unit") and alone as test_mprrt (suite
// MPRRTThreads, label "threads"), which CI runs under ThreadSanitizer; under TSan the loops are shorter.
#include "ompl_replan/collision/SpaceInformation.h"
#include "ompl_replan/planners/MPRRT.h"
#include "ompl_replan/planners/ReplannerRegistry.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/String.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#if defined(__SANITIZE_THREAD__)
#define OMPL_REPLAN_TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define OMPL_REPLAN_TEST_TSAN 1
#endif
#endif

// Built into two executables (see the top of the file): distinct suite names give CTest distinct tests, each with
// the label of its executable.
#ifdef OMPL_REPLAN_TEST_MPRRT_ALONE
#define MPRRT_SUITE MPRRTThreads
#else
#define MPRRT_SUITE MPRRT
#endif

namespace ob = ompl::base;
namespace og = ompl::geometric;
using ompl_replan::planners::MPRRT;
using ompl_replan::planners::ReplannerPtr;
using ompl_replan::planners::ReplanRequest;
using ompl_replan::planners::ReplanResult;
using ompl_replan::planners::ReplanStatus;
using ompl_replan::planners::ReplanTrigger;

namespace ompl_replan::test
{
namespace
{
// Loop lengths: shorter under ThreadSanitizer (5 to 15 times slower) and in Debug builds.
#if defined(OMPL_REPLAN_TEST_TSAN) || !defined(NDEBUG)
constexpr int REPEAT = 4;
#else
constexpr int REPEAT = 20;
#endif

/** RRT workers (the reference's inner planner), more threads than this machine may have cores, restarts, the
    CONTINUOUS trigger: the defaults but for the inner planner and the thread count. */
struct MPRRTRRT
{
    static constexpr const char *NAME = "RRT";
    static constexpr bool REUSES_NODES = false;
    static constexpr bool REPORTS_PATHS = true;
    static constexpr unsigned int BUDGET = 6000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        auto replanner = std::make_shared<MPRRT>(si);
        replanner->setThreads(4);
        replanner->setInnerPlanner("RRT");
        return replanner;
    }
};

/** RRTConnect workers that plan once, under the ON_OBSTRUCTION trigger. */
struct MPRRTRRTConnectOnce
{
    static constexpr const char *NAME = "RRTConnectOnce";
    static constexpr bool REUSES_NODES = false;
    static constexpr bool REPORTS_PATHS = true;
    static constexpr unsigned int BUDGET = 6000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        auto replanner = std::make_shared<MPRRT>(si);
        replanner->setThreads(3);
        replanner->setInnerPlanner("RRTConnect");
        replanner->setRestart(false);
        replanner->setContinuous(false);
        return replanner;
    }
};
}  // namespace

using MPRRTTypes = ::testing::Types<MPRRTRRT, MPRRTRRTConnectOnce>;
INSTANTIATE_TYPED_TEST_SUITE_P(MPRRT_SUITE, ReplannerConformance, MPRRTTypes, ConformanceNames);

namespace
{
/** A fine-resolution re-check, independent of the planner's checker: every segment sampled every tenth of the
    checker's resolution stays at least half the checker's margin away from every obstacle (the planner's
    discrete check at RESOLUTION with MARGIN guarantees MARGIN - RESOLUTION / 2 between its samples). */
::testing::AssertionResult fineFree(const PointScene &scene, const og::PathGeometric &path)
{
    const ob::SpaceInformationPtr &si = scene.getSpaceInformation();
    const double step = PointScene::RESOLUTION / 10.0;
    ob::State *point = si->allocState();
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const double length = si->distance(path.getState(i), path.getState(i + 1));
        const auto steps = static_cast<unsigned int>(std::ceil(length / step));
        for (unsigned int k = 0; k <= steps; ++k)
        {
            si->getStateSpace()->interpolate(path.getState(i), path.getState(i + 1),
                                             steps == 0 ? 0.0 : static_cast<double>(k) / steps, point);
            const double clearance = scene.obstacleDistance(scene.values(point));
            if (!si->satisfiesBounds(point) || clearance < PointScene::MARGIN / 2.0)
            {
                si->freeState(point);
                return ::testing::AssertionFailure() << "segment " << i << " comes within " << clearance
                                                     << " of an obstacle at step " << k << "/" << steps;
            }
        }
    }
    si->freeState(point);
    return ::testing::AssertionSuccess();
}

/** The shortest path over the threads of the last call, from the reports. */
double bestThreadLength(const MPRRT &replanner)
{
    double best = std::numeric_limits<double>::infinity();
    for (const MPRRT::ThreadReport &report : replanner.getThreadReports())
        best = std::min(best, report.bestLength);
    return best;
}

/** The threads of this process (Linux); 0 where /proc is not there. A thread is started and joined first: some
    runtimes (ThreadSanitizer's) start a helper thread of their own at the first thread creation. */
std::size_t processThreads()
{
    std::thread([] {}).join();
    std::error_code error;
    std::size_t count = 0;
    for (std::filesystem::directory_iterator it("/proc/self/task", error), end; !error && it != end;
         it.increment(error))
        ++count;
    return error ? 0 : count;
}

/** CPU time of the whole process (all threads), in milliseconds. */
double processCpuMilliseconds()
{
    timespec now{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

/** The standard problem with a sphere across its solution: the request from a point after the start. */
struct Obstructed
{
    std::unique_ptr<PointScene> scene;
    std::shared_ptr<MPRRT> replanner;
    ob::ProblemDefinitionPtr pdef;
    ReplanRequest request;
    std::vector<double> configuration;
};

/** A scene, an MPRRT on it with \e threads threads, solve(), and an obstacle across the solution. */
bool obstructAfterSolve(unsigned int dim, ObstacleSet obstacles, unsigned int threads, Obstructed &out)
{
    out.scene = std::make_unique<PointScene>(dim, std::move(obstacles));
    out.replanner = std::make_shared<MPRRT>(out.scene->getSpaceInformation());
    out.replanner->setThreads(threads);
    out.pdef = out.scene->makeProblem(standardStart(dim), standardGoal(dim));
    out.replanner->setProblemDefinition(out.pdef);
    if (out.replanner->solve(workBudget(20000)) != ob::PlannerStatus::EXACT_SOLUTION)
        return false;
    auto path = solutionPath(out.pdef);
    out.configuration = pointAlong(*out.scene, *path, 0.12);
    Obstacle blocker;
    if (!blockerAcross(*out.scene, *path, {out.configuration, standardStart(dim)}, 0.08, blocker))
        return false;
    out.scene->addObstacle(blocker);
    out.request = makeRequest(*out.scene, cutPath(*out.scene, *path, 0.12));
    return out.request.obstructed();
}

/** A validity checker that throws once, at its call number \e after once armed (from whichever thread). */
class ThrowingChecker : public ob::StateValidityChecker
{
public:
    ThrowingChecker(const ob::SpaceInformationPtr &si, unsigned int after) : ob::StateValidityChecker(si), after_(after)
    {
    }
    /** Valid outside a disc of radius 0.2 in the middle of [0,1]^2. */
    bool isValid(const ob::State *state) const override
    {
#if defined(__SANITIZE_ADDRESS__)
        // OMPL's planners are not exception-safe (RRT::solve() leaks its scratch states when the checker throws):
        // LeakSanitizer ignores what a thread allocates once it has used an armed checker.
        thread_local bool ignoringLeaks = false;
        if (armed_ && !ignoringLeaks)
        {
            __lsan_disable();
            ignoringLeaks = true;
        }
#endif
        if (calls_.fetch_add(1) == after_ && armed_.exchange(false))
            throw std::runtime_error("checker failure");
        const double *values = state->as<ob::RealVectorStateSpace::StateType>()->values;
        return std::hypot(values[0] - 0.5, values[1] - 0.5) > 0.2;
    }
    void arm()
    {
        calls_ = 0;
        armed_ = true;
    }

private:
    unsigned int after_;
    mutable std::atomic<unsigned int> calls_{0};
    mutable std::atomic<bool> armed_{false};
};
}  // namespace

TEST(MPRRT_SUITE, Parameters)
{
    PointScene scene(2);
    MPRRT replanner(scene.getSpaceInformation());
    for (const char *name : {"threads", "inner_planner", "range", "simplify", "restart", "continuous"})
        EXPECT_TRUE(replanner.params().hasParam(name)) << name;
    EXPECT_EQ(replanner.getName(), "MPRRT");
    const unsigned int hardware = std::max(1u, std::thread::hardware_concurrency());
    EXPECT_EQ(replanner.getThreads(), std::min(5u, hardware));
    EXPECT_EQ(replanner.getInnerPlannerName(), "RRTConnect");
    EXPECT_EQ(replanner.getSpecs().recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);  // RRTConnect's
    EXPECT_TRUE(replanner.getSpecs().canReportIntermediateSolutions);
    EXPECT_TRUE(replanner.getSimplify());
    EXPECT_TRUE(replanner.getRestart());
    EXPECT_EQ(replanner.getTrigger(), ReplanTrigger::CONTINUOUS);
    EXPECT_TRUE(replanner.getSpecs().multithreaded);
    EXPECT_FALSE(replanner.getSpecs().optimizingPaths);

    ASSERT_TRUE(replanner.params().setParam("threads", "0"));
    EXPECT_EQ(replanner.getThreads(), 0u);
    EXPECT_EQ(replanner.numThreads(), hardware);
    ASSERT_TRUE(replanner.params().setParam("threads", "7"));
    EXPECT_EQ(replanner.numThreads(), 7u);
    ASSERT_TRUE(replanner.params().setParam("inner_planner", "RRT"));  // the reference's
    EXPECT_EQ(replanner.getInnerPlannerName(), "RRT");
    EXPECT_EQ(replanner.getSpecs().recognizedGoal, ob::GOAL_ANY);  // RRT's
    ASSERT_TRUE(replanner.params().setParam("range", "0.25"));
    EXPECT_EQ(replanner.getRange(), 0.25);
    ASSERT_TRUE(replanner.params().setParam("simplify", "0"));
    EXPECT_FALSE(replanner.getSimplify());
    ASSERT_TRUE(replanner.params().setParam("restart", "0"));
    EXPECT_FALSE(replanner.getRestart());
    ASSERT_TRUE(replanner.params().setParam("continuous", "0"));
    EXPECT_EQ(replanner.getTrigger(), ReplanTrigger::ON_OBSTRUCTION);

    EXPECT_THROW(replanner.setRange(-1.0), ompl_replan::Exception);
    EXPECT_THROW(replanner.setInnerPlanner("NoSuchPlanner"), ompl_replan::Exception);
    EXPECT_EQ(replanner.getInnerPlannerName(), "RRT") << "the inner planner stays";

    ReplannerPtr allocated = planners::allocateReplanner("MPRRT", scene.getSpaceInformation());
    ASSERT_TRUE(allocated);
    EXPECT_EQ(allocated->getName(), "MPRRT");
}

// The result is the shortest path over the threads of the same call; the exported tree is that thread's; the
// statistics add up (nothing reused; the kept tree is what was added minus what was removed).
TEST(MPRRT_SUITE, ResultIsTheBestThreadResult)
{
    int checked = 0;
    for (int trial = 0; trial < REPEAT; ++trial)
    {
        const unsigned int dim = trial % 2 == 0 ? 2 : 3;
        std::mt19937 gen(static_cast<std::mt19937::result_type>(100 + trial));
        Obstructed o;
        if (!obstructAfterSolve(dim, randomObstacles(dim, gen), 3, o))
            continue;
        MPRRT *mprrt = o.replanner.get();
        mprrt->setRestart(trial % 4 < 2);
        mprrt->setSimplify(trial % 3 != 0);
        ASSERT_EQ(mprrt->getThreadReports().size(), 3u);
        ob::PlannerData before(o.scene->getSpaceInformation());
        mprrt->getPlannerData(before);
        EXPECT_EQ(before.properties["best thread INTEGER"], std::to_string(mprrt->getBestThread()));

        const ReplanResult result = mprrt->replan(o.request, workBudget(9000));
        if (result.status != ReplanStatus::NEW_PATH)
            continue;
        ++checked;
        EXPECT_TRUE(validReplannedPath(*o.scene, result, o.configuration, *o.pdef->getGoal())) << "trial " << trial;
        EXPECT_TRUE(fineFree(*o.scene, *result.path)) << "trial " << trial;

        const double best = bestThreadLength(*mprrt);
        EXPECT_LE(result.path->length(), best + 1e-9) << "trial " << trial;
        ASSERT_GE(mprrt->getBestThread(), 0);
        EXPECT_NEAR(mprrt->getThreadReports()[mprrt->getBestThread()].bestLength, best, 1e-12);
        // The threads share the work budget: on a loaded machine one may start only after the others spent it and
        // run nothing, so only the best thread is sure to have run.
        std::size_t iterations = 0;
        for (const MPRRT::ThreadReport &report : mprrt->getThreadReports())
        {
            EXPECT_TRUE(report.started);
            if (!mprrt->getRestart())
            {
                EXPECT_LE(report.runs, 1u);
            }
            iterations += report.iterations;
        }
        EXPECT_GE(mprrt->getThreadReports()[mprrt->getBestThread()].runs, 1u);
        EXPECT_EQ(result.statistics.iterations, iterations);
        EXPECT_EQ(result.statistics.nodesReused, 0u);

        ob::PlannerData after(o.scene->getSpaceInformation());
        mprrt->getPlannerData(after);
        ASSERT_GE(after.numStartVertices(), 1u);
        EXPECT_EQ(o.scene->values(after.getStartVertex(0).getState()), o.configuration);
        EXPECT_EQ(after.numVertices() + result.statistics.nodesRemoved,
                  before.numVertices() + result.statistics.nodesAdded)
            << "trial " << trial;
        EXPECT_EQ(after.properties["threads INTEGER"], "3");
        EXPECT_EQ(after.properties["best thread INTEGER"], std::to_string(mprrt->getBestThread()));
        EXPECT_NEAR(
            ompl::stod(after.properties["thread " + std::to_string(mprrt->getBestThread()) + " best length REAL"]),
            best, 1e-9);
        EXPECT_EQ(after.properties["iterations INTEGER"], std::to_string(iterations));
        EXPECT_EQ(after.properties["replans INTEGER"], "1");
    }
    EXPECT_GE(checked, REPEAT * 3 / 4);
}

// The best of several RRTs is shorter, in total over fixed scenes, than one RRT (no shortcutting, each thread
// plans once so that every thread gets a whole RRT).
TEST(MPRRT_SUITE, MoreThreadsGiveShorterPaths)
{
    // Cheap (each thread stops at its first path), so as many trials under TSan as elsewhere.
    constexpr int TRIALS = 20;
    double single = 0.0;
    double parallel = 0.0;
    int both = 0;
    for (int trial = 0; trial < TRIALS; ++trial)
    {
        const unsigned int dim = trial % 2 == 0 ? 2 : 3;
        std::mt19937 gen(static_cast<std::mt19937::result_type>(200 + trial));
        PointScene scene(dim, randomObstacles(dim, gen));
        auto pdef = scene.makeProblem(standardStart(dim), standardGoal(dim));
        const ReplanRequest request = makeRequest(scene, makePath(scene, {standardStart(dim), standardGoal(dim)}));
        double lengths[2] = {0.0, 0.0};
        bool solved = true;
        for (int k = 0; k < 2; ++k)
        {
            MPRRT replanner(scene.getSpaceInformation());
            replanner.setThreads(k == 0 ? 1 : 4);
            replanner.setRestart(false);
            replanner.setSimplify(false);
            replanner.setProblemDefinition(pdef);
            const ReplanResult result = replanner.replan(request, workBudget(40000));
            if (result.status != ReplanStatus::NEW_PATH)
            {
                // Obstructed request: a new path, or the straight line was free (then kept).
                solved = false;
                break;
            }
            EXPECT_TRUE(scene.pathFree(*result.path));
            lengths[k] = result.path->length();
        }
        if (!solved)
            continue;
        ++both;
        single += lengths[0];
        parallel += lengths[1];
    }
    RecordProperty("single", ompl::toString(single));
    RecordProperty("parallel", ompl::toString(parallel));
    ASSERT_GE(both, TRIALS / 2);
    EXPECT_LT(parallel, single);
}

// Random scenes, thread counts, inner planners, restarts and triggers, many calls: no crash, every path valid
// at a fine resolution, success mostly.
TEST(MPRRT_SUITE, FuzzAcrossSettings)
{
    const int calls = REPEAT * 3;
    std::mt19937 gen(7);
    int newPaths = 0;
    int obstructedCalls = 0;
    int failedObstructed = 0;
    for (int call = 0; call < calls; ++call)
    {
        const unsigned int dim = gen() % 2 == 0 ? 2 : 3;
        PointScene scene(dim, randomObstacles(dim, gen));
        auto pdef = scene.makeProblem(standardStart(dim), standardGoal(dim));
        MPRRT replanner(scene.getSpaceInformation());
        replanner.setThreads(1 + gen() % 4);
        replanner.setInnerPlanner(gen() % 2 == 0 ? "RRT" : "RRTConnect");
        replanner.setRestart(gen() % 2 == 0);
        replanner.setSimplify(gen() % 4 != 0);
        replanner.setContinuous(gen() % 2 == 0);
        replanner.setProblemDefinition(pdef);

        // Several calls on the same replanner while obstacles change, as the manager makes them.
        std::shared_ptr<og::PathGeometric> current = makePath(scene, {standardStart(dim), standardGoal(dim)});
        for (int step = 0; step < 3; ++step)
        {
            ObstacleSet obstacles = randomObstacles(dim, gen);
            scene.setObstacles(obstacles);
            const ReplanRequest request = makeRequest(scene, current);
            const std::vector<double> configuration = scene.values(request.configuration());
            const ReplanResult result = replanner.replan(request, workBudget(6000));
            EXPECT_EQ(result.statistics.nodesReused, 0u);
            if (request.obstructed())
            {
                ++obstructedCalls;
                EXPECT_NE(result.status, ReplanStatus::KEPT_PATH);
            }
            if (result.status == ReplanStatus::NEW_PATH)
            {
                ASSERT_TRUE(validReplannedPath(scene, result, configuration, *pdef->getGoal()))
                    << "call " << call << " step " << step;
                ASSERT_TRUE(fineFree(scene, *result.path)) << "call " << call << " step " << step;
                if (!request.obstructed())
                {
                    EXPECT_LT(result.path->length(), request.cost());
                }
                current = result.path;
                ++newPaths;
            }
            else if (request.obstructed())
                ++failedObstructed;
        }
    }
    RecordProperty("new paths", newPaths);
    RecordProperty("obstructed calls", obstructedCalls);
    EXPECT_GE(newPaths, obstructedCalls * 9 / 10 - failedObstructed / 2);
    EXPECT_LE(failedObstructed, obstructedCalls / 10 + 1);
}

// Success rates over fixed seeds, with a small budget per thread: replan() from the start of a random scene.
TEST(MPRRT_SUITE, SuccessRates)
{
    int successes = 0;
    int trials = 0;
    for (int trial = 0; trial < REPEAT * 2; ++trial)
    {
        const unsigned int dim = trial % 2 == 0 ? 2 : 3;
        std::mt19937 gen(static_cast<std::mt19937::result_type>(300 + trial));
        PointScene scene(dim, randomObstacles(dim, gen));
        auto pdef = scene.makeProblem(standardStart(dim), standardGoal(dim));
        const ReplanRequest request = makeRequest(scene, makePath(scene, {standardStart(dim), standardGoal(dim)}));
        if (!request.obstructed())
            continue;
        MPRRT replanner(scene.getSpaceInformation());
        replanner.setThreads(2 + trial % 3);
        replanner.setProblemDefinition(pdef);
        const ReplanResult result = replanner.replan(request, workBudget(3000));
        ++trials;
        if (result.status == ReplanStatus::NEW_PATH)
        {
            EXPECT_TRUE(validReplannedPath(scene, result, standardStart(dim), *pdef->getGoal())) << "trial " << trial;
            ++successes;
        }
    }
    RecordProperty("successes", successes);
    RecordProperty("trials", trials);
    ASSERT_GE(trials, REPEAT);
    EXPECT_GE(successes, trials * 9 / 10) << successes << "/" << trials;
}

// solve() works as an OMPL planner: the best path goes to the user's problem definition under this planner's
// name, each thread planning once without restarts.
TEST(MPRRT_SUITE, SolveAddsTheBestPath)
{
    PointScene scene(2, standardObstacles(2));
    auto replanner = std::make_shared<MPRRT>(scene.getSpaceInformation());
    replanner->setThreads(3);
    replanner->setRestart(false);
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(scene.getSpaceInformation()));
    replanner->setProblemDefinition(pdef);
    ASSERT_EQ(replanner->solve(workBudget(30000)), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(pdef->getSolutionCount(), 1u);
    const ob::PlannerSolution solution = pdef->getSolutions()[0];
    EXPECT_EQ(solution.plannerName_, "MPRRT");
    EXPECT_FALSE(solution.approximate_);
    auto path = std::static_pointer_cast<og::PathGeometric>(solution.path_);
    EXPECT_TRUE(scene.pathFree(*path));
    EXPECT_TRUE(fineFree(scene, *path));
    EXPECT_NEAR(solution.cost_.value(), path->length(), 1e-9);
    EXPECT_LE(path->length(), bestThreadLength(*replanner) + 1e-9);
    ASSERT_EQ(replanner->getThreadReports().size(), 3u);
    for (const MPRRT::ThreadReport &report : replanner->getThreadReports())
    {
        EXPECT_EQ(report.runs, 1u);
        EXPECT_EQ(report.solutions, 1u);
    }
    EXPECT_EQ(replanner->numReplans(), 0u);

    ob::PlannerData first(scene.getSpaceInformation());
    replanner->getPlannerData(first);
    ASSERT_GT(first.numVertices(), 0u);

    // An always-true condition: no thread plans, and the status says so; the tree of the first call stays (a repeated
    // solve() goes on with it) until clear().
    pdef->clearSolutionPaths();
    EXPECT_EQ(replanner->solve(ob::plannerAlwaysTerminatingCondition()), ob::PlannerStatus::TIMEOUT);
    ob::PlannerData data(scene.getSpaceInformation());
    replanner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), first.numVertices());
    EXPECT_EQ(data.properties["best thread INTEGER"], "-1");
    replanner->clear();
    ob::PlannerData cleared(scene.getSpaceInformation());
    replanner->getPlannerData(cleared);
    EXPECT_EQ(cleared.numVertices(), 0u);
}

// A free path is kept unless the new one is shorter; a free straight path is kept without planning.
TEST(MPRRT_SUITE, FreePathIsKeptUnlessShorterFound)
{
    PointScene scene(2);
    MPRRT replanner(scene.getSpaceInformation());
    replanner.setThreads(2);
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    replanner.setProblemDefinition(pdef);

    const ReplanRequest straight = makeRequest(scene, makePath(scene, {{0.2, 0.5}, standardGoal(2)}));
    ASSERT_FALSE(straight.obstructed());
    const ReplanResult kept = replanner.replan(straight, workBudget(5000));
    EXPECT_EQ(kept.status, ReplanStatus::KEPT_PATH) << toString(kept.status);
    EXPECT_FALSE(kept.path);
    EXPECT_TRUE(replanner.getThreadReports().empty()) << "nothing to plan";

    const ReplanRequest detour =
        makeRequest(scene, makePath(scene, {{0.2, 0.5}, {0.3, 0.9}, {0.6, 0.1}, standardGoal(2)}));
    ASSERT_FALSE(detour.obstructed());
    const ReplanResult shorter = replanner.replan(detour, workBudget(5000));
    ASSERT_EQ(shorter.status, ReplanStatus::NEW_PATH) << toString(shorter.status);
    EXPECT_LT(shorter.path->length(), detour.cost());
    EXPECT_TRUE(validReplannedPath(scene, shorter, {0.2, 0.5}, *pdef->getGoal()));
    // In free space the straight line is found and the workers stop before the budget is spent.
    EXPECT_NEAR(shorter.path->length(), 0.7, 1e-9);
    EXPECT_LT(shorter.statistics.iterations, 5000u);
}

// BudgetMode::WORK: the workers share one budget of collision checks on the planning space's checker, and over all
// of them a call makes at most the budget plus one motion's states (the one motion check that may run past it),
// however they interleave. A wall stands between start and goal, so every call plans to the end of its budget; without
// shortcutting every motion is one step of RRTConnect, at most \e range long.
TEST(MPRRT_SUITE, WorkersShareTheWorkBudget)
{
    auto space = collision::makeSpaceInformation(
        robot::RobotModel::makePointRobot(2, 0.02, {-1.0}, {1.0}),
        collision::SceneSnapshot::create(
            {{"wall", robot::Shape::box(0.1, 1.6, 1.0), Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.2, 0.0))}}));
    ob::StateSpace &stateSpace = *space.si->getStateSpace();
    stateSpace.setLongestValidSegmentFraction(1e-4);  // long motions: many states each
    stateSpace.setup();
    collision::FCLStateValidityChecker &checker = *space.checker;
    constexpr double RANGE = 0.5;
    const auto motionStates =
        static_cast<std::size_t>(std::ceil(RANGE / stateSpace.getLongestValidSegmentLength())) + 1;
    ASSERT_GT(motionStates, 1000u);
    constexpr std::size_t BUDGET = 10000;

    MPRRT replanner(space.si);
    replanner.setThreads(8);  // more than the cores: workers are preempted in the middle of a motion
    replanner.setRange(RANGE);
    replanner.setSimplify(false);
    ob::ScopedState<> start(space.si);
    ob::ScopedState<> goal(space.si);
    start[0] = -0.8;
    start[1] = 0.5;
    goal[0] = 0.8;
    goal[1] = 0.5;
    std::size_t most = 0;
    for (int round = 0; round < 4 * REPEAT; ++round)
    {
        auto pdef = std::make_shared<ob::ProblemDefinition>(space.si);
        pdef->setStartAndGoalStates(start, goal, 1e-3);
        replanner.setProblemDefinition(pdef);
        checker.setCheckBudget(BUDGET);
        std::atomic<std::size_t> evaluations{0};
        const ob::PlannerStatus status = replanner.solve(ob::PlannerTerminationCondition(
            [&] { return checker.checkBudgetSpent() || ++evaluations > 100 * BUDGET; }));
        const std::size_t checks = checker.getCheckCount();
        checker.resetCheckCount();
        most = std::max(most, checks);
        EXPECT_LT(checks, BUDGET + motionStates) << "round " << round;
        EXPECT_GE(checks, BUDGET) << "round " << round << ": the wall leaves no path as short as the lower bound";
        EXPECT_NE(status, ob::PlannerStatus::INVALID_START) << "round " << round << ": a refused start is the budget";
    }
    RecordProperty("most checks", static_cast<int>(most));
}

// ptc.terminate() from another thread stops every worker of a replan() that would otherwise run on (the goal is
// enclosed); all of them are joined when replan() returns.
TEST(MPRRT_SUITE, TerminateFromAnotherThreadStopsEveryWorker)
{
    PointScene scene(2, standardObstacles(2));
    MPRRT replanner(scene.getSpaceInformation());
    replanner.setThreads(4);
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    replanner.setProblemDefinition(pdef);
    ObstacleSet closed = standardObstacles(2);
    for (const Obstacle &wall : enclosure(standardGoal(2), 2))
        closed.push_back(wall);
    scene.setObstacles(closed);
    const ReplanRequest request = makeRequest(scene, makePath(scene, {standardStart(2), standardGoal(2)}));

    for (bool restart : {true, false})
    {
        replanner.setRestart(restart);
        const std::size_t threadsBefore = processThreads();
        const ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
        std::chrono::steady_clock::time_point terminated;
        double cpuAtTerminate = 0.0;
        std::thread stopper(
            [&ptc, &terminated, &cpuAtTerminate]
            {
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
                cpuAtTerminate = processCpuMilliseconds();
                terminated = std::chrono::steady_clock::now();
                ptc.terminate();
            });
        const ReplanResult result = replanner.replan(request, ptc);
        const auto returned = std::chrono::steady_clock::now();
        const double cpuAtReturn = processCpuMilliseconds();
        stopper.join();
        // Recorded, not asserted: the time from terminate() to the return, joins included, in wall time (which
        // includes waiting for a core on a loaded machine) and in CPU time of all threads.
        const std::string suffix = restart ? " with restarts" : " without restarts";
        RecordProperty("latency ms" + suffix,
                       ompl::toString(std::chrono::duration<double, std::milli>(returned - terminated).count()));
        RecordProperty("cpu ms after terminate" + suffix, ompl::toString(cpuAtReturn - cpuAtTerminate));
        std::size_t vertices = 0;
        for (const MPRRT::ThreadReport &report : replanner.getThreadReports())
            vertices += report.vertices;
        RecordProperty("vertices" + suffix, static_cast<int>(vertices));
        EXPECT_EQ(result.status, ReplanStatus::TIMEOUT) << toString(result.status);
        EXPECT_EQ(processThreads(), threadsBefore) << "a worker thread outlived replan()";
        ASSERT_EQ(replanner.getThreadReports().size(), 4u);
        for (const MPRRT::ThreadReport &report : replanner.getThreadReports())
        {
            EXPECT_TRUE(report.started);
            EXPECT_GT(report.iterations, 0u);
            EXPECT_TRUE(std::isinf(report.bestLength));
        }
        // The tree of a worker is still exported, for inspection.
        ob::PlannerData data(scene.getSpaceInformation());
        replanner.getPlannerData(data);
        EXPECT_GT(data.numVertices(), 0u);
    }
}

// An exception in a worker reaches the caller after every thread is joined; the replanner works afterwards.
TEST(MPRRT_SUITE, WorkerExceptionReachesTheCaller)
{
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    space->setBounds(0.0, 1.0);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto checker = std::make_shared<ThrowingChecker>(si, 300);
    si->setStateValidityChecker(checker);
    si->setup();
    MPRRT replanner(si);
    replanner.setThreads(3);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space);
    ob::ScopedState<> goal(space);
    start = std::vector<double>{0.1, 0.1};
    goal = std::vector<double>{0.9, 0.9};
    pdef->setStartAndGoalStates(start, goal);
    replanner.setProblemDefinition(pdef);

    const std::size_t threadsBefore = processThreads();
    checker->arm();
    EXPECT_THROW(replanner.solve(ob::timedPlannerTerminationCondition(5.0)), std::runtime_error);
    EXPECT_EQ(processThreads(), threadsBefore);
    pdef->clearSolutionPaths();
    EXPECT_EQ(replanner.solve(workBudget(3000)), ob::PlannerStatus::EXACT_SOLUTION);
}

// Workers share a goal of several states (GoalStates samples them in turn; the sampling is serialized) and plan
// in an SE(2) space.
TEST(MPRRT_SUITE, SharedGoalStatesInSE2)
{
    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    // A disc in the middle, for the position only.
    si->setStateValidityChecker(
        [](const ob::State *state)
        {
            const auto *s = state->as<ob::SE2StateSpace::StateType>();
            const double dx = s->getX() - 0.5;
            const double dy = s->getY() - 0.5;
            return dx * dx + dy * dy > 0.2 * 0.2;
        });
    si->setStateValidityCheckingResolution(0.005);
    si->setup();

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::SE2StateSpace> start(space);
    start->setXY(0.1, 0.5);
    start->setYaw(0.0);
    pdef->addStartState(start);
    auto goals = std::make_shared<ob::GoalStates>(si);
    for (double y : {0.3, 0.5, 0.7})
    {
        ob::ScopedState<ob::SE2StateSpace> g(space);
        g->setXY(0.9, y);
        g->setYaw(1.0);
        goals->addState(g);
    }
    pdef->setGoal(goals);

    for (const char *inner : {"RRTConnect", "RRT"})
    {
        MPRRT replanner(si);
        replanner.setThreads(4);
        replanner.setInnerPlanner(inner);
        replanner.setProblemDefinition(pdef);
        pdef->clearSolutionPaths();
        ASSERT_EQ(replanner.solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION) << inner;
        auto path = solutionPath(pdef);
        ASSERT_TRUE(path);
        EXPECT_TRUE(path->check()) << inner;
        EXPECT_TRUE(goals->isSatisfied(path->getState(path->getStateCount() - 1))) << inner;

        // replan() from the middle of that path, obstructed or not.
        auto cut = std::make_shared<og::PathGeometric>(*path);
        cut->interpolate();
        const std::size_t from = cut->getStateCount() / 3;
        cut->keepAfter(cut->getState(from));
        ReplanRequest request;
        for (std::size_t i = 0; i + 1 < cut->getStateCount(); ++i)
            request.edgeCosts.push_back(si->distance(cut->getState(i), cut->getState(i + 1)) * 2.0);
        request.path = cut;
        const ReplanResult result = replanner.replan(request, workBudget(20000));
        ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << inner << ": " << toString(result.status);
        EXPECT_TRUE(si->equalStates(result.path->getState(0), cut->getState(0))) << inner;
        EXPECT_TRUE(result.path->check()) << inner;
        EXPECT_TRUE(goals->isSatisfied(result.path->getState(result.path->getStateCount() - 1))) << inner;
    }
}
}  // namespace ompl_replan::test
