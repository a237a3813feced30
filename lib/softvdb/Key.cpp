#include "softvdb/Key.h"

#include "softvdb/Error.h"
#include "softvdb/KeyEvaluator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace softvdb {

namespace {

struct ShapeNameEntry { Shape shape; std::string_view name; };
constexpr std::array<ShapeNameEntry, 4> kShapeNames{{
    {Shape::Sphere, "sphere"},
    {Shape::Superellipsoid, "superellipsoid"},
    {Shape::Cylinder, "cylinder"},
    {Shape::Algebraic, "algebraic"},
}};

inline double signOf(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }


/// Σ |t_i|^n over the first `count` components; the superellipse sum.
inline double superSum(const Vec3d& t, double n, int count)
{
    double s = 0.0;
    for (int i = 0; i < count; ++i) s += absPower(t[i], n);
    return s;
}

/// q = g² from the superellipse sum s = gⁿ.
inline double squaredGaugeOf(double s, double n)
{
    return power(s, 2.0 / n);
}

/// ∂q/∂t_i for q = (Σ |t_j|^n)^(2/n), over the first `count` components; 
/// t_i = X_i / axis_i, so the caller divides by the axis.
inline Vec3d squaredGaugeDerivative(const Vec3d& t, double s, double n, int count)
{
    Vec3d d(0.0);
    if (n == 2.0) {
        for (int i = 0; i < count; ++i) d[i] = 2.0 * t[i];
        return d;
    }
    const double scale = 2.0 * std::pow(s, 2.0 / n - 1.0);
    for (int i = 0; i < count; ++i) {
        d[i] = scale * std::pow(std::abs(t[i]), n - 1.0) * signOf(t[i]);
    }
    return d;
}

inline bool isFinite(const Vec3d& v)
{
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

} // namespace

std::string_view shapeName(Shape shape)
{
    for (const auto& entry : kShapeNames) if (entry.shape == shape) return entry.name;
    return "unknown";
}

std::optional<Shape> shapeFromName(std::string_view name)
{
    for (const auto& entry : kShapeNames) if (entry.name == name) return entry.shape;
    return std::nullopt;
}

KernelType defaultKernel(Shape shape)
{
    return shape == Shape::Sphere ? KernelType::Wyvill : KernelType::Quartic;
}

Mat3d rotationFromDegrees(const Vec3d& degrees)
{
    const Vec3d r = degrees * (M_PI / 180.0);
    const double cx = std::cos(r[0]), sx = std::sin(r[0]);
    const double cy = std::cos(r[1]), sy = std::sin(r[1]);
    const double cz = std::cos(r[2]), sz = std::sin(r[2]);
    const Mat3d rx(1.0, 0.0, 0.0, 0.0, cx, -sx, 0.0, sx, cx);
    const Mat3d ry(cy, 0.0, sy, 0.0, 1.0, 0.0, -sy, 0.0, cy);
    const Mat3d rz(cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0);
    return rz * ry * rx;
}

Mat3d rotationFromAxes(const Vec3d& axisA, const Vec3d& axisB)
{
    const double lengthA = axisA.length();
    if (!(lengthA > 0.0) || !isFinite(axisA)) throw InputError("frame axis a is zero or not finite");
    const Vec3d ua = axisA / lengthA;
    Vec3d ub = axisB - ua * ua.dot(axisB);
    const double lengthB = ub.length();
    if (!(lengthB > 1e-12 * axisB.length()) || !isFinite(axisB)) {
        throw InputError("frame axis b is zero, not finite or parallel to axis a");
    }
    ub /= lengthB;
    Mat3d m;
    m.setColumns(ua, ub, ua.cross(ub));
    return m;
}

void Key::validate() const
{
    const auto fail = [](const std::string& what) { throw InputError(what); };
    if (!isFinite(center)) fail("center is not finite");
    for (int i = 0; i < 3; ++i) {
        if (!(axes[i] > 0.0) || !std::isfinite(axes[i])) fail("axes must be finite and > 0");
    }
    if ((shape == Shape::Superellipsoid || shape == Shape::Cylinder) && !(n > 0.0 && std::isfinite(n))) {
        fail("n must be finite and > 0");
    }
    if (shape == Shape::Algebraic) {
        for (int i = 0; i < 3; ++i) {
            if (!(exponents[i] > 0.0) || !std::isfinite(exponents[i])) fail("exponents must be finite and > 0");
        }
    }
    if (sign != 1.0 && sign != -1.0) fail("sign must be 1 or -1");
    if (!(weight > 0.0) || !std::isfinite(weight)) fail("weight must be finite and > 0");
    if (!isFinite(color)) fail("color is not finite");
    const Mat3d gram = worldFromLocal.transpose() * worldFromLocal;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (std::abs(gram(i, j) - (i == j ? 1.0 : 0.0)) > 1e-9) fail("frame is not orthonormal");
        }
    }
}

