// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/FromScratch.h"
#include "ompl_replan/planners/ReplannerRegistry.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathSimplifier.h>

#include <chrono>
#include <limits>
#include <random>
#include <thread>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace ob = ompl::base;
namespace og = ompl::geometric;
using ompl_replan::planners::FromScratch;
using ompl_replan::planners::ReplannerPtr;
using ompl_replan::planners::ReplanRequest;
using ompl_replan::planners::ReplanResult;
using ompl_replan::planners::ReplanStatus;
using ompl_replan::planners::ReplanTrigger;

namespace ompl_replan::test
{
namespace
{
/** OMPL 1.5.2 itself leaks states in LazyPRM::solve() (cloned start and goal states; LazyPRMstar derives from it)
    and in OrderedInfSampler::createBatch() (the ordered informed sampling of SORRTstar). Under AddressSanitizer,
    LeakSanitizer ignores what is allocated in this thread while one of these planners is in use, and only then. */
class IgnoreOmplLeaksOf
{
public:
    explicit IgnoreOmplLeaksOf(const std::string &planner)
      : active_(planner == "LazyPRM" || planner == "LazyPRMstar" || planner == "SORRTstar")
    {
#if defined(__SANITIZE_ADDRESS__)
        if (active_)
            __lsan_disable();
#endif
    }
    IgnoreOmplLeaksOf(const IgnoreOmplLeaksOf &) = delete;
    IgnoreOmplLeaksOf &operator=(const IgnoreOmplLeaksOf &) = delete;
    ~IgnoreOmplLeaksOf()
    {
#if defined(__SANITIZE_ADDRESS__)
        if (active_)
            __lsan_enable();
#endif
    }

private:
    bool active_;
};

struct FromScratchRRTConnect
{
    static constexpr const char *NAME = "RRTConnect";
    static constexpr bool REUSES_NODES = false;
    static constexpr bool REPORTS_PATHS = true;
    static constexpr unsigned int BUDGET = 20000;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        return std::make_shared<FromScratch>(si, "RRTConnect");
    }
};

/** An optimizing inner planner, which uses the whole budget, under the CONTINUOUS trigger. */
struct FromScratchRRTstarContinuous
{
    static constexpr const char *NAME = "RRTstarContinuous";
    static constexpr bool REUSES_NODES = false;
    static constexpr bool REPORTS_PATHS = true;
    static constexpr unsigned int BUDGET = 300;
    static ReplannerPtr allocate(const ob::SpaceInformationPtr &si)
    {
        auto replanner = std::make_shared<FromScratch>(si, "RRTstar");
        replanner->setContinuous(true);
        return replanner;
    }
};
}  // namespace

using FromScratchTypes = ::testing::Types<FromScratchRRTConnect, FromScratchRRTstarContinuous>;
INSTANTIATE_TYPED_TEST_SUITE_P(FromScratch, ReplannerConformance, FromScratchTypes, ConformanceNames);

namespace
{
/** Makes optimizing planners stop at their first solution. */
void acceptAnyCost(const PointScene &scene, const ob::ProblemDefinitionPtr &pdef)
{
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(scene.getSpaceInformation());
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    pdef->setOptimizationObjective(objective);
}
}  // namespace

TEST(FromScratch, Parameters)
{
    PointScene scene(2);
    FromScratch replanner(scene.getSpaceInformation());
    for (const char *name : {"planner", "simplify", "range", "continuous"})
        EXPECT_TRUE(replanner.params().hasParam(name)) << name;
    EXPECT_EQ(replanner.getName(), "FromScratch");
    EXPECT_EQ(replanner.getInnerPlannerName(), "RRTConnect");
    EXPECT_EQ(replanner.getInnerPlanner()->getName(), "RRTConnect");
    EXPECT_TRUE(replanner.getSimplify());
    EXPECT_EQ(replanner.getTrigger(), ReplanTrigger::ON_OBSTRUCTION);

    ASSERT_TRUE(replanner.params().setParam("range", "0.25"));
    EXPECT_EQ(replanner.getRange(), 0.25);
    std::string innerRange;
    ASSERT_TRUE(replanner.getInnerPlanner()->params().getParam("range", innerRange));
    EXPECT_EQ(ompl::stod(innerRange), 0.25);

    ASSERT_TRUE(replanner.params().setParam("planner", "RRTstar"));
    EXPECT_EQ(replanner.getInnerPlannerName(), "RRTstar");
    EXPECT_EQ(replanner.getInnerPlanner()->getName(), "RRTstar");
    EXPECT_TRUE(replanner.getSpecs().optimizingPaths);
    EXPECT_EQ(replanner.getRange(), 0.25) << "the range is forwarded to a new inner planner";
    std::string plannerParam;
    ASSERT_TRUE(replanner.params().getParam("planner", plannerParam));
    EXPECT_EQ(plannerParam, "RRTstar");

    // PRM has no range: the value set is kept for later planners.
    replanner.setInnerPlanner("PRM");
    EXPECT_FALSE(replanner.getInnerPlanner()->params().hasParam("range"));
    EXPECT_EQ(replanner.getRange(), 0.25);

    ASSERT_TRUE(replanner.params().setParam("continuous", "1"));
    EXPECT_EQ(replanner.getTrigger(), ReplanTrigger::CONTINUOUS);
    ASSERT_TRUE(replanner.params().setParam("simplify", "0"));
    EXPECT_FALSE(replanner.getSimplify());

    EXPECT_THROW(replanner.setRange(-1.0), ompl_replan::Exception);
}

