// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// What the demos' and the benchmark tool's command lines (CLI11) share: the checks of the library's command lines
// (src/tools/CommandLineChecks.h: a number read whole and in its range, so that every error names the flag, the
// value and what is allowed), the demos' --robot, and the error/exit convention.
#ifndef OMPL_REPLAN_DEMOS_COMMAND_LINE_
#define OMPL_REPLAN_DEMOS_COMMAND_LINE_

#include "../src/tools/CommandLineChecks.h"

#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/planners/ReplannerRegistry.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace ompl_replan::demos
{
using tools::detail::addBudgetOption;
using tools::detail::budgetMode;
using tools::detail::MAX_SEED;
using tools::detail::notEmpty;
using tools::detail::numberIn;
using tools::detail::oneOf;
using tools::detail::parseWholeNumber;
using tools::detail::rangeText;
using tools::detail::replannerEntryText;
using tools::detail::wholeNumberIn;

/** The exit status of a command line that was refused (a run that failed exits with 1). */
constexpr int EXIT_USAGE = 2;

/** The robots of the demos' --robot: the project's own arm, and the Panda. */
inline const std::vector<std::string> &defaultRobots()
{
    static const std::vector<std::string> robots = {"arm", "panda"};
    return robots;
}

/** --robot: one of \e robots, arm (the project's embedded arm, the default) or robots read from
    $OMPL_REPLAN_ROBOTS_DIR, default \e robotsDir. */
inline void addRobotOption(CLI::App &app, std::string &robot, const std::string &robotsDir,
                           const std::vector<std::string> &robots = defaultRobots())
{
    std::string help, type;
    for (std::size_t i = 0; i < robots.size(); ++i)
    {
        help += (i == 0 ? "" : i + 1 == robots.size() ? " or " : ", ") + robots[i];
        if (robots[i] == "arm")
            help += " (the project's own, default)";
        type += (i == 0 ? "" : "|") + robots[i];
    }
    app.add_option("--robot", robot, help + " (read from $OMPL_REPLAN_ROBOTS_DIR, default " + robotsDir + ")")
        ->type_name(type)
        ->check(oneOf(robots));
}

/** The programs' conventions on \e app: their own --help (sets \e help; printed after the plugins are loaded, so that
    it lists their replanners, printHelpWithReplanners()), and the last of a repeated option counts. With \e robot,
    the demos' --robot option too (addRobotOption(): one of \e robots, read from \e robotsDir by default). */
inline void useConventions(CLI::App &app, bool &help, std::string *robot = nullptr, const std::string &robotsDir = "",
                           const std::vector<std::string> &robots = defaultRobots())
{
    tools::detail::useConventions(app, help);
    if (robot != nullptr)
        addRobotOption(app, *robot, robotsDir, robots);
}

/** Reports a refused command line on stderr ("PROGRAM: WHAT (see --help)") and exits with EXIT_USAGE. */
[[noreturn]] inline void refuse(const std::string &program, const std::string &what)
{
    std::fprintf(stderr, "%s: %s (see --help)\n", program.c_str(), what.c_str());
    std::exit(EXIT_USAGE);
}

/** Parses the command line with \e app; a CLI11 error (an unknown flag, a missing or bad value) is refused.
    CLI11's own --help (where \e app keeps it) prints the help and exits with 0. */
inline void parseOrRefuse(CLI::App &app, int argc, char **argv)
{
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::Success &e)
    {
        std::exit(app.exit(e));
    }
    catch (const CLI::ParseError &e)
    {
        refuse(app.get_name(), e.what());
    }
}

/** Loads the replanners of each plugin of --plugin (before any replanner name is resolved, and before --help lists
    them); a plugin that cannot be loaded is refused with the loader's message. */
inline void loadPluginsOrRefuse(const std::string &program, const std::vector<std::string> &plugins)
{
    for (const auto &plugin : plugins)
    {
        try
        {
            planners::loadReplannerPlugin(plugin);
        }
        catch (const std::exception &e)
        {
            refuse(program, std::string("--plugin: ") + e.what());
        }
    }
}

/** Prints \e help (a program's help text) and then the registered replanners (the plugins' among them), and exits
    with 0. */
[[noreturn]] inline void printHelpWithReplanners(const std::string &help)
{
    std::printf("%sReplanners:", help.c_str());
    for (const auto &name : planners::registeredReplanners())
        std::printf(" %s", name.c_str());
    std::printf("\n");
    std::exit(0);
}

/** Prints \e app's help and then the registered replanners, and exits with 0. */
[[noreturn]] inline void printHelpWithReplanners(const CLI::App &app)
{
    printHelpWithReplanners(app.help());
}
}  // namespace ompl_replan::demos

#endif
