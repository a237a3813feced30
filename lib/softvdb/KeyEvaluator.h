#pragma once
/// @file KeyEvaluator.h
/// @brief A key compiled for evaluation in hot loops: the world-to-gauge map
/// t = diag(1/a, 1/b, 1/c) · Rᵀ · (x - p) premultiplied, the signed weight
/// folded in, the world bounds kept for a cheap reject. Inline and free of
/// virtual calls, allocation and branches on anything but the shape.

#include "softvdb/Key.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

/// s^p for s ≥ 0, with the powers the common exponents need (n = 1, 1.5, 2,
/// 2.5 — the larva's rings — 3, 4) kept free of pow(), which costs as much as
/// the rest of a key's value.
inline double power(double s, double p)
{
    if (p == 2.0) return s * s;
    if (p == 1.0) return s;
    if (p == 2.5) return s * s * std::sqrt(s);
    if (p == 0.5) return std::sqrt(s);
    if (p == 4.0) { const double s2 = s * s; return s2 * s2; }
    if (p == 1.5) return s * std::sqrt(s);
    if (p == 3.0) return s * s * s;
    if (p == 0.25) return std::sqrt(std::sqrt(s));
    return std::pow(s, p);
}

/// |x|^e.
inline double absPower(double x, double e) { return power(std::abs(x), e); }

/// g² of a gauge shape at gauge coordinates t = (X/a, Y/b, Z/c) (SPEC §1.1);
/// for algebraic keys the density sum Σ |t_i|^n_i. The one implementation
/// that Key and KeyEvaluator share.
inline double squaredGaugeAt(Shape shape, double n, const Vec3d& exponents, const Vec3d& t)
{
    switch (shape) {
    case Shape::Sphere: return t.lengthSqr();
    case Shape::Superellipsoid:
        if (n == 2.0) return t.lengthSqr();
        return power(absPower(t[0], n) + absPower(t[1], n) + absPower(t[2], n), 2.0 / n);
    case Shape::Cylinder: {
        const double radial = n == 2.0 ? t[0] * t[0] + t[1] * t[1] : power(absPower(t[0], n) + absPower(t[1], n), 2.0 / n);
        return std::max(radial, t[2] * t[2]);
    }
    case Shape::Algebraic:
        return absPower(t[0], exponents[0]) + absPower(t[1], exponents[1]) + absPower(t[2], exponents[2]);
    }
    return 0.0;
}

/// f's range (unsigned, unweighted) where every |t_i| lies in [lo_i, hi_i],
/// with the range [gLow, gHigh] of the gauge it came from (for algebraic keys
/// of the density sum): each is monotone in every |t_i|. Nothing where f is 0
/// throughout. Interval arithmetic shared by boxes (Key::rangeOver) and ray
/// segments (KeyEvaluator::segmentBound).
struct TermInterval
{
    double fLow, fHigh, gLow, gHigh;
};
inline std::optional<TermInterval> termInterval(Shape shape, const Kernel& kernel, double n, const Vec3d& exponents,
                                                const Vec3d& lo, const Vec3d& hi)
{
    if (shape == Shape::Algebraic) {
        const auto sum = [&](const Vec3d& t) {
            return power(t[0], exponents[0]) + power(t[1], exponents[1]) + power(t[2], exponents[2]);
        };
        const double qLow = sum(lo);
        if (qLow >= 1.0) return std::nullopt;
        const double qHigh = sum(hi);
        return TermInterval{std::max(0.0, 1.0 - qHigh), 1.0 - qLow, qLow, qHigh};
    }
    const double e = shape == Shape::Sphere ? 2.0 : n;
    const auto norm = [&](const Vec3d& t, int count) {
        double sum = 0.0;
        for (int i = 0; i < count; ++i) sum += power(t[i], e);
        return power(sum, 1.0 / e);
    };
    double gLow, gHigh;
    if (shape == Shape::Cylinder) {
        gLow = std::max(norm(lo, 2), lo[2]);
        gHigh = std::max(norm(hi, 2), hi[2]);
    } else {
        gLow = norm(lo, 3);
        gHigh = norm(hi, 3);
    }
    if (gLow >= 1.0) return std::nullopt;
    return TermInterval{kernel.value(gHigh * gHigh), kernel.value(gLow * gLow), gLow, gHigh};
}

