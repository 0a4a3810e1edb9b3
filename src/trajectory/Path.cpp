// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/trajectory/Path.h"

#include "ompl_replan/Exception.h"

#include "Intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ompl_replan::trajectory
{
Path::Path(std::vector<Eigen::VectorXd> waypoints)
{
    if (waypoints.empty())
        throw Exception("trajectory::Path", "a path needs at least one waypoint");
    const Eigen::Index n = waypoints.front().size();
    if (n == 0)
        throw Exception("trajectory::Path", "waypoints of dimension 0");
    for (std::size_t i = 0; i < waypoints.size(); ++i)
    {
        if (waypoints[i].size() != n)
            throw Exception("trajectory::Path", "waypoint " + std::to_string(i) + " has dimension " +
                                                    std::to_string(waypoints[i].size()) + ", waypoint 0 has " +
                                                    std::to_string(n));
        if (!waypoints[i].allFinite())
            throw Exception("trajectory::Path", "waypoint " + std::to_string(i) + " has a non-finite value");
    }

    waypoints_.reserve(waypoints.size());
    abscissae_.reserve(waypoints.size());
    waypoints_.push_back(std::move(waypoints.front()));
    abscissae_.push_back(0.0);
    for (std::size_t i = 1; i < waypoints.size(); ++i)
    {
        const double d = (waypoints[i] - waypoints_.back()).norm();
        if (d < DUPLICATE_TOLERANCE)
            continue;
        waypoints_.push_back(std::move(waypoints[i]));
        abscissae_.push_back(abscissae_.back() + d);
    }
}

void Path::checkConfiguration(const Eigen::Ref<const Eigen::VectorXd> &q, const char *what) const
{
    if (static_cast<std::size_t>(q.size()) != dimension())
        throw Exception("trajectory::Path", std::string(what) + " has dimension " + std::to_string(q.size()) +
                                                ", the path has " + std::to_string(dimension()));
    if (!q.allFinite())
        throw Exception("trajectory::Path", std::string(what) + " has a non-finite value");
}

std::size_t Path::segmentAt(double s) const
{
    const std::size_t segments = segmentCount();
    if (segments == 0 || !(s > 0.0))
        return 0;
    // First waypoint strictly after s, minus one; s at or past the end belongs to the last segment.
    const auto it = std::upper_bound(abscissae_.begin(), abscissae_.end(), s);
    const auto k = static_cast<std::size_t>(it - abscissae_.begin());
    return std::min(k == 0 ? 0 : k - 1, segments - 1);
}

std::size_t Path::segmentAt(double s, std::size_t hint) const
{
    const std::size_t segments = segmentCount();
    if (segments == 0)
        return 0;
    const std::size_t k = detail::intervalNear(abscissae_, segments, s, hint);
    return k < segments ? k : segmentAt(s);
}

void Path::pointAt(double s, Eigen::Ref<Eigen::VectorXd> out) const
{
    pointAt(s, segmentAt(s), out);
}

void Path::pointAt(double s, std::size_t hint, Eigen::Ref<Eigen::VectorXd> out) const
{
    if (segmentCount() == 0)
    {
        out = waypoints_.front();
        return;
    }
    const std::size_t k = segmentAt(s, hint);
    const double len = abscissae_[k + 1] - abscissae_[k];
    const double t = std::clamp((s - abscissae_[k]) / len, 0.0, 1.0);
    out = waypoints_[k] + t * (waypoints_[k + 1] - waypoints_[k]);
}

Eigen::VectorXd Path::pointAt(double s) const
{
    Eigen::VectorXd out(dimension());
    pointAt(s, out);
    return out;
}

double Path::projectOnSegment(const Eigen::Ref<const Eigen::VectorXd> &q, std::size_t k, double sMin,
                              double &abscissa) const
{
    const Eigen::VectorXd &a = waypoints_[k];
    const Eigen::VectorXd &b = waypoints_[k + 1];
    const double len = abscissae_[k + 1] - abscissae_[k];
    const double tMin = std::max(0.0, (sMin - abscissae_[k]) / len);
    double t = (q - a).dot(b - a) / (len * len);
    t = std::clamp(t, std::min(tMin, 1.0), 1.0);
    // Exactly the next waypoint's abscissa at the end, so that projectFrom() recognises the window's far end.
    abscissa = t >= 1.0 ? abscissae_[k + 1] : abscissae_[k] + t * len;
    return ((q - a) - t * (b - a)).squaredNorm();
}

Projection Path::project(const Eigen::Ref<const Eigen::VectorXd> &q) const
{
    checkConfiguration(q, "the configuration to project");
    Projection best;
    if (segmentCount() == 0)
    {
        best.distance = (q - waypoints_.front()).norm();
        return best;
    }
    double bestD2 = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < segmentCount(); ++k)
    {
        double s;
        const double d2 = projectOnSegment(q, k, 0.0, s);
        if (d2 < bestD2)
        {
            bestD2 = d2;
            best.abscissa = s;
            best.segment = k;
        }
    }
    best.distance = std::sqrt(bestD2);
    return best;
}

