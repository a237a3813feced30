#pragma once
/// @file Key.h
/// @brief A key point and its bounded field f (docs/model.md §1–§4).
///
/// Local coordinates of a world point x are (X, Y, Z) = Rᵀ (x - p), where the
/// columns of R = worldFromLocal are the key's axes u_a, u_b, u_c.
///
/// Gauge keys (f = K(g²) for g ≤ 1, else 0):
///   sphere          g = r / R
///   superellipsoid  g = ( |X/a|^n + |Y/b|^n + |Z/c|^n )^(1/n)
///   cylinder        g = max( ( |X/a|^n + |Y/b|^n )^(1/n), |Z/c| )
/// Algebraic keys:
///   f = max(0, 1 - ( |X/a|^n1 + |Y/b|^n2 + |Z/c|^n3 ))
///
/// Every f is exactly 0 outside the box |X| ≤ a, |Y| ≤ b, |Z| ≤ c. The key adds
/// sign · weight · f to the scene's field.

#include "softvdb/core/Math.h"
#include "softvdb/field/Falloff.h"

#include "softvdb/field/Kernel.h"
#include "softvdb/field/Shape.h"
#include <string>

#include <optional>
#include <string_view>

namespace softvdb {

/// World-from-local rotation for rotations in degrees about world x, then y,
/// then z: Rz(Rc) · Ry(Rb) · Rx(Ra) (docs/model.md §4).
Mat3d rotationFromDegrees(const Vec3d& degrees);
/// v / |v|, or v itself when it is unit to within rounding (so that a
/// direction normalised, written and read again stays the same to the bit).
Vec3d unitDirection(const Vec3d& v);

/// World-from-local rotation from two axis vectors, Gram–Schmidt
/// orthonormalised, u_c = u_a × u_b. Throws InputError for parallel or zero vectors.
Mat3d rotationFromAxes(const Vec3d& axisA, const Vec3d& axisB);

/// What is wrong with a key id, or nothing: it must be non-empty, valid
/// UTF-8 of at most kMaxKeyIdLength characters without control characters,
/// and neither `ground` nor `key_<digits>`, the names outputs give the
/// ground and keys without an id (Cryptomatte would give two objects one
/// name).
std::optional<std::string> keyIdProblem(std::string_view id);

/// One key point. A plain value type; validate() checks the invariants.
struct Key
{
    Shape shape = Shape::Superellipsoid;
    Kernel kernel{KernelType::Quartic};
    Vec3d center{0.0};                        ///< p, world units
    Mat3d worldFromLocal = Mat3d::identity(); ///< columns u_a, u_b, u_c (orthonormal)
    Vec3d axes{1.0};                          ///< half-extents (a, b, c), world units
    double n = 2.0;                           ///< gauge exponent (superellipsoid, cylinder)
    Vec3d exponents{2.0};                     ///< (n1, n2, n3), algebraic only
    double sign = 1.0;                        ///< +1 or -1
    double weight = 1.0;                      ///< w > 0
    Vec3d color{0.8};                         ///< linear RGB
    /// A name, unique within a frame's keys: what a Cryptomatte matte picks
    /// and what matches a key across frames. Empty: the key has none, and
    /// outputs call it key_<index>.
    std::string id;
    int sourceLine = 0; ///< line in the scene file, for messages (0: none)
    /// A particle's own velocity, world units per second: in a still scene
    /// the key moves along it (motion blur, v, the motion pass) without a
    /// partner in another frame. Scene files do not set it.
    std::optional<Vec3d> velocity;

    /// Throws InputError naming the first broken invariant (non-finite values,
    /// axes ≤ 0, n ≤ 0, sign not ±1, weight ≤ 0, axes not orthonormal).
    void validate() const;

    /// Local coordinates (X, Y, Z) of a world point.
    Vec3d localFromWorld(const Vec3d& world) const { return worldFromLocal.transpose() * (world - center); }

    /// The term's shape, kernel and exponents: the maths of Falloff.h.
    Falloff falloff() const { return Falloff{shape, kernel, n, exponents}; }

    /// Gauge coordinates t = diag(1/a, 1/b, 1/c) · Rᵀ per world unit: the
    /// matrix that takes x - p to t.
    Mat3d gaugeFromWorld() const;

    /// The axis-aligned world box that holds the key's box.
    BBoxd worldBounds() const;

    /// The half-extents, along its own axes, of the surface this key makes
    /// alone at `magic`: the reach scaled by the shape's factor at the level
    /// M/w. Nothing for a negative key or one that never exceeds the magic.
    std::optional<Vec3d> loneSurface(double magic) const;

    /// g² at local coordinates for the gauge shapes (sphere, superellipsoid,
    /// cylinder); for algebraic keys the density sum Σ |X_i/a_i|^n_i.
    double squaredGauge(const Vec3d& local) const;

    /// f at local coordinates (unsigned, unweighted), in [0, 1].
    double localValue(const Vec3d& local) const;

    /// sign · weight · f at a world point, with the arithmetic of
    /// KeyEvaluator (for hot loops build one of those instead).
    double value(const Vec3d& world) const;

    /// An upper bound on |∇(sign · weight · f)| anywhere, in 1 / world units:
    /// weight · max|dK/dg| · max|∇g|, with |∇g| ≤ d^max(0, 1/n - 1/2) / min axis
    /// for a gauge that is a norm (n ≥ 1; d = 3, or 2 for the cylinder's radial term), and
    /// |∇f| ≤ |(n1/a, n2/b, n3/c)| for algebraic keys with exponents ≥ 1.
    /// Infinite for exponents < 1, whose gradient is unbounded near the axis planes.
    double gradientBound() const;

    /// What the key can contribute inside a world box, from interval
    /// arithmetic on its gauge: each gauge coordinate t_i = (Rᵀ(x - p))_i / axis_i
    /// ranges over an interval on the box, and the gauge (or density sum) is
    /// monotone in every |t_i|.
    struct BoxRange
    {
        bool reaches = false; ///< false: f = 0 throughout the box (and the rest is 0)
        double low = 0.0;     ///< ≤ sign · weight · f anywhere in the box
        double high = 0.0;    ///< ≥ sign · weight · f anywhere in the box
    };
    BoxRange rangeOver(const BBoxd& worldBox) const;

    /// The ranges of |t_i| over a world box: lo_i ≤ |t_i| ≤ hi_i anywhere in it.
    void gaugeRangesOver(const BBoxd& worldBox, Vec3d& lo, Vec3d& hi) const;

    /// ∇(sign · weight · f) at a world point, in 1 / world units, from the
    /// analytic derivative (docs/model.md §3). Returns nothing where the derivative is
    /// undefined (an exponent < 1 on an axis plane, the exact centre of a key
    /// whose gradient diverges there); callers fall back to central
    /// differences. On the cylinder's crease (both terms equal) it takes the
    /// radial term's. Outside the key's support the gradient is 0.
    std::optional<Vec3d> gradient(const Vec3d& world) const;
};

} // namespace softvdb