/// f of a key from its squared gauge (or density sum), unsigned and unweighted.
inline double valueFromSquaredGauge(Shape shape, const Kernel& kernel, double q)
{
    if (shape == Shape::Algebraic) return q < 1.0 ? 1.0 - q : 0.0;
    return kernel.value(q);
}

/// Bounds on one key's term along a ray segment (or on a sum of terms):
/// its largest value and the range of its derivative along the ray.
struct SegmentBound
{
    double high = 0.0;       ///< ≥ s · w · f anywhere on the segment
    double slopeLow = 0.0;   ///< ≤ d(s · w · f)/dk anywhere on the segment; may be -inf
    double slopeHigh = 0.0;  ///< ≥ d(s · w · f)/dk anywhere on the segment; may be +inf

    /// A Lipschitz constant on the segment.
    double slope() const { return std::max(-slopeLow, slopeHigh); }
};

/// A ray as one key sees it: gauge coordinates t(k) = t0 + k·dt, the interval
/// [k0, k1] where the key's term can be non-zero, and for round shapes the
/// squared gauge of the round components (all three; the cylinder's two) in
/// vertex form q(k) = qv + a·(k - kv)², which stays exact far from the key
/// where the expanded quadratic would cancel.
struct GaugeLine
{
    Vec3d t0, dt;
    double k0 = 0.0, k1 = 0.0;
    double a = 0.0, kv = 0.0, qv = 0.0;

    Vec3d at(double k) const { return t0 + dt * k; }
    double roundSquared(double k) const { const double d = k - kv; return qv + a * d * d; }
};

