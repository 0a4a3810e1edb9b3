// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Internal to the collision layer: the sphere filter's kernels, written once over a lane type V (double, or an
// xsimd batch of doubles of one instruction set). Each kernel file (SphereKernels*.cpp) includes this inside an
// unnamed namespace, after <xsimd/xsimd.hpp> when it has one, so that code compiled for AVX2 never
// leaves its file under a name that code for the baseline could be linked to. Not installed; no include guard on
// purpose (one inclusion per kernel file).

// The lane operations, for doubles and for xsimd batches of any instruction set.
inline double vload(const double *p, double)
{
    return *p;
}
inline void vstore(double *p, double v)
{
    *p = v;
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
    return a < 0.0 ? -a : a;
}
inline double vsqrt(double a)
{
    return __builtin_sqrt(a);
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
struct Lanes
{
    static constexpr std::size_t value = 1;
};

#ifdef OMPL_REPLAN_KERNELS_WITH_XSIMD
template <typename A>
xsimd::batch<double, A> vload(const double *p, const xsimd::batch<double, A> &)
{
    return xsimd::batch<double, A>::load_unaligned(p);
}
template <typename A>
void vstore(double *p, const xsimd::batch<double, A> &v)
{
    v.store_unaligned(p);
}
template <typename A>
xsimd::batch<double, A> vmax(const xsimd::batch<double, A> &a, const xsimd::batch<double, A> &b)
{
    return xsimd::max(a, b);
}
template <typename A>
xsimd::batch<double, A> vmin(const xsimd::batch<double, A> &a, const xsimd::batch<double, A> &b)
{
    return xsimd::min(a, b);
}
template <typename A>
xsimd::batch<double, A> vabs(const xsimd::batch<double, A> &a)
{
    return xsimd::abs(a);
}
template <typename A>
xsimd::batch<double, A> vsqrt(const xsimd::batch<double, A> &a)
{
    return xsimd::sqrt(a);
}
template <typename A>
xsimd::batch_bool<double, A> vand(const xsimd::batch_bool<double, A> &a, const xsimd::batch_bool<double, A> &b)
{
    return a & b;
}
template <typename A>
bool vany(const xsimd::batch_bool<double, A> &b)
{
    return xsimd::any(b);
}
template <typename A>
bool vlane(const xsimd::batch_bool<double, A> &b, std::size_t i)
{
    return b.get(i);
}
template <typename A>
struct Lanes<xsimd::batch<double, A>>
{
    static constexpr std::size_t value = xsimd::batch<double, A>::size;
};
#endif

template <typename V>
void placeSpheres(const double pose[12], const double *x, const double *y, const double *z, std::size_t begin,
                  std::size_t end, double *wx, double *wy, double *wz)
{
    constexpr std::size_t N = Lanes<V>::value;
    const V r00(pose[0]), r01(pose[1]), r02(pose[2]), r10(pose[3]), r11(pose[4]), r12(pose[5]), r20(pose[6]),
        r21(pose[7]), r22(pose[8]), tx(pose[9]), ty(pose[10]), tz(pose[11]);
    for (std::size_t i = begin; i < end; i += N)
    {
        const V px = vload(x + i, V()), py = vload(y + i, V()), pz = vload(z + i, V());
        vstore(wx + i, r00 * px + r01 * py + r02 * pz + tx);
        vstore(wy + i, r10 * px + r11 * py + r12 * pz + ty);
        vstore(wz + i, r20 * px + r21 * py + r22 * pz + tz);
    }
}

template <typename V>
bool spheresTouchBall(const SphereArrays &s, std::size_t begin, std::size_t end, const double ball[4])
{
    constexpr std::size_t N = Lanes<V>::value;
    const V cx(ball[0]), cy(ball[1]), cz(ball[2]), radius(ball[3]);
    for (std::size_t i = begin; i < end; i += N)
    {
        const V dx = vload(s.x + i, V()) - cx, dy = vload(s.y + i, V()) - cy, dz = vload(s.z + i, V()) - cz;
        const V reach = vload(s.r + i, V()) + radius;
        if (vany(dx * dx + dy * dy + dz * dz <= reach * reach))
            return true;
    }
    return false;
}

template <typename V>
bool spheresTouchShape(const SphereArrays &s, std::size_t begin, std::size_t end, const FilterShape &o)
{
    constexpr std::size_t N = Lanes<V>::value;
    if (o.kind == FilterShape::SPHERE)
    {
        const double ball[4] = {o.center[0], o.center[1], o.center[2], o.radius};
        return spheresTouchBall<V>(s, begin, end, ball);
    }
    const V cx(o.center[0]), cy(o.center[1]), cz(o.center[2]);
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
            const V t = vmin(vmax(lz, zero - hz), hz);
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

template <typename V>
bool spheresTouchSpheres(const SphereArrays &s, std::size_t aBegin, std::size_t aEnd, std::size_t bBegin,
                         std::size_t bEnd, const double ball[4])
{
    for (std::size_t a = aBegin; a < aEnd; ++a)
    {
        const double bx = s.x[a] - ball[0], by = s.y[a] - ball[1], bz = s.z[a] - ball[2], br = s.r[a] + ball[3];
        if (bx * bx + by * by + bz * bz > br * br)
            continue;
        const double sphere[4] = {s.x[a], s.y[a], s.z[a], s.r[a]};
        if (spheresTouchBall<V>(s, bBegin, bEnd, sphere))
            return true;
    }
    return false;
}

template <typename V>
bool sceneTouches(const SceneArrays &scene, const SphereArrays &spheres, std::size_t begin, std::size_t end,
                  const double ball[4], SphereHitCallback hit, void *context)
{
    constexpr std::size_t N = Lanes<V>::value;
    const V px(ball[0]), py(ball[1]), pz(ball[2]), pr(ball[3]), zero(0.0);
    for (std::size_t i = 0; i < scene.count; i += N)
    {
        const V dx = vload(scene.balls.x + i, V()) - px, dy = vload(scene.balls.y + i, V()) - py,
                dz = vload(scene.balls.z + i, V()) - pz;
        const V reach = vload(scene.balls.r + i, V()) + pr;
        const auto near = dx * dx + dy * dy + dz * dz <= reach * reach;
        if (!vany(near))
            continue;  // most obstacles are far from most elements: the boxes only when a ball is near
        const V gx = vmax(vmax(vload(scene.lo[0] + i, V()) - px, px - vload(scene.hi[0] + i, V())), zero);
        const V gy = vmax(vmax(vload(scene.lo[1] + i, V()) - py, py - vload(scene.hi[1] + i, V())), zero);
        const V gz = vmax(vmax(vload(scene.lo[2] + i, V()) - pz, pz - vload(scene.hi[2] + i, V())), zero);
        const auto touching = vand(near, gx * gx + gy * gy + gz * gz <= pr * pr);
        if (!vany(touching))
            continue;
        for (std::size_t k = 0; k < N; ++k)
            if (vlane(touching, k) && spheresTouchShape<V>(spheres, begin, end, *scene.shapes[i + k]) &&
                hit(context, i + k))
                return true;
    }
    return false;
}

template <typename V>
constexpr SphereKernelTable makeSphereKernelTable(const char *name)
{
    return {name,
            Lanes<V>::value,
            &placeSpheres<V>,
            &spheresTouchBall<V>,
            &spheresTouchShape<V>,
            &spheresTouchSpheres<V>,
            &sceneTouches<V>};
}
