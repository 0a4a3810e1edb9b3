// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/trajectory/BlendedPath.h"

#include "ompl_replan/Exception.h"

#include "Intervals.h"

#include <algorithm>
#include <cmath>

namespace ompl_replan::trajectory
{
namespace
{
constexpr double PI = 3.14159265358979323846;
/** Below this turning angle two segments are taken as collinear (the velocity jump is negligible). */
constexpr double COLLINEAR_ANGLE = 1e-9;
/** Within this of pi the path reverses: the blend would have a vanishing radius, so the motion stops instead. */
constexpr double REVERSAL_ANGLE = 1e-6;
/** Shorter pieces are dropped: they would only add phases of no duration. */
constexpr double MIN_PIECE_LENGTH = 1e-12;

/** How corner i is handled. */
struct Corner
{
    bool stop{false};
    double blend{0.0};  // length cut from each adjacent segment (Kunz & Stilman's l)
    double angle{0.0};
    Eigen::VectorXd x;  // unit vector from the arc centre to the arc start
};
}  // namespace

BlendedPath::BlendedPath(Path path, double tolerance) : path_(std::move(path)), tolerance_(tolerance)
{
    if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
        throw Exception("trajectory::BlendedPath",
                        "the blend tolerance must be finite and >= 0, got " + std::to_string(tolerance));
    const std::size_t segments = path_.segmentCount();
    std::vector<Eigen::VectorXd> dirs(segments);
    std::vector<double> lens(segments);
    for (std::size_t k = 0; k < segments; ++k)
    {
        lens[k] = path_.abscissa(k + 1) - path_.abscissa(k);
        dirs[k] = (path_.waypoint(k + 1) - path_.waypoint(k)) / lens[k];
    }

    // corners[i] for waypoint i; the endpoints are never blended.
    std::vector<Corner> corners(path_.waypointCount());
    for (std::size_t i = 1; i + 1 < path_.waypointCount(); ++i)
    {
        const Eigen::VectorXd &in = dirs[i - 1];
        const Eigen::VectorXd &out = dirs[i];
        const double cosA = in.dot(out);
        Eigen::VectorXd perp = out - cosA * in;
        const double sinA = perp.norm();
        // atan2 of the orthogonal part keeps the angle accurate near 0 and pi, where acos is not.
        const double angle = std::atan2(sinA, cosA);
        Corner &c = corners[i];
        c.angle = angle;
        if (angle < COLLINEAR_ANGLE)
            continue;
        const double maxBlend = tolerance / std::tan(angle / 4.0);  // deviation = blend * tan(angle / 4)
        const double blend = std::min({lens[i - 1] / 2.0, lens[i] / 2.0, maxBlend});
        if (angle > PI - REVERSAL_ANGLE || !(blend > MIN_PIECE_LENGTH))
        {
            c.stop = true;
            continue;
        }
        c.blend = blend;
        c.x = -perp / sinA;
        maxDeviation_ = std::max(maxDeviation_, blend * std::tan(angle / 4.0));
    }

    const Eigen::Index n = static_cast<Eigen::Index>(path_.dimension());
    pieces_.reserve(2 * segments);
    bool pendingStop = false;
    double s = 0.0;
    auto addPiece = [&](BlendedPiece piece)
    {
        piece.start = s;
        piece.stopAtStart = pendingStop;
        pendingStop = false;
        s += piece.length;
        pieces_.push_back(std::move(piece));
    };
    for (std::size_t k = 0; k < segments; ++k)
    {
        // The straight part of segment k, between the blends of its two corners.
        const double cutStart = corners[k].blend;
        const double cutEnd = corners[k + 1].blend;
        pendingStop = pendingStop || corners[k].stop;
        const double lineLength = lens[k] - cutStart - cutEnd;
        if (lineLength > MIN_PIECE_LENGTH || k == 0 || corners[k].stop)
        {
            BlendedPiece line;
            line.type = PieceType::LINE;
            line.length = std::max(lineLength, 0.0);
            line.origin = path_.waypoint(k) + cutStart * dirs[k];
            line.x = Eigen::VectorXd::Zero(n);
            line.y = dirs[k];
            line.pathStart = path_.abscissa(k) + cutStart;
            line.pathLength = line.length;
            addPiece(std::move(line));
        }
        const Corner &c = corners[k + 1];
        if (c.blend > 0.0)
        {
            BlendedPiece arc;
            arc.type = PieceType::ARC;
            arc.radius = c.blend / std::tan(c.angle / 2.0);
            arc.length = arc.radius * c.angle;
            arc.origin = path_.waypoint(k + 1) - c.blend * dirs[k];
            arc.x = c.x;
            arc.y = dirs[k];
            arc.pathStart = path_.abscissa(k + 1) - c.blend;
            arc.pathLength = 2.0 * c.blend;
            addPiece(std::move(arc));
        }
    }
    length_ = s;
    pieceStarts_.reserve(pieces_.size() + 1);
    for (const BlendedPiece &p : pieces_)
        pieceStarts_.push_back(p.start);
    pieceStarts_.push_back(length_);
}

std::size_t BlendedPath::pieceAt(double s) const
{
    if (pieces_.size() <= 1 || !(s > 0.0))
        return 0;
    const auto it = std::upper_bound(pieceStarts_.begin(), pieceStarts_.end() - 1, s);
    const auto k = static_cast<std::size_t>(it - pieceStarts_.begin());
    return std::min(k == 0 ? 0 : k - 1, pieces_.size() - 1);
}

std::size_t BlendedPath::pieceAt(double s, std::size_t hint) const
{
    const std::size_t count = pieces_.size();
    const std::size_t k = detail::intervalNear(pieceStarts_, count, s, hint);
    return k < count ? k : pieceAt(s);
}

void BlendedPath::evaluate(double s, std::size_t piece, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> dq,
                           Eigen::Ref<Eigen::VectorXd> ddq) const
{
    if (pieces_.empty())
    {
        q = path_.front();
        dq.setZero();
        ddq.setZero();
        return;
    }
    const BlendedPiece &p = pieces_[std::min(piece, pieces_.size() - 1)];
    const double u = std::clamp(s - p.start, 0.0, p.length);
    if (p.type == PieceType::LINE)
    {
        q = p.origin + u * p.y;
        dq = p.y;
        ddq.setZero();
        return;
    }
    const double theta = u / p.radius;
    const double c = std::cos(theta);
    const double sn = std::sin(theta);
    const double h = std::sin(theta / 2.0);
    // r (cos - 1) written as -2 r sin^2(theta/2): no cancellation for the huge radii of nearly straight corners.
    q = p.origin - (2.0 * p.radius * h * h) * p.x + (p.radius * sn) * p.y;
    dq = c * p.y - sn * p.x;
    ddq = (-c / p.radius) * p.x - (sn / p.radius) * p.y;
}

Eigen::VectorXd BlendedPath::pointAt(double s) const
{
    const auto n = static_cast<Eigen::Index>(dimension());
    Eigen::VectorXd q(n), dq(n), ddq(n);
    evaluate(s, pieceAt(s), q, dq, ddq);
    return q;
}

double BlendedPath::toPathAbscissa(double s) const
{
    if (pieces_.empty())
        return 0.0;
    if (s >= length_)
        return path_.length();
    const BlendedPiece &p = pieces_[pieceAt(s)];
    if (!(p.length > 0.0))
        return p.pathStart;
    const double u = std::clamp(s - p.start, 0.0, p.length);
    return p.pathStart + p.pathLength * (u / p.length);
}

double BlendedPath::fromPathAbscissa(double pathAbscissa) const
{
    if (pieces_.empty() || !(pathAbscissa > 0.0))
        return 0.0;
    if (pathAbscissa >= path_.length())
        return length_;
    // The pieces cover the polyline in order, so their pathStart values are sorted too.
    const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), pathAbscissa,
                                     [](double v, const BlendedPiece &p) { return v < p.pathStart; });
    const BlendedPiece &p = pieces_[static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - pieces_.begin() - 1, 0))];
    if (!(p.pathLength > 0.0))
        return p.start;
    const double v = std::clamp(pathAbscissa - p.pathStart, 0.0, p.pathLength);
    return p.start + p.length * (v / p.pathLength);
}
}  // namespace ompl_replan::trajectory
