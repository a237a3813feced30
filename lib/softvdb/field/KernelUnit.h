#pragma once
/// @file KernelUnit.h
/// @brief What every kernel unit (field/kernels/*.h) is made of: the list of
/// kernels, the constants a kernel derives from its parameter, and how a
/// parameter is described to the scene reader and writer.
///
/// A kernel unit is a struct with
///   kType, kName                     its enumerator and scene-file name
///   kParameter                       the one parameter it takes, if any
///   prepare(c)                       derives c.derived[] from c.parameter
///   value(c, q)                      K(q) for q in [0, 1)
///   derivativeInside(c, q)           dK/dq for q in [0, 1], from inside at 1
///   peakGauge(c)                     where |dK/dg| = |2g K'(g²)| peaks on [0, 1]
///   inverse(c, v)                    q with K(q) = v in closed form, or nothing
/// and must keep the rules every kernel keeps: K(0) = 1, K(1) = 0, K falls
/// monotonically on [0, 1], and |dK/dg| rises from 0 to one peak and falls
/// back to its value at g = 1 (the slope bounds rest on that shape).

#include <string_view>

/// For the dispatch and the evaluations it leads to: they run in the
/// innermost loops (a value per voxel and key), where a call that GCC's
/// inliner declines costs a fifth of the rasteriser's time.
#define SOFTVDB_ALWAYS_INLINE [[gnu::always_inline]] inline
#define SOFTVDB_LAMBDA_INLINE __attribute__((always_inline))

namespace softvdb {

/// Every kernel; a new one is an enumerator here, its unit and a line in
/// withKernel (Kernel.h).
enum class KernelType { Quartic, Wyvill, Hermite, Blinn, CubicSpline };

/// The constants of a kernel: its parameter and what it derives from it.
struct KernelConstants
{
    double parameter = 0.0;
    double derived[3] = {0.0, 0.0, 0.0};
};

/// A kernel's one parameter in scene files (Blinn's blobbiness).
struct KernelParameter
{
    bool present = false;
    std::string_view name;
    double minimum = 0.0, maximum = 0.0;
    double fallback = 0.0; ///< when the scene gives none
};

} // namespace softvdb
