#pragma once
/// @file Algebraic.h
/// @brief The algebraic density key: f = max(0, 1 - ( |X/a|^n1 + |Y/b|^n2 +
/// |Z/c|^n3 )), no kernel. Sized by `axes`, with three `exponents`; below 1
/// an exponent puts a crease on its axis plane.

#include "softvdb/core/Libm.h"
#include "softvdb/core/Math.h"
#include "softvdb/field/ShapeUnit.h"

#include <optional>

namespace softvdb {

struct AlgebraicShape
{
    static constexpr Shape kShape = Shape::Algebraic;
    static constexpr std::string_view kName = "algebraic";
    static constexpr ShapeSize kSize = ShapeSize::Axes;
    static constexpr bool kTakesN = false;
    static constexpr bool kTakesExponents = true;
    static constexpr bool kHasKernel = false;
    static constexpr KernelType kDefaultKernel = KernelType::Quartic; // unused: no kernel
    static constexpr int kRadialCount = 3;
    static constexpr bool kAxialTerm = false;

    template <typename F> static bool round(const F&) { return false; }
    /// No ball is used for algebraic keys.
    template <typename F> static double supportBallSquared(const F&) { return INFINITY; }

    /// The density sum q = Σ |t_i|^n_i.
    template <typename F> SOFTVDB_ALWAYS_INLINE static double squaredGauge(const F& f, const Vec3d& t)
    {
        return absPower(t[0], f.exponents[0]) + absPower(t[1], f.exponents[1]) + absPower(t[2], f.exponents[2]);
    }
    template <typename F> SOFTVDB_ALWAYS_INLINE static double valueFromSquaredGauge(const F&, double q)
    {
        return q < 1.0 ? 1.0 - q : 0.0;
    }
    template <typename F> SOFTVDB_ALWAYS_INLINE static double value(const F& f, const Vec3d& t)
    {
        return valueFromSquaredGauge(f, squaredGauge(f, t));
    }

    /// Where f = level along each axis: |t_i|^n_i = 1 - level.
    template <typename F> static Vec3d surfaceAxes(const F& f, const Vec3d& axes, double level)
    {
        Vec3d out = axes;
        for (int a = 0; a < 3; ++a) out[a] *= libm::pow(1.0 - level, 1.0 / f.exponents[a]);
        return out;
    }

    template <typename F> static std::optional<TermInterval> interval(const F& f, const Vec3d& lo, const Vec3d& hi)
    {
        const auto sum = [&](const Vec3d& t) {
            return power(t[0], f.exponents[0]) + power(t[1], f.exponents[1]) + power(t[2], f.exponents[2]);
        };
        const double qLow = sum(lo);
        if (qLow >= 1.0) return std::nullopt;
        const double qHigh = sum(hi);
        return TermInterval{std::max(0.0, 1.0 - qHigh), 1.0 - qLow, qLow, qHigh};
    }

    /// |df/dk| ≤ Σ n_i |t_i|^(n_i - 1) |dt_i|, with |t_i| < 1 where f ≠ 0;
    /// for n_i < 1 the power is largest at the least |t_i|, and unbounded
    /// only on a segment that meets t_i = 0.
    template <typename F>
    static double slopeBoundAlong(const F& f, const Vec3d& lo, const Vec3d& hi, const Vec3d& dt, const TermInterval&)
    {
        double bound = 0.0;
        for (int i = 0; i < 3; ++i) {
            if (dt[i] == 0.0) continue;
            const double e = f.exponents[i];
            const double t = e >= 1.0 ? std::min(hi[i], 1.0) : lo[i];
            bound += t > 0.0 || e >= 1.0 ? e * power(t, e - 1.0) * std::abs(dt[i]) : INFINITY;
        }
        return bound;
    }

    /// f = 1 − q inside, dq/dk = Σ n_i sgn(t_i)|t_i|^(n_i−1) dt_i.
    template <typename F, typename Rate>
    static bool signedSlopeAlong(const F& f, const Vec3d&, const Vec3d&, const Vec3d&, const Vec3d&,
                                 const TermInterval& term, const Rate& rate, double& low, double& high)
    {
        double qLow = 0.0, qHigh = 0.0;
        for (int i = 0; i < 3; ++i) {
            double rLow, rHigh;
            if (!rate(i, f.exponents[i], rLow, rHigh)) return false;
            qLow += f.exponents[i] * rLow;
            qHigh += f.exponents[i] * rHigh;
        }
        low = -qHigh;
        high = -qLow;
        if (term.gHigh >= 1.0) { // part of the window lies outside, where f = 0
            low = std::min(low, 0.0);
            high = std::max(high, 0.0);
        }
        return true;
    }

    template <typename F> static std::optional<Vec3d> gradient(const F& f, const Vec3d& t)
    {
        Vec3d dT(0.0);
        double sum = 0.0;
        for (int i = 0; i < 3; ++i) sum += absPower(t[i], f.exponents[i]);
        if (sum >= 1.0) return Vec3d(0.0);
        for (int i = 0; i < 3; ++i) {
            const double e = f.exponents[i];
            dT[i] = e == 2.0 ? -2.0 * t[i] : -e * libm::pow(std::abs(t[i]), e - 1.0) * signOf(t[i]);
        }
        return dT;
    }

    /// |∇(w f)| ≤ w |(n1/a, n2/b, n3/c)| for exponents ≥ 1; unbounded below.
    template <typename F> static double gradientBound(const F& f, const Vec3d& axes, double weight)
    {
        const Vec3d& e = f.exponents;
        if (e[0] < 1.0 || e[1] < 1.0 || e[2] < 1.0) return INFINITY;
        const Vec3d slope(e[0] / axes[0], e[1] / axes[1], e[2] / axes[2]);
        return weight * slope.length();
    }
};

} // namespace softvdb
