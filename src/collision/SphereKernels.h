// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Internal to the collision layer: the sphere filter's kernels, one table of them per instruction set (scalar,
// the build's baseline, and where the compiler and the CPU allow it AVX2), chosen at run time
// (vectorSphereKernels()). The kernels themselves are in SphereKernelTemplates.h. Not installed.
#ifndef OMPL_REPLAN_COLLISION_SPHERE_KERNELS_
#define OMPL_REPLAN_COLLISION_SPHERE_KERNELS_

#include <cstddef>
#include <vector>

namespace ompl_replan::collision::detail
{
/** Sphere arrays are padded to a multiple of this (a multiple of every lane count: AVX2 has 4 doubles). */
constexpr std::size_t SPHERE_PADDING = 8;
/** Obstacle arrays are padded to a multiple of this (likewise). */
constexpr std::size_t OBSTACLE_PADDING = 4;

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

/** The obstacles of a snapshot as the filter scans them: bounding balls and boxes (structure of arrays, \e count
    a multiple of OBSTACLE_PADDING, the padding touching nothing) and each obstacle's shape. */
struct SceneArrays
{
    SphereArrays balls;
    const double *lo[3];
    const double *hi[3];
    std::size_t count;
    const FilterShape *const *shapes;
};

/** Called with obstacle \e i that a sphere touches; returns whether the scan should stop there. */
using SphereHitCallback = bool (*)(void *context, std::size_t i);

/** The filter's kernels for one instruction set. Sphere ranges [begin, end) are a multiple of \e lanes apart
    (the arrays pad to SPHERE_PADDING); a ball is (x, y, z, radius). */
struct SphereKernelTable
{
    /** "scalar", "sse2" (or the baseline's name elsewhere) or "avx2". */
    const char *name;
    std::size_t lanes;
    /** Spheres [begin, end) of (x, y, z) into (wx, wy, wz) by \e pose: a row-major rotation, then the
        translation. */
    void (*placeSpheres)(const double pose[12], const double *x, const double *y, const double *z, std::size_t begin,
                         std::size_t end, double *wx, double *wy, double *wz);
    /** Does a sphere of [begin, end) touch the ball? */
    bool (*spheresTouchBall)(const SphereArrays &s, std::size_t begin, std::size_t end, const double ball[4]);
    /** Does a sphere of [begin, end) touch the shape? */
    bool (*spheresTouchShape)(const SphereArrays &s, std::size_t begin, std::size_t end, const FilterShape &o);
    /** Does a sphere of [aBegin, aEnd) touch one of [bBegin, bEnd) (only the second range padded)? \e ball holds
        the second range: spheres of the first that miss it are skipped. */
    bool (*spheresTouchSpheres)(const SphereArrays &s, std::size_t aBegin, std::size_t aEnd, std::size_t bBegin,
                                std::size_t bEnd, const double ball[4]);
    /** Calls \e hit for every obstacle of \e scene whose ball and box touch \e ball (which holds the spheres) and
        whose shape a sphere of [begin, end) touches, until \e hit returns true; returns whether it did. */
    bool (*sceneTouches)(const SceneArrays &scene, const SphereArrays &spheres, std::size_t begin, std::size_t end,
                         const double ball[4], SphereHitCallback hit, void *context);
};

/** The scalar kernels (the reference the others must agree with). */
const SphereKernelTable &scalarSphereKernels();
/** The widest kernels this CPU runs (AVX2, else the build's baseline; the scalar ones in a build without xsimd). */
const SphereKernelTable &vectorSphereKernels();
/** Every table this CPU runs, the scalar one first (for the tests). */
std::vector<const SphereKernelTable *> availableSphereKernels();
}  // namespace ompl_replan::collision::detail

#endif
