// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Built against the installed ompl_replan: loads the embedded arm, checks its tool position, and loads the replanner
// plugin built beside it.
#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/robot/RobotModel.h>

#include <cstdio>
#include <string>
#include <vector>

int main()
{
    const auto arm = ompl_replan::robot::RobotModel::makeDefaultArm();
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(arm->getDimension());
    const Eigen::Vector3d tool = arm->computeLinkTransform(q, arm->getTipLink()).translation();
    std::printf("%s: %u joints, tool at (%.3f, %.3f, %.3f)\n", arm->getName().c_str(), arm->getDimension(), tool.x(),
                tool.y(), tool.z());
    const auto names = ompl_replan::planners::loadReplannerPlugin(CONSUMER_PLUGIN);
    std::printf("plugin %s: %zu replanner(s), first %s\n", CONSUMER_PLUGIN, names.size(),
                names.empty() ? "-" : names[0].c_str());
    return arm->getDimension() == 6 && names == std::vector<std::string>{"ConsumerFromScratch"} ? 0 : 1;
}
