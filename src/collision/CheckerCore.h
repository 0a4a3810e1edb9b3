// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Internal to the collision layer: the robot's FCL model and the query kernels shared by the state validity
// checker and the motion validators. Not installed.
#ifndef OMPL_REPLAN_COLLISION_CHECKER_CORE_
#define OMPL_REPLAN_COLLISION_CHECKER_CORE_

#include "SnapshotData.h"
#include "SphereKernels.h"
#include "ompl_replan/collision/FCLStateValidityChecker.h"

#include <ompl/base/StateSpace.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>
#include <fcl/narrowphase/distance_request.h>
#include <fcl/narrowphase/distance_result.h>

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

namespace ompl_replan::collision::detail
{
/** Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5). */
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                       const Eigen::Vector3d &c);

/** Does the sphere (centre \e c in the mesh frame, radius \e r) touch a triangle of \e mesh below BVH node \e node?
    (A sphere wholly inside a closed mesh does not, as in FCL.) Closed form: FCL 0.7 fits an OBBRSS around the sphere
    and allocates on every mesh-sphere call. */
bool sphereHitsMesh(const fcl::BVHModel<fcl::OBBRSSd> &mesh, int node, const Eigen::Vector3d &c, double r);

/** The same for a capsule (its axis from \e p to \e q in the mesh frame, radius \e r): the segment's distance to
    a triangle at most \e r. FCL 0.7 runs its generic GJK for each triangle against a capsule. */
bool capsuleHitsMesh(const fcl::BVHModel<fcl::OBBRSSd> &mesh, int node, const Eigen::Vector3d &p,
                     const Eigen::Vector3d &q, double r);

/** Robot spheres are grown by this (m) in the filter: more than the rounding of the placement and than FCL's own
    tolerances (its GJK stops within 1e-6), so that a state the filter clears is one the exact check clears. */
constexpr double SPHERE_MARGIN = 1e-5;

/** What the sphere filter found touching at one state: an element against an obstacle (\e second is the obstacle's
    index in the snapshot), or with \e self an element pair (\e first indexes CheckerCore::elementPairs()). */
struct SphereHit
{
    int first;
    int second;
    bool self;
};

/** At most this many hits are kept per state; with more, the exact check runs in full. */
constexpr std::size_t MAX_SPHERE_HITS = 48;

/** One level of a PairTable: a grid of \e cells cells per variable over the variables' bounds, \e motion the bound
    on the pair's relative motion across half a cell, and a bit per cell (row-major, the first variable slowest) in
    \e apart where the pair is proven apart on the whole cell and in \e tried where a proof was tried. */
struct PairGrid
{
    unsigned int cells{0};
    double scale[2]{0.0, 0.0};  // cells per unit of each variable
    double motion{0.0};
    std::size_t words{0};
    std::unique_ptr<std::atomic<std::uint64_t>[]> apart;
    std::unique_ptr<std::atomic<std::uint64_t>[]> tried;
};

/** The grid in \e slot, made by \e make (and kept in \e owner) under \e mutex the first time it is needed; any
    number of threads. */
template <typename Make>
const PairGrid &gridOnce(std::atomic<const PairGrid *> &slot, std::unique_ptr<PairGrid> &owner, std::mutex &mutex,
                         Make make)
{
    const PairGrid *grid = slot.load(std::memory_order_acquire);
    if (grid != nullptr)
        return *grid;
    std::lock_guard<std::mutex> lock(mutex);
    grid = slot.load(std::memory_order_acquire);
    if (grid == nullptr)
    {
        owner = make();
        grid = owner.get();
        slot.store(grid, std::memory_order_release);
    }
    return *grid;
}

/** A self pair whose relative pose depends on one or two planning variables only (links two joints apart, such as
    panda_link5 and panda_link7, whose sphere covers touch at many configurations where the links do not): grids
    over those variables in which a cell proven apart lets the filter skip the pair. A cell is proven the first time
    the filter needs it: at the cell's centre, the pair's sphere covers (coarse, then fine) or else FCL's distance
    between the two elements exceed the grid's motion bound (CheckerCore::pairSweptBound() of the half cell) by
    PAIR_TABLE_MARGIN; its \e tried bit is set whatever the outcome. Where the coarse grid (PAIR_TABLE_CELLS per
    variable) proves nothing, a grid PAIR_TABLE_REFINE times finer, made on first need, tries smaller cells (the
    near contacts). The bits only grow, and only with proven facts (relaxed atomics, any number of threads): the
    filter's answers never depend on them, only its time. */
