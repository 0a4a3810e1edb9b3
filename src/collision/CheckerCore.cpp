// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "CheckerCore.h"

#include "ompl_replan/Exception.h"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

namespace ob = ompl::base;

namespace ompl_replan::collision::detail
{
namespace
{
using Mesh = fcl::BVHModel<fcl::OBBRSSd>;

/** Visits the leaves of the snapshot's broadphase tree under the nodes whose boxes \e prune does not reject;
    \e leaf returns true to stop. The tree is only read. */
template <typename Prune, typename Leaf>
bool traverse(const SnapshotData &scene, Context &c, Prune prune, Leaf leaf)
{
    const TreeNode *root = scene.root();
    if (root == nullptr)
        return false;
    auto &stack = c.stack;
    stack.clear();
    stack.push_back(root);
    while (!stack.empty())
    {
        const TreeNode *node = stack.back();
        stack.pop_back();
        if (prune(node->bv))
            continue;
        if (node->isLeaf())
        {
            if (leaf(leafEntry(*node)))
                return true;
        }
        else
        {
            stack.push_back(node->children[1]);
            stack.push_back(node->children[0]);
        }
    }
    return false;
}

/** Visits the obstacles of \e scene that may lie closer to \e box than \e best: through the broadphase tree, pruning
    the nodes whose boxes are not closer, or else every obstacle in order. \e best is read at each node, so a leaf
    that lowers it prunes the rest; \e leaf returns true to stop. */
template <typename Leaf>
void visitCloser(const SnapshotData &scene, Context &c, const Box &box, const double &best, Leaf leaf)
{
    if (scene.useTree)
        traverse(
            scene, c, [&](const fcl::AABBd &bv) { return boxDistance(box, bv) >= best; }, leaf);
    else
        for (const auto &entry : scene.entries)
            if (leaf(*entry))
                break;
}

/** Squared distance between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision Detection, 5.1.9), and
    with \e c1 and \e c2 their closest points. */
double segmentDistanceSquared(const Eigen::Vector3d &p1, const Eigen::Vector3d &q1, const Eigen::Vector3d &p2,
                              const Eigen::Vector3d &q2, Eigen::Vector3d *c1 = nullptr, Eigen::Vector3d *c2 = nullptr)
{
    constexpr double eps = 1e-18;
    const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0.0, t = 0.0;
    if (a <= eps && e <= eps)
    {
        if (c1 != nullptr)
            *c1 = p1;
        if (c2 != nullptr)
            *c2 = p2;
        return r.squaredNorm();
    }
    if (a <= eps)
        t = std::clamp(f / e, 0.0, 1.0);
    else
    {
        const double c = d1.dot(r);
        if (e <= eps)
            s = std::clamp(-c / a, 0.0, 1.0);
        else
        {
            const double b = d1.dot(d2), denominator = a * e - b * b;
            s = denominator > 0.0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0)
            {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            }
            else if (t > 1.0)
            {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    if (c1 != nullptr)
        *c1 = p1 + s * d1;
    if (c2 != nullptr)
        *c2 = p2 + t * d2;
    return (p1 + s * d1 - p2 - t * d2).squaredNorm();
}

/** Capsule against capsule in closed form: FCL 0.7 runs its generic GJK for this pair, which allocates. */
bool capsulesOverlap(const Eigen::Isometry3d &a, double ra, double ha, const Eigen::Isometry3d &b, double rb, double hb)
{
    const Eigen::Vector3d za = a.linear().col(2) * ha, zb = b.linear().col(2) * hb;
    const Eigen::Vector3d ca = a.translation(), cb = b.translation();
    const double reach = ra + rb;
    return segmentDistanceSquared(ca - za, ca + za, cb - zb, cb + zb) <= reach * reach;
}

/** Distance from p to an OBB (0 inside). */
double obbPointDistance(const fcl::OBBd &obb, const Eigen::Vector3d &p)
{
    const Eigen::Vector3d local = obb.axis.transpose() * (p - obb.To);
    return (local.cwiseAbs() - obb.extent).cwiseMax(0.0).norm();
}

/** Smallest distance from a shape to the mesh's triangles, found depth-first through the mesh's OBBRSS tree, nearer
    child first, skipping nodes not nearer than \e best: \e nodeBound(node, best) bounds the distance to a node
    (an fcl::BVNode) from below, and may stop refining its bound once it reaches \e best; \e leafDistance(triangle
    index) measures a triangle (and keeps its closest points when nearer than \e best). Returns \e best when nothing
    is nearer; 0 or less on overlap (not a depth: the search stops there). */
template <typename NodeBound, typename LeafDistance>
double meshDistance(const Mesh &mesh, int node, double best, const NodeBound &nodeBound,
                    const LeafDistance &leafDistance)
{
    if (best <= 0.0)
        return best;  // touching: how deep does not matter
    const fcl::BVNode<fcl::OBBRSSd> &bv = mesh.getBV(node);
    if (bv.isLeaf())
        return std::min(best, leafDistance(bv.primitiveId(), best));
    const int first = bv.leftChild(), second = bv.rightChild();
    const double d1 = nodeBound(mesh.getBV(first), best), d2 = nodeBound(mesh.getBV(second), best);
    const bool firstNearer = d1 <= d2;
    const int near = firstNearer ? first : second, far = firstNearer ? second : first;
    const double dNear = firstNearer ? d1 : d2, dFar = firstNearer ? d2 : d1;
    if (dNear < best)
        best = meshDistance(mesh, near, best, nodeBound, leafDistance);
    if (dFar < best)
        best = meshDistance(mesh, far, best, nodeBound, leafDistance);
    return best;
}

/** Smallest distance from a sphere (centre \e c in the mesh frame, radius \e r) to the mesh's triangles
    (meshDistance()), with the closest triangle point in \e closest. FCL 0.7's own mesh-sphere queries fit a fresh
    OBBRSS around the sphere on every call (an eigen-decomposition and a heap allocation); this needs neither. */
double sphereMeshDistance(const Mesh &mesh, const Eigen::Vector3d &c, double r, double best,
                          Eigen::Vector3d *closest = nullptr)
{
    return meshDistance(
        mesh, 0, best,
        [&](const fcl::BVNode<fcl::OBBRSSd> &node, double) { return obbPointDistance(node.bv.obb, c) - r; },
        [&](int triangle, double nearest)
        {
            const fcl::Triangle &t = mesh.tri_indices[triangle];
            const Eigen::Vector3d q =
                closestPointOnTriangle(c, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
            const double d = (q - c).norm() - r;
            if (d < nearest && closest != nullptr)
                *closest = q;
            return d;
        });
}

/** sphereMeshDistance() of a sphere (world centre and radius) against \e mesh posed at \e meshPose, capped at
    \e cap; between 0 and the cap also the closest points (world frame): on the mesh, and on the sphere along the
    line from its centre. Returns whether it has them. */
bool sphereMeshProximity(const Mesh &mesh, const Eigen::Isometry3d &meshPose, const Eigen::Vector3d &centre,
                         double radius, double cap, double &distance, Eigen::Vector3d &onMesh,
                         Eigen::Vector3d &onSphere)
{
    const Eigen::Vector3d local = meshPose.linear().transpose() * (centre - meshPose.translation());
    Eigen::Vector3d closest = local;
    distance = std::min(cap, sphereMeshDistance(mesh, local, radius, cap, &closest));
    if (!(distance > 0.0 && distance < cap))
        return false;
    onMesh = meshPose * closest;
    const Eigen::Vector3d outward = onMesh - centre;
    const double length = outward.norm();
    onSphere = centre + (length > 0.0 ? radius / length : 0.0) * outward;
    return length > 0.0;
}

/** Squared distance between segment [p, q] and triangle abc, with the closest points (0 where the segment crosses
    the triangle). Apart, the closest pair has a segment end and a point of the triangle, or a point of the segment
    and a point of an edge. */
double segmentTriangleDistanceSquared(const Eigen::Vector3d &p, const Eigen::Vector3d &q, const Eigen::Vector3d &a,
                                      const Eigen::Vector3d &b, const Eigen::Vector3d &c, Eigen::Vector3d &onSegment,
                                      Eigen::Vector3d &onTriangle)
{
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double dp = n.dot(p - a), dq = n.dot(q - a);
    if (dp * dq < 0.0 || (dp == 0.0) != (dq == 0.0))
    {
        // The segment meets the triangle's plane at x: inside the triangle, they touch there.
        const Eigen::Vector3d x = p + (dp / (dp - dq)) * (q - p);
        if (n.dot((b - a).cross(x - a)) >= 0.0 && n.dot((c - b).cross(x - b)) >= 0.0 &&
            n.dot((a - c).cross(x - c)) >= 0.0)
        {
            onSegment = onTriangle = x;
            return 0.0;
        }
    }
    onSegment = p;
    onTriangle = closestPointOnTriangle(p, a, b, c);
    double best = (onTriangle - p).squaredNorm();
    const Eigen::Vector3d atQ = closestPointOnTriangle(q, a, b, c);
    if ((atQ - q).squaredNorm() < best)
    {
        best = (atQ - q).squaredNorm();
        onSegment = q;
        onTriangle = atQ;
    }
    const Eigen::Vector3d *corners[] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k)
    {
        Eigen::Vector3d s, t;
        const double d = segmentDistanceSquared(p, q, *corners[k], *corners[(k + 1) % 3], &s, &t);
        if (d < best)
        {
            best = d;
            onSegment = s;
            onTriangle = t;
        }
    }
    return best;
}

/** A lower bound of the distance from segment [p, q] to an OBB: the largest gap between their extents along one
    of the box's axes, and the distance from the segment's midpoint less half its length. */
double obbSegmentLowerBound(const fcl::OBBd &obb, const Eigen::Vector3d &p, const Eigen::Vector3d &q)
{
    const Eigen::Vector3d lp = obb.axis.transpose() * (p - obb.To), lq = obb.axis.transpose() * (q - obb.To);
    const Eigen::Vector3d lo = lp.cwiseMin(lq), hi = lp.cwiseMax(lq);
    const double gap = (lo - obb.extent).cwiseMax(-obb.extent - hi).maxCoeff();
    return std::max(gap, obbPointDistance(obb, 0.5 * (p + q)) - 0.5 * (q - p).norm());
}

/** Smallest distance from a capsule (the segment [p, q] in the mesh frame, radius \e r) to the mesh's triangles
    (meshDistance()), with the closest points on the segment and the mesh. FCL 0.7 runs its generic GJK for each
    triangle against a capsule, many times slower. */
double capsuleMeshDistance(const Mesh &mesh, const Eigen::Vector3d &p, const Eigen::Vector3d &q, double r, double best,
                           Eigen::Vector3d *onSegment = nullptr, Eigen::Vector3d *onMesh = nullptr)
{
    // The box bound is cheap but weak for a long segment across its axes; where it does not prune an inner node,
    // the distance to the node's rectangle swept sphere is taken too (both volumes hold the node's triangles): FCL's
    // RSS distance, with the segment as a rectangle of width 0 and radius 0. A leaf's triangle is measured exactly
    // for less.
    fcl::RSSd segment;
    const Eigen::Vector3d axis = q - p;
    const double length = axis.norm();
    segment.axis =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(),
                                           length > 0.0 ? Eigen::Vector3d(axis / length) : Eigen::Vector3d::UnitX())
            .toRotationMatrix();
    segment.To = p;
    segment.l[0] = length;
    segment.l[1] = 0.0;
    segment.r = 0.0;
    const auto nodeBound = [&](const fcl::BVNode<fcl::OBBRSSd> &node, double nearest)
    {
        const double box = obbSegmentLowerBound(node.bv.obb, p, q) - r;
        return box < nearest && !node.isLeaf() ? std::max(box, node.bv.rss.distance(segment) - r) : box;
    };
    return meshDistance(mesh, 0, best, nodeBound,
                        [&](int triangle, double nearest)
                        {
                            const fcl::Triangle &t = mesh.tri_indices[triangle];
                            Eigen::Vector3d s, m;
                            const double d =
                                std::sqrt(segmentTriangleDistanceSquared(p, q, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                                         mesh.vertices[t[2]], s, m)) -
                                r;
                            if (d < nearest && onSegment != nullptr)
                                *onSegment = s;
                            if (d < nearest && onMesh != nullptr)
                                *onMesh = m;
                            return d;
                        });
}

/** The axis of capsule \e shape at \e pose, in the frame of \e frame: its ends \e p and \e q. */
void capsuleAxisIn(const Eigen::Isometry3d &frame, const robot::Shape &shape, const Eigen::Isometry3d &pose,
                   Eigen::Vector3d &p, Eigen::Vector3d &q)
{
    const Eigen::Vector3d half = pose.linear().col(2) * (0.5 * shape.length);
    const Eigen::Isometry3d toFrame = frame.inverse();
    p = toFrame * (pose.translation() - half);
    q = toFrame * (pose.translation() + half);
}

/** capsuleMeshDistance() of capsule \e shape at \e pose (world) against \e mesh posed at \e meshPose, capped at
    \e cap; between 0 and the cap also the closest points (world frame), as sphereMeshProximity() gives them. */
bool capsuleMeshProximity(const Mesh &mesh, const Eigen::Isometry3d &meshPose, const robot::Shape &shape,
                          const Eigen::Isometry3d &pose, double cap, double &distance, Eigen::Vector3d &onMesh,
                          Eigen::Vector3d &onCapsule)
{
    Eigen::Vector3d p, q, axisPoint, meshPoint;
    capsuleAxisIn(meshPose, shape, pose, p, q);
    distance = std::min(cap, capsuleMeshDistance(mesh, p, q, shape.radius, cap, &axisPoint, &meshPoint));
    if (!(distance > 0.0 && distance < cap))
        return false;
    onMesh = meshPose * meshPoint;
    const Eigen::Vector3d centre = meshPose * axisPoint;
    const Eigen::Vector3d outward = onMesh - centre;
    const double length = outward.norm();
    onCapsule = centre + (length > 0.0 ? shape.radius / length : 0.0) * outward;
    return length > 0.0;
}

/** Whether \e p lies in \e box grown by \e tolerance. */
bool inBox(const Box &box, const Eigen::Vector3d &p, double tolerance)
{
    return ((p - box.lo).array() >= -tolerance).all() && ((box.hi - p).array() >= -tolerance).all();
}

/** Largest |position| a joint can take (for the swept-distance bounds of prismatic joints). */
double maxAbsPosition(const std::vector<robot::Joint> &joints, int index)
{
    const robot::Joint &j = joints[index];
    if (j.variable >= 0)
        return std::max(std::abs(j.lower), std::abs(j.upper));
    if (j.mimicJoint >= 0 && j.mimicJoint != index)
        return std::abs(j.mimicMultiplier) * maxAbsPosition(joints, j.mimicJoint) + std::abs(j.mimicOffset);
    return std::abs(j.fixedPosition);
}

/** The planning variable that drives joint \e index, with the factor on its velocity; (-1, 0) for none. */
std::pair<int, double> drivingVariable(const std::vector<robot::Joint> &joints, int index)
{
    double factor = 1.0;
    for (std::size_t hops = 0; hops <= joints.size(); ++hops)
    {
        const robot::Joint &j = joints[index];
        if (j.variable >= 0)
            return {j.variable, factor};
        if (j.mimicJoint < 0)
            return {-1, 0.0};
        factor *= std::abs(j.mimicMultiplier);
        index = j.mimicJoint;
    }
    return {-1, 0.0};  // a mimic cycle; the model should reject it
}

unsigned int defaultPoolSize()
{
    return std::max(8u, 2u * std::thread::hardware_concurrency());
}
}  // namespace

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                       const Eigen::Vector3d &c)
{
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0)
        return a;
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return a + (d1 / (d1 - d3)) * ab;
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double denominator = 1.0 / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

bool sphereHitsMesh(const Mesh &mesh, int node, const Eigen::Vector3d &c, double r)
{
    const fcl::BVNode<fcl::OBBRSSd> &bv = mesh.getBV(node);
    const fcl::OBBd &obb = bv.bv.obb;
    const Eigen::Vector3d local = obb.axis.transpose() * (c - obb.To);
    if ((local.cwiseAbs() - obb.extent).cwiseMax(0.0).squaredNorm() > r * r)
        return false;
    if (bv.isLeaf())
    {
        const fcl::Triangle &t = mesh.tri_indices[bv.primitiveId()];
        const Eigen::Vector3d q =
            closestPointOnTriangle(c, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
        return (q - c).squaredNorm() <= r * r;
    }
    return sphereHitsMesh(mesh, bv.leftChild(), c, r) || sphereHitsMesh(mesh, bv.rightChild(), c, r);
}

bool capsuleHitsMesh(const Mesh &mesh, int node, const Eigen::Vector3d &p, const Eigen::Vector3d &q, double r)
{
    const fcl::BVNode<fcl::OBBRSSd> &bv = mesh.getBV(node);
    if (obbSegmentLowerBound(bv.bv.obb, p, q) > r)
        return false;
    if (bv.isLeaf())
    {
        const fcl::Triangle &t = mesh.tri_indices[bv.primitiveId()];
        Eigen::Vector3d s, m;
        return segmentTriangleDistanceSquared(p, q, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], s,
                                              m) <= r * r;
    }
    return capsuleHitsMesh(mesh, bv.leftChild(), p, q, r) || capsuleHitsMesh(mesh, bv.rightChild(), p, q, r);
}

CheckerCore::CheckerCore(robot::RobotModelConstPtr model, ob::StateSpacePtr space, const CheckerOptions &options)
  : model_(std::move(model)), space_(std::move(space)), options_(options)
{
    if (!model_)
        throw Exception("FCLStateValidityChecker: no robot model given");
    if (!space_)
        throw Exception("FCLStateValidityChecker: no state space for robot '" + model_->getName() + "'");
    dimension_ = model_->getDimension();
    if (space_->getType() != ob::STATE_SPACE_REAL_VECTOR)
        throw Exception("FCLStateValidityChecker: the state space '" + space_->getName() + "' for robot '" +
                        model_->getName() + "' is not a RealVectorStateSpace (use robot::makeStateSpace)");
    if (space_->getDimension() != dimension_)
        throw Exception("FCLStateValidityChecker: the state space '" + space_->getName() + "' has dimension " +
                        std::to_string(space_->getDimension()) + " but robot '" + model_->getName() + "' has " +
                        std::to_string(dimension_) + " planning joints");
    if (!(options_.approximateRelativeError >= 0.0))
        throw Exception("FCLStateValidityChecker: approximateRelativeError must be >= 0");
    if (options_.spheresOnly && !options_.sphereFilter)
        throw Exception("FCLStateValidityChecker: spheresOnly needs sphereFilter (robot '" + model_->getName() + "')");

    const auto &links = model_->getLinks();
    std::vector<std::vector<int>> linkElements(links.size());
    for (std::size_t l = 0; l < links.size(); ++l)
        for (std::size_t i = 0; i < links[l].collision.size(); ++i)
        {
            const robot::CollisionElement &ce = links[l].collision[i];
            const std::string context = "robot '" + model_->getName() + "': collision element " + std::to_string(i) +
                                        " of link '" + links[l].name + "'";
            ce.shape.validate(context);
            validatePose(ce.origin, context);
            Element el;
            el.link = static_cast<int>(l);
            el.index = static_cast<int>(i);
            el.geometry = makeGeometry(ce.shape, context);
            el.origin = ce.origin;
            el.identityOrigin = ce.origin.matrix().isIdentity(0.0);
            const Eigen::AlignedBox3d local = ce.shape.localBounds();
            el.center = local.center();
            el.halfExtents = 0.5 * local.sizes();
            if (ce.shape.type == robot::ShapeType::MESH)
            {
                el.linkRadius = 0.0;
                for (const auto &v : ce.shape.mesh->vertices)
                    el.linkRadius = std::max(el.linkRadius, (ce.origin * v).norm());
            }
            else
                el.linkRadius = ce.origin.translation().norm() + shapeRadius(ce.shape);
            el.mesh = ce.shape.type == robot::ShapeType::MESH ? static_cast<const Mesh *>(el.geometry.get()) : nullptr;
            el.capsuleRadius = ce.shape.type == robot::ShapeType::CAPSULE ? ce.shape.radius : 0.0;
            el.capsuleHalfLength = 0.5 * ce.shape.length;
            linkElements[l].push_back(static_cast<int>(elements_.size()));
            elements_.push_back(std::move(el));
        }

    linkRadii_.assign(links.size(), 0.0);
    for (const Element &el : elements_)
        linkRadii_[el.link] = std::max(linkRadii_[el.link], el.linkRadius);

    // Swept-distance coefficients (see ContinuousMotionValidator), against the fixed world.
    sweepCoefficients_.assign(elements_.size() * dimension_, 0.0);
    for (std::size_t e = 0; e < elements_.size(); ++e)
        accumulateSweep(static_cast<int>(e), -1, &sweepCoefficients_[e * dimension_]);

    if (options_.selfCollision)
        computeSelfCollisionPairs(linkElements);
    buildSpheres();
    buildPairTables();
    buildElementTables();
    for (unsigned int i = 0, n = options_.contextPoolSize ? options_.contextPoolSize : defaultPoolSize(); i < n; ++i)
        pool_.push_back(makeContext());
}

double CheckerCore::axisDistanceBound(int e, const Eigen::Vector3d &axis) const
{
    const Element &el = elements_[e];
    const robot::CollisionElement &ce = model_->getLinks()[el.link].collision[el.index];
    auto perpendicular = [&axis](const Eigen::Vector3d &v) { return (v - v.dot(axis) * axis).norm(); };
    if (ce.shape.type != robot::ShapeType::MESH)
        return perpendicular(ce.origin.translation()) + shapeRadius(ce.shape);
    double r = 0.0;
    for (const auto &v : ce.shape.mesh->vertices)
        r = std::max(r, perpendicular(ce.origin * v));
    return r;
}

void CheckerCore::accumulateSweep(int e, int stopLink, double *row) const
{
    // Walking up from the element's link: `reach` bounds |p - o_cur| for every point p of the element, `perp`
    // bounds p's distance from the axis of the joint into `cur` (which passes through o_cur). Moving up through
    // that joint J (origin offset t, prismatic travel s): |p - o_parent| <= |t| + s + reach, and for the parent's
    // own joint axis a', dist(p, a') <= |t - (t.a')a'| + s + reach (a' is fixed in the parent's frame).
    const auto &links = model_->getLinks();
    const auto &joints = model_->getJoints();
    int cur = elements_[e].link;
    double reach = elements_[e].linkRadius;
    double perp = links[cur].parent >= 0 ? axisDistanceBound(e, joints[links[cur].joint].axis.normalized()) : 0.0;
    for (; cur != stopLink && links[cur].parent >= 0; cur = links[cur].parent)
    {
        const int ji = links[cur].joint;
        const robot::Joint &j = joints[ji];
        double perUnit = 0.0;
        if (j.type == robot::JointType::REVOLUTE || j.type == robot::JointType::CONTINUOUS)
            perUnit = perp;
        else if (j.type == robot::JointType::PRISMATIC)
            perUnit = 1.0;
        const auto [variable, factor] = drivingVariable(joints, ji);
        if (variable >= 0)
            row[variable] += factor * perUnit;
        const double travel = j.type == robot::JointType::PRISMATIC ? maxAbsPosition(joints, ji) : 0.0;
        const Eigen::Vector3d t = j.origin.translation();
        const int parent = links[cur].parent;
        if (links[parent].parent >= 0)
        {
            const Eigen::Vector3d a = joints[links[parent].joint].axis.normalized();
            perp = (t - t.dot(a) * a).norm() + travel + reach;
        }
        reach += t.norm() + travel;
    }
}

void CheckerCore::computeSelfCollisionPairs(const std::vector<std::vector<int>> &linkElements)
{
    const Eigen::VectorXd &reference = model_->getReferenceConfiguration();
    if (reference.size() != static_cast<Eigen::Index>(dimension_))
        throw Exception("FCLStateValidityChecker: the reference configuration of robot '" + model_->getName() +
                        "' has " + std::to_string(reference.size()) + " values, expected " +
                        std::to_string(dimension_));
    auto context = makeContext();
    computePoses(reference.data(), *context);
    for (const auto &[a, b] : model_->getSelfCollisionCandidatePairs())
    {
        if (model_->isCollisionDisabled(a, b))
            continue;
        bool touching = false;
        for (int ea : linkElements[a])
            for (int eb : linkElements[b])
                touching = touching || elementsCollide(ea, eb, *context);
        if (touching)
        {
            referenceContactPairs_.emplace_back(a, b);
            continue;
        }
        selfLinkPairs_.emplace_back(a, b);
        for (int ea : linkElements[a])
            for (int eb : linkElements[b])
                elementPairs_.emplace_back(ea, eb);
    }

    // Relative swept distance of each pair: only the joints below the links' lowest common ancestor move one
    // relative to the other.
    const auto &links = model_->getLinks();
    pairSweepCoefficients_.assign(elementPairs_.size() * dimension_, 0.0);
    for (std::size_t p = 0; p < elementPairs_.size(); ++p)
    {
        const auto [ea, eb] = elementPairs_[p];
        std::vector<char> aboveA(links.size(), 0);
        for (int l = elements_[ea].link; l >= 0; l = links[l].parent)
            aboveA[l] = 1;
        int common = elements_[eb].link;
        while (common >= 0 && !aboveA[common])
            common = links[common].parent;
        double *row = &pairSweepCoefficients_[p * dimension_];
        accumulateSweep(ea, common, row);
        accumulateSweep(eb, common, row);
    }
}

CheckerCore::~CheckerCore() = default;

std::unique_ptr<Context> CheckerCore::makeContext() const
{
    auto c = std::make_unique<Context>();
    c->linkPoses.resize(model_->getLinks().size(), Eigen::Isometry3d::Identity());
    c->elementPoses.resize(elements_.size(), Eigen::Isometry3d::Identity());
    c->boxes.resize(elements_.size());
    c->stack.reserve(128);
    c->q.resize(dimension_);
    c->safeUntil.reserve(elements_.size() + elementPairs_.size() + 1);
    c->sweep.reserve(elements_.size() + elementPairs_.size() + 1);
    for (auto *v : {&c->sphereX, &c->sphereY, &c->sphereZ})
        v->assign(sphereR_.size(), 0.0);
    for (auto *v : {&c->ballX, &c->ballY, &c->ballZ})
        v->assign(elements_.size(), 0.0);
    c->hits.reserve(MAX_SPHERE_HITS);
    c->proofQ.resize(dimension_);
    c->proofPoses.resize(model_->getLinks().size(), Eigen::Isometry3d::Identity());
    c->obstacleTables.reserve(CONTEXT_OBSTACLE_TABLES);
    std::size_t mostFine = 0;
    for (const Element &el : elements_)
        mostFine = std::max(mostFine, (el.fineCount + SPHERE_PADDING - 1) / SPHERE_PADDING * SPHERE_PADDING);
    for (auto *v : {&c->fineX, &c->fineY, &c->fineZ, &c->fineR})
        v->assign(mostFine, 0.0);
    return c;
}

Context *CheckerCore::acquire() const
{
    // Each thread starts at its own slot, so uncontended threads never touch the same flag.
    static std::atomic<unsigned int> nextThreadSlot{0};
    thread_local const unsigned int threadSlot = nextThreadSlot.fetch_add(1, std::memory_order_relaxed);
    const std::size_t n = pool_.size();
    for (std::size_t i = 0; i < n; ++i)
    {
        Context *c = pool_[(threadSlot + i) % n].get();
        if (!c->busy.load(std::memory_order_relaxed) && !c->busy.exchange(true, std::memory_order_acquire))
            return c;
    }
    return nullptr;
}

CheckerCore::Lease::Lease(const CheckerCore &core) : context_(core.acquire())
{
    if (context_ == nullptr)
    {
        temporary_ = core.makeContext();
        context_ = temporary_.get();
    }
}

CheckerCore::Lease::~Lease()
{
    if (!temporary_)
        context_->busy.store(false, std::memory_order_release);
}

bool CheckerCore::inBounds(const double *q) const
{
    const ob::RealVectorBounds &bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
    constexpr double eps = std::numeric_limits<double>::epsilon();  // OMPL's tolerance in satisfiesBounds()
    for (unsigned int i = 0; i < dimension_; ++i)
        if (!(q[i] + eps >= bounds.low[i] && q[i] - eps <= bounds.high[i]))
            return false;
    return true;
}

void CheckerCore::computePoses(const double *q, Context &c) const
{
    ++c.posed;
    model_->computeLinkTransforms(q, c.linkPoses.data());
    poseElements(c);
}

void CheckerCore::poseElements(Context &c) const
{
    for (std::size_t e = 0; e < elements_.size(); ++e)
        poseElement(static_cast<int>(e), c);
}

void CheckerCore::poseElement(int e, Context &c) const
{
    const Element &el = elements_[e];
    Eigen::Isometry3d &pose = c.elementPoses[e];
    if (el.identityOrigin)
        pose = c.linkPoses[el.link];
    else
        pose = c.linkPoses[el.link] * el.origin;
    c.boxes[e] = transformBox(el.center, el.halfExtents, pose);
}

bool CheckerCore::elementsCollide(int a, int b, Context &c) const
{
    if (!overlap(c.boxes[a], c.boxes[b]))
        return false;
    if (elements_[a].capsuleRadius > 0.0 && elements_[b].capsuleRadius > 0.0)
        return capsulesOverlap(c.elementPoses[a], elements_[a].capsuleRadius, elements_[a].capsuleHalfLength,
                               c.elementPoses[b], elements_[b].capsuleRadius, elements_[b].capsuleHalfLength);
    c.collision.clear();
    fcl::collide(elements_[a].geometry.get(), c.elementPoses[a], elements_[b].geometry.get(), c.elementPoses[b],
                 collisionRequest_, c.collision);
    return c.collision.isCollision();
}

bool CheckerCore::elementHitsObstacle(int e, const ObstacleEntry &o, Context &c) const
{
    const robot::Shape &shape = o.obstacle.shape;
    const Element &el = elements_[e];
    if (el.mesh != nullptr && shape.type == robot::ShapeType::SPHERE)
    {
        const Eigen::Isometry3d &pose = c.elementPoses[e];
        const Eigen::Vector3d centre = pose.linear().transpose() * (o.obstacle.pose.translation() - pose.translation());
        return sphereHitsMesh(*el.mesh, 0, centre, shape.radius);
    }
    if (el.mesh != nullptr && shape.type == robot::ShapeType::CAPSULE)
    {
        Eigen::Vector3d p, q;
        capsuleAxisIn(c.elementPoses[e], shape, o.obstacle.pose, p, q);
        return capsuleHitsMesh(*el.mesh, 0, p, q, shape.radius);
    }
    if (el.capsuleRadius > 0.0 && shape.type == robot::ShapeType::CAPSULE)
        return capsulesOverlap(c.elementPoses[e], el.capsuleRadius, el.capsuleHalfLength, o.obstacle.pose, shape.radius,
                               0.5 * shape.length);
    c.collision.clear();
    fcl::collide(elements_[e].geometry.get(), c.elementPoses[e], o.geometry.get(), o.obstacle.pose, collisionRequest_,
                 c.collision);
    return c.collision.isCollision();
}

bool CheckerCore::sceneCollision(Context &c, const SnapshotData &scene) const
{
    if (scene.entries.empty())
        return false;
    const std::size_t numObstacles = scene.entries.size();
    for (std::size_t e = 0; e < elements_.size(); ++e)
    {
        const Box &box = c.boxes[e];
        if (scene.useTree)
        {
            const bool hit = traverse(
                scene, c, [&box](const fcl::AABBd &bv) { return !overlap(box, bv); },
                [&](const ObstacleEntry &o)
                { return overlap(box, o.bounds) && elementHitsObstacle(static_cast<int>(e), o, c); });
            if (hit)
                return true;
        }
        else
            for (std::size_t i = 0; i < numObstacles; ++i)
                if (overlap(box, scene.bounds[i]) && elementHitsObstacle(static_cast<int>(e), *scene.entries[i], c))
                    return true;
    }
    return false;
}

bool CheckerCore::selfCollision(Context &c) const
{
    for (const auto &[a, b] : elementPairs_)
        if (elementsCollide(a, b, c))
            return true;
    return false;
}

double CheckerCore::elementObstacleDistance(int e, const ObstacleEntry &o, Context &c, double best, double relErr) const
{
    const Element &el = elements_[e];
    if (el.mesh != nullptr && o.obstacle.shape.type == robot::ShapeType::SPHERE)
    {
        const Eigen::Isometry3d &pose = c.elementPoses[e];
        const Eigen::Vector3d centre = pose.linear().transpose() * (o.obstacle.pose.translation() - pose.translation());
        return sphereMeshDistance(*el.mesh, centre, o.obstacle.shape.radius, best);
    }
    if (el.mesh != nullptr && o.obstacle.shape.type == robot::ShapeType::CAPSULE)
    {
        Eigen::Vector3d p, q;
        capsuleAxisIn(c.elementPoses[e], o.obstacle.shape, o.obstacle.pose, p, q);
        return capsuleMeshDistance(*el.mesh, p, q, o.obstacle.shape.radius, best);
    }
    // FCL prunes a BV pair when (d >= min - abs_err) && (d (1 + rel_err) >= min), so rel_err acts only together
    // with a large abs_err. FCL 0.7 ignores both for mesh-primitive pairs, which stay exact.
    const fcl::DistanceRequestd request(false, false, relErr, relErr > 0.0 ? std::numeric_limits<double>::max() : 0.0);
    c.distance.clear();
    // Seeding the result with the best distance so far lets FCL's BVH traversal prune everything farther.
    c.distance.min_distance = best;
    fcl::distance(elements_[e].geometry.get(), c.elementPoses[e], o.geometry.get(), o.obstacle.pose, request,
                  c.distance);
    return std::min(best, c.distance.min_distance);
}

bool CheckerCore::elementFartherThan(int e, const Eigen::Isometry3d &pose, const ObstacleEntry &o, double threshold,
                                     Context &c) const
{
    const Element &el = elements_[e];
    const robot::Shape &shape = o.obstacle.shape;
    if (el.mesh != nullptr && (shape.type == robot::ShapeType::SPHERE || shape.type == robot::ShapeType::CAPSULE))
    {
        // Closed form, searching only what is nearer than the threshold: nothing nearer returns it as it is.
        if (shape.type == robot::ShapeType::SPHERE)
        {
            const Eigen::Vector3d centre =
                pose.linear().transpose() * (o.obstacle.pose.translation() - pose.translation());
            return sphereMeshDistance(*el.mesh, centre, shape.radius, threshold) >= threshold;
        }
        Eigen::Vector3d p, q;
        capsuleAxisIn(pose, shape, o.obstacle.pose, p, q);
        return capsuleMeshDistance(*el.mesh, p, q, shape.radius, threshold) >= threshold;
    }
    const fcl::DistanceRequestd request;
    c.distance.clear();
    fcl::distance(el.geometry.get(), pose, o.geometry.get(), o.obstacle.pose, request, c.distance);
    return c.distance.min_distance > threshold;
}

double CheckerCore::elementSceneDistance(int e, Context &c, const SnapshotData &scene, double cap) const
{
    double best = cap;
    auto leaf = [&](const ObstacleEntry &o)
    {
        best = elementEntryDistance(e, o, c, best);
        return best <= 0.0;
    };
    visitCloser(scene, c, c.boxes[e], best, leaf);
    return best;
}

double CheckerCore::elementEntryDistance(int e, const ObstacleEntry &o, Context &c, double cap) const
{
    return obstacleLowerBound(e, o, c) < cap ? elementObstacleDistance(e, o, c, cap, 0.0) : cap;
}

void CheckerCore::elementEntryProximity(int e, const ObstacleEntry &o, Context &c, double cap, LinkProximity &out) const
{
    const Element &el = elements_[e];
    out.link = el.link;
    out.distance = cap;
    out.hasPoints = false;
    if (obstacleLowerBound(e, o, c) >= cap)
        return;
    double d = cap;
    if (el.mesh != nullptr && o.obstacle.shape.type == robot::ShapeType::SPHERE)
    {
        // The closed form of elementObstacleDistance(), keeping the triangle point.
        out.hasPoints = sphereMeshProximity(*el.mesh, c.elementPoses[e], o.obstacle.pose.translation(),
                                            o.obstacle.shape.radius, cap, d, out.onLink, out.onObstacle);
    }
    else if (el.mesh != nullptr && o.obstacle.shape.type == robot::ShapeType::CAPSULE)
    {
        // A capsule obstacle (a person's body, say) in closed form too.
        out.hasPoints = capsuleMeshProximity(*el.mesh, c.elementPoses[e], o.obstacle.shape, o.obstacle.pose, cap, d,
                                             out.onLink, out.onObstacle);
    }
    else if (el.geometry->getNodeType() == fcl::GEOM_SPHERE && o.obstacle.shape.type == robot::ShapeType::MESH)
    {
        // A robot sphere against a mesh obstacle, the same closed form the other way round: FCL 0.7's points for a
        // sphere against a mesh (mesh first) fail the check below.
        out.hasPoints = sphereMeshProximity(
            *static_cast<const Mesh *>(o.geometry.get()), o.obstacle.pose, c.elementPoses[e].translation(),
            static_cast<const fcl::Sphered &>(*el.geometry).radius, cap, d, out.onObstacle, out.onLink);
    }
    else
    {
        // Exact (no relative error) with the nearest points, which FCL 0.7 gives in the world frame; seeded with the
        // cap, so a result at the cap has no points of its own. FCL 0.7's primitive-mesh order (a primitive first)
        // returns wrong points (most fail the check below, some pass it: test_checker's probes found both), its
        // mesh-primitive order right ones: a mesh obstacle goes first.
        const bool meshFirst = el.mesh == nullptr && o.obstacle.shape.type == robot::ShapeType::MESH;
        const fcl::DistanceRequestd request(true);
        c.distance.clear();
        c.distance.min_distance = cap;
        if (meshFirst)
            fcl::distance(o.geometry.get(), o.obstacle.pose, el.geometry.get(), c.elementPoses[e], request, c.distance);
        else
            fcl::distance(el.geometry.get(), c.elementPoses[e], o.geometry.get(), o.obstacle.pose, request, c.distance);
        d = std::min(cap, c.distance.min_distance);
        if (d > 0.0 && d < cap)
        {
            out.onLink = c.distance.nearest_points[meshFirst ? 1 : 0];
            out.onObstacle = c.distance.nearest_points[meshFirst ? 0 : 1];
            out.hasPoints = true;
        }
    }
    out.distance = std::max(0.0, d);
    if (!out.hasPoints)
        return;
    // What the points must satisfy to be the closest points of these two shapes: as far apart as the distance, each
    // within its shape's world box. The tolerance covers rounding and how far FCL's points may lie from its own
    // distance. A pair of points in the wrong frame fails the boxes, unless the frames nearly agree.
    const double tolerance = 1e-5 + 1e-6 * out.distance;
    const double gap = (out.onObstacle - out.onLink).norm();
    out.hasPoints = std::isfinite(gap) && std::abs(gap - out.distance) <= tolerance &&
                    inBox(c.boxes[e], out.onLink, tolerance) && inBox(o.bounds, out.onObstacle, tolerance);
}

double CheckerCore::boxPointDistance(int e, const Context &c, const Eigen::Vector3d &point) const
{
    const Element &el = elements_[e];
    const Eigen::Isometry3d &pose = c.elementPoses[e];
    const Eigen::Vector3d local = pose.linear().transpose() * (point - pose.translation()) - el.center;
    return (local.cwiseAbs() - el.halfExtents).cwiseMax(0.0).norm();
}

double CheckerCore::obstacleLowerBound(int e, const ObstacleEntry &o, const Context &c) const
{
    const double boxes = boxDistance(c.boxes[e], o.bounds);
    if (boxes > 0.0)
        return std::max(boxes, boxPointDistance(e, c, o.sphereCenter) - o.sphereRadius);
    return std::max(0.0, boxPointDistance(e, c, o.sphereCenter) - o.sphereRadius);
}

double CheckerCore::elementSceneLowerBound(int e, Context &c, const SnapshotData &scene, double cap) const
{
    // The larger of two lower bounds: world box to world box, and the element's oriented box to the obstacle's
    // bounding sphere (much tighter for links lying diagonally).
    double best = cap;
    auto leaf = [&](const ObstacleEntry &o)
    {
        best = std::min(best, obstacleLowerBound(e, o, c));
        return best <= 0.0;
    };
    visitCloser(scene, c, c.boxes[e], best, leaf);
    return best;
}

double CheckerCore::pairLowerBound(int p, const Context &c) const
{
    const auto [a, b] = elementPairs_[p];
    double bound = boxDistance(c.boxes[a], c.boxes[b]);
    // Each oriented box against a sphere around the other.
    const Eigen::Vector3d centerA = c.elementPoses[a] * elements_[a].center;
    const Eigen::Vector3d centerB = c.elementPoses[b] * elements_[b].center;
    bound = std::max(bound, boxPointDistance(a, c, centerB) - elements_[b].halfExtents.norm());
    bound = std::max(bound, boxPointDistance(b, c, centerA) - elements_[a].halfExtents.norm());
    return bound;
}

double CheckerCore::sceneDistance(Context &c, const SnapshotData &scene) const
{
    const double relErr =
        options_.clearance == ob::StateValidityCheckerSpecs::APPROXIMATE ? options_.approximateRelativeError : 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < elements_.size() && best > 0.0; ++e)
    {
        auto leaf = [&](const ObstacleEntry &o)
        {
            if (obstacleLowerBound(static_cast<int>(e), o, c) < best)
                best = elementObstacleDistance(static_cast<int>(e), o, c, best, relErr);
            return best <= 0.0;
        };
        visitCloser(scene, c, c.boxes[e], best, leaf);
    }
    return std::max(best, 0.0);
}

