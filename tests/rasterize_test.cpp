// The rasteriser against brute force at every voxel, its sparsity, its
// determinism across thread counts, and its refusal of scenes too big to fit.

#include "test_util.h"

#include <softvdb/core/Simd.h>
#include <softvdb/grid/Rasterize.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace softvdb;
using namespace softvdb::test;

TEST(Rasterize, EveryVoxelEqualsTheBruteForceSum)
{
    const std::vector<Key> keys = mixedScene();
    const double h = 0.4;
    RasterSettings settings;
    settings.voxelSize = h;
    const openvdb::FloatGrid::Ptr field = buildField(keys, settings);
    EXPECT_EQ(field->getName(), "field");
    EXPECT_EQ(field->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(field->background(), 0.0f);

    const auto accessor = field->getConstAccessor();
    const openvdb::CoordBBox box = indexBoxOf(keys, h);
    std::size_t checked = 0, nonZero = 0;
    for (auto it = box.begin(); it != box.end(); ++it) {
        const openvdb::Coord ijk = *it;
        const Vec3d x = Vec3d(ijk.x(), ijk.y(), ijk.z()) * h;
        double brute = 0.0, magnitude = 0.0;
        for (const Key& key : keys) {
            const double v = key.value(x);
            brute += v;
            magnitude += std::abs(v);
        }
        // Each key's term is rounded to float and the terms summed in float:
        // a few float epsilons of the summed magnitudes.
        EXPECT_NEAR(accessor.getValue(ijk), brute, 4e-7 * (magnitude + 1e-30) * keys.size()) << ijk;
        // Active exactly where some key contributes.
        EXPECT_EQ(accessor.isValueOn(ijk), magnitude > 0.0) << ijk;
        ++checked;
        nonZero += magnitude > 0.0;
    }
    EXPECT_GT(nonZero, checked / 20);
}

// Spheres take their own row loop (every voxel of a leaf's row tried, the
// kernel's unit called straight): for every kernel, a rotated, off-grid,
// negative or small sphere is its exact term at every voxel of its box, and
// active exactly where that term is not 0.
TEST(Rasterize, SpheresAndEllipsoidsOfEveryKernelAreTheirExactTerm)
{
    // Spheres and ellipsoids (superellipsoids of n = 2, anisotropic
    // particles) take a path of their own: every voxel of a row is tried.
    for (const KernelType kernel : allKernels())
        for (const Shape shape : {Shape::Sphere, Shape::Superellipsoid})
            for (const double radius : {0.3, 2.7}) {
                Key key = lone(shape, kernel, 2.0);
                key.axes = shape == Shape::Sphere ? Vec3d(radius) : Vec3d(radius, 0.4 * radius, 1.3 * radius);
                key.center = Vec3d(0.137, -0.291, 0.05);
                key.worldFromLocal = rotationFromDegrees(Vec3d(17.0, -33.0, 71.0));
                key.sign = radius < 1.0 ? -1.0 : 1.0;
                key.weight = 0.7;
                const double h = 0.1;
                const openvdb::FloatGrid::Ptr grid = rasterizeKey(key, h);
                const auto accessor = grid->getConstAccessor();
                const openvdb::CoordBBox box = keyIndexBounds(key, h);
                std::size_t on = 0;
                for (auto it = box.begin(); it != box.end(); ++it) {
                    const Vec3d x = Vec3d((*it).x(), (*it).y(), (*it).z()) * h;
                    const double exact = key.value(x);
                    ASSERT_EQ(accessor.isValueOn(*it), exact != 0.0) << kernelName(kernel) << " " << *it;
                    // Near the support's edge the kernel cancels: a hair of t there is
                    // a large relative change of a tiny term.
                    ASSERT_NEAR(accessor.getValue(*it), exact, 2e-7 * std::abs(exact) + 1e-14)
                        << kernelName(kernel) << " " << *it;
                    on += exact != 0.0;
                }
                const bool sphere = shape == Shape::Sphere;
                EXPECT_GT(on, radius < 1.0 ? (sphere ? 50u : 20u) : (sphere ? 40000u : 20000u)) << kernelName(kernel);
            }
}

// Round keys' rows (grid/RoundRows.cpp) and the superellipsoids' and
// cylinders' of every exponent, pow included (grid/GaugeRows.cpp), run in
// vector lanes at the widest width the CPU has; every width must give the
// scalar loop's bits, values and active masks alike, for every kernel,
// sphere, ellipsoid, superellipsoid and cylinder, exponents from 0.8 to 6
// (those power() takes without pow among them), big and sub-voxel keys,
// positive and negative, alone and summed.
TEST(Rasterize, EveryVectorPathGivesTheScalarBits)
{
    std::mt19937 random(20261221);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const double exponents[] = {2.0, 0.8, 2.5, 3.0, 5.1, 1.0, 6.0, 4.0, 1.7};
    std::size_t made = 0;
    std::vector<Key> keys;
    for (const KernelType kernel : allKernels())
        for (const Shape shape : {Shape::Sphere, Shape::Superellipsoid, Shape::Superellipsoid, Shape::Cylinder})
            for (const double radius : {0.04, 0.23, 1.9}) {
                Key key = lone(shape, kernel, shape == Shape::Sphere ? 2.0 : exponents[made++ % 9]);
                key.axes = shape == Shape::Sphere ? Vec3d(radius) : Vec3d(radius, 0.35 * radius, 1.4 * radius);
                key.center = Vec3d(unit(random), unit(random), unit(random));
                key.worldFromLocal =
                    rotationFromDegrees(Vec3d(90.0 * unit(random), 90.0 * unit(random), 90.0 * unit(random)));
                key.sign = unit(random) < 0.0 ? -1.0 : 1.0;
                key.weight = 0.5 + 0.5 * std::abs(unit(random));
                keys.push_back(key);
            }
    // Unturned spheres and ellipsoids (particles), whose rows move t_z
    // alone: RoundRows takes t_x² + t_y² once a row for them.
    for (const KernelType kernel : allKernels())
        for (const double radius : {0.04, 0.23, 1.9}) {
            Key key = lone(made % 2 ? Shape::Sphere : Shape::Superellipsoid, kernel, 2.0);
            key.axes = made++ % 2 ? Vec3d(radius) : Vec3d(radius, 0.35 * radius, 1.4 * radius);
            key.center = Vec3d(unit(random), unit(random), unit(random));
            key.sign = unit(random) < 0.0 ? -1.0 : 1.0;
            keys.push_back(key);
        }
    const double h = 0.05;
    const auto leavesOf = [&](SimdPath path) {
        setSimdPath(path);
        std::vector<openvdb::FloatGrid::Ptr> grids;
        for (const Key& key : keys) grids.push_back(rasterizeKey(key, h));
        RasterSettings settings;
        settings.voxelSize = h;
        grids.push_back(buildField(keys, settings));
        return grids;
    };
    const std::vector<openvdb::FloatGrid::Ptr> scalar = leavesOf(SimdPath::Scalar);
    for (const SimdPath path : {SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
        if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) {
            std::cout << "not on this CPU: " << simdPathName(path) << "\n";
            continue;
        }
        const std::vector<openvdb::FloatGrid::Ptr> lanes = leavesOf(path);
        for (std::size_t g = 0; g < scalar.size(); ++g) {
            const openvdb::FloatTree& a = scalar[g]->tree();
            const openvdb::FloatTree& b = lanes[g]->tree();
            ASSERT_EQ(a.leafCount(), b.leafCount()) << simdPathName(path) << " grid " << g;
            std::size_t leaves = 0;
            for (auto it = a.cbeginLeaf(); it; ++it) {
                const auto* other = b.probeConstLeaf(it->origin());
                ASSERT_NE(other, nullptr) << simdPathName(path) << " grid " << g << " " << it->origin();
                ASSERT_EQ(0, std::memcmp(it->buffer().data(), other->buffer().data(), sizeof(float) * it->SIZE))
                    << simdPathName(path) << " grid " << g << " " << it->origin();
                ASSERT_TRUE(it->getValueMask() == other->getValueMask()) << simdPathName(path) << " grid " << g;
                ++leaves;
            }
            // A sub-voxel key may hold no voxel centre; the sum holds them all.
            if (g + 1 == scalar.size()) EXPECT_GT(leaves, 20u);
        }
    }
    setSimdPath(widestSimdPath());
}

// The leaf sum adds round keys' rows in place, which skips the + 0.0f a
// term leaf adds to each voxel the key does not reach; that is the same only
// while the sum holds no -0. A negative key of weight 1e-300 stores -0.0f at
// every voxel it reaches; keys after it must then give the scalar path's
// bits, whose + 0.0f turns those into +0.
TEST(Rasterize, SumsInPlaceOnlyWhereTheBitsAreTheSame)
{
    std::vector<Key> keys;
    Key faint = lone(Shape::Sphere, KernelType::Wyvill, 2.0);
    faint.axes = Vec3d(0.9);
    faint.sign = -1.0;
    faint.weight = 1e-300;
    keys.push_back(faint);
    for (int i = 0; i < 6; ++i) {
        Key key = lone(i % 2 ? Shape::Sphere : Shape::Superellipsoid, KernelType::CubicSpline, 2.0);
        key.axes = Vec3d(0.11, 0.13, 0.09);
        key.center = Vec3d(0.21 * i - 0.5, 0.1 * i - 0.2, 0.05 * i);
        keys.push_back(key);
    }
    const double h = 0.05;
    const auto sumWith = [&](SimdPath path) {
        setSimdPath(path);
        RasterSettings settings;
        settings.voxelSize = h;
        return buildField(keys, settings);
    };
    const openvdb::FloatGrid::Ptr scalar = sumWith(SimdPath::Scalar);
    std::size_t negativeZeros = 0, positiveZeros = 0;
    for (auto it = scalar->tree().cbeginLeaf(); it; ++it) {
        for (openvdb::Index n = 0; n < it->SIZE; ++n) {
            if (it->getValue(n) != 0.0f) continue;
            (std::signbit(it->getValue(n)) ? negativeZeros : positiveZeros) += 1;
        }
    }
    // Both kinds, or the test would not tell the two sums apart.
    EXPECT_GT(negativeZeros, 1000u);
    EXPECT_GT(positiveZeros, 1000u);
    for (const SimdPath path : {SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
        if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) continue;
        const openvdb::FloatGrid::Ptr lanes = sumWith(path);
        ASSERT_EQ(scalar->tree().leafCount(), lanes->tree().leafCount());
        for (auto it = scalar->tree().cbeginLeaf(); it; ++it) {
            const auto* other = lanes->tree().probeConstLeaf(it->origin());
            ASSERT_NE(other, nullptr);
            ASSERT_EQ(0, std::memcmp(it->buffer().data(), other->buffer().data(), sizeof(float) * it->SIZE))
                << simdPathName(path) << " " << it->origin();
            ASSERT_TRUE(it->getValueMask() == other->getValueMask());
        }
    }
    setSimdPath(widestSimdPath());
}

TEST(Rasterize, UnknownOrUnavailableVectorPathsAreRefused)
{
    EXPECT_THROW(parseSimdPath("avx3", "SOFTVDB_SIMD"), InputError);
    EXPECT_EQ(parseSimdPath("scalar", "SOFTVDB_SIMD"), SimdPath::Scalar);
    EXPECT_EQ(parseSimdPath("auto", "SOFTVDB_SIMD"), widestSimdPath());
    try {
        parseSimdPath("avx3", "SOFTVDB_SIMD");
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("SOFTVDB_SIMD"), std::string::npos) << e.what();
    }
}