struct PairTable
{
    unsigned int dims{0};
    unsigned int variables[2]{0, 0};
    double low[2]{0.0, 0.0};
    double high[2]{0.0, 0.0};
    PairGrid coarse;
    mutable std::atomic<const PairGrid *> fine{nullptr};
    mutable std::unique_ptr<PairGrid> fineOwner;
    mutable std::mutex fineMutex;
};

/** Cells per variable of a PairTable's coarse grid, and how many times finer its finer grid is. */
constexpr unsigned int PAIR_TABLE_CELLS = 256;
constexpr unsigned int PAIR_TABLE_REFINE = 4;

/** What a PairTable proof keeps beyond the motion bound (m): more than the rounding of the forward kinematics and
    of the cell index and than FCL's distance tolerance, so that a cell proven apart is apart for the exact check. */
constexpr double PAIR_TABLE_MARGIN = 1e-5;

/** Proofs that the elements which move with at most two planning variables (an arm's base and first links: one
    cell for an element that does not move) stay apart from one obstacle that does not move, cell by cell of those
    variables, as a PairTable's grid does for a self pair (same cells, motion bound and margin; a proof is FCL's
    distance at the cell's centre). Kept per obstacle entry while the entry lives: entries are immutable, and a
    snapshot shares the entries of the obstacles that did not change, so the proofs carry over from snapshot to
    snapshot. The bits only grow, with proven facts: answers never depend on them. */
struct ObstacleTable
{
    ObstacleTable(const std::shared_ptr<const ObstacleEntry> &e, std::size_t elements)
      : entry(e), address(e.get()), grids(new std::atomic<const PairGrid *>[elements]), owners(elements)
    {
        for (std::size_t i = 0; i < elements; ++i)
            grids[i].store(nullptr, std::memory_order_relaxed);
    }
    /** The entry, and its address: while the entry lives, nothing else has that address. */
    std::weak_ptr<const ObstacleEntry> entry;
    const ObstacleEntry *address;
    /** Per element: its grid, made on first need under \e mutex (null until then). */
    std::unique_ptr<std::atomic<const PairGrid *>[]> grids;
    std::vector<std::unique_ptr<PairGrid>> owners;
    std::mutex mutex;
};

/** Obstacle entries with an ObstacleTable kept at once; beyond it the tables of dead entries are dropped, and all
    of them if that is not enough (they are made again on need). */
constexpr std::size_t MAX_OBSTACLE_TABLES = 512;
/** ObstacleTables a Context keeps at hand (Context::obstacleTables). */
constexpr std::size_t CONTEXT_OBSTACLE_TABLES = 16;

/** Per-call scratch. One thread at a time (the busy flag), sized for the model once. */
struct alignas(64) Context
{
    std::atomic<bool> busy{false};
    std::vector<Eigen::Isometry3d> linkPoses;
    std::vector<Eigen::Isometry3d> elementPoses;
    std::vector<Box> boxes;
    fcl::CollisionResultd collision;
    fcl::DistanceResultd distance;
    std::vector<const TreeNode *> stack;
    /** Configuration buffer for the motion validators' interpolated states. */
    std::vector<double> q;
    /** Safe times of the continuous check (elements, then self pairs), and the swept bounds. */
    std::vector<double> safeUntil;
    std::vector<double> sweep;
    /** States posed with this context (one per computePoses() or sphereStage()): what a check costs, counted for
        check budgets. */
    std::size_t posed{0};
    /** The sphere filter: world sphere centres (CheckerCore's sphere order), element balls, what touched. */
    std::vector<double> sphereX, sphereY, sphereZ;
    std::vector<double> ballX, ballY, ballZ;
    std::vector<SphereHit> hits;
    bool hitsOverflow{false};
    /** One element's finer spheres in the world frame (CheckerCore::fineSpheresMissShape()). */
    std::vector<double> fineX, fineY, fineZ, fineR;
    /** The ObstacleTables this context used last (at most CONTEXT_OBSTACLE_TABLES, replaced in turn): found
        without the checker's mutex. */
    std::vector<std::shared_ptr<ObstacleTable>> obstacleTables;
    std::size_t nextObstacleTable{0};
    /** A PairTable cell's centre and its link poses (CheckerCore::provePairCell()). */
    std::vector<double> proofQ;
    std::vector<Eigen::Isometry3d> proofPoses;
};