double CheckerCore::pairDistance(int p, Context &c, double cap) const
{
    const auto [a, b] = elementPairs_[p];
    if (boxDistance(c.boxes[a], c.boxes[b]) >= cap)
        return cap;
    const fcl::DistanceRequestd request;
    c.distance.clear();
    c.distance.min_distance = cap;
    fcl::distance(elements_[a].geometry.get(), c.elementPoses[a], elements_[b].geometry.get(), c.elementPoses[b],
                  request, c.distance);
    return std::min(cap, c.distance.min_distance);
}

void CheckerCore::collectContacts(Context &c, const SnapshotData &scene, CollisionReport &report) const
{
    auto add = [&report](int link, int otherLink, const std::string &obstacle)
    {
        for (const Contact &k : report.contacts)
            if (k.link == link && k.otherLink == otherLink && k.obstacle == obstacle)
                return;
        report.contacts.push_back(Contact{link, otherLink, obstacle});
    };
    for (std::size_t e = 0; e < elements_.size(); ++e)
        for (std::size_t i = 0; i < scene.entries.size(); ++i)
            if (overlap(c.boxes[e], scene.bounds[i]) && elementHitsObstacle(static_cast<int>(e), *scene.entries[i], c))
                add(elements_[e].link, -1, scene.entries[i]->obstacle.id);
    if (options_.selfCollision)
        for (const auto &[a, b] : elementPairs_)
            if (elementsCollide(a, b, c))
                add(elements_[a].link, elements_[b].link, std::string());
}

double CheckerCore::sweptBound(int e, const double *absDelta) const
{
    const double *row = &sweepCoefficients_[static_cast<std::size_t>(e) * dimension_];
    double bound = 0.0;
    for (unsigned int v = 0; v < dimension_; ++v)
        bound += row[v] * absDelta[v];
    return bound;
}

double CheckerCore::pairSweptBound(int p, const double *absDelta) const
{
    const double *row = &pairSweepCoefficients_[static_cast<std::size_t>(p) * dimension_];
    double bound = 0.0;
    for (unsigned int v = 0; v < dimension_; ++v)
        bound += row[v] * absDelta[v];
    return bound;
}
}  // namespace ompl_replan::collision::detail