TEST(FromScratch, UnknownPlannerThrowsWithTheKnownNames)
{
    PointScene scene(2);
    FromScratch replanner(scene.getSpaceInformation(), "RRT");
    try
    {
        replanner.setInnerPlanner("NoSuchPlanner");
        FAIL() << "no exception";
    }
    catch (const ompl_replan::Exception &e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find("NoSuchPlanner"), std::string::npos) << what;
        for (const char *known : {"RRTConnect", "RRTstar", "BITstar", "PRM", "KPIECE1"})
            EXPECT_NE(what.find(known), std::string::npos) << known << " not in: " << what;
    }
    EXPECT_EQ(replanner.getInnerPlannerName(), "RRT") << "the inner planner stays";
    EXPECT_THROW(FromScratch(scene.getSpaceInformation(), "NoSuchPlanner"), ompl_replan::Exception);
}

// solve() adds the simplified path next to the inner planner's own, and it ranks first.
TEST(FromScratch, SolveAddsSimplifiedSolution)
{
    PointScene scene(2, standardObstacles(2));
    auto replanner = std::make_shared<FromScratch>(scene.getSpaceInformation(), "RRT");
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    replanner->setProblemDefinition(pdef);
    ASSERT_EQ(replanner->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    const std::vector<ob::PlannerSolution> solutions = pdef->getSolutions();
    ASSERT_EQ(solutions.size(), 2u);
    const ob::PlannerSolution *ours = nullptr;
    const ob::PlannerSolution *inner = nullptr;
    for (const auto &s : solutions)
        (s.plannerName_ == "FromScratch" ? ours : inner) = &s;
    ASSERT_TRUE(ours && inner);
    EXPECT_LE(ours->length_, inner->length_ + 1e-12);
    EXPECT_EQ(pdef->getSolutionPath(), ours->path_);
    EXPECT_TRUE(scene.pathFree(*std::static_pointer_cast<og::PathGeometric>(ours->path_)));

    // Without simplification only the inner planner's solution is there.
    replanner->clear();
    pdef->clearSolutionPaths();
    replanner->setSimplify(false);
    ASSERT_EQ(replanner->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(pdef->getSolutionCount(), 1u);
    EXPECT_EQ(pdef->getSolutions()[0].plannerName_, "RRT");
}

// Shortcutting ends once its rounds stop shortening the path, not before: on random scenes, a hundred times more
// attempts afterwards shorten the paths by about 2 % on average (by 5 % and more when it stops after a round that
// gained under 1 %).
TEST(FromScratch, ShortcuttingEndsWhenRoundsGainLittle)
{
    std::mt19937 gen(7);
    constexpr int RUNS = 60;
    double ratios = 0.0;
    for (int run = 0; run < RUNS; ++run)
    {
        PointScene scene(2, randomObstacles(2, gen));
        auto replanner = std::make_shared<FromScratch>(scene.getSpaceInformation(), "RRT");
        auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
        replanner->setProblemDefinition(pdef);
        ASSERT_EQ(replanner->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION) << run;
        og::PathGeometric path(*std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath()));
        const double length = path.length();
        og::PathSimplifier more(scene.getSpaceInformation());
        for (int round = 0; round < 20; ++round)
        {
            more.reduceVertices(path, 100, 100);
            more.shortcutPath(path, 100, 100);
        }
        ratios += path.length() / length;
    }
    EXPECT_GT(ratios / RUNS, 0.97);
}

// With an objective, the simplified path ranks by cost and still comes first; an optimizing inner planner leaves
// time for it only when its objective is satisfied early.
TEST(FromScratch, SolveWithObjectiveRanksSimplifiedFirst)
{
    for (const char *name : {"RRT", "RRTstar"})
    {
        PointScene scene(2, standardObstacles(2));
        auto replanner = std::make_shared<FromScratch>(scene.getSpaceInformation(), name);
        auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
        acceptAnyCost(scene, pdef);
        replanner->setProblemDefinition(pdef);
        ASSERT_EQ(replanner->solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION) << name;
        ASSERT_EQ(pdef->getSolutionCount(), 2u) << name;
        const std::vector<ob::PlannerSolution> solutions = pdef->getSolutions();
        EXPECT_EQ(solutions[0].plannerName_, "FromScratch") << name;
        EXPECT_EQ(solutions[1].plannerName_, name);
        EXPECT_LT(solutions[0].length_, solutions[1].length_) << name;
        EXPECT_EQ(pdef->getSolutionPath(), solutions[0].path_) << name;
    }

    // An objective never satisfied: RRTstar spends the whole budget, and its own solution stays alone.
    PointScene scene(2, standardObstacles(2));
    auto replanner = std::make_shared<FromScratch>(scene.getSpaceInformation(), "RRTstar");
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(scene.getSpaceInformation()));
    replanner->setProblemDefinition(pdef);
    ASSERT_EQ(replanner->solve(workBudget(500)), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_EQ(pdef->getSolutionCount(), 1u);
    EXPECT_EQ(pdef->getSolutions()[0].plannerName_, "RRTstar");
}

// Every planner the registry knows works inside FromScratch: solve, then replan after an obstruction. The others
// stop at their first solution under an objective that any cost satisfies; LBTRRT improves until the end of its
// budget, so it gets a budget of work.
TEST(FromScratch, EveryGeometricPlannerSolvesAndReplans)
{
    const auto budget = [](const std::string &name)
    { return name == "LBTRRT" ? workBudget(1000) : ob::timedPlannerTerminationCondition(10.0); };
    for (const std::string &name : planners::geometricPlannerNames())
    {
        const IgnoreOmplLeaksOf ignore(name);
        PointScene scene(2, standardObstacles(2));
        auto replanner = std::make_shared<FromScratch>(scene.getSpaceInformation(), name);
        auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
        acceptAnyCost(scene, pdef);
        replanner->setProblemDefinition(pdef);
        const ob::PlannerStatus status = replanner->solve(budget(name));
        ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION) << name;
        auto path = solutionPath(pdef);
        ASSERT_TRUE(path) << name;
        EXPECT_TRUE(scene.pathFree(*path)) << name;

        const std::vector<double> configuration = pointAlong(scene, *path, 0.12);
        Obstacle blocker;
        ASSERT_TRUE(blockerAcross(scene, *path, {configuration}, 0.1, blocker)) << name;
        scene.addObstacle(blocker);
        const ReplanRequest request = makeRequest(scene, cutPath(scene, *path, 0.12));
        ASSERT_TRUE(request.obstructed()) << name;
        const ReplanResult result = replanner->replan(request, budget(name));
        ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << name << ": " << toString(result.status);
        EXPECT_TRUE(validReplannedPath(scene, result, configuration, *pdef->getGoal())) << name;
    }
}

