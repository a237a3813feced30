// FieldSampler's binned queries against the brute-force sum over every key.

#include <softvdb/core/Simd.h>
#include <softvdb/field/BallPoints.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/grid/Mesh.h>

#include <gtest/gtest.h>

#include "test_util.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <mutex>
#include <random>

using namespace softvdb;
using softvdb::test::allKernels;
using softvdb::test::allShapes;

namespace {

std::vector<Key> randomKeys(int count, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> position(-40.0, 40.0), size(1.0, 12.0), angle(-180.0, 180.0);
    std::vector<Key> keys;
    const std::vector<Shape> shapes = allShapes();
    for (int i = 0; i < count; ++i) {
        Key key;
        key.shape = shapes[i % shapes.size()];
        key.center = Vec3d(position(rng), position(rng), position(rng));
        key.axes = key.shape == Shape::Sphere ? Vec3d(size(rng)) : Vec3d(size(rng), size(rng), size(rng));
        key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
        key.sign = i % 5 == 0 ? -1.0 : 1.0;
        key.color = Vec3d(i % 2, (i / 2) % 2, 0.5);
        keys.push_back(key);
    }
    return keys;
}

} // namespace

TEST(FieldSampler, ValueEqualsBruteForceSum)
{
    const std::vector<Key> keys = randomKeys(200, 3);
    const FieldSampler sampler(keys);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> position(-60.0, 60.0);
    int nonZero = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3d x(position(rng), position(rng), position(rng));
        double brute = 0.0;
        for (const Key& key : keys) brute += key.value(x);
        // Same terms in the same order: bit-identical.
        EXPECT_EQ(sampler.value(x), brute);
        nonZero += brute != 0.0;
    }
    EXPECT_GT(nonZero, 1000);
}

TEST(FieldSampler, GradientsAtManyPointsAreEachPointsGradientBitForBit)
{
    // Every shape and kernel, negative keys, exponents from 0.8 (gradients
    // undefined on axis planes) to 6, and crowds of small keys among big ones.
    std::vector<Key> keys = randomKeys(160, 11);
    const std::vector<KernelType> kernels = allKernels();
    const double exponents[] = {0.8, 1.0, 2.0, 2.5, 6.0};
    for (std::size_t i = 0; i < keys.size(); ++i) {
        keys[i].kernel = Kernel{kernels[i % kernels.size()]};
        keys[i].n = exponents[i % 5];
        if (keys[i].shape == Shape::Algebraic) keys[i].exponents = Vec3d(exponents[i % 5], 2.0, exponents[(i + 2) % 5]);
        if (i % 7 == 0) keys[i].axes *= 0.05;
    }
    const FieldSampler sampler(keys);
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> position(-70.0, 70.0), jitter(-0.4, 0.4);
    std::vector<Vec3d> points;
    // Runs around one place (as a mesh's vertices come), scattered points,
    // points beyond every key, and points on keys' axis planes.
    for (int run = 0; run < 300; ++run) {
        const Vec3d centre(position(rng), position(rng), position(rng));
        for (int j = 0; j < 40; ++j) points.push_back(centre + Vec3d(jitter(rng), jitter(rng), jitter(rng)) * 10.0);
    }
    for (int j = 0; j < 3000; ++j) points.emplace_back(position(rng), position(rng), position(rng));
    for (int j = 0; j < 200; ++j) points.emplace_back(1e3 + j, -1e3, 5.0);
    for (const Key& key : keys) {
        points.push_back(key.center);
        points.push_back(key.center + key.worldFromLocal * Vec3d(0.3 * key.axes[0], 0.0, 0.2 * key.axes[2]));
    }
    int undefined = 0, nonZero = 0;
    // Every vector path, and the scalar one, gives gradient()'s bits.
    for (const SimdPath path : {SimdPath::Scalar, SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
        if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) {
            std::cout << "not on this CPU: " << simdPathName(path) << "\n";
            continue;
        }
        setSimdPath(path);
        std::vector<std::optional<Vec3d>> batch(points.size());
        std::vector<int> visits(points.size(), 0);
        std::mutex lock;
        sampler.gradients(
            points.size(), [&](std::size_t i) { return points[i]; },
            [&](std::size_t i, const std::optional<Vec3d>& g) {
                const std::lock_guard<std::mutex> guard(lock);
                batch[i] = g;
                ++visits[i];
            });
        undefined = nonZero = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            ASSERT_EQ(visits[i], 1) << simdPathName(path) << " point " << i;
            const std::optional<Vec3d> one = sampler.gradient(points[i]);
            ASSERT_EQ(batch[i].has_value(), one.has_value()) << simdPathName(path) << " point " << i;
            if (!one) {
                ++undefined;
                continue;
            }
            nonZero += one->lengthSqr() > 0.0;
            EXPECT_EQ(std::memcmp(&*batch[i], &*one, sizeof(Vec3d)), 0)
                << simdPathName(path) << " point " << i << ": " << *batch[i] << " vs " << *one;
        }
    }
    setSimdPath(widestSimdPath());
    EXPECT_GT(undefined, 0);
    EXPECT_GT(nonZero, 1000);
}

