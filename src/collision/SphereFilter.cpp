// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The checker's sphere filter (CheckerOptions::sphereFilter): the spheres and pair tables built at load, and the
// stage in front of the exact check that declares a state free when no sphere touches, confirming the touches
// with the exact shapes. The rest of the engine is in CheckerCore.cpp.
#include "CheckerCore.h"

#include "ompl_replan/Exception.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>

namespace ob = ompl::base;

namespace ompl_replan::collision::detail
{
namespace
{
using Mesh = fcl::BVHModel<fcl::OBBRSSd>;
}  // namespace

void CheckerCore::buildSpheres()
{
    const auto &links = model_->getLinks();
    bool everyElement = !elements_.empty();
    for (Element &el : elements_)
    {
        std::vector<robot::Ball> balls;
        for (const robot::CollisionSphere &s : links[el.link].spheres)
            if (s.element == el.index)
                balls.push_back({s.center, s.radius + SPHERE_MARGIN});
        el.sphereBegin = sphereR_.size();
        el.sphereCount = balls.size();
        if (balls.empty())
        {
            everyElement = false;
            el.sphereEnd = el.sphereBegin;
            continue;
        }
        const std::size_t padded = (balls.size() + SPHERE_PADDING - 1) / SPHERE_PADDING * SPHERE_PADDING;
        for (std::size_t i = 0; i < padded; ++i)
        {
            const robot::Ball &b = balls[std::min(i, balls.size() - 1)];
            sphereX_.push_back(b.center.x());
            sphereY_.push_back(b.center.y());
            sphereZ_.push_back(b.center.z());
            sphereR_.push_back(b.radius);
        }
        el.sphereEnd = sphereR_.size();
        el.fineBegin = fineR_.size();
        std::vector<robot::Ball> fine;
        for (const robot::CollisionSphere &s : links[el.link].fineSpheres)
            if (s.element == el.index)
            {
                fineX_.push_back(s.center.x());
                fineY_.push_back(s.center.y());
                fineZ_.push_back(s.center.z());
                fineR_.push_back(s.radius + SPHERE_MARGIN);
                fine.push_back({s.center, s.radius + SPHERE_MARGIN});
            }
        el.fineCount = fineR_.size() - el.fineBegin;
        if (!fine.empty())
        {
            const robot::Ball fineBall = robot::enclosingBall(fine);
            el.fineBallCenter = fineBall.center;
            el.fineBallRadius = fineBall.radius;
        }
        const robot::Ball all = robot::enclosingBall(balls);
        el.ballCenter = all.center;
        el.ballRadius = all.radius;
    }
    filter_ = options_.sphereFilter && everyElement;
    kernels_ = options_.vectorize ? &vectorSphereKernels() : &scalarSphereKernels();
    if (!options_.sphereKernels.empty())
    {
        std::string names;
        kernels_ = nullptr;
        for (const SphereKernelTable *k : availableSphereKernels())
        {
            names += std::string(names.empty() ? "" : ", ") + "'" + k->name + "'";
            if (options_.sphereKernels == k->name)
                kernels_ = k;
        }
        if (kernels_ == nullptr)
            throw Exception("FCLStateValidityChecker: sphereKernels '" + options_.sphereKernels +
                            "' is not available (this build and CPU have " + names + ")");
        if (!options_.vectorize && kernels_ != &scalarSphereKernels())
            throw Exception("FCLStateValidityChecker: sphereKernels '" + options_.sphereKernels +
                            "' is a vector set but vectorize is false");
    }
}

std::unique_ptr<PairTable> CheckerCore::tableVariables(const double *row) const
{
    const ob::RealVectorBounds &bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto table = std::make_unique<PairTable>();
    for (unsigned int v = 0; v < dimension_; ++v)
    {
        if (row[v] == 0.0)
            continue;
        // Cells need finite, non-empty ranges, and more than two variables would need too many of them.
        if (table->dims == 2 || !std::isfinite(bounds.low[v]) || !std::isfinite(bounds.high[v]) ||
            !(bounds.high[v] > bounds.low[v]))
            return nullptr;
        table->variables[table->dims] = v;
        table->low[table->dims] = bounds.low[v];
        table->high[table->dims] = bounds.high[v];
        ++table->dims;
    }
    return table;
}

void CheckerCore::buildPairTables()
{
    pairTable_.assign(elementPairs_.size(), -1);
    if (!filter_ || !options_.selfCollision)
        return;
    for (std::size_t p = 0; p < elementPairs_.size(); ++p)
    {
        std::unique_ptr<PairTable> table = tableVariables(&pairSweepCoefficients_[p * dimension_]);
        if (!table || table->dims == 0)
            continue;
        table->coarse = std::move(*makePairGrid(static_cast<int>(p), *table, PAIR_TABLE_CELLS));
        pairTable_[p] = static_cast<int>(pairTables_.size());
        pairTables_.push_back(std::move(table));
    }
}

std::unique_ptr<PairGrid> CheckerCore::makePairGrid(int p, const PairTable &table, unsigned int cells, int e) const
{
    auto grid = std::make_unique<PairGrid>();
    grid->cells = cells;
    std::vector<double> halfCell(dimension_, 0.0);
    std::size_t total = 1;
    for (unsigned int d = 0; d < table.dims; ++d)
    {
        const double range = table.high[d] - table.low[d];
        grid->scale[d] = cells / range;
        // Grown a little against the rounding of the centre and of the index.
        halfCell[table.variables[d]] = 0.5 * range / cells * (1.0 + 1e-9);
        total *= cells;
    }
    grid->motion = p >= 0 ? pairSweptBound(p, halfCell.data()) : sweptBound(e, halfCell.data());
    grid->words = (total + 63) / 64;
    grid->apart = std::make_unique<std::atomic<std::uint64_t>[]>(grid->words);
    grid->tried = std::make_unique<std::atomic<std::uint64_t>[]>(grid->words);
    for (std::size_t w = 0; w < grid->words; ++w)
    {
        grid->apart[w].store(0, std::memory_order_relaxed);
        grid->tried[w].store(0, std::memory_order_relaxed);
    }
    return grid;
}

CheckerCore::PairCell CheckerCore::pairCell(const PairTable &table, const PairGrid &grid, const double *q,
                                            std::size_t &cell)
{
    cell = 0;
    for (unsigned int d = 0; d < table.dims; ++d)
    {
        const double x = (q[table.variables[d]] - table.low[d]) * grid.scale[d];
        if (!(x >= -1e-6 && x <= grid.cells + 1e-6))
            return PairCell::NONE;  // outside the bounds (or NaN): no cell holds q
        const unsigned int i = x <= 0.0 ? 0u : std::min(static_cast<unsigned int>(x), grid.cells - 1);
        cell = cell * grid.cells + i;
    }
    const std::uint64_t bit = std::uint64_t{1} << (cell & 63);
    if (grid.apart[cell >> 6].load(std::memory_order_relaxed) & bit)
        return PairCell::APART;
    return grid.tried[cell >> 6].load(std::memory_order_relaxed) & bit ? PairCell::UNPROVEN : PairCell::UNTRIED;
}

bool CheckerCore::pairKnownApart(int p, const double *q) const
{
    if (pairTable_[p] < 0)
        return false;
    const PairTable &table = *pairTables_[pairTable_[p]];
    std::size_t cell = 0;
    if (pairCell(table, table.coarse, q, cell) == PairCell::APART)
        return true;
    const PairGrid *fine = table.fine.load(std::memory_order_acquire);
    return fine != nullptr && pairCell(table, *fine, q, cell) == PairCell::APART;
}

bool CheckerCore::pairTableProvesApart(int p, const PairTable &table, PairCell known, std::size_t cell, const double *q,
                                       Context &c) const
{
    if (known == PairCell::NONE)
        return false;
    if (known == PairCell::UNTRIED && provePairCell(p, table, table.coarse, cell, q, c))
        return true;
    const PairGrid *fine = &gridOnce(table.fine, table.fineOwner, table.fineMutex,
                                     [&] { return makePairGrid(p, table, PAIR_TABLE_CELLS * PAIR_TABLE_REFINE); });
    std::size_t fineCell = 0;
    const PairCell f = pairCell(table, *fine, q, fineCell);
    return f == PairCell::APART || (f == PairCell::UNTRIED && provePairCell(p, table, *fine, fineCell, q, c));
}

void CheckerCore::cellCentre(const PairTable &table, const PairGrid &grid, const double *q, Context &c) const
{
    // q with the table's variables moved to the cell's centre (the others do not move what the table is about).
    std::copy(q, q + dimension_, c.proofQ.begin());
    for (unsigned int d = 0; d < table.dims; ++d)
    {
        const double x = (q[table.variables[d]] - table.low[d]) * grid.scale[d];
        const double i = x <= 0.0 ? 0.0 : std::min(std::floor(x), grid.cells - 1.0);
        c.proofQ[table.variables[d]] = table.low[d] + (i + 0.5) / grid.scale[d];
    }
}

bool CheckerCore::provePairCell(int p, const PairTable &table, const PairGrid &grid, std::size_t cell, const double *q,
                                Context &c) const
{
    cellCentre(table, grid, q, c);
    model_->computeLinkTransforms(c.proofQ.data(), c.proofPoses.data());
    const double needed = grid.motion + PAIR_TABLE_MARGIN;
    bool proven = pairCoversApart(p, c.proofPoses, needed);
    if (!proven)
    {
        const auto [a, b] = elementPairs_[p];
        const Element &ea = elements_[a], &eb = elements_[b];
        const Eigen::Isometry3d poseA = ea.identityOrigin ? c.proofPoses[ea.link] : c.proofPoses[ea.link] * ea.origin;
        const Eigen::Isometry3d poseB = eb.identityOrigin ? c.proofPoses[eb.link] : c.proofPoses[eb.link] * eb.origin;
        const fcl::DistanceRequestd request;
        c.distance.clear();
        fcl::distance(ea.geometry.get(), poseA, eb.geometry.get(), poseB, request, c.distance);
        proven = c.distance.min_distance > needed;
    }
    recordProof(grid, cell, proven);
    return proven;
}

void CheckerCore::recordProof(const PairGrid &grid, std::size_t cell, bool proven)
{
    const std::uint64_t bit = std::uint64_t{1} << (cell & 63);
    if (proven)
        grid.apart[cell >> 6].fetch_or(bit, std::memory_order_relaxed);
    grid.tried[cell >> 6].fetch_or(bit, std::memory_order_relaxed);
}

bool CheckerCore::pairCoversApart(int p, const std::vector<Eigen::Isometry3d> &poses, double threshold) const
{
    const auto [a, b] = elementPairs_[p];
    const Element &ea = elements_[a], &eb = elements_[b];
    // b's spheres in a's link frame, against a's: is every pair of them farther apart than the threshold?
    const Eigen::Isometry3d toA = poses[ea.link].inverse() * poses[eb.link];
    auto apart = [&](const std::vector<double> &x, const std::vector<double> &y, const std::vector<double> &z,
                     const std::vector<double> &r, std::size_t aBegin, std::size_t aCount, std::size_t bBegin,
                     std::size_t bCount)
    {
        for (std::size_t j = bBegin; j < bBegin + bCount; ++j)
        {
            const Eigen::Vector3d cb = toA * Eigen::Vector3d(x[j], y[j], z[j]);
            for (std::size_t i = aBegin; i < aBegin + aCount; ++i)
            {
                const double reach = threshold + r[i] + r[j];
                if ((cb - Eigen::Vector3d(x[i], y[i], z[i])).squaredNorm() <= reach * reach)
                    return false;
            }
        }
        return true;
    };
    if (apart(sphereX_, sphereY_, sphereZ_, sphereR_, ea.sphereBegin, ea.sphereCount, eb.sphereBegin, eb.sphereCount))
        return true;
    return ea.fineCount > 0 && eb.fineCount > 0 &&
           apart(fineX_, fineY_, fineZ_, fineR_, ea.fineBegin, ea.fineCount, eb.fineBegin, eb.fineCount);
}

void CheckerCore::addHit(Context &c, const SphereHit &hit)
{
    if (c.hits.size() < MAX_SPHERE_HITS)
        c.hits.push_back(hit);
    else
        c.hitsOverflow = true;
}

bool CheckerCore::sphereStage(const double *q, Context &c, const SnapshotData &scene) const
{
    ++c.posed;
    model_->computeLinkTransforms(q, c.linkPoses.data());
    c.hits.clear();
    c.hitsOverflow = false;
    const SphereKernelTable &k = *kernels_;
    // Sphere centres into the world frame, element by element.
    for (std::size_t e = 0; e < elements_.size(); ++e)
    {
        const Element &el = elements_[e];
        const Eigen::Isometry3d &pose = c.linkPoses[el.link];
        const Eigen::Matrix3d &R = pose.linear();
        const Eigen::Vector3d &t = pose.translation();
        const Eigen::Vector3d ball = pose * el.ballCenter;
        c.ballX[e] = ball.x();
        c.ballY[e] = ball.y();
        c.ballZ[e] = ball.z();
        const double rowMajor[12] = {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2),
                                     R(2, 0), R(2, 1), R(2, 2), t.x(),   t.y(),   t.z()};
        k.placeSpheres(rowMajor, sphereX_.data(), sphereY_.data(), sphereZ_.data(), el.sphereBegin, el.sphereEnd,
                       c.sphereX.data(), c.sphereY.data(), c.sphereZ.data());
    }
    const SphereArrays spheres{c.sphereX.data(), c.sphereY.data(), c.sphereZ.data(), sphereR_.data()};
    const bool stopAtFirst = options_.spheresOnly;

