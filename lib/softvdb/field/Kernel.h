#pragma once
/// @file Kernel.h
/// @brief Falloff kernels K(q) of q = g², where g is a key's gauge (docs/model.md §2).
///
/// Every kernel has K(0) = 1, K(1) = 0 and decreases monotonically on [0, 1];
/// all but blinn also have K'(1) = 0 (blinn, as docs/model.md §2 keeps it, has
/// K'(1) = -B e^(-B) / (1 - e^(-B)): continuous but not flat at the boundary).
/// Outside, the key contributes 0.
///
///   quartic  K = (1 - q)²                                   (POV-Ray's blob)
///   wyvill   K = 1 - 22/9 q + 17/9 q² - 4/9 q³              (Wyvill 1986)
///   hermite  K = 2 g³ - 3 g² + 1,  g = √q                   (the thesis's cubic)
///   blinn    K = (e^(-B q) - e^(-B)) / (1 - e^(-B)),  B > 0  (Blinn 1982, bounded)

#include <algorithm>
#include <cmath>
#include <string_view>
#include <optional>

namespace softvdb {

enum class KernelType { Quartic, Wyvill, Hermite, Blinn };

/// The scene-file name of a kernel ("quartic", …).
std::string_view kernelName(KernelType type);
/// The kernel of a scene-file name, or nothing if the name is unknown.
std::optional<KernelType> kernelFromName(std::string_view name);

/// A kernel with its parameters, ready to evaluate.
class Kernel
{
public:
    /// @param blobbiness  Blinn's B (> 0); ignored by the other kernels.
    explicit Kernel(KernelType type = KernelType::Quartic, double blobbiness = 3.0);

    KernelType type() const { return mType; }
    double blobbiness() const { return mBlobbiness; }

    /// K(q) for q in [0, 1]; 0 for q ≥ 1.
    double value(double q) const
    {
        if (q >= 1.0) return 0.0;
        switch (mType) {
        case KernelType::Quartic: { const double s = 1.0 - q; return s * s; }
        case KernelType::Wyvill: return 1.0 + q * (-22.0 / 9.0 + q * (17.0 / 9.0 - q * (4.0 / 9.0)));
        case KernelType::Hermite: { const double g = std::sqrt(q); return 1.0 + g * g * (2.0 * g - 3.0); }
        case KernelType::Blinn: return (std::exp(-mBlobbiness * q) - mExpMinusB) * mInvOneMinusExpMinusB;
        }
        return 0.0;
    }

    /// dK/dq for q in [0, 1); 0 for q ≥ 1. Finite at q = 0 for every kernel
    /// (hermite: dK/dq = 3(√q - 1)).
    double derivative(double q) const { return q >= 1.0 ? 0.0 : derivativeInside(q); }

    /// dK/dq for q in [0, 1], at q = 1 the limit from inside: non-zero for
    /// blinn, whose slope jumps to 0 across the boundary.
    double derivativeInside(double q) const
    {
        switch (mType) {
        case KernelType::Quartic: return -2.0 * (1.0 - q);
        case KernelType::Wyvill: return -22.0 / 9.0 + q * (34.0 / 9.0 - q * (12.0 / 9.0));
        case KernelType::Hermite: return 3.0 * (std::sqrt(q) - 1.0);
        case KernelType::Blinn: return -mBlobbiness * std::exp(-mBlobbiness * q) * mInvOneMinusExpMinusB;
        }
        return 0.0;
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
    double mBlobbiness;
    double mExpMinusB;             // e^(-B)
    double mInvOneMinusExpMinusB;  // 1 / (1 - e^(-B))
    double mMaxSlope;
    double mPeakGauge;  // where |dK/dg| peaks
};

} // namespace softvdb