// A free path is kept unless the new one is shorter, under either trigger; a free straight path is kept at once.
TEST(FromScratch, FreePathIsKeptUnlessShorterFound)
{
    for (bool continuous : {true, false})
    {
        PointScene scene(2);
        FromScratch replanner(scene.getSpaceInformation());
        replanner.setContinuous(continuous);
        auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
        replanner.setProblemDefinition(pdef);

        const ReplanRequest straight = makeRequest(scene, makePath(scene, {{0.2, 0.5}, standardGoal(2)}));
        ASSERT_FALSE(straight.obstructed());
        const ReplanResult kept = replanner.replan(straight, workBudget(20000));
        EXPECT_EQ(kept.status, ReplanStatus::KEPT_PATH) << toString(kept.status);
        EXPECT_FALSE(kept.path);

        const ReplanRequest detour =
            makeRequest(scene, makePath(scene, {{0.2, 0.5}, {0.3, 0.9}, {0.6, 0.1}, standardGoal(2)}));
        ASSERT_FALSE(detour.obstructed());
        const ReplanResult shorter = replanner.replan(detour, workBudget(20000));
        ASSERT_EQ(shorter.status, ReplanStatus::NEW_PATH) << toString(shorter.status);
        EXPECT_LT(shorter.path->length(), detour.cost());
        EXPECT_TRUE(validReplannedPath(scene, shorter, {0.2, 0.5}, *pdef->getGoal()));
    }
}

