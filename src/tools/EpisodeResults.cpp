// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/tools/EpisodeResults.h"

#include "ompl_replan/Exception.h"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace ompl_replan::tools
{
namespace
{
/** What a result row is made from: an episode's metrics, its wall time, and the error that ended it (or ""). */
struct Episode
{
    const std::string &scenario;
    const std::string &replanner;
    const EpisodeMetrics &m;
    double wall;
    const std::string &error;
};

/** The length travelled relative to the first path (NaN without one). */
double relativeLength(const EpisodeMetrics &m)
{
    return m.initialPathLength > 0 ? m.jointLength / m.initialPathLength : std::nan("");
}

/** The share of the episode's wall time spent in replan() calls (NaN without a wall time). */
double replanWallShare(const Episode &e)
{
    const double replanTotal = e.m.replanTimeMean * static_cast<double>(e.m.replanCalls);
    return e.wall > 0 ? replanTotal / e.wall : std::nan("");
}

/** A column and its text for an episode. */
struct Column
{
    ResultColumn column;
    std::string (*value)(const Episode &);
};

std::string number(double v)
{
    return formatNumber(v);
}

/** The columns, in order. */
const std::vector<Column> COLUMNS = {
    {{"scenario", "VARCHAR(128)"}, [](const Episode &e) { return e.scenario; }},
    {{"replanner", "VARCHAR(128)"}, [](const Episode &e) { return e.replanner; }},
    {{"episode", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.episode); }},
    {{"seed", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.seed); }},
    {{"success", "BOOLEAN"}, [](const Episode &e) { return std::string(e.m.success ? "1" : "0"); }},
    {{"goal_reached", "BOOLEAN"}, [](const Episode &e) { return std::string(e.m.goalReached ? "1" : "0"); }},
    {{"final_state", "VARCHAR(32)"}, [](const Episode &e) { return e.m.finalState; }},
    {{"collisions", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.collisions); }},
    {{"collisions_stopped", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.collisionsStopped); }},
    {{"obstacles", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.obstaclesSpawned); }},
    {{"execution_time", "REAL"}, [](const Episode &e) { return number(e.m.executionTime); }},
    {{"traversed_length", "REAL"}, [](const Episode &e) { return number(e.m.jointLength); }},
    {{"tool_path_length", "REAL"}, [](const Episode &e) { return number(e.m.toolLength); }},
    {{"initial_path_length", "REAL"}, [](const Episode &e) { return number(e.m.initialPathLength); }},
    {{"relative_length", "REAL"}, [](const Episode &e) { return number(relativeLength(e.m)); }},
    {{"replan_calls", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.replanCalls); }},
    {{"replan_time_mean", "REAL"}, [](const Episode &e) { return number(e.m.replanTimeMean); }},
    {{"replan_time_std", "REAL"}, [](const Episode &e) { return number(e.m.replanTimeStd); }},
    {{"replan_time_p95", "REAL"}, [](const Episode &e) { return number(e.m.replanTimeP95); }},
    {{"replan_time_max", "REAL"}, [](const Episode &e) { return number(e.m.replanTimeMax); }},
    {{"replan_time_max_cpu", "REAL"}, [](const Episode &e) { return number(e.m.replanTimeMaxCpu); }},
    {{"replan_checks_p50", "REAL"}, [](const Episode &e) { return number(e.m.replanChecksP50); }},
    {{"replan_checks_max", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.replanChecksMax); }},
    {{"refused_checks", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.refusedChecks); }},
    {{"reported_paths", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.reportedPaths); }},
    {{"obstructed_replan_calls", "INTEGER"},
     [](const Episode &e) { return std::to_string(e.m.obstructedReplanCalls); }},
    {{"obstructed_replan_time_p50", "REAL"}, [](const Episode &e) { return number(e.m.obstructedReplanTimeP50); }},
    {{"obstructed_replan_time_p95", "REAL"}, [](const Episode &e) { return number(e.m.obstructedReplanTimeP95); }},
    {{"obstructed_replan_time_max", "REAL"}, [](const Episode &e) { return number(e.m.obstructedReplanTimeMax); }},
    {{"obstruction_to_path_time_mean", "REAL"}, [](const Episode &e) { return number(e.m.obstructionToPathMean); }},
    {{"obstruction_to_path_time_max", "REAL"}, [](const Episode &e) { return number(e.m.obstructionToPathMax); }},
    {{"min_clearance", "REAL"}, [](const Episode &e) { return number(e.m.minimumClearance); }},
    {{"path_switches", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.pathSwitches); }},
    {{"stops", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.stops); }},
    {{"replanner_faults", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.replannerFaults); }},
    {{"missed_switches", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.missedSwitches); }},
    {{"min_separation", "REAL"}, [](const Episode &e) { return number(e.m.minSeparation); }},
    {{"ssm_violation_time", "REAL"}, [](const Episode &e) { return number(e.m.ssmViolationTime); }},
    {{"max_speed_near_human", "REAL"}, [](const Episode &e) { return number(e.m.maxSpeedNearHuman); }},
    {{"escapes", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.escapes); }},
    {{"separation_stops", "INTEGER"}, [](const Episode &e) { return std::to_string(e.m.separationStops); }},
    {{"wall_time", "REAL"}, [](const Episode &e) { return number(e.wall); }},
    {{"replan_wall_share", "REAL"}, [](const Episode &e) { return number(replanWallShare(e)); }},
    {{"error", "VARCHAR(512)"}, [](const Episode &e) { return e.error; }},
};

