// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#include "ompl_replan/trajectory/PathFollowingTrajectory.h"

#include "ompl_replan/Exception.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

namespace ompl_replan::trajectory
{
namespace
{
/** Relative tolerance on the start velocity: within it, the velocity is clamped to the limits. */
constexpr double START_VELOCITY_TOLERANCE = 1e-6;
/** Slack of the closed-form limit checks of a transition candidate (round-off only). */
constexpr double CHECK_SLACK = 1.0 + 1e-12;
/** A velocity component below this share of the joint's limit counts as zero. */
constexpr double TANGENT_TOLERANCE = 1e-9;
constexpr double REST_TOLERANCE = 1e-12;
/** Samples of a transition used to measure its distance to the path. */
constexpr int DEVIATION_SAMPLES = 32;

/** True when the cubic per joint from (q0, v0) to (q1, v1) in time T keeps |v| <= vmax and |a| <= amax. Its
    acceleration is linear in time (extremes at the ends) and its velocity quadratic (one extremum). */
bool cubicWithinLimits(const Eigen::VectorXd &q0, const Eigen::VectorXd &v0, const Eigen::VectorXd &q1,
                       const Eigen::VectorXd &v1, double T, const Eigen::VectorXd &vmax, const Eigen::VectorXd &amax)
{
    for (Eigen::Index j = 0; j < q0.size(); ++j)
    {
        const double d = q1[j] - q0[j];
        const double c2 = (3.0 * d - (2.0 * v0[j] + v1[j]) * T) / (T * T);
        const double c3 = (-2.0 * d + (v0[j] + v1[j]) * T) / (T * T * T);
        const double a0 = 2.0 * c2;
        const double a1 = 2.0 * c2 + 6.0 * c3 * T;
        if (std::max(std::abs(a0), std::abs(a1)) > amax[j] * CHECK_SLACK)
            return false;
        if (std::abs(v1[j]) > vmax[j] * CHECK_SLACK || std::abs(v0[j]) > vmax[j] * CHECK_SLACK)
            return false;
        if (c3 != 0.0)
        {
            const double tStar = -c2 / (3.0 * c3);
            if (tStar > 0.0 && tStar < T && std::abs(v0[j] - c2 * c2 / (3.0 * c3)) > vmax[j] * CHECK_SLACK)
                return false;
        }
    }
    return true;
}
}  // namespace

/** The data shared by the trajectories computed on one path. Speeds are path speeds (|dq/ds| = 1), and the squared
    speeds u = sdot^2 are what the passes propagate: with a constant path acceleration a, u grows by 2 a ds. */
struct PathFollowingTrajectory::Model
{
    Model(Path path, const JointLimits &jointLimits, const TimeParameterizationOptions &options)
      : geometry(std::move(path), options.blendTolerance)
      , limits(jointLimits)
      , acceleration((1.0 - options.scalingReserve) * jointLimits.maxAcceleration)
      , scalingReserve(options.scalingReserve)
    {
        const std::vector<BlendedPiece> &pieces = geometry.pieces();
        const std::size_t count = pieces.size();
        maxSpeedSq.resize(count);
        maxAcceleration.resize(count);
        startCap.resize(count + 1);
        backward.resize(count + 1);
        const double share = options.blendAccelerationShare;
        for (std::size_t k = 0; k < count; ++k)
        {
            const BlendedPiece &p = pieces[k];
            double v = std::numeric_limits<double>::infinity();
            double a = std::numeric_limits<double>::infinity();
            for (Eigen::Index j = 0; j < p.y.size(); ++j)
            {
                if (p.type == PieceType::LINE)
                {
                    const double c = std::abs(p.y[j]);
                    if (c > 0.0)
                    {
                        v = std::min(v, limits.maxVelocity[j] / c);
                        a = std::min(a, acceleration[j] / c);
                    }
                }
                else
                {
                    // On an arc q_j' = y_j cos - x_j sin and q_j'' = -(x_j cos + y_j sin) / r: both are bounded by the
                    // amplitude of the component, which makes the bounds hold on the whole arc.
                    const double c = std::hypot(p.x[j], p.y[j]);
                    if (c > 0.0)
                    {
                        v = std::min(
                            {v, limits.maxVelocity[j] / c, std::sqrt((1.0 - share) * acceleration[j] * p.radius / c)});
                        a = std::min(a, share * acceleration[j] / c);
                    }
                }
            }
            maxSpeedSq[k] = v * v;
            maxAcceleration[k] = a;
        }
        for (std::size_t k = 0; k < count; ++k)
            startCap[k] =
                k == 0 ? maxSpeedSq[0] : (pieces[k].stopAtStart ? 0.0 : std::min(maxSpeedSq[k - 1], maxSpeedSq[k]));
        startCap[count] = 0.0;
        // Backward pass: the largest squared speed at each junction from which the rest can still be followed and
        // the end reached at rest.
        backward[count] = 0.0;
        for (std::size_t k = count; k-- > 0;)
            backward[k] = std::min(startCap[k], backward[k + 1] + 2.0 * maxAcceleration[k] * pieces[k].length);
    }

