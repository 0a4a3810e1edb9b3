// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Replanners from shared libraries: the loader's errors, loading twice, and the example plugin through the
// one-line conformance suite.
#include "ompl_replan/Exception.h"
#include "ompl_replan/planners/ReplannerPlugin.h"
#include "ompl_replan/planners/ReplannerRegistry.h"
#include "ompl_replan/testing/ReplannerConformance.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

namespace
{
using ompl_replan::planners::loadReplannerPlugin;

/** The message of the ompl_replan::Exception \e f throws, or "" (and a failure) when it throws none. */
template <typename F>
std::string messageOf(F f)
{
    try
    {
        f();
    }
    catch (const ompl_replan::Exception &e)
    {
        return e.what();
    }
    ADD_FAILURE() << "no ompl_replan::Exception";
    return "";
}

bool registered(const std::string &name)
{
    const auto names = ompl_replan::planners::registeredReplanners();
    return std::find(names.begin(), names.end(), name) != names.end();
}

bool contains(const std::string &text, const std::string &part)
{
    return text.find(part) != std::string::npos;
}
}  // namespace

OMPL_REPLAN_CONFORMANCE(ExamplePlugin, ompl_replan::test::fromPlugin(OMPL_REPLAN_EXAMPLE_PLUGIN, "StraightLineFirst"),
                        false, 20000);

TEST(ReplannerPlugin, LoadsAndRegistersOnce)
{
    const std::vector<std::string> names = loadReplannerPlugin(OMPL_REPLAN_EXAMPLE_PLUGIN);
    EXPECT_EQ(names, std::vector<std::string>{"StraightLineFirst"});
    EXPECT_TRUE(registered("StraightLineFirst"));
    // The same file again, also by another path: harmless, same names.
    EXPECT_EQ(loadReplannerPlugin(OMPL_REPLAN_EXAMPLE_PLUGIN), names);
    const std::string file = OMPL_REPLAN_EXAMPLE_PLUGIN;
    const std::string dir = file.substr(0, file.find_last_of('/'));
    EXPECT_EQ(loadReplannerPlugin(dir + "/./" + file.substr(file.find_last_of('/') + 1)), names);

    ompl_replan::test::PointScene scene(2);
    const auto replanner = ompl_replan::planners::allocateReplanner("StraightLineFirst", scene.getSpaceInformation());
    ASSERT_TRUE(replanner);
    EXPECT_EQ(replanner->getName(), "StraightLineFirst");
}

TEST(ReplannerPlugin, MissingFileOrDirectory)
{
    const std::string missing = messageOf([] { loadReplannerPlugin("/no/such/plugin.so"); });
    EXPECT_TRUE(contains(missing, "/no/such/plugin.so") && contains(missing, "no such file")) << missing;
    const std::string dir = messageOf([] { loadReplannerPlugin(OMPL_REPLAN_TEST_RESOURCES_DIR); });
    EXPECT_TRUE(contains(dir, OMPL_REPLAN_TEST_RESOURCES_DIR) && contains(dir, "directory")) << dir;
}

TEST(ReplannerPlugin, NotASharedObject)
{
    const std::string file = testing::TempDir() + "not_a_plugin.so";
    std::ofstream(file) << "this is text, not ELF\n";
    const std::string message = messageOf([&] { loadReplannerPlugin(file); });
    EXPECT_TRUE(contains(message, file) && contains(message, "cannot load")) << message;
    std::remove(file.c_str());
}

TEST(ReplannerPlugin, NoEntryPoint)
{
    const std::string message = messageOf([] { loadReplannerPlugin(OMPL_REPLAN_NO_ENTRY_PLUGIN); });
    EXPECT_TRUE(contains(message, OMPL_REPLAN_NO_ENTRY_PLUGIN) && contains(message, "no entry point") &&
                contains(message, OMPL_REPLAN_PLUGIN_ENTRY_POINT))
        << message;
}

TEST(ReplannerPlugin, OtherAbiVersion)
{
    const std::string message = messageOf([] { loadReplannerPlugin(OMPL_REPLAN_OTHER_ABI_PLUGIN); });
    EXPECT_TRUE(contains(message, OMPL_REPLAN_OTHER_ABI_PLUGIN) && contains(message, "ABI version") &&
                contains(message, "rebuild"))
        << message;
}

TEST(ReplannerPlugin, ThrowingEntryPointRegistersNothing)
{
    const std::string message = messageOf([] { loadReplannerPlugin(OMPL_REPLAN_THROWING_PLUGIN); });
    EXPECT_TRUE(contains(message, OMPL_REPLAN_THROWING_PLUGIN) && contains(message, "the example failure of a plugin"))
        << message;
    EXPECT_FALSE(registered("NeverRegistered"));
}

TEST(ReplannerPlugin, UnknownNameStillListsTheRegistered)
{
    loadReplannerPlugin(OMPL_REPLAN_EXAMPLE_PLUGIN);
    ompl_replan::test::PointScene scene(2);
    const std::string message =
        messageOf([&] { ompl_replan::planners::allocateReplanner("NoSuchReplanner", scene.getSpaceInformation()); });
    EXPECT_TRUE(contains(message, "NoSuchReplanner") && contains(message, "StraightLineFirst") &&
                contains(message, "FromScratch"))
        << message;
}