    if (!scene.entries.empty())
    {
        const SceneArrays obstacles = scene.sceneArrays();
        struct Visit
        {
            const CheckerCore *core;
            const SnapshotData *scene;
            const double *q;
            Context *c;
            int element;
            bool stopAtFirst;
        } visit{this, &scene, q, &c, 0, stopAtFirst};
        const SphereHitCallback hit = [](void *v, std::size_t o)
        {
            Visit &w = *static_cast<Visit *>(v);
            // A static obstacle the element's table proves apart here spares the confirmation.
            const ObstacleEntryConstPtr &entry = w.scene->entries[o];
            if (w.core->elementTables_[w.element] && !entry->obstacle.isMoving() &&
                w.core->obstacleTableProvesApart(w.element, entry, w.q, *w.c))
                return false;
            addHit(*w.c, {w.element, static_cast<int>(o), false});
            return w.stopAtFirst;
        };
        for (std::size_t e = 0; e < elements_.size(); ++e)
        {
            const Element &el = elements_[e];
            visit.element = static_cast<int>(e);
            const double ball[4] = {c.ballX[e], c.ballY[e], c.ballZ[e], el.ballRadius};
            if (k.sceneTouches(obstacles, spheres, el.sphereBegin, el.sphereEnd, ball, hit, &visit))
                return true;
        }
    }
    if (options_.selfCollision)
        for (std::size_t p = 0; p < elementPairs_.size(); ++p)
        {
            const auto [a, b] = elementPairs_[p];
            const Element &ea = elements_[a], &eb = elements_[b];
            const double dx = c.ballX[a] - c.ballX[b], dy = c.ballY[a] - c.ballY[b], dz = c.ballZ[a] - c.ballZ[b];
            const double reach = ea.ballRadius + eb.ballRadius;
            if (dx * dx + dy * dy + dz * dz > reach * reach)
                continue;
            // A cell the pair's table proved apart spares the sphere test.
            const PairTable *table = pairTable_[p] >= 0 ? pairTables_[pairTable_[p]].get() : nullptr;
            std::size_t cell = 0;
            const PairCell known = table != nullptr ? pairCell(*table, table->coarse, q, cell) : PairCell::NONE;
            if (known == PairCell::APART)
                continue;
            const double ballB[4] = {c.ballX[b], c.ballY[b], c.ballZ[b], eb.ballRadius};
            if (!k.spheresTouchSpheres(spheres, ea.sphereBegin, ea.sphereBegin + ea.sphereCount, eb.sphereBegin,
                                       eb.sphereEnd, ballB) ||
                (table != nullptr && pairTableProvesApart(static_cast<int>(p), *table, known, cell, q, c)))
                continue;
            addHit(c, {static_cast<int>(p), -1, true});
            if (stopAtFirst)
                return true;
        }
    return !c.hits.empty() || c.hitsOverflow;
}