BBoxd Key::worldBounds() const
{
    Vec3d halfSize(0.0);
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) halfSize[row] += std::abs(worldFromLocal(row, col)) * axes[col];
    }
    return BBoxd(center - halfSize, center + halfSize);
}

double Key::squaredGauge(const Vec3d& local) const
{
    return squaredGaugeAt(shape, n, exponents, Vec3d(local[0] / axes[0], local[1] / axes[1], local[2] / axes[2]));
}

double Key::localValue(const Vec3d& local) const
{
    return valueFromSquaredGauge(shape, kernel, squaredGauge(local));
}

double Key::gradientBound() const
{
    const double minAxis = std::min({axes[0], axes[1], axes[2]});
    if (shape == Shape::Algebraic) {
        if (exponents[0] < 1.0 || exponents[1] < 1.0 || exponents[2] < 1.0) return INFINITY;
        const Vec3d slope(exponents[0] / axes[0], exponents[1] / axes[1], exponents[2] / axes[2]);
        return weight * slope.length();
    }
    // The gauge is the ℓⁿ norm of (X/a, Y/b, Z/c); its gradient has unit dual
    // norm, whose Euclidean length is at most d^(1/n - 1/2) for n < 2 and 1 for n ≥ 2.
    const auto normSlope = [&](double dimensions) {
        return std::pow(dimensions, std::max(0.0, 1.0 / n - 0.5));
    };
    double gaugeSlope = 1.0 / minAxis;  // sphere
    if (shape == Shape::Superellipsoid) {
        if (n < 1.0) return INFINITY;
        gaugeSlope = normSlope(3.0) / minAxis;
    } else if (shape == Shape::Cylinder) {
        if (n < 1.0) return INFINITY;
        gaugeSlope = std::max(normSlope(2.0) / std::min(axes[0], axes[1]), 1.0 / axes[2]);
    }
    return weight * kernel.maxSlope() * gaugeSlope;
}

double Key::value(const Vec3d& world) const
{
    // The same arithmetic as the rasteriser and the sampler, so brute-force
    // sums agree with them to the last bit.
    return KeyEvaluator(*this).value(world);
}

