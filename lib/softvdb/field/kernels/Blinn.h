#pragma once
/// @file Blinn.h
/// @brief K = (e^(-B q) - e^(-B)) / (1 - e^(-B)), B > 0: Blinn's (1982)
/// exponential, shifted and scaled to be bounded. Its slope at the boundary,
/// K'(1) = -B e^(-B) / (1 - e^(-B)), is not 0: the field is continuous there
/// but not flat.

#include "softvdb/core/Libm.h"
#include "softvdb/core/Limits.h"
#include "softvdb/field/KernelUnit.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

struct BlinnKernel
{
    static constexpr KernelType kType = KernelType::Blinn;
    static constexpr std::string_view kName = "blinn";
    static constexpr KernelParameter kParameter{true, "blobbiness", kMinBlobbiness, kMaxBlobbiness, 3.0};

    /// derived: e^(-B), 1 / (1 - e^(-B)).
    static void prepare(KernelConstants& c)
    {
        c.derived[0] = libm::exp(-c.parameter);
        c.derived[1] = 1.0 / (1.0 - libm::exp(-c.parameter));
    }
    SOFTVDB_ALWAYS_INLINE static double value(const KernelConstants& c, double q)
    {
        return (libm::exp(-c.parameter * q) - c.derived[0]) * c.derived[1];
    }
    /// value() on lanes with the same operations: expLanes is core/LanesLibm.h's,
    /// found where the lanes are (the .cpp files that include it), with
    /// libm::exp's bits in every lane.
    template <typename Lanes> SOFTVDB_ALWAYS_INLINE static Lanes valueLanes(const KernelConstants& c, Lanes q)
    {
        return (expLanes(-c.parameter * q) - c.derived[0]) * c.derived[1];
    }
    SOFTVDB_ALWAYS_INLINE static double derivativeInside(const KernelConstants& c, double q)
    {
        return -c.parameter * libm::exp(-c.parameter * q) * c.derived[1];
    }
    /// derivativeInside() in lanes, with its operations in its order.
    template <typename Lanes>
    SOFTVDB_ALWAYS_INLINE static Lanes derivativeInsideLanes(const KernelConstants& c, Lanes q)
    {
        return -c.parameter * expLanes(-c.parameter * q) * c.derived[1];
    }
    /// |dK/dg| = 2Bg e^(-Bg²) / (1 - e^(-B)) peaks at g = 1/√(2B), at most 1.
    static double peakGauge(const KernelConstants& c) { return std::min(1.0, 1.0 / std::sqrt(2.0 * c.parameter)); }
    static std::optional<double> inverse(const KernelConstants& c, double v)
    {
        return -libm::log(v * (1.0 - c.derived[0]) + c.derived[0]) / c.parameter;
    }
};

} // namespace softvdb
