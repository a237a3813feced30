#pragma once
/// @file Quartic.h
/// @brief K = (1 - q)², POV-Ray's blob field.

#include "softvdb/field/KernelUnit.h"

#include <cmath>
#include <optional>

namespace softvdb {

struct QuarticKernel
{
    static constexpr KernelType kType = KernelType::Quartic;
    static constexpr std::string_view kName = "quartic";
    static constexpr KernelParameter kParameter{};

    static void prepare(KernelConstants&) {}
    SOFTVDB_ALWAYS_INLINE static double value(const KernelConstants&, double q)
    {
        const double s = 1.0 - q;
        return s * s;
    }
    /// value() on several gauges at once (core/Lanes.h's types): the same
    /// operations in the same order, so each lane has value()'s bits.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes valueLanes(const KernelConstants&, Lanes q)
    {
        const Lanes s = 1.0 - q;
        return s * s;
    }
    SOFTVDB_ALWAYS_INLINE static double derivativeInside(const KernelConstants&, double q) { return -2.0 * (1.0 - q); }
    /// derivativeInside() in lanes, with its operations in its order.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes derivativeInsideLanes(const KernelConstants&, Lanes q)
    {
        return -2.0 * (1.0 - q);
    }
    /// |dK/dg| = 4g(1 - g²) peaks at g = 1/√3.
    static double peakGauge(const KernelConstants&) { return 1.0 / std::sqrt(3.0); }
    static std::optional<double> inverse(const KernelConstants&, double v) { return 1.0 - std::sqrt(v); }
};

} // namespace softvdb
