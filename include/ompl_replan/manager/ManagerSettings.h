// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_MANAGER_MANAGER_SETTINGS_
#define OMPL_REPLAN_MANAGER_MANAGER_SETTINGS_

#include "ompl_replan/detail/EnumNames.h"
#include "ompl_replan/safety/SeparationMonitoring.h"

#include <algorithm>
#include <cstddef>
#include <string>

namespace ompl_replan::manager
{
/** \brief How the three loops are scheduled. */
enum class ClockMode
{
    /** One thread per loop on the wall clock (a real robot). */
    REAL_TIME,
    /** One thread calls the same steps in a fixed order on a virtual clock (benchmarks, tests). */
    SIMULATED,
    /** No thread: start() plans the first path and the caller drives executionStep(), checkStep() and
        replanStep() itself (custom schedules, step benchmarks). */
    MANUAL
};

/** \brief How a replan() call is bounded. */
enum class BudgetMode
{
    /** Wall-clock seconds (replanBudget). In the simulated clock the virtual time advances by the call's
        measured wall time, so latencies stay honest. */
    MEASURED,
    /** A number of collision checks (workBudget): the checks the replanner makes through its SpaceInformation,
        one per state checked, motions by the states of them that were checked (collision::FCLStateValidityChecker,
        "Counted checks"). The same unit for every replanner, and what planning mostly costs. Once the budget is
        spent the termination condition is true and further checks are refused (reported invalid), so a call makes
        at most the budget plus one motion's checks, over all its threads (each check takes its share of the budget
        atomically: of the motion checks under way when it runs out, one ends as it would, the others are refused at
        their next state). In the simulated clock a call, and each path it reports on the
        way, counts as lasting replanBudget x checks made / workBudget of virtual time: work other than checks is
        not charged (the benchmark reports wall and CPU time per call beside it). With a fixed seed an episode is
        exactly reproducible (except with a multi-threaded replanner). */
    WORK
};

constexpr const char *toString(ClockMode c)
{
    constexpr const char *names[] = {"real", "simulated", "manual"};
    return ompl_replan::detail::enumName<ClockMode::MANUAL>(c, names);
}

/** \brief Every rate, budget and tolerance of a ReplanManager. validate() says what is wrong. */
struct ManagerSettings
{
    /** Trajectory execution rate (Hz). */
    double executionRate{500.0};
    /** Scene check rate (Hz). */
    double checkRate{100.0};
    /** Replanning period (s). */
    double replanPeriod{0.1};
    /** Time budget of one replan() call (s); must not exceed replanPeriod. Negative: 0.9 x replanPeriod. */
    double replanBudget{-1.0};
    /** Replan from the trajectory sampled this far ahead (s). Negative: 1.1 x replanPeriod. */
    double lookahead{-1.0};
    ClockMode clock{ClockMode::REAL_TIME};
    BudgetMode budget{BudgetMode::MEASURED};
    /** Collision checks allowed per replan() call with BudgetMode::WORK (ten times as many for the first plan). */
    std::size_t workBudget{20000};
    /** A new path replaces the current one only when it is shorter by this fraction (joint-space length from the
        replanning configuration to the goal), so that a replanner improving its path by small steps, or reporting
        the paths it finds on the way (planners::IntermediatePaths), does not make the robot switch all the time.
        Within one call, each path reported must be this much shorter than the one before. An obstructed current path
        is replaced by any valid one. In [0, 1). */
    double switchMargin{0.02};
    /** The goal is reached when the commanded configuration is this close to it (Euclidean, joint space). */
    double goalTolerance{1e-3};
    /** An episode fails when the goal is not reached within this time (s). */
    double timeLimit{60.0};
    /** Distance along the path (joint-space units) kept free before an obstruction when stopping. */
    double stopMargin{0.02};
    /** The replanner plans around the obstacles inflated by this much (m; collision::inflatedSnapshot()), so that the
        executed trajectory, whose samples fall between the states the replanner checked, keeps clear of the real
        obstacles the manager checks it against. Without it, a path that grazes an obstacle passes the
        replanner's discrete check but not the manager's, and a replanner that keeps returning it leaves the robot
        stopped. Per obstacle, halved (down to 1/64) until the replanning configuration and the goal stay free of
        it: an obstacle the robot stands on or reaches into gets less or none. */
    double planningPadding{0.01};
    /** How fast the applied speed scaling follows the requested one (1/s), so that scaling changes stay smooth. The
        rate is also capped so that the extra acceleration of a changing scaling stays within the reserve below. */
    double speedScalingRate{2.0};
    /** Share of the acceleration limits the time law leaves unused so that the speed scaling can change within the
        limits; the fastest scaling change is reserve x min(a_max / v_max) per second (e.g. 1 to 0 in 2.4 s for the
        Panda with a_max = 3). A larger reserve slows every motion, a smaller one slows scaling changes. */
    double speedScalingReserve{0.3};
    /** Corner blend tolerance of the time law (joint-space units): the executed motion stays this close to the
        checked path. */
    double blendTolerance{0.01};

