// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The AVX2 forward kinematics of ChainKernels.h, compiled for AVX2 and FMA (src/robot/Sources.cmake); only reached
// through vectorChainKernel() after asking the CPU.
#include "ChainKernels.h"

#include <xsimd/xsimd.hpp>

namespace ompl_replan::robot::detail
{
namespace
{
using Column = xsimd::batch<double, xsimd::avx2>;
static_assert(Column::size == 4, "one column of a 4 x 4 pose per vector");

void chainAvx2(const int *steps, const double *origins, const double *axisFrames, std::size_t links,
               const double *cosines, const double *sines, double *poses)
{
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
