#include "softvdb/field/Kernel.h"

#include "softvdb/core/Error.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace softvdb {

namespace {
struct KernelNameEntry { KernelType type; std::string_view name; };
constexpr std::array<KernelNameEntry, 4> kKernelNames{{
    {KernelType::Quartic, "quartic"},
    {KernelType::Wyvill, "wyvill"},
    {KernelType::Hermite, "hermite"},
    {KernelType::Blinn, "blinn"},
}};
} // namespace

std::string_view kernelName(KernelType type)
{
    for (const auto& entry : kKernelNames) if (entry.type == type) return entry.name;
    return "unknown";
}

std::optional<KernelType> kernelFromName(std::string_view name)
{
    for (const auto& entry : kKernelNames) if (entry.name == name) return entry.type;
    return std::nullopt;
}

Kernel::Kernel(KernelType type, double blobbiness)
    : mType(type)
    , mBlobbiness(blobbiness)
    , mExpMinusB(std::exp(-blobbiness))
    , mInvOneMinusExpMinusB(1.0 / (1.0 - std::exp(-blobbiness)))
{
    if (type == KernelType::Blinn && !(blobbiness > 0.0 && std::isfinite(blobbiness))) {
        throw InputError("blinn kernel needs a finite blobbiness > 0");
    }
    // Where |dK/dg| peaks, in closed form (d²K/dg² = 0):
    //   quartic 4g(1 - g²)                    → g = 1/√3
    //   wyvill  (44g - 68g³ + 24g⁵)/9         → 120u² - 204u + 44 = 0, u = g²
    //   hermite 6g - 6g²                      → g = 1/2
    //   blinn   2Bg e^(-Bg²) / (1 - e^(-B))   → g = 1/√(2B), at most 1
    switch (type) {
    case KernelType::Quartic: mPeakGauge = 1.0 / std::sqrt(3.0); break;
    case KernelType::Wyvill: mPeakGauge = std::sqrt((204.0 - std::sqrt(204.0 * 204.0 - 4.0 * 120.0 * 44.0)) / 240.0); break;
    case KernelType::Hermite: mPeakGauge = 0.5; break;
    case KernelType::Blinn: mPeakGauge = std::min(1.0, 1.0 / std::sqrt(2.0 * blobbiness)); break;
    }
    // A hair above the peak, against rounding in the comparisons that use it.
    mMaxSlope = slope(mPeakGauge) * (1.0 + 1e-9);
}

double Kernel::inverse(double value) const
{
    if (!(value > 0.0 && value <= 1.0)) {
        throw InputError("kernel inverse needs a value in (0, 1], got " + std::to_string(value));
    }
    // Closed forms where they are short; bisection otherwise (K is monotone,
    // and 200 halvings reach double precision from [0, 1]).
    switch (mType) {
    case KernelType::Quartic: return 1.0 - std::sqrt(value);
    case KernelType::Blinn:
        return -std::log(value * (1.0 - mExpMinusB) + mExpMinusB) / mBlobbiness;
    default: break;
    }
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid == lo || mid == hi) break;
        (this->value(mid) > value ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

} // namespace softvdb
