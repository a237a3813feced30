#pragma once
/// @file Hermite.h
/// @brief K = 2g³ - 3g² + 1 with g = √q: the seed thesis's cubic.

#include "softvdb/field/KernelUnit.h"

#include <cmath>
#include <optional>

namespace softvdb {

struct HermiteKernel
{
    static constexpr KernelType kType = KernelType::Hermite;
    static constexpr std::string_view kName = "hermite";
    static constexpr KernelParameter kParameter{};

    static void prepare(KernelConstants&) {}
    SOFTVDB_ALWAYS_INLINE static double value(const KernelConstants&, double q)
    {
        const double g = std::sqrt(q);
        return 1.0 + g * g * (2.0 * g - 3.0);
    }
    /// dK/dq = 3(√q - 1): finite at q = 0.
    /// value() on several gauges at once (core/Lanes.h's types): the same
    /// operations in the same order, so each lane has value()'s bits.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes valueLanes(const KernelConstants&, Lanes q)
    {
        const Lanes g = sqrt(q);
        return 1.0 + g * g * (2.0 * g - 3.0);
    }
    SOFTVDB_ALWAYS_INLINE static double derivativeInside(const KernelConstants&, double q)
    {
        return 3.0 * (std::sqrt(q) - 1.0);
    }
    /// derivativeInside() in lanes, with its operations in its order.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes derivativeInsideLanes(const KernelConstants&, Lanes q)
    {
        return 3.0 * (sqrt(q) - 1.0);
    }
    /// |dK/dg| = 6g - 6g² peaks at g = 1/2.
    static double peakGauge(const KernelConstants&) { return 0.5; }
    static std::optional<double> inverse(const KernelConstants&, double) { return std::nullopt; }
};

} // namespace softvdb
