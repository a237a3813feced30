#pragma once
/// @file KeyEvaluator.h
/// @brief A key compiled for evaluation in hot loops: the world-to-gauge map
/// t = diag(1/a, 1/b, 1/c) · Rᵀ · (x - p) premultiplied, the signed weight
/// folded in, the world bounds kept for a cheap reject. Inline and free of
/// virtual calls, allocation and branches on anything but the shape.

#include "softvdb/field/Falloff.h"
#include "softvdb/field/Key.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace softvdb {

/// Bounds on one key's term along a ray segment (or on a sum of terms):
/// its largest value and the range of its derivative along the ray.
struct SegmentBound
{
    double low = 0.0;       ///< ≤ s · w · f anywhere on the segment
    double high = 0.0;      ///< ≥ s · w · f anywhere on the segment
    double slopeLow = 0.0;  ///< ≤ d(s · w · f)/dk anywhere on the segment; may be -inf
    double slopeHigh = 0.0; ///< ≥ d(s · w · f)/dk anywhere on the segment; may be +inf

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
    double roundSquared(double k) const
    {
        const double d = k - kv;
        return qv + a * d * d;
    }
};

class KeyEvaluator
{
public:
    /// A placeholder to assign a key's evaluator to (vectors filled in parallel).
    KeyEvaluator() = default;
    explicit KeyEvaluator(const Key& key)
        : mGaugeFromWorld(key.gaugeFromWorld())
        , mCenter(key.center)
        , mFalloff(key.falloff())
        , mSignedWeight(key.sign * key.weight)
        , mBounds(key.worldBounds())
        , mRound(mFalloff.round())
        , mInvAxes(1.0 / key.axes[0], 1.0 / key.axes[1], 1.0 / key.axes[2])
        ,
        // A hair wider, so rounding cannot drop a voxel inside.
        mBallSquared(mFalloff.supportBallSquared() * (1.0 + 1e-9))
    {}

    /// Gauge coordinates t = (X/a, Y/b, Z/c) of a world point.
    Vec3d gaugeCoordinates(const Vec3d& world) const { return mGaugeFromWorld * (world - mCenter); }
    /// Change of t per unit step along a world direction.
    Vec3d gaugeStep(const Vec3d& worldStep) const { return mGaugeFromWorld * worldStep; }

    double signedWeight() const { return mSignedWeight; }
    /// G = diag(1/a, 1/b, 1/c) · Rᵀ: gaugeCoordinates is G · (x − p).
    const Mat3d& gaugeFromWorld() const { return mGaugeFromWorld; }
    const Vec3d& center() const { return mCenter; }
    /// 1/a, 1/b, 1/c, as mayReachWithin scales a radius by.
    const Vec3d& inverseAxes() const { return mInvAxes; }
    /// The axis-aligned world box that holds the key's box (Key::worldBounds).
    const BBoxd& bounds() const { return mBounds; }
    const Falloff& falloff() const { return mFalloff; }

    bool inBounds(const Vec3d& world) const
    {
        return world[0] >= mBounds.min()[0] && world[0] <= mBounds.max()[0] && world[1] >= mBounds.min()[1]
            && world[1] <= mBounds.max()[1] && world[2] >= mBounds.min()[2] && world[2] <= mBounds.max()[2];
    }

    /// f (unsigned, unweighted) at gauge coordinates; 0 outside the box |t_i| ≤ 1.
    double valueAt(const Vec3d& t) const { return mFalloff.value(t); }

    /// s · w · f at a world point.
    double value(const Vec3d& world) const { return mSignedWeight * valueAt(gaugeCoordinates(world)); }

    /// s · w · f and its world gradient ∇_x = Gᵀ ∂f/∂t (G the gauge-from-world
    /// map) at a world point. False where the gradient is undefined or not
    /// finite (an exponent < 1 at its axis plane or the centre); value is set.
    bool valueAndGradient(const Vec3d& world, double& value, Vec3d& gradient) const
    {
        return valueAndGradientAt(gaugeCoordinates(world), value, gradient);
    }

