// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_FROM_SCRATCH_
#define OMPL_REPLAN_PLANNERS_FROM_SCRATCH_

#include "ompl_replan/planners/Replanner.h"

#include <ompl/base/OptimizationObjective.h>

#include <atomic>
#include <cstddef>
#include <string>

namespace ompl_replan::planners
{
OMPL_CLASS_FORWARD(FromScratch);

/**
   @anchor gFromScratch
   @par Short description
   The baseline replanner. Every replanning problem is solved anew by an ordinary OMPL geometric planner
   (RRTConnect by default; any name of geometricPlannerNames()), and the path found is shortcut with
   ompl::geometric::PathSimplifier in what is left of the same termination condition. Nothing is kept
   between calls: each replan() clears the inner planner first, so ReplanStatistics::nodesReused is
   always 0 and ReplanStatistics::nodesRemoved is the size of the graph thrown away.

   A first solve() behaves as the inner planner's would: it runs on the ProblemDefinition given to this
   planner (so termination conditions built on it, intermediate-solution callbacks and
   ompl::tools::Benchmark work unchanged), repeated calls resume the inner planner, and the simplified
   path, when better, is added to the ProblemDefinition next to the inner planner's own solution, under
   this planner's name. An optimizing inner planner (RRTstar, BITstar, ...) runs until the termination
   condition unless its objective is satisfied, so it leaves no time for shortcutting.

   replan() plans from ReplanRequest::configuration() to the goal of that ProblemDefinition (with its
   optimization objective, if any) in a ProblemDefinition of its own, and never adds solutions to the
   user's one.

   When the request's path is free (no infinite edge cost), the new path is returned only if it is
   shorter than ReplanRequest::cost(); otherwise the result is ReplanStatus::KEPT_PATH. With the
   ON_OBSTRUCTION trigger the manager asks only for obstructed paths, so in practice this matters for
   the CONTINUOUS trigger (parameter \e continuous), under which FromScratch keeps looking for a shorter
   path every replanning period. In a metric space, a free path already as short as the distance to a
   GoalRegion is kept without planning.

   The path found goes to the problem definition's intermediate-solution callback (IntermediatePaths) before it is
   shortcut, the shortcut one after (and the inner planner's own intermediate solutions, RRTstar's, on the way).

   @par Parameters
   - \e planner (string, default "RRTConnect"): the inner planner, by name. Setting it allocates a new
     inner planner; an unknown name throws ompl_replan::Exception listing the known ones.
   - \e simplify (bool, default true): shortcut every path found.
   - \e range (double, default 0): forwarded to the inner planner's "range" when it has one; 0 leaves
     the inner planner's own (self-configured) value. Reads back the inner planner's value.
   - \e continuous (bool, default false): the trigger, CONTINUOUS when true, ON_OBSTRUCTION when false.

   Other settings of the inner planner are reached through getInnerPlanner()->params(); they are lost
   when \e planner changes.

   @par External documentation
   None: this is the usual "replan from scratch" baseline of the replanning literature, built from OMPL's
   planners and ompl::geometric::PathSimplifier.
*/

/** \brief Replanning baseline: plans every replanning problem anew with any OMPL geometric planner. */
class FromScratch : public Replanner
{
public:
    /** \brief Constructor. \e plannerName is the inner planner (see geometricPlannerNames()). */
    explicit FromScratch(const ompl::base::SpaceInformationPtr &si, const std::string &plannerName = "RRTConnect");
    ~FromScratch() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;

    ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) override;

    void setup() override;

    void clear() override;

    /** \brief Forgets the query and keeps what the inner planner keeps in its own clearQuery() (PRM and
        LazyPRM keep their roadmap). */
    void clearQuery() override;

    void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;

    /** \brief The inner planner's graph of the last solve() or replan() (its vertices point into the inner
        planner's memory until the next call or clear()), plus the property "replans INTEGER". */
    void getPlannerData(ompl::base::PlannerData &data) const override;

    /** \brief Replaces the inner planner with a new one allocated by name (allocateGeometricPlanner()).
        Throws ompl_replan::Exception for an unknown name, leaving the current inner planner in place. */
    void setInnerPlanner(const std::string &plannerName);

    /** \brief The name the inner planner was allocated by. */
    const std::string &getInnerPlannerName() const
    {
        return innerName_;
    }

    /** \brief The inner planner, to tune its parameters. */
    const ompl::base::PlannerPtr &getInnerPlanner() const
    {
        return inner_;
    }

    /** \brief The inner planner's "range", when it has one (0 keeps the inner planner's own value). */
    void setRange(double range);
    double getRange() const;

protected:
    /** \brief Vertices in the inner planner's graph; \e iterations gets its "iterations INTEGER" property
        (0 when it does not report one). */
    std::size_t innerGraphSize(std::size_t &iterations) const;

    /** \brief Gives the inner planner \e pdef (clearing it first when it had another one). */
    void attachInner(const ompl::base::ProblemDefinitionPtr &pdef);

    /** \brief The inner planner. */
    ompl::base::PlannerPtr inner_;

    /** \brief The name inner_ was allocated by. */
    std::string innerName_;

    /** \brief The range to forward to the inner planner (0: its own). */
    double range_{0.0};

    /** \brief Vertices in the inner planner's graph after the last call. */
    std::size_t lastGraphSize_{0};

    /** \brief replan() calls; atomic because progress properties are read from another thread. */
};
}  // namespace ompl_replan::planners

#endif
