// Keys: gauges against the thesis's construction (the distance to the boundary
// along a ray, found by bisection), analytic gradients against central
// differences, frames, bounds and support.

#include "test_util.h"

#include <softvdb/field/Key.h>

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

using namespace softvdb;
using softvdb::test::allKernels;
using softvdb::test::allShapes;
using softvdb::test::lone;

namespace {

/// A lone key with the algebraic exponents (1, 2, 0.5): a crease on one axis.
Key makeKey(Shape shape, double n = 3.0, KernelType kernel = KernelType::Quartic)
{
    Key key = lone(shape, kernel, n);
    key.exponents = Vec3d(1.0, 2.0, 0.5);
    return key;
}

/// The thesis's boundary test for a local point: inside the shape |X/a|^n… ≤ 1.
bool insideBoundary(const Key& key, const Vec3d& local)
{
    const Vec3d t(local[0] / key.axes[0], local[1] / key.axes[1], local[2] / key.axes[2]);
    const auto p = [](double x, double n) { return std::pow(std::abs(x), n); };
    switch (key.shape) {
    case Shape::Sphere: return local.length() <= key.axes[0];
    case Shape::Superellipsoid: return p(t[0], key.n) + p(t[1], key.n) + p(t[2], key.n) <= 1.0;
    case Shape::Cylinder: return p(t[0], key.n) + p(t[1], key.n) <= 1.0 && std::abs(t[2]) <= 1.0;
    case Shape::Algebraic: break;
    }
    return false;
}

/// VR: the distance from the centre to the boundary along unit direction d, by bisection.
double influenceRadius(const Key& key, const Vec3d& d)
{
    double lo = 0.0, hi = 100.0;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (insideBoundary(key, d * mid) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

Vec3d randomUnit(std::mt19937& rng)
{
    std::normal_distribution<double> normal;
    Vec3d v(normal(rng), normal(rng), normal(rng));
    return v / v.length();
}

} // namespace

TEST(Key, GaugeEqualsDistanceOverInfluenceRadius)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> fraction(0.05, 1.2);
    for (Shape shape : {Shape::Sphere, Shape::Superellipsoid, Shape::Cylinder}) {
        for (double n : {0.5, 1.0, 2.0, 3.0, 10.0}) {
            const Key key = makeKey(shape, n);
            for (int i = 0; i < 200; ++i) {
                const Vec3d d = randomUnit(rng);
                const double vr = influenceRadius(key, d);
                const double r = fraction(rng) * vr;
                const double g = std::sqrt(key.squaredGauge(d * r));
                // Bisection to 1e-13 relative; the closed form is exact to rounding.
                EXPECT_NEAR(g, r / vr, 1e-9) << shapeName(shape) << " n=" << n;
            }
        }
    }
}

TEST(Key, ZeroOutsideBoxAndOnBoundary)
{
    for (Shape shape : allShapes()) {
        const Key key = makeKey(shape);
        EXPECT_EQ(key.localValue(Vec3d(key.axes[0] * 1.0001, 0, 0)), 0.0) << shapeName(shape);
        EXPECT_EQ(key.localValue(Vec3d(0, 0, key.axes[2] * 1.0001)), 0.0) << shapeName(shape);
        EXPECT_EQ(key.localValue(key.axes * 0.99), 0.0) << shapeName(shape); // corner, outside the shape
        EXPECT_DOUBLE_EQ(key.localValue(Vec3d(0.0)), 1.0) << shapeName(shape);
    }
}

TEST(Key, AlgebraicClosedForm)
{
    const Key key = makeKey(Shape::Algebraic);
    const Vec3d local(2.0, -3.0, 4.0);
    const double expected = 1.0 - (0.2 + 0.09 + std::sqrt(4.0 / 15.0));
    EXPECT_NEAR(key.localValue(local), expected, 1e-15);
}

TEST(Key, GradientMatchesCentralDifferences)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coordinate(-16.0, 16.0);
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    const std::vector<KernelType> kernels = allKernels();
    for (Shape shape : allShapes()) {
        for (double n : {1.5, 2.0, 3.0, 6.0}) {
            for (KernelType kernel : kernels) {
                Key key = makeKey(shape, n, kernel);
                key.center = Vec3d(1.0, -2.0, 3.0);
                key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
                key.sign = -1.0;
                key.weight = 1.7;
                if (shape == Shape::Algebraic) key.exponents = Vec3d(1.5, 2.0, 3.0);
                int tested = 0;
                for (int i = 0; i < 400 && tested < 60; ++i) {
                    const Vec3d x = key.center + Vec3d(coordinate(rng), coordinate(rng), coordinate(rng));
                    const Vec3d local = key.localFromWorld(x);
                    // Skip points near the support's edge and the cylinder's crease,
                    // where f is only C¹ (or C⁰ for algebraic keys).
                    const double q = key.squaredGauge(local);
                    if (q > 0.95 || q < 1e-4) continue;
                    if (shape == Shape::Cylinder) {
                        const double axial = std::pow(local[2] / key.axes[2], 2);
                        if (std::abs(axial - q) < 0.05 * q) continue;
                    }
                    const std::optional<Vec3d> g = key.gradient(x);
                    ASSERT_TRUE(g.has_value());
                    const double h = 1e-5;
                    Vec3d fd;
                    for (int a = 0; a < 3; ++a) {
                        Vec3d dx(0.0);
                        dx[a] = h;
                        fd[a] = (key.value(x + dx) - key.value(x - dx)) / (2.0 * h);
                    }
                    // O(h²) truncation with curvature ~1/a² plus 1e-16/h rounding.
                    EXPECT_NEAR((*g - fd).length(), 0.0, 1e-7 + 1e-6 * fd.length())
                        << shapeName(shape) << " n=" << n << " " << kernelName(kernel);
                    ++tested;
                }
                EXPECT_GT(tested, 20);
            }
        }
    }
}