TEST(FieldSampler, PointsInABallAreTheScalarTestsOnEveryPath)
{
    // Points inside, outside and exactly on the sphere (|d|² = r² in
    // doubles), a NaN, and counts that leave a part-full vector.
    const double centre[3] = {0.25, -1.0, 2.0};
    const double r2 = 0.5;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> offset(-1.0, 1.0);
    std::vector<double> x, y, z;
    for (int j = 0; j < 203; ++j) {
        x.push_back(centre[0] + offset(rng));
        y.push_back(centre[1] + offset(rng));
        z.push_back(centre[2] + offset(rng));
    }
    x[5] = centre[0] + 0.5, y[5] = centre[1] + 0.5, z[5] = centre[2]; // on the sphere: 0.25 + 0.25
    x[6] = NAN;
    std::vector<std::uint32_t> expected;
    for (std::size_t j = 0; j < x.size(); ++j) {
        const double dx = x[j] - centre[0], dy = y[j] - centre[1], dz = z[j] - centre[2];
        if (dx * dx + dy * dy + dz * dz <= r2) expected.push_back(std::uint32_t(j));
    }
    ASSERT_GT(expected.size(), 20u);
    ASSERT_LT(expected.size(), x.size() - 20);
    ASSERT_NE(std::find(expected.begin(), expected.end(), 5u), expected.end());
    for (const SimdPath path : {SimdPath::Scalar, SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
        if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) continue;
        for (const std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(7), x.size()}) {
            std::vector<std::uint32_t> hits(count);
            const std::size_t n = pointsInBall(centre, r2, count, x.data(), y.data(), z.data(), hits.data(), path);
            std::vector<std::uint32_t> want;
            for (const std::uint32_t j : expected)
                if (j < count) want.push_back(j);
            hits.resize(n);
            EXPECT_EQ(hits, want) << simdPathName(path) << ", " << count << " points";
        }
    }
}

TEST(FieldSampler, ACarvingKeyOwnsNoPointOfTheSurface)
{
    // Two positive keys blend and a negative one carves their join: there a
    // surface point's largest share |s w f| can be the carving key's, but
    // its owner (a matte's pick) is always a positive key.
    Key red, blue, hole;
    red.shape = Shape::Sphere;
    red.axes = Vec3d(4.0);
    red.center = Vec3d(0, 2, 0);
    blue.shape = Shape::Superellipsoid;
    blue.center = Vec3d(2.5, 2, 0);
    blue.axes = Vec3d(3, 2, 2);
    blue.n = 3.0;
    hole.shape = Shape::Sphere;
    hole.center = Vec3d(1, 3.5, 1);
    hole.axes = Vec3d(2.0);
    hole.sign = -1.0;
    const std::vector<Key> keys = {red, blue, hole};
    const FieldSampler sampler(keys);
    const double magic = 0.5;
    int largestShareIsTheHole = 0, points = 0;
    std::mt19937 rng(5);
    std::normal_distribution<double> normal;
    for (int r = 0; r < 4000; ++r) {
        // Bisection of F - M from the hole's centre outwards, where it crosses.
        Vec3d d(normal(rng), normal(rng), normal(rng));
        d.normalize();
        double a = 0.0, b = 6.0;
        const auto f = [&](double t) { return sampler.value(hole.center + d * t) - magic; };
        if (!(f(a) < 0.0 && f(b) < 0.0)) continue;
        double inside = -1.0;
        for (double t = 0.1; t < b; t += 0.1)
            if (f(t) > 0.0) {
                inside = t;
                break;
            }
        if (inside < 0.0) continue;
        b = inside;
        for (int i = 0; i < 60; ++i) (f(0.5 * (a + b)) < 0.0 ? a : b) = 0.5 * (a + b);
        const Vec3d p = hole.center + d * b;
        ++points;
        EXPECT_NE(sampler.owningKey(p), 2) << p;
        largestShareIsTheHole += sampler.dominantKey(p) == 2;
    }
    EXPECT_GT(points, 500);
    EXPECT_GT(largestShareIsTheHole, 0); // the case this is about occurs
}

TEST(FieldSampler, NormalOfASphereIsRadial)
{
    Key key;
    key.shape = Shape::Sphere;
    key.kernel = Kernel(KernelType::Wyvill);
    key.axes = Vec3d(10.0);
    key.center = Vec3d(1.0, 2.0, 3.0);
    const FieldSampler sampler({key});
    const Vec3d direction = Vec3d(1.0, -2.0, 0.5).unit();
    const Vec3d n = *sampler.normal(key.center + direction * 5.0, 1e-3);
    EXPECT_NEAR((n - direction).length(), 0.0, 1e-12);
}