Key::BoxRange Key::rangeOver(const BBoxd& worldBox) const
{
    // t_i over the box: the centre's t_i ± the box's half-extents projected
    // on axis i, so |t_i| lies in [lo_i, hi_i].
    const Vec3d half = worldBox.extents() * 0.5;
    const Vec3d local = localFromWorld(worldBox.getCenter());
    Vec3d lo, hi;
    for (int i = 0; i < 3; ++i) {
        const double reach = std::abs(worldFromLocal(0, i)) * half[0] + std::abs(worldFromLocal(1, i)) * half[1]
                             + std::abs(worldFromLocal(2, i)) * half[2];
        const double tc = std::abs(local[i]) / axes[i], rt = reach / axes[i];
        lo[i] = std::max(0.0, tc - rt);
        hi[i] = tc + rt;
        // Outside the slab |t_i| ≤ 1: f is 0 throughout the box.
        if (lo[i] >= 1.0) return {};
    }

    const std::optional<TermInterval> term = termInterval(shape, kernel, n, exponents, lo, hi);
    if (!term) return {};
    BoxRange range;
    range.reaches = true;
    double fLow = term->fLow, fHigh = term->fHigh;
    if (shape == Shape::Algebraic) {
        // ∂f/∂X_i = -n_i |t_i|^(n_i - 1) / a_i, and |t_i| < min(hi_i, 1) where f ≠ 0.
        range.slope = INFINITY;
        if (exponents[0] >= 1.0 && exponents[1] >= 1.0 && exponents[2] >= 1.0) {
            double sum = 0.0;
            for (int i = 0; i < 3; ++i) {
                const double d = exponents[i] * power(std::min(hi[i], 1.0), exponents[i] - 1.0) / axes[i];
                sum += d * d;
            }
            range.slope = weight * std::sqrt(sum);
        }
    } else {
        const double global = gradientBound();
        range.slope = std::isfinite(global) ? global / kernel.maxSlope() * kernel.maxSlope(term->gLow, term->gHigh) : global;
    }
    // A hair of slack for the rounding of the arithmetic above.
    fLow = std::max(0.0, fLow - 1e-12);
    fHigh = std::min(1.0, fHigh + 1e-12);
    range.low = sign > 0.0 ? weight * fLow : -weight * fHigh;
    range.high = sign > 0.0 ? weight * fHigh : -weight * fLow;
    return range;
}

std::optional<Vec3d> Key::gradient(const Vec3d& world) const
{
    const Vec3d local = localFromWorld(world);
    const Vec3d t(local[0] / axes[0], local[1] / axes[1], local[2] / axes[2]);
    Vec3d dT(0.0);  // ∂f/∂t_i; divided by the axes below

    switch (shape) {
    case Shape::Sphere: {
        const double q = t.lengthSqr();
        if (q >= 1.0) return Vec3d(0.0);
        dT = t * (2.0 * kernel.derivative(q));
        break;
    }
    case Shape::Superellipsoid:
    case Shape::Cylinder: {
        const int count = shape == Shape::Cylinder ? 2 : 3;
        const double s = superSum(t, n, count);
        const double radial = squaredGaugeOf(s, n);
        const double axial = shape == Shape::Cylinder ? t[2] * t[2] : 0.0;
        const double q = std::max(radial, axial);
        if (q >= 1.0) return Vec3d(0.0);
        if (q == 0.0) {
            // At the centre ∇q = 2g∇g vanishes for n ≥ 1; for n < 1, ∇g is
            // unbounded there and the limit depends on the direction.
            if (n >= 1.0) return Vec3d(0.0);
            return std::nullopt;
        }
        if (radial >= axial) {
            dT = squaredGaugeDerivative(t, s, n, count);
        } else {
            dT = Vec3d(0.0, 0.0, 2.0 * t[2]);
        }
        dT *= kernel.derivative(q);
        break;
    }
    case Shape::Algebraic: {
        double sum = 0.0;
        for (int i = 0; i < 3; ++i) sum += absPower(t[i], exponents[i]);
        if (sum >= 1.0) return Vec3d(0.0);
        for (int i = 0; i < 3; ++i) {
            const double e = exponents[i];
            dT[i] = e == 2.0 ? -2.0 * t[i] : -e * std::pow(std::abs(t[i]), e - 1.0) * signOf(t[i]);
        }
        break;
    }
    }

    const Vec3d gradLocal(dT[0] / axes[0], dT[1] / axes[1], dT[2] / axes[2]);
    if (!isFinite(gradLocal)) return std::nullopt;
    return worldFromLocal * gradLocal * (sign * weight);
}

} // namespace softvdb