TEST(Key, GradientUndefinedForSmallExponentOnAxisPlane)
{
    Key key = makeKey(Shape::Superellipsoid, 0.5);
    EXPECT_FALSE(key.gradient(Vec3d(0.0, 2.0, 3.0)).has_value());
    EXPECT_TRUE(key.gradient(Vec3d(1.0, 2.0, 3.0)).has_value());
    key.n = 2.0;
    EXPECT_EQ(*key.gradient(Vec3d(0.0)), Vec3d(0.0));
    EXPECT_EQ(*key.gradient(Vec3d(30.0, 0.0, 0.0)), Vec3d(0.0));
}

TEST(Key, RotationOrderIsXThenYThenZ)
{
    // Rz(90)·Ry(0)·Rx(90): Rx(90) sends local z to -y, then Rz(90) sends -y to +x.
    const Mat3d r = rotationFromDegrees(Vec3d(90.0, 0.0, 90.0));
    const Vec3d uc = r * Vec3d(0.0, 0.0, 1.0);
    EXPECT_NEAR((uc - Vec3d(1.0, 0.0, 0.0)).length(), 0.0, 1e-12);
    const Vec3d ua = r * Vec3d(1.0, 0.0, 0.0);
    EXPECT_NEAR((ua - Vec3d(0.0, 1.0, 0.0)).length(), 0.0, 1e-12);
}

TEST(Key, FrameFromAxesIsOrthonormalRightHanded)
{
    const Mat3d r = rotationFromAxes(Vec3d(2.0, 0.0, 0.0), Vec3d(1.0, 3.0, 0.0));
    EXPECT_NEAR((r.col(0) - Vec3d(1, 0, 0)).length(), 0.0, 1e-15);
    EXPECT_NEAR((r.col(1) - Vec3d(0, 1, 0)).length(), 0.0, 1e-15);
    EXPECT_NEAR((r.col(2) - Vec3d(0, 0, 1)).length(), 0.0, 1e-15);
    EXPECT_THROW(rotationFromAxes(Vec3d(1, 0, 0), Vec3d(2, 0, 0)), std::exception);
    EXPECT_THROW(rotationFromAxes(Vec3d(0.0), Vec3d(0, 1, 0)), std::exception);
}

