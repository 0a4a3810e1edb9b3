// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TRAJECTORY_PATH_FOLLOWING_TRAJECTORY_
#define OMPL_REPLAN_TRAJECTORY_PATH_FOLLOWING_TRAJECTORY_

#include "ompl_replan/trajectory/BlendedPath.h"
#include "ompl_replan/trajectory/TimeParameterization.h"
#include "ompl_replan/trajectory/Trajectory.h"

#include <memory>
#include <vector>

namespace ompl_replan::trajectory
{
OMPL_CLASS_FORWARD(PathFollowingTrajectory);

/** \brief Path-following time parameterization: the path is blended into a C1 path of lines and circular arcs
    (BlendedPath, within TimeParameterizationOptions::blendTolerance of the polyline) and followed with a speed
    profile sdot(s) that is bang-coast-bang on every piece.

    @par Short description
    On a line of unit direction y the speed is bounded by min_j vmax_j / |y_j| and the path acceleration by
    min_j amax_j / |y_j|. On an arc the joint velocity and acceleration are bounded with the amplitudes
    A_j = sqrt(x_j^2 + y_j^2) of the arc's components: sdot <= vmax_j / A_j and
    sdot^2 <= (1 - share) amax_j r / A_j, with a path acceleration up to share * amax_j / A_j (share =
    blendAccelerationShare), so that |qdd| = |q' sddot + q'' sdot^2| stays within amax. A forward and a backward pass
    over the pieces give the largest feasible speed at every junction; each piece then accelerates, cruises and
    decelerates. Unblended corners (reversals, a zero tolerance) are passed at rest. All accelerations are those
    limits times (1 - scalingReserve), except in a stoppingTrajectory(), which brakes with the whole limits (on an
    arc, with what the centripetal acceleration at the speed it enters it leaves) and allows no scaling change.

    When the start velocity is tangent to the path the profile simply starts at that speed. Otherwise (or when the
    robot is too fast to follow the path) the trajectory begins with a transition: a cubic per joint from the start
    position and velocity to a point of the path at the path's velocity there, so position and velocity are
    continuous. Its duration and merge point are searched (shortest duration first, then the highest merge speed)
    among candidates whose velocity and acceleration are checked in closed form against the limits; merging back
    at the start point at rest is always feasible. The transition leaves the path by about the braking distance of
    the velocity component across the path; transitionDeviation() reports it.

    @par External documentation
    T. Kunz and M. Stilman, "Time-Optimal Trajectory Generation for Path Following with Bounded Acceleration and
    Velocity", Robotics: Science and Systems VIII, 2012, doi:10.15607/RSS.2012.VIII.027 (the circular blends; the
    time-optimal phase-plane integration is left to a future TOTG parameterization). */
class PathFollowingParameterization : public TimeParameterization
{
public:
    explicit PathFollowingParameterization(JointLimits limits, TimeParameterizationOptions options = {});

    std::string getName() const override
    {
        return "PathFollowing";
    }

    TrajectoryPtr compute(const Path &path, const JointState &start) const override;

    /** \brief compute() with the concrete type (for the extra queries of PathFollowingTrajectory). */
    PathFollowingTrajectoryPtr computePathFollowing(const Path &path, const JointState &start) const;
};

/** \brief The trajectory of PathFollowingParameterization: an optional transition (a cubic per joint) followed by
    phases of constant path acceleration along a BlendedPath. Immutable. sample(), sampleScaled(), pathAbscissa() and
    blendedAbscissa() do not allocate; nor do stoppingAbscissa() and stoppingDistance() after the transition (during
    it they project the stopping point onto the path). */
class PathFollowingTrajectory : public Trajectory
{
public:
    /** Shared, immutable data of the trajectories computed on one path (a trajectory and its stopping
        trajectories): the blended path, the limits and the speed bounds. Defined in the source file. */
    struct Model;

    /** \brief A piece of constant path acceleration: s(t) = s0 + v0 (t - t0) + a (t - t0)^2 / 2 on one piece. */
    struct Phase
    {
        double t0{0.0};
        double s0{0.0};
        double v0{0.0};
        double a{0.0};
        std::size_t piece{0};
    };

    /** \brief Use PathFollowingParameterization::compute(); public for std::make_shared. */
    explicit PathFollowingTrajectory(std::shared_ptr<const Model> model);

    double duration() const override
    {
        return duration_;
    }
    std::size_t dimension() const override;
    void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                Eigen::Ref<Eigen::VectorXd> qdd, SampleHint *hint = nullptr) const override;
    double maxScalingRate() const override;
    const Path &path() const override;
    double pathAbscissa(double t) const override;
    using Trajectory::stoppingAbscissa;
    using Trajectory::stoppingTrajectory;
    double stoppingAbscissa(double t, double scaling) const override;
    TrajectoryPtr stoppingTrajectory(double t, double scaling) const override;

    /** \brief The C1 path followed after the transition. */
    const BlendedPath &blendedPath() const;
    /** \brief Arc length along blendedPath() at time \e t (during a transition, the one matching pathAbscissa()). */
    double blendedAbscissa(double t) const;
    /** \brief Duration of the initial transition (0 when the start velocity was tangent to the path). */
    double transitionDuration() const
    {
        return transitionDuration_;
    }
    /** \brief Largest distance between the transition and path() (sampled; 0 without a transition). */
    double transitionDeviation() const
    {
        return transitionDeviation_;
    }
    /** \brief The phases after the transition (their t0 count from the start of the trajectory). */
    const std::vector<Phase> &phases() const
    {
        return phases_;
    }

private:
    friend class PathFollowingParameterization;

    /** Sets the transition cubic from q0, v0 to q1, v1 over T. */
    void setTransition(const Eigen::VectorXd &q0, const Eigen::VectorXd &v0, const Eigen::VectorXd &q1,
                       const Eigen::VectorXd &v1, double T);
    /** Appends the profile from arc length \e s at speed \e v to the end of the path, at rest. */
    void buildProfile(double s, double v);
    /** Appends the braking profile from (s, v) and returns the arc length where it stops. */
    double buildBraking(double s, double v);
    /** Arc length, speed and piece at time t (after the transition). */
    void pathState(double t, double &s, double &sd, double &sdd, std::size_t &piece, SampleHint *hint) const;
    std::size_t findPhase(double t, SampleHint *hint) const;
    void evaluateTransition(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                            Eigen::Ref<Eigen::VectorXd> qdd) const;
    /** Sets duration_ and endPosition_ once the phases are built. */
    void finish();

    std::shared_ptr<const Model> model_;

    double transitionDuration_{0.0};
    double transitionDeviation_{0.0};
    /** Transition cubic coefficients: q(t) = c0 + c1 t + c2 t^2 + c3 t^3. */
    Eigen::VectorXd c0_, c1_, c2_, c3_;
    /** Path abscissas reported at the start and the end of the transition (interpolated in between). */
    double transitionPathStart_{0.0};
    double transitionPathEnd_{0.0};
    /** Blended arc length where the phases start and where the trajectory ends. */
    double blendedStart_{0.0};
    double blendedEnd_{0.0};

    std::vector<Phase> phases_;
    /** phaseStarts_[i] = phases_[i].t0, for binary search. */
    std::vector<double> phaseStarts_;
    double duration_{0.0};
    Eigen::VectorXd endPosition_;
    /** The path abscissa at the end (the path's length, or where a stopping trajectory stops). */
    double endPathAbscissa_{0.0};
    /** A stoppingTrajectory(): it brakes with the whole acceleration limits, so maxScalingRate() is 0. */
    bool braking_{false};
};
}  // namespace ompl_replan::trajectory

#endif
