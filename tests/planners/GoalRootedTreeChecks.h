// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Checks shared by the goal-rooted tree replanners' tests (DRRT, AnytimeDRRT, DRRT*): the shape of the exported tree,
// DRRT*'s internal tree, what they keep across queries and goals, and goals of several states.
#ifndef OMPL_REPLAN_TEST_GOAL_ROOTED_TREE_CHECKS_
#define OMPL_REPLAN_TEST_GOAL_ROOTED_TREE_CHECKS_

#include "ompl_replan/testing/ReplannerConformance.h"

#include "ompl_replan/planners/DRRTstar.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ompl_replan::test
{
/** The tree of a PlannerData: each vertex's parent (its one outgoing edge), or -1 for a root. */
struct Tree
{
    std::vector<std::vector<double>> values;
    std::vector<long> parent;
    std::vector<std::vector<unsigned int>> children;
    std::vector<bool> goal;
};

inline Tree treeOf(const PointScene &scene, const planners::Replanner &replanner)
{
    ompl::base::PlannerData data(scene.getSpaceInformation());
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
inline ::testing::AssertionResult wellFormed(const Tree &tree)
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

/** DRRTstar with a check of its internal tree. */
class InspectableDRRTstar : public planners::DRRTstar
{
public:
    using planners::DRRTstar::DRRTstar;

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
            if (attached != (m->cost < std::numeric_limits<double>::infinity()))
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
        return static_cast<std::size_t>(
            std::count_if(motions_.begin(), motions_.end(),
                          [](const auto &m) { return !(m->cost < std::numeric_limits<double>::infinity()); }));
    }

    /** Whether a node at exactly these coordinates is in the tree and attached. */
    bool attachedAt(const ompl::base::State *state) const
    {
        for (const auto &m : motions_)
            if (si_->distance(m->state, state) == 0.0)
                return m->cost < std::numeric_limits<double>::infinity();
        return false;
    }
};

inline std::size_t detachedVertices(const PointScene &scene, const planners::Replanner &replanner)
{
    ompl::base::PlannerData data(scene.getSpaceInformation());
    replanner.getPlannerData(data);
    std::size_t detached = 0;
    for (unsigned int v = 0; v < data.numVertices(); ++v)
        if (data.getVertex(v).getTag() == planners::DRRTstar::DETACHED_VERTEX_TAG)
            ++detached;
    return detached;
}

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
void checkSeveralGoalStates(unsigned int budget, const std::function<void(const PointScene &, Planner &)> &more = {})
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
        more(scene, planner);
}
}  // namespace ompl_replan::test

#endif