    /** How far ahead (s of manager time) the path check checks the timed trajectory against where moving obstacles
        are predicted to be at each instant (collision::PredictedScene); past it, against where the prediction leaves
        them at its end. Negative: the robot's braking time from full speed plus one replanning period (the
        shortest horizon that lets it stop for what it sees and replan once). */
    double checkHorizon{-1.0};
    /** The slab of time each predicted snapshot of the in-time check covers (s): a moving obstacle is grown by
        what it sweeps in a slab, so shorter slabs are tighter and cost more snapshots. */
    double predictionSlab{0.05};
    /** When a moving obstacle is predicted to reach the robot where it stands or brakes, ask the replanner for a
        path to a nearby configuration clear of the obstacle's predicted sweep (a temporary goal), then on to the
        goal. */
    bool escape{true};
    /** Speed and separation monitoring for obstacles marked human (docs/safety.md): protective stops; the reaction
        time T_r, when negative, is separationReactionTime(). */
    safety::SeparationParameters separation;
    /** Keep the protective separation from every moving obstacle too, not only from people, with an object's
        terms (safety::SeparationScope::PEOPLE_AND_MOVING_OBSTACLES: its measured speed plus the prediction's
        margin rate, no intrusion distance). The in-time check assumes constant velocities; this keeps the robot
        able to stop before an obstacle that turns or bounces reaches it, at the price of slowing near moving
        obstacles and of escapes (a robot held for an obstacle does not step aside from it). Default false: for
        scenes whose moving obstacles change course unpredictably (docs/safety.md). */
    bool separationFromMovingObstacles{false};

    /** \brief How far ahead of the robot (s of the time law) a trajectory made now is spliced in: three execution
        cycles, at least 10 ms. */
    double spliceLead() const
    {
        return std::max(0.01, 3.0 / executionRate);
    }
    /** \brief T_r derived from the rates: a person is seen at the next scene check, and the brake it calls for is
        spliced in spliceLead() later, then commanded in the next execution cycle. */
    double separationReactionTime() const
    {
        return 1.0 / checkRate + spliceLead() + 1.0 / executionRate;
    }
    /** \brief The replan budget with the default applied. */
    double effectiveReplanBudget() const
    {
        return replanBudget < 0.0 ? 0.9 * replanPeriod : replanBudget;
    }
    /** \brief The look-ahead with the default applied. */
    double effectiveLookahead() const
    {
        return lookahead < 0.0 ? 1.1 * replanPeriod : lookahead;
    }
    /** \brief Throws ompl_replan::Exception naming the first setting that is zero, negative, not finite or
        inconsistent (a budget longer than the period, a check slower than replanning, ...). */
    void validate() const;
};
}  // namespace ompl_replan::manager

#endif
