// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The test main (ompl_replan::testing_main; the project's tests use it too): a fixed OMPL seed before any RNG
// exists (each test runs in its own process under gtest_discover_tests, so every test starts from the same seed)
// and quiet OMPL logging.
#include <gtest/gtest.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

int main(int argc, char **argv)
{
    ompl::RNG::setSeed(42);
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