TEST(Key, FrameFromAxesReadsBackToTheSameBits)
{
    // b nearly parallel to a: one Gram–Schmidt step would leave the pair
    // orthogonal only to ~30 ε, and reading the written frame would move it.
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 2000; ++trial) {
        const Vec3d a(u(random), u(random), u(random));
        const Vec3d b = a + Vec3d(u(random), u(random), u(random)) * std::pow(10.0, -4.0 * std::abs(u(random)));
        Mat3d first;
        try {
            first = rotationFromAxes(a, b);
        } catch (const std::exception&) {
            continue;
        }
        const Mat3d again = rotationFromAxes(first.col(0), first.col(1));
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) ASSERT_EQ(first.col(c)[r], again.col(c)[r]) << "trial " << trial;
        }
    }
    // A frame equal to the identity is not written, so it must be the
    // identity's bits: no −0 from an axis given as −0.
    for (const Mat3d& m :
         {rotationFromAxes(Vec3d(0.1, 0.0, -0.0), Vec3d(-0.0, 1.0, 0.0)), rotationFromDegrees(Vec3d(0.0, -0.0, 0.0))}) {
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) EXPECT_FALSE(m.col(c)[r] == 0.0 && std::signbit(m.col(c)[r])) << c << r;
        }
    }
}

TEST(Key, WorldBoundsHoldTheRotatedBox)
{
    Key key = makeKey(Shape::Superellipsoid);
    key.center = Vec3d(5.0, 6.0, 7.0);
    key.worldFromLocal = rotationFromDegrees(Vec3d(30.0, 40.0, 50.0));
    const BBoxd bounds = key.worldBounds();
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3d local((corner & 1 ? 1 : -1) * key.axes[0], (corner & 2 ? 1 : -1) * key.axes[1],
                          (corner & 4 ? 1 : -1) * key.axes[2]);
        const Vec3d world = key.center + key.worldFromLocal * local;
        for (int a = 0; a < 3; ++a) {
            EXPECT_GE(world[a], bounds.min()[a] - 1e-9);
            EXPECT_LE(world[a], bounds.max()[a] + 1e-9);
        }
    }
}

TEST(Key, ValidateRejectsBadValues)
{
    Key key = makeKey(Shape::Superellipsoid);
    EXPECT_NO_THROW(key.validate());
    Key bad = key;
    bad.axes[1] = 0.0;
    EXPECT_THROW(bad.validate(), std::exception);
    bad = key;
    bad.center[0] = NAN;
    EXPECT_THROW(bad.validate(), std::exception);
    bad = key;
    bad.sign = 0.0;
    EXPECT_THROW(bad.validate(), std::exception);
    bad = key;
    bad.weight = -1.0;
    EXPECT_THROW(bad.validate(), std::exception);
}

/// A bound on |∇(s·w·f)| over a world box: the kernel's slope over the
/// gauges the box can have (Kernel::maxSlope(gLow, gHigh)) times the gauge's
/// slope bound, so keys the box barely reaches count for little; 0 when the
/// box misses the support. Kept here: the renderer bounds along rays instead.
double boxGradientBound(const Key& key, const BBoxd& box)
{
    Vec3d lo, hi;
    key.gaugeRangesOver(box, lo, hi);
    for (int i = 0; i < 3; ++i)
        if (lo[i] >= 1.0) return 0.0;
    const std::optional<TermInterval> term = key.falloff().interval(lo, hi);
    if (!term) return 0.0;
    if (key.shape == Shape::Algebraic) {
        // ∂f/∂X_i = -n_i |t_i|^(n_i - 1) / a_i, and |t_i| < min(hi_i, 1) where f ≠ 0.
        if (key.exponents[0] < 1.0 || key.exponents[1] < 1.0 || key.exponents[2] < 1.0) return INFINITY;
        double sum = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double d = key.exponents[i] * power(std::min(hi[i], 1.0), key.exponents[i] - 1.0) / key.axes[i];
            sum += d * d;
        }
        return key.weight * std::sqrt(sum);
    }
    const double global = key.gradientBound();
    return std::isfinite(global) ? global / key.kernel.maxSlope() * key.kernel.maxSlope(term->gLow, term->gHigh)
                                 : global;
}

