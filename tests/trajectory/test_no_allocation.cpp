// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The control-cycle calls of the trajectory layer (sample, sampleScaled, the abscissa queries, the local
// projection) must not allocate (MallocCounter.h counts malloc).
#include "ompl_replan/trajectory/PathFollowingTrajectory.h"

#include "MallocCounter.h"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace ompl_replan::trajectory;

TEST(NoAllocation, ControlCycleCallsDoNotAllocate)
{
#ifndef OMPL_REPLAN_COUNT_MALLOC
    GTEST_SKIP() << "malloc cannot be counted in this build (sanitizers, or not glibc)";
#else
    JointLimits limits;
    limits.maxVelocity = Eigen::Vector3d(1.0, 1.5, 0.8);
    limits.maxAcceleration = Eigen::Vector3d(2.0, 3.0, 1.5);
    const PathFollowingParameterization tp(limits);
    const Path path(
        {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 0.5, 0), Eigen::Vector3d(2, 2, 1), Eigen::Vector3d(0, 2, 1)});
    // One trajectory with a transition, one without, and a stopping trajectory.
    const TrajectoryPtr moving =
        tp.compute(path, JointState(path.front(), Eigen::Vector3d(0.1, 0.8, -0.3), Eigen::Vector3d::Zero()));
    const TrajectoryPtr rest = tp.computeFromRest(path);
    const TrajectoryPtr stop = rest->stoppingTrajectory(2.0);
    Eigen::VectorXd q(3), qd(3), qdd(3), point(3);

    // The counter does count (the check below can fail).
    void *(*volatile allocate)(std::size_t) = &malloc;
    long before = mallocCount;
    free(allocate(16));
    ASSERT_GT(mallocCount, before);

    before = mallocCount;
    double sink = 0.0;
    for (const TrajectoryPtr &t : {moving, rest, stop})
    {
        SampleHint hint;
        for (double time = -0.01; time < t->duration() + 0.01; time += 1e-3)
        {
            t->sample(time, q, qd, qdd, &hint);
            t->sample(time, q, qd, qdd);
            t->sampleScaled(time, 0.7, -0.1, q, qd, qdd, &hint);
            sink += t->pathAbscissa(time) + q[0];
        }
    }
    // Braking queries on the path (not during a transition, where they project the stop point on the path).
    for (double time = 0.0; time < rest->duration(); time += 1e-2)
        sink += rest->stoppingAbscissa(time) + rest->stoppingDistance(time);
    Projection projection;
    for (double s = 0.0; s < path.length(); s += 1e-3)
    {
        path.pointAt(s, projection.segment, point);
        projection = path.projectFrom(point, projection);
        sink += projection.abscissa;
    }
    EXPECT_EQ(mallocCount - before, 0);
    EXPECT_TRUE(std::isfinite(sink));
#endif
}