// The statistics of a from-scratch call: nothing reused, the old graph removed, a new one added; getPlannerData()
// then shows the graph of the replanning problem.
TEST(FromScratch, StatisticsAndPlannerDataOfReplan)
{
    PointScene scene(2, standardObstacles(2));
    FromScratch replanner(scene.getSpaceInformation());
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    replanner.setProblemDefinition(pdef);
    ASSERT_EQ(replanner.solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    auto path = solutionPath(pdef);
    ASSERT_TRUE(path);
    ob::PlannerData before(scene.getSpaceInformation());
    replanner.getPlannerData(before);
    const std::size_t solutions = pdef->getSolutionCount();

    const std::vector<double> configuration = pointAlong(scene, *path, 0.12);
    Obstacle blocker;
    ASSERT_TRUE(blockerAcross(scene, *path, {configuration}, 0.1, blocker));
    scene.addObstacle(blocker);
    const ReplanResult result = replanner.replan(makeRequest(scene, cutPath(scene, *path, 0.12)), workBudget(20000));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH) << toString(result.status);
    EXPECT_EQ(result.statistics.nodesReused, 0u);
    EXPECT_EQ(result.statistics.nodesRemoved, before.numVertices());

    ob::PlannerData after(scene.getSpaceInformation());
    replanner.getPlannerData(after);
    EXPECT_EQ(result.statistics.nodesAdded, after.numVertices());
    ASSERT_EQ(after.numStartVertices(), 1u);
    EXPECT_EQ(scene.values(after.getStartVertex(0).getState()), configuration);
    EXPECT_EQ(after.properties["replans INTEGER"], "1");
    EXPECT_EQ(replanner.numReplans(), 1u);
    EXPECT_EQ(pdef->getSolutionCount(), solutions) << "replan() leaves the user's problem definition alone";

    // solve() afterwards works on the user's problem again.
    replanner.clear();
    pdef->clearSolutionPaths();
    scene.setObstacles(standardObstacles(2));
    ASSERT_EQ(replanner.solve(workBudget(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(scene.values(solutionPath(pdef)->getState(0)), standardStart(2));
    EXPECT_EQ(replanner.numReplans(), 0u);
}

TEST(FromScratch, MalformedRequestsThrow)
{
    PointScene scene(2);
    FromScratch replanner(scene.getSpaceInformation());
    replanner.setProblemDefinition(scene.makeProblem(standardStart(2), standardGoal(2)));
    ReplanRequest request = makeRequest(scene, makePath(scene, {standardStart(2), standardGoal(2)}));
    request.edgeCosts.push_back(1.0);
    EXPECT_THROW(replanner.replan(request, workBudget(100)), ompl_replan::Exception);
    request.path.reset();
    EXPECT_THROW(replanner.replan(request, workBudget(100)), ompl_replan::Exception);
    request.path = std::make_shared<og::PathGeometric>(scene.getSpaceInformation());
    request.edgeCosts.clear();
    EXPECT_THROW(replanner.replan(request, workBudget(100)), ompl_replan::Exception);
}

// ptc.terminate() from another thread stops a replan() that would otherwise run on (the goal is enclosed).
TEST(FromScratch, TerminateFromAnotherThreadStopsReplan)
{
    PointScene scene(2, standardObstacles(2));
    FromScratch replanner(scene.getSpaceInformation());
    auto pdef = scene.makeProblem(standardStart(2), standardGoal(2));
    replanner.setProblemDefinition(pdef);
    ObstacleSet closed = standardObstacles(2);
    for (const Obstacle &wall : enclosure(standardGoal(2), 2))
        closed.push_back(wall);
    scene.setObstacles(closed);
    const ReplanRequest request = makeRequest(scene, makePath(scene, {standardStart(2), standardGoal(2)}));

    const ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
    std::thread stopper(
        [&ptc]
        {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            ptc.terminate();
        });
    const ReplanResult result = replanner.replan(request, ptc);
    stopper.join();
    EXPECT_EQ(result.status, ReplanStatus::TIMEOUT) << toString(result.status);
}
}  // namespace ompl_replan::test
