#pragma once
/// @file GaugeShape.h
/// @brief What the gauge shapes (sphere, superellipsoid, cylinder) share:
/// f = K(g²) with g the ℓⁿ norm of the radial components of t (all three, or
/// the cylinder's first two, then max with |t_3|), its interval bounds along
/// rays and boxes, and its lone surface. Each shape derives from it with its
/// own gauge (CRTP: Unit::kRadialCount and Unit::exponent(f)).

#include "softvdb/core/Libm.h"
#include "softvdb/core/Math.h"
#include "softvdb/field/Powers.h"
#include "softvdb/field/ShapeUnit.h"

#include <optional>

namespace softvdb {

template <typename Unit> struct GaugeShape
{
    static constexpr bool kHasKernel = true;
    static constexpr bool kTakesExponents = false;
    /// Whether the gauge is max(norm, |t_3|): the cylinder's flat ends.
    static constexpr bool kAxialTerm = Unit::kRadialCount == 2;

    /// Whether the gauge is Euclidean in its radial components, so a line's
    /// squared gauge is a quadratic.
    template <typename F> static bool round(const F& f) { return Unit::exponent(f) == 2.0; }

    /// power(base[i], p) for i < count: powers() where pow is needed, else
    /// power()'s exact forms in place.
    static void powersOf(const double* base, int count, double p, double* out)
    {
        if (powerTakesPow(p)) return powers(base, count, p, out);
        for (int i = 0; i < count; ++i) out[i] = power(base[i], p);
    }

    /// The gauge's sum Σ|t_i|ⁿ over the radial components, their powers
    /// taken together.
    template <typename F> SOFTVDB_ALWAYS_INLINE static double superellipseSum(const F& f, const Vec3d& t)
    {
        constexpr int count = Unit::kRadialCount;
        double base[count], p[count];
        for (int i = 0; i < count; ++i) base[i] = std::abs(t[i]);
        powersOf(base, count, f.n, p);
        double s = p[0];
        for (int i = 1; i < count; ++i) s += p[i];
        return s;
    }

    /// R² of a ball |t_radial|₂ ≤ R that holds the support: ‖t‖₂ ≤
    /// d^(1/2 - 1/n)·‖t‖ₙ for n > 2 in d dimensions, and ‖t‖₂ ≤ ‖t‖ₙ for n ≤ 2.
    template <typename F> static double supportBallSquared(const F& f)
    {
        const double n = Unit::exponent(f);
        return n <= 2.0 ? 1.0 : libm::pow(double(Unit::kRadialCount), 1.0 - 2.0 / n);
    }

    template <typename F> SOFTVDB_ALWAYS_INLINE static double valueFromSquaredGauge(const F& f, double q)
    {
        return f.kernel.value(q);
    }

    /// The half-extents of the lone key's level set f = level: the axes
    /// scaled by the gauge where K = level.
    template <typename F> static Vec3d surfaceAxes(const F& f, const Vec3d& axes, double level)
    {
        return axes * std::sqrt(f.kernel.inverse(level));
    }

    template <typename F> static std::optional<TermInterval> interval(const F& f, const Vec3d& lo, const Vec3d& hi)
    {
        const double e = Unit::exponent(f);
        constexpr int count = Unit::kRadialCount;
        // The components' powers at both ends, then both roots, each pair
        // of pows taken together in vector lanes where pow is needed.
        double base[2 * count], p[2 * count];
        for (int i = 0; i < count; ++i) {
            base[i] = lo[i];
            base[count + i] = hi[i];
        }
        powersOf(base, 2 * count, e, p);
        double sLow = 0.0, sHigh = 0.0;
        for (int i = 0; i < count; ++i) sLow += p[i];
        for (int i = 0; i < count; ++i) sHigh += p[count + i];
        const double sums[2] = {sLow, sHigh};
        double roots[2];
        powersOf(sums, 2, 1.0 / e, roots);
        const double rLow = roots[0], rHigh = roots[1];
        const double gLow = kAxialTerm ? std::max(rLow, lo[2]) : rLow;
        const double gHigh = kAxialTerm ? std::max(rHigh, hi[2]) : rHigh;
        if (gLow >= 1.0) return std::nullopt;
        return TermInterval{
            f.kernel.value(gHigh * gHigh), f.kernel.value(gLow * gLow), gLow, gHigh, sLow, sHigh, rLow, rHigh};
    }

    /// |∂g/∂t_i| = (|t_i| / g)^(n-1): at most 1 for n ≥ 1; for n < 1 at most
    /// (g / |t_i|)^(1-n), with g < 1 where f ≠ 0, unbounded only on a
    /// segment that meets t_i = 0.
    template <typename F>
    static double slopeBoundAlong(const F& f, const Vec3d& lo, const Vec3d&, const Vec3d& dt, const TermInterval& term)
    {
        const double e = Unit::exponent(f);
        const double gCap = std::min(term.gHigh, 1.0);
        double rate = 0.0;
        for (int i = 0; i < Unit::kRadialCount; ++i) {
            if (dt[i] == 0.0) continue;
            const double factor = e >= 1.0 ? 1.0 : (lo[i] > 0.0 ? power(gCap / lo[i], 1.0 - e) : INFINITY);
            rate += factor * std::abs(dt[i]);
        }
        if (kAxialTerm) rate = std::max(rate, std::abs(dt[2])); // g = |t_3| where it is the larger
        return f.kernel.maxSlope(term.gLow, term.gHigh) * rate;
    }

    /// dq_r/dk = 2 S^(2/n−1) Σ sgn(t_i)|t_i|^(n−1) dt_i over the radial
    /// components, then K'(q) over its range (see Falloff::signedSlopeAlong).
    template <typename F, typename Rate>
    static bool signedSlopeAlong(const F& f, const Vec3d& ta, const Vec3d& tb, const Vec3d& dt, const Vec3d& lo,
                                 const TermInterval& term, const Rate& rate, double& low, double& high)
    {
        const double e = Unit::exponent(f);
        double eLow = 0.0, eHigh = 0.0;
        for (int i = 0; i < Unit::kRadialCount; ++i) {
            double rLow, rHigh;
            if (!rate(i, e, rLow, rHigh)) return false;
            eLow += rLow;
            eHigh += rHigh;
        }
        double pLow = 0.0, pHigh = 0.0; // of S^(2/n−1) = r²/S ≥ 0
        if (e > 2.0) {
            if (!(term.sLow > 0.0)) return false;
            pHigh = term.rLow * term.rLow / term.sLow;
            pLow = term.rHigh * term.rHigh / term.sHigh;
        } else {
            pLow = term.sLow > 0.0 ? term.rLow * term.rLow / term.sLow : 0.0;
            pHigh = term.sHigh > 0.0 ? term.rHigh * term.rHigh / term.sHigh : 0.0;
        }
        double qLow, qHigh;
        productRange(pLow, pHigh, eLow, eHigh, qLow, qHigh);
        qLow *= 2.0;
        qHigh *= 2.0;
        if (kAxialTerm) {
            // g² = max(r², t_z²): a term adds its slope only where it can
            // be the larger one on the window.
            const bool radialActive = term.rHigh >= lo[2];
            const bool axialActive = std::max(std::abs(ta[2]), std::abs(tb[2])) >= term.rLow;
            maxTermSlopeRange(radialActive, axialActive, 2.0 * ta[2] * dt[2], 2.0 * tb[2] * dt[2], qLow, qHigh);
        }
        // K'(q) ∈ [K'(q_min), K'(q_max)] ⊆ (−∞, 0]; 0 beyond q = 1.
        const double kLow = f.kernel.derivative(term.gLow * term.gLow),
                     kHigh = f.kernel.derivative(term.gHigh * term.gHigh);
        productRange(kLow, kHigh, qLow, qHigh, low, high);
        return std::isfinite(low) && std::isfinite(high);
    }

    /// ∂f/∂t_i of f = K(q), q = max((Σ |t_j|^n)^(2/n), t_3² if axial): on the
    /// cylinder's crease it is the radial term's; outside the support 0;
    /// nothing at the centre for n < 1, where ∇g is unbounded.
    template <typename F> static std::optional<Vec3d> superellipseGradient(const F& f, const Vec3d& t)
    {
        const double n = f.n;
        constexpr int count = Unit::kRadialCount;
        Vec3d dT(0.0);
        const double s = superellipseSum(f, t); // gⁿ (radial for the cylinder)
        const double radial = power(s, 2.0 / n);
        const double axial = kAxialTerm ? t[2] * t[2] : 0.0;
        const double q = std::max(radial, axial);
        if (q >= 1.0) return Vec3d(0.0);
        if (q == 0.0) {
            // At the centre ∇q = 2g∇g vanishes for n ≥ 1; for n < 1, ∇g is
            // unbounded there and the limit depends on the direction.
            if (n >= 1.0) return Vec3d(0.0);
            return std::nullopt;
        }
        if (radial >= axial) {
            // ∂q/∂t_i of q = (Σ |t_j|^n)^(2/n).
            if (n == 2.0) {
                for (int i = 0; i < count; ++i) dT[i] = 2.0 * t[i];
            } else {
                const double scale = 2.0 * libm::pow(s, 2.0 / n - 1.0);
                // libm::pow's bits: powers() where it is pow, else pow itself.
                double base[count], p[count];
                for (int i = 0; i < count; ++i) base[i] = std::abs(t[i]);
                if (powerTakesPow(n - 1.0)) {
                    powers(base, count, n - 1.0, p);
                } else {
                    for (int i = 0; i < count; ++i) p[i] = libm::pow(base[i], n - 1.0);
                }
                for (int i = 0; i < count; ++i) dT[i] = scale * p[i] * signOf(t[i]);
            }
        } else {
            dT = Vec3d(0.0, 0.0, 2.0 * t[2]);
        }
        dT *= f.kernel.derivative(q);
        return dT;
    }

    /// The Euclidean length of the gradient of an ℓⁿ norm of `dimensions`
    /// components, which has unit dual norm: at most d^(1/n - 1/2) for n < 2
    /// and 1 for n ≥ 2.
    static double normSlope(double n, double dimensions) { return libm::pow(dimensions, std::max(0.0, 1.0 / n - 0.5)); }
};

} // namespace softvdb