    /** Largest path speed at arc length s (on piece k) from which the end can be reached within the limits. */
    double speedCap(double s, std::size_t k) const
    {
        const std::vector<BlendedPiece> &pieces = geometry.pieces();
        if (pieces.empty() || s >= geometry.length())
            return 0.0;
        const BlendedPiece &p = pieces[k];
        const double remaining = std::max(0.0, p.start + p.length - s);
        double u = std::min(maxSpeedSq[k], backward[k + 1] + 2.0 * maxAcceleration[k] * remaining);
        if (s <= p.start)
            u = std::min(u, startCap[k]);
        return std::sqrt(u);
    }

    /** The path deceleration available on piece \e k when entering it at squared speed \e u. Braking uses the
        whole acceleration limits: the scaling reserve is for scaling changes, and the scaling is held while a
        braking trajectory runs. On an arc, |q_j''| <= c_j (|sddot| + sdot^2 / r), and sdot only falls while
        braking: the tangential part gets what the centripetal part at the entry speed leaves (at least the
        planned share). */
    double brakingAcceleration(std::size_t k, double u) const
    {
        const BlendedPiece &p = geometry.pieces()[k];
        double a = std::numeric_limits<double>::infinity();
        for (Eigen::Index j = 0; j < p.y.size(); ++j)
        {
            const double c = p.type == PieceType::LINE ? std::abs(p.y[j]) : std::hypot(p.x[j], p.y[j]);
            if (c > 0.0)
                a = std::min(a, limits.maxAcceleration[j] / c - (p.type == PieceType::LINE ? 0.0 : u / p.radius));
        }
        return std::max(a, maxAcceleration[k]);
    }

    /** Brakes from (s, v) as hard as the pieces allow; appends the phases (from time t) to \e phases when given and
        returns the arc length where the motion stops. \e t is advanced to the stopping time. */
    double brake(double s, double v, double &t, std::vector<Phase> *phases) const
    {
        const std::vector<BlendedPiece> &pieces = geometry.pieces();
        if (pieces.empty())
            return 0.0;
        double u = v * v;
        const std::size_t first = geometry.pieceAt(s);
        for (std::size_t k = first; k < pieces.size(); ++k)
        {
            const BlendedPiece &p = pieces[k];
            const double start = k == first ? std::clamp(s, p.start, p.start + p.length) : p.start;
            const double length = p.start + p.length - start;
            // The speed already respects the junction (it stays below the backward pass); the min only absorbs
            // round-off, so that a stop corner is passed at exactly zero speed.
            if (k > first)
                u = std::min(u, startCap[k]);
            if (!(u > 0.0))
                return start;
            const double a = brakingAcceleration(k, u);
            const double va = std::sqrt(u);
            const double needed = u / (2.0 * a);
            if (needed <= length)
            {
                if (phases)
                    phases->push_back({t, start, va, -a, k});
                t += va / a;
                return start + needed;
            }
            u -= 2.0 * a * length;
            const double vb = std::sqrt(u);
            if (phases)
                phases->push_back({t, start, va, -a, k});
            t += (va - vb) / a;
        }
        return geometry.length();
    }