TEST(Rasterize, KeyTouchesOnlyItsBox)
{
    Key key = lone(Shape::Superellipsoid, KernelType::Quartic, 2.0);
    key.worldFromLocal = rotationFromDegrees(Vec3d(20.0, 30.0, 40.0));
    key.center = Vec3d(3.3, -1.1, 0.7);
    const double h = 0.5;
    const openvdb::FloatGrid::Ptr grid = rasterizeKey(key, h);
    std::size_t active = 0;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Coord ijk = it.getCoord();
        const Vec3d local = key.localFromWorld(Vec3d(ijk.x(), ijk.y(), ijk.z()) * h);
        for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(local[a]), key.axes[a]);
        ++active;
    }
    // Close to the volume inside g < 1 over h³ (the superellipsoid n = 2 is an ellipsoid).
    const double expected = 4.0 / 3.0 * M_PI * 10 * 10 * 15 / (h * h * h);
    EXPECT_NEAR(double(active), expected, 0.02 * expected);
}

TEST(Rasterize, IdenticalAtOneAndTwoThreads)
{
    const std::vector<Key> keys = mixedScene();
    RasterSettings settings;
    settings.voxelSize = 0.3;
    openvdb::FloatGrid::Ptr one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = buildField(keys, settings);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = buildField(keys, settings);
    }
    ASSERT_EQ(one->tree().leafCount(), two->tree().leafCount());
    ASSERT_EQ(one->activeVoxelCount(), two->activeVoxelCount());
    auto b = two->tree().cbeginLeaf();
    for (auto a = one->tree().cbeginLeaf(); a; ++a, ++b) {
        ASSERT_TRUE(b);
        ASSERT_EQ(a->origin(), b->origin());
        ASSERT_EQ(std::memcmp(a->buffer().data(), b->buffer().data(), sizeof(float) * a->SIZE), 0) << a->origin();
        ASSERT_EQ(a->getValueMask(), b->getValueMask());
    }
}

