// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The checks of an OMPL user's tools (ReplannerConformance.h): what OMPL's benchmark log accepts as a planner's
// property (ompl_benchmark_statistics turns "name words TYPE" into the column name_words of type TYPE with an
// unquoted ALTER TABLE), parameters set by name, PlannerData through PlannerDataStorage and GraphML, SimpleSetup.
#include "ompl_replan/testing/ReplannerConformance.h"

#include <ompl/base/PlannerDataStorage.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace ompl_replan::test
{
namespace
{
// SQLite's keywords (sqlite.org/lang_keywords.html): some are accepted as column names, some not, and another
// database that reads the log may differ; none is allowed.
// clang-format off
const char *const SQL_KEYWORDS[] = {
    "ABORT", "ACTION", "ADD", "AFTER", "ALL", "ALTER", "ALWAYS", "ANALYZE", "AND", "AS", "ASC", "ATTACH",
    "AUTOINCREMENT", "BEFORE", "BEGIN", "BETWEEN", "BY", "CASCADE", "CASE", "CAST", "CHECK", "COLLATE", "COLUMN",
    "COMMIT", "CONFLICT", "CONSTRAINT", "CREATE", "CROSS", "CURRENT", "CURRENT_DATE", "CURRENT_TIME",
    "CURRENT_TIMESTAMP", "DATABASE", "DEFAULT", "DEFERRABLE", "DEFERRED", "DELETE", "DESC", "DETACH", "DISTINCT",
    "DO", "DROP", "EACH", "ELSE", "END", "ESCAPE", "EXCEPT", "EXCLUDE", "EXCLUSIVE", "EXISTS", "EXPLAIN", "FAIL",
    "FILTER", "FIRST", "FOLLOWING", "FOR", "FOREIGN", "FROM", "FULL", "GENERATED", "GLOB", "GROUP", "GROUPS",
    "HAVING", "IF", "IGNORE", "IMMEDIATE", "IN", "INDEX", "INDEXED", "INITIALLY", "INNER", "INSERT", "INSTEAD",
    "INTERSECT", "INTO", "IS", "ISNULL", "JOIN", "KEY", "LAST", "LEFT", "LIKE", "LIMIT", "MATCH", "MATERIALIZED",
    "NATURAL", "NO", "NOT", "NOTHING", "NOTNULL", "NULL", "NULLS", "OF", "OFFSET", "ON", "OR", "ORDER", "OTHERS",
    "OUTER", "OVER", "PARTITION", "PLAN", "PRAGMA", "PRECEDING", "PRIMARY", "QUERY", "RAISE", "RANGE", "RECURSIVE",
    "REFERENCES", "REGEXP", "REINDEX", "RELEASE", "RENAME", "REPLACE", "RESTRICT", "RETURNING", "RIGHT",
    "ROLLBACK", "ROW", "ROWS", "SAVEPOINT", "SELECT", "SET", "TABLE", "TEMP", "TEMPORARY", "THEN", "TIES", "TO",
    "TRANSACTION", "TRIGGER", "UNBOUNDED", "UNION", "UNIQUE", "UPDATE", "USING", "VACUUM", "VALUES", "VIEW",
    "VIRTUAL", "WHEN", "WHERE", "WINDOW", "WITH", "WITHOUT"};

// The columns that ompl::tools::Benchmark (1.5) writes for every run, and the keys the script adds: a planner's
// property of the same name would overwrite Benchmark's value or land in the script's key column.
const char *const RESERVED_COLUMNS[] = {
    "id", "experimentid", "plannerid", "runid", "time", "memory", "status", "solved", "valid_segment_fraction",
    "approximate_solution", "solution_difference", "solution_length", "solution_smoothness", "solution_clearance",
    "solution_segments", "correct_solution", "correct_solution_strict", "simplification_time",
    "simplified_solution_length", "simplified_solution_smoothness", "simplified_solution_clearance",
    "simplified_solution_segments", "simplified_correct_solution", "simplified_correct_solution_strict",
    "graph_states", "graph_motions"};
// clang-format on

std::vector<std::string> words(const std::string &text)
{
    std::istringstream in(text);
    std::vector<std::string> out;
    for (std::string word; in >> word;)
        out.push_back(word);
    return out;
}

std::string upper(std::string text)
{
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return text;
}

/** The n of VARCHAR(n), or 0 when \e type is not of that form. */
unsigned long varcharLength(const std::string &type)
{
    const std::string prefix = "VARCHAR(";
    if (type.size() <= prefix.size() + 1 || type.compare(0, prefix.size(), prefix) != 0 || type.back() != ')')
        return 0;
    const std::string digits = type.substr(prefix.size(), type.size() - prefix.size() - 1);
    if (digits.empty() || digits.size() > 6 ||
        !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
        return 0;
    return std::stoul(digits);
}
}  // namespace

std::string benchmarkColumnName(const std::string &nameAndType)
{
    const std::vector<std::string> parts = words(nameAndType);
    std::string column;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
        column += (i == 0 ? "" : "_") + parts[i];
    return column;
}

std::string benchmarkPropertyType(const std::string &nameAndType)
{
    const std::vector<std::string> parts = words(nameAndType);
    return parts.size() < 2 ? std::string() : parts.back();
}

std::string benchmarkPropertyProblem(const std::string &nameAndType)
{
    const std::string type = benchmarkPropertyType(nameAndType);
    if (type.empty())
        return "'" + nameAndType + "' is not 'name TYPE' (a name of one or more words, then its type)";
    if (type != "BOOLEAN" && type != "INTEGER" && type != "REAL" && varcharLength(type) == 0)
        return "'" + nameAndType + "': type '" + type + "' is none of BOOLEAN, INTEGER, REAL, VARCHAR(n)";
    const std::string column = benchmarkColumnName(nameAndType);
    for (const char c : column)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
            return "'" + nameAndType + "': the column name '" + column + "' has '" + std::string(1, c) +
                   "' (only letters, digits, spaces and underscores may be used)";
    if (std::isdigit(static_cast<unsigned char>(column[0])))
        return "'" + nameAndType + "': the column name '" + column + "' starts with a digit";
    for (const char *keyword : SQL_KEYWORDS)
        if (upper(column) == keyword)
            return "'" + nameAndType + "': the column name '" + column + "' is an SQL keyword";
    for (const char *reserved : RESERVED_COLUMNS)
        if (column == reserved)
            return "'" + nameAndType + "': '" + column +
                   "' is a column that Benchmark or ompl_benchmark_statistics "
                   "write themselves";
    return {};
}

std::string benchmarkValueProblem(const std::string &type, const std::string &value)
{
    const auto quoted = "'" + value + "'";
    if (type == "INTEGER")
    {
        const std::size_t sign = !value.empty() && value[0] == '-' ? 1 : 0;
        if (value.size() <= sign || value.size() > 20 ||
            !std::all_of(value.begin() + static_cast<long>(sign), value.end(),
                         [](unsigned char c) { return std::isdigit(c) != 0; }))
            return quoted + " is not a whole number";
        return {};
    }
    if (type == "REAL")
    {
        if (value == "inf" || value == "nan")
            return {};  // the script stores both as NULL
        char *end = nullptr;
        const double number = value.empty() ? 0.0 : std::strtod(value.c_str(), &end);
        if (value.empty() || end == nullptr || *end != '\0' || !std::isfinite(number))
            return quoted + " is not a finite number, inf or nan";
        return {};
    }
    if (type == "BOOLEAN")
        return value == "0" || value == "1" ? std::string() : quoted + " is not 0 or 1";
    const unsigned long length = varcharLength(type);
    if (length == 0)
        return "'" + type + "' is none of BOOLEAN, INTEGER, REAL, VARCHAR(n)";
    if (value.size() > length)
        return quoted + " is longer than " + std::to_string(length) + " characters";
    if (value.find_first_of(";,\n\r") != std::string::npos)
        return quoted + " has a separator of the log (';', ',' or a line break)";
    return {};
}

::testing::AssertionResult propertiesFitBenchmarkLog(const ompl::base::Planner &planner)
{
    ompl::base::PlannerData data(planner.getSpaceInformation());
    planner.getPlannerData(data);
    // One table per kind: a run's properties (Benchmark adds the PlannerData's), and the progress samples.
    std::map<std::string, std::string> runProperties(data.properties.begin(), data.properties.end());
    std::map<std::string, std::string> progress;
    for (const auto &[name, sample] : planner.getPlannerProgressProperties())
        progress[name] = sample();
    for (const auto &[kind, properties] :
         {std::make_pair("planner data property", &runProperties), std::make_pair("progress property", &progress)})
    {
        std::map<std::string, std::string> columns;  // column -> the property that made it
        for (const auto &[name, value] : *properties)
        {
            std::string problem = benchmarkPropertyProblem(name);
            if (problem.empty())
                problem = benchmarkValueProblem(benchmarkPropertyType(name), value);
            const std::string column = benchmarkColumnName(name);
            if (problem.empty() && columns.count(column) != 0)
                problem = "'" + name + "' and '" + columns[column] + "' make the same column '" + column + "'";
            if (!problem.empty())
                return ::testing::AssertionFailure() << planner.getName() << ": " << kind << " " << problem;
            columns[column] = name;
        }
    }
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult parametersSettableByName(ompl::base::Planner &planner)
{
    std::vector<std::string> names;
    planner.params().getParamNames(names);
    for (const std::string &name : names)
    {
        // Benchmark's log writes "name = value" lines, and its planner configurations set parameters by name.
        if (name.empty() || name.find_first_of(" =;\n") != std::string::npos)
            return ::testing::AssertionFailure()
                   << planner.getName() << ": parameter name '" << name << "' has a space, '=', ';' or a line break";
        std::string value;
        if (!planner.params().getParam(name, value))
            return ::testing::AssertionFailure() << planner.getName() << ": getParam('" << name << "') fails";
        if (!planner.params().setParam(name, value))
            return ::testing::AssertionFailure()
                   << planner.getName() << ": setParam('" << name << "', '" << value << "') refuses its own value";
        std::string again;
        planner.params().getParam(name, again);
        if (again != value)
            return ::testing::AssertionFailure() << planner.getName() << ": parameter '" << name << "' set to '"
                                                 << value << "' reads back '" << again << "'";
    }
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult plannerDataRoundTrip(const ompl::base::Planner &planner)
{
    const ompl::base::SpaceInformationPtr &si = planner.getSpaceInformation();
    ompl::base::PlannerData data(si);
    planner.getPlannerData(data);
    std::stringstream stored;
    ompl::base::PlannerDataStorage storage;
    storage.store(data, stored);
    ompl::base::PlannerData loaded(si);
    storage.load(stored, loaded);
    const auto failure = [&] { return ::testing::AssertionFailure() << planner.getName() << ": PlannerDataStorage "; };
    if (loaded.numVertices() != data.numVertices() || loaded.numEdges() != data.numEdges())
        return failure() << "stored " << data.numVertices() << " vertices and " << data.numEdges() << " edges, loaded "
                         << loaded.numVertices() << " and " << loaded.numEdges();
    if (loaded.numStartVertices() != data.numStartVertices() || loaded.numGoalVertices() != data.numGoalVertices())
        return failure() << "lost start or goal vertices";
    for (unsigned int v = 0; v < data.numVertices(); ++v)
    {
        if (!si->equalStates(data.getVertex(v).getState(), loaded.getVertex(v).getState()) ||
            data.getVertex(v).getTag() != loaded.getVertex(v).getTag())
            return failure() << "changed vertex " << v;
        std::map<unsigned int, const ompl::base::PlannerDataEdge *> before;
        std::map<unsigned int, const ompl::base::PlannerDataEdge *> after;
        data.getEdges(v, before);
        loaded.getEdges(v, after);
        if (before.size() != after.size())
            return failure() << "changed the edges of vertex " << v;
        for (const auto &[w, edge] : before)
        {
            ompl::base::Cost a, b;
            if (after.count(w) == 0 || !data.getEdgeWeight(v, w, &a) || !loaded.getEdgeWeight(v, w, &b) ||
                a.value() != b.value())
                return failure() << "changed edge " << v << " -> " << w;
        }
    }
    std::ostringstream graphml;
    data.printGraphML(graphml);
    if (graphml.str().find("<graphml") == std::string::npos ||
        (data.numVertices() > 0 && graphml.str().find("<node") == std::string::npos))
        return ::testing::AssertionFailure() << planner.getName() << ": printGraphML() wrote no graph";
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult solvesThroughSimpleSetup(const PointScene &scene, const ompl::base::PlannerPtr &planner,
                                                    unsigned int budget)
{
    const ompl::base::SpaceInformationPtr &si = scene.getSpaceInformation();
    const unsigned int dim = scene.getDimension();
    ompl::geometric::SimpleSetup setup(si);
    ompl::base::ScopedState<> start(si), goal(si);
    for (unsigned int i = 0; i < dim; ++i)
    {
        start[i] = standardStart(dim)[i];
        goal[i] = standardGoal(dim)[i];
    }
    setup.setStartAndGoalStates(start, goal);
    setup.setPlanner(planner);
    const auto failure = [&] { return ::testing::AssertionFailure() << planner->getName() << " in SimpleSetup: "; };
    for (int round = 0; round < 3; ++round)  // solve, solve again (it continues), clear and solve
    {
        if (round == 2)
            setup.clear();
        const ompl::base::PlannerStatus status = setup.solve(workBudget(budget));
        if (status != ompl::base::PlannerStatus::EXACT_SOLUTION || !setup.haveExactSolutionPath())
            return failure() << "round " << round << ": " << status.asString();
        ::testing::AssertionResult free = scene.pathFree(setup.getSolutionPath());
        if (!free)
            return failure() << "round " << round << " solution: " << free.message();
        setup.simplifySolution(workBudget(budget));
        ompl::geometric::PathGeometric &path = setup.getSolutionPath();
        free = scene.pathFree(path);
        if (!free)
            return failure() << "round " << round << " simplified: " << free.message();
        if (!si->equalStates(path.getState(0), start.get()) ||
            !setup.getGoal()->isSatisfied(path.getState(path.getStateCount() - 1)))
            return failure() << "round " << round << ": the simplified path does not join the start to the goal";
    }
    return ::testing::AssertionSuccess();
}
}  // namespace ompl_replan::test