    BlendedPath geometry;
    JointLimits limits;
    /** The accelerations the time law plans with: the limits less the scaling reserve. */
    Eigen::VectorXd acceleration;
    double scalingReserve;
    /** Per piece: squared speed bound and path acceleration bound. */
    std::vector<double> maxSpeedSq;
    std::vector<double> maxAcceleration;
    /** Squared speed bound at the start of each piece (0 at a stop corner and at the end). */
    std::vector<double> startCap;
    /** Backward pass: largest squared speed at the start of each piece (and 0 at the end). */
    std::vector<double> backward;
};

PathFollowingParameterization::PathFollowingParameterization(JointLimits limits, TimeParameterizationOptions options)
  : TimeParameterization(std::move(limits), options)
{
}

TrajectoryPtr PathFollowingParameterization::compute(const Path &path, const JointState &start) const
{
    return computePathFollowing(path, start);
}

PathFollowingTrajectoryPtr PathFollowingParameterization::computePathFollowing(const Path &path,
                                                                               const JointState &start) const
{
    const std::size_t n = limits_.dimension();
    if (path.dimension() != n)
        throw Exception(
            "trajectory::PathFollowingParameterization",
            "path of dimension " + std::to_string(path.dimension()) + " for limits of dimension " + std::to_string(n));
    path.checkConfiguration(start.position, "the start position");
    Eigen::VectorXd v0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    if (start.velocity.size() != 0)
    {
        path.checkConfiguration(start.velocity, "the start velocity");
        v0 = start.velocity;
    }
    for (Eigen::Index j = 0; j < v0.size(); ++j)
    {
        const double vmax = limits_.maxVelocity[j];
        if (std::abs(v0[j]) > vmax * (1.0 + START_VELOCITY_TOLERANCE))
            throw Exception("trajectory::PathFollowingParameterization",
                            "start velocity " + std::to_string(v0[j]) + " of joint " + std::to_string(j) +
                                " exceeds its limit " + std::to_string(vmax));
        v0[j] = std::clamp(v0[j], -vmax, vmax);
    }
    const Eigen::VectorXd &q0 = start.position;

    // The followed path starts exactly at q0: its first waypoint is replaced when q0 is a duplicate of it, otherwise
    // q0 is prepended.
    std::vector<Eigen::VectorXd> waypoints = path.waypoints();
    if ((q0 - waypoints.front()).norm() < Path::DUPLICATE_TOLERANCE)
        waypoints.front() = q0;
    else
        waypoints.insert(waypoints.begin(), q0);
    auto model = std::make_shared<const PathFollowingTrajectory::Model>(Path(std::move(waypoints)), limits_, options_);
    auto trajectory = std::make_shared<PathFollowingTrajectory>(model);
    const BlendedPath &geometry = model->geometry;
    const Eigen::VectorXd &vmax = limits_.maxVelocity;
    const Eigen::VectorXd &amax = model->acceleration;

    const bool atRest = (v0.array().abs() <= REST_TOLERANCE * vmax.array()).all();
    if (atRest)
    {
        trajectory->buildProfile(0.0, 0.0);
        trajectory->finish();
        return trajectory;
    }
    if (!geometry.pieces().empty())
    {
        // Tangent start: the profile starts at the tangential speed, no transition needed.
        const Eigen::VectorXd &y0 = geometry.pieces().front().y;
        const double tangential = v0.dot(y0);
        const double cap = model->speedCap(0.0, 0);
        const bool tangent = ((v0 - tangential * y0).array().abs() <= TANGENT_TOLERANCE * vmax.array()).all();
        if (tangent && tangential >= 0.0 && tangential <= cap * (1.0 + TANGENT_TOLERANCE))
        {
            trajectory->buildProfile(0.0, std::min(tangential, cap));
            trajectory->finish();
            return trajectory;
        }
    }

    // Transition search. A candidate is a duration T, a merge speed and a merge arc length rate * T. Merge speeds:
    // shares of |v0| and of the tangential speed v0.y0 (capped by what the rest of the path allows); rates: the one
    // of a constant acceleration along a straight path from the tangential speed to the merge speed, then shares of
    // |v0| (the path may turn right after its first waypoint, e.g. after a short connecting edge). The shortest
    // feasible T wins (the deviation grows with T), then the highest merge speed. At T = 4 max_j |v0_j| / amax_j
    // merging back at q0 at rest is feasible, so the search ends there at the latest.
    const double speed = v0.norm();
    const double tangential = geometry.pieces().empty() ? 0.0 : std::max(0.0, v0.dot(geometry.pieces().front().y));
    std::vector<double> speeds = {0.0};
    for (double f : {1.0, 0.5, 0.25})
    {
        speeds.push_back(f * speed);
        speeds.push_back(f * tangential);
    }
    std::sort(speeds.begin(), speeds.end(), std::greater<>());
    speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());
    static constexpr double RATE_SHARES[] = {1.0, 0.75, 1.25, 0.5, 1.5, 0.25, 0.0};
    const double fallbackT = 4.0 * (v0.array().abs() / amax.array()).maxCoeff();
    const auto dim = static_cast<Eigen::Index>(n);
    Eigen::VectorXd q1(dim), dq1(dim), ddq1(dim), v1(dim);
    auto tryCandidate = [&](double T, double mergeSpeed, double rate)
    {
        const double sMerge = std::min(geometry.length(), rate * T);
        const std::size_t piece = geometry.pieceAt(sMerge);
        const double sdMerge = std::min(mergeSpeed, model->speedCap(sMerge, piece));
        geometry.evaluate(sMerge, piece, q1, dq1, ddq1);
        v1 = sdMerge * dq1;
        if (!cubicWithinLimits(q0, v0, q1, v1, T, vmax, amax))
            return false;
        trajectory->setTransition(q0, v0, q1, v1, T);
        trajectory->transitionPathEnd_ = geometry.toPathAbscissa(sMerge);
        trajectory->buildProfile(sMerge, sdMerge);
        trajectory->finish();
        if (trajectory->phases_.empty() && sMerge >= geometry.length())
            trajectory->endPosition_ = geometry.path().back();  // merged at rest at the very end
        // How far the transition strays from the path (the polyline the planner checked).
        Eigen::VectorXd qs(dim), qds(dim), qdds(dim);
        for (int i = 1; i < DEVIATION_SAMPLES; ++i)
        {
            trajectory->evaluateTransition(T * i / DEVIATION_SAMPLES, qs, qds, qdds);
            trajectory->transitionDeviation_ =
                std::max(trajectory->transitionDeviation_, geometry.path().project(qs).distance);
        }
        return true;
    };
    for (double T = fallbackT / 64.0;; T = std::min(T * 1.15, fallbackT))
    {
        for (double mergeSpeed : speeds)
        {
            if (tryCandidate(T, mergeSpeed, 0.5 * (tangential + mergeSpeed)))
                return trajectory;
            for (double c : RATE_SHARES)
                if (tryCandidate(T, mergeSpeed, c * speed))
                    return trajectory;
        }
        if (T >= fallbackT)
            break;
    }
    throw Exception("trajectory::PathFollowingParameterization", "no feasible transition found (internal error)");
}