class KeyEvaluator
{
public:
    explicit KeyEvaluator(const Key& key)
        : mCenter(key.center), mShape(key.shape), mKernel(key.kernel), mN(key.n), mExponents(key.exponents),
          mSignedWeight(key.sign * key.weight), mBounds(key.worldBounds()),
          mRound(key.shape == Shape::Sphere || (key.shape != Shape::Algebraic && key.n == 2.0))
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
        GaugeLine line;
        line.t0 = t0;
        line.dt = dt;
        if (!fitSupport(line)) return false;
        k0 = line.k0;
        k1 = line.k1;
        return true;
    }

    /// The ray origin + k·direction as this key sees it; false when it misses
    /// the key's support.
    bool gaugeLine(const Vec3d& origin, const Vec3d& direction, GaugeLine& line) const
    {
        line.t0 = gaugeCoordinates(origin);
        line.dt = gaugeStep(direction);
        return fitSupport(line);
    }

    /// s · w · f at parameter k of a gauge line.
    double valueAlong(const GaugeLine& line, double k) const
    {
        if (mRound) {
            double q = line.roundSquared(k);
            if (mShape == Shape::Cylinder) {
                const double z = line.t0[2] + line.dt[2] * k;
                q = std::max(q, z * z);
            }
            // q < 1 puts the point inside the key's box too.
            return q < 1.0 ? mSignedWeight * mKernel.value(q) : 0.0;
        }
        return mSignedWeight * valueAt(line.at(k));
    }

    /// Bounds on s · w · f over parameters [k0, k1] of a gauge line, and (with
    /// WithSlope) on its derivative in k: interval arithmetic on the gauge along
    /// the segment. Each t_i is linear in k, so |t_i| has an exact range; for
    /// round shapes q is the vertex-form quadratic, with an exact range and a
    /// linear derivative. Every kernel's |dK/dq| falls as q rises (Kernel.h),
    /// so it is largest at the segment's least q. Local bounds like these let
    /// the march take long steps where the ray grazes the surface or runs
    /// through weak parts of the field (Galin et al. 2020, "Segment Tracing
    /// Using Local Lipschitz Bounds").
    template<bool WithSlope = true>
    SegmentBound segmentBound(const GaugeLine& line, double k0, double k1) const
    {
        double fLow = 0.0, fHigh = 0.0;
        double dLow = 0.0, dHigh = 0.0;  // of df/dk, unsigned and unweighted
        if (mRound) {
            const double qa = line.roundSquared(k0), qb = line.roundSquared(k1);
            double qMin = line.kv > k0 && line.kv < k1 ? line.qv : std::min(qa, qb);
            double qMax = std::max(qa, qb);
            // dq/dk is linear in k, so its range is that of its ends.
            double dqLow = 2.0 * line.a * (k0 - line.kv), dqHigh = 2.0 * line.a * (k1 - line.kv);
            if (mShape == Shape::Cylinder) {
                // g² = max(ρ², t_z²): either term can be the active one.
                const double za = line.t0[2] + line.dt[2] * k0, zb = line.t0[2] + line.dt[2] * k1;
                const double zLow = za * zb <= 0.0 ? 0.0 : std::min(std::abs(za), std::abs(zb));
                const double zHigh = std::max(std::abs(za), std::abs(zb));
                qMin = std::max(qMin, zLow * zLow);
                qMax = std::max(qMax, zHigh * zHigh);
                const double dza = 2.0 * line.dt[2] * za, dzb = 2.0 * line.dt[2] * zb;
                dqLow = std::min({dqLow, dza, dzb});
                dqHigh = std::max({dqHigh, dza, dzb});
            }
            if (qMin >= 1.0) return {};
            fHigh = mKernel.value(qMin);
            fLow = mKernel.value(qMax);
            if (WithSlope) {
                // df/dk = K'(q)·dq/dk, with K'(q) in [K'(qMin), K'(qMax)] ⊆ (-∞, 0]
                // since every kernel's |K'| falls as q rises.
                const double kLow = mKernel.derivative(qMin), kHigh = mKernel.derivative(qMax);
                const double p[4] = {kLow * dqLow, kLow * dqHigh, kHigh * dqLow, kHigh * dqHigh};
                dLow = std::min({p[0], p[1], p[2], p[3]});
                dHigh = std::max({p[0], p[1], p[2], p[3]});
            }
        } else {
            const Vec3d ta = line.at(k0), tb = line.at(k1);
            Vec3d lo, hi;
            for (int i = 0; i < 3; ++i) {
                const double a = std::abs(ta[i]), b = std::abs(tb[i]);
                lo[i] = ta[i] * tb[i] <= 0.0 ? 0.0 : std::min(a, b);
                hi[i] = std::max(a, b);
                if (lo[i] >= 1.0) return {};  // outside the slab |t_i| ≤ 1 throughout: f = 0
            }
            const Vec3d& dt = line.dt;
            const std::optional<TermInterval> term = termInterval(mShape, mKernel, mN, mExponents, lo, hi);
            if (!term) return {};
            fLow = term->fLow;
            fHigh = term->fHigh;
            if (WithSlope && mShape == Shape::Algebraic) {
                // |df/dk| ≤ Σ n_i |t_i|^(n_i - 1) |dt_i|, with |t_i| < 1 where
                // f ≠ 0; for n_i < 1 the power is largest at the least |t_i|,
                // and unbounded only on a segment that meets t_i = 0.
                for (int i = 0; i < 3; ++i) {
                    if (dt[i] == 0.0) continue;
                    const double e = mExponents[i];
                    const double t = e >= 1.0 ? std::min(hi[i], 1.0) : lo[i];
                    dHigh += t > 0.0 || e >= 1.0 ? e * power(t, e - 1.0) * std::abs(dt[i]) : INFINITY;
                }
            } else if (WithSlope) {
                // |∂g/∂t_i| = (|t_i| / g)^(n-1): at most 1 for n ≥ 1; for
                // n < 1 at most (g / |t_i|)^(1-n), with g < 1 where f ≠ 0,
                // unbounded only on a segment that meets t_i = 0.
                const double gCap = std::min(term->gHigh, 1.0);
                double rate = 0.0;
                for (int i = 0; i < (mShape == Shape::Cylinder ? 2 : 3); ++i) {
                    if (dt[i] == 0.0) continue;
                    const double factor = mN >= 1.0 ? 1.0 : (lo[i] > 0.0 ? power(gCap / lo[i], 1.0 - mN) : INFINITY);
                    rate += factor * std::abs(dt[i]);
                }
                if (mShape == Shape::Cylinder) rate = std::max(rate, std::abs(dt[2]));  // g = |t_z| where it is the larger
                dHigh = mKernel.maxSlope(term->gLow, term->gHigh) * rate;
            }
            dLow = -dHigh;
        }
        // A hair of slack for rounding in the arithmetic above.
        const double weight = std::abs(mSignedWeight);
        SegmentBound bound;
        bound.high = mSignedWeight > 0.0 ? weight * (fHigh + 1e-12) : -weight * std::max(0.0, fLow - 1e-12);
        if (WithSlope) {
            const double slack = 1e-12 * std::max(std::abs(dLow), std::abs(dHigh));
            dLow -= slack;
            dHigh += slack;
            bound.slopeLow = mSignedWeight > 0.0 ? weight * dLow : -weight * dHigh;
            bound.slopeHigh = mSignedWeight > 0.0 ? weight * dHigh : -weight * dLow;
        }
        return bound;
    }

