// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The motion laws of the simulated obstacles (internal to the tools layer).
#ifndef OMPL_REPLAN_TOOLS_OBSTACLE_MOTION_
#define OMPL_REPLAN_TOOLS_OBSTACLE_MOTION_

#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <vector>

namespace ompl_replan::tools::detail
{
/** A position as a function of time. Calls come with non-decreasing times (the random walk integrates). */
class Motion
{
public:
    virtual ~Motion() = default;
    virtual Eigen::Vector3d positionAt(double t) = 0;
    /** The velocity of the law at \e t (m/s): its derivative from the right, so at a turn or a start the velocity
        that follows it. Same non-decreasing times as positionAt(). */
    virtual Eigen::Vector3d velocityAt(double t) = 0;
};

/** From \e from to \e to at \e speed from \e startTime on; stops at \e to or bounces. */
class LinearMotion : public Motion
{
public:
    LinearMotion(const Eigen::Vector3d &from, const Eigen::Vector3d &to, double speed, double startTime, bool bounce);
    Eigen::Vector3d positionAt(double t) override;
    Eigen::Vector3d velocityAt(double t) override;

private:
    Eigen::Vector3d from_, to_;
    double speed_, startTime_;
    bool bounce_;
};

/** Along a polyline at \e speed from \e startTime on, waiting \e pauses[i] seconds on reaching point i (the
    first one's wait starts at \e startTime; no pauses: no waits); stops at its end, or loops (closing edge back
    to the first point). */
class WaypointMotion : public Motion
{
public:
    WaypointMotion(std::vector<Eigen::Vector3d> points, double speed, double startTime, bool loop,
                   std::vector<double> pauses = {});
    Eigen::Vector3d positionAt(double t) override;
    Eigen::Vector3d velocityAt(double t) override;

private:
    /** The phase holding time \e t (a wait at a point, or a run between two) and how far into it \e t is (s);
        the end of the last phase for a motion that has ended. */
    std::size_t phaseAt(double t, double &into) const;

    struct Phase
    {
        double start;     // s after startTime_
        double duration;  // s
        Eigen::Vector3d from, to;
    };
    std::vector<Phase> phases_;
    double total_{0.0};
    double speed_, startTime_;
    bool loop_;
};

/** Straight runs at \e speed in a random direction, redrawn at startTime + k x interval (interval 0: never),
    reflected at the walls of \e region (an empty region: no walls). */
class WalkMotion : public Motion
{
public:
    WalkMotion(const Eigen::Vector3d &start, double startTime, double speed, const Eigen::AlignedBox3d &region,
               double interval, std::uint64_t seed);
    Eigen::Vector3d positionAt(double t) override;
    Eigen::Vector3d velocityAt(double t) override;

    /** A direction uniform on the unit sphere. */
    static Eigen::Vector3d randomDirection(std::mt19937_64 &rng);

private:
    void move(double dt);

    Eigen::Vector3d position_;
    Eigen::Vector3d direction_;
    double time_;
    double speed_;
    Eigen::AlignedBox3d region_;
    double interval_;
    double nextChange_;
    std::mt19937_64 rng_;
};

/** A well-mixed 64-bit seed for item \e a, \e b of a world seeded with \e seed (splitmix64). */
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b);
}  // namespace ompl_replan::tools::detail

#endif