PathFollowingTrajectory::PathFollowingTrajectory(std::shared_ptr<const Model> model) : model_(std::move(model))
{
}

std::size_t PathFollowingTrajectory::dimension() const
{
    return model_->geometry.dimension();
}

const Path &PathFollowingTrajectory::path() const
{
    return model_->geometry.path();
}

const BlendedPath &PathFollowingTrajectory::blendedPath() const
{
    return model_->geometry;
}

double PathFollowingTrajectory::maxScalingRate() const
{
    // A braking trajectory uses the whole limits: the scaling must not change while it runs.
    if (braking_)
        return 0.0;
    // |qdd| <= scaling^2 (1 - reserve) amax + |rate| vmax <= amax as long as |rate| <= reserve amax / vmax.
    return model_->scalingReserve *
           (model_->limits.maxAcceleration.array() / model_->limits.maxVelocity.array()).minCoeff();
}

void PathFollowingTrajectory::setTransition(const Eigen::VectorXd &q0, const Eigen::VectorXd &v0,
                                            const Eigen::VectorXd &q1, const Eigen::VectorXd &v1, double T)
{
    transitionDuration_ = T;
    c0_ = q0;
    c1_ = v0;
    if (T > 0.0)
    {
        c2_ = (3.0 * (q1 - q0) - (2.0 * v0 + v1) * T) / (T * T);
        c3_ = (-2.0 * (q1 - q0) + (v0 + v1) * T) / (T * T * T);
    }
    else
    {
        c2_ = Eigen::VectorXd::Zero(q0.size());
        c3_ = Eigen::VectorXd::Zero(q0.size());
    }
}

