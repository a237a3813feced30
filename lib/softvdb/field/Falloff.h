#pragma once
/// @file Falloff.h
/// @brief A key's term f as a function of its gauge coordinates
/// t = (X/a, Y/b, Z/c) (docs/model.md §2), shared by Key (the reference) and
/// KeyEvaluator (the hot loops), so the two agree to the bit. Each operation
/// dispatches to the shape's unit (field/shapes/), where its maths lives.
///
///   sphere          g² = |t|²
///   superellipsoid  g² = ( |t_1|^n + |t_2|^n + |t_3|^n )^(2/n)
///   cylinder        g² = max( ( |t_1|^n + |t_2|^n )^(2/n), t_3² )
///   algebraic       q  = |t_1|^n1 + |t_2|^n2 + |t_3|^n3,  f = max(0, 1 - q)
/// Gauge shapes have f = K(g²) for g < 1. Every f is 0 outside |t_i| ≤ 1.

#include "softvdb/core/Math.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/Powers.h"
#include "softvdb/field/Shape.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

/// A key's term without its position, frame, size, sign or weight.
struct Falloff
{
    Shape shape = Shape::Superellipsoid;
    Kernel kernel{KernelType::Quartic};
    double n = 2.0;       ///< gauge exponent (superellipsoid, cylinder)
    Vec3d exponents{2.0}; ///< (n1, n2, n3), algebraic only

    template <typename F> decltype(auto) dispatch(F&& f) const { return withShape(shape, std::forward<F>(f)); }

    /// Whether the gauge is Euclidean in its round components (all three; the
    /// cylinder's first two), so a line's squared gauge is a quadratic.
    bool round() const
    {
        return dispatch([&](auto unit) { return decltype(unit)::round(*this); });
    }

    /// How many components of t the gauge's norm runs over: the cylinder's
    /// first two, all three otherwise.
    int radialCount() const
    {
        return dispatch([&](auto unit) { return decltype(unit)::kRadialCount; });
    }

    /// R² of a ball |t_radial|₂ ≤ R (over the radialCount() components) that
    /// holds the support. +inf for algebraic keys (no such ball used).
    double supportBallSquared() const
    {
        return dispatch([&](auto unit) { return decltype(unit)::supportBallSquared(*this); });
    }

    /// Whether the gauge is max(norm, |t_3|): the cylinder's flat ends.
    bool axialTerm() const
    {
        return dispatch([&](auto unit) { return decltype(unit)::kAxialTerm; });
    }

    /// g² for the gauge shapes; for algebraic keys the density sum q.
    SOFTVDB_ALWAYS_INLINE double squaredGauge(const Vec3d& t) const
    {
        return dispatch([&](auto unit) SOFTVDB_LAMBDA_INLINE { return decltype(unit)::squaredGauge(*this, t); });
    }

    /// f from squaredGauge(t).
    SOFTVDB_ALWAYS_INLINE double valueFromSquaredGauge(double q) const
    {
        return dispatch([&](auto unit)
                            SOFTVDB_LAMBDA_INLINE { return decltype(unit)::valueFromSquaredGauge(*this, q); });
    }

    /// f at gauge coordinates, in [0, 1]; 0 outside the box |t_i| ≤ 1.
    SOFTVDB_ALWAYS_INLINE double value(const Vec3d& t) const
    {
        if (std::abs(t[0]) > 1.0 || std::abs(t[1]) > 1.0 || std::abs(t[2]) > 1.0) return 0.0;
        return dispatch([&](auto unit) SOFTVDB_LAMBDA_INLINE { return decltype(unit)::value(*this, t); });
    }

    /// f's range where every |t_i| lies in [lo_i, hi_i]; nothing where f is 0
    /// throughout. Interval arithmetic shared by boxes (Key::rangeOver) and
    /// ray segments (KeyEvaluator::segmentBound).
    std::optional<TermInterval> interval(const Vec3d& lo, const Vec3d& hi) const
    {
        return dispatch([&](auto unit) { return decltype(unit)::interval(*this, lo, hi); });
    }

