// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TOOLS_EPISODE_METRICS_
#define OMPL_REPLAN_TOOLS_EPISODE_METRICS_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace ompl_replan::tools
{
/** \brief The \e p-th percentile (0 <= p <= 100) of \e values, interpolated linearly between the closest ranks
    (the usual "linear" definition: p = 0 gives the minimum, 100 the maximum, 50 the median). NaN for no values.
    Throws ompl_replan::Exception for \e p outside [0, 100] or NaN. */
double percentile(std::vector<double> values, double p);
/** \brief Arithmetic mean; NaN for no values. */
double mean(const std::vector<double> &values);
/** \brief Population standard deviation (divides by n); NaN for no values. */
double standardDeviation(const std::vector<double> &values);

/** \brief Summary of a sample. Every field is 0 when \e count is 0. */
struct SampleSummary
{
    std::size_t count{0};
    double mean{0.0};
    double std{0.0};
    double min{0.0};
    double p50{0.0};
    double p95{0.0};
    double max{0.0};
};
SampleSummary summarize(const std::vector<double> &values);

/** \brief What one episode measured (design.md section 5). Times in seconds, lengths in joint-space units or
    metres (tool tip). Summaries over no values are 0 (see the counts). */
struct EpisodeMetrics
{
    std::string replanner;
    std::uint64_t seed{0};
    std::size_t episode{0};

    /** Goal reached within the time limit with no collision while moving (collisions == 0); a robot hit while it
        stood still (collisionsStopped) does not fail the episode. */
    bool success{false};
    bool goalReached{false};
    /** False when no first path was found (the episode did not start). */
    bool initialPathFound{false};
    /** The manager's final state (manager::toString(ManagerState)), or "no initial path". */
    std::string finalState;

    /** Collision onsets of any robot link with the true scene while the robot moved. */
    std::size_t collisions{0};
    /** Collision onsets while the robot stood still. */
    std::size_t collisionsStopped{0};
    /** Dynamic obstacles that appeared in the true scene (spawned on the path, or of any other motion). */
    std::size_t obstaclesSpawned{0};

    double jointLength{0.0};
    double toolLength{0.0};
    /** Joint-space distance from start to goal. */
    double startGoalDistance{0.0};
    /** Length of the first path (joint space). */
    double initialPathLength{0.0};
    /** Manager time at the end of the episode (goal reached or failure). */
    double executionTime{0.0};

    /** replan() call durations (s of wall time), all calls. */
    std::size_t replanCalls{0};
    double replanTimeMean{0.0};
    double replanTimeStd{0.0};
    double replanTimeP50{0.0};
    double replanTimeP95{0.0};
    double replanTimeMax{0.0};
    /** CPU time of the calling thread in the longest call (much less than replanTimeMax: it waited for a core; on a
        virtual machine that reports no steal time, a vCPU the host takes away still counts as CPU time). */
    double replanTimeMaxCpu{0.0};
    /** Collision checks per call (manager::BudgetMode::WORK's unit, counted whatever the budget): median and
        largest; the checks refused because the work budget was spent. */
    double replanChecksP50{0.0};
    std::size_t replanChecksMax{0};
    std::size_t refusedChecks{0};
    /** Paths the replanner reported during its calls that the manager published before the call ended
        (manager::ManagerStatistics::reportedPaths). */
    std::size_t reportedPaths{0};
    /** The calls made while the path was obstructed. */
    std::size_t obstructedReplanCalls{0};
    double obstructedReplanTimeP50{0.0};
    double obstructedReplanTimeP95{0.0};
    double obstructedReplanTimeMax{0.0};

    /** From an obstruction of the path to a switch onto a valid path (or the path clearing): how many ended so,
        and how long they took. */
    std::size_t resolvedObstructions{0};
    double obstructionToPathMean{0.0};
    double obstructionToPathMax{0.0};

    /** FCL distance from the robot to the true scene (+infinity without obstacles, 0 after a contact). */
    double minimumClearance{std::numeric_limits<double>::infinity()};
    /** People (obstacles marked human) in the true scene, EpisodeMonitor: the smallest distance between a robot link
        and a person (m; +infinity when no person was there), the time the robot moved while a person was closer
        than the protective separation distance S_p (s), and the largest speed of a robot point while a person was
        within EpisodeMonitorOptions::nearHumanDistance (m/s; 0 when none came that close). */
    double minSeparation{std::numeric_limits<double>::infinity()};
    double ssmViolationTime{0.0};
    double maxSpeedNearHuman{0.0};
    /** Escape paths taken (manager::ManagerStatistics::escapes) and protective stops for people
        (ManagerStatistics::separationStops). */
    std::size_t escapes{0};
    std::size_t separationStops{0};
    std::size_t pathSwitches{0};
    std::size_t stops{0};
    std::size_t replannerFaults{0};
    std::size_t missedSwitches{0};
    /** Commands checked against the true scene, and commands lost by the monitor (should be 0). */
    std::size_t commandsChecked{0};
    std::size_t commandsDropped{0};
};
}  // namespace ompl_replan::tools

#endif