void PathFollowingTrajectory::buildProfile(double s, double v)
{
    const Model &m = *model_;
    const std::vector<BlendedPiece> &pieces = m.geometry.pieces();
    double t = transitionDuration_;
    blendedStart_ = s;
    if (!pieces.empty())
    {
        double u = v * v;
        const std::size_t first = m.geometry.pieceAt(s);
        phases_.reserve(phases_.size() + 3 * (pieces.size() - first));
        for (std::size_t k = first; k < pieces.size(); ++k)
        {
            const BlendedPiece &p = pieces[k];
            const double start = k == first ? std::clamp(s, p.start, p.start + p.length) : p.start;
            const double length = p.start + p.length - start;
            const double a = m.maxAcceleration[k];
            // Forward pass on the fly (the backward pass is precomputed): the squared speed at the piece's end.
            u = std::min(u, m.maxSpeedSq[k]);
            const double uEnd = std::min(m.backward[k + 1], u + 2.0 * a * length);
            // Bang-coast-bang: accelerate to the peak, cruise, decelerate to uEnd.
            const double uPeak =
                std::max(std::min(m.maxSpeedSq[k], (u + uEnd + 2.0 * a * length) / 2.0), std::max(u, uEnd));
            const double va = std::sqrt(u);
            const double vb = std::sqrt(uEnd);
            const double vp = std::sqrt(uPeak);
            const double accelLength = (uPeak - u) / (2.0 * a);
            const double decelLength = (uPeak - uEnd) / (2.0 * a);
            const double cruiseLength = length - accelLength - decelLength;
            if (vp > va)
            {
                phases_.push_back({t, start, va, a, k});
                t += (vp - va) / a;
            }
            if (cruiseLength > 0.0 && vp > 0.0)
            {
                phases_.push_back({t, start + accelLength, vp, 0.0, k});
                t += cruiseLength / vp;
            }
            if (vp > vb)
            {
                phases_.push_back({t, start + length - decelLength, vp, -a, k});
                t += (vp - vb) / a;
            }
            u = uEnd;
        }
    }
    duration_ = t;
    blendedEnd_ = m.geometry.length();
    endPathAbscissa_ = path().length();
}

double PathFollowingTrajectory::buildBraking(double s, double v)
{
    double t = transitionDuration_;
    blendedStart_ = s;
    const double sStop = model_->brake(s, v, t, &phases_);
    duration_ = t;
    blendedEnd_ = sStop;
    endPathAbscissa_ = model_->geometry.toPathAbscissa(sStop);
    return sStop;
}

