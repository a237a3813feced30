#pragma once
/// @file RayMarch.h
/// @brief The first crossing of F = M along a ray segment, found from the
/// exact field with steps that provably cannot pass a crossing.
///
/// The field along the ray comes with bounds over any sub-segment [a, b]: an
/// upper bound H on F and a range [D0, D1] of dF/dt (RayField). Over a
/// window ahead of the current point t (where F(t) < M):
///   - H < M, or D1 ≤ 0 (F falls from below M): no crossing; skip the window;
///   - D0 > 0: F rises through the window and crosses M at most once, so the
///     value at its end tells whether, and brackets where;
///   - otherwise F cannot reach M before t + (M - F(t))/D1, and the march
///     steps that far.
/// The window doubles while it is clear and shrinks to twice the last step
/// near the surface, so the bounds stay local and tight: segment tracing
/// (Galin et al. 2020) with a monotonicity test. No step size comes from the
/// user, and no feature however thin is stepped over, with two exceptions at
/// the scale of the smallest step (10⁻³ h in renders): a ray that creeps up
/// to M without crossing takes that step rather than stall, and so does a
/// window where the slope is unbounded (an exponent < 1 at its axis plane).
/// The bracketed crossing is refined by the Illinois variant of regula falsi,
/// with bisection as a fallback should it crawl.

#include "softvdb/core/Defaults.h"
#include "softvdb/core/RootFinding.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

struct MarchSettings
{
    double magic = kDefaultMagic;
    /// Smallest step, world units: where F creeps up to M without crossing
    /// (a grazing ray), steps would shrink without end. Also the step where
    /// the slope bound is infinite (exponents < 1).
    double minStep = 1e-3;
    double tolerance = 1e-6; ///< the crossing is bracketed this tightly, world units
    /// Refine with refineCrossing's closing probes (fewer values a crossing,
    /// the same tolerance, other bits).
    bool closeBrackets = false;
};

/// Whether a caller needs the crossing itself or only to know there is one.
enum class CrossingQuery { First, Any };

/// The first t in [t0, t1] where field.value(t) reaches M, or nothing; for
/// CrossingQuery::Any, some t in [t0, t1] with F(t) ≥ M if there is a
/// crossing. A segment that starts inside (F ≥ M at t0) crosses at t0.
/// `field` has value(t) and bound(a, b) → SegmentBound. A caller that has
/// F(t0) already passes it as `start`.
template <typename Field> std::optional<double> firstCrossing(const Field& field, double t0, double t1,
                                                              const MarchSettings& settings,
                                                              CrossingQuery query = CrossingQuery::First,
                                                              std::optional<double> start = std::nullopt)
{
    const double magic = settings.magic;
    double t = t0;
    double f = start ? *start : field.value(t);
    if (f >= magic) return t;
    double window = t1 - t0;
    bool known = true; // whether f is F(t)
    // Past a window that holds no crossing; F at its end is yet unknown.
    const auto skip = [&](double end) {
        t = end;
        window *= 2.0;
        known = false;
    };
    // F(lo) < M ≤ F(hi): the crossing, or for an Any query just hi.
    const auto crossed = [&](double lo, double fLo, double hi, double fHi) {
        return query == CrossingQuery::Any
            ? hi
            : refineCrossing(field, lo, fLo, hi, fHi, settings.magic, settings.tolerance, settings.closeBrackets);
    };
    while (t < t1) {
        const double end = std::min(t + window, t1);
        const auto bound = field.bound(t, end);
        if (bound.high < magic) {
            skip(end);
            continue;
        }
        if (!known) {
            f = field.value(t);
            known = true;
            if (f >= magic) return t;
        }
        if (bound.slopeHigh <= 0.0) {
            // F falls all through the window, from f < M: no crossing in it.
            skip(end);
            continue;
        }
        if (bound.slopeLow > 0.0) {
            // F rises all through the window: it crosses M at most once, and
            // only if it has by the window's end.
            const double fEnd = field.value(end);
            if (fEnd >= magic) return crossed(t, f, end, fEnd);
            skip(end);
            f = fEnd;
            known = true;
            continue;
        }
        // Climbing from f, F ≤ f + D1·(s - t) with D1 > 0 here.
        const double safe = (magic - f) / bound.slopeHigh;
        if (safe >= end - t) {
            // F ≤ f + D1·(end - t) ≤ M up to the window's end.
            skip(end);
            continue;
        }
        const double step = std::max(safe, settings.minStep);
        const double next = std::min(t + step, t1);
        const double fNext = field.value(next);
        if (fNext >= magic) return crossed(t, f, next, fNext);
        t = next;
        f = fNext;
        window = 2.0 * step;
    }
    return std::nullopt;
}

} // namespace softvdb
