// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Plain OMPL planning through the FCL checker: load a robot, build a scene, plan with RRTConnect, re-check the
// path, print what happened. Usage: demo_planning [arm|panda] (--help)
#include <ompl_replan/collision/FCLStateValidityChecker.h>
#include <ompl_replan/collision/Scene.h>
#include <ompl_replan/collision/SpaceInformation.h>
#include <ompl_replan/robot/RobotModel.h>
#include <ompl_replan/robot/StateSpace.h>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "CommandLine.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace ompl_replan;
namespace ob = ompl::base;
namespace og = ompl::geometric;

int main(int argc, char **argv)
{
    std::string which = "arm";
    CLI::App app("Plans with RRTConnect through the FCL checker and re-checks the path.", "demo_planning");
    app.add_option("robot", which, "arm (the project's own, default) or panda (read from $OMPL_REPLAN_ROBOTS_DIR)")
        ->type_name("arm|panda")
        ->check(ompl_replan::demos::oneOf({"arm", "panda"}));
    ompl_replan::demos::parseOrRefuse(app, argc, argv);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try
    {
        robot::RobotModelPtr model;
        Eigen::VectorXd start, goal;
        if (which == "panda")
        {
            const char *dir = std::getenv("OMPL_REPLAN_ROBOTS_DIR");
            robot::RobotModelOptions options;
            options.baseLink = "panda_link0";
            options.tipLink = "panda_link8";
            model = robot::RobotModel::fromUrdfFile(
                std::string(dir ? dir : OMPL_REPLAN_DEFAULT_ROBOTS_DIR) + "/panda/panda.urdf", options);
            start.resize(7);
            start << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
            goal.resize(7);
            goal << 1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0;
        }
        else
        {
            model = robot::RobotModel::makeDefaultArm();
            start.resize(6);
            start << -1.2, -1.6, 1.4, -1.4, -1.57, 0.0;
            goal.resize(6);
            goal << 1.2, -1.2, 1.0, -1.4, -1.57, 0.0;
        }
        std::printf("robot %s from %s: %u joints, %zu links\n", model->getName().c_str(), model->getSource().c_str(),
                    model->getDimension(), model->getLinks().size());

        collision::Scene scene;
        scene.addObstacle("table", robot::Shape::box(1.2, 1.2, 0.05), Eigen::Isometry3d(Eigen::Translation3d(0.4, 0, -0.03)));
        scene.addObstacle("ball_1", robot::Shape::sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.2, 0.6)));
        scene.addObstacle("ball_2", robot::Shape::sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(0.45, -0.25, 0.45)));
        scene.addObstacle("post", robot::Shape::cylinder(0.05, 0.5), Eigen::Isometry3d(Eigen::Translation3d(0.3, -0.4, 0.25)));
        std::printf("scene: %zu obstacles, revision %llu\n", scene.getNumObstacles(),
                    static_cast<unsigned long long>(scene.getRevision()));

        auto space = collision::makeSpaceInformation(model, scene);
        auto pdef = std::make_shared<ob::ProblemDefinition>(space.si);
        ob::ScopedState<> s(space.si->getStateSpace()), g(space.si->getStateSpace());
        robot::fromEigen(*space.si->getStateSpace(), start, s.get());
        robot::fromEigen(*space.si->getStateSpace(), goal, g.get());
        pdef->setStartAndGoalStates(s, g);
        og::RRTConnect planner(space.si);
        planner.setProblemDefinition(pdef);
        planner.setup();
        const auto t0 = std::chrono::steady_clock::now();
        const ob::PlannerStatus status = planner.solve(ob::timedPlannerTerminationCondition(5.0));
        const double planTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (status != ob::PlannerStatus::EXACT_SOLUTION)
        {
            std::printf("RRTConnect: %s after %.1f ms\n", status.asString().c_str(), 1e3 * planTime);
            return 1;
        }
        auto &path = *pdef->getSolutionPath()->as<og::PathGeometric>();
        std::printf("RRTConnect: exact solution in %.1f ms, %zu states, length %.3f rad\n", 1e3 * planTime,
                    path.getStateCount(), path.length());
        og::PathSimplifier(space.si).simplifyMax(path);
        std::printf("simplified: %zu states, length %.3f rad, clearance %.3f m\n", path.getStateCount(),
                    path.length(), path.clearance());

        // Re-check every state and segment against the snapshot, also with a continuous sweep.
        const auto snapshot = scene.snapshot();
        std::size_t bad = 0;
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
        {
            const Eigen::VectorXd q = robot::toEigen(*space.si->getStateSpace(), path.getState(i));
            bad += space.checker->isValid(q, *snapshot) ? 0 : 1;
            if (i > 0)
                bad += space.motionValidator->checkMotion(path.getState(i - 1), path.getState(i), *snapshot) ? 0 : 1;
        }
        const Eigen::Vector3d tool =
            model->computeLinkTransform(goal, model->getTipLink()).translation();
        std::printf("re-check: %zu invalid states or segments; %u motions checked; tool at goal (%.3f, %.3f, %.3f)\n",
                    bad, space.motionValidator->getCheckedMotionCount(), tool.x(), tool.y(), tool.z());
        return bad == 0 ? 0 : 1;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "demo_planning: %s\n", e.what());
        return 1;
    }
}
