#pragma once
/// @file Sphere.h
/// @brief The sphere: g = r / R, f = K(g²). Sized by `radius` (a = b = c);
/// Wyvill's kernel by default.

#include "softvdb/field/shapes/GaugeShape.h"

namespace softvdb {

struct SphereShape : GaugeShape<SphereShape>
{
    static constexpr Shape kShape = Shape::Sphere;
    static constexpr std::string_view kName = "sphere";
    static constexpr ShapeSize kSize = ShapeSize::Radius;
    static constexpr bool kTakesN = false;
    static constexpr KernelType kDefaultKernel = KernelType::Wyvill;
    static constexpr int kRadialCount = 3;

    template <typename F> static double exponent(const F&) { return 2.0; }
    template <typename F> static bool round(const F&) { return true; }
    template <typename F> static double supportBallSquared(const F&) { return 1.0; }

    template <typename F> SOFTVDB_ALWAYS_INLINE static double squaredGauge(const F&, const Vec3d& t)
    {
        return t.lengthSqr();
    }
    template <typename F> SOFTVDB_ALWAYS_INLINE static double value(const F& f, const Vec3d& t)
    {
        return f.kernel.value(t.lengthSqr());
    }

    template <typename F> static std::optional<Vec3d> gradient(const F& f, const Vec3d& t)
    {
        const double q = t.lengthSqr();
        if (q >= 1.0) return Vec3d(0.0);
        return t * (2.0 * f.kernel.derivative(q));
    }

    /// |∇(w f)| ≤ w · max|dK/dg| / R.
    template <typename F> static double gradientBound(const F& f, const Vec3d& axes, double weight)
    {
        const double minAxis = std::min({axes[0], axes[1], axes[2]});
        return weight * f.kernel.maxSlope() * (1.0 / minAxis);
    }
};

} // namespace softvdb
