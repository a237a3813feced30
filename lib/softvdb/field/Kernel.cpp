#include "softvdb/field/Kernel.h"

#include "softvdb/core/Error.h"

#include <cmath>
#include <string>

namespace softvdb {

namespace {
template <typename... Units> constexpr std::array<KernelTraits, sizeof...(Units)> traitsOf()
{
    return {{KernelTraits{Units::kType, Units::kName, Units::kParameter}...}};
}
constexpr std::array<KernelTraits, kKernelCount> kKernels =
    traitsOf<QuarticKernel, WyvillKernel, HermiteKernel, BlinnKernel, CubicSplineKernel>();

constexpr bool inEnumOrder()
{
    for (std::size_t i = 0; i < kKernels.size(); ++i) {
        if (std::size_t(kKernels[i].type) != i) return false;
    }
    return true;
}
static_assert(inEnumOrder(), "kKernels must list the kernels in the order of the enum");
} // namespace

const std::array<KernelTraits, kKernelCount>& kernelTable() { return kKernels; }

std::string_view kernelName(KernelType type) { return kKernels[std::size_t(type)].name; }

std::optional<KernelType> kernelFromName(std::string_view name)
{
    for (const KernelTraits& k : kKernels) {
        if (k.name == name) return k.type;
    }
    return std::nullopt;
}

std::string kernelNameList()
{
    std::string list;
    for (std::size_t i = 0; i < kKernels.size(); ++i) {
        if (i > 0) list += i + 1 == kKernels.size() ? " or " : ", ";
        list += kKernels[i].name;
    }
    return list;
}

Kernel::Kernel(KernelType type, double parameter)
    : mType(type)
{
    const KernelParameter& spec = kKernels[std::size_t(type)].parameter;
    mConstants.parameter = std::isnan(parameter) ? spec.fallback : parameter;
    if (spec.present && !(mConstants.parameter > 0.0 && std::isfinite(mConstants.parameter))) {
        throw InputError(std::string(kernelName(type)) + " kernel needs a finite " + std::string(spec.name) + " > 0");
    }
    withKernel(type, [&](auto unit) {
        decltype(unit)::prepare(mConstants);
        mPeakGauge = decltype(unit)::peakGauge(mConstants);
    });
    // A hair above the peak, against rounding in the comparisons that use it.
    mMaxSlope = slope(mPeakGauge) * (1.0 + 1e-9);
}

double Kernel::inverse(double value) const
{
    if (!(value > 0.0 && value <= 1.0)) {
        throw InputError("kernel inverse needs a value in (0, 1], got " + std::to_string(value));
    }
    // Closed forms where the unit has one; bisection otherwise (K is
    // monotone, and 200 halvings reach double precision from [0, 1]).
    if (const std::optional<double> q =
            withKernel(mType, [&](auto unit) { return decltype(unit)::inverse(mConstants, value); })) {
        return *q;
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
