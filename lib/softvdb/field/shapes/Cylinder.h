#pragma once
/// @file Cylinder.h
/// @brief The super-elliptic cylinder: g = max( ( |X/a|^n + |Y/b|^n )^(1/n),
/// |Z/c| ), f = K(g²): a superellipse of exponent `n` across, flat ends along
/// its third axis. Sized by `axes`.

#include "softvdb/field/shapes/GaugeShape.h"

namespace softvdb {

struct CylinderShape : GaugeShape<CylinderShape>
{
    static constexpr Shape kShape = Shape::Cylinder;
    static constexpr std::string_view kName = "cylinder";
    static constexpr ShapeSize kSize = ShapeSize::Axes;
    static constexpr bool kTakesN = true;
    static constexpr KernelType kDefaultKernel = KernelType::Quartic;
    static constexpr int kRadialCount = 2;

    template <typename F> static double exponent(const F& f) { return f.n; }

    template <typename F> SOFTVDB_ALWAYS_INLINE static double squaredGauge(const F& f, const Vec3d& t)
    {
        const double radial = f.n == 2.0 ? t[0] * t[0] + t[1] * t[1] : power(superellipseSum(f, t), 2.0 / f.n);
        return std::max(radial, t[2] * t[2]);
    }

    template <typename F> SOFTVDB_ALWAYS_INLINE static double value(const F& f, const Vec3d& t)
    {
        return f.kernel.value(squaredGauge(f, t));
    }

    template <typename F> static std::optional<Vec3d> gradient(const F& f, const Vec3d& t)
    {
        return superellipseGradient(f, t);
    }

    /// w · max|dK/dg| · max|∇g|, the larger of the radial and the axial
    /// term's; unbounded for n < 1.
    template <typename F> static double gradientBound(const F& f, const Vec3d& axes, double weight)
    {
        if (f.n < 1.0) return INFINITY;
        return weight * f.kernel.maxSlope() * std::max(normSlope(f.n, 2.0) / std::min(axes[0], axes[1]), 1.0 / axes[2]);
    }
};

} // namespace softvdb
