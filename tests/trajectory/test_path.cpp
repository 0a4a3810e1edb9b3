// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// trajectory::Path: construction and bad input, abscissae, segment lookup, global and local projection,
// cost to the end, startFrom().
#include "TestUtils.h"
#include "ompl_replan/Exception.h"
#include "ompl_replan/trajectory/Path.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace ompl_replan;
using namespace ompl_replan::trajectory;
using testing::HasSubstr;

namespace
{
Eigen::VectorXd vec(std::initializer_list<double> values)
{
    Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
    Eigen::Index i = 0;
    for (double x : values)
        v[i++] = x;
    return v;
}

using ompl_replan::test::errorOf;

/** A random polyline of \e count waypoints in [-2, 2]^dim. */
Path randomPath(std::mt19937 &rng, int dim, int count)
{
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    std::vector<Eigen::VectorXd> w;
    for (int i = 0; i < count; ++i)
    {
        Eigen::VectorXd q(dim);
        for (int j = 0; j < dim; ++j)
            q[j] = u(rng);
        w.push_back(q);
    }
    return Path(w);
}

/** An L-shaped path: (0,0) -> (2,0) -> (2,1). */
Path lPath()
{
    return Path({vec({0, 0}), vec({2, 0}), vec({2, 1})});
}
}  // namespace

TEST(Path, RejectsEmptyAndInconsistentInput)
{
    EXPECT_THAT(errorOf([] { Path p(std::vector<Eigen::VectorXd>{}); }), HasSubstr("at least one waypoint"));
    EXPECT_THAT(errorOf([] { Path p({Eigen::VectorXd()}); }), HasSubstr("dimension 0"));
    EXPECT_THAT(errorOf([] { Path p({vec({0, 0}), vec({1, 0, 0})}); }), HasSubstr("waypoint 1 has dimension 3"));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THAT(errorOf([&] { Path p({vec({0, 0}), vec({nan, 0})}); }), HasSubstr("waypoint 1 has a non-finite"));
    EXPECT_THAT(errorOf([&] { Path p({vec({inf, 0})}); }), HasSubstr("waypoint 0 has a non-finite"));

    const Path p = lPath();
    EXPECT_THAT(errorOf([&] { p.project(vec({1, 2, 3})); }), HasSubstr("has dimension 3, the path has 2"));
    EXPECT_THAT(errorOf([&] { p.project(vec({nan, 0})); }), HasSubstr("non-finite"));
    EXPECT_THAT(errorOf([&] { p.startFrom(vec({1})); }), HasSubstr("start configuration has dimension 1"));
    EXPECT_THAT(errorOf([&] { p.projectFrom(vec({0, nan}), Projection()); }), HasSubstr("non-finite"));
}

TEST(Path, RemovesDuplicateWaypoints)
{
    const Path p({vec({0, 0}), vec({0, 1e-10}), vec({1, 0}), vec({1, 0}), vec({1 + 5e-10, 0}), vec({1, 1e-8})});
    ASSERT_EQ(p.waypointCount(), 3u);
    EXPECT_EQ(p.waypoint(0), vec({0, 0}));
    EXPECT_EQ(p.waypoint(1), vec({1, 0}));
    EXPECT_EQ(p.waypoint(2), vec({1, 1e-8}));  // 1e-8 apart is not a duplicate
    EXPECT_NEAR(p.length(), 1.0 + 1e-8, 1e-15);

    // Nothing but duplicates: a single waypoint.
    const Path single({vec({3, 4}), vec({3, 4}), vec({3, 4 + 1e-12})});
    EXPECT_EQ(single.waypointCount(), 1u);
    EXPECT_EQ(single.segmentCount(), 0u);
    EXPECT_EQ(single.length(), 0.0);
}

TEST(Path, LengthAbscissaeAndPoints)
{
    const Path p = lPath();
    EXPECT_EQ(p.dimension(), 2u);
    EXPECT_EQ(p.segmentCount(), 2u);
    EXPECT_DOUBLE_EQ(p.length(), 3.0);
    EXPECT_DOUBLE_EQ(p.abscissa(0), 0.0);
    EXPECT_DOUBLE_EQ(p.abscissa(1), 2.0);
    EXPECT_DOUBLE_EQ(p.abscissa(2), 3.0);
    EXPECT_TRUE(p.pointAt(0.5).isApprox(vec({0.5, 0})));
    EXPECT_TRUE(p.pointAt(2.25).isApprox(vec({2, 0.25})));
    EXPECT_EQ(p.pointAt(-1.0), vec({0, 0}));  // clamped
    EXPECT_EQ(p.pointAt(10.0), vec({2, 1}));
    Eigen::VectorXd out(2);
    p.pointAt(2.5, 0, out);  // a wrong hint still gives the right point
    EXPECT_TRUE(out.isApprox(vec({2, 0.5})));
}

