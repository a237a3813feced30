#include "softvdb/field/Key.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Libm.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Text.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace softvdb {

namespace {

// The frame of columns a, b and a × b, each −0 made +0 (x + 0 does that):
// the writer leaves out a frame equal to the identity, and reading it back
// must give the same bits.
Mat3d frameOf(const Vec3d& a, const Vec3d& b)
{
    const Vec3d zero(0.0);
    Mat3d m;
    m.setColumns(a + zero, b + zero, a.cross(b) + zero);
    return m;
}

} // namespace

Mat3d rotationFromDegrees(const Vec3d& degrees)
{
    const Vec3d r = degrees * (M_PI / 180.0);
    const double cx = libm::cos(r[0]), sx = libm::sin(r[0]);
    const double cy = libm::cos(r[1]), sy = libm::sin(r[1]);
    const double cz = libm::cos(r[2]), sz = libm::sin(r[2]);
    const Mat3d rx(1.0, 0.0, 0.0, 0.0, cx, -sx, 0.0, sx, cx);
    const Mat3d ry(cy, 0.0, sy, 0.0, 1.0, 0.0, -sy, 0.0, cy);
    const Mat3d rz(cz, -sz, 0.0, sz, cz, 0.0, 0.0, 0.0, 1.0);
    // The third column as u_a × u_b, as a frame read back gets it, so a
    // scene written and read again holds the same matrix to the bit.
    const Mat3d m = rz * ry * rx;
    return frameOf(m.col(0), m.col(1));
}

Vec3d unitDirection(const Vec3d& v)
{
    // Already unit to rounding: kept as it is, so normalising is idempotent.
    const double squared = v.lengthSqr();
    if (std::abs(squared - 1.0) <= 8.0 * std::numeric_limits<double>::epsilon()) return v;
    return v / std::sqrt(squared);
}

Mat3d rotationFromAxes(const Vec3d& axisA, const Vec3d& axisB)
{
    const double lengthA = axisA.length();
    if (!(lengthA > 0.0) || !isFinite(axisA)) throw InputError("frame axis a is zero or not finite");
    const Vec3d ua = unitDirection(axisA);
    // An orthonormal pair already (a frame written by softvdb) is kept as it
    // is: Gram–Schmidt would move it by an ulp on every round trip.
    const double tolerance = 8.0 * std::numeric_limits<double>::epsilon();
    Vec3d ub = std::abs(ua.dot(axisB)) <= tolerance ? axisB : axisB - ua * ua.dot(axisB);
    const double lengthB = ub.length();
    if (!(lengthB > 1e-12 * axisB.length()) || !isFinite(axisB)) {
        throw InputError("frame axis b is zero, not finite or parallel to axis a");
    }
    ub = unitDirection(ub);
    // When b is nearly parallel to a, one Gram–Schmidt step leaves an error of
    // ε·|b|/|b⊥|; a second one brings it to rounding, so that reading the
    // result back takes the kept branch above.
    for (int pass = 0; pass < 2 && std::abs(ua.dot(ub)) > tolerance; ++pass) {
        ub = unitDirection(ub - ua * ua.dot(ub));
    }
    return frameOf(ua, ub);
}

std::optional<std::string> keyIdProblem(std::string_view id)
{
    if (id.empty()) return "must not be empty";
    const std::optional<std::size_t> characters = utf8Characters(id);
    if (!characters) return "is not valid UTF-8";
    if (*characters > kMaxKeyIdLength) {
        return "is " + std::to_string(*characters) + " characters, more than the " + std::to_string(kMaxKeyIdLength)
            + " an id may";
    }
    for (const char c : id) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "must not hold control characters";
    }
    if (id == "ground") return "'ground' is the name outputs give the ground; choose another id";
    if (id.size() > 4 && id.compare(0, 4, "key_") == 0
        && id.find_first_not_of("0123456789", 4) == std::string_view::npos) {
        return "'" + std::string(id)
            + "' has the form key_<index>, the name outputs give keys without an id; choose another";
    }
    return std::nullopt;
}

