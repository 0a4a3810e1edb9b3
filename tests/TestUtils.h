// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TESTS_TEST_UTILS_
#define OMPL_REPLAN_TESTS_TEST_UTILS_

#include "ompl_replan/robot/RobotModel.h"

#include <functional>
#include <string>

namespace ompl_replan::test
{
/** The real robot models: $OMPL_REPLAN_ROBOTS_DIR, else ../shared/robots beside the project. */
std::string robotsDir();
/** tests/resources. */
std::string resourcesDir();
/** True when robotsDir() holds the Panda, UR5e and iiwa models. */
bool haveRealRobots();

robot::RobotModelPtr loadPanda();  // panda/panda.urdf, panda_link0 .. panda_link8
robot::RobotModelPtr loadUR5e();   // ur5e/ur5e.urdf, base_link .. tool0
robot::RobotModelPtr loadIiwa();   // iiwa14/iiwa14.urdf, base_link .. tool0

/** The message of the ompl_replan::Exception that \e f throws; otherwise a marker ("<no exception>", "<not an
    ompl_replan::Exception: ...>") that no expected message contains. */
std::string errorOf(const std::function<void()> &f);
}  // namespace ompl_replan::test

/** Skips the current test when the shared robot models are not there. */
#define OMPL_REPLAN_REQUIRE_ROBOTS()                                                                                \
    do                                                                                                             \
    {                                                                                                              \
        if (!ompl_replan::test::haveRealRobots())                                                                  \
            GTEST_SKIP() << "robot models not found in " << ompl_replan::test::robotsDir();                       \
    } while (0)

#endif
