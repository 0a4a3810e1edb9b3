// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// What the demos' and the benchmark tool's command lines (CLI11) share: checks that read a number whole and in its
// range, so that every error names the flag, the value and what is allowed, and the error/exit convention.
//
// CLI11 2.1's own conversions are not enough on their own: for an unsigned option they accept "-7" (it wraps), a
// value too large for 64 bits becomes the largest one, and "010" is read as octal. The checks below run before
// them (CLI11 validates the text first) and pass on a plain decimal only.
#ifndef OMPL_REPLAN_DEMOS_COMMAND_LINE_
#define OMPL_REPLAN_DEMOS_COMMAND_LINE_

#include <ompl_replan/manager/ManagerSettings.h>
#include <ompl_replan/planners/ReplannerPlugin.h>
#include <ompl_replan/planners/ReplannerRegistry.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace ompl_replan::demos
{
/** The exit status of a command line that was refused (a run that failed exits with 1). */
constexpr int EXIT_USAGE = 2;

/** The largest OMPL seed (ompl::RNG::setSeed takes 32 bits; 0 is not a seed: OMPL uses 1 instead). */
constexpr std::uint64_t MAX_SEED = 4294967295ULL;

/** \e text as a whole decimal integer: digits only (no sign, no spaces, no 0x), and it must fit 64 bits. */
inline bool parseWholeNumber(const std::string &text, std::uint64_t &value)
{
    if (text.empty() || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return false;
    const char *end = text.data() + text.size();
    const auto result = std::from_chars(text.data(), end, value);
    return result.ec == std::errc() && result.ptr == end;
}

/** "[low, high]", the way the errors write a range. */
inline std::string rangeText(std::uint64_t low, std::uint64_t high)
{
    return "[" + std::to_string(low) + ", " + std::to_string(high) + "]";
}

inline std::string rangeText(double low, double high)
{
    std::ostringstream os;
    os << "[" << low << ", " << high << "]";
    return os.str();
}

/** A CLI11 check: a whole number in [low, high]. It hands CLI11 the number in plain decimal (leading zeros
    dropped, so that CLI11 does not read it as octal). */
inline CLI::Validator wholeNumberIn(std::uint64_t low, std::uint64_t high)
{
    return CLI::Validator(
        [low, high](std::string &text) {
            std::uint64_t value = 0;
            if (!parseWholeNumber(text, value) || value < low || value > high)
                return "'" + text + "' is not a whole number in " + rangeText(low, high);
            text = std::to_string(value);
            return std::string();
        },
        "", "wholeNumberIn");
}

/** A CLI11 check: a finite decimal number in [low, high] ("0.5", "2", "1e-3"; not "inf", "nan" or hexadecimal). */
inline CLI::Validator numberIn(double low, double high)
{
    return CLI::Validator(
        [low, high](std::string &text) {
            double value = 0.0;
            const char *end = text.data() + text.size();
            const auto result = std::from_chars(text.data(), end, value, std::chars_format::general);
            if (text.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value) ||
                value < low || value > high)
                return "'" + text + "' is not a number in " + rangeText(low, high);
            return std::string();
        },
        "", "numberIn");
}

/** A CLI11 check: one of \e allowed. */
inline CLI::Validator oneOf(const std::vector<std::string> &allowed)
{
    std::string list;
    for (std::size_t i = 0; i < allowed.size(); ++i)
        list += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + allowed[i];
    return CLI::Validator(
        [allowed, list](std::string &text) {
            if (std::find(allowed.begin(), allowed.end(), text) != allowed.end())
                return std::string();
            return "'" + text + "' is not allowed (expected " + list + ")";
        },
        "", "oneOf");
}

/** A CLI11 check: not empty (a file name, a list). */
inline CLI::Validator notEmpty()
{
    return CLI::Validator([](std::string &text) { return text.empty() ? std::string("the value is empty") : ""; },
                          "", "notEmpty");
}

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
    app.set_help_flag();
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.add_flag("-h,--help", help, "this text (after --plugin: with the plugins' replanners)");
    if (robot != nullptr)
        addRobotOption(app, *robot, robotsDir, robots);
}

/** --budget measured|work, the same for the benchmark tool and the demo; \e more ends the help (what the default
    is, what it overrides). budgetMode() reads the value. */
inline CLI::Option *addBudgetOption(CLI::App &app, std::string &budget, const std::string &more)
{
    return app
        .add_option("--budget", budget,
                    "measured (each replan() gets the wall-clock replan_budget, and the\n"
                    "simulated clock waits for it: replanning times are real) or work\n"
                    "(work_budget collision checks per call, each counted as its share of\n"
                    "replan_budget on the simulated clock: reproducible);\n" +
                        more)
        ->type_name("B")
        ->check(oneOf({"measured", "work"}));
}

/** The manager's budget mode of a --budget value (checked by addBudgetOption()). */
inline manager::BudgetMode budgetMode(const std::string &budget)
{
    return budget == "work" ? manager::BudgetMode::WORK : manager::BudgetMode::MEASURED;
}

/** One replanner of a command line, as tools::parseReplannerEntry() reads it ("NAME" or
    "NAME:param=value,param=value"): the benchmark tool's --replanners separates replanners with ',', so its entries
    separate their parameters with ';' (NAME:param=value;param=value), and the demos take the same spelling. */
inline std::string replannerEntryText(std::string text)
{
    std::replace(text.begin(), text.end(), ';', ',');
    return text;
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

/** Prints \e app's help and then the registered replanners (the plugins' among them), and exits with 0. */
[[noreturn]] inline void printHelpWithReplanners(const CLI::App &app)
{
    std::printf("%sReplanners:", app.help().c_str());
    for (const auto &name : planners::registeredReplanners())
        std::printf(" %s", name.c_str());
    std::printf("\n");
    std::exit(0);
}
}  // namespace ompl_replan::demos

#endif