TEST(Rasterize, RefusesAFieldTooBigForTheLimit)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.axes = Vec3d(1.0e4); // 8e12 voxels at h = 1: terabytes
    RasterSettings settings;
    settings.voxelSize = 1.0;
    try {
        buildField({key}, settings);
        FAIL() << "no error";
    } catch (const MemoryLimitError& e) {
        EXPECT_GT(e.neededBytes(), 1e12);
        EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos);
    }
    // The same key fits under a generous limit at a coarse voxel size.
    settings.voxelSize = 1000.0;
    EXPECT_NO_THROW(buildField({key}, settings));
}

TEST(Rasterize, RefusesIndicesBeyondOpenVdbsRange)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.center = Vec3d(1e12, 0.0, 0.0);
    EXPECT_THROW(estimateRaster({key}, 0.1), InputError);
}

TEST(Rasterize, EstimateCountsBoxVoxels)
{
    const Key key = lone(Shape::Superellipsoid, KernelType::Quartic);
    // Centres h·i with |i·h| ≤ 10 (and 15): 81 × 81 × 121 at h = 0.25.
    const RasterEstimate estimate = estimateRaster({key, key}, 0.25);
    EXPECT_EQ(estimate.keyVoxels, 2ull * 81 * 81 * 121);
    EXPECT_EQ(estimate.largestKeyVoxels, 81ull * 81 * 121);
}
