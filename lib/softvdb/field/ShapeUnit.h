#pragma once
/// @file ShapeUnit.h
/// @brief What every shape unit (field/shapes/*.h) is made of: the list of
/// shapes, how a shape describes its parameters to the scene reader and
/// writer, and the interval maths the units share.
///
/// A shape unit is a struct with its traits (kShape, kName, kSize, kTakesN,
/// kTakesExponents, kHasKernel, kDefaultKernel) and static functions of a
/// falloff F (its kernel, n and exponents) and gauge coordinates t:
///   round(f), radialCount, supportBallSquared(f)   the shape's geometry
///   squaredGauge(f, t), valueFromSquaredGauge(f, q), value(f, t)
///   interval(f, lo, hi)          f's range where each |t_i| ∈ [lo_i, hi_i]
///   slopeBoundAlong, signedSlopeAlong   |df/dk| and df/dk along a line
///   gradient(f, t)               ∂f/∂t_i
///   gaugeSlopeBound(f, axes)     max |∇g| per world unit (∞ if unbounded)
///   surfaceAxes(f, axes, level)  the half-extents of the lone key's level set f = level
/// The rule every bound rests on: the gauge (or density sum) is monotone in
/// every |t_i| and f falls as it rises, so the ends of each |t_i|'s range
/// bound f.

#include "softvdb/core/Libm.h"
#include "softvdb/field/Kernel.h"

#include <algorithm>
#include <cmath>

namespace softvdb {

/// Every shape; a new one is an enumerator here, its unit and a line in
/// withShape (Shape.h).
enum class Shape { Sphere, Superellipsoid, Cylinder, Algebraic };

/// How a shape's size is given in scene files.
enum class ShapeSize { Radius, Axes };

/// s^p for s ≥ 0, with the powers the common exponents need (n = 1, 1.5, 2,
/// 2.5 — the larva's rings — 3, 4) kept free of pow(), which costs as much as
/// the rest of a key's value.
inline double power(double s, double p)
{
    if (p == 2.0) return s * s;
    if (p == 1.0) return s;
    if (p == 2.5) return s * s * std::sqrt(s);
    if (p == 0.5) return std::sqrt(s);
    if (p == 4.0) {
        const double s2 = s * s;
        return s2 * s2;
    }
    if (p == 1.5) return s * std::sqrt(s);
    if (p == 3.0) return s * s * s;
    if (p == 0.25) return std::sqrt(std::sqrt(s));
    return libm::pow(s, p);
}

/// |x|^e.
inline double absPower(double x, double e) { return power(std::abs(x), e); }

/// The range [low, high] of a·b for a in [aLow, aHigh] and b in [bLow, bHigh].
inline void productRange(double aLow, double aHigh, double bLow, double bHigh, double& low, double& high)
{
    const double p[4] = {aLow * bLow, aLow * bHigh, aHigh * bLow, aHigh * bHigh};
    low = std::min({p[0], p[1], p[2], p[3]});
    high = std::max({p[0], p[1], p[2], p[3]});
}

/// dq/dk's range for g² = max(r², t_z²) over a window: [low, high] holds the
/// radial term's and becomes the union with the axial term's, whose slopes
/// at the window's ends are za and zb, each term counted only where it can
/// be the larger one.
inline void maxTermSlopeRange(bool radialActive, bool axialActive, double za, double zb, double& low, double& high)
{
    if (!radialActive) {
        low = INFINITY;
        high = -INFINITY;
    }
    if (axialActive) {
        low = std::min({low, za, zb});
        high = std::max({high, za, zb});
    }
}

/// f's range (unsigned, unweighted) where every |t_i| lies in [lo_i, hi_i],
/// with the range [gLow, gHigh] of the gauge it came from (for algebraic keys
/// of the density sum): each is monotone in every |t_i|.
struct TermInterval
{
    double fLow, fHigh, gLow, gHigh;
    /// Gauge shapes only: the range of the superellipse sum S = Σ |t_i|ⁿ over
    /// the radial components and of its norm r = S^(1/n) (g but for the
    /// cylinder's axial term).
    double sLow = 0.0, sHigh = 0.0, rLow = 0.0, rHigh = 0.0;
};

inline double signOf(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

} // namespace softvdb
