// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_ANYTIME_DRRT_
#define OMPL_REPLAN_PLANNERS_ANYTIME_DRRT_

#include "ompl_replan/planners/DRRT.h"
#include "ompl_replan/planners/IntermediatePaths.h"

#include <atomic>
#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

namespace ompl_replan::planners
{
OMPL_CLASS_FORWARD(AnytimeDRRT);

/**
   @anchor gAnytimeDRRT
   @par Short description
   Anytime Dynamic RRT is DRRT (see @ref gDRRT) plus the cost-bounded improvement of Anytime RRTs. Once a
   path of cost c is known, improvement rounds grow the goal-rooted tree again under the bound
   <tt>c_s = (1 - cost_improvement) c</tt>:
   - the tree is first pruned to the nodes whose cost to the root plus distance to the robot is below c_s
     (the nodes that could lie on a better path; the branch of the last returned path is kept);
   - samples come from the informed set, the states whose distance to the robot plus distance to a root is
     below c_s: drawn directly with ompl::base::PathLengthDirectInfSampler in R^n, SE(2) and SE(3), by
     rejection of uniform samples in any other space;
   - the node to extend is chosen among the \e neighbors nearest ones by the least
     <tt>d_b * distance + (1 - d_b) * cost</tt>, trying them in that order; a new node is kept only when its
     cost to the root plus its distance to the robot is below c_s, and the robot connects only through a
     branch cheaper than c_s;
   - each path found is shortcut (\e simplify), becomes the best, lowers the bound, and shifts the
     selection from distance to cost: d_b decreases by \e bias_delta down to \e min_distance_bias.
   A round fails when it finds nothing within \e round_iterations iterations; a round may span several
   calls (a call that runs out of time leaves it to the next one), and a failed round is followed by a new
   tree (only the roots and the branch of the last returned path stay), as in the sequence of trees of
   Anytime RRTs, which also bounds the tree. Improvement stops for the call after \e max_failed_rounds
   failures in a row, when no path can be shorter than c_s (the bound is below the distance from the robot
   to the goal), or when the termination condition says so. Nodes that could still lie on a better path
   stay between calls: their cost to the goal does not depend on where the robot is.

   replan() is called every replanning period (ReplanTrigger::CONTINUOUS). When the request is obstructed
   it first repairs the tree exactly as DRRT does (invalidation near the obstruction, trimming, regrowth,
   verification of the branch; d_b is reset to \e distance_bias) and then improves the repaired path; when it
   is free, it improves on ReplanRequest::cost() and returns ReplanStatus::KEPT_PATH if nothing shorter was
   found. Every returned path is checked on the snapshot of the call (see @ref gDRRT). solve() grows the
   first path as DRRT and improves it until one of the stopping rules above (or the problem's optimization
   objective) is met, reporting each better path to the problem's intermediate-solution callback.

   Costs are path lengths (SpaceInformation::distance), as in ReplanRequest.

   @par Parameters
   Those of DRRT (\e range, \e goal_bias, \e simplify, \e recheck_all, \e recheck_radius), and
   - \e cost_improvement (double, default 0.1, the paper's epsilon_f and the reference implementation's
     cost_impr): each new path must be shorter than (1 - cost_improvement) times the best one.
   - \e distance_bias (double, default 0.9, the reference implementation's initial bias): d_b of the first
     improvement round (the first path is grown with d_b = 1, as in the paper).
   - \e bias_delta (double, default 0.1, the paper's delta_d and the reference implementation's delta):
     decrease of d_b after each improvement.
   - \e min_distance_bias (double, default 0.1, the reference implementation's floor).
   - \e neighbors (unsigned, default 10): nearest nodes ranked for each extension.
   - \e max_failed_rounds (unsigned, default 3, the reference implementation's FAILED_ITER).
   - \e round_iterations (unsigned, default 10000, the reference implementation's per-round limit).

   @par External documentation
   D. Ferguson, A. Stentz, "Anytime, Dynamic Planning in High-dimensional Search Spaces", IEEE International
   Conference on Robotics and Automation (ICRA), 2007. IEEE Xplore document 4209270:
   <a href="https://ieeexplore.ieee.org/document/4209270">ieeexplore.ieee.org/document/4209270</a>.
   Its base: D. Ferguson, A. Stentz, "Anytime RRTs", IEEE/RSJ International Conference on Intelligent Robots
   and Systems (IROS), 2006.
*/

/** \brief Anytime Dynamic RRT (Ferguson, Stentz 2007): DRRT plus cost-bounded anytime improvement. */
class AnytimeDRRT : public DRRT
{
public:
    explicit AnytimeDRRT(const ompl::base::SpaceInformationPtr &si);
    ~AnytimeDRRT() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;

