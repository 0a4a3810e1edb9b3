// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Internal to the robot layer: forward kinematics of a tree of fixed and turning joints, with AVX2 (one column of a
// pose per vector), in a file of its own compiled for that instruction set (ChainKernelsAvx2.cpp) and chosen at run
// time when the CPU has it. Not installed.
#ifndef OMPL_REPLAN_ROBOT_CHAIN_KERNELS_
#define OMPL_REPLAN_ROBOT_CHAIN_KERNELS_

#include <cstddef>

namespace ompl_replan::robot::detail
{
/** How a chain step's joint moves its link. */
enum ChainStepKind : int
{
    CHAIN_FIXED = 0,
    /** Turns about the joint frame's z axis. */
    CHAIN_ABOUT_Z = 1,
    /** Turns about another axis a: its origin holds the joint origin times a rotation Q whose z axis is a, and
        Rot(a, angle) = Q Rz(angle) Q^T, so the link's pose is that times Rz(angle), then Q^T. */
    CHAIN_ABOUT_AXIS = 2
};

/** Link i (1 <= i < \e links) of a chain: its pose is that of link \e steps[3 i] (an earlier one) times
    \e origins[16 i .. 16 i + 15] (a 4 x 4 column-major rigid transform); a turning joint (\e steps[3 i + 1]) then
    turns it about z by \e angles[steps[3 i + 2]] (of \e angleCount <= MAX_CHAIN_ANGLES) and, for
    CHAIN_ABOUT_AXIS, times the 3 x 3 column-major rotation \e axisFrames[9 i .. 9 i + 8] (Q^T). \e poses holds 16
    column-major values per link, link 0's set on entry (its last row 0 0 0 1). */
using ChainKernel = void (*)(const int *steps, const double *origins, const double *axisFrames, std::size_t links,
                             const double *angles, std::size_t angleCount, double *poses);

/** The AVX2 kernel where this build and the CPU have it (with FMA), else null. */
ChainKernel vectorChainKernel();
/** Angles a ChainKernel takes at most (a model with more turning joints keeps the scalar code). */
constexpr std::size_t MAX_CHAIN_ANGLES = 64;
}  // namespace ompl_replan::robot::detail

#endif
