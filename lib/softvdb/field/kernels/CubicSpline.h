#pragma once
/// @file CubicSpline.h
/// @brief The SPH cubic spline (Monaghan 1992) as splashsurf and SPlisHSPlasH
/// use it, scaled to K(0) = 1: with g = √q the distance over the compact
/// support s, W(r) = σ C(2r/s), σ = 8/s³, C(u) = (3/2π)(2/3 − u² + u³/2) for
/// u < 1 and (1/4π)(2 − u)³ for u < 2, so K = π C(2g):
///   K = 1 − 6g² + 6g³   for g < 1/2
///   K = 2 (1 − g)³      for 1/2 ≤ g < 1
/// A key of support s then adds weight · K(g²), and weight = V σ / π gives
/// the SPH sum V W(r) exactly.

#include "softvdb/field/KernelUnit.h"

#include <cmath>
#include <optional>

namespace softvdb {

struct CubicSplineKernel
{
    static constexpr KernelType kType = KernelType::CubicSpline;
    static constexpr std::string_view kName = "cubic_spline";
    static constexpr KernelParameter kParameter{};

    static void prepare(KernelConstants&) {}
    SOFTVDB_ALWAYS_INLINE static double value(const KernelConstants&, double q)
    {
        const double g = std::sqrt(q);
        if (g < 0.5) return 1.0 + q * (6.0 * g - 6.0);
        const double s = 1.0 - g;
        return 2.0 * s * s * s;
    }
    /// value() on several gauges at once (core/Lanes.h's types): the same
    /// operations in the same order, so each lane has value()'s bits.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes valueLanes(const KernelConstants&, Lanes q)
    {
        const Lanes g = sqrt(q);
        const Lanes s = 1.0 - g;
        return select(g < 0.5, 1.0 + q * (6.0 * g - 6.0), 2.0 * s * s * s);
    }
    /// dK/dq = (dK/dg) / 2g: 9g − 6 below g = 1/2, −3(1 − g)²/g above; −6 at q = 0.
    SOFTVDB_ALWAYS_INLINE static double derivativeInside(const KernelConstants&, double q)
    {
        const double g = std::sqrt(q);
        if (g < 0.5) return 9.0 * g - 6.0;
        const double s = 1.0 - g;
        return -3.0 * s * s / g;
    }
    /// derivativeInside() in lanes, with its operations in its order.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes derivativeInsideLanes(const KernelConstants&, Lanes q)
    {
        const Lanes g = sqrt(q);
        const Lanes s = 1.0 - g;
        return select(g < 0.5, 9.0 * g - 6.0, -3.0 * s * s / g);
    }
    /// |dK/dg| = 12g − 18g² below g = 1/2 peaks at g = 1/3 (at 2); above it
    /// 6(1 − g)² falls from 3/2 to 0.
    static double peakGauge(const KernelConstants&) { return 1.0 / 3.0; }
    static std::optional<double> inverse(const KernelConstants&, double) { return std::nullopt; }
};

} // namespace softvdb
