// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "tools/ObstacleMotion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ompl_replan::tools::detail
{
LinearMotion::LinearMotion(const Eigen::Vector3d &from, const Eigen::Vector3d &to, double speed, double startTime,
                           bool bounce)
  : from_(from), to_(to), speed_(speed), startTime_(startTime), bounce_(bounce)
{
}

Eigen::Vector3d LinearMotion::positionAt(double t)
{
    const double length = (to_ - from_).norm();
    if (length <= 0.0)
        return from_;
    double d = speed_ * std::max(0.0, t - startTime_);
    if (bounce_)
    {
        d = std::fmod(d, 2.0 * length);
        if (d > length)
            d = 2.0 * length - d;
    }
    else
        d = std::min(d, length);
    return from_ + (d / length) * (to_ - from_);
}

Eigen::Vector3d LinearMotion::velocityAt(double t)
{
    const double length = (to_ - from_).norm();
    if (length <= 0.0 || t < startTime_)
        return Eigen::Vector3d::Zero();
    const Eigen::Vector3d v = speed_ / length * (to_ - from_);
    const double d = speed_ * (t - startTime_);
    if (!bounce_)
        return d < length ? v : Eigen::Vector3d::Zero();
    return std::fmod(d, 2.0 * length) < length ? v : Eigen::Vector3d(-v);
}

WaypointMotion::WaypointMotion(std::vector<Eigen::Vector3d> points, double speed, double startTime, bool loop,
                               std::vector<double> pauses)
  : speed_(speed), startTime_(startTime), loop_(loop)
{
    // Wait at point i, then run to point i + 1 (a loop runs back to the first point and waits there again next
    // round). Zero-length phases are kept: phaseAt() skips them.
    const std::size_t n = points.size();
    const std::size_t runs = loop_ ? n : n - 1;
    for (std::size_t i = 0; i < n; ++i)
    {
        const double pause = i < pauses.size() ? pauses[i] : 0.0;
        phases_.push_back({total_, pause, points[i], points[i]});
        total_ += pause;
        if (i < runs)
        {
            const Eigen::Vector3d &next = points[(i + 1) % n];
            const double duration = (next - points[i]).norm() / speed_;
            phases_.push_back({total_, duration, points[i], next});
            total_ += duration;
        }
    }
}

std::size_t WaypointMotion::phaseAt(double t, double &into) const
{
    double tau = std::max(0.0, t - startTime_);
    if (loop_ && total_ > 0.0)
        tau = std::fmod(tau, total_);
    else if (tau >= total_)
    {
        into = phases_.back().duration;
        return phases_.size() - 1;
    }
    // The last phase starting at or before tau (zero-length phases before it are passed over).
    const auto it = std::upper_bound(phases_.begin(), phases_.end(), tau,
                                     [](double value, const Phase &p) { return value < p.start; });
    const std::size_t k = it == phases_.begin() ? 0 : static_cast<std::size_t>(it - phases_.begin()) - 1;
    into = tau - phases_[k].start;
    return k;
}

Eigen::Vector3d WaypointMotion::positionAt(double t)
{
    double into = 0.0;
    const Phase &p = phases_[phaseAt(t, into)];
    if (p.duration <= 0.0)
        return p.to;
    return p.from + std::min(1.0, into / p.duration) * (p.to - p.from);
}

Eigen::Vector3d WaypointMotion::velocityAt(double t)
{
    if (!loop_ && t - startTime_ >= total_)
        return Eigen::Vector3d::Zero();  // at its end for good
    double into = 0.0;
    const Phase &p = phases_[phaseAt(t, into)];
    if (p.duration <= 0.0 || into >= p.duration || t < startTime_)
        return Eigen::Vector3d::Zero();
    return (p.to - p.from) / p.duration;
}

WalkMotion::WalkMotion(const Eigen::Vector3d &start, double startTime, double speed, const Eigen::AlignedBox3d &region,
                       double interval, std::uint64_t seed)
  : position_(start)
  , time_(startTime)
  , speed_(speed)
  , region_(region)
  , interval_(interval)
  , nextChange_(interval > 0.0 ? startTime + interval : std::numeric_limits<double>::infinity())
  , rng_(seed)
{
    direction_ = randomDirection(rng_);
}

Eigen::Vector3d WalkMotion::randomDirection(std::mt19937_64 &rng)
{
    std::normal_distribution<double> normal(0.0, 1.0);
    for (;;)
    {
        const Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
        const double n = v.norm();
        if (n > 1e-6)
            return v / n;
    }
}

Eigen::Vector3d WalkMotion::positionAt(double t)
{
    while (nextChange_ <= t)
    {
        move(nextChange_ - time_);
        time_ = nextChange_;
        direction_ = randomDirection(rng_);
        nextChange_ += interval_;
    }
    if (t > time_)
    {
        move(t - time_);
        time_ = t;
    }
    return position_;
}

Eigen::Vector3d WalkMotion::velocityAt(double t)
{
    positionAt(t);
    Eigen::Vector3d v = speed_ * direction_;
    for (int a = 0; a < 3; ++a)
        if (!region_.isEmpty() && region_.max()[a] <= region_.min()[a])
            v[a] = 0.0;  // a flat region holds that coordinate
    return v;
}

void WalkMotion::move(double dt)
{
    if (dt <= 0.0 || speed_ <= 0.0)
        return;
    const Eigen::Vector3d unfolded = position_ + speed_ * dt * direction_;
    if (region_.isEmpty())
    {
        position_ = unfolded;
        return;
    }
    // Reflection at the walls, axis by axis: fold the unfolded coordinate into [lo, hi] with period 2 (hi - lo);
    // on the descending half of the fold the direction component flips.
    for (int a = 0; a < 3; ++a)
    {
        const double lo = region_.min()[a];
        const double width = region_.max()[a] - lo;
        if (width <= 0.0)
        {
            position_[a] = lo;
            continue;
        }
        double m = std::fmod(unfolded[a] - lo, 2.0 * width);
        if (m < 0.0)
            m += 2.0 * width;
        if (m <= width)
            position_[a] = lo + m;
        else
        {
            position_[a] = lo + 2.0 * width - m;
            direction_[a] = -direction_[a];
        }
    }
}

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b)
{
    auto mix = [](std::uint64_t z)
    {
        z += 0x9e3779b97f4a7c15ull;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    };
    return mix(mix(mix(seed) ^ (a + 1)) ^ (b + 1));
}
}  // namespace ompl_replan::tools::detail