void PathFollowingTrajectory::finish()
{
    const auto n = static_cast<Eigen::Index>(dimension());
    duration_ = std::max(duration_, transitionDuration_);
    phaseStarts_.clear();
    for (const Phase &p : phases_)
        phaseStarts_.push_back(p.t0);
    endPosition_.resize(n);
    if (!phases_.empty())
    {
        double s, sd, sdd;
        std::size_t piece;
        pathState(duration_, s, sd, sdd, piece, nullptr);
        Eigen::VectorXd dq(n), ddq(n);
        model_->geometry.evaluate(s, piece, endPosition_, dq, ddq);
        // A full profile ends exactly at the path's last waypoint (the integration is off by round-off only).
        if (endPathAbscissa_ >= path().length())
            endPosition_ = path().back();
    }
    else if (transitionDuration_ > 0.0)
    {
        Eigen::VectorXd qd(n), qdd(n);
        evaluateTransition(transitionDuration_, endPosition_, qd, qdd);
    }
    else if (c0_.size() == n)
        endPosition_ = c0_;  // a stop that was already at rest off the path
    else
        endPosition_ = model_->geometry.pointAt(blendedStart_);
}

std::size_t PathFollowingTrajectory::findPhase(double t, SampleHint *hint) const
{
    const std::size_t count = phases_.size();
    std::size_t i = 0;
    bool found = false;
    if (hint && hint->index < count && phaseStarts_[hint->index] <= t)
    {
        // The common case at a fixed rate: the same phase or the next one.
        for (std::size_t k = hint->index; k < std::min(hint->index + 2, count); ++k)
            if (k + 1 == count || t < phaseStarts_[k + 1])
            {
                i = k;
                found = true;
                break;
            }
    }
    if (!found)
    {
        const auto it = std::upper_bound(phaseStarts_.begin(), phaseStarts_.end(), t);
        i = it == phaseStarts_.begin() ? 0 : static_cast<std::size_t>(it - phaseStarts_.begin()) - 1;
    }
    if (hint)
        hint->index = i;
    return i;
}

void PathFollowingTrajectory::pathState(double t, double &s, double &sd, double &sdd, std::size_t &piece,
                                        SampleHint *hint) const
{
    const std::size_t i = findPhase(t, hint);
    const Phase &p = phases_[i];
    const double end = i + 1 < phases_.size() ? phaseStarts_[i + 1] : duration_;
    const double tau = std::clamp(t - p.t0, 0.0, std::max(0.0, end - p.t0));
    s = p.s0 + tau * (p.v0 + 0.5 * p.a * tau);
    sd = std::max(0.0, p.v0 + p.a * tau);
    sdd = p.a;
    piece = p.piece;
}

void PathFollowingTrajectory::evaluateTransition(double t, Eigen::Ref<Eigen::VectorXd> q,
                                                 Eigen::Ref<Eigen::VectorXd> qd, Eigen::Ref<Eigen::VectorXd> qdd) const
{
    q = c0_ + t * (c1_ + t * (c2_ + t * c3_));
    qd = c1_ + t * (2.0 * c2_ + (3.0 * t) * c3_);
    qdd = 2.0 * c2_ + (6.0 * t) * c3_;
}

void PathFollowingTrajectory::sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                                     Eigen::Ref<Eigen::VectorXd> qdd, SampleHint *hint) const
{
    const auto n = static_cast<Eigen::Index>(dimension());
    if (q.size() != n || qd.size() != n || qdd.size() != n)
        throw Exception("trajectory::PathFollowingTrajectory",
                        "sample() outputs must have dimension " + std::to_string(n));
    // Not "t >= duration_", so that a NaN time gives the end state too.
    if (!(t < duration_))
    {
        q = endPosition_;
        qd.setZero();
        qdd.setZero();
        return;
    }
    t = std::max(t, 0.0);
    if (t < transitionDuration_ || phases_.empty())
    {
        evaluateTransition(t, q, qd, qdd);
        return;
    }
    double s, sd, sdd;
    std::size_t piece;
    pathState(t, s, sd, sdd, piece, hint);
    // The path's derivatives land in qd and qdd first, then the chain rule: q' sdd + q'' sd^2, q' sd.
    model_->geometry.evaluate(s, piece, q, qd, qdd);
    qdd = sdd * qd + (sd * sd) * qdd;
    qd *= sd;
}

