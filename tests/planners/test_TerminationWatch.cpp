// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The replanners' watch on their termination condition: it passes the condition through and finds the longest
// stretch between two evaluations, with the phases at its ends.
#include "planners/TerminationWatch.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

using ompl_replan::planners::TerminationWatch;

TEST(TerminationWatch, PassesTheConditionThrough)
{
    int evaluations = 0;
    const ompl::base::PlannerTerminationCondition outer([&] { return ++evaluations > 2; });
    TerminationWatch watch(outer);
    const ompl::base::PlannerTerminationCondition &ptc = watch.condition();
    EXPECT_FALSE(ptc());
    EXPECT_FALSE(ptc());
    EXPECT_TRUE(ptc());
    EXPECT_EQ(evaluations, 3);
    outer.terminate();  // what the manager does on stop()
    EXPECT_TRUE(ptc());
}

TEST(TerminationWatch, FindsTheLongestStretchAndItsPhases)
{
    // One long stretch (a sleep), begun after a scoped phase ended: it must be charged to the phase restored then.
    const ompl::base::PlannerTerminationCondition outer([] { return false; });
    TerminationWatch watch(outer);
    const ompl::base::PlannerTerminationCondition &ptc = watch.condition();
    watch.enter("outer");
    {
        const TerminationWatch::Phase inner(&watch, "inner");
        ptc();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ptc();
    watch.finish();
    EXPECT_GE(watch.longestGap(), 0.05);
    EXPECT_STREQ(watch.gapBegan(), "outer");
    EXPECT_STREQ(watch.gapEnded(), "outer");
    EXPECT_GE(watch.wallTime(), watch.longestGap());
    EXPECT_LT(watch.usage().user + watch.usage().system, watch.wallTime()) << "a sleeping thread uses no CPU";
}
