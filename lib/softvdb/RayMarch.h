#pragma once
/// @file RayMarch.h
/// @brief The first crossing of F = M along a ray segment, found from the
/// exact field with steps bounded by a bound on |∇F|.
///
/// With |dF/dt| ≤ L on the segment, F cannot reach M before t + (M - F(t))/L:
/// stepping by that much (sphere tracing on the field) never steps over a
/// crossing, however thin the feature. The bracketed crossing is then refined
/// by bisection to `tolerance`.

#include "softvdb/FieldSampler.h"

#include <optional>

namespace softvdb {

struct MarchSettings
{
    double magic = 0.5;
    /// Smallest step, world units: where F creeps up to M without crossing
    /// (a grazing ray), steps would shrink without end. Also the fixed step
    /// where the gradient bound is infinite (exponents < 1).
    double minStep = 1e-3;
    double tolerance = 1e-6;  ///< bisection ends below this, world units
};

/// The first t in [t0, t1] where F(origin + t·direction) reaches M, or nothing.
/// `gradientBound` bounds |∇F| on the segment (1 / world units; may be +inf).
/// A segment that starts inside (F ≥ M at t0) crosses at t0.
std::optional<double> firstCrossing(const FieldSampler& field, const Vec3d& origin, const Vec3d& direction,
                                    double t0, double t1, double gradientBound, const MarchSettings& settings);

} // namespace softvdb