TEST(Path, SegmentAtWithAndWithoutHint)
{
    const Path p = lPath();
    EXPECT_EQ(p.segmentAt(-1.0), 0u);
    EXPECT_EQ(p.segmentAt(0.0), 0u);
    EXPECT_EQ(p.segmentAt(1.999), 0u);
    EXPECT_EQ(p.segmentAt(2.0), 1u);  // a waypoint belongs to the segment it starts
    EXPECT_EQ(p.segmentAt(3.0), 1u);  // except the last one
    EXPECT_EQ(p.segmentAt(99.0), 1u);
    EXPECT_EQ(p.segmentAt(std::numeric_limits<double>::quiet_NaN()), 0u);

    std::mt19937 rng(7);
    const Path r = randomPath(rng, 4, 30);
    std::uniform_real_distribution<double> us(-0.5, r.length() + 0.5);
    std::uniform_int_distribution<std::size_t> uh(0, 40);
    for (int i = 0; i < 500; ++i)
    {
        const double s = us(rng);
        const std::size_t k = r.segmentAt(s);
        EXPECT_EQ(r.segmentAt(s, uh(rng)), k);
        if (s >= 0.0 && s <= r.length())
        {
            EXPECT_LE(r.abscissa(k), s);
            EXPECT_LE(s, r.abscissa(k + 1));
        }
    }
}

TEST(Path, SingleWaypoint)
{
    const Path p({vec({1, 2, 3})});
    EXPECT_EQ(p.length(), 0.0);
    EXPECT_EQ(p.segmentAt(5.0), 0u);
    EXPECT_EQ(p.pointAt(5.0), vec({1, 2, 3}));
    const Projection pr = p.project(vec({1, 2, 5}));
    EXPECT_EQ(pr.abscissa, 0.0);
    EXPECT_DOUBLE_EQ(pr.distance, 2.0);
    EXPECT_DOUBLE_EQ(p.projectFrom(vec({1, 2, 5}), pr).distance, 2.0);
    EXPECT_DOUBLE_EQ(p.costToEnd(vec({1, 2, 5})), 2.0);
    const Path s = p.startFrom(vec({1, 2, 5}));
    ASSERT_EQ(s.waypointCount(), 2u);
    EXPECT_EQ(s.front(), vec({1, 2, 5}));
    EXPECT_EQ(s.back(), vec({1, 2, 3}));
    EXPECT_EQ(p.startFrom(vec({1, 2, 3})).waypointCount(), 1u);
}

TEST(Path, ProjectsPointsOffThePath)
{
    const Path p = lPath();
    Projection pr = p.project(vec({1.0, 0.5}));
    EXPECT_DOUBLE_EQ(pr.abscissa, 1.0);
    EXPECT_EQ(pr.segment, 0u);
    EXPECT_DOUBLE_EQ(pr.distance, 0.5);

    pr = p.project(vec({2.5, 0.75}));
    EXPECT_DOUBLE_EQ(pr.abscissa, 2.75);
    EXPECT_EQ(pr.segment, 1u);
    EXPECT_DOUBLE_EQ(pr.distance, 0.5);

    pr = p.project(vec({3.0, -1.0}));  // nearest to the corner
    EXPECT_DOUBLE_EQ(pr.abscissa, 2.0);
    EXPECT_NEAR(pr.distance, std::sqrt(2.0), 1e-15);

    pr = p.project(vec({-1.0, 0.0}));  // before the start
    EXPECT_EQ(pr.abscissa, 0.0);
    EXPECT_DOUBLE_EQ(pr.distance, 1.0);

    pr = p.project(vec({2.0, 3.0}));  // past the end
    EXPECT_EQ(pr.abscissa, 3.0);
    EXPECT_DOUBLE_EQ(pr.distance, 2.0);
}

