#pragma once
/// @file Kernel.h
/// @brief Falloff kernels K(q) of q = g², where g is a key's gauge (docs/model.md §2):
/// one unit each in field/kernels/, dispatched here.
///
/// Every kernel has K(0) = 1, K(1) = 0 and decreases monotonically on [0, 1];
/// all but blinn also have K'(1) = 0. Outside, the key contributes 0.
///
///   quartic  K = (1 - q)²                                   (POV-Ray's blob)
///   wyvill   K = 1 - 22/9 q + 17/9 q² - 4/9 q³              (Wyvill 1986)
///   hermite  K = 2 g³ - 3 g² + 1,  g = √q                   (the thesis's cubic)
///   blinn    K = (e^(-B q) - e^(-B)) / (1 - e^(-B)),  B > 0  (Blinn 1982, bounded)
///   cubic_spline  K = 1 - 6g² + 6g³ (g < 1/2), 2(1 - g)³ (g < 1)  (the SPH cubic spline)

#include "softvdb/field/KernelUnit.h"
#include "softvdb/field/kernels/Blinn.h"
#include "softvdb/field/kernels/CubicSpline.h"
#include "softvdb/field/kernels/Hermite.h"
#include "softvdb/field/kernels/Quartic.h"
#include "softvdb/field/kernels/Wyvill.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>

namespace softvdb {

/// Calls f with a value of the unit of kernel `type`: the one dispatch over
/// the kernels, which every operation goes through.
template <typename F> SOFTVDB_ALWAYS_INLINE decltype(auto) withKernel(KernelType type, F&& f)
{
    switch (type) {
    case KernelType::Quartic: return f(QuarticKernel{});
    case KernelType::Wyvill: return f(WyvillKernel{});
    case KernelType::Hermite: return f(HermiteKernel{});
    case KernelType::Blinn: return f(BlinnKernel{});
    case KernelType::CubicSpline: return f(CubicSplineKernel{});
    }
    return f(QuarticKernel{});
}

inline constexpr std::size_t kKernelCount = 5;

/// What the scene reader, the writer and the tests need of each kernel.
struct KernelTraits
{
    KernelType type;
    std::string_view name;     ///< in scene files
    KernelParameter parameter; ///< the one it takes, if any
};

/// Every kernel, in the order of the enum.
const std::array<KernelTraits, kKernelCount>& kernelTable();

/// The scene-file name of a kernel ("quartic", …).
std::string_view kernelName(KernelType type);
/// The kernel of a scene-file name, or nothing if the name is unknown.
std::optional<KernelType> kernelFromName(std::string_view name);
/// "quartic, wyvill, hermite or blinn", for messages.
std::string kernelNameList();

/// A kernel with its parameter, ready to evaluate.
class Kernel
{
public:
    /// @param parameter  the kernel's one parameter (Blinn's B > 0), NaN for
    ///                   its default; ignored by kernels that take none.
    explicit Kernel(KernelType type = KernelType::Quartic, double parameter = NAN);

    KernelType type() const { return mType; }
    /// The parameter (Blinn's B); meaningful where kernelTable() says it takes one.
    double parameter() const { return mConstants.parameter; }
    double blobbiness() const { return mConstants.parameter; }
    /// What the kernel's unit evaluates with (withKernel, for loops that
    /// dispatch once and call the unit directly).
    const KernelConstants& constants() const { return mConstants; }

    /// K(q) for q in [0, 1]; 0 for q ≥ 1.
    SOFTVDB_ALWAYS_INLINE double value(double q) const
    {
        if (q >= 1.0) return 0.0;
        return withKernel(mType, [&](auto unit) SOFTVDB_LAMBDA_INLINE { return decltype(unit)::value(mConstants, q); });
    }

    /// dK/dq for q in [0, 1); 0 for q ≥ 1. Finite at q = 0 for every kernel.
    double derivative(double q) const { return q >= 1.0 ? 0.0 : derivativeInside(q); }

    /// dK/dq for q in [0, 1], at q = 1 the limit from inside: non-zero for
    /// blinn, whose slope jumps to 0 across the boundary.
    SOFTVDB_ALWAYS_INLINE double derivativeInside(double q) const
    {
        return withKernel(
            mType, [&](auto unit) SOFTVDB_LAMBDA_INLINE { return decltype(unit)::derivativeInside(mConstants, q); });
    }

    /// max over g in [0, 1] of |dK/dg| (dK/dg = 2g K'(g²)): how fast the kernel
    /// can change per unit of gauge. Quartic 8/(3√3), hermite 3/2.
    double maxSlope() const { return mMaxSlope; }

    /// |dK/dg| at gauge g in [0, 1], from inside at g = 1 (so a bound on the
    /// slope near g holds for blinn's boundary too).
    double slope(double g) const { return std::abs(2.0 * g * derivativeInside(std::min(g * g, 1.0))); }

    /// max |dK/dg| over gauges in [gLow, gHigh] ⊆ [0, 1].
    /// Every kernel's slope rises from 0 to one peak and falls back to its
    /// value at g = 1, so the maximum is at an end or at the peak.
    double maxSlope(double gLow, double gHigh) const
    {
        gLow = std::clamp(gLow, 0.0, 1.0);
        gHigh = std::clamp(gHigh, 0.0, 1.0);
        if (gLow <= mPeakGauge && mPeakGauge <= gHigh) return mMaxSlope;
        return (1.0 + 1e-9) * std::max(slope(gLow), slope(gHigh));
    }

    /// The q in [0, 1] with K(q) = value, for value in (0, 1]; used to place a
    /// lone key's surface at gauge √q.
    double inverse(double value) const;

private:
    KernelType mType;
    KernelConstants mConstants;
    double mMaxSlope;
    double mPeakGauge; // where |dK/dg| peaks
};

} // namespace softvdb