/** Adds the states a context posed during its lifetime to a count (the motion validators' checkSegment()). */
class PosedCount
{
public:
    PosedCount(const Context &c, std::size_t &count) : c_(c), before_(c.posed), count_(count)
    {
    }
    ~PosedCount()
    {
        count_ += c_.posed - before_;
    }
    PosedCount(const PosedCount &) = delete;
    PosedCount &operator=(const PosedCount &) = delete;

private:
    const Context &c_;
    std::size_t before_;
    std::size_t &count_;
};

/** The robot in FCL form plus the kernels. Immutable after construction except for the context flags. */
class CheckerCore
{
public:
    struct Element
    {
        int link;
        /** Index in the link's collision elements. */
        int index;
        GeometryPtr geometry;
        Eigen::Isometry3d origin;
        bool identityOrigin;
        /** Local box of the shape, in the element frame. */
        Eigen::Vector3d center;
        Eigen::Vector3d halfExtents;
        /** Largest distance of a point of the element from its link's frame origin. */
        double linkRadius;
        /** Meshes only (null otherwise): the geometry as its BVH, for the mesh-sphere fast path. */
        const fcl::BVHModel<fcl::OBBRSSd> *mesh;
        /** Capsules only (0 otherwise): radius and half the cylindrical length, for the closed-form test. */
        double capsuleRadius;
        double capsuleHalfLength;
        /** The element's spheres in the filter's arrays: [sphereBegin, sphereBegin + sphereCount) real, up to
            sphereEnd padded with copies of the last (sphereEnd - sphereBegin a multiple of SPHERE_PADDING). */
        std::size_t sphereBegin{0};
        std::size_t sphereCount{0};
        std::size_t sphereEnd{0};
        /** The element's finer spheres (robot::Link::fineSpheres): [fineBegin, fineBegin + fineCount). */
        std::size_t fineBegin{0};
        std::size_t fineCount{0};
        /** A ball around the element's spheres, in the link frame. */
        Eigen::Vector3d ballCenter{Eigen::Vector3d::Zero()};
        double ballRadius{0.0};
        /** The same around its finer spheres. */
        Eigen::Vector3d fineBallCenter{Eigen::Vector3d::Zero()};
        double fineBallRadius{0.0};
    };

    /** A leased context, returned on destruction. */
    class Lease
    {
    public:
        explicit Lease(const CheckerCore &core);
        ~Lease();
        Lease(const Lease &) = delete;
        Lease &operator=(const Lease &) = delete;
        Context &operator*() const
        {
            return *context_;
        }
        Context *operator->() const
        {
            return context_;
        }

    private:
        Context *context_;
        std::unique_ptr<Context> temporary_;
    };

    CheckerCore(robot::RobotModelConstPtr model, ompl::base::StateSpacePtr space, const CheckerOptions &options);
    ~CheckerCore();

    const robot::RobotModelConstPtr &model() const
    {
        return model_;
    }
    const CheckerOptions &options() const
    {
        return options_;
    }
    unsigned int dimension() const
    {
        return dimension_;
    }
    const std::vector<Element> &elements() const
    {
        return elements_;
    }
    const std::vector<std::pair<int, int>> &elementPairs() const
    {
        return elementPairs_;
    }
    const std::vector<std::pair<int, int>> &selfLinkPairs() const
    {
        return selfLinkPairs_;
    }
    const std::vector<std::pair<int, int>> &referenceContactPairs() const
    {
        return referenceContactPairs_;
    }