TEST(Path, GlobalProjectionMatchesDenseSampling)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-2.5, 2.5);
    for (int trial = 0; trial < 20; ++trial)
    {
        const int dim = 2 + trial % 6;
        const Path p = randomPath(rng, dim, 6);
        Eigen::VectorXd q(dim);
        for (int j = 0; j < dim; ++j)
            q[j] = u(rng);
        const Projection pr = p.project(q);
        EXPECT_NEAR((q - p.pointAt(pr.abscissa)).norm(), pr.distance, 1e-12);
        EXPECT_LE(p.abscissa(pr.segment), pr.abscissa);  // the segment holds the point (either one at a waypoint)
        EXPECT_LE(pr.abscissa, p.abscissa(pr.segment + 1));
        // Dense sampling never finds anything closer.
        const double step = 1e-3;
        double best = std::numeric_limits<double>::infinity();
        for (double s = 0.0; s <= p.length(); s += step)
            best = std::min(best, (q - p.pointAt(s)).norm());
        EXPECT_LE(pr.distance, best + 1e-12);
        EXPECT_GE(pr.distance, best - step);
    }
}

TEST(Path, LocalProjectionTracksAMovingPointMonotonically)
{
    // Many short segments on a wavy curve; a point moves along it with a small lateral noise. The local projection
    // must progress monotonically and stay on the true abscissa.
    std::vector<Eigen::VectorXd> w;
    for (int i = 0; i <= 200; ++i)
        w.push_back(vec({0.05 * i, 0.3 * std::sin(0.1 * i), 0.2 * std::cos(0.07 * i)}));
    const Path p(w);
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 1e-4);
    Projection previous;
    double previousAbscissa = 0.0;
    for (double s = 0.0; s <= p.length(); s += 0.013)
    {
        const Eigen::VectorXd q = p.pointAt(s) + vec({noise(rng), noise(rng), noise(rng)});
        const Projection pr = p.projectFrom(q, previous);
        EXPECT_GE(pr.abscissa, previousAbscissa);
        EXPECT_NEAR(pr.abscissa, s, 1e-3);
        EXPECT_LE(pr.distance, 1e-3);
        previous = pr;
        previousAbscissa = pr.abscissa;
    }
    // A point far ahead (many segments past the window) is caught up with: the window extends while its far end is
    // the best point.
    const Projection ahead = p.projectFrom(p.pointAt(p.length() - 0.01), Projection());
    EXPECT_NEAR(ahead.abscissa, p.length() - 0.01, 1e-9);
}

TEST(Path, LocalProjectionNeverGoesBackUnlessAsked)
{
    // Out along y = 0 and back along y = 0.1.
    const Path p({vec({0, 0}), vec({1, 0}), vec({1, 0.1}), vec({0, 0.1})});
    const Projection onReturn = p.project(vec({0.5, 0.1}));
    ASSERT_NEAR(onReturn.abscissa, 1.6, 1e-12);

    // A point next to the outgoing leg: without a backward window the projection stays on the return leg, ahead of
    // the previous abscissa.
    const Eigen::VectorXd q = vec({0.4, 0.0});
    const Projection forward = p.projectFrom(q, onReturn);
    EXPECT_GE(forward.abscissa, onReturn.abscissa);
    EXPECT_EQ(forward.segment, 2u);
    EXPECT_NEAR(forward.abscissa, 1.7, 1e-12);
    EXPECT_NEAR(forward.distance, 0.1, 1e-12);

    // Asked to look two segments back, it finds the outgoing leg.
    ProjectionWindow window;
    window.segmentsBehind = 2;
    const Projection back = p.projectFrom(q, onReturn, window);
    EXPECT_EQ(back.segment, 0u);
    EXPECT_NEAR(back.abscissa, 0.4, 1e-12);
    EXPECT_NEAR(back.distance, 0.0, 1e-12);

    // Nor behind the previous abscissa on the same segment: with no segment ahead either, the previous point is
    // the best it can do.
    Projection mid;
    mid.abscissa = 0.8;
    ProjectionWindow none;
    none.segmentsAhead = 0;
    const Projection same = p.projectFrom(vec({0.3, 0.0}), mid, none);
    EXPECT_DOUBLE_EQ(same.abscissa, 0.8);
    EXPECT_NEAR(same.distance, 0.5, 1e-12);
    // With the default window it finds the return leg ahead, never the outgoing leg behind.
    const Projection ahead = p.projectFrom(vec({0.3, 0.0}), mid);
    EXPECT_NEAR(ahead.abscissa, 1.8, 1e-12);
}

TEST(Path, LocalProjectionStaysInItsWindow)
{
    // A zigzag whose segment 3 passes through the query point while the window (1 segment ahead) only reaches
    // segment 1, whose best point is inside it, not at the window's end.
    const Path p({vec({0, 0}), vec({1, 0}), vec({1, 1}), vec({3, 1}), vec({3, -2}), vec({4, -2})});
    const Eigen::VectorXd q = vec({3.0, 0.0});
    ProjectionWindow window;
    window.segmentsAhead = 1;
    const Projection local = p.projectFrom(q, Projection(), window);
    EXPECT_LE(local.segment, 1u);
    EXPECT_NEAR(local.distance, 2.0, 1e-12);  // (1, 0), the corner
    const Projection global = p.project(q);
    EXPECT_EQ(global.segment, 3u);
    EXPECT_NEAR(global.distance, 0.0, 1e-12);
}