    /// The same at gauge coordinates t.
    bool valueAndGradientAt(const Vec3d& t, double& value, Vec3d& gradient) const
    {
        const double f = valueAt(t);
        value = mSignedWeight * f;
        if (f == 0.0) {
            gradient = Vec3d(0.0);
            return true;
        }
        const std::optional<Vec3d> dT = mFalloff.gradient(t);
        if (!dT) return false;
        // Gᵀ ∂f/∂t as ∂f/∂t · G: OpenVDB's row-vector product does Gᵀ·v's
        // operations in its order, without a second matrix per key.
        gradient = ((*dT) * mGaugeFromWorld) * mSignedWeight;
        return isFinite(gradient);
    }

    /// True only where the key's term and its gradient are surely 0 at a
    /// world point: a round shape's point outside its ball (with the hair of
    /// mBallSquared, so rounding cannot reject a point inside). False for
    /// other shapes. A cheap reject before Key::gradient, which gives 0 there.
    bool surelyOutsideBall(const Vec3d& world) const
    {
        if (!mRound) return false;
        const Vec3d t = gaugeCoordinates(world);
        double q = 0.0;
        for (int i = 0; i < mFalloff.radialCount(); ++i) q += t[i] * t[i];
        return q > mBallSquared;
    }

    /// False when no point within `radius` world units of the point with gauge
    /// coordinates t can have f ≠ 0: t_i moves by at most radius / axis_i, so
    /// the box |t_i| ≤ 1 (and a round shape's ball) stays out of reach.
    bool mayReachWithin(const Vec3d& t, double radius) const
    {
        double roundReach = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double r = radius * mInvAxes[i];
            if (std::abs(t[i]) - r > 1.0) return false;
            if (i < mFalloff.radialCount()) roundReach = std::max(roundReach, r);
        }
        if (!mRound) return true;
        double q = 0.0;
        for (int i = 0; i < mFalloff.radialCount(); ++i) q += t[i] * t[i];
        // √q − reach > 1 decided on q against (1 + reach)² where a relative
        // margin of 10⁻¹² (thousands of times every rounding on either side)
        // settles it, and with the square root itself only in that margin:
        // the same answer, without a square root's latency per key and voxel.
        const double edge = (1.0 + roundReach) * (1.0 + roundReach);
        if (q < edge * (1.0 - 1e-12)) return true;
        if (q > edge * (1.0 + 1e-12)) return false;
        const double beyond = std::sqrt(q) - roundReach;
        return !(beyond > 1.0);
    }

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
            if (mFalloff.axialTerm()) {
                const double z = line.t0[2] + line.dt[2] * k;
                q = std::max(q, z * z);
            }
            // q < 1 puts the point inside the key's box too.
            return q < 1.0 ? mSignedWeight * mFalloff.kernel.value(q) : 0.0;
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
    template <bool WithSlope = true> SegmentBound segmentBound(const GaugeLine& line, double k0, double k1) const
    {
        double fLow = 0.0, fHigh = 0.0;
        double dLow = 0.0, dHigh = 0.0; // of df/dk, unsigned and unweighted
        if (mRound) {
            const double qa = line.roundSquared(k0), qb = line.roundSquared(k1);
            double qMin = line.kv > k0 && line.kv < k1 ? line.qv : std::min(qa, qb);
            double qMax = std::max(qa, qb);
            // dq/dk is linear in k, so its range is that of its ends.
            double dqLow = 2.0 * line.a * (k0 - line.kv), dqHigh = 2.0 * line.a * (k1 - line.kv);
            const double qMin0 = qMin; // of ρ² alone
            if (mFalloff.axialTerm()) {
                // g² = max(ρ², t_z²): either term can be the active one.
                const double za = line.t0[2] + line.dt[2] * k0, zb = line.t0[2] + line.dt[2] * k1;
                const double zLow = za * zb <= 0.0 ? 0.0 : std::min(std::abs(za), std::abs(zb));
                const double zHigh = std::max(std::abs(za), std::abs(zb));
                qMin = std::max(qMin, zLow * zLow);
                qMax = std::max(qMax, zHigh * zHigh);
                // Only a term that is the larger somewhere on the segment adds its slope.
                const bool radialActive = std::max(qa, qb) >= zLow * zLow;
                const bool axialActive = zHigh * zHigh >= qMin0;
                maxTermSlopeRange(radialActive, axialActive, 2.0 * line.dt[2] * za, 2.0 * line.dt[2] * zb, dqLow,
                                  dqHigh);
            }
            if (qMin >= 1.0) return {};
            fHigh = mFalloff.kernel.value(qMin);
            fLow = mFalloff.kernel.value(qMax);
            if (WithSlope) {
                // df/dk = K'(q)·dq/dk, with K'(q) in [K'(qMin), K'(qMax)] ⊆ (-∞, 0]
                // since every kernel's |K'| falls as q rises.
                const double kLow = mFalloff.kernel.derivative(qMin), kHigh = mFalloff.kernel.derivative(qMax);
                productRange(kLow, kHigh, dqLow, dqHigh, dLow, dHigh);
            }
        } else {
            const Vec3d ta = line.at(k0), tb = line.at(k1);
            Vec3d lo, hi;
            for (int i = 0; i < 3; ++i) {
                const double a = std::abs(ta[i]), b = std::abs(tb[i]);
                lo[i] = ta[i] * tb[i] <= 0.0 ? 0.0 : std::min(a, b);
                hi[i] = std::max(a, b);
                if (lo[i] >= 1.0) return {}; // outside the slab |t_i| ≤ 1 throughout: f = 0
            }
            const std::optional<TermInterval> term = mFalloff.interval(lo, hi);
            if (!term) return {};
            fLow = term->fLow;
            fHigh = term->fHigh;
            if (WithSlope) {
                dHigh = mFalloff.slopeBoundAlong(lo, hi, line.dt, *term);
                dLow = -dHigh;
                // Both bounds hold: keep the tighter end of each.
                double signedLow, signedHigh;
                if (mFalloff.signedSlopeAlong(ta, tb, line.dt, lo, *term, signedLow, signedHigh)) {
                    dLow = std::max(dLow, signedLow);
                    dHigh = std::min(dHigh, signedHigh);
                }
            }
        }
        // A hair of slack for rounding in the arithmetic above.
        const double weight = std::abs(mSignedWeight);
        SegmentBound bound;
        bound.high = mSignedWeight > 0.0 ? weight * (fHigh + 1e-12) : -weight * std::max(0.0, fLow - 1e-12);
        bound.low = mSignedWeight > 0.0 ? weight * std::max(0.0, fLow - 1e-12) : -weight * (fHigh + 1e-12);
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
        const int firstSlab = !mRound ? 0 : mFalloff.radialCount();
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
        if (!mRound && std::isfinite(mBallSquared)) {
            // A superellipse n ≠ 2 lies in a ball: a row or ray outside it
            // has nothing to evaluate (the larva's n = 2.5 rings).
            const int count = mFalloff.radialCount();
            double a = 0.0, b = 0.0, c = 0.0;
            for (int i = 0; i < count; ++i) {
                a += line.dt[i] * line.dt[i];
                b += line.t0[i] * line.dt[i];
                c += line.t0[i] * line.t0[i];
            }
            if (a > 0.0) {
                const double kv = -b / a, qv = c - b * b / a; // closest approach and its |t|²
                if (qv >= mBallSquared) return false;
                const double half = std::sqrt((mBallSquared - qv) / a);
                k0 = std::max(k0, kv - half);
                k1 = std::min(k1, kv + half);
            } else if (c >= mBallSquared) {
                return false;
            }
        }
        if (mRound) {
            const int count = mFalloff.radialCount();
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
            if (line.qv >= 1.0) return false; // f = K(q) is 0 for q ≥ 1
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
    Falloff mFalloff;
    double mSignedWeight;
    BBoxd mBounds;
    bool mRound;         // the gauge is Euclidean in the round components
    Vec3d mInvAxes;      // 1/a, 1/b, 1/c: how far t moves per world unit at most
    double mBallSquared; // a ball around the support, in gauge coordinates (non-round shapes)
};

} // namespace softvdb
