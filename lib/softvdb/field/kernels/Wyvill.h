#pragma once
/// @file Wyvill.h
/// @brief K = 1 - 22/9 q + 17/9 q² - 4/9 q³ (Wyvill, McPheeters and Wyvill 1986).

#include "softvdb/field/KernelUnit.h"

#include <cmath>
#include <optional>

namespace softvdb {

struct WyvillKernel
{
    static constexpr KernelType kType = KernelType::Wyvill;
    static constexpr std::string_view kName = "wyvill";
    static constexpr KernelParameter kParameter{};

    static void prepare(KernelConstants&) {}
    SOFTVDB_ALWAYS_INLINE static double value(const KernelConstants&, double q)
    {
        return 1.0 + q * (-22.0 / 9.0 + q * (17.0 / 9.0 - q * (4.0 / 9.0)));
    }
    /// value() on several gauges at once (core/Lanes.h's types): the same
    /// operations in the same order, so each lane has value()'s bits.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes valueLanes(const KernelConstants&, Lanes q)
    {
        return 1.0 + q * (-22.0 / 9.0 + q * (17.0 / 9.0 - q * (4.0 / 9.0)));
    }
    SOFTVDB_ALWAYS_INLINE static double derivativeInside(const KernelConstants&, double q)
    {
        return -22.0 / 9.0 + q * (34.0 / 9.0 - q * (12.0 / 9.0));
    }
    /// derivativeInside() in lanes, with its operations in its order.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes derivativeInsideLanes(const KernelConstants&, Lanes q)
    {
        return -22.0 / 9.0 + q * (34.0 / 9.0 - q * (12.0 / 9.0));
    }
    /// |dK/dg| = (44g - 68g³ + 24g⁵)/9 peaks where 120u² - 204u + 44 = 0, u = g².
    static double peakGauge(const KernelConstants&)
    {
        return std::sqrt((204.0 - std::sqrt(204.0 * 204.0 - 4.0 * 120.0 * 44.0)) / 240.0);
    }
    static std::optional<double> inverse(const KernelConstants&, double) { return std::nullopt; }
};

} // namespace softvdb
