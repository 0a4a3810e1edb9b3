// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The sphere filter's kernels for AVX2 (with FMA), in a file of their own compiled for that instruction set
// (src/collision/Sources.cmake). Only vectorSphereKernels() calls them, after asking the CPU; everything defined
// here but the table's accessor has internal linkage (SphereKernelTemplates.h).
#include "SphereKernels.h"

#define OMPL_REPLAN_KERNELS_WITH_XSIMD 1
#include <xsimd/xsimd.hpp>

namespace ompl_replan::collision::detail
{
namespace
{
#include "SphereKernelTemplates.h"

constexpr SphereKernelTable TABLE = makeSphereKernelTable<xsimd::batch<double, xsimd::avx2>>("avx2");
}  // namespace

const SphereKernelTable &avx2SphereKernels()
{
    return TABLE;
}
}  // namespace ompl_replan::collision::detail