double PathFollowingTrajectory::blendedAbscissa(double t) const
{
    if (!(t < duration_))
        return blendedEnd_;
    t = std::max(t, 0.0);
    if (t < transitionDuration_ || phases_.empty())
        return model_->geometry.fromPathAbscissa(pathAbscissa(t));
    double s, sd, sdd;
    std::size_t piece;
    pathState(t, s, sd, sdd, piece, nullptr);
    return s;
}

double PathFollowingTrajectory::pathAbscissa(double t) const
{
    if (!(t < duration_))
        return endPathAbscissa_;
    t = std::max(t, 0.0);
    if (t < transitionDuration_ || phases_.empty())
        return transitionDuration_ > 0.0
                   ? transitionPathStart_ + (transitionPathEnd_ - transitionPathStart_) * (t / transitionDuration_)
                   : transitionPathStart_;
    double s, sd, sdd;
    std::size_t piece;
    pathState(t, s, sd, sdd, piece, nullptr);
    return model_->geometry.toPathAbscissa(s);
}

double PathFollowingTrajectory::stoppingAbscissa(double t, double scaling) const
{
    if (!(t < duration_))
        return endPathAbscissa_;
    t = std::max(t, 0.0);
    if (t < transitionDuration_ || phases_.empty())
    {
        // Off the path: a straight braking line along the current velocity (see stoppingTrajectory()).
        const auto n = static_cast<Eigen::Index>(dimension());
        Eigen::VectorXd q(n), qd(n), qdd(n);
        evaluateTransition(t, q, qd, qdd);
        qd *= scaling;
        const double brakeTime = (qd.array().abs() / model_->limits.maxAcceleration.array()).maxCoeff();
        return std::max(pathAbscissa(t), path().project(q + 0.5 * brakeTime * qd).abscissa);
    }
    double s, sd, sdd;
    std::size_t piece;
    pathState(t, s, sd, sdd, piece, nullptr);
    double tStop = 0.0;
    return model_->geometry.toPathAbscissa(model_->brake(s, scaling * sd, tStop, nullptr));
}

TrajectoryPtr PathFollowingTrajectory::stoppingTrajectory(double t, double scaling) const
{
    auto stop = std::make_shared<PathFollowingTrajectory>(model_);
    stop->braking_ = true;
    const auto n = static_cast<Eigen::Index>(dimension());
    if (!(t < duration_))
    {
        // Already at rest at the end.
        stop->c0_ = endPosition_;
        stop->blendedStart_ = stop->blendedEnd_ = blendedEnd_;
        stop->transitionPathStart_ = stop->endPathAbscissa_ = endPathAbscissa_;
        stop->finish();
        return stop;
    }
    t = std::max(t, 0.0);
    if (t < transitionDuration_ || phases_.empty())
    {
        // During the transition the robot is off the path and its velocity is not along it: brake on a straight line
        // along the velocity, all joints together, as hard as the most loaded joint allows (|qdd_j| <= amax_j).
        Eigen::VectorXd q(n), qd(n), qdd(n);
        evaluateTransition(t, q, qd, qdd);
        qd *= scaling;
        const double brakeTime = (qd.array().abs() / model_->limits.maxAcceleration.array()).maxCoeff();
        const Eigen::VectorXd qStop = q + 0.5 * brakeTime * qd;
        stop->setTransition(q, qd, qStop, Eigen::VectorXd::Zero(n), brakeTime);
        stop->transitionPathStart_ = pathAbscissa(t);
        stop->transitionPathEnd_ = std::max(stop->transitionPathStart_, path().project(qStop).abscissa);
        stop->endPathAbscissa_ = stop->transitionPathEnd_;
        stop->blendedStart_ = stop->blendedEnd_ = model_->geometry.fromPathAbscissa(stop->transitionPathEnd_);
        stop->duration_ = brakeTime;
        stop->finish();
        return stop;
    }
    double s, sd, sdd;
    std::size_t piece;
    pathState(t, s, sd, sdd, piece, nullptr);
    stop->buildBraking(s, scaling * sd);
    stop->transitionPathStart_ = model_->geometry.toPathAbscissa(s);
    stop->finish();
    return stop;
}
}  // namespace ompl_replan::trajectory