    /** Per link: the largest linkRadius of its elements (0 without elements). */
    const std::vector<double> &linkRadii() const
    {
        return linkRadii_;
    }
    /** Within the space's bounds (OMPL's epsilon tolerance); false for NaN. */
    bool inBounds(const double *q) const;
    /** FK, element poses and world boxes into \e c (counts one posed state). */
    void computePoses(const double *q, Context &c) const;
    /** Element poses and world boxes from the link poses already in \e c (after sphereStage()). */
    void poseElements(Context &c) const;
    /** The same for element \e e alone. */
    void poseElement(int e, Context &c) const;
    /** Whether isValid() puts the sphere filter in front of the exact check (CheckerOptions::sphereFilter, and
        every element has spheres). */
    bool sphereFilterOn() const
    {
        return filter_;
    }
    /** The sphere filter at \e q (bounds not checked): FK (counts one posed state), sphere placement, spheres
        against the obstacles' filter shapes and the checked pairs against each other. Returns whether anything
        touched; the hits are left in c.hits (c.hitsOverflow when there were more than MAX_SPHERE_HITS). With
        CheckerOptions::spheresOnly it stops at the first hit. Leaves the link poses of \e q in \e c. */
    bool sphereStage(const double *q, Context &c, const SnapshotData &scene) const;
    /** Whether the PairTable of elementPairs()[p] (if it has one) has proven the pair apart in the cell that holds
        \e q. */
    bool pairKnownApart(int p, const double *q) const;
    /** Whether element \e e's ObstacleTable for \e entry (if there is one) has proven them apart in the cell that
        holds \e q (no proof is tried). */
    bool obstacleKnownApart(int e, const ObstacleEntryConstPtr &entry, const double *q) const;
    /** Whether element \e e moves with at most two variables (then it gets ObstacleTable grids). */
    bool hasElementTable(int e) const
    {
        return elementTables_[e] != nullptr;
    }
    /** Whether elementPairs()[p] has a PairTable. */
    bool hasPairTable(int p) const
    {
        return pairTable_[p] >= 0;
    }
    /** After sphereStage() found hits: the exact check of what touched (all of it after an overflow). Returns
        whether anything collides: then \e q collides, and otherwise it does not. */
    bool confirmHits(Context &c, const SnapshotData &scene) const;
    /** After computePoses(): does any element touch an obstacle? */
    bool sceneCollision(Context &c, const SnapshotData &scene) const;
    /** After computePoses(): does any checked pair of elements touch? */
    bool selfCollision(Context &c) const;
    /** Bounds, then the sphere filter: a state whose spheres touch nothing is valid; otherwise the exact check of
        what touched decides (with spheresOnly, the touch does). Without the filter: poses, scene, self. */
    bool isValid(const double *q, Context &c, const SnapshotData &scene) const
    {
        if (!inBounds(q))
            return false;
        if (filter_)
        {
            if (!sphereStage(q, c, scene))
                return true;
            return !options_.spheresOnly && !confirmHits(c, scene);
        }
        return isValidExact(q, c, scene);
    }
    /** Bounds, poses, scene, self: the exact check alone. */
    bool isValidExact(const double *q, Context &c, const SnapshotData &scene) const
    {
        if (!inBounds(q))
            return false;
        computePoses(q, c);
        return !sceneCollision(c, scene) && !(options_.selfCollision && selfCollision(c));
    }
    /** After computePoses(): minimum distance from any element to any obstacle (0 on overlap, +inf without
        obstacles), with the options' clearance mode. */
    double sceneDistance(Context &c, const SnapshotData &scene) const;
    /** After computePoses(): distance from element \e e to the nearest obstacle; values >= \e cap are reported as
        \e cap (the search skips anything farther). Negative on overlap. */
    double elementSceneDistance(int e, Context &c, const SnapshotData &scene, double cap) const;
    /** After computePoses(): distance from element \e e to obstacle \e o, reported as \e cap when it is farther.
        Negative on overlap. */
    double elementEntryDistance(int e, const ObstacleEntry &o, Context &c, double cap) const;
    /** After computePoses(): elementEntryDistance() with the closest points (world frame), into \e out (its link
        set to the element's). Distances at or beyond \e cap are reported as \e cap, overlaps as 0, both without
        points. The points come from the closed-form mesh-sphere search or from FCL (enable_nearest_points) and are
        kept only when they pass a check (finite, as far apart as the distance, each in its shape's world box):
        otherwise LinkProximity::hasPoints is false. */
    void elementEntryProximity(int e, const ObstacleEntry &o, Context &c, double cap, LinkProximity &out) const;
    /** After computePoses(): a cheap lower bound on elementSceneDistance() (the distance between world boxes),
        capped likewise. */
    double elementSceneLowerBound(int e, Context &c, const SnapshotData &scene, double cap) const;
    /** After computePoses(): the same for the elements of elementPairs()[p]. */
    double pairLowerBound(int p, const Context &c) const;
    /** After computePoses(): distance between the elements of elementPairs()[p], capped likewise. */
    double pairDistance(int p, Context &c, double cap) const;
    /** After computePoses(): every contact. */
    void collectContacts(Context &c, const SnapshotData &scene, CollisionReport &report) const;

