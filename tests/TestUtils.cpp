// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "TestUtils.h"

#include "ompl_replan/Exception.h"

#include <cstdlib>
#include <fstream>

namespace ompl_replan::test
{
std::string robotsDir()
{
    if (const char *dir = std::getenv("OMPL_REPLAN_ROBOTS_DIR"))
        return dir;
    return OMPL_REPLAN_TEST_ROBOTS_DIR;
}

std::string resourcesDir()
{
    return OMPL_REPLAN_TEST_RESOURCES_DIR;
}

bool haveRealRobots()
{
    for (const char *f : {"/panda/panda.urdf", "/ur5e/ur5e.urdf", "/iiwa14/iiwa14.urdf"})
        if (!std::ifstream(robotsDir() + f))
            return false;
    return true;
}

robot::RobotModelPtr loadPanda()
{
    robot::RobotModelOptions options;
    options.baseLink = "panda_link0";
    options.tipLink = "panda_link8";
    return robot::RobotModel::fromUrdfFile(robotsDir() + "/panda/panda.urdf", options);
}

robot::RobotModelPtr loadUR5e()
{
    robot::RobotModelOptions options;
    options.baseLink = "base_link";
    options.tipLink = "tool0";
    return robot::RobotModel::fromUrdfFile(robotsDir() + "/ur5e/ur5e.urdf", options);
}

robot::RobotModelPtr loadIiwa()
{
    robot::RobotModelOptions options;
    options.baseLink = "base_link";
    options.tipLink = "tool0";
    return robot::RobotModel::fromUrdfFile(robotsDir() + "/iiwa14/iiwa14.urdf", options);
}
std::string errorOf(const std::function<void()> &f)
{
    try
    {
        f();
    }
    catch (const Exception &e)
    {
        return e.what();
    }
    catch (const std::exception &e)
    {
        return std::string("<not an ompl_replan::Exception: ") + e.what() + ">";
    }
    catch (...)
    {
        return "<unknown exception>";
    }
    return "<no exception>";
}
}  // namespace ompl_replan::test
