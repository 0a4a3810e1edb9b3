// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/robot/SphereCover.h"

#include "ompl_replan/Exception.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace ompl_replan::robot
{
namespace
{
using Piece = std::array<Eigen::Vector3d, 3>;

/** Iterations of Badoiu and Clarkson's smallest-ball approximation (within 1/sqrt(n) of the smallest radius). */
constexpr int BALL_ITERATIONS = 96;
constexpr int KMEANS_ITERATIONS = 20;
constexpr int REFINE_ROUNDS = 3;
/** Mesh triangles are cut until no edge is longer than the bounding box diagonal over this. */
constexpr double EDGE_DIVISOR = 24.0;
/** At most this many pieces (the edge limit is relaxed for larger meshes). */
constexpr std::size_t MAX_PIECES = 60000;

/** The radius that holds every point of \e points around \e c. */
double holdingRadius(const std::vector<Eigen::Vector3d> &points, const Eigen::Vector3d &c)
{
    double r2 = 0.0;
    for (const auto &p : points)
        r2 = std::max(r2, (p - c).squaredNorm());
    return std::sqrt(r2);
}

/** A ball holding \e points (not empty), centred by Badoiu-Clarkson from \e start; its radius is exact. */
Ball ballAround(const std::vector<Eigen::Vector3d> &points, Eigen::Vector3d c)
{
    for (int i = 1; i <= BALL_ITERATIONS; ++i)
    {
        std::size_t far = 0;
        double best = -1.0;
        for (std::size_t k = 0; k < points.size(); ++k)
        {
            const double d = (points[k] - c).squaredNorm();
            if (d > best)
            {
                best = d;
                far = k;
            }
        }
        c += (points[far] - c) / static_cast<double>(i + 1);
    }
    return {c, holdingRadius(points, c)};
}

/** Balls of radius \e reach centred on the z axis at \e z. */
std::vector<Ball> axisBalls(const std::vector<double> &z, double reach)
{
    std::vector<Ball> balls;
    for (double zi : z)
        balls.push_back({Eigen::Vector3d(0.0, 0.0, zi), reach});
    return balls;
}

std::vector<Ball> coverCapsule(double r, double length, unsigned int n)
{
    const double h = 0.5 * length;
    if (n == 1 || h == 0.0)
        return {{Eigen::Vector3d::Zero(), h + r}};
    // Centres from -h to h: a point of the capsule is within r of its nearest axis point p; p is within s/2 of a
    // centre along the axis and the offset from p is perpendicular to it unless p is an end, which is a centre.
    const double s = 2.0 * h / (n - 1);
    std::vector<double> z;
    for (unsigned int i = 0; i < n; ++i)
        z.push_back(i + 1 == n ? h : -h + s * i);
    return axisBalls(z, std::sqrt(r * r + 0.25 * s * s));
}

std::vector<Ball> coverCylinder(double r, double length, unsigned int n)
{
    // n slabs of height s, each inside the ball around its centre of radius sqrt(r^2 + (s/2)^2).
    const double h = 0.5 * length, s = length / n;
    std::vector<double> z;
    for (unsigned int i = 0; i < n; ++i)
        z.push_back(-h + s * (i + 0.5));
    return axisBalls(z, std::sqrt(r * r + 0.25 * s * s));
}

std::vector<Ball> coverBox(const Eigen::Vector3d &size, unsigned int n)
{
    // The grid of at most n cells with the smallest cell diagonal; a ball around each cell.
    std::array<unsigned int, 3> best{1, 1, 1};
    double bestDiagonal = size.squaredNorm();
    for (unsigned int nx = 1; nx <= n; ++nx)
        for (unsigned int ny = 1; nx * ny <= n; ++ny)
        {
            const unsigned int nz = n / (nx * ny);
            const double d = Eigen::Vector3d(size.x() / nx, size.y() / ny, size.z() / nz).squaredNorm();
            if (d < bestDiagonal)
            {
                bestDiagonal = d;
                best = {nx, ny, nz};
            }
        }
    const Eigen::Vector3d cell(size.x() / best[0], size.y() / best[1], size.z() / best[2]);
    const double radius = 0.5 * cell.norm();
    std::vector<Ball> balls;
    for (unsigned int i = 0; i < best[0]; ++i)
        for (unsigned int j = 0; j < best[1]; ++j)
            for (unsigned int k = 0; k < best[2]; ++k)
            {
                const Eigen::Vector3d c = -0.5 * size + cell.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
                balls.push_back({c, radius});
            }
    return balls;
}

/** The mesh's triangles cut by longest-edge bisection until no edge is longer than \e maxEdge. */
std::vector<Piece> cutTriangles(const TriangleMesh &mesh, double maxEdge)
{
    std::vector<Piece> pieces, stack;
    const double max2 = maxEdge * maxEdge;
    for (const auto &t : mesh.triangles)
    {
        stack.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
        while (!stack.empty())
        {
            const Piece p = stack.back();
            stack.pop_back();
            int longest = 0;
            double l2 = -1.0;
            for (int e = 0; e < 3; ++e)
            {
                const double d = (p[(e + 1) % 3] - p[e]).squaredNorm();
                if (d > l2)
                {
                    l2 = d;
                    longest = e;
                }
            }
            if (l2 <= max2)
            {
                pieces.push_back(p);
                continue;
            }
            const Eigen::Vector3d &a = p[longest], &b = p[(longest + 1) % 3], &c = p[(longest + 2) % 3];
            const Eigen::Vector3d m = 0.5 * (a + b);
            stack.push_back({a, m, c});
            stack.push_back({m, b, c});
        }
    }
    return pieces;
}

/** Pieces a triangle of longest edge \e l and area \e area is cut into, at most (bisection halves the area). */
double estimatedPieces(double l, double area, double maxEdge)
{
    const double byEdge = std::ceil(l / maxEdge);
    return std::max(1.0, std::max(2.0 * byEdge * byEdge, 4.0 * area / (maxEdge * maxEdge)));
}

std::vector<Ball> coverMesh(const TriangleMesh &mesh, unsigned int count)
{
    Eigen::AlignedBox3d box;
    for (const auto &t : mesh.triangles)
        for (int i : t)
            box.extend(mesh.vertices[i]);
    const double diagonal = box.diagonal().norm();
    if (!(diagonal > 0.0))
        return {{box.min(), 0.0}};

    double maxEdge = diagonal / EDGE_DIVISOR;
    for (;;)
    {
        double estimate = 0.0;
        for (const auto &t : mesh.triangles)
        {
            const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
            const double l = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
            estimate += estimatedPieces(l, 0.5 * (b - a).cross(c - a).norm(), maxEdge);
        }
        if (estimate <= static_cast<double>(MAX_PIECES) || maxEdge >= diagonal)
            break;
        maxEdge *= 1.5;
    }
    const std::vector<Piece> pieces = cutTriangles(mesh, maxEdge);

    const std::size_t n = pieces.size();
    std::vector<Eigen::Vector3d> centroid(n);
    std::vector<double> weight(n);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    double total = 0.0;
    const double minWeight = 1e-12 * diagonal * diagonal;  // degenerate pieces still pull a little
    for (std::size_t i = 0; i < n; ++i)
    {
        centroid[i] = (pieces[i][0] + pieces[i][1] + pieces[i][2]) / 3.0;
        weight[i] = 0.5 * (pieces[i][1] - pieces[i][0]).cross(pieces[i][2] - pieces[i][0]).norm() + minWeight;
        mean += weight[i] * centroid[i];
        total += weight[i];
    }
    mean /= total;

    // Farthest-point start: the centroid farthest from the mean, then repeatedly the one farthest from all chosen.
    const std::size_t k = std::min<std::size_t>(count, n);
    std::vector<Eigen::Vector3d> centres;
    std::vector<double> nearest(n);
    for (std::size_t i = 0; i < n; ++i)
        nearest[i] = (centroid[i] - mean).squaredNorm();
    for (std::size_t c = 0; c < k; ++c)
    {
        const std::size_t far =
            static_cast<std::size_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
        centres.push_back(centroid[far]);
        for (std::size_t i = 0; i < n; ++i)
            nearest[i] = c == 0 ? (centroid[i] - centres.back()).squaredNorm()
                                : std::min(nearest[i], (centroid[i] - centres.back()).squaredNorm());
    }

    // Lloyd's iterations, area-weighted.
    std::vector<std::size_t> cluster(n, 0);
    auto assignNearest = [&]
    {
        for (std::size_t i = 0; i < n; ++i)
        {
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t c = 0; c < centres.size(); ++c)
            {
                const double d = (centroid[i] - centres[c]).squaredNorm();
                if (d < best)
                {
                    best = d;
                    cluster[i] = c;
                }
            }
        }
    };
    for (int it = 0; it < KMEANS_ITERATIONS; ++it)
    {
        assignNearest();
        std::vector<Eigen::Vector3d> sum(centres.size(), Eigen::Vector3d::Zero());
        std::vector<double> w(centres.size(), 0.0);
        for (std::size_t i = 0; i < n; ++i)
        {
            sum[cluster[i]] += weight[i] * centroid[i];
            w[cluster[i]] += weight[i];
        }
        for (std::size_t c = 0; c < centres.size(); ++c)
            if (w[c] > 0.0)
                centres[c] = sum[c] / w[c];
    }
    assignNearest();

    // One ball per cluster around the vertices of its pieces; then rounds that hand each piece to the ball whose
    // centre lies nearest to its farthest vertex and refit, keeping the cover of smallest total volume.
    auto fit = [&](const std::vector<Eigen::Vector3d> &starts)
    {
        std::vector<std::vector<Eigen::Vector3d>> points(starts.size());
        for (std::size_t i = 0; i < n; ++i)
            for (const auto &v : pieces[i])
                points[cluster[i]].push_back(v);
        std::vector<Ball> balls;
        for (std::size_t c = 0; c < starts.size(); ++c)
            if (!points[c].empty())
                balls.push_back(ballAround(points[c], starts[c]));
        return balls;
    };
    auto volume = [](const std::vector<Ball> &balls)
    {
        double v = 0.0;
        for (const Ball &b : balls)
            v += b.radius * b.radius * b.radius;
        return v;
    };
    std::vector<Ball> best = fit(centres);
    std::vector<Ball> current = best;
    for (int round = 0; round < REFINE_ROUNDS; ++round)
    {
        std::vector<Eigen::Vector3d> starts;
        for (const Ball &b : current)
            starts.push_back(b.center);
        for (std::size_t i = 0; i < n; ++i)
        {
            double bestReach = std::numeric_limits<double>::infinity();
            for (std::size_t c = 0; c < starts.size(); ++c)
            {
                double reach = 0.0;
                for (const auto &v : pieces[i])
                    reach = std::max(reach, (v - starts[c]).squaredNorm());
                if (reach < bestReach)
                {
                    bestReach = reach;
                    cluster[i] = c;
                }
            }
        }
        current = fit(starts);
        if (volume(current) < volume(best))
            best = current;
    }
    return best;
}
}  // namespace