    /** Bound on the path length of any point of element \e e when the joints move by \e absDelta (absolute
        per-variable motion) along a straight joint-space segment. */
    double sweptBound(int e, const double *absDelta) const;
    /** The same for the relative motion of the two elements of elementPairs()[p]. */
    double pairSweptBound(int p, const double *absDelta) const;

private:
    friend class Lease;
    Context *acquire() const;
    std::unique_ptr<Context> makeContext() const;
    void computeSelfCollisionPairs(const std::vector<std::vector<int>> &linkElements);
    /** Bound on the distance of element \e e's points from a line through its link's origin along \e axis. */
    double axisDistanceBound(int e, const Eigen::Vector3d &axis) const;
    /** Adds element \e e's swept-distance coefficients for the joints between its link and \e stopLink
        (exclusive; -1: up to the root) to \e row. */
    void accumulateSweep(int e, int stopLink, double *row) const;
    bool elementsCollide(int a, int b, Context &c) const;
    void buildSpheres();
    /** After sphereStage(): does no sphere of element \e e's finer cover (its filter spheres without one) touch a
        triangle of \e mesh posed at \e meshPose? Then the element touches none either. \e ball (x, y, z, radius; may be
       null) holds the mesh: spheres that miss it are skipped. */
    /** After sphereStage(): element \e e's finer spheres in the world frame into c.fine*, padded to
        SPHERE_PADDING with copies of the last; returns the padded count. */
    std::size_t placeFineSpheres(int e, Context &c) const;
    /** After sphereStage(): does no sphere of element \e e's finer cover touch \e shape? (False without one.) */
    bool fineSpheresMissShape(int e, const FilterShape &shape, Context &c) const;
    /** After sphereStage(): does no sphere of element \e a's finer cover touch one of element \e b's? Then the
        elements do not touch. (False when either has none.) */
    bool fineCoversMiss(int a, int b, Context &c) const;
    bool spheresMissMesh(int e, const fcl::BVHModel<fcl::OBBRSSd> &mesh, const Eigen::Isometry3d &meshPose,
                         const double *ball, const Context &c) const;
    /** A PairTable (no grids yet) over the variables whose coefficient in \e row (a sweep coefficient row) is not
        0; null when there are more than two or one has no finite, non-empty bounds. */
    std::unique_ptr<PairTable> tableVariables(const double *row) const;
    /** Records the outcome of a proof of \e grid's cell \e cell. */
    static void recordProof(const PairGrid &grid, std::size_t cell, bool proven);
    /** Appends \e hit to c.hits, or marks the overflow. */
    static void addHit(Context &c, const SphereHit &hit);
    /** The PairTable of every element pair whose relative pose depends on one or two variables. */
    void buildPairTables();
    /** Which elements move with at most two variables (elementTables_). */
    void buildElementTables();
    /** Whether element \e e is proven apart from \e entry (an obstacle that does not move) on the cell of its
        ObstacleTable that holds \e q, trying the proof when it was never tried. False for elements without an
        element table. */
    bool obstacleTableProvesApart(int e, const ObstacleEntryConstPtr &entry, const double *q, Context &c) const;
    /** The ObstacleTable of \e entry, made on first need and kept at hand in \e c. */
    ObstacleTable &obstacleTable(const ObstacleEntryConstPtr &entry, Context &c) const;
    /** The table of \e entry in obstacleTables_ (its mutex held), or null. */
    std::shared_ptr<ObstacleTable> findObstacleTable(const ObstacleEntry &entry) const;
    /** Sets \e c.proofQ to \e q with \e table's variables moved to the centre of \e grid's cell that holds q. */
    void cellCentre(const PairTable &table, const PairGrid &grid, const double *q, Context &c) const;
    /** What \e grid of \e table knows of the cell that holds \e q (its index into \e cell). */
    enum class PairCell
    {
        NONE,  // q outside the bounds
        APART,
        UNTRIED,
        UNPROVEN
    };
    static PairCell pairCell(const PairTable &table, const PairGrid &grid, const double *q, std::size_t &cell);
    /** A grid of \e cells cells per variable over \e table's variables, for elementPairs()[p] (its relative motion)
        or, with \e p < 0, for element \e e (its motion). */
    std::unique_ptr<PairGrid> makePairGrid(int p, const PairTable &table, unsigned int cells, int e = -1) const;
    /** Tries the proof of \e grid's cell \e cell, which holds \e q, and records it. */
    bool provePairCell(int p, const PairTable &table, const PairGrid &grid, std::size_t cell, const double *q,
                       Context &c) const;
    /** After the pair's spheres touched at \e q: whether its table proves it apart there (\e known, \e cell: what
        the coarse grid knew), trying the proofs it lacks. */
    bool pairTableProvesApart(int p, const PairTable &table, PairCell known, std::size_t cell, const double *q,
                              Context &c) const;
    /** With the link poses \e poses, are the coarse or the fine sphere covers of the elements of elementPairs()[p]
        farther apart than \e threshold? (Then so are the elements.) */
    bool pairCoversApart(int p, const std::vector<Eigen::Isometry3d> &poses, double threshold) const;
    /** After computePoses(): lower bound on the distance between element \e e and obstacle \e o. */
    double obstacleLowerBound(int e, const ObstacleEntry &o, const Context &c) const;
    /** After computePoses(): distance from a world point to element \e e's posed local box. */
    double boxPointDistance(int e, const Context &c, const Eigen::Vector3d &point) const;
    bool elementHitsObstacle(int e, const ObstacleEntry &o, Context &c) const;
    /** Whether element \e e posed at \e pose (its element pose) is farther than \e threshold from \e o (a proof's
        question: closed form for a mesh against a sphere or a capsule, searching only what is nearer; FCL's distance
        otherwise). */
    bool elementFartherThan(int e, const Eigen::Isometry3d &pose, const ObstacleEntry &o, double threshold,
                            Context &c) const;
    double elementObstacleDistance(int e, const ObstacleEntry &o, Context &c, double best, double relErr) const;

