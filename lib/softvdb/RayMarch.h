#pragma once
/// @file RayMarch.h
/// @brief The first crossing of F = M along a ray segment, found from the
/// exact field with steps bounded by a bound L on |∇F|.
///
/// With |dF/dt| ≤ L, F cannot reach M before t + (M - F(t))/L: stepping by
/// that much (sphere tracing on the field) never steps over a crossing,
/// however thin the feature. Steps are over-relaxed by ω (Keinert et al.
/// 2014, "Enhanced Sphere Tracing"): a step of ω times the safe distance is
/// kept only when the safe spheres at both ends overlap, so the guarantee
/// stands; otherwise the march falls back to ω = 1. The bracketed crossing
/// is refined by bisection to `tolerance`.

#include "softvdb/Key.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

struct MarchSettings
{
    double magic = 0.5;
    /// Smallest step, world units: where F creeps up to M without crossing
    /// (a grazing ray), steps would shrink without end. Also the fixed step
    /// where the gradient bound is infinite (exponents < 1).
    double minStep = 1e-3;
    double tolerance = 1e-6;   ///< bisection ends below this, world units
    double overRelaxation = 1.6;  ///< ω in [1, 2)
};

/// The first t in [t0, t1] where fieldAlong(t), the field at origin + t·direction
/// of a unit direction, reaches M, or nothing. `gradientBound` bounds |∇F| on
/// the segment (1 / world units; may be +inf). A segment that starts inside
/// (F ≥ M at t0) crosses at t0. `fieldAlong` is any callable double → double.
template<typename FieldAlong>
std::optional<double> firstCrossing(const FieldAlong& at, double t0, double t1, double gradientBound,
                                    const MarchSettings& settings)
{
    const double magic = settings.magic;
    double t = t0;
    double f = at(t);
    if (f >= magic) return t;
    const bool bounded = std::isfinite(gradientBound) && gradientBound > 0.0;
    double omega = bounded ? settings.overRelaxation : 1.0;
    while (t < t1) {
        const double safe = bounded ? std::max((magic - f) / gradientBound, settings.minStep) : settings.minStep;
        double next = std::min(t + omega * safe, t1);
        double fNext = at(next);
        if (omega > 1.0) {
            const double safeNext = fNext < magic ? (magic - fNext) / gradientBound : 0.0;
            if (next - t > safe + safeNext) {
                // The spheres leave a gap that might hide a crossing: retreat
                // to the safe step and stop over-relaxing on this segment.
                omega = 1.0;
                next = std::min(t + safe, t1);
                fNext = at(next);
            }
        }
        if (fNext >= magic) {
            double lo = t, hi = next;  // F(lo) < M ≤ F(hi)
            while (hi - lo > settings.tolerance) {
                const double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi) break;
                (at(mid) >= magic ? hi : lo) = mid;
            }
            return hi;
        }
        t = next;
        f = fNext;
    }
    return std::nullopt;
}

} // namespace softvdb
