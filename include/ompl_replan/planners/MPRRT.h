// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_MPRRT_
#define OMPL_REPLAN_PLANNERS_MPRRT_

#include "ompl_replan/planners/IntermediatePaths.h"
#include "ompl_replan/planners/Replanner.h"

#include <ompl/base/Goal.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>

#include <atomic>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ompl_replan::planners
{
OMPL_CLASS_FORWARD(MPRRT);

/**
   @anchor gMPRRT
   @par Short description
   Multi-parallel RRT: every replanning problem is solved from scratch by several RRTs at once, one per
   thread, and the shortest path any of them found is kept. As the number of parallel planners grows, the
   chance that the best of them is close to optimal grows with it (Sun, Patil and Alterovitz). This is the
   "MPRRT" of the OpenMORE replanning benchmarks, not Zucker's multipartite RRT.

   Each call (solve() or replan()) starts \e threads workers, the first in the calling thread and the others
   in threads of their own; all of them are joined before the call returns. Each worker owns its planners
   (allocated by name with allocateGeometricPlanner(), "RRTConnect" by default), its ProblemDefinition, and through
   them its own sampler, random number generator and path simplifier; the workers share only the
   SpaceInformation (whose validity checker and motion validator must be thread-safe, as ours are), the
   goal (calls that may change it, such as GoalStates::sampleGoal(), are serialized by a lock) and the
   termination condition, which every worker evaluates once per iteration (it must be thread-safe, as
   OMPL's are; a ompl::base::PlannerTerminationCondition::terminate() from any thread stops all workers at
   their next iteration). A worker plans from the start to the goal, shortcuts the path it found with
   ompl::geometric::PathSimplifier (parameter \e simplify; a shortcut path that fails a full re-check, or
   that the termination condition leaves unchecked, is replaced by the planner's own path) and, with
   \e restart set (the default, as in OpenMORE, where each thread plans again until 98 % of the time is used),
   plans again from scratch until the termination condition, keeping its shortest path and the tree that
   produced it. Workers also stop once a path as short as the distance to a GoalRegion is found, which cannot
   be improved. Every path a worker finds (before and after shortcutting) goes to the problem definition's
   intermediate-solution callback from that worker's thread when it is shorter than every one before
   (IntermediatePaths), all before the join. Counters are kept per worker and merged after the join. The shortest
   path over all workers is the
   result; getPlannerData() exports the tree that produced it (or, when no worker found a path, the tree of a worker
   that got closest), and getThreadReports() what each worker did. So that a call returns within a few milliseconds of
   its termination condition however large the trees grew, nothing is freed after it: the other trees of a call are kept
   until the workers of the next call free them, in parallel, first thing (clear() and the destructor free them too);
   the tree sizes of RRT and RRTConnect are read in constant time.

   Under manager::BudgetMode::WORK the workers share the checker's budget of collision checks, which each check takes
   its share of atomically: a call makes at most the budget plus one motion's checks over all workers
   (collision::FCLStateValidityChecker, "Counted checks"). A worker looks at the termination condition again just
   before each run; a run whose start state was refused all the same, because another worker spent the last check in
   between (a worker preempted there), counts as the end of the budget (a timeout), not as an invalid start (the inner
   planner still logs that its start tree could not be initialized).

   The first solve() runs this scheme from the ProblemDefinition's start states to its goal, adding the
   best path to the ProblemDefinition under this planner's name (an approximate one when no worker found an
   exact path and the inner planner gives approximate solutions). A solve() after another on the same problem
   (the same start states, goal and objective, no clear() between) goes on as OMPL's contract asks: the first
   worker continues the tree kept from the call before (the other workers start trees of their own), and that
   tree stays the exported one until a worker finds an exact path. Paths are ranked by length
   (SpaceInformation::distance summed along the path), as the edge costs of a ReplanRequest are; the
   ProblemDefinition's optimization objective, if any, is passed to the inner planners.

   replan() plans from ReplanRequest::configuration() to the goal of that ProblemDefinition in problem
   definitions of its own and never adds solutions to the user's one. Nothing is reused between calls
   (ReplanStatistics::nodesReused is 0): \e nodesAdded counts the vertices of every tree grown in the call,
   \e nodesRemoved those thrown away (the tree kept from the previous call and every tree of this call but the
   one kept), and \e iterations the termination-condition evaluations of all workers. The trigger is
   CONTINUOUS by default (as in OpenMORE: the planner is asked every replanning period): when the request's
   path is free, a new path is returned only if it is shorter than ReplanRequest::cost(), otherwise the
   result is ReplanStatus::KEPT_PATH; in a metric space, a free path already as short as the distance to a
   GoalRegion is kept without planning.

   Unlike OpenMORE, the workers sample the whole space rather than the informed set of the current path
   cost: they use the inner planner's own sampling.

   @par Parameters
   - \e threads (unsigned int, default min(5, std::thread::hardware_concurrency()); 0: hardware
     concurrency): the number of parallel planners. OpenMORE's benchmarks use 5; more threads than cores
     only share the cores.
   - \e inner_planner (string, default "RRTConnect"): the planner of every worker, by name
     (geometricPlannerNames()); it must allow several instances to run at once on one SpaceInformation, as
     RRT and RRTConnect do. An unknown name throws ompl_replan::Exception listing the known ones. The reference
     (OpenMORE's MPRRT) runs RRT, which \e inner_planner=RRT gives; RRTConnect is the default because it finds
     paths far more often within a short budget: on the UR5e scene of docs/benchmarks.md, with 90 ms per call,
     MPRRT reached the goal in 0 of 10 episodes over RRT and in 10 of 10 over RRTConnect.
   - \e range (double, default 0): forwarded to the inner planners' "range" when they have one; 0 leaves
     their own (self-configured) value.
   - \e simplify (bool, default true): shortcut every path found, in the worker that found it.
   - \e restart (bool, default true): plan again from scratch after each path until the termination
     condition; when false each worker plans once and the call returns when every worker has a path (or the
     termination condition ends it).
   - \e continuous (bool, default true): the trigger, CONTINUOUS when true, ON_OBSTRUCTION when false.

   @par External documentation
   W. Sun, S. Patil, R. Alterovitz, "High-frequency replanning under uncertainty using parallel
   sampling-based motion planning", IEEE Transactions on Robotics, 2015. DOI:
   <a href="https://doi.org/10.1109/TRO.2015.2380051">10.1109/TRO.2015.2380051</a>.<br>
   C. Tonola, M. Beschi, M. Faroni, N. Pedrocchi, "OpenMORE: an open-source tool for sampling-based path
   replanning in ROS", IEEE International Conference on Emerging Technologies and Factory Automation (ETFA),
   2023. DOI: <a href="https://doi.org/10.1109/ETFA54631.2023.10275365">10.1109/ETFA54631.2023.10275365</a>
   (the MPRRT of its replanners_lib).
*/

/** \brief Multi-parallel RRT (Sun, Patil, Alterovitz 2015): several RRTs from scratch in parallel threads,
    the shortest path kept. */
class MPRRT : public Replanner
{
public:
    /** \brief What one worker did in the last solve() or replan(). */
    struct ThreadReport
    {
        /** Inner planner runs (solve() calls of the inner planner). */
        std::size_t runs{0};
        /** Runs that gave an exact solution. */
        std::size_t solutions{0};
        /** Termination-condition evaluations (one per iteration of the inner planner). */
        std::size_t iterations{0};
        /** Vertices of all the trees the worker grew. */
        std::size_t vertices{0};
        /** Length of the worker's shortest path (after shortcutting); infinity when it found none. */
        double bestLength{std::numeric_limits<double>::infinity()};
        /** Whether the worker ran at all (a thread that could not be started did not). */
        bool started{false};
    };

    /** \brief Constructor. */
    explicit MPRRT(const ompl::base::SpaceInformationPtr &si);
    ~MPRRT() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;

    ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) override;

    void clear() override;

    /** \brief The tree that produced the best path of the last solve() or replan() (its vertices point into
        that tree until the next call or clear()), plus the properties "replans INTEGER", "threads INTEGER",
        "best thread INTEGER" (-1 when no worker found a path), "iterations INTEGER", and per worker i
        "thread i best length REAL", "thread i runs INTEGER" and "thread i iterations INTEGER". */
    void getPlannerData(ompl::base::PlannerData &data) const override;

    /** \brief The number of parallel planners; 0 stands for std::thread::hardware_concurrency(). */
    void setThreads(unsigned int threads)
    {
        threads_ = threads;
    }
    unsigned int getThreads() const
    {
        return threads_;
    }
    /** \brief The number of workers a call starts: getThreads(), or the hardware concurrency for 0. */
    unsigned int numThreads() const;

    /** \brief The planner of every worker, by name (allocateGeometricPlanner()). Throws
        ompl_replan::Exception for an unknown name, keeping the current one. */
    void setInnerPlanner(const std::string &plannerName);
    const std::string &getInnerPlannerName() const
    {
        return innerName_;
    }

    /** \brief The inner planners' "range", when they have one (0 keeps their own value). */
    void setRange(double range);
    double getRange() const
    {
        return range_;
    }

    /** \brief Whether each worker plans again from scratch after a path, until the termination condition. */
    void setRestart(bool restart)
    {
        restart_ = restart;
    }
    bool getRestart() const
    {
        return restart_;
    }

    /** \brief What each worker did in the last solve() or replan() (empty before the first call). */
    const std::vector<ThreadReport> &getThreadReports() const
    {
        return reports_;
    }

    /** \brief The worker whose path was the result of the last call; -1 when none found a path. */
    int getBestThread() const
    {
        return bestThread_;
    }

protected:
    /** \brief The outcome of one parallel search. */
    struct Search
    {
        /** The shortest exact path, or null. */
        std::shared_ptr<ompl::geometric::PathGeometric> path;
        /** With no exact path: the approximate path closest to the goal, or null. */
        std::shared_ptr<ompl::geometric::PathGeometric> approximate;
        double approximateDifference{std::numeric_limits<double>::infinity()};
        /** A status other than TIMEOUT or a solution that an inner planner returned (INVALID_GOAL, ...). */
        ompl::base::PlannerStatus error{ompl::base::PlannerStatus::UNKNOWN};
        ReplanStatistics statistics;
    };

    /** \brief A planner and the problem it solved: the tree exported by getPlannerData(). */
    struct Slot
    {
        ompl::base::PlannerPtr planner;
        ompl::base::ProblemDefinitionPtr problem;
        std::size_t vertices{0};
        /** The goal and objective the caller gave (the problem may hold a wrapper of the goal). */
        const ompl::base::Goal *goal{nullptr};
        const ompl::base::OptimizationObjective *objective{nullptr};
    };

    /** \brief Runs the workers from \e starts to \e goal under \e ptc, keeps the best tree in kept_ and fills
        reports_; workers stop early once a path no longer than \e lowerBound is found. The first worker goes on
        with \e resumed when it has a planner (a solve() after a solve() on the same problem). Every path a worker
        finds goes to \e reports from that worker's thread, before the join (and, when \e configuration is given,
        made to start exactly at it). */
    Search search(const std::vector<const ompl::base::State *> &starts, const ompl::base::GoalPtr &goal,
                  const ompl::base::OptimizationObjectivePtr &objective, double lowerBound,
                  const ompl::base::PlannerTerminationCondition &ptc, Slot resumed, IntermediatePaths &reports,
                  const ompl::base::State *configuration);

    /** \brief The length no path from \e state to the goal of pdef_ can beat (0 when unknown). */
    double lowerBound(const ompl::base::State *state) const;

    /** \brief Moves the kept tree to the retired ones; returns its vertex count. */
    std::size_t retireKept();

    /** \brief Whether the tree kept from the last call plans from exactly \e starts to the problem's goal. */
    bool keptFits(const std::vector<const ompl::base::State *> &starts,
                  const ompl::base::OptimizationObjectivePtr &objective) const;

    /** \brief One parallel planner and its counters (defined in MPRRT.cpp). */
    struct Worker;

    /** \brief A new slot for a search from \e starts to \e goal: an inner planner, set up (in the calling
        thread), on a ProblemDefinition of its own. */
    Slot makeSlot(const std::vector<const ompl::base::State *> &starts, const ompl::base::GoalPtr &goal,
                  const ompl::base::OptimizationObjectivePtr &objective) const;

    /** \brief The number of parallel planners (0: hardware concurrency). */
    unsigned int threads_;

    /** \brief The name the inner planners are allocated by. */
    std::string innerName_{"RRTConnect"};

    /** \brief The range to forward to the inner planners (0: their own). */
    double range_{0.0};

    /** \brief Plan again after each path until the termination condition. */
    bool restart_{true};

    /** \brief The tree of the best path of the last call. */
    Slot kept_;

    /** \brief The other trees of the last call: the workers of the next call free them first, in parallel, so that
        no call spends time freeing trees after its termination condition; clear() and the destructor free them
        too. */
    std::vector<Slot> retired_;

    /** \brief What each worker did in the last call. */
    std::vector<ThreadReport> reports_;

    /** \brief The worker of the best path of the last call (-1: none). */
    int bestThread_{-1};

    /** \brief replan() calls; atomic because progress properties are read from another thread. */
};
}  // namespace ompl_replan::planners

#endif