private:
    /// Fills in a line's support interval and, for round shapes, its vertex
    /// form, from t0 and dt; false when the support is empty.
    bool fitSupport(GaugeLine& line) const
    {
        double k0 = -INFINITY, k1 = INFINITY;
        // The slabs |t_i| ≤ 1 of the box; a round shape's ellipsoid lies
        // inside them, so only the cylinder's axial slab is needed there.
        const int firstSlab = !mRound ? 0 : (mShape == Shape::Cylinder ? 2 : 3);
        for (int i = firstSlab; i < 3; ++i) {
            if (line.dt[i] == 0.0) {
                if (std::abs(line.t0[i]) > 1.0) return false;
                continue;
            }
            const double inverse = 1.0 / line.dt[i];
            double a = (-1.0 - line.t0[i]) * inverse, b = (1.0 - line.t0[i]) * inverse;
            if (a > b) std::swap(a, b);
            k0 = std::max(k0, a);
            k1 = std::min(k1, b);
        }
        if (mRound) {
            const int count = mShape == Shape::Cylinder ? 2 : 3;
            double a = 0.0, b = 0.0;
            for (int i = 0; i < count; ++i) {
                a += line.dt[i] * line.dt[i];
                b += line.t0[i] * line.dt[i];
            }
            line.a = a;
            line.kv = a > 0.0 ? -b / a : 0.0;
            const Vec3d tv = line.at(line.kv);
            line.qv = 0.0;
            for (int i = 0; i < count; ++i) line.qv += tv[i] * tv[i];
            if (line.qv >= 1.0) return false;  // f = K(q) is 0 for q ≥ 1
            if (a > 0.0) {
                const double half = std::sqrt((1.0 - line.qv) / a);
                k0 = std::max(k0, line.kv - half);
                k1 = std::min(k1, line.kv + half);
            }
        }
        line.k0 = k0;
        line.k1 = k1;
        return k0 <= k1;
    }

    Mat3d mGaugeFromWorld;
    Vec3d mCenter;
    Shape mShape;
    Kernel mKernel;
    double mN;
    Vec3d mExponents;
    double mSignedWeight;
    BBoxd mBounds;
    bool mRound;  // the gauge is Euclidean in the round components
};

} // namespace softvdb