bool isText(const ResultColumn &c)
{
    return c.type.rfind("VARCHAR", 0) == 0;
}

// ---- CSV ----
std::string csvEscape(const std::string &v)
{
    if (v.find_first_of(",\"\n") == std::string::npos)
        return v;
    std::string out = "\"";
    for (char c : v)
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

/** Reads one row of \e in into \e cells (a quoted cell may hold newlines); false at the end of the input. */
bool csvRow(std::istream &in, std::vector<std::string> &cells)
{
    cells.clear();
    std::string line;
    if (!std::getline(in, line))
        return false;
    std::string cell;
    bool quoted = false;
    while (true)
    {
        for (std::size_t i = 0; i < line.size(); ++i)
        {
            const char c = line[i];
            if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
                cell += '"', ++i;
            else if (c == '"')
                quoted = !quoted;
            else if (c == ',' && !quoted)
                cells.push_back(cell), cell.clear();
            else
                cell += c;
        }
        if (!quoted || !std::getline(in, line))
            break;
        cell += '\n';  // the newline was inside the quotes
    }
    cells.push_back(cell);
    return true;
}

// ---- JSON ----
/** The text of a VARCHAR cell: control characters are made spaces (as the tool has always written them). */
std::string jsonText(std::string v)
{
    std::replace_if(
        v.begin(), v.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }, ' ');
    return v;
}

nlohmann::ordered_json jsonValue(const ResultColumn &c, const std::string &v)
{
    if (isText(c))
        return jsonText(v);
    if (c.type == "BOOLEAN")
        return v == "1";
    if (v.empty() || v == "nan" || v == "inf" || v == "-inf")
        return nullptr;  // JSON has no infinity: an infinite clearance (no obstacle) is null
    auto parsed = nlohmann::ordered_json::parse(v, nullptr, false);
    if (!parsed.is_number())
        return jsonText(v);  // not a number (a hand-edited CSV given to --merge): kept as text, the file stays JSON
    return parsed;
}

std::string dump(const nlohmann::ordered_json &j)
{
    return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

// ---- summary ----
/** The \e p-th percentile of the values of \e v that are not NaN (NaN when none is). tools::percentile computes the
    old p95 exactly (the same rank 0.95 (n - 1) and interpolation); the median of an even count it computes as
    a + (b - a) / 2 where the tool computed (a + b) / 2, which can differ in the last bit, far below the printed
    digits. */
double summaryPercentile(std::vector<double> v, double p)
{
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
    return percentile(std::move(v), p);
}
}  // namespace

const std::vector<ResultColumn> &resultColumns()
{
    static const std::vector<ResultColumn> columns = [] {
        std::vector<ResultColumn> out;
        for (const Column &c : COLUMNS)
            out.push_back(c.column);
        return out;
    }();
    return columns;
}

std::string formatNumber(double v)
{
    if (std::isnan(v))
        return "nan";
    if (std::isinf(v))
        return v > 0 ? "inf" : "-inf";
    std::ostringstream os;
    os << std::setprecision(9) << v;
    return os.str();
}

ResultRecord toRecord(const std::string &scenario, const std::string &replanner, const EpisodeMetrics &m,
                      double wallTime, const std::string &error)
{
    const Episode episode{scenario, replanner, m, wallTime, error};
    ResultRecord record;
    for (const Column &c : COLUMNS)
        record.emplace_back(c.column.name, c.value(episode));
    return record;
}

std::string field(const ResultRecord &record, const std::string &name)
{
    for (const auto &[k, v] : record)
        if (k == name)
            return v;
    return "";
}

