#pragma once
/// @file Falloff.h
/// @brief Each shape's maths, once: a key's term f as a function of its gauge
/// coordinates t = (X/a, Y/b, Z/c) (docs/model.md §2), shared by Key (the
/// reference) and KeyEvaluator (the hot loops), so the two agree to the bit.
///
///   sphere          g² = |t|²
///   superellipsoid  g² = ( |t_1|^n + |t_2|^n + |t_3|^n )^(2/n)
///   cylinder        g² = max( ( |t_1|^n + |t_2|^n )^(2/n), t_3² )
///   algebraic       q  = |t_1|^n1 + |t_2|^n2 + |t_3|^n3,  f = max(0, 1 - q)
/// Gauge shapes have f = K(g²) for g < 1. Every f is 0 outside |t_i| ≤ 1.

#include "softvdb/core/Math.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/Shape.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

/// s^p for s ≥ 0, with the powers the common exponents need (n = 1, 1.5, 2,
/// 2.5 — the larva's rings — 3, 4) kept free of pow(), which costs as much as
/// the rest of a key's value.
inline double power(double s, double p)
{
    if (p == 2.0) return s * s;
    if (p == 1.0) return s;
    if (p == 2.5) return s * s * std::sqrt(s);
    if (p == 0.5) return std::sqrt(s);
    if (p == 4.0) { const double s2 = s * s; return s2 * s2; }
    if (p == 1.5) return s * std::sqrt(s);
    if (p == 3.0) return s * s * s;
    if (p == 0.25) return std::sqrt(std::sqrt(s));
    return std::pow(s, p);
}

/// |x|^e.
inline double absPower(double x, double e) { return power(std::abs(x), e); }

/// The range [low, high] of a·b for a in [aLow, aHigh] and b in [bLow, bHigh].
inline void productRange(double aLow, double aHigh, double bLow, double bHigh, double& low, double& high)
{
    const double p[4] = {aLow * bLow, aLow * bHigh, aHigh * bLow, aHigh * bHigh};
    low = std::min({p[0], p[1], p[2], p[3]});
    high = std::max({p[0], p[1], p[2], p[3]});
}

/// dq/dk's range for g² = max(r², t_z²) over a window: [low, high] holds the
/// radial term's and becomes the union with the axial term's, whose slopes
/// at the window's ends are za and zb, each term counted only where it can
/// be the larger one.
inline void maxTermSlopeRange(bool radialActive, bool axialActive, double za, double zb, double& low, double& high)
{
    if (!radialActive) {
        low = INFINITY;
        high = -INFINITY;
    }
    if (axialActive) {
        low = std::min({low, za, zb});
        high = std::max({high, za, zb});
    }
}

/// f's range (unsigned, unweighted) where every |t_i| lies in [lo_i, hi_i],
/// with the range [gLow, gHigh] of the gauge it came from (for algebraic keys
/// of the density sum): each is monotone in every |t_i|.
struct TermInterval
{
    double fLow, fHigh, gLow, gHigh;
    /// Gauge shapes only: the range of the superellipse sum S = Σ |t_i|ⁿ over
    /// the radial components and of its norm r = S^(1/n) (g but for the
    /// cylinder's axial term).
    double sLow = 0.0, sHigh = 0.0, rLow = 0.0, rHigh = 0.0;
};

/// A key's term without its position, frame, size, sign or weight.
struct Falloff
{
    Shape shape = Shape::Superellipsoid;
    Kernel kernel{KernelType::Quartic};
    double n = 2.0;            ///< gauge exponent (superellipsoid, cylinder)
    Vec3d exponents{2.0};      ///< (n1, n2, n3), algebraic only

    /// Whether the gauge is Euclidean in its round components (all three; the
    /// cylinder's first two), so a line's squared gauge is a quadratic.
    bool round() const
    {
        switch (shape) {
        case Shape::Sphere: return true;
        case Shape::Superellipsoid:
        case Shape::Cylinder: return n == 2.0;
        case Shape::Algebraic: return false;
        }
        return false;
    }

    /// How many components of t the gauge's norm runs over: the cylinder's
    /// first two, all three otherwise.
    int radialCount() const
    {
        switch (shape) {
        case Shape::Cylinder: return 2;
        case Shape::Sphere:
        case Shape::Superellipsoid:
        case Shape::Algebraic: return 3;
        }
        return 3;
    }