bool CheckerCore::spheresMissMesh(int e, const Mesh &mesh, const Eigen::Isometry3d &meshPose, const double *ball,
                                  const Context &c) const
{
    // The element's finer spheres (its filter spheres when it has none) straight into the mesh's frame.
    const Element &el = elements_[e];
    const Eigen::Isometry3d &linkPose = c.linkPoses[el.link];
    const Eigen::Matrix3d toMesh = meshPose.linear().transpose();
    const Eigen::Matrix3d R = toMesh * linkPose.linear();
    const Eigen::Vector3d t = toMesh * (linkPose.translation() - meshPose.translation());
    Eigen::Vector3d ballCentre = Eigen::Vector3d::Zero();
    if (ball != nullptr)
        ballCentre = toMesh * (Eigen::Vector3d(ball[0], ball[1], ball[2]) - meshPose.translation());
    const bool fine = el.fineCount > 0;
    const double *x = fine ? fineX_.data() : sphereX_.data(), *y = fine ? fineY_.data() : sphereY_.data(),
                 *z = fine ? fineZ_.data() : sphereZ_.data(), *r = fine ? fineR_.data() : sphereR_.data();
    const std::size_t begin = fine ? el.fineBegin : el.sphereBegin;
    const std::size_t end = begin + (fine ? el.fineCount : el.sphereCount);
    for (std::size_t i = begin; i < end; ++i)
    {
        const Eigen::Vector3d centre = R * Eigen::Vector3d(x[i], y[i], z[i]) + t;
        if (ball != nullptr)
        {
            const double reach = r[i] + ball[3];
            if ((centre - ballCentre).squaredNorm() > reach * reach)
                continue;
        }
        if (sphereHitsMesh(mesh, 0, centre, r[i]))
            return false;
    }
    return true;
}

