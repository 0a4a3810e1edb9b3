// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The AVX2 forward kinematics of ChainKernels.h, compiled for AVX2 and FMA (src/robot/Sources.cmake); only reached
// through vectorChainKernel() after asking the CPU.
#include "ChainKernels.h"

#include <xsimd/xsimd.hpp>

#include <cmath>

namespace ompl_replan::robot::detail
{
namespace
{
using Column = xsimd::batch<double, xsimd::avx2>;
static_assert(Column::size == 4, "one column of a 4 x 4 pose per vector");

/** Above this |angle| the reduction by pi/2 below is not exact: such lanes go to the C library. */
constexpr double SINCOS_REDUCTION_LIMIT = 1e5;

/** sin and cos of four angles to about an ulp, |x| <= SINCOS_REDUCTION_LIMIT: x = j pi/2 + r with |r| <= pi/4,
    then fdlibm's minimax polynomials on r and the quadrant j mod 4. Written here rather than xsimd::sincos, whose
    large-argument reduction is a non-template function that would be compiled for AVX2 into this object (the
    symbol test); joint angles are small. */
void sinCos(const Column x, Column &sine, Column &cosine)
{
    const Column j = xsimd::nearbyint(x * Column(0.63661977236758134308));  // 2 / pi
    // pi/2 in three parts of 33 bits (fdlibm's): j has at most 17 bits here, so each product is exact and the
    // first difference too, with or without fused multiply-adds (an unoptimised build does not fuse them).
    Column r = x - j * Column(1.57079632673412561417e+00);
    r -= j * Column(6.07710050630396597660e-11);
    r -= j * Column(2.02226624871116645580e-21);
    const Column z = r * r;
    // Plain arrays, not initializer lists: those would be instantiated here, for AVX2, without its name (-O0).
    static constexpr double SIN_COEFFICIENTS[] = {1.58969099521155010221e-10, -2.50507602534068634195e-08,
                                                  2.75573137070700676789e-06, -1.98412698298579493134e-04,
                                                  8.33333333332248946124e-03, -1.66666666666666324348e-01};
    static constexpr double COS_COEFFICIENTS[] = {-1.13596475577881948265e-11, 2.08757232129817482790e-09,
                                                  -2.75573143513906633035e-07, 2.48015872894767294178e-05,
                                                  -1.38888888888741095749e-03, 4.16666666666666019037e-02};
    Column ps(SIN_COEFFICIENTS[0]), pc(COS_COEFFICIENTS[0]);
    for (std::size_t k = 1; k < 6; ++k)
    {
        ps = xsimd::fma(ps, z, Column(SIN_COEFFICIENTS[k]));
        pc = xsimd::fma(pc, z, Column(COS_COEFFICIENTS[k]));
    }
    const Column sinR = xsimd::fma(ps * z, r, r);
    const Column cosR = xsimd::fma(pc * z, z, xsimd::fnma(Column(0.5), z, Column(1.0)));
    const Column quadrant = j - Column(4.0) * xsimd::floor(j * Column(0.25));  // 0, 1, 2 or 3
    const auto odd = (quadrant == Column(1.0)) | (quadrant == Column(3.0));
    const Column s = xsimd::select(odd, cosR, sinR), c = xsimd::select(odd, sinR, cosR);
    sine = xsimd::select(quadrant >= Column(2.0), -s, s);
    cosine = xsimd::select((quadrant == Column(1.0)) | (quadrant == Column(2.0)), -c, c);
}

void chainAvx2(const int *steps, const double *origins, const double *axisFrames, std::size_t links,
               const double *angles, std::size_t angleCount, double *poses)
{
    alignas(32) double cosines[MAX_CHAIN_ANGLES], sines[MAX_CHAIN_ANGLES], padded[MAX_CHAIN_ANGLES];
    static_assert(MAX_CHAIN_ANGLES % Column::size == 0, "whole vectors of angles");
    // All slots, not only up to the last vector: a loop of fixed length is vectorized, and measured 10 % faster
    // (BM_ForwardKinematics/1) than one that stops at the last vector.
    for (std::size_t k = 0; k < MAX_CHAIN_ANGLES; ++k)
        padded[k] = k < angleCount ? angles[k] : 0.0;
    for (std::size_t k = 0; k < angleCount; k += Column::size)
    {
        const Column x = Column::load_aligned(padded + k);
        if (xsimd::any(xsimd::abs(x) > Column(SINCOS_REDUCTION_LIMIT)))
        {
            for (std::size_t l = k; l < k + Column::size; ++l)
            {
                cosines[l] = std::cos(padded[l]);
                sines[l] = std::sin(padded[l]);
            }
            continue;
        }
        Column s, c;
        sinCos(x, s, c);
        s.store_aligned(sines + k);
        c.store_aligned(cosines + k);
    }
    for (std::size_t i = 1; i < links; ++i)
    {
        const double *p = poses + 16 * steps[3 * i];
        const double *o = origins + 16 * i;
        const Column p0 = Column::load_unaligned(p), p1 = Column::load_unaligned(p + 4),
                     p2 = Column::load_unaligned(p + 8), p3 = Column::load_unaligned(p + 12);
        // parent * origin, a column at a time; the last row stays 0 0 0 1 since the parent's is.
        const Column a0 = xsimd::fma(p0, Column(o[0]), xsimd::fma(p1, Column(o[1]), p2 * Column(o[2])));
        const Column a1 = xsimd::fma(p0, Column(o[4]), xsimd::fma(p1, Column(o[5]), p2 * Column(o[6])));
        const Column a2 = xsimd::fma(p0, Column(o[8]), xsimd::fma(p1, Column(o[9]), p2 * Column(o[10])));
        const Column a3 =
            xsimd::fma(p0, Column(o[12]), xsimd::fma(p1, Column(o[13]), xsimd::fma(p2, Column(o[14]), p3)));
        double *t = poses + 16 * i;
        if (steps[3 * i + 1] == CHAIN_FIXED)
        {
            a0.store_unaligned(t);
            a1.store_unaligned(t + 4);
            a2.store_unaligned(t + 8);
            a3.store_unaligned(t + 12);
            continue;
        }
        // times Rz(angle): the first two columns mixed.
        const Column c(cosines[steps[3 * i + 2]]), s(sines[steps[3 * i + 2]]);
        const Column b0 = xsimd::fma(c, a0, s * a1), b1 = xsimd::fms(c, a1, s * a0);
        if (steps[3 * i + 1] == CHAIN_ABOUT_Z)
        {
            b0.store_unaligned(t);
            b1.store_unaligned(t + 4);
            a2.store_unaligned(t + 8);
        }
        else
        {
            const double *q = axisFrames + 9 * i;  // then times Q^T
            xsimd::fma(b0, Column(q[0]), xsimd::fma(b1, Column(q[1]), a2 * Column(q[2]))).store_unaligned(t);
            xsimd::fma(b0, Column(q[3]), xsimd::fma(b1, Column(q[4]), a2 * Column(q[5]))).store_unaligned(t + 4);
            xsimd::fma(b0, Column(q[6]), xsimd::fma(b1, Column(q[7]), a2 * Column(q[8]))).store_unaligned(t + 8);
        }
        a3.store_unaligned(t + 12);
    }
}
}  // namespace

ChainKernel avx2ChainKernel()
{
    return &chainAvx2;
}
}  // namespace ompl_replan::robot::detail