std::vector<Ball> coverShape(const Shape &shape, unsigned int count)
{
    if (count == 0)
        throw Exception("coverShape: the number of spheres must be at least 1");
    shape.validate("coverShape");
    switch (shape.type)
    {
        case ShapeType::SPHERE:
            return {{Eigen::Vector3d::Zero(), shape.radius}};
        case ShapeType::CAPSULE:
            return coverCapsule(shape.radius, shape.length, count);
        case ShapeType::CYLINDER:
            return coverCylinder(shape.radius, shape.length, count);
        case ShapeType::BOX:
            return coverBox(shape.size, count);
        case ShapeType::MESH:
            return coverMesh(*shape.mesh, count);
    }
    throw Exception("coverShape: unknown shape type");
}

Ball enclosingBall(const std::vector<Ball> &balls)
{
    if (balls.empty())
        throw Exception("enclosingBall: no balls");
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Ball &b : balls)
        c += b.center;
    c /= static_cast<double>(balls.size());
    auto reach = [&balls](const Eigen::Vector3d &at, std::size_t &far)
    {
        double best = -1.0;
        for (std::size_t i = 0; i < balls.size(); ++i)
        {
            const double d = (balls[i].center - at).norm() + balls[i].radius;
            if (d > best)
            {
                best = d;
                far = i;
            }
        }
        return best;
    };
    for (int i = 1; i <= BALL_ITERATIONS; ++i)
    {
        std::size_t far = 0;
        reach(c, far);
        const Eigen::Vector3d offset = balls[far].center - c;
        const double d = offset.norm();
        const Eigen::Vector3d point =
            balls[far].center + (d > 0.0 ? Eigen::Vector3d(offset / d) : Eigen::Vector3d::UnitX()) * balls[far].radius;
        c += (point - c) / static_cast<double>(i + 1);
    }
    std::size_t far = 0;
    return {c, reach(c, far)};
}
}  // namespace ompl_replan::robot