std::size_t CheckerCore::placeFineSpheres(int e, Context &c) const
{
    const Element &el = elements_[e];
    if (el.fineCount == 0)
        return 0;
    const Eigen::Isometry3d &pose = c.linkPoses[el.link];
    for (std::size_t i = 0; i < el.fineCount; ++i)
    {
        const std::size_t f = el.fineBegin + i;
        const Eigen::Vector3d w = pose * Eigen::Vector3d(fineX_[f], fineY_[f], fineZ_[f]);
        c.fineX[i] = w.x();
        c.fineY[i] = w.y();
        c.fineZ[i] = w.z();
        c.fineR[i] = fineR_[f];
    }
    // Padded with copies of the last, for the vector kernels.
    const std::size_t padded = (el.fineCount + SPHERE_PADDING - 1) / SPHERE_PADDING * SPHERE_PADDING;
    for (std::size_t i = el.fineCount; i < padded; ++i)
    {
        c.fineX[i] = c.fineX[el.fineCount - 1];
        c.fineY[i] = c.fineY[el.fineCount - 1];
        c.fineZ[i] = c.fineZ[el.fineCount - 1];
        c.fineR[i] = c.fineR[el.fineCount - 1];
    }
    return padded;
}

bool CheckerCore::fineSpheresMissShape(int e, const FilterShape &shape, Context &c) const
{
    const Element &el = elements_[e];
    if (el.fineCount == 0)
        return false;
    const std::size_t padded = placeFineSpheres(e, c);
    const SphereArrays spheres{c.fineX.data(), c.fineY.data(), c.fineZ.data(), c.fineR.data()};
    return !kernels_->spheresTouchShape(spheres, 0, padded, shape);
}

