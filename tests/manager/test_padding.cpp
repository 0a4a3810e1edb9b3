// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The replanner plans on the scene with its obstacles inflated by the planning
// padding, capped so that the replanning configuration and the goal stay valid;
// the manager still checks the motion against the real scene.
#include "manager/ManagerTestUtils.h"

#include <ompl_replan/Exception.h>
#include <ompl_replan/robot/Geometry.h>
#include <ompl_replan/robot/StateSpace.h>

#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <mutex>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::test;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
constexpr double BALL_RADIUS = 0.1;

/** What the replanner saw in one replan() call. */
struct Seen
{
    Eigen::VectorXd configuration;
    double radius{0.0};
    std::uint64_t revision{0};
    bool configurationValid{false};
};

/** Keeps its path (CONTINUOUS trigger, so it is asked every period) and records
 * the snapshot its checker holds. */
class SnapshotSpy : public planners::Replanner
{
public:
    explicit SnapshotSpy(const ob::SpaceInformationPtr &si) : planners::Replanner(si, "SnapshotSpy")
    {
        setTrigger(planners::ReplanTrigger::CONTINUOUS);
    }
    ob::PlannerStatus solve(const ob::PlannerTerminationCondition &) override
    {
        checkValidity();
        const ob::State *goal = pdef_->getGoal()->as<ob::GoalState>()->getState();
        pdef_->addSolutionPath(std::make_shared<og::PathGeometric>(si_, pis_.nextStart(), goal));
        return ob::PlannerStatus::EXACT_SOLUTION;
    }
    planners::ReplanResult replan(const planners::ReplanRequest &request,
                                  const ob::PlannerTerminationCondition &) override
    {
        const auto checker = collision::getFCLStateValidityChecker(*si_);
        const auto snapshot = checker->getSnapshot();
        Seen seen;
        seen.configuration = robot::toEigen(*si_->getStateSpace(), request.configuration());
        seen.radius = snapshot->getObstacles().at(0).shape.radius;
        seen.revision = snapshot->getRevision();
        seen.configurationValid = si_->isValid(request.configuration());
        {
            std::scoped_lock lock(mutex);
            calls.push_back(seen);
        }
        planners::ReplanResult result;
        result.status = planners::ReplanStatus::KEPT_PATH;
        return result;
    }

    std::mutex mutex;
    std::vector<Seen> calls;
};

/** A straight episode past a ball whose surface is \e gap from the robot's
 * surface at the closest point. */
std::vector<Seen> runPast(World &world, double gap, double padding)
{
    world.scene->addObstacle("ball", robot::Shape::sphere(BALL_RADIUS), at(2.0, 2.0 + RADIUS + BALL_RADIUS + gap, 2.0));
    std::shared_ptr<SnapshotSpy> spy;
    auto setup = world.setupWith(keepIn(spy));
    setup.settings.planningPadding = padding;
    manager::ReplanManager mgr(setup);
    mgr.start();
    EXPECT_TRUE(mgr.waitForCompletion(60.0));
    EXPECT_EQ(mgr.getState(), manager::ManagerState::GOAL_REACHED);
    std::scoped_lock lock(spy->mutex);
    return spy->calls;
}
}  // namespace

TEST(ManagerPadding, ReplannerSeesInflatedObstaclesHalvedNearTheRobot)
{
    World world;
    const double gap = 0.006;  // below the padding: it is halved as the robot passes the ball
    const double padding = 0.01;
    const std::vector<Seen> calls = runPast(world, gap, padding);
    ASSERT_GT(calls.size(), 10u);
    const auto snapshot = world.scene->snapshot();
    auto checker = world.space.checker;
    bool halved = false, full = false;
    for (const Seen &seen : calls)
    {
        // The largest of padding / 2^k (k <= 6) that keeps the configuration and the goal free, else none.
        const double free =
            std::min(checker->clearance(seen.configuration, *snapshot), checker->clearance(world.goal, *snapshot));
        double expected = 0.0;
        for (double p = padding; p >= padding / 64.0 - 1e-15; p *= 0.5)
            if (p < free)
            {
                expected = p;
                break;
            }
        EXPECT_NEAR(seen.radius - BALL_RADIUS, expected, 1e-9) << "at " << seen.configuration.transpose();
        EXPECT_EQ(seen.revision, snapshot->getRevision());
        EXPECT_TRUE(seen.configurationValid) << "at " << seen.configuration.transpose();
        halved = halved || (expected > 0.0 && expected < padding);
        full = full || expected == padding;
    }
    EXPECT_TRUE(halved) << "the robot never came within the padding of the ball";
    EXPECT_TRUE(full);
}

TEST(ManagerPadding, ZeroPaddingPlansOnTheRealScene)
{
    World world;
    const std::vector<Seen> calls = runPast(world, 0.006, 0.0);
    ASSERT_GT(calls.size(), 10u);
    for (const Seen &seen : calls)
        EXPECT_EQ(seen.radius, BALL_RADIUS);
}

TEST(ManagerPadding, NegativePaddingIsRejected)
{
    manager::ManagerSettings settings;
    settings.planningPadding = -0.01;
    EXPECT_THROW(settings.validate(), Exception);
}