double numberField(const ResultRecord &record, const std::string &name)
{
    const std::string v = field(record, name);
    if (v.empty() || v == "nan")
        return std::nan("");
    if (v == "inf")
        return INFINITY;
    return std::strtod(v.c_str(), nullptr);
}

void writeCsv(const std::string &file, const std::vector<ResultRecord> &records)
{
    const auto &columns = resultColumns();
    std::ofstream out(file);
    for (std::size_t i = 0; i < columns.size(); ++i)
        out << (i ? "," : "") << columns[i].name;
    out << "\n";
    for (const auto &r : records)
    {
        for (std::size_t i = 0; i < columns.size(); ++i)
            out << (i ? "," : "") << csvEscape(field(r, columns[i].name));
        out << "\n";
    }
    out.close();  // the last buffered bytes are written here
    if (!out)
        throw Exception("cannot write " + file);
}

std::vector<ResultRecord> readCsv(const std::string &file)
{
    std::ifstream in(file);
    if (!in)
        throw Exception("cannot read " + file);
    std::vector<std::string> header, cells;
    csvRow(in, header);
    std::vector<ResultRecord> records;
    while (csvRow(in, cells))
    {
        if (cells.size() == 1 && cells.front().empty())
            continue;  // an empty line
        if (cells.size() != header.size())
            throw Exception(file + ": a row has " + std::to_string(cells.size()) + " cells, the header " +
                            std::to_string(header.size()));
        ResultRecord r;
        for (std::size_t i = 0; i < header.size(); ++i)
            r.emplace_back(header[i], cells[i]);
        records.push_back(std::move(r));
    }
    return records;
}

void writeJson(const std::string &file, const std::vector<ResultRecord> &records)
{
    // One record per line, "key": value separated by ", " (the layout the tool has always written; scripts grep it).
    std::ofstream out(file);
    out << "[\n";
    for (std::size_t n = 0; n < records.size(); ++n)
    {
        out << "  {";
        bool first = true;
        for (const ResultColumn &c : resultColumns())
        {
            out << (first ? "" : ", ") << dump(c.name) << ": " << dump(jsonValue(c, field(records[n], c.name)));
            first = false;
        }
        out << "}" << (n + 1 < records.size() ? "," : "") << "\n";
    }
    out << "]\n";
    out.close();  // the last buffered bytes are written here
    if (!out)
        throw Exception("cannot write " + file);
}

void writeOmplLog(const std::string &file, const std::string &scenario, const std::vector<ResultRecord> &records,
                  double timeLimit)
{
    std::vector<std::string> planners;
    for (const auto &r : records)
        if (std::find(planners.begin(), planners.end(), field(r, "replanner")) == planners.end())
            planners.push_back(field(r, "replanner"));
    char host[256] = "unknown";
    gethostname(host, sizeof(host) - 1);
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S", std::localtime(&now));
    std::string experiment = scenario;  // one line of the log
    std::replace_if(
        experiment.begin(), experiment.end(), [](char c) { return std::iscntrl(static_cast<unsigned char>(c)); }, ' ');
    std::ofstream out(file);
    if (!out)
        throw Exception("cannot write " + file + ": " + std::strerror(errno));
    out << "ompl_replan version 0.1.0\n";
    out << "Experiment " << experiment << "\n";
    out << "0 experiment properties\n";
    out << "Running on " << host << "\n";
    out << "Starting at " << date << "\n";
    out << "<<<|\nompl_replan_benchmark scenario " << experiment << "\n|>>>\n";
    std::ifstream cpu("/proc/cpuinfo");
    std::string line, model;
    while (std::getline(cpu, line))
        if (line.rfind("model name", 0) == 0)
        {
            model = line.substr(line.find(':') + 2);
            break;
        }
    out << "<<<|\n" << model << "\n|>>>\n";
    out << (records.empty() ? "0" : field(records.front(), "seed")) << " is the random seed\n";
    out << timeLimit << " seconds per run\n";
    out << "0 MB per run\n";
    out << "0 seconds spent to collect the data\n";
    out << "0 enum types\n";
    out << planners.size() << " planners\n";
    // Properties written per run: every numeric column except the identifying text ones, plus OMPL's own "time"
    // and "solved" so that Planner Arena's default plots work.
    std::vector<std::pair<std::string, std::string>> properties = {{"time", "REAL"}, {"solved", "BOOLEAN"}};
    for (const ResultColumn &c : resultColumns())
        if (!isText(c))
            properties.emplace_back(c.name, c.type);
    for (const auto &planner : planners)
    {
        out << planner << "\n0 common properties\n";
        out << properties.size() << " properties for each run\n";
        for (const auto &[name, type] : properties)
        {
            std::string spaced = name;
            std::replace(spaced.begin(), spaced.end(), '_', ' ');
            out << spaced << " " << type << "\n";
        }
        std::vector<const ResultRecord *> runs;
        for (const auto &r : records)
            if (field(r, "replanner") == planner)
                runs.push_back(&r);
        out << runs.size() << " runs\n";
        for (const ResultRecord *r : runs)
        {
            for (const auto &[name, type] : properties)
            {
                std::string v = name == "time" ? field(*r, "execution_time")
                                               : name == "solved" ? field(*r, "success") : field(*r, name);
                if (v == "-inf")
                    v = "nan";
                out << v << "; ";
            }
            out << "\n";
        }
        out << ".\n";
    }
    out.close();  // the last buffered bytes are written here
    if (!out)
        throw Exception("cannot write " + file);
}