bool CheckerCore::fineCoversMiss(int a, int b, Context &c) const
{
    const Element &ea = elements_[a], &eb = elements_[b];
    if (ea.fineCount == 0 || eb.fineCount == 0)
        return false;
    // b's finer spheres into the world frame, then each of a's against them, skipping those that miss their ball.
    const std::size_t padded = placeFineSpheres(b, c);
    const SphereArrays spheresB{c.fineX.data(), c.fineY.data(), c.fineZ.data(), c.fineR.data()};
    const Eigen::Isometry3d &poseA = c.linkPoses[ea.link];
    const Eigen::Vector3d ballB = c.linkPoses[eb.link] * eb.fineBallCenter;
    for (std::size_t i = ea.fineBegin; i < ea.fineBegin + ea.fineCount; ++i)
    {
        const Eigen::Vector3d w = poseA * Eigen::Vector3d(fineX_[i], fineY_[i], fineZ_[i]);
        const double reach = fineR_[i] + eb.fineBallRadius;
        if ((w - ballB).squaredNorm() > reach * reach)
            continue;
        const double sphere[4] = {w.x(), w.y(), w.z(), fineR_[i]};
        if (kernels_->spheresTouchBall(spheresB, 0, padded, sphere))
            return false;
    }
    return true;
}

