// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
#ifndef OMPL_REPLAN_TRAJECTORY_TIME_PARAMETERIZATION_
#define OMPL_REPLAN_TRAJECTORY_TIME_PARAMETERIZATION_

#include "ompl_replan/detail/EnumNames.h"
#include "ompl_replan/trajectory/Path.h"
#include "ompl_replan/trajectory/Trajectory.h"

#include <ompl/util/ClassForward.h>

#include <string>

namespace ompl_replan::trajectory
{
/** \brief Settings shared by the time parameterizations. */
struct TimeParameterizationOptions
{
    /** Largest distance (in joint units) between a corner waypoint and the path actually followed; 0 stops at every
        corner. Every point of a trajectory that starts on its path stays within this of the polyline. */
    double blendTolerance{0.01};
    /** Share of the acceleration limits the time law leaves unused, in [0, 1), so that a changing speed scaling
        (see Trajectory) still respects the limits: Trajectory::maxScalingRate() is proportional to it. */
    double scalingReserve{0.1};
    /** On a blend, the share of the (remaining) acceleration available to speed up or slow down along the path,
        in (0, 1); the rest holds the robot on the arc. */
    double blendAccelerationShare{0.5};

    /** \brief Throws ompl_replan::Exception on a value out of range. */
    void check() const;
};

OMPL_CLASS_FORWARD(TimeParameterization);

/** \brief Computes time laws for paths under joint velocity and acceleration limits, from an arbitrary current
    state, so that switching from one trajectory to a new one mid-motion is continuous in position and velocity
    (the acceleration may jump, within the limits).

    compute() is called outside the control cycle (it allocates); the trajectories it returns are immutable. The
    interface leaves room for other methods (a time-optimal one, Kunz & Stilman's TOTG) next to the path-following
    one; makeTimeParameterization() builds any of them by type. */
class TimeParameterization
{
public:
    virtual ~TimeParameterization() = default;

    virtual std::string getName() const = 0;

    /** \brief A trajectory along \e path that starts in \e start and ends at rest at the path's last waypoint.
        When the path does not begin at start.position, an edge from there to its first waypoint is prepended (use
        Path::startFrom() to join it where it is closest). start.velocity must be within the limits (up to a relative
        1e-6, beyond which it throws); start.acceleration may be anything (the acceleration may jump). Throws
        ompl_replan::Exception on a dimension mismatch or a non-finite value. */
    virtual TrajectoryPtr compute(const Path &path, const JointState &start) const = 0;

    /** \brief compute() from rest at the path's first waypoint. */
    TrajectoryPtr computeFromRest(const Path &path) const;

    const JointLimits &getLimits() const
    {
        return limits_;
    }
    const TimeParameterizationOptions &getOptions() const
    {
        return options_;
    }

protected:
    /** \brief Checks (and throws on) bad limits or options. */
    TimeParameterization(JointLimits limits, TimeParameterizationOptions options);

    JointLimits limits_;
    TimeParameterizationOptions options_;
};

enum class TimeParameterizationType
{
    /** PathFollowingParameterization: blended path, bang-coast-bang speed along it. */
    PATH_FOLLOWING
};

constexpr const char *toString(TimeParameterizationType type)
{
    constexpr const char *names[] = {"path_following"};
    return ompl_replan::detail::enumName<TimeParameterizationType::PATH_FOLLOWING>(type, names);
}

/** \brief The factory: a time parameterization of the given type. Throws ompl_replan::Exception on bad limits or
    options. */
TimeParameterizationPtr makeTimeParameterization(TimeParameterizationType type, const JointLimits &limits,
                                                 const TimeParameterizationOptions &options = {});
}  // namespace ompl_replan::trajectory

#endif
