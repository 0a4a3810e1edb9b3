// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_PLANNERS_MARS_CONNECTION_SEARCH_
#define OMPL_REPLAN_PLANNERS_MARS_CONNECTION_SEARCH_

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include <cstddef>
#include <memory>

namespace ompl_replan::planners::mars
{
/** \brief Shortcuts \e path with \e simplifier (vertex reduction and shortcutting) in short rounds, checking
    \e ptc between rounds; stops after a few rounds without change. The first and last states are kept. Every edge
    of the result passes a motion check with the path's SpaceInformation (shortcuts whose new edges would not are
    dropped). Returns true when the path changed. */
bool shortenPath(ompl::geometric::PathSimplifier &simplifier, ompl::geometric::PathGeometric &path,
                 const ompl::base::PlannerTerminationCondition &ptc);

/** \brief The informed sub-search of MARS: a bidirectional RRT (RRT-Connect) between two fixed states whose
    samples and trees are confined to the informed set of a cost bound.

    With foci \e from and \e to and bound c, the informed set is the prolate hyperspheroid
    {x : d(from, x) + d(x, to) < c}. Samples are drawn from it directly (ompl::base::PathLengthDirectInfSampler,
    for R^n, SE(2) and SE(3)) or by rejection (ompl::base::RejectionInfSampler, any other space); without a finite
    bound the whole space is sampled uniformly. A tree node is kept only when its cost from its root plus the
    distance to the other focus stays below the bound. When the trees meet, the path is shortcut and returned if
    its length is below the bound; otherwise the search goes on. Every motion is checked with the
    SpaceInformation. */
class ConnectionSearch
{
public:
    explicit ConnectionSearch(ompl::base::SpaceInformationPtr si);
    ~ConnectionSearch();

    ConnectionSearch(const ConnectionSearch &) = delete;
    ConnectionSearch &operator=(const ConnectionSearch &) = delete;

    /** \brief The longest motion added to a tree in one step. */
    void setRange(double range)
    {
        range_ = range;
    }

    /** \brief Whether found paths are shortcut before their cost is compared with the bound. */
    void setSimplify(bool simplify)
    {
        simplify_ = simplify;
    }

    /** \brief Whether the space is sampled directly (PathLengthDirectInfSampler) rather than by rejection. */
    bool usesDirectSampling() const
    {
        return directInformed_;
    }

    /** \brief Looks for a path from \e from to \e to shorter than \e costBound (infinity: any path) in at most
        \e maxIterations iterations (one sample each) while \e ptc is false. On success \e path holds it (its
        first and last states equal \e from and \e to) and the result is true. \e iterations gets the iterations
        run. \e from and \e to must be valid states. */
    bool connect(const ompl::base::State *from, const ompl::base::State *to, double costBound,
                 unsigned int maxIterations, const ompl::base::PlannerTerminationCondition &ptc,
                 ompl::geometric::PathGeometric &path, std::size_t &iterations);

private:
    struct Motion;
    class Tree;
    enum class Growth
    {
        TRAPPED,
        ADVANCED,
        REACHED
    };

    /** \brief Extends \e tree toward \e target by at most the range, keeping the new node only when it can
        still lie on a path below \e costBound (\e otherFocus is the root of the other tree). */
    Growth grow(Tree &tree, const ompl::base::State *target, double costBound, const ompl::base::State *otherFocus,
                Motion *&added);

    ompl::base::SpaceInformationPtr si_;
    ompl::base::StateSamplerPtr uniform_;
    std::unique_ptr<ompl::geometric::PathSimplifier> simplifier_;
    ompl::base::State *scratch_{nullptr};
    double range_{0.0};
    bool simplify_{true};
    bool directInformed_{false};
};
}  // namespace ompl_replan::planners::mars

#endif