TEST(Key, GradientBoundsHoldEverywhere)
{
    // The global and the per-box bounds against the largest |∇f| found by
    // sampling: a bound may be loose, never low.
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.5, 6.0), angle(-180.0, 180.0);
    const std::vector<KernelType> kernels = allKernels();
    for (Shape shape : allShapes()) {
        for (double n : {1.0, 1.5, 2.0, 4.0}) {
            for (KernelType kernel : kernels) {
                Key key = makeKey(shape, n, kernel);
                key.exponents = Vec3d(1.0, 2.0, 3.0);
                key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
                key.weight = 1.3;
                const double global = key.gradientBound();
                for (int b = 0; b < 20; ++b) {
                    const Vec3d c = Vec3d(u(rng), u(rng), u(rng)) * 16.0;
                    const double half = size(rng);
                    const BBoxd box(c - Vec3d(half), c + Vec3d(half));
                    const double local = boxGradientBound(key, box);
                    EXPECT_LE(local, global * (1.0 + 1e-12));
                    for (int s = 0; s < 200; ++s) {
                        const Vec3d x = c + Vec3d(u(rng), u(rng), u(rng)) * half;
                        const std::optional<Vec3d> g = key.gradient(x);
                        if (!g) continue;
                        EXPECT_LE(g->length(), local * (1.0 + 1e-9))
                            << shapeName(shape) << " n=" << n << " " << kernelName(kernel);
                    }
                }
            }
        }
    }
}

TEST(Key, BoxRangesHoldTheFieldEverywhere)
{
    // Interval bounds over random boxes against the values sampled inside
    // them: loose is allowed, wrong is not; and a box that misses the support
    // says so.
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.2, 6.0), angle(-180.0, 180.0);
    const std::vector<KernelType> kernels = allKernels();
    int straddling = 0;
    for (Shape shape : allShapes()) {
        for (double n : {0.7, 1.0, 2.0, 4.0}) {
            for (KernelType kernel : kernels) {
                for (double sign : {1.0, -1.0}) {
                    Key key = makeKey(shape, n, kernel);
                    key.exponents = Vec3d(1.0, 2.0, n);
                    key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
                    key.weight = 1.3;
                    key.sign = sign;
                    for (int b = 0; b < 20; ++b) {
                        const Vec3d c = Vec3d(u(rng), u(rng), u(rng)) * 16.0;
                        const Vec3d half(size(rng), size(rng), size(rng));
                        const Key::BoxRange range = key.rangeOver(BBoxd(c - half, c + half));
                        EXPECT_LE(range.low, range.high);
                        double lo = INFINITY, hi = -INFINITY;
                        for (int s = 0; s < 300; ++s) {
                            const Vec3d x = c + Vec3d(u(rng) * half[0], u(rng) * half[1], u(rng) * half[2]);
                            const double v = key.value(x);
                            lo = std::min(lo, v);
                            hi = std::max(hi, v);
                            if (!range.reaches) {
                                EXPECT_EQ(v, 0.0) << shapeName(shape) << " n=" << n << " " << kernelName(kernel);
                            }
                        }
                        EXPECT_LE(range.low, lo) << shapeName(shape) << " n=" << n << " " << kernelName(kernel);
                        EXPECT_GE(range.high, hi) << shapeName(shape) << " n=" << n << " " << kernelName(kernel);
                        if (lo < hi) ++straddling;
                    }
                }
            }
        }
    }
    EXPECT_GT(straddling, 500); // the boxes do test the bounds, not only empty space
}

TEST(Key, BoxRangesAreTightOnSmallBoxes)
{
    // Shrinking the box about a point closes the interval on the value there.
    Key key = makeKey(Shape::Superellipsoid, 3.0);
    key.worldFromLocal = rotationFromDegrees(Vec3d(20.0, -35.0, 50.0));
    const Vec3d x(3.0, -2.0, 4.0);
    const double v = key.value(x);
    for (double half : {1e-1, 1e-2, 1e-3}) {
        const Key::BoxRange range = key.rangeOver(BBoxd(x - Vec3d(half), x + Vec3d(half)));
        EXPECT_TRUE(range.reaches);
        EXPECT_LT(range.high - range.low, 10.0 * half * key.gradientBound());
        EXPECT_LE(range.low, v);
        EXPECT_GE(range.high, v);
    }
}
