// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The run-time choice of the forward kinematics' vector kernel (ChainKernels.h), compiled for the baseline.
#include "ChainKernels.h"

namespace ompl_replan::robot::detail
{
#ifdef OMPL_REPLAN_FK_AVX2
ChainKernel avx2ChainKernel();
#endif

ChainKernel vectorChainKernel()
{
#ifdef OMPL_REPLAN_FK_AVX2
    // __builtin_cpu_supports also asks whether the operating system saves the wider registers.
    static const ChainKernel kernel =
        __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? avx2ChainKernel() : nullptr;
    return kernel;
#else
    return nullptr;
#endif
}
}  // namespace ompl_replan::robot::detail
