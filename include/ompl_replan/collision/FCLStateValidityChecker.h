// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_COLLISION_FCL_STATE_VALIDITY_CHECKER_
#define OMPL_REPLAN_COLLISION_FCL_STATE_VALIDITY_CHECKER_

#include "ompl_replan/collision/SceneSnapshot.h"
#include "ompl_replan/robot/RobotModel.h"

#include <ompl/base/StateValidityChecker.h>

#include <Eigen/Core>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ompl_replan::collision
{
namespace detail
{
class CheckerCore;
}

/** \brief How near one collision element of a link is to an obstacle, and where (FCLStateValidityChecker::
    linkProximities()). */
struct LinkProximity
{
    /** The link (RobotModel::getLinks() index) whose element this is. */
    int link{-1};
    /** Distance (m) between the element and the obstacle: 0 on overlap, the query's cap when that is farther. */
    double distance{0.0};
    /** Whether onLink and onObstacle hold the closest points. False when the distance is 0 (the shapes touch or
        overlap: no direction between them) or the cap, and when the query's points failed their check. */
    bool hasPoints{false};
    /** The point of the element nearest to the obstacle, and the obstacle's point nearest to it (world frame, m);
        onObstacle - onLink has the length \e distance. Meaningful only with hasPoints. */
    Eigen::Vector3d onLink{Eigen::Vector3d::Zero()};
    Eigen::Vector3d onObstacle{Eigen::Vector3d::Zero()};
};

/** \brief Options of FCLStateValidityChecker. */
struct CheckerOptions
{
    /** Check the robot's links against each other (the model's candidate pairs minus the pairs in contact at its
        reference configuration). */
    bool selfCollision{true};
    /** What clearance() computes: EXACT (the minimum FCL distance between any link and any obstacle) or
        APPROXIMATE (the same search with FCL's relative error \e approximateRelativeError: the result is at most
        1 + approximateRelativeError times the true distance, and faster where links face mesh obstacles; FCL 0.7
        computes mesh-primitive distances exactly either way). */
    ompl::base::StateValidityCheckerSpecs::ClearanceComputationType clearance{
        ompl::base::StateValidityCheckerSpecs::EXACT};
    double approximateRelativeError{0.1};
    /** Put the robot's sphere cover (robot::Link::spheres) in front of the exact check: a state whose spheres
        touch no obstacle (spheres, boxes, cylinders, capsules as they are; meshes through the box at the root of
        their bounding volume tree) and no checked link is valid, because the cover is conservative; where a sphere
        touches, the exact check of that link against that obstacle (or link pair) decides. The answer of
        isValid() is the exact check's either way; most free states are answered by the spheres alone. */
    bool sphereFilter{true};
    /** ("spheres_only") With the filter on, take a touch as a collision without the exact check: conservative (a
        state may be reported in collision that the meshes do not have, never the reverse) and faster where
        obstacles are near. Only isValid() and the motion checks use it; clearance() and check() stay exact. The
        constructor refuses it without sphereFilter. */
    bool spheresOnly{false};
    /** The filter's vector kernels (xsimd: AVX2 where the CPU has it and FMA, else the build's baseline, SSE2 on
        x86-64); false uses the scalar kernels, with the same answers. Ignored when the library was built without
        xsimd. */
    bool vectorize{true};
    /** The filter's kernels by name, for comparisons: empty (the default) chooses as \e vectorize says; "scalar",
        or "sse2" / "avx2" where this build and CPU have them, forces that set. The constructor refuses any other
        name (naming those available) and a vector set with \e vectorize false. */
    std::string sphereKernels;
    /** Number of preallocated per-call work areas; 0 picks 2 x hardware threads (at least 8). More concurrent
        callers than that still work, each extra one allocating a temporary area. */
    unsigned int contextPoolSize{0};
};

/** \brief One contact found by FCLStateValidityChecker::check(): a robot link against an obstacle (\e obstacle
    holds its id, \e otherLink is -1) or against another link (\e obstacle empty). */
struct Contact
{
    int link{-1};
    int otherLink{-1};
    std::string obstacle;
};

/** \brief Result of FCLStateValidityChecker::check(). */
struct CollisionReport
{
    bool withinBounds{true};
    std::vector<Contact> contacts;
    bool valid() const
    {
        return withinBounds && contacts.empty();
    }
};

/** \brief State validity for a RobotModel against a SceneSnapshot, with FCL.

    @par Short description
    A state is valid when it lies within the space's bounds, no link's collision geometry touches an obstacle of
    the snapshot and (optionally) no pair of links that may collide does. Each call runs forward kinematics, puts
    a world-frame AABB around each collision element, prunes obstacles with those boxes (a linear scan for small
    scenes, the snapshot's FCL DynamicAABBTree for larger ones) and runs the narrowphase only on the pairs whose
    boxes overlap: FCL's geometry-pointer overload, except for two closed forms of our own (mesh against sphere,
    through the mesh's OBBRSS tree, and capsule against capsule), where FCL 0.7 spends most of its time fitting
    bounding volumes or running a general GJK, and allocates. Meshes are BVHModel<OBBRSS>, and, as everywhere in
    FCL, surfaces: an element entirely inside a mesh obstacle (or a sphere inside a link mesh) does not touch it.

    With CheckerOptions::sphereFilter (the default) the robot's sphere cover (robot::Link::spheres) answers first:
    FK places the spheres in flat arrays, vector kernels test them against every obstacle's shape and the checked
    link pairs against each other, and a state whose spheres touch nothing is valid; every pair that touches is
    confirmed on its own (the finer cover against the other mesh or shape, then the narrowphase above), so the
    answer is the exact check's. A state is one counted check whichever way it is answered.

    @par Threads
    Every const method is reentrant and may run in any number of threads at once. The FCL geometry is built once
    in the constructor and only read afterwards; per-call scratch (FK buffer, element poses and boxes) comes from a
    preallocated pool taken with an atomic flag, so isValid() allocates nothing after warm-up (FCL's libccd GJK
    itself still allocates for primitive pairs it has no closed form for, such as a box against a capsule). The
    snapshot used by the snapshot-less methods is switched with setSnapshot() (std::atomic_store); each call
    loads it once (std::atomic_load, in libstdc++ a few instructions under a pooled mutex), so a call sees exactly
    one snapshot. The methods taking a snapshot argument touch no shared state but their pool slot.

    @par Dimension
    The space must be a RealVectorStateSpace with one dimension per planning variable of the model (as made by
    robot::makeStateSpace); this is checked in the constructor. Entry points that take Eigen vectors check their
    size and throw ompl_replan::Exception. */
class FCLStateValidityChecker : public ompl::base::StateValidityChecker
{
public:
    /** \brief Throws ompl_replan::Exception when the space does not match the model or the model's collision
        geometry is unusable (naming the link). \e snapshot may be null (no obstacles). */
    FCLStateValidityChecker(const ompl::base::SpaceInformationPtr &si, robot::RobotModelConstPtr model,
                            SceneSnapshotPtr snapshot, const CheckerOptions &options = {});
    ~FCLStateValidityChecker() override;

    // OMPL's other overloads (with a valid state to fill in) stay visible beside the ones declared here.
    using ompl::base::StateValidityChecker::clearance;
    using ompl::base::StateValidityChecker::isValid;

    /** \brief Bounds, obstacles of the current snapshot, self-collision. */
    bool isValid(const ompl::base::State *state) const override;
    /** \brief As isValid(state); \e dist is clearance() when valid, 0 otherwise. */
    bool isValid(const ompl::base::State *state, double &dist) const override;
    /** \brief Distance from the robot to the nearest obstacle of the current snapshot (self-distance is not
        included); +infinity without obstacles; 0 when a link overlaps an obstacle. */
    double clearance(const ompl::base::State *state) const override;

    /** \brief The same checks against an explicit snapshot (the one a plan or edge validity cites). */
    bool isValid(const ompl::base::State *state, const SceneSnapshot &snapshot) const;
    /** \brief \e q holds getRobotModel()->getDimension() values; bounds are the space's. */
    bool isValid(const double *q, const SceneSnapshot &snapshot) const;
    /** \brief Throws ompl_replan::Exception when \e q has the wrong size. */
    bool isValid(const Eigen::Ref<const Eigen::VectorXd> &q) const;
    bool isValid(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot) const;
    double clearance(const double *q, const SceneSnapshot &snapshot) const;
    double clearance(const Eigen::Ref<const Eigen::VectorXd> &q) const;
    double clearance(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot) const;

    /** \brief Per link of the model (RobotModel::getLinks() order): the distance from its collision geometry to
        obstacle \e obstacle of \e snapshot (an index into SceneSnapshot::getObstacles()) at \e q (0 on overlap),
        \e cap when that is farther or the link has no geometry. \e out is resized to the number of links (it
        allocates only when it grows). Throws ompl_replan::Exception when \e q has the wrong size or the index is
        out of range. */
    void linkClearances(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot, std::size_t obstacle,
                        double cap, std::vector<double> &out) const;
    /** \brief Per collision element of the links (a link with several elements has as many entries; each names its
        link): the distance from its geometry to obstacle \e obstacle of \e snapshot at \e q, as linkClearances()
        takes it (so linkClearances() of a link is the smallest distance of its entries), and the closest points of
        the two in the world frame (LinkProximity). The points are checked before they are given: their distance
        must be the distance and each must lie in its shape's world box, else LinkProximity::hasPoints is false. A
        mesh element against a sphere or capsule obstacle is measured in closed form, every other pair by FCL.
        \e out is resized to the number of elements (it allocates only when it grows). Throws
        ompl_replan::Exception when \e q has the wrong size or the index is out of range. */
    void linkProximities(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot,
                         std::size_t obstacle, double cap, std::vector<LinkProximity> &out) const;
    /** \brief Per link: the largest distance from its frame origin to a point of its collision geometry (0 for a
        link without geometry), so that no point of the link moves faster than |v| + |w| x radius. */
    const std::vector<double> &getLinkRadii() const;
    /** \brief Every contact at \e q (all links, all obstacles, all self pairs), for messages and diagnostics.
        Allocates; not meant for inner loops. */
    CollisionReport check(const Eigen::Ref<const Eigen::VectorXd> &q, const SceneSnapshot &snapshot) const;

    /** \brief Atomically replaces the snapshot used by the methods without a snapshot argument. Calls in flight
        finish on the one they loaded. Null means no obstacles. */
    void setSnapshot(SceneSnapshotPtr snapshot);
    /** \brief The current snapshot (never null). */
    SceneSnapshotPtr getSnapshot() const;

    const robot::RobotModelConstPtr &getRobotModel() const;
    const CheckerOptions &getOptions() const;
    /** \brief Link pairs (a < b) checked for self-collision: candidates minus pairs touching at the reference
        configuration. Empty when self-collision is off. */
    const std::vector<std::pair<int, int>> &getSelfCollisionPairs() const;
    /** \brief Link pairs dropped because they touch at the reference configuration. */
    const std::vector<std::pair<int, int>> &getReferenceContactPairs() const;

    /** \name Counted checks and check budgets
        The checks made through the planner's methods, those that use the current snapshot (isValid(state),
        clearance(state), isValid(q), clearance(q), and the snapshot-less checkMotion() of the motion validators),
        are counted: one per state posed and checked (a motion counts the states of it that were checked, which an
        early collision makes fewer; the sphere filter changes no count). With a budget set, a check that would start
        once the budget is spent is refused: reported invalid (a clearance of 0) without being made, and counted as
        refused. Each check takes its share of the budget atomically before it is made, a motion one state at a time,
        so that threads checking at once on one checker (MPRRT's workers) share it exactly: once the count reaches the
        budget, one motion check that started before goes on to its end and every other one ends at its next state,
        as invalid and counted as refused. The count, over all threads, so stays below the budget plus one motion's
        states; with one thread, every motion check that started before the budget ran out ends as it would
        without a budget. Checks against an explicit snapshot (the manager's own) are never counted or refused.
        This is the unit of manager::BudgetMode::WORK: the same for every planner, and what planning mostly costs.

        A deadline (manager::BudgetMode::MEASURED) refuses in the same way the checks that would start after it,
        and also ends a motion check that runs past it (looked at every 8 states): one motion of an arm in clutter
        can take tens of milliseconds, which a planner that looks at its termination condition between motions
        cannot cut. A motion ended so is reported invalid and counted as refused.
        @{ */
    /** \brief Sets a budget of \e checks and starts counting from zero. */
    void setCheckBudget(std::size_t checks);
    /** \brief Refuses the counted checks asked for from \e deadline on (see above); resetCheckCount() clears it. */
    void setCheckDeadline(std::chrono::steady_clock::time_point deadline);
    /** \brief Counts from zero with no budget and no deadline (nothing refused). */
    void resetCheckCount();
    /** \brief Checks counted since setCheckBudget() or resetCheckCount() (with those of motion checks under way). */
    std::size_t getCheckCount() const;
    /** \brief Checks refused since then (none without a budget). */
    std::size_t getRefusedCheckCount() const;
    /** \brief Whether a budget is set and spent, or a deadline set and past: the next check would be refused. */
    bool checkBudgetSpent() const;

    /** \brief For the motion validators: one counted motion check, which takes its states from the budget one at a
        time (see above). Made where the check starts, in the thread that makes it; settle() once it is done. */
    class MotionCount
    {
    public:
        /** \brief Takes the motion's first state from the budget; admitted() is false (the motion refused, counted
            as refused) when the budget is spent or the deadline past. */
        explicit MotionCount(const FCLStateValidityChecker &checker);
        MotionCount(const MotionCount &) = delete;
        MotionCount &operator=(const MotionCount &) = delete;

        /** \brief Whether the motion may be checked at all. */
        bool admitted() const
        {
            return admitted_;
        }
        /** \brief Before each state the motion checks: true when it may be checked (its share taken from the
            budget), false, counted as refused, when the motion must end as invalid: the budget is spent and
            another motion check holds the one overrun. The first call takes the state admitted at construction. */
        bool nextState();
        /** \brief When the check is done: makes the count the \e posed states it checked (the states taken and not
            posed, such as one out of bounds, go back). */
        void settle(std::size_t posed);

    private:
        const FCLStateValidityChecker &checker_;
        std::size_t taken_{0};
        std::size_t used_{0};
        bool admitted_{false};
        bool overrun_{false};
    };

    /** \brief For the motion validators, during a motion check: true, counted as refused, when a deadline is set
        and past (the check then ends, as invalid). */
    bool stopAtDeadline() const;
    /** @} */

    /** \brief The collision engine, for the motion validators (an incomplete type outside the library). */
    const detail::CheckerCore &getCore() const
    {
        return *core_;
    }

private:
    bool checkDeadlinePassed() const;

    std::unique_ptr<detail::CheckerCore> core_;
    SceneSnapshotPtr snapshot_;  // accessed only with std::atomic_load / std::atomic_store
    /** Takes one check from the budget (atomically: never past it); false when it is spent. */
    bool takeCheck() const;
    /** takeCheck() for a state check, refused (and counted so) when the budget is spent or the deadline past. */
    bool admitCheck() const;

    // Counted checks (relaxed atomics: each check takes its share with one atomic operation, and the counts are read
    // after the planners' threads are done).
    std::atomic<std::size_t> checkBudget_{std::numeric_limits<std::size_t>::max()};
    mutable std::atomic<std::size_t> checkCount_{0};
    mutable std::atomic<std::size_t> refusedChecks_{0};
    // Whether a motion check has gone past the spent budget (only one may; cleared with the budget).
    mutable std::atomic<bool> overrunTaken_{false};
    // The deadline in steady-clock ticks since its epoch (the largest value: none).
    std::atomic<std::int64_t> checkDeadline_{std::numeric_limits<std::int64_t>::max()};
};

using FCLStateValidityCheckerPtr = std::shared_ptr<FCLStateValidityChecker>;
using FCLStateValidityCheckerConstPtr = std::shared_ptr<const FCLStateValidityChecker>;
}  // namespace ompl_replan::collision

#endif
