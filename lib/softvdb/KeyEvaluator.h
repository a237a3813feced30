#pragma once
/// @file KeyEvaluator.h
/// @brief A key compiled for evaluation in hot loops: the world-to-gauge map
/// t = diag(1/a, 1/b, 1/c) · Rᵀ · (x - p) premultiplied, the signed weight
/// folded in, the world bounds kept for a cheap reject. Inline and free of
/// virtual calls, allocation and branches on anything but the shape.

#include "softvdb/Key.h"

#include <algorithm>
#include <cmath>

namespace softvdb {

/// g² of a gauge shape at gauge coordinates t = (X/a, Y/b, Z/c) (SPEC §1.1);
/// for algebraic keys the density sum Σ |t_i|^n_i. The one implementation
/// that Key and KeyEvaluator share.
inline double squaredGaugeAt(Shape shape, double n, const Vec3d& exponents, const Vec3d& t)
{
    const auto power = [](double x, double e) { return e == 2.0 ? x * x : std::pow(std::abs(x), e); };
    switch (shape) {
    case Shape::Sphere: return t.lengthSqr();
    case Shape::Superellipsoid:
        if (n == 2.0) return t.lengthSqr();
        return std::pow(power(t[0], n) + power(t[1], n) + power(t[2], n), 2.0 / n);
    case Shape::Cylinder: {
        const double radial = n == 2.0 ? t[0] * t[0] + t[1] * t[1] : std::pow(power(t[0], n) + power(t[1], n), 2.0 / n);
        return std::max(radial, t[2] * t[2]);
    }
    case Shape::Algebraic: return power(t[0], exponents[0]) + power(t[1], exponents[1]) + power(t[2], exponents[2]);
    }
    return 0.0;
}

/// f of a key from its squared gauge (or density sum), unsigned and unweighted.
inline double valueFromSquaredGauge(Shape shape, const Kernel& kernel, double q)
{
    if (shape == Shape::Algebraic) return q < 1.0 ? 1.0 - q : 0.0;
    return kernel.value(q);
}

class KeyEvaluator
{
public:
    explicit KeyEvaluator(const Key& key)
        : mCenter(key.center), mShape(key.shape), mKernel(key.kernel), mN(key.n), mExponents(key.exponents),
          mSignedWeight(key.sign * key.weight), mBounds(key.worldBounds())
    {
        const Mat3d localFromWorld = key.worldFromLocal.transpose();
        for (int row = 0; row < 3; ++row)
            for (int col = 0; col < 3; ++col) mGaugeFromWorld(row, col) = localFromWorld(row, col) / key.axes[row];
    }

    /// Gauge coordinates t = (X/a, Y/b, Z/c) of a world point.
    Vec3d gaugeCoordinates(const Vec3d& world) const { return mGaugeFromWorld * (world - mCenter); }
    /// Change of t per unit step along a world direction.
    Vec3d gaugeStep(const Vec3d& worldStep) const { return mGaugeFromWorld * worldStep; }

    double signedWeight() const { return mSignedWeight; }

    bool inBounds(const Vec3d& world) const
    {
        return world[0] >= mBounds.min()[0] && world[0] <= mBounds.max()[0] && world[1] >= mBounds.min()[1]
               && world[1] <= mBounds.max()[1] && world[2] >= mBounds.min()[2] && world[2] <= mBounds.max()[2];
    }

    /// f (unsigned, unweighted) at gauge coordinates; 0 outside the box |t_i| ≤ 1.
    double valueAt(const Vec3d& t) const
    {
        if (std::abs(t[0]) > 1.0 || std::abs(t[1]) > 1.0 || std::abs(t[2]) > 1.0) return 0.0;
        return valueFromSquaredGauge(mShape, mKernel, squaredGaugeAt(mShape, mN, mExponents, t));
    }

    /// s · w · f at a world point.
    double value(const Vec3d& world) const { return mSignedWeight * valueAt(gaugeCoordinates(world)); }

    /// The range [k0, k1] of steps k (real numbers) for which t0 + k·dt can
    /// have f ≠ 0: inside the box, and for round shapes (n = 2) inside the
    /// ellipsoid or the cylinder's ellipse. False when empty.
    bool supportInterval(const Vec3d& t0, const Vec3d& dt, double& k0, double& k1) const
    {
        k0 = -INFINITY;
        k1 = INFINITY;
        for (int i = 0; i < 3; ++i) {
            if (dt[i] == 0.0) {
                if (std::abs(t0[i]) > 1.0) return false;
                continue;
            }
            double a = (-1.0 - t0[i]) / dt[i], b = (1.0 - t0[i]) / dt[i];
            if (a > b) std::swap(a, b);
            k0 = std::max(k0, a);
            k1 = std::min(k1, b);
        }
        if (k0 > k1) return false;
        const bool round = mShape == Shape::Sphere || ((mShape == Shape::Superellipsoid || mShape == Shape::Cylinder) && mN == 2.0);
        if (!round) return true;
        // |t0 + k dt|² ≤ 1 over the first `count` components: a quadratic in k.
        const int count = mShape == Shape::Cylinder ? 2 : 3;
        double qa = 0.0, qb = 0.0, qc = -1.0;
        for (int i = 0; i < count; ++i) {
            qa += dt[i] * dt[i];
            qb += 2.0 * t0[i] * dt[i];
            qc += t0[i] * t0[i];
        }
        if (qa == 0.0) return qc <= 0.0;
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc < 0.0) return false;
        const double root = std::sqrt(disc);
        k0 = std::max(k0, (-qb - root) / (2.0 * qa));
        k1 = std::min(k1, (-qb + root) / (2.0 * qa));
        return k0 <= k1;
    }

private:
    Mat3d mGaugeFromWorld;
    Vec3d mCenter;
    Shape mShape;
    Kernel mKernel;
    double mN;
    Vec3d mExponents;
    double mSignedWeight;
    BBoxd mBounds;
};

} // namespace softvdb
