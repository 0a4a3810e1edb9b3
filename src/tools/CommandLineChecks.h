// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The checks of the command lines (CLI11) of the benchmark tool (tools/BenchmarkCommandLine.cpp) and the demos
// (demos/CommandLine.h includes this header): they read a number whole and in its range, so that every error names
// the flag, the value and what is allowed. Private to the library's sources and the demos: CLI11 (header-only,
// Debian's libcli11-dev) is no dependency of the installed package.
//
// CLI11 2.1's own conversions are not enough on their own: for an unsigned option they accept "-7" (it wraps), a
// value too large for 64 bits becomes the largest one, and "010" is read as octal. The checks below run before
// them (CLI11 validates the text first) and pass on a plain decimal only.
#ifndef OMPL_REPLAN_TOOLS_COMMAND_LINE_CHECKS_
#define OMPL_REPLAN_TOOLS_COMMAND_LINE_CHECKS_

#include <ompl_replan/manager/ManagerSettings.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace ompl_replan::tools::detail
{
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
    dropped, so that CLI11 does not read it as octal), so give it to the option with transform(), not check():
    CLI11 runs a check() on a copy of the text, and "010" would then be read as 8. */
inline CLI::Validator wholeNumberIn(std::uint64_t low, std::uint64_t high)
{
    return CLI::Validator(
        [low, high](std::string &text)
        {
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
        [low, high](std::string &text)
        {
            double value = 0.0;
            const char *end = text.data() + text.size();
            const auto result = std::from_chars(text.data(), end, value, std::chars_format::general);
            if (text.empty() || result.ec != std::errc() || result.ptr != end || !std::isfinite(value) || value < low ||
                value > high)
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
        [allowed, list](std::string &text)
        {
            if (std::find(allowed.begin(), allowed.end(), text) != allowed.end())
                return std::string();
            return "'" + text + "' is not allowed (expected " + list + ")";
        },
        "", "oneOf");
}

/** A CLI11 check: not empty (a file name, a list). */
inline CLI::Validator notEmpty()
{
    return CLI::Validator([](std::string &text) { return text.empty() ? std::string("the value is empty") : ""; }, "",
                          "notEmpty");
}

/** The programs' conventions on \e app: their own --help (sets \e help; printed after the plugins are loaded, so that
    it lists their replanners), and the last of a repeated option counts. */
inline void useConventions(CLI::App &app, bool &help)
{
    app.set_help_flag();
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.add_flag("-h,--help", help, "this text (after --plugin: with the plugins' replanners)");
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
}  // namespace ompl_replan::tools::detail

#endif