    /// R² of a ball |t_radial|₂ ≤ R (over the radialCount() components) that
    /// holds the support: ‖t‖₂ ≤ d^(1/2 - 1/n)·‖t‖ₙ for n > 2 in d dimensions,
    /// and ‖t‖₂ ≤ ‖t‖ₙ for n ≤ 2. +inf for algebraic keys (no such ball used).
    double supportBallSquared() const
    {
        switch (shape) {
        case Shape::Sphere: return 1.0;
        case Shape::Superellipsoid:
        case Shape::Cylinder: return n <= 2.0 ? 1.0 : std::pow(double(radialCount()), 1.0 - 2.0 / n);
        case Shape::Algebraic: return INFINITY;
        }
        return INFINITY;
    }

    /// Whether the gauge is max(norm, |t_3|): the cylinder's flat ends.
    bool axialTerm() const { return radialCount() == 2; }

    /// g² for the gauge shapes; for algebraic keys the density sum q.
    double squaredGauge(const Vec3d& t) const
    {
        switch (shape) {
        case Shape::Sphere: return t.lengthSqr();
        case Shape::Superellipsoid:
            if (n == 2.0) return t.lengthSqr();
            return power(absPower(t[0], n) + absPower(t[1], n) + absPower(t[2], n), 2.0 / n);
        case Shape::Cylinder: {
            const double radial = n == 2.0 ? t[0] * t[0] + t[1] * t[1]
                                           : power(absPower(t[0], n) + absPower(t[1], n), 2.0 / n);
            return std::max(radial, t[2] * t[2]);
        }
        case Shape::Algebraic:
            return absPower(t[0], exponents[0]) + absPower(t[1], exponents[1]) + absPower(t[2], exponents[2]);
        }
        return 0.0;
    }

    /// f from squaredGauge(t).
    double valueFromSquaredGauge(double q) const
    {
        switch (shape) {
        case Shape::Algebraic: return q < 1.0 ? 1.0 - q : 0.0;
        case Shape::Sphere:
        case Shape::Superellipsoid:
        case Shape::Cylinder: return kernel.value(q);
        }
        return 0.0;
    }

    /// f at gauge coordinates, in [0, 1]; 0 outside the box |t_i| ≤ 1.
    double value(const Vec3d& t) const
    {
        if (std::abs(t[0]) > 1.0 || std::abs(t[1]) > 1.0 || std::abs(t[2]) > 1.0) return 0.0;
        switch (shape) {
        case Shape::Superellipsoid:
            if (n != 2.0) {
                // gⁿ first: outside (≥ 1) there is no need for its root.
                const double s = absPower(t[0], n) + absPower(t[1], n) + absPower(t[2], n);
                return s < 1.0 ? kernel.value(power(s, 2.0 / n)) : 0.0;
            }
            break;
        case Shape::Sphere:
        case Shape::Cylinder:
        case Shape::Algebraic: break;
        }
        return valueFromSquaredGauge(squaredGauge(t));
    }

    /// f's range where every |t_i| lies in [lo_i, hi_i]; nothing where f is 0
    /// throughout. Interval arithmetic shared by boxes (Key::rangeOver) and
    /// ray segments (KeyEvaluator::segmentBound).
    std::optional<TermInterval> interval(const Vec3d& lo, const Vec3d& hi) const
    {
        const auto sumOf = [&](const Vec3d& t, int count, double e) {
            double sum = 0.0;
            for (int i = 0; i < count; ++i) sum += power(t[i], e);
            return sum;
        };
        double gLow = 0.0, gHigh = 0.0;
        double sLow = 0.0, sHigh = 0.0, rLow = 0.0, rHigh = 0.0;
        switch (shape) {
        case Shape::Algebraic: {
            const auto sum = [&](const Vec3d& t) {
                return power(t[0], exponents[0]) + power(t[1], exponents[1]) + power(t[2], exponents[2]);
            };
            const double qLow = sum(lo);
            if (qLow >= 1.0) return std::nullopt;
            const double qHigh = sum(hi);
            return TermInterval{std::max(0.0, 1.0 - qHigh), 1.0 - qLow, qLow, qHigh};
        }
        case Shape::Cylinder:
        case Shape::Sphere:
        case Shape::Superellipsoid: {
            const double e = shape == Shape::Sphere ? 2.0 : n;
            sLow = sumOf(lo, radialCount(), e);
            sHigh = sumOf(hi, radialCount(), e);
            rLow = power(sLow, 1.0 / e);
            rHigh = power(sHigh, 1.0 / e);
            gLow = axialTerm() ? std::max(rLow, lo[2]) : rLow;
            gHigh = axialTerm() ? std::max(rHigh, hi[2]) : rHigh;
            break;
        }
        }
        if (gLow >= 1.0) return std::nullopt;
        return TermInterval{kernel.value(gHigh * gHigh), kernel.value(gLow * gLow), gLow, gHigh, sLow, sHigh, rLow, rHigh};
    }