void printSummary(const std::string &scenario, const std::vector<ResultRecord> &records, std::FILE *out)
{
    const auto median = [](std::vector<double> v) { return summaryPercentile(std::move(v), 50.0); };
    const auto p95 = [](std::vector<double> v) { return summaryPercentile(std::move(v), 95.0); };
    std::vector<std::string> planners;
    bool people = false;  // a person was in some episode: the separation columns
    for (const auto &r : records)
    {
        if (std::find(planners.begin(), planners.end(), field(r, "replanner")) == planners.end())
            planners.push_back(field(r, "replanner"));
        people = people || std::isfinite(numberField(r, "min_separation"));
    }
    std::fprintf(out, "\n%s\n%-32s %9s %8s %10s %8s %12s %12s %12s %12s %12s %10s %9s", scenario.c_str(), "replanner",
                 "episodes", "success", "coll. mov.", "escapes", "replan p50", "replan p95", "obstr. p95",
                 "to path max", "checks p50", "rel. len", "exec p50");
    if (people)
        std::fprintf(out, " %10s %10s %12s", "min sep.", "SSM max", "v near pers.");
    std::fprintf(out, "\n");
    for (const auto &planner : planners)
    {
        std::vector<double> successes, replanMean, replanP95, obstructedP95, toPath, checks, relative, exec;
        double collisions = 0.0, escapes = 0.0, separation = INFINITY, violation = 0.0, nearSpeed = 0.0;
        for (const auto &r : records)
            if (field(r, "replanner") == planner)
            {
                successes.push_back(field(r, "success") == "1" ? 1.0 : 0.0);
                replanMean.push_back(numberField(r, "replan_time_mean"));
                replanP95.push_back(numberField(r, "replan_time_p95"));
                if (numberField(r, "obstructed_replan_calls") > 0)
                    obstructedP95.push_back(numberField(r, "obstructed_replan_time_p95"));
                if (numberField(r, "obstructed_replan_calls") > 0)
                    toPath.push_back(numberField(r, "obstruction_to_path_time_max"));
                checks.push_back(numberField(r, "replan_checks_p50"));
                relative.push_back(numberField(r, "relative_length"));
                exec.push_back(numberField(r, "execution_time"));
                // Sums and worst episodes (fmax/fmin skip the NaN of an errored episode).
                collisions += std::isnan(numberField(r, "collisions")) ? 0.0 : numberField(r, "collisions");
                escapes += std::isnan(numberField(r, "escapes")) ? 0.0 : numberField(r, "escapes");
                separation = std::fmin(separation, numberField(r, "min_separation"));
                violation = std::fmax(violation, numberField(r, "ssm_violation_time"));
                nearSpeed = std::fmax(nearSpeed, numberField(r, "max_speed_near_human"));
            }
        double rate = 0.0;
        for (double s : successes)
            rate += s;
        rate = successes.empty() ? 0.0 : 100.0 * rate / static_cast<double>(successes.size());
        std::fprintf(out, "%-32s %9zu %7.1f%% %10.0f %8.0f %9.2f ms %9.2f ms %9.2f ms %9.1f ms %12.0f %10.3f %7.2f s",
                     planner.c_str(), successes.size(), rate, collisions, escapes, 1e3 * median(replanMean),
                     1e3 * p95(replanP95), 1e3 * median(obstructedP95), 1e3 * median(toPath), median(checks),
                     median(relative), median(exec));
        if (people)
            std::fprintf(out, " %8.3f m %8.2f s %8.2f m/s", separation, violation, nearSpeed);
        std::fprintf(out, "\n");
    }
}
}  // namespace ompl_replan::tools
