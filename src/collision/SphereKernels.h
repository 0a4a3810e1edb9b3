// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Internal to the collision layer: the sphere tests of the checker's filter, written once over a lane type V: double
// (the scalar kernels) or an xsimd batch of doubles (the vector kernels, as wide as the build's instruction set:
// SSE2 gives 2 lanes, AVX 4). Not installed.
#ifndef OMPL_REPLAN_COLLISION_SPHERE_KERNELS_
#define OMPL_REPLAN_COLLISION_SPHERE_KERNELS_

#include <algorithm>
#include <cmath>
#include <cstddef>

#if __has_include(<xsimd/xsimd.hpp>) && !defined(OMPL_REPLAN_NO_XSIMD)
#define OMPL_REPLAN_HAVE_XSIMD 1
#include <xsimd/xsimd.hpp>
#endif

namespace ompl_replan::collision::detail
{
/** Sphere arrays are padded to a multiple of this (the widest lane count used). */
constexpr std::size_t SPHERE_PADDING = 8;
/** Obstacle arrays are padded to a multiple of this (a multiple of the lane count: 2 for SSE2, 4 for AVX). */
constexpr std::size_t OBSTACLE_PADDING = 4;

// The lane operations, for doubles and for xsimd batches.
inline double vload(const double *p, double)
{
    return *p;
}
inline double vmax(double a, double b)
{
    return a > b ? a : b;
}
inline double vmin(double a, double b)
{
    return a < b ? a : b;
}
inline double vabs(double a)
{
    return std::abs(a);
}
inline double vsqrt(double a)
{
    return std::sqrt(a);
}
inline bool vand(bool a, bool b)
{
    return a && b;
}
inline bool vany(bool b)
{
    return b;
}
inline bool vlane(bool b, std::size_t)
{
    return b;
}
template <typename V>
constexpr std::size_t lanes()
{
    return 1;
}

#ifdef OMPL_REPLAN_HAVE_XSIMD
using Batch = xsimd::batch<double>;
inline Batch vload(const double *p, Batch)
{
    return Batch::load_unaligned(p);
}
inline Batch vmax(const Batch &a, const Batch &b)
{
    return xsimd::max(a, b);
}
inline Batch vmin(const Batch &a, const Batch &b)
{
    return xsimd::min(a, b);
}
inline Batch vabs(const Batch &a)
{
    return xsimd::abs(a);
}
inline Batch vsqrt(const Batch &a)
{
    return xsimd::sqrt(a);
}
inline xsimd::batch_bool<double> vand(const xsimd::batch_bool<double> &a, const xsimd::batch_bool<double> &b)
{
    return a & b;
}
inline bool vany(const xsimd::batch_bool<double> &b)
{
    return xsimd::any(b);
}
inline bool vlane(const xsimd::batch_bool<double> &b, std::size_t i)
{
    return b.get(i);
}
template <>
constexpr std::size_t lanes<Batch>()
{
    return Batch::size;
}
static_assert(SPHERE_PADDING % Batch::size == 0 && OBSTACLE_PADDING % Batch::size == 0,
              "sphere and obstacle arrays must pad to whole batches");
#endif

/** Sphere centres and radii, structure of arrays. */
struct SphereArrays
{
    const double *x;
    const double *y;
    const double *z;
    const double *r;
};

/** An obstacle as the filter sees it: a sphere, an oriented box (boxes, and the root bounding box of a mesh), a
    cylinder or a capsule, in the world frame. \e axes are the shape's local axes (columns of its rotation); for
    cylinders and capsules \e half[2] is half the length and \e radius the radius; for boxes \e half holds the half
    extents. */
struct FilterShape
{
    enum Kind
    {
        SPHERE,
        BOX,
        CYLINDER,
        CAPSULE
    };
    Kind kind{SPHERE};
    double center[3]{0.0, 0.0, 0.0};
    double axes[3][3]{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};  // axes[k] is local axis k
    double half[3]{0.0, 0.0, 0.0};
    double radius{0.0};
};

/** Does any sphere of [begin, end) (a multiple of the lane count apart) touch the ball of centre (cx, cy, cz) and
    radius \e radius? */
template <typename V>
bool spheresTouchBall(const SphereArrays &s, std::size_t begin, std::size_t end, const V &cx, const V &cy, const V &cz,
                      const V &radius)
{
    constexpr std::size_t N = lanes<V>();
    for (std::size_t i = begin; i < end; i += N)
    {
        const V dx = vload(s.x + i, V()) - cx, dy = vload(s.y + i, V()) - cy, dz = vload(s.z + i, V()) - cz;
        const V reach = vload(s.r + i, V()) + radius;
        if (vany(dx * dx + dy * dy + dz * dz <= reach * reach))
            return true;
    }
    return false;
}

/** Does any sphere of [begin, end) (a multiple of the lane count apart) touch the shape? */
template <typename V>
bool spheresTouchShape(const SphereArrays &s, std::size_t begin, std::size_t end, const FilterShape &o)
{
    constexpr std::size_t N = lanes<V>();
    const V cx(o.center[0]), cy(o.center[1]), cz(o.center[2]);
    if (o.kind == FilterShape::SPHERE)
        return spheresTouchBall(s, begin, end, cx, cy, cz, V(o.radius));
    const V ax0(o.axes[0][0]), ax1(o.axes[0][1]), ax2(o.axes[0][2]);
    const V ay0(o.axes[1][0]), ay1(o.axes[1][1]), ay2(o.axes[1][2]);
    const V az0(o.axes[2][0]), az1(o.axes[2][1]), az2(o.axes[2][2]);
    const V hx(o.half[0]), hy(o.half[1]), hz(o.half[2]), R(o.radius), zero(0.0);
    for (std::size_t i = begin; i < end; i += N)
    {
        const V dx = vload(s.x + i, V()) - cx, dy = vload(s.y + i, V()) - cy, dz = vload(s.z + i, V()) - cz;
        const V r = vload(s.r + i, V());
        const V lz = az0 * dx + az1 * dy + az2 * dz;
        if (o.kind == FilterShape::CAPSULE)
        {
            const V t = vmin(vmax(lz, V(0.0) - hz), hz);
            const V ex = dx - t * az0, ey = dy - t * az1, ez = dz - t * az2;
            const V reach = r + R;
            if (vany(ex * ex + ey * ey + ez * ez <= reach * reach))
                return true;
            continue;
        }
        const V lx = ax0 * dx + ax1 * dy + ax2 * dz;
        const V ly = ay0 * dx + ay1 * dy + ay2 * dz;
        const V gz = vmax(vabs(lz) - hz, zero);
        if (o.kind == FilterShape::BOX)
        {
            const V gx = vmax(vabs(lx) - hx, zero), gy = vmax(vabs(ly) - hy, zero);
            if (vany(gx * gx + gy * gy + gz * gz <= r * r))
                return true;
        }
        else  // CYLINDER
        {
            const V gr = vmax(vsqrt(lx * lx + ly * ly) - R, zero);
            if (vany(gr * gr + gz * gz <= r * r))
                return true;
        }
    }
    return false;
}

/** Does any sphere of [aBegin, aEnd) touch any sphere of [bBegin, bEnd) (the second range a multiple of the lane
    count long)? \e ball (x, y, z, radius) holds the second range's spheres: a sphere of the first that misses it is
    skipped. */
template <typename V>
bool spheresTouchSpheres(const SphereArrays &s, std::size_t aBegin, std::size_t aEnd, std::size_t bBegin,
                         std::size_t bEnd, const double ball[4])
{
    for (std::size_t a = aBegin; a < aEnd; ++a)
    {
        const double bx = s.x[a] - ball[0], by = s.y[a] - ball[1], bz = s.z[a] - ball[2], br = s.r[a] + ball[3];
        if (bx * bx + by * by + bz * bz > br * br)
            continue;
        if (spheresTouchBall(s, bBegin, bEnd, V(s.x[a]), V(s.y[a]), V(s.z[a]), V(s.r[a])))
            return true;
    }
    return false;
}

/** Calls \e hit(i) for each ball i of [0, count) (count a multiple of the lane count) that touches the ball
    (x, y, z, r) and whose box [lo, hi] it touches too; stops when \e hit returns true, and returns whether it did. */
template <typename V, typename Hit>
bool ballAgainstBalls(const SphereArrays &balls, const double *const lo[3], const double *const hi[3],
                      std::size_t count, double x, double y, double z, double r, Hit hit)
{
    constexpr std::size_t N = lanes<V>();
    const V px(x), py(y), pz(z), pr(r), zero(0.0);
    for (std::size_t i = 0; i < count; i += N)
    {
        const V dx = vload(balls.x + i, V()) - px, dy = vload(balls.y + i, V()) - py, dz = vload(balls.z + i, V()) - pz;
        const V reach = vload(balls.r + i, V()) + pr;
        const V gx = vmax(vmax(vload(lo[0] + i, V()) - px, px - vload(hi[0] + i, V())), zero);
        const V gy = vmax(vmax(vload(lo[1] + i, V()) - py, py - vload(hi[1] + i, V())), zero);
        const V gz = vmax(vmax(vload(lo[2] + i, V()) - pz, pz - vload(hi[2] + i, V())), zero);
        const auto touching =
            vand(dx * dx + dy * dy + dz * dz <= reach * reach, gx * gx + gy * gy + gz * gz <= pr * pr);
        if (!vany(touching))
            continue;
        for (std::size_t k = 0; k < N; ++k)
            if (vlane(touching, k) && hit(i + k))
                return true;
    }
    return false;
}
}  // namespace ompl_replan::collision::detail

#endif
