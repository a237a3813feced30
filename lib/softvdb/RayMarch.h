#pragma once
/// @file RayMarch.h
/// @brief The first crossing of F = M along a ray segment, found from the
/// exact field with steps that provably cannot pass a crossing.
///
/// The field along the ray comes with bounds over any sub-segment [a, b]: an
/// upper bound H on F and a bound L on |dF/dt| (RayField). Where H < M the
/// whole sub-segment is skipped; otherwise F cannot reach M before
/// t + (M - F(t))/L, and the march steps that far. The bounds are taken over
/// a window ahead that doubles while it is clear and shrinks to twice the
/// last step near the surface, so they stay local and tight: segment tracing
/// (Galin et al. 2020). Neither needs a step size from the user, and no
/// feature however thin is stepped over; a smallest step only keeps a ray
/// that creeps along the surface without crossing from stalling. The
/// bracketed crossing is refined by the Illinois variant of regula falsi,
/// with bisection steps mixed in so it always ends.

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

struct MarchSettings
{
    double magic = 0.5;
    /// Smallest step, world units: where F creeps up to M without crossing
    /// (a grazing ray), steps would shrink without end. Also the step where
    /// the slope bound is infinite (exponents < 1).
    double minStep = 1e-3;
    double tolerance = 1e-6;   ///< the crossing is bracketed this tightly, world units
};

/// Whether a caller needs the crossing itself or only to know there is one.
enum class CrossingQuery { First, Any };

/// The crossing of F = M inside [lo, hi] with F(lo) < M ≤ F(hi), to `tolerance`:
/// the upper end of the final bracket.
template<typename Field>
double refineCrossing(const Field& field, double lo, double fLo, double hi, double fHi, const MarchSettings& settings)
{
    double gLo = fLo - settings.magic, gHi = fHi - settings.magic;  // gLo < 0 ≤ gHi
    int side = 0;
    for (int i = 0; hi - lo > settings.tolerance && i < 200; ++i) {
        double x = i % 4 == 3 ? 0.5 * (lo + hi) : lo - gLo * (hi - lo) / (gHi - gLo);
        if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
        if (!(x > lo && x < hi)) break;  // no double between them
        const double g = field.value(x) - settings.magic;
        if (g >= 0.0) {
            hi = x;
            gHi = g;
            if (side > 0) gLo *= 0.5;  // the same end kept twice: Illinois
            side = 1;
        } else {
            lo = x;
            gLo = g;
            if (side < 0) gHi *= 0.5;
            side = -1;
        }
    }
    return hi;
}

/// The first t in [t0, t1] where field.value(t) reaches M, or nothing; for
/// CrossingQuery::Any, some t in [t0, t1] with F(t) ≥ M if there is a
/// crossing. A segment that starts inside (F ≥ M at t0) crosses at t0.
/// `field` has value(t) and bound(a, b) → SegmentBound {high, slope}.
template<typename Field>
std::optional<double> firstCrossing(const Field& field, double t0, double t1, const MarchSettings& settings,
                                    CrossingQuery query = CrossingQuery::First)
{
    const double magic = settings.magic;
    double t = t0;
    double f = field.value(t);
    if (f >= magic) return t;
    double window = t1 - t0;
    bool known = true;  // whether f is F(t)
    while (t < t1) {
        const double end = std::min(t + window, t1);
        const auto bound = field.bound(t, end);
        if (bound.high < magic) {
            t = end;
            window *= 2.0;
            known = false;
            continue;
        }
        if (!known) {
            f = field.value(t);
            known = true;
            if (f >= magic) return t;
        }
        const double safe = bound.slope > 0.0 ? (magic - f) / bound.slope : INFINITY;
        if (safe >= end - t) {
            // F ≤ f + L·(end - t) ≤ M up to the window's end.
            t = end;
            window *= 2.0;
            known = false;
            continue;
        }
        const double step = std::max(safe, settings.minStep);
        const double next = std::min(t + step, t1);
        const double fNext = field.value(next);
        if (fNext >= magic) {
            if (query == CrossingQuery::Any) return next;
            return refineCrossing(field, t, f, next, fNext, settings);
        }
        t = next;
        f = fNext;
        window = 2.0 * step;
    }
    return std::nullopt;
}

} // namespace softvdb
