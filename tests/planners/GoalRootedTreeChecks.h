// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Checks shared by the goal-rooted tree replanners' own tests (DRRT, DRRT*): what they keep across queries and
// goals, and goals of several states.
#ifndef OMPL_REPLAN_TEST_GOAL_ROOTED_TREE_CHECKS_
#define OMPL_REPLAN_TEST_GOAL_ROOTED_TREE_CHECKS_

#include "ReplannerConformance.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>

#include <functional>
#include <string>
#include <vector>

namespace ompl_replan::test
{
/** \brief After a first solve() on the standard 2D problem \e pdef grew a tree of \e grown nodes: a new start
    with the same goal keeps the tree and grows it, a new goal roots a new tree, clear() frees everything, and
    after a replan the replanning configuration is a start vertex of the planner data. */
template <typename Planner>
void checkQueriesAndGoals(PointScene &scene, Planner &planner, const ompl::base::ProblemDefinitionPtr &pdef,
                          std::size_t grown, unsigned int budget)
{
    namespace ob = ompl::base;
    using planners::ReplanResult;
    using planners::ReplanStatus;
    // A new start, same goal: the tree stays and grows on.
    planner.clearQuery();
    auto other = scene.makeProblem({0.1, 0.9}, standardGoal(2));
    other->setGoal(pdef->getGoal());
    planner.setProblemDefinition(other);
    ASSERT_EQ(planner.solve(workBudget(budget)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_GE(planner.treeSize(), grown + 1);
    auto path = solutionPath(other);
    ASSERT_TRUE(path);
    EXPECT_EQ(scene.values(path->getState(0)), (std::vector<double>{0.1, 0.9}));
    EXPECT_TRUE(scene.pathFree(*path));

    // A new goal: a new tree.
    auto moved = scene.makeProblem(standardStart(2), {0.9, 0.1});
    planner.setProblemDefinition(moved);
    ASSERT_EQ(planner.solve(workBudget(budget)), ob::PlannerStatus::EXACT_SOLUTION);
    path = solutionPath(moved);
    ASSERT_TRUE(path);
    EXPECT_EQ(scene.values(path->getState(path->getStateCount() - 1)), (std::vector<double>{0.9, 0.1}));
    ob::PlannerData data2(scene.getSpaceInformation());
    planner.getPlannerData(data2);
    ASSERT_EQ(data2.numGoalVertices(), 1u);
    EXPECT_EQ(scene.values(data2.getGoalVertex(0).getState()), (std::vector<double>{0.9, 0.1}));

    // clear() frees everything; solving again works.
    planner.clear();
    EXPECT_EQ(planner.treeSize(), 0u);
    ob::PlannerData empty(scene.getSpaceInformation());
    planner.getPlannerData(empty);
    EXPECT_EQ(empty.numVertices(), 0u);
    moved->clearSolutionPaths();
    ASSERT_EQ(planner.solve(workBudget(budget)), ob::PlannerStatus::EXACT_SOLUTION);

    // After a replan the replanning configuration is a start vertex.
    path = solutionPath(moved);
    const std::vector<double> configuration = pointAlong(scene, *path, 0.1);
    Obstacle blocker;
    ASSERT_TRUE(blockerAcross(scene, *path, {configuration}, 0.06, blocker));
    scene.addObstacle(blocker);
    const ReplanResult result =
        planner.replan(makeRequest(scene, cutPath(scene, *path, 0.1)), workBudget(budget));
    ASSERT_EQ(result.status, ReplanStatus::NEW_PATH);
    ob::PlannerData data3(scene.getSpaceInformation());
    planner.getPlannerData(data3);
    bool found = false;
    for (unsigned int i = 0; i < data3.numStartVertices(); ++i)
        found = found || scene.values(data3.getStartVertex(i).getState()) == configuration;
    EXPECT_TRUE(found);
    EXPECT_EQ(data3.properties["replans INTEGER"], "1");
}

/** \brief A goal of several states roots the tree at each valid one (one of the three is inside the standard
    obstacle); paths end at one of them. \e more checks the planner afterwards. */
template <typename Planner>
void checkSeveralGoalStates(unsigned int budget, const std::function<void(Planner &)> &more = {})
{
    namespace ob = ompl::base;
    PointScene scene(2, standardObstacles(2));
    Planner planner(scene.getSpaceInformation());
    auto pdef = std::make_shared<ob::ProblemDefinition>(scene.getSpaceInformation());
    ob::State *start = scene.allocState(standardStart(2));
    pdef->addStartState(start);
    scene.getSpaceInformation()->freeState(start);
    auto goals = std::make_shared<ob::GoalStates>(scene.getSpaceInformation());
    for (const std::vector<double> &g : {std::vector<double>{0.9, 0.2}, std::vector<double>{0.9, 0.8},
                                         std::vector<double>{0.5, 0.5} /* inside the sphere: no root */})
    {
        ob::State *s = scene.allocState(g);
        goals->addState(s);
        scene.getSpaceInformation()->freeState(s);
    }
    pdef->setGoal(goals);
    planner.setProblemDefinition(pdef);
    ASSERT_EQ(planner.solve(workBudget(budget)), ob::PlannerStatus::EXACT_SOLUTION);
    ob::PlannerData data(scene.getSpaceInformation());
    planner.getPlannerData(data);
    EXPECT_EQ(data.numGoalVertices(), 2u);
    auto path = solutionPath(pdef);
    ASSERT_TRUE(path);
    EXPECT_TRUE(goals->isSatisfied(path->getState(path->getStateCount() - 1)));
    EXPECT_TRUE(scene.pathFree(*path));
    if (more)
        more(planner);
}
}  // namespace ompl_replan::test

#endif