Projection Path::projectFrom(const Eigen::Ref<const Eigen::VectorXd> &q, const Projection &previous,
                             const ProjectionWindow &window) const
{
    checkConfiguration(q, "the configuration to project");
    Projection best;
    if (segmentCount() == 0)
    {
        best.distance = (q - waypoints_.front()).norm();
        return best;
    }
    const double sPrev = std::clamp(previous.abscissa, 0.0, length());
    const std::size_t k0 = segmentAt(sPrev, std::min(previous.segment, segmentCount() - 1));
    // Without a backward window the previous abscissa is a hard floor: progress is monotone.
    const double sMin = window.segmentsBehind == 0 ? sPrev : 0.0;

    double bestD2 = std::numeric_limits<double>::infinity();
    auto consider = [&](std::size_t k)
    {
        double s;
        const double d2 = projectOnSegment(q, k, sMin, s);
        if (d2 < bestD2)
        {
            bestD2 = d2;
            best.abscissa = s;
            best.segment = k;
        }
    };

    // Forward first, so that a tie keeps the point closest ahead of the previous projection.
    std::size_t last = std::min(k0 + window.segmentsAhead, segmentCount() - 1);
    for (std::size_t k = k0; k <= last; ++k)
        consider(k);
    // The closest point may lie beyond the window while the best one found is its far end: extend. This costs one
    // segment per segment the projection moves on, hence O(1) amortised along a monotone motion.
    while (last + 1 < segmentCount() && best.segment == last && best.abscissa >= abscissae_[last + 1])
        consider(++last);
    const std::size_t first = k0 - std::min(k0, window.segmentsBehind);
    for (std::size_t k = k0; k-- > first;)
        consider(k);

    best.distance = std::sqrt(bestD2);
    return best;
}

double Path::costToEnd(double s) const
{
    return length() - std::clamp(s, 0.0, length());
}

double Path::costToEnd(const Eigen::Ref<const Eigen::VectorXd> &q) const
{
    const Projection p = project(q);
    return p.distance + costToEnd(p.abscissa);
}

Path Path::startFrom(const Eigen::Ref<const Eigen::VectorXd> &q) const
{
    checkConfiguration(q, "the start configuration");
    return startFrom(q, project(q));
}

Path Path::startFrom(const Eigen::Ref<const Eigen::VectorXd> &q, const Projection &projection) const
{
    checkConfiguration(q, "the start configuration");
    const double s = std::clamp(projection.abscissa, 0.0, length());
    std::vector<Eigen::VectorXd> result;
    result.reserve(waypointCount() + 2);
    result.emplace_back(q);
    // The projection itself; the constructor drops it when q is on the path (closer than DUPLICATE_TOLERANCE).
    result.push_back(pointAt(s));
    for (std::size_t i = 0; i < waypointCount(); ++i)
        if (abscissae_[i] > s)
            result.push_back(waypoints_[i]);
    return Path(std::move(result));
}
}  // namespace ompl_replan::trajectory