void Key::validate() const
{
    const auto fail = [](const std::string& what) { throw InputError(what); };
    if (!id.empty()) {
        if (const std::optional<std::string> problem = keyIdProblem(id)) fail("id " + *problem);
    }
    const ShapeTraits& traits = shapeTraits(shape);
    if (!isFinite(center)) fail("center is not finite");
    for (int i = 0; i < 3; ++i) {
        if (!(axes[i] > 0.0) || !std::isfinite(axes[i])) fail("axes must be finite and > 0");
    }
    if (traits.takesN && !(n > 0.0 && std::isfinite(n))) fail("n must be finite and > 0");
    if (traits.takesExponents) {
        for (int i = 0; i < 3; ++i) {
            if (!(exponents[i] > 0.0) || !std::isfinite(exponents[i])) fail("exponents must be finite and > 0");
        }
    }
    if (sign != 1.0 && sign != -1.0) fail("sign must be 1 or -1");
    if (!(weight > 0.0) || !std::isfinite(weight)) fail("weight must be finite and > 0");
    if (!isFinite(color)) fail("color is not finite");
    if (velocity && !isFinite(*velocity)) fail("velocity is not finite");
    // What the maths derives from them must be finite too: the gauge map
    // (1/axis), the box, the kernel's normalisation, the largest term.
    const Mat3d gauge = gaugeFromWorld();
    for (int i = 0; i < 9; ++i) {
        if (!std::isfinite(gauge.asPointer()[i])) fail("axes are too small to invert (1/axis overflows)");
    }
    const BBoxd box = worldBounds();
    if (!isFinite(box.min()) || !isFinite(box.max())) fail("the key's box is not finite (centre or size too large)");
    if (!std::isfinite(kernel.value(0.0)) || !std::isfinite(kernel.maxSlope())) fail("the kernel is not finite");
    if (!std::isfinite(weight * kernel.maxSlope())) fail("weight is too large");
    const Mat3d gram = worldFromLocal.transpose() * worldFromLocal;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (std::abs(gram(i, j) - (i == j ? 1.0 : 0.0)) > 1e-9) fail("frame is not orthonormal");
        }
    }
}

Mat3d Key::gaugeFromWorld() const
{
    const Mat3d localFromWorld = worldFromLocal.transpose();
    Mat3d m;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) m(row, col) = localFromWorld(row, col) / axes[row];
    return m;
}

std::optional<Vec3d> Key::loneSurface(double magic) const
{
    const double level = magic / weight;
    if (sign < 0.0 || !(level < 1.0)) return std::nullopt;
    return falloff().surfaceAxes(axes, level);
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
    return falloff().squaredGauge(Vec3d(local[0] / axes[0], local[1] / axes[1], local[2] / axes[2]));
}

double Key::localValue(const Vec3d& local) const
{
    const Falloff f = falloff();
    return f.valueFromSquaredGauge(squaredGauge(local));
}

double Key::gradientBound() const { return falloff().gradientBound(axes, weight); }

double Key::value(const Vec3d& world) const
{
    // KeyEvaluator's arithmetic, so brute-force sums agree with the
    // rasteriser and the sampler to the last bit.
    return sign * weight * falloff().value(gaugeFromWorld() * (world - center));
}

void Key::gaugeRangesOver(const BBoxd& worldBox, Vec3d& lo, Vec3d& hi) const
{
    // t_i over the box: the centre's t_i ± the box's half-extents projected
    // on axis i.
    const Vec3d half = worldBox.extents() * 0.5;
    const Vec3d local = localFromWorld(worldBox.getCenter());
    for (int i = 0; i < 3; ++i) {
        const double reach = std::abs(worldFromLocal(0, i)) * half[0] + std::abs(worldFromLocal(1, i)) * half[1]
            + std::abs(worldFromLocal(2, i)) * half[2];
        const double tc = std::abs(local[i]) / axes[i], rt = reach / axes[i];
        lo[i] = std::max(0.0, tc - rt);
        hi[i] = tc + rt;
    }
}

Key::BoxRange Key::rangeOver(const BBoxd& worldBox) const
{
    Vec3d lo, hi;
    gaugeRangesOver(worldBox, lo, hi);
    // Outside a slab |t_i| ≤ 1: f is 0 throughout the box.
    for (int i = 0; i < 3; ++i)
        if (lo[i] >= 1.0) return {};
    const std::optional<TermInterval> term = falloff().interval(lo, hi);
    if (!term) return {};
    BoxRange range;
    range.reaches = true;
    // A hair of slack for the rounding of the arithmetic above.
    const double fLow = std::max(0.0, term->fLow - 1e-12);
    const double fHigh = std::min(1.0, term->fHigh + 1e-12);
    range.low = sign > 0.0 ? weight * fLow : -weight * fHigh;
    range.high = sign > 0.0 ? weight * fHigh : -weight * fLow;
    return range;
}

std::optional<Vec3d> Key::gradient(const Vec3d& world) const
{
    const Vec3d local = localFromWorld(world);
    const Vec3d t(local[0] / axes[0], local[1] / axes[1], local[2] / axes[2]);
    const std::optional<Vec3d> dT = falloff().gradient(t); // ∂f/∂t_i
    if (!dT) return std::nullopt;
    const Vec3d gradLocal((*dT)[0] / axes[0], (*dT)[1] / axes[1], (*dT)[2] / axes[2]);
    if (!isFinite(gradLocal)) return std::nullopt;
    return worldFromLocal * gradLocal * (sign * weight);
}

} // namespace softvdb