    robot::RobotModelConstPtr model_;
    ompl::base::StateSpacePtr space_;
    CheckerOptions options_;
    unsigned int dimension_;
    std::vector<Element> elements_;
    std::vector<std::pair<int, int>> elementPairs_;
    std::vector<std::pair<int, int>> selfLinkPairs_;
    std::vector<std::pair<int, int>> referenceContactPairs_;
    std::vector<double> linkRadii_;
    /** elements_.size() x dimension_, row-major: coefficient of |dq_v| in sweptBound(). */
    std::vector<double> sweepCoefficients_;
    /** elementPairs_.size() x dimension_: the same for the pairs' relative motion. */
    std::vector<double> pairSweepCoefficients_;
    fcl::CollisionRequestd collisionRequest_;
    /** The filter's spheres, link frame, structure of arrays (radii grown by SPHERE_MARGIN). */
    std::vector<double> sphereX_, sphereY_, sphereZ_, sphereR_;
    /** The finer spheres, likewise (not padded). */
    std::vector<double> fineX_, fineY_, fineZ_, fineR_;
    /** Per element pair: its index in pairTables_, or -1. */
    std::vector<int> pairTable_;
    std::vector<std::unique_ptr<PairTable>> pairTables_;
    /** Per element: the variables it moves with when they are at most two (only dims, variables and bounds are
        used), else null; all null without the filter or without finite bounds. */
    std::vector<std::unique_ptr<PairTable>> elementTables_;
    mutable std::mutex obstacleTablesMutex_;
    mutable std::unordered_map<const ObstacleEntry *, std::shared_ptr<ObstacleTable>> obstacleTables_;
    bool filter_{false};
    /** The filter's kernels (CheckerOptions::vectorize: the widest the CPU runs, else the scalar ones). */
    const SphereKernelTable *kernels_{nullptr};
    std::vector<std::unique_ptr<Context>> pool_;
};
}  // namespace ompl_replan::collision::detail

#endif