TEST(Path, CostToEnd)
{
    const Path p = lPath();
    EXPECT_DOUBLE_EQ(p.costToEnd(0.0), 3.0);
    EXPECT_DOUBLE_EQ(p.costToEnd(2.5), 0.5);
    EXPECT_DOUBLE_EQ(p.costToEnd(-4.0), 3.0);
    EXPECT_DOUBLE_EQ(p.costToEnd(7.0), 0.0);
    EXPECT_DOUBLE_EQ(p.costToEnd(vec({1.0, 0.0})), 2.0);
    EXPECT_DOUBLE_EQ(p.costToEnd(vec({1.0, -0.5})), 0.5 + 2.0);
    EXPECT_DOUBLE_EQ(p.costToEnd(vec({2.5, 0.5})), 0.5 + 0.5);
}

TEST(Path, StartFromOnThePath)
{
    const Path p = lPath();
    const Path s = p.startFrom(vec({1.0, 0.0}));
    ASSERT_EQ(s.waypointCount(), 3u);
    EXPECT_EQ(s.waypoint(0), vec({1.0, 0.0}));
    EXPECT_EQ(s.waypoint(1), vec({2.0, 0.0}));
    EXPECT_EQ(s.waypoint(2), vec({2.0, 1.0}));
    EXPECT_DOUBLE_EQ(s.length(), 2.0);

    // At a waypoint: the waypoint is not repeated.
    const Path atCorner = p.startFrom(vec({2.0, 0.0}));
    ASSERT_EQ(atCorner.waypointCount(), 2u);
    EXPECT_DOUBLE_EQ(atCorner.length(), 1.0);
    // At the end: a single waypoint.
    EXPECT_EQ(p.startFrom(vec({2.0, 1.0})).waypointCount(), 1u);
    // At the start: the same path.
    EXPECT_EQ(p.startFrom(vec({0.0, 0.0})).waypoints(), p.waypoints());
}

TEST(Path, StartFromOffThePath)
{
    const Path p = lPath();
    const Path s = p.startFrom(vec({1.5, 0.3}));
    ASSERT_EQ(s.waypointCount(), 4u);
    EXPECT_EQ(s.waypoint(0), vec({1.5, 0.3}));
    EXPECT_TRUE(s.waypoint(1).isApprox(vec({1.5, 0.0})));  // the connecting edge ends at the projection
    EXPECT_EQ(s.waypoint(2), vec({2.0, 0.0}));
    EXPECT_NEAR(s.length(), 0.3 + p.costToEnd(1.5), 1e-12);
    EXPECT_NEAR(s.length(), p.costToEnd(vec({1.5, 0.3})), 1e-12);

    // Before the start (on the extension of the first segment): joined to the first waypoint.
    const Path before = p.startFrom(vec({-1.0, 0.0}));
    ASSERT_EQ(before.waypointCount(), 4u);
    EXPECT_DOUBLE_EQ(before.length(), 4.0);
    // Past the end: joined to the last waypoint.
    const Path after = p.startFrom(vec({2.0, 3.0}));
    ASSERT_EQ(after.waypointCount(), 2u);
    EXPECT_DOUBLE_EQ(after.length(), 2.0);
}

TEST(Path, StartFromWithAGivenProjection)
{
    // The out-and-back path: the robot is on the return leg, next to the outgoing one. With the local projection it
    // keeps its progress; the global one would send it back to the outgoing leg.
    const Path p({vec({0, 0}), vec({1, 0}), vec({1, 0.1}), vec({0, 0.1})});
    Projection previous;
    previous.abscissa = 1.5;
    previous.segment = 2;
    const Eigen::VectorXd q = vec({0.6, 0.04});
    const Projection local = p.projectFrom(q, previous);
    const Path s = p.startFrom(q, local);
    ASSERT_EQ(s.waypointCount(), 3u);
    EXPECT_TRUE(s.waypoint(1).isApprox(vec({0.6, 0.1})));
    EXPECT_EQ(s.back(), vec({0, 0.1}));
    const Path g = p.startFrom(q);
    EXPECT_EQ(g.waypointCount(), 5u);  // back onto the outgoing leg, then the whole rest
}
