#pragma once
/// @file Superellipsoid.h
/// @brief The superellipsoid: g = ( |X/a|^n + |Y/b|^n + |Z/c|^n )^(1/n),
/// f = K(g²). Sized by `axes`, with the exponent `n` (2: an ellipsoid;
/// below 1 its faces are concave, with creases on the axis planes).

#include "softvdb/field/shapes/GaugeShape.h"

namespace softvdb {

struct SuperellipsoidShape : GaugeShape<SuperellipsoidShape>
{
    static constexpr Shape kShape = Shape::Superellipsoid;
    static constexpr std::string_view kName = "superellipsoid";
    static constexpr ShapeSize kSize = ShapeSize::Axes;
    static constexpr bool kTakesN = true;
    static constexpr KernelType kDefaultKernel = KernelType::Quartic;
    static constexpr int kRadialCount = 3;

    template <typename F> static double exponent(const F& f) { return f.n; }

    template <typename F> SOFTVDB_ALWAYS_INLINE static double squaredGauge(const F& f, const Vec3d& t)
    {
        if (f.n == 2.0) return t.lengthSqr();
        return power(superellipseSum(f, t), 2.0 / f.n);
    }

    template <typename F> SOFTVDB_ALWAYS_INLINE static double value(const F& f, const Vec3d& t)
    {
        if (f.n == 2.0) return f.kernel.value(t.lengthSqr());
        // gⁿ first: outside (≥ 1) there is no need for its root.
        const double s = superellipseSum(f, t);
        return s < 1.0 ? f.kernel.value(power(s, 2.0 / f.n)) : 0.0;
    }

    template <typename F> static std::optional<Vec3d> gradient(const F& f, const Vec3d& t)
    {
        return superellipseGradient(f, t);
    }

    /// w · max|dK/dg| · max|∇g|; unbounded for n < 1 (the creases).
    template <typename F> static double gradientBound(const F& f, const Vec3d& axes, double weight)
    {
        if (f.n < 1.0) return INFINITY;
        const double minAxis = std::min({axes[0], axes[1], axes[2]});
        return weight * f.kernel.maxSlope() * (normSlope(f.n, 3.0) / minAxis);
    }
};

} // namespace softvdb
