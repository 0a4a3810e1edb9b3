// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/planners/FromScratch.h"
#include "ompl_replan/planners/ReplannerRegistry.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include <algorithm>
#include <atomic>
#include <thread>

namespace ob = ompl::base;
using namespace ompl_replan::planners;

namespace ompl_replan::test
{
namespace
{
bool contains(const std::vector<std::string> &names, const std::string &name)
{
    return std::find(names.begin(), names.end(), name) != names.end();
}

std::string messageOf(const std::function<void()> &f)
{
    try
    {
        f();
    }
    catch (const ompl_replan::Exception &e)
    {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(ReplannerRegistry, FromScratchIsRegistered)
{
    PointScene scene(2);
    EXPECT_TRUE(contains(registeredReplanners(), "FromScratch"));
    ReplannerPtr replanner = allocateReplanner("FromScratch", scene.getSpaceInformation());
    ASSERT_TRUE(replanner);
    EXPECT_TRUE(std::dynamic_pointer_cast<FromScratch>(replanner));
    EXPECT_EQ(replanner->getName(), "FromScratch");
    EXPECT_EQ(replanner->getSpaceInformation(), scene.getSpaceInformation());
}

TEST(ReplannerRegistry, UnknownNamesThrowWithTheKnownOnes)
{
    PointScene scene(2);
    const std::string replannerError =
        messageOf([&] { allocateReplanner("NoSuchReplanner", scene.getSpaceInformation()); });
    EXPECT_NE(replannerError.find("NoSuchReplanner"), std::string::npos) << replannerError;
    EXPECT_NE(replannerError.find("FromScratch"), std::string::npos) << replannerError;

    const std::string plannerError =
        messageOf([&] { allocateGeometricPlanner("NoSuchPlanner", scene.getSpaceInformation()); });
    EXPECT_NE(plannerError.find("NoSuchPlanner"), std::string::npos) << plannerError;
    for (const std::string &name : geometricPlannerNames())
        EXPECT_NE(plannerError.find(name), std::string::npos) << name << " not in: " << plannerError;

    EXPECT_THROW(allocateReplanner("FromScratch", nullptr), ompl_replan::Exception);
    EXPECT_THROW(allocateGeometricPlanner("RRTConnect", nullptr), ompl_replan::Exception);
    EXPECT_THROW(
        registerReplanner("", [](const ob::SpaceInformationPtr &si) { return allocateReplanner("FromScratch", si); }),
        ompl_replan::Exception);
    EXPECT_THROW(registerReplanner("Empty", ReplannerAllocator()), ompl_replan::Exception);
}

TEST(ReplannerRegistry, GeometricPlannersAllocateUnderTheirNames)
{
    PointScene scene(2);
    const std::vector<std::string> names = geometricPlannerNames();
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    for (const char *required :
         {"RRTConnect", "RRT", "RRTstar", "BITstar", "kBITstar", "PRM", "LazyPRM", "KPIECE1", "BKPIECE1", "LBKPIECE1",
          "EST", "SBL", "InformedRRTstar", "PRMstar", "LazyRRT", "TRRT"})
        EXPECT_TRUE(contains(names, required)) << required;
    for (const std::string &name : names)
    {
        ob::PlannerPtr planner = allocateGeometricPlanner(name, scene.getSpaceInformation());
        ASSERT_TRUE(planner) << name;
        EXPECT_EQ(planner->getSpaceInformation(), scene.getSpaceInformation()) << name;
        // No renaming at setup (BIT* renames itself when the neighbourhood does not match its name).
        planner->setProblemDefinition(scene.makeProblem(standardStart(2), standardGoal(2)));
        planner->setup();
        EXPECT_EQ(planner->getName(), name == "RRTsharp" ? "RRT#" : name) << "OMPL names RRTsharp \"RRT#\"";
    }
}

TEST(ReplannerRegistry, RegisterAndReplace)
{
    PointScene scene(2);
    std::atomic<int> calls{0};
    registerReplanner("TestFromScratchRRT",
                      [&calls](const ob::SpaceInformationPtr &si)
                      {
                          ++calls;
                          return std::make_shared<FromScratch>(si, "RRT");
                      });
    EXPECT_TRUE(contains(registeredReplanners(), "TestFromScratchRRT"));
    auto replanner =
        std::dynamic_pointer_cast<FromScratch>(allocateReplanner("TestFromScratchRRT", scene.getSpaceInformation()));
    ASSERT_TRUE(replanner);
    EXPECT_EQ(replanner->getInnerPlannerName(), "RRT");
    EXPECT_EQ(calls, 1);

    registerReplanner("TestFromScratchRRT",
                      [](const ob::SpaceInformationPtr &si) { return std::make_shared<FromScratch>(si, "EST"); });
    replanner =
        std::dynamic_pointer_cast<FromScratch>(allocateReplanner("TestFromScratchRRT", scene.getSpaceInformation()));
    ASSERT_TRUE(replanner);
    EXPECT_EQ(replanner->getInnerPlannerName(), "EST");
    EXPECT_EQ(calls, 1);

    registerReplanner("TestNull", [](const ob::SpaceInformationPtr &) { return ReplannerPtr(); });
    EXPECT_THROW(allocateReplanner("TestNull", scene.getSpaceInformation()), ompl_replan::Exception);
}

// Registration and allocation from several threads at once (run under TSan in CI).
TEST(ReplannerRegistry, ConcurrentUse)
{
    PointScene scene(2);
    constexpr int THREADS = 4;
    constexpr int ROUNDS = 50;
    std::atomic<int> failures{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < THREADS; ++t)
        threads.emplace_back(
            [&, t]
            {
                const std::string name = "TestConcurrent" + std::to_string(t);
                for (int i = 0; i < ROUNDS; ++i)
                {
                    registerReplanner(name, [](const ob::SpaceInformationPtr &si)
                                      { return std::make_shared<FromScratch>(si, "RRT"); });
                    if (!allocateReplanner(name, scene.getSpaceInformation()) ||
                        !allocateReplanner("FromScratch", scene.getSpaceInformation()) ||
                        !allocateGeometricPlanner("RRTConnect", scene.getSpaceInformation()) ||
                        !contains(registeredReplanners(), name))
                        ++failures;
                }
            });
    for (auto &thread : threads)
        thread.join();
    EXPECT_EQ(failures, 0);
}
}  // namespace ompl_replan::test