    ReplanResult replan(const ReplanRequest &request, const ompl::base::PlannerTerminationCondition &ptc) override;

    void clear() override;

    /** \brief DRRT's tree and properties, plus "best cost REAL" (the length of the last returned path). */
    void getPlannerData(ompl::base::PlannerData &data) const override;

    /** \brief Relative improvement each new path must bring, in (0, 1). */
    void setCostImprovement(double improvement);
    double getCostImprovement() const
    {
        return costImprovement_;
    }

    /** \brief Distance weight of the node selection in the first improvement round, in [0, 1]. */
    void setDistanceBias(double bias);
    double getDistanceBias() const
    {
        return distanceBias_;
    }

    /** \brief Decrease of the distance weight after each improvement, in [0, 1]. */
    void setBiasDelta(double delta);
    double getBiasDelta() const
    {
        return biasDelta_;
    }

    /** \brief Least distance weight, in [0, 1]. */
    void setMinDistanceBias(double bias);
    double getMinDistanceBias() const
    {
        return minDistanceBias_;
    }

    /** \brief Nearest nodes ranked for each extension (at least 1). */
    void setNeighbors(unsigned int neighbors);
    unsigned int getNeighbors() const
    {
        return neighbors_;
    }

    /** \brief Failed rounds in a row after which improvement stops (at least 1). */
    void setMaxFailedRounds(unsigned int rounds);
    unsigned int getMaxFailedRounds() const
    {
        return maxFailedRounds_;
    }

    /** \brief Iterations after which a round without a better path fails (at least 1). */
    void setRoundIterations(unsigned int iterations);
    unsigned int getRoundIterations() const
    {
        return roundIterations_;
    }

    /** \brief Length of the last path returned (infinity before the first). */
    double getBestCost() const
    {
        return bestCost_.load();
    }

    /** \brief Distance weight the next improvement round will use. */
    double getCurrentDistanceBias() const
    {
        return currentDistanceBias_;
    }

protected:
    /** \brief The best path of a call. */
    struct Best
    {
        std::shared_ptr<ompl::geometric::PathGeometric> path;
        double cost{std::numeric_limits<double>::infinity()};
        std::size_t reused{0};
    };

    /** \brief Makes \e leaf's branch (shortcut) the best path; hands it to \e reports before and after the
        shortcutting. */
    void takeBranch(Motion *leaf, Best &best, const ompl::base::PlannerTerminationCondition &ptc,
                    IntermediatePaths &reports);

    /** \brief Improvement rounds on \e best, from \e targets (the robot, or the starts in solve()); each better
        path goes to \e reports. */
    void improve(const std::vector<const ompl::base::State *> &targets, Best &best,
                 const ompl::base::PlannerTerminationCondition &ptc, bool solving, IntermediatePaths &reports);

    /** \brief Removes the nodes that cannot lie on a branch shorter than \e bound from one of \e targets,
        keeping the branch of the last returned path. */
    void prune(const std::vector<const ompl::base::State *> &targets, double bound);

    double costImprovement_{0.1};
    double distanceBias_{0.9};
    double biasDelta_{0.1};
    double minDistanceBias_{0.1};
    unsigned int neighbors_{10};
    unsigned int maxFailedRounds_{3};
    unsigned int roundIterations_{10000};

    /** \brief d_b of the next round. */
    double currentDistanceBias_{0.9};

    /** \brief Iterations spent so far in the current improvement round (a round may span several calls). */
    std::size_t roundProgress_{0};

    /** \brief Read by a progress property from other threads. */
    std::atomic<double> bestCost_{std::numeric_limits<double>::infinity()};
};
}  // namespace ompl_replan::planners

#endif