bool CheckerCore::confirmHits(Context &c, const SnapshotData &scene) const
{
    if (c.hitsOverflow)
    {
        poseElements(c);
        return sceneCollision(c, scene) || (options_.selfCollision && selfCollision(c));
    }
    // Element poses and boxes only for the elements that get that far.
    for (const SphereHit &h : c.hits)
    {
        if (h.self)
        {
            // The spheres of one element against the other's mesh, in closed form: when none touches a triangle,
            // neither does the element they cover (FCL's mesh tests are tests against the triangles).
            const auto [a, b] = elementPairs_[h.first];
            poseElement(a, c);
            poseElement(b, c);
            // The two finer covers apart: so are the elements they cover.
            if (fineCoversMiss(a, b, c))
                continue;
            const double ballA[4] = {c.ballX[a], c.ballY[a], c.ballZ[a], elements_[a].ballRadius};
            const double ballB[4] = {c.ballX[b], c.ballY[b], c.ballZ[b], elements_[b].ballRadius};
            if (elements_[b].mesh != nullptr && spheresMissMesh(a, *elements_[b].mesh, c.elementPoses[b], ballB, c))
                continue;
            if (elements_[a].mesh != nullptr && spheresMissMesh(b, *elements_[a].mesh, c.elementPoses[a], ballA, c))
                continue;
            if (elementsCollide(a, b, c))
                return true;
            continue;
        }
        const ObstacleEntry &o = *scene.entries[h.second];
        const bool mesh = o.obstacle.shape.type == robot::ShapeType::MESH;
        // The finer spheres against a primitive's own shape first: they need only the link pose.
        if (!mesh && fineSpheresMissShape(h.first, o.filter, c))
            continue;
        poseElement(h.first, c);
        if (!overlap(c.boxes[h.first], scene.bounds[h.second]))
            continue;
        // The same for a mesh obstacle, which the filter saw only as its bounding box.
        if (mesh && spheresMissMesh(h.first, static_cast<const Mesh &>(*o.geometry), o.obstacle.pose, nullptr, c))
            continue;
        if (elementHitsObstacle(h.first, o, c))
            return true;
    }
    return false;
}
}  // namespace ompl_replan::collision::detail
