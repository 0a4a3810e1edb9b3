// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The scalar kernels, those of the build's baseline instruction set (xsimd's default architecture: SSE2 on
// x86-64 without -march), and the run-time choice among them and the AVX2 ones of SphereKernelsAvx2.cpp.
#include "SphereKernels.h"

#if __has_include(<xsimd/xsimd.hpp>) && !defined(OMPL_REPLAN_NO_XSIMD)
#define OMPL_REPLAN_KERNELS_WITH_XSIMD 1
#include <xsimd/xsimd.hpp>
#endif

namespace ompl_replan::collision::detail
{
#ifdef OMPL_REPLAN_KERNELS_AVX2
const SphereKernelTable &avx2SphereKernels();
#endif

namespace
{
#include "SphereKernelTemplates.h"

constexpr SphereKernelTable SCALAR = makeSphereKernelTable<double>("scalar");
#ifdef OMPL_REPLAN_KERNELS_WITH_XSIMD
constexpr SphereKernelTable BASELINE = makeSphereKernelTable<xsimd::batch<double>>(xsimd::default_arch::name());
#endif
}  // namespace

const SphereKernelTable &scalarSphereKernels()
{
    return SCALAR;
}

std::vector<const SphereKernelTable *> availableSphereKernels()
{
    std::vector<const SphereKernelTable *> tables{&SCALAR};
#ifdef OMPL_REPLAN_KERNELS_WITH_XSIMD
    tables.push_back(&BASELINE);
#endif
    // __builtin_cpu_supports also asks whether the operating system saves the wider registers.
#ifdef OMPL_REPLAN_KERNELS_AVX2
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
        tables.push_back(&avx2SphereKernels());
#endif
    return tables;
}

const SphereKernelTable &vectorSphereKernels()
{
    static const SphereKernelTable *const widest = availableSphereKernels().back();
    return *widest;
}
}  // namespace ompl_replan::collision::detail