    /// An upper bound on |df/dk| along a line t(k) = t0 + k·dt on which every
    /// |t_i| lies in [lo_i, hi_i] and f's range is `term` = interval(lo, hi).
    /// Infinite only where an exponent < 1 meets its axis plane t_i = 0.
    double slopeBoundAlong(const Vec3d& lo, const Vec3d& hi, const Vec3d& dt, const TermInterval& term) const
    {
        switch (shape) {
        case Shape::Algebraic: {
            // |df/dk| ≤ Σ n_i |t_i|^(n_i - 1) |dt_i|, with |t_i| < 1 where
            // f ≠ 0; for n_i < 1 the power is largest at the least |t_i|,
            // and unbounded only on a segment that meets t_i = 0.
            double bound = 0.0;
            for (int i = 0; i < 3; ++i) {
                if (dt[i] == 0.0) continue;
                const double e = exponents[i];
                const double t = e >= 1.0 ? std::min(hi[i], 1.0) : lo[i];
                bound += t > 0.0 || e >= 1.0 ? e * power(t, e - 1.0) * std::abs(dt[i]) : INFINITY;
            }
            return bound;
        }
        case Shape::Sphere:
        case Shape::Superellipsoid:
        case Shape::Cylinder: {
            // |∂g/∂t_i| = (|t_i| / g)^(n-1): at most 1 for n ≥ 1; for
            // n < 1 at most (g / |t_i|)^(1-n), with g < 1 where f ≠ 0,
            // unbounded only on a segment that meets t_i = 0.
            const double e = shape == Shape::Sphere ? 2.0 : n;
            const double gCap = std::min(term.gHigh, 1.0);
            double rate = 0.0;
            for (int i = 0; i < radialCount(); ++i) {
                if (dt[i] == 0.0) continue;
                const double factor = e >= 1.0 ? 1.0 : (lo[i] > 0.0 ? power(gCap / lo[i], 1.0 - e) : INFINITY);
                rate += factor * std::abs(dt[i]);
            }
            if (axialTerm()) rate = std::max(rate, std::abs(dt[2]));  // g = |t_3| where it is the larger
            return kernel.maxSlope(term.gLow, term.gHigh) * rate;
        }
        }
        return INFINITY;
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
    bool signedSlopeAlong(const Vec3d& ta, const Vec3d& tb, const Vec3d& dt, const Vec3d& lo,
                          const TermInterval& term, double& low, double& high) const
    {
        // The range of sgn(t_i)|t_i|^(e−1)·dt_i over the window.
        const auto rate = [&](int i, double e, double& rLow, double& rHigh) {
            rLow = rHigh = 0.0;
            if (dt[i] == 0.0) return true;
            if (e < 1.0 && lo[i] == 0.0) return false;
            const auto signedPower = [&](double t) { return t == 0.0 ? 0.0 : std::copysign(power(std::abs(t), e - 1.0), t); };
            const double a = signedPower(ta[i]) * dt[i], b = signedPower(tb[i]) * dt[i];
            rLow = std::min(a, b);
            rHigh = std::max(a, b);
            return std::isfinite(rLow) && std::isfinite(rHigh);
        };
        switch (shape) {
        case Shape::Algebraic: {
            // f = 1 − q inside, dq/dk = Σ n_i sgn(t_i)|t_i|^(n_i−1) dt_i.
            double qLow = 0.0, qHigh = 0.0;
            for (int i = 0; i < 3; ++i) {
                double rLow, rHigh;
                if (!rate(i, exponents[i], rLow, rHigh)) return false;
                qLow += exponents[i] * rLow;
                qHigh += exponents[i] * rHigh;
            }
            low = -qHigh;
            high = -qLow;
            if (term.gHigh >= 1.0) {  // part of the window lies outside, where f = 0
                low = std::min(low, 0.0);
                high = std::max(high, 0.0);
            }
            return true;
        }
        case Shape::Sphere:
        case Shape::Superellipsoid:
        case Shape::Cylinder: {
            // dq_r/dk = 2 S^(2/n−1) Σ sgn(t_i)|t_i|^(n−1) dt_i over the radial components.
            const double e = shape == Shape::Sphere ? 2.0 : n;
            double eLow = 0.0, eHigh = 0.0;
            for (int i = 0; i < radialCount(); ++i) {
                double rLow, rHigh;
                if (!rate(i, e, rLow, rHigh)) return false;
                eLow += rLow;
                eHigh += rHigh;
            }
            double pLow = 0.0, pHigh = 0.0;  // of S^(2/n−1) = r²/S ≥ 0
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
            if (axialTerm()) {
                // g² = max(r², t_z²): a term adds its slope only where it can
                // be the larger one on the window.
                const bool radialActive = term.rHigh >= lo[2];
                const bool axialActive = std::max(std::abs(ta[2]), std::abs(tb[2])) >= term.rLow;
                maxTermSlopeRange(radialActive, axialActive, 2.0 * ta[2] * dt[2], 2.0 * tb[2] * dt[2], qLow, qHigh);
            }
            // K'(q) ∈ [K'(q_min), K'(q_max)] ⊆ (−∞, 0]; 0 beyond q = 1.
            const double kLow = kernel.derivative(term.gLow * term.gLow), kHigh = kernel.derivative(term.gHigh * term.gHigh);
            productRange(kLow, kHigh, qLow, qHigh, low, high);
            return std::isfinite(low) && std::isfinite(high);
        }
        }
        return false;
    }

    /// ∂f/∂t_i (unsigned, unweighted; divide by the axes for local
    /// coordinates). Nothing where it is undefined: an exponent < 1 at the
    /// centre of a superellipsoid or cylinder. It may be non-finite on an
    /// axis plane for exponents < 1. On the cylinder's crease (both terms
    /// equal) it is the radial term's; outside the support it is 0.
    std::optional<Vec3d> gradient(const Vec3d& t) const
    {
        Vec3d dT(0.0);
        switch (shape) {
        case Shape::Sphere: {
            const double q = t.lengthSqr();
            if (q >= 1.0) return Vec3d(0.0);
            dT = t * (2.0 * kernel.derivative(q));
            break;
        }
        case Shape::Superellipsoid:
        case Shape::Cylinder: {
            const int count = shape == Shape::Cylinder ? 2 : 3;
            double s = 0.0;  // the superellipse sum gⁿ (radial for the cylinder)
            for (int i = 0; i < count; ++i) s += absPower(t[i], n);
            const double radial = power(s, 2.0 / n);
            const double axial = shape == Shape::Cylinder ? t[2] * t[2] : 0.0;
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
                    const double scale = 2.0 * std::pow(s, 2.0 / n - 1.0);
                    for (int i = 0; i < count; ++i) dT[i] = scale * std::pow(std::abs(t[i]), n - 1.0) * signOf(t[i]);
                }
            } else {
                dT = Vec3d(0.0, 0.0, 2.0 * t[2]);
            }
            dT *= kernel.derivative(q);
            break;
        }
        case Shape::Algebraic: {
            double sum = 0.0;
            for (int i = 0; i < 3; ++i) sum += absPower(t[i], exponents[i]);
            if (sum >= 1.0) return Vec3d(0.0);
            for (int i = 0; i < 3; ++i) {
                const double e = exponents[i];
                dT[i] = e == 2.0 ? -2.0 * t[i] : -e * std::pow(std::abs(t[i]), e - 1.0) * signOf(t[i]);
            }
            break;
        }
        }
        return dT;
    }

private:
    static double signOf(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
};

} // namespace softvdb
