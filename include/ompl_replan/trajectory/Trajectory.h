// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TRAJECTORY_TRAJECTORY_
#define OMPL_REPLAN_TRAJECTORY_TRAJECTORY_

#include "ompl_replan/trajectory/Path.h"

#include <ompl/util/ClassForward.h>

#include <Eigen/Core>

#include <cstddef>
#include <memory>

namespace ompl_replan::trajectory
{
/** \brief Per-joint limits of a time law: |qd_j| <= maxVelocity[j], |qdd_j| <= maxAcceleration[j]. */
struct JointLimits
{
    Eigen::VectorXd maxVelocity;
    Eigen::VectorXd maxAcceleration;

    std::size_t dimension() const
    {
        return static_cast<std::size_t>(maxVelocity.size());
    }
    /** \brief Throws ompl_replan::Exception unless both vectors have the same non-zero size and hold finite positive
        values. */
    void check() const;
};

/** \brief Position, velocity and acceleration of the joints. */
struct JointState
{
    Eigen::VectorXd position;
    Eigen::VectorXd velocity;
    Eigen::VectorXd acceleration;

    JointState() = default;
    /** \brief Zero position, velocity and acceleration of dimension \e n. */
    explicit JointState(std::size_t n);
    JointState(Eigen::VectorXd q, Eigen::VectorXd qd, Eigen::VectorXd qdd);
    /** \brief At rest at \e q. */
    static JointState atRest(const Eigen::VectorXd &q);
};

/** \brief Where the previous sample() call found its time interval; passing the same hint on the next call with a
    nearby time makes the lookup O(1). One hint per caller: the trajectory itself keeps no mutable state. */
struct SampleHint
{
    std::size_t index{0};
};

OMPL_CLASS_FORWARD(Trajectory);
using TrajectoryConstPtr = std::shared_ptr<const Trajectory>;

/** \brief A time law q(t) for t in [0, duration()], built by a TimeParameterization from a Path and the robot's
    state.

    sample() clamps t to [0, duration()]: before 0 it gives the start state, after the end the end position with zero
    velocity and acceleration. Trajectories are immutable, so const use (sampling included) is thread-safe.

    Speed scaling: a caller that slows the motion down by a factor scaling(t) in [0, 1] advances a scaled time
    tau += scaling * dt and samples at tau. The velocity and acceleration it must command are then
    scaling * qd(tau) and scaling^2 * qdd(tau) + d(scaling)/dt * qd(tau), which sampleScaled() computes. They stay
    within the limits as long as |d(scaling)/dt| <= maxScalingRate(). */
class Trajectory
{
public:
    virtual ~Trajectory() = default;

    /** \brief Duration in seconds (0 when the start state is already at rest at the end). */
    virtual double duration() const = 0;
    virtual std::size_t dimension() const = 0;

    /** \brief Position \e q, velocity \e qd and acceleration \e qdd at time \e t (clamped). The outputs must have
        dimension() entries (a size mismatch throws ompl_replan::Exception: a programming error). Does not
        allocate; O(log n), or O(1) with a \e hint kept from the previous call. */
    virtual void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                        Eigen::Ref<Eigen::VectorXd> qdd, SampleHint *hint = nullptr) const = 0;

    /** \brief The command at scaled time \e tau for a speed scaling \e scaling changing at \e scalingRate per second
        (see the class documentation). */
    void sampleScaled(double tau, double scaling, double scalingRate, Eigen::Ref<Eigen::VectorXd> q,
                      Eigen::Ref<Eigen::VectorXd> qd, Eigen::Ref<Eigen::VectorXd> qdd,
                      SampleHint *hint = nullptr) const;

    /** \brief sample() into a new JointState (allocates; for tests and tools). */
    JointState stateAt(double t) const;

    /** \brief The largest |d(scaling)/dt| for which sampleScaled() stays within the limits. */
    virtual double maxScalingRate() const = 0;

    /** \brief The path the trajectory follows (the path given to the TimeParameterization, with the start
        configuration prepended if it did not start there). */
    virtual const Path &path() const = 0;

    /** \brief Abscissa on path() of the trajectory's position at time \e t. Exact on the path; where the trajectory
        is off it (an initial transition, a blend) it is the abscissa of the part of the path being followed. */
    virtual double pathAbscissa(double t) const = 0;

    /** \brief Abscissa on path() where the motion comes to rest if it brakes as hard as the limits allow from the
        state at time \e t as commanded under the speed scaling \e scaling (velocity scaling x qd(t); the end of
        stoppingTrajectory(t, scaling)). */
    virtual double stoppingAbscissa(double t, double scaling) const = 0;
    double stoppingAbscissa(double t) const
    {
        return stoppingAbscissa(t, 1.0);
    }

    /** \brief stoppingAbscissa(t) - pathAbscissa(t): how much of the path braking at \e t still covers. */
    double stoppingDistance(double t) const;

    /** \brief A trajectory that starts from the state at time \e t as commanded under the speed scaling \e scaling
        (same position, velocity scaling x qd(t)) and decelerates along the path with the whole limits until it
        stops. It is meant to be followed at scaling 1: under a scaling s it would decelerate with s^2 times the
        limits only. Allocates: build it outside the control cycle. */
    virtual TrajectoryPtr stoppingTrajectory(double t, double scaling) const = 0;
    TrajectoryPtr stoppingTrajectory(double t) const
    {
        return stoppingTrajectory(t, 1.0);
    }
};
}  // namespace ompl_replan::trajectory

#endif