    /// An upper bound on |df/dk| along a line t(k) = t0 + k·dt on which every
    /// |t_i| lies in [lo_i, hi_i] and f's range is `term` = interval(lo, hi).
    /// Infinite only where an exponent < 1 meets its axis plane t_i = 0.
    double slopeBoundAlong(const Vec3d& lo, const Vec3d& hi, const Vec3d& dt, const TermInterval& term) const
    {
        return dispatch([&](auto unit) { return decltype(unit)::slopeBoundAlong(*this, lo, hi, dt, term); });
    }

    /// A signed range [low, high] of df/dk along a line t(k) = t0 + k·dt,
    /// over a window from ta to tb on which every |t_i| lies in [lo_i, hi_i]
    /// and f's range is `term` = interval(lo, hi), for the shapes that are not
    /// round. The chain rule's factors each take their exact range on the
    /// window: sgn(t_i)|t_i|^(e−1) is monotone in t_i (on either side of 0 for
    /// e < 1), so its ends bound it; S^(2/n−1) = r²/S is monotone in S; and
    /// |K'(q)| falls as q rises. Unlike slopeBoundAlong's |df/dk| this tells a
    /// window where f only falls or only rises, which the march then settles
    /// in one step. False where a factor is unbounded: an exponent < 1 on a
    /// window that meets its axis plane, or n > 2 where S can be 0.
    bool signedSlopeAlong(const Vec3d& ta, const Vec3d& tb, const Vec3d& dt, const Vec3d& lo, const TermInterval& term,
                          double& low, double& high) const
    {
        // A gauge shape's |t_i|^(n−1) at both ends, all taken together in
        // vector lanes where they are pows (field/Powers.h).
        double ends[6];
        const int count = radialCount();
        const bool together = (shape == Shape::Superellipsoid || shape == Shape::Cylinder) && powerTakesPow(n - 1.0);
        if (together) {
            double base[6];
            for (int i = 0; i < count; ++i) {
                base[i] = std::abs(ta[i]);
                base[count + i] = std::abs(tb[i]);
            }
            powers(base, 2 * count, n - 1.0, ends);
        }
        // The range of sgn(t_i)|t_i|^(e−1)·dt_i over the window.
        const auto rate = [&](int i, double e, double& rLow, double& rHigh) {
            rLow = rHigh = 0.0;
            if (dt[i] == 0.0) return true;
            if (e < 1.0 && lo[i] == 0.0) return false;
            const bool known = together && e == n;
            const auto signedPower = [&](double t, int end) {
                if (t == 0.0) return 0.0;
                return std::copysign(known ? ends[end * count + i] : power(std::abs(t), e - 1.0), t);
            };
            const double a = signedPower(ta[i], 0) * dt[i], b = signedPower(tb[i], 1) * dt[i];
            rLow = std::min(a, b);
            rHigh = std::max(a, b);
            return std::isfinite(rLow) && std::isfinite(rHigh);
        };
        return dispatch(
            [&](auto unit) { return decltype(unit)::signedSlopeAlong(*this, ta, tb, dt, lo, term, rate, low, high); });
    }

    /// ∂f/∂t_i (unsigned, unweighted; divide by the axes for local
    /// coordinates). Nothing where it is undefined: an exponent < 1 at the
    /// centre of a superellipsoid or cylinder. It may be non-finite on an
    /// axis plane for exponents < 1. On the cylinder's crease (both terms
    /// equal) it is the radial term's; outside the support it is 0.
    std::optional<Vec3d> gradient(const Vec3d& t) const
    {
        return dispatch([&](auto unit) { return decltype(unit)::gradient(*this, t); });
    }

    /// An upper bound on |∇(weight · f)| anywhere for a key of these axes,
    /// in 1 / world units (see Key::gradientBound).
    double gradientBound(const Vec3d& axes, double weight) const
    {
        return dispatch([&](auto unit) { return decltype(unit)::gradientBound(*this, axes, weight); });
    }

    /// The half-extents of a lone key's level set f = level, in (0, 1): the
    /// box its surface fills at that level.
    Vec3d surfaceAxes(const Vec3d& axes, double level) const
    {
        return dispatch([&](auto unit) { return decltype(unit)::surfaceAxes(*this, axes, level); });
    }
};

} // namespace softvdb