TEST(FieldSampler, ColorIsBlendedByShare)
{
    Key a, b;
    a.shape = b.shape = Shape::Sphere;
    a.axes = b.axes = Vec3d(10.0);
    a.center = Vec3d(-2.0, 0.0, 0.0);
    b.center = Vec3d(2.0, 0.0, 0.0);
    a.color = Vec3d(1.0, 0.0, 0.0);
    b.color = Vec3d(0.0, 0.0, 1.0);
    const FieldSampler sampler({a, b});
    const Vec3d mid = sampler.color(Vec3d(0.0), Vec3d(0.5));
    EXPECT_NEAR(mid[0], 0.5, 1e-12);
    EXPECT_NEAR(mid[2], 0.5, 1e-12);
    const Vec3d nearA = sampler.color(Vec3d(-5.0, 0.0, 0.0), Vec3d(0.5));
    EXPECT_GT(nearA[0], nearA[2]);
    EXPECT_EQ(sampler.color(Vec3d(100.0), Vec3d(0.25)), Vec3d(0.25));
}

// Keys of one colour: the sampler says so, and a mesh's vertices take that
// colour exactly (the blend's sums are not taken); another colour on one key
// and the blend comes back.
TEST(FieldSampler, OneColourForEveryKeyIsThatColour)
{
    Key a, b;
    a.shape = b.shape = Shape::Sphere;
    a.axes = b.axes = Vec3d(3.0);
    a.center = Vec3d(-1.0, 0.0, 0.0);
    b.center = Vec3d(1.5, 0.2, 0.0);
    a.color = b.color = Vec3d(0.3, 0.6, 0.9);
    const FieldSampler same({a, b});
    ASSERT_TRUE(same.sharedColor());
    EXPECT_EQ(*same.sharedColor(), a.color);
    EXPECT_TRUE(same.contributes(Vec3d(0.0)));
    EXPECT_FALSE(same.contributes(Vec3d(10.0, 0.0, 0.0)));
    EXPECT_FALSE(same.contributes(Vec3d(-4.1, 0.0, 0.0)));
    Mesh mesh;
    mesh.points = {openvdb::Vec3s(0.0f, 0.5f, 0.0f), openvdb::Vec3s(-4.1f, 0.0f, 0.0f), openvdb::Vec3s(40.0f)};
    colorMesh(mesh, same, 1.0, 0.25);
    EXPECT_EQ(mesh.colors[0], openvdb::Vec3s(a.color));
    EXPECT_EQ(mesh.colors[1], openvdb::Vec3s(a.color)); // outside every support, the nearest point's
    EXPECT_EQ(mesh.colors[2], openvdb::Vec3s(0.8f));    // nothing near: the default
    b.color = Vec3d(0.3, 0.6, 0.8);
    EXPECT_FALSE(FieldSampler({a, b}).sharedColor());
    EXPECT_FALSE(FieldSampler({}).sharedColor());
}

TEST(FieldSampler, ColorSharpnessWeighsByAPowerOfTheShare)
{
    Key a, b;
    a.shape = b.shape = Shape::Sphere;
    a.axes = Vec3d(10.0);
    b.axes = Vec3d(6.0);
    a.center = Vec3d(-2.0, 0.0, 0.0);
    b.center = Vec3d(3.0, 1.0, 0.0);
    b.sign = -1.0; // a share is |term|: negative keys colour too
    a.color = Vec3d(1.0, 0.0, 0.0);
    b.color = Vec3d(0.0, 0.0, 1.0);
    const FieldSampler both({a, b}), onlyA({a}), onlyB({b});
    for (const Vec3d x : {Vec3d(0.0), Vec3d(1.0, 0.5, -1.0), Vec3d(2.5, 1.0, 0.5)}) {
        const double sa = std::abs(onlyA.value(x)), sb = std::abs(onlyB.value(x));
        ASSERT_GT(sa, 0.0);
        ASSERT_GT(sb, 0.0);
        for (const double p : {0.5, 1.0, 2.0, 7.0}) {
            const double wa = std::pow(sa, p), wb = std::pow(sb, p);
            const Vec3d c = both.color(x, Vec3d(0.5), p);
            EXPECT_NEAR(c[0], wa / (wa + wb), 1e-12) << p;
            EXPECT_NEAR(c[2], wb / (wa + wb), 1e-12) << p;
            EXPECT_EQ(c[1], 0.0);
        }
        // The largest p gives the dominant key's colour, without overflow for
        // shares far from 1.
        const Vec3d sharp = both.color(x, Vec3d(0.5), 64.0);
        EXPECT_NEAR(sa > sb ? sharp[0] : sharp[2], 1.0, 1e-3 + std::pow(std::min(sa, sb) / std::max(sa, sb), 64.0));
    }
    Key heavy = a, light = b;
    heavy.weight = 1e6;
    light.weight = 1e6;
    light.sign = 1.0;
    const Vec3d c = FieldSampler({heavy, light}).color(Vec3d(0.0), Vec3d(0.5), 64.0);
    EXPECT_TRUE(std::isfinite(c[0]) && std::isfinite(c[2]));
    EXPECT_NEAR(c[0] + c[2], 1.0, 1e-12);
}

TEST(FieldSampler, EmptyScene)
{
    const FieldSampler sampler({});
    EXPECT_EQ(sampler.value(Vec3d(0.0)), 0.0);
}
