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

/** Iterations of Badoiu and Clarkson's smallest-ball approximation (enclosingBall()). */
constexpr int BALL_ITERATIONS = 96;
/** Bisection steps on the cover's slack. */
constexpr int SLACK_BISECTIONS = 10;
/** Pieces sampled for the greedy cover (every piece is covered in the end). */
constexpr std::size_t COVER_PIECES = 800;
/** Pieces sampled for the medial points (every piece up to this many). */
constexpr std::size_t MEDIAL_SAMPLES = 240;
/** Mesh triangles are cut until no edge is longer than the bounding box diagonal over this. */
constexpr double EDGE_DIVISOR = 24.0;
/** At most this many pieces (the edge limit is relaxed for larger meshes). */
constexpr std::size_t MAX_PIECES = 60000;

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
    std::vector<Eigen::Vector3d> centroid(n), normal(n);
    std::vector<double> weight(n);
    double signedVolume = 0.0;
    const double minWeight = 1e-12 * diagonal * diagonal;  // degenerate pieces still pull a little
    for (std::size_t i = 0; i < n; ++i)
    {
        centroid[i] = (pieces[i][0] + pieces[i][1] + pieces[i][2]) / 3.0;
        normal[i] = (pieces[i][1] - pieces[i][0]).cross(pieces[i][2] - pieces[i][0]);
        weight[i] = 0.5 * normal[i].norm() + minWeight;
        signedVolume += pieces[i][0].dot(normal[i]);
    }
    // Outward normals (the triangles' winding, turned round when the mesh's signed volume is negative).
    const double outwards = signedVolume >= 0.0 ? 1.0 : -1.0;
    for (auto &v : normal)
    {
        const double l = v.norm();
        v = l > 0.0 ? Eigen::Vector3d(outwards * v / l) : Eigen::Vector3d::Zero();
    }

    // A medial point behind every sampled piece (Ma, Bae, Choi, Rusinkiewicz's shrinking ball): the centre of the
    // largest ball tangent to the surface at the piece's centroid that holds no other sample. Clustering these
    // instead of the surface gives clusters that are slices of the shape, whose balls, centred inside, stick out
    // little; clusters of surface patches give balls that stick out by about their radius.
    std::vector<std::size_t> sample;
    const std::size_t stride = (n + MEDIAL_SAMPLES - 1) / MEDIAL_SAMPLES;
    for (std::size_t i = 0; i < n; i += stride)
        sample.push_back(i);
    const std::size_t m = sample.size();
    std::vector<Eigen::Vector3d> medial(m);
    std::vector<double> inscribed(m);
    for (std::size_t a = 0; a < m; ++a)
    {
        const std::size_t i = sample[a];
        const Eigen::Vector3d &p = centroid[i], &nrm = normal[i];
        double t = 0.5 * diagonal;
        for (int it = 0; it < 32 && nrm.squaredNorm() > 0.0; ++it)
        {
            const Eigen::Vector3d c = p - t * nrm;
            std::size_t nearest = i;
            double d2 = t * t * (1.0 - 1e-9);
            for (std::size_t b = 0; b < m; ++b)
            {
                const double d = (centroid[sample[b]] - c).squaredNorm();
                if (b != a && d < d2)
                {
                    d2 = d;
                    nearest = sample[b];
                }
            }
            if (nearest == i)
                break;
            const Eigen::Vector3d v = p - centroid[nearest];
            const double along = 2.0 * nrm.dot(v);
            if (!(along > 0.0))
                break;
            const double shrunk = v.squaredNorm() / along;
            if (!(shrunk < t))
                break;
            t = shrunk;
        }
        medial[a] = nrm.squaredNorm() > 0.0 ? Eigen::Vector3d(p - t * nrm) : p;
        inscribed[a] = nrm.squaredNorm() > 0.0 ? t : 0.0;
    }
    // Greedy set cover: candidate balls at the medial points, each of its inscribed radius plus a slack delta (so
    // it sticks out by about delta at most); the candidate that holds the most uncovered area (pieces whose
    // vertices it holds) is taken, until everything is held. Bisection on delta finds the smallest slack for
    // which at most \e count balls do.
    std::vector<std::size_t> pieceSample;
    const std::size_t pieceStride = (n + COVER_PIECES - 1) / COVER_PIECES;
    for (std::size_t i = 0; i < n; i += pieceStride)
        pieceSample.push_back(i);
    const std::size_t np = pieceSample.size();
    std::vector<double> sampleWeight(np, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        sampleWeight[std::min(i / pieceStride, np - 1)] += weight[i];
    std::vector<float> reach(m * np);  // farthest vertex of sampled piece j from candidate a
    for (std::size_t a = 0; a < m; ++a)
        for (std::size_t j = 0; j < np; ++j)
        {
            double r2 = 0.0;
            for (const auto &v : pieces[pieceSample[j]])
                r2 = std::max(r2, (v - medial[a]).squaredNorm());
            reach[a * np + j] = static_cast<float>(std::sqrt(r2));
        }
    std::vector<float> reachByPiece(m * np);
    for (std::size_t a = 0; a < m; ++a)
        for (std::size_t j = 0; j < np; ++j)
            reachByPiece[j * m + a] = reach[a * np + j];
    auto greedy = [&](double delta, std::vector<std::size_t> &chosen)
    {
        chosen.clear();
        std::vector<char> covered(np, 0);
        std::vector<double> gain(m, 0.0);
        std::vector<float> limit(m);
        for (std::size_t a = 0; a < m; ++a)
        {
            limit[a] = static_cast<float>(inscribed[a] + delta);
            const float *row = &reach[a * np];
            for (std::size_t j = 0; j < np; ++j)
                if (row[j] <= limit[a])
                    gain[a] += sampleWeight[j];
        }
        std::size_t left = np;
        while (left > 0 && chosen.size() < count)
        {
            const std::size_t best =
                static_cast<std::size_t>(std::max_element(gain.begin(), gain.end()) - gain.begin());
            if (!(gain[best] > 0.0))
                break;
            chosen.push_back(best);
            const float *row = &reach[best * np];
            for (std::size_t j = 0; j < np; ++j)
                if (!covered[j] && row[j] <= limit[best])
                {
                    covered[j] = 1;
                    --left;
                    const float *column = &reachByPiece[j * m];
                    for (std::size_t a = 0; a < m; ++a)
                        if (column[a] <= limit[a])
                            gain[a] -= sampleWeight[j];
                }
        }
        return left == 0;
    };
    std::vector<std::size_t> chosen, attempt;
    double lo = 0.0, hi = diagonal;
    greedy(hi, chosen);
    for (int it = 0; it < SLACK_BISECTIONS; ++it)
    {
        const double mid = 0.5 * (lo + hi);
        if (greedy(mid, attempt))
        {
            hi = mid;
            chosen = attempt;
        }
        else
            lo = mid;
    }
    std::vector<Eigen::Vector3d> centres;
    for (std::size_t a : chosen)
        centres.push_back(medial[a]);

    // Every piece (sampled or not) to the chosen ball it outgrows least, or one that holds it already; each radius
    // is then the farthest vertex of its pieces, which holds them whole.
    std::vector<double> budget;
    for (std::size_t a : chosen)
        budget.push_back(inscribed[a] + hi);
    std::vector<std::size_t> cluster(n, 0);
    std::vector<double> radius(centres.size(), 0.0);
    for (std::size_t i = 0; i < n; ++i)
    {
        double bestExcess = std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < centres.size(); ++c)
        {
            double r2 = 0.0;
            for (const auto &v : pieces[i])
                r2 = std::max(r2, (v - centres[c]).squaredNorm());
            const double excess = std::max(std::sqrt(r2) - budget[c], 0.0) + 1e-6 * std::sqrt(r2);
            if (excess < bestExcess)
            {
                bestExcess = excess;
                cluster[i] = c;
            }
        }
        for (const auto &v : pieces[i])
            radius[cluster[i]] = std::max(radius[cluster[i]], (v - centres[cluster[i]]).norm());
    }
    std::vector<Ball> best;
    std::vector<char> used(centres.size(), 0);
    for (std::size_t i = 0; i < n; ++i)
        used[cluster[i]] = 1;
    for (std::size_t c = 0; c < centres.size(); ++c)
        if (used[c])
            best.push_back({centres[c], radius[c]});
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
