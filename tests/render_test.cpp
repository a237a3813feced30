// Rendering: coverage against closed forms, direct against mesh, softvdb
// against POV-Ray's blob (the same quartic field), the EXR as OpenEXR reads
// it, and determinism across thread counts.

#include "test_util.h"

#include <softvdb/field/RayField.h>
#include <softvdb/field/RayMarch.h>
#include <softvdb/io/ExrIO.h>
#include <softvdb/pipeline/Exports.h>
#include <softvdb/render/Camera.h>
#include <softvdb/render/Render.h>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStandardAttributes.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

using namespace softvdb;
using softvdb::test::allKernels;
using softvdb::test::allShapes;
using namespace softvdb::test;

namespace {

std::string tempPath(const std::string& name) { return test::tempPath("render", name); }

Scene sceneOf(std::vector<Key> keys, double voxelSize, int width, int height)
{
    Scene scene;
    scene.source = "test";
    scene.voxelSize = voxelSize;
    scene.keys = std::move(keys);
    scene.camera.specified = true;
    scene.camera.position = Vec3d(0.0, 0.0, 60.0);
    scene.camera.lookAt = Vec3d(0.0);
    scene.camera.fovDegrees = 30.0;
    scene.camera.width = width;
    scene.camera.height = height;
    return scene;
}

/// A sphere of surface radius 5 floating at y = 8 over the ground, seen
/// from straight above (+x to the right), lit by one sun travelling along
/// (1, -1, 0): its shadow's centre lies at x = +8 on the ground.
Scene sphereOverSunlitGround()
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.center = Vec3d(0.0, 8.0, 0.0);
    Scene scene = sceneOf({key}, 0.4, 64, 64);
    scene.camera.position = Vec3d(0.0, 80.0, 0.01);
    scene.camera.lookAt = Vec3d(0.0);
    scene.camera.fovDegrees = 60.0;
    scene.ground.enabled = true;
    Light sun;
    sun.direction = Vec3d(1.0, -1.0, 0.0).unit();
    scene.lights = {sun};
    return scene;
}

/// Three ellipsoid keys (n = 2 superellipsoids, quartic), asymmetric so that
/// a mirrored or shifted image cannot pass.
std::vector<Key> ellipsoidTrio()
{
    Key a = lone(Shape::Superellipsoid, KernelType::Quartic, 2.0);
    a.axes = Vec3d(12.0, 8.0, 8.0);
    a.center = Vec3d(-4.0, 1.0, 0.0);
    Key b = a;
    b.axes = Vec3d(6.0, 14.0, 6.0);
    b.center = Vec3d(6.0, 3.0, 2.0);
    b.worldFromLocal = rotationFromDegrees(Vec3d(20.0, 0.0, 30.0));
    Key c = a;
    c.axes = Vec3d(9.0, 5.0, 7.0);
    c.center = Vec3d(3.0, -6.0, -3.0);
    c.worldFromLocal = rotationFromDegrees(Vec3d(0.0, 40.0, -25.0));
    c.weight = 1.5;
    return {a, b, c};
}

double iou(const Image& x, const Image& y)
{
    std::size_t both = 0, either = 0;
    for (int py = 0; py < x.height; ++py) {
        for (int px = 0; px < x.width; ++px) {
            const bool p = x.alpha(px, py) >= 0.5f, q = y.alpha(px, py) >= 0.5f;
            both += p && q;
            either += p || q;
        }
    }
    return either ? double(both) / double(either) : 1.0;
}

/// POV-Ray's uncompressed 32-bit targa (+FT +UA): alpha into an Image.
Image readTarga(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < 18) return Image();
    const auto u8 = [&](std::size_t i) { return unsigned(static_cast<unsigned char>(bytes[i])); };
    const int width = int(u8(12) | u8(13) << 8), height = int(u8(14) | u8(15) << 8);
    const unsigned bpp = u8(16), descriptor = u8(17);
    if (u8(2) != 2 || bpp != 32) return Image();
    const bool topDown = descriptor & 0x20;
    const std::size_t start = 18 + u8(0);
    Image image(width, height);
    for (int row = 0; row < height; ++row) {
        const int y = topDown ? row : height - 1 - row;
        for (int x = 0; x < width; ++x) {
            const std::size_t p = start + 4 * (std::size_t(row) * width + x);
            if (p + 3 >= bytes.size()) return Image();
            image.rgba[4 * image.index(x, y) + 3] = float(u8(p + 3)) / 255.0f;
        }
    }
    return image;
}

/// POV-Ray's `rotate <Ra, Rb, Rc>` turns about x, then y, then z, with the
/// same matrices as ours in its (numerically identical) coordinates; recover
/// the angles from the frame: R = Rz·Ry·Rx.
std::string povRotation(const Key& key)
{
    const Mat3d& r = key.worldFromLocal;
    const double rb = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
    const double ra = std::atan2(r(2, 1), r(2, 2));
    const double rc = std::atan2(r(1, 0), r(0, 0));
    const double toDegrees = 180.0 / M_PI;
    return "rotate <" + std::to_string(ra * toDegrees) + "," + std::to_string(rb * toDegrees) + ","
        + std::to_string(rc * toDegrees) + ">";
}

} // namespace

TEST(Camera, RaysAndMatricesAgree)
{
    Camera c;
    c.position = Vec3d(10.0, 20.0, 30.0);
    c.lookAt = Vec3d(1.0, 2.0, 3.0);
    c.width = 320;
    c.height = 200;
    c.fovDegrees = 40.0;
    const PinholeCamera camera(c);
    // The image centre looks at look_at.
    const Ray centre = camera.ray(160.0, 100.0);
    EXPECT_NEAR((centre.direction - (c.lookAt - c.position).unit()).length(), 0.0, 1e-12);
    // A point along any pixel's ray projects back to that pixel through worldToNDC.
    const Mat4d ndc = camera.worldToNdc();
    for (const auto& [px, py] : {std::pair{0.0, 0.0}, {320.0, 200.0}, {12.5, 190.25}}) {
        const Ray ray = camera.ray(px, py);
        const Vec3d p = ray.origin + ray.direction * 17.0;
        const openvdb::Vec4d h = openvdb::Vec4d(p[0], p[1], p[2], 1.0) * ndc;
        EXPECT_NEAR(h[0] / h[3], px / 320.0, 1e-12);
        EXPECT_NEAR(h[1] / h[3], py / 200.0, 1e-12);
        // Camera space: z forward is the view-axis depth.
        const openvdb::Vec4d q = openvdb::Vec4d(p[0], p[1], p[2], 1.0) * camera.worldToCamera();
        EXPECT_NEAR(q[2], camera.depth(p), 1e-9);
    }
    // Top-left pixel is up and to the left: +y camera, -x camera.
    const openvdb::Vec4d topLeft = openvdb::Vec4d(0, 0, 0, 0) + [&] {
        const Ray r = camera.ray(0.0, 0.0);
        const Vec3d p = r.origin + r.direction;
        return openvdb::Vec4d(p[0], p[1], p[2], 1.0) * camera.worldToCamera();
    }();
    EXPECT_LT(topLeft[0], 0.0);
    EXPECT_GT(topLeft[1], 0.0);
}

TEST(RayMarch, NeverMissesAThinFeature)
{
    // A needle 0.02 across and 20 long, crossed by rays that a fixed step of
    // a voxel would jump straight over.
    Key needle = lone(Shape::Superellipsoid, KernelType::Quartic, 2.0);
    needle.axes = Vec3d(0.02, 10.0, 0.02);
    const FieldSampler sampler({needle});
    const Vec3d direction(1.0, 0.0, 0.0);
    MarchSettings march;
    march.minStep = 1e-6;
    march.tolerance = 1e-9;
    const double radius = 0.02 * std::sqrt(Kernel(KernelType::Quartic).inverse(0.5));
    for (double y : {-4.0, 0.0, 3.3}) {
        const Vec3d origin(-5.0, y, 0.0013);
        const std::optional<RayKey> key = rayKey(sampler.evaluators()[0], origin, direction);
        ASSERT_TRUE(key.has_value());
        const RayKey* keys[] = {&*key};
        const std::optional<double> t = firstCrossing(RayField(keys, 1), 0.0, 10.0, march);
        ASSERT_TRUE(t.has_value()) << y;
        // The surface is (X/0.02)² + (Y/10)² + (Z/0.02)² = q*, so the ray at
        // height y and depth z enters at X = -√(0.02² (q* - (y/10)²) - z²).
        const double q = radius * radius / 4e-4, gy = y / 10.0;
        EXPECT_NEAR(origin[0] + *t, -std::sqrt(4e-4 * (q - gy * gy) - 0.0013 * 0.0013), 1e-6);
    }
    // A ray passing beside it finds nothing.
    const Vec3d beside(-5.0, 0.0, 0.05);
    const std::optional<RayKey> key = rayKey(sampler.evaluators()[0], beside, direction);
    const RayKey* keys[] = {key ? &*key : nullptr};
    EXPECT_FALSE(key && firstCrossing(RayField(keys, 1), 0.0, 10.0, march));
}

TEST(RayMarch, FindsTheFirstCrossingOfEveryShapeAndKernel)
{
    // Random rays through random clusters of keys, positive and negative,
    // against dense sampling: the march's crossing is never later than the
    // first sample inside, and no sample before it is inside.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.3, 3.0), angle(-180.0, 180.0);
    const std::vector<Shape> shapes = allShapes();
    const std::vector<KernelType> kernels = allKernels();
    const double exponents[] = {0.7, 1.0, 1.5, 2.0, 2.5, 3.0};
    MarchSettings march;
    march.minStep = 1e-5;
    march.tolerance = 1e-9;
    int hits = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<Key> keys;
        for (int k = 0; k < 4; ++k) {
            Key key = lone(shapes[rng() % shapes.size()], kernels[rng() % kernels.size()], exponents[rng() % 6]);
            key.exponents = Vec3d(exponents[rng() % 6], exponents[rng() % 6], exponents[rng() % 6]);
            // Blinn with B ≤ 1/2 has its slope peak at the boundary.
            if (key.kernel.type() == KernelType::Blinn && rng() % 2) key.kernel = Kernel(KernelType::Blinn, 0.3);
            key.axes = Vec3d(size(rng), size(rng), size(rng));
            if (key.shape == Shape::Sphere) key.axes = Vec3d(key.axes[0]);
            key.center = Vec3d(u(rng), u(rng), u(rng)) * 1.5;
            key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
            key.weight = 0.5 + 0.5 * (u(rng) + 1.0);
            key.sign = k == 3 ? -1.0 : 1.0;
            keys.push_back(key);
        }
        const FieldSampler sampler(keys);
        const Vec3d origin = Vec3d(u(rng), u(rng), u(rng)).unit() * 8.0;
        const Vec3d direction = (Vec3d(u(rng), u(rng), u(rng)) * 1.5 - origin).unit();
        std::vector<RayKey> seen;
        for (const KeyEvaluator& key : sampler.evaluators()) {
            if (const std::optional<RayKey> k = rayKey(key, origin, direction)) seen.push_back(*k);
        }
        std::vector<const RayKey*> pointers;
        for (const RayKey& k : seen) pointers.push_back(&k);
        const RayField field(pointers.data(), std::uint32_t(pointers.size()));
        const std::optional<double> t = firstCrossing(field, 0.0, 16.0, march);
        double dense = INFINITY;
        for (int i = 0; i <= 160000; ++i) {
            const double s = 1e-4 * i;
            if (sampler.value(origin + direction * s) >= march.magic) {
                dense = s;
                break;
            }
        }
        if (!std::isfinite(dense)) continue; // nothing a dense scan sees; the march may still find a sliver
        ++hits;
        ASSERT_TRUE(t.has_value()) << "trial " << trial;
        EXPECT_LE(*t, dense + 1e-9) << "trial " << trial;
        EXPECT_GE(field.value(*t), march.magic) << "trial " << trial;
        for (double s = std::floor(*t / 1e-4) * 1e-4 - 1e-4; s >= 0.0; s -= 1e-4) {
            // a sample inside before the march's crossing would be a miss
            if (sampler.value(origin + direction * s) >= march.magic) {
                ADD_FAILURE() << "trial " << trial << ": inside at " << s << " before the crossing at " << *t;
                break;
            }
        }
    }
    EXPECT_GT(hits, 100);
}

TEST(RayMarch, SegmentBoundsHoldAlongRays)
{
    // Each key's bounds over random segments against samples and finite
    // differences along them.
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.3, 3.0), angle(-180.0, 180.0);
    const std::vector<Shape> shapes = allShapes();
    const std::vector<KernelType> kernels = allKernels();
    int active = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const double n = std::array<double, 9>{0.7, 1.0, 1.5, 2.0, 2.5, 3.0, 3.7, 4.0, 6.0}[rng() % 9];
        Key key = lone(shapes[rng() % shapes.size()], kernels[rng() % kernels.size()], n);
        if (key.kernel.type() == KernelType::Blinn && rng() % 2) key.kernel = Kernel(KernelType::Blinn, 0.3);
        key.exponents = Vec3d(1.0 + rng() % 3, 1.5, n);
        key.axes = Vec3d(size(rng), size(rng), size(rng));
        if (key.shape == Shape::Sphere) key.axes = Vec3d(key.axes[0]);
        key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
        key.sign = trial % 2 ? 1.0 : -1.0;
        const KeyEvaluator evaluator(key);
        const Vec3d origin = Vec3d(u(rng), u(rng), u(rng)) * 1.5;
        const Vec3d direction = Vec3d(u(rng), u(rng), u(rng)).unit();
        GaugeLine line;
        if (!evaluator.gaugeLine(origin, direction, line)) {
            // Missing the support: zero all along.
            for (double t = -8.0; t <= 8.0; t += 0.01) EXPECT_EQ(evaluator.value(origin + direction * t), 0.0);
            continue;
        }
        EXPECT_EQ(evaluator.value(origin + direction * (line.k0 - 1e-6)), 0.0);
        EXPECT_EQ(evaluator.value(origin + direction * (line.k1 + 1e-6)), 0.0);
        // Long segments and short ones, where the signed derivative ranges
        // of the chain rule are tight.
        const bool shortWindow = trial % 3 == 0; // inside the support, where the bounds are tight
        const double a = shortWindow ? line.k0 + (line.k1 - line.k0) * 0.5 * (u(rng) + 1.0) : 2.0 * u(rng);
        const double b = a + (shortWindow ? 1e-3 + 0.05 * (u(rng) + 1.0) : 0.01 + 2.0 * (u(rng) + 1.0));
        const SegmentBound bound = evaluator.segmentBound(line, a, b);
        EXPECT_EQ(evaluator.segmentBound<false>(line, a, b).high, bound.high);
        double high = -INFINITY, steepest = 0.0, lowest = INFINITY, highest = -INFINITY;
        const int samples = 400;
        for (int i = 0; i <= samples; ++i) {
            const double t = a + (b - a) * i / samples;
            high = std::max(high, evaluator.value(origin + direction * t));
            EXPECT_NEAR(evaluator.valueAlong(line, t), evaluator.value(origin + direction * t), 1e-12);
            if (i > 0) {
                const double dt = (b - a) / samples;
                // The mean slope over a step lies in the derivative's range.
                const double mean =
                    (evaluator.value(origin + direction * t) - evaluator.value(origin + direction * (t - dt))) / dt;
                steepest = std::max(steepest, std::abs(mean));
                lowest = std::min(lowest, mean);
                highest = std::max(highest, mean);
            }
        }
        if (high != 0.0) ++active;
        EXPECT_GE(bound.high, high) << "trial " << trial << " " << shapeName(key.shape);
        EXPECT_GE(bound.slope() * (1.0 + 1e-9), steepest) << "trial " << trial << " " << shapeName(key.shape);
        EXPECT_LE(bound.slopeLow, lowest + 1e-9) << "trial " << trial << " " << shapeName(key.shape);
        EXPECT_GE(bound.slopeHigh, highest - 1e-9) << "trial " << trial << " " << shapeName(key.shape);
    }
    EXPECT_GT(active, 300);
}

TEST(RayMarch, ShortWindowsOfEveryShapeKnowWhetherTheFieldRisesOrFalls)
{
    // On a window short against the key, dF/dk is nearly constant; where it
    // is clearly of one sign the bounds must say so (slopeLow > 0 or
    // slopeHigh < 0), for every shape, n ≠ 2 included, so that the march
    // settles such a window in one step instead of creeping through it.
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0), angle(-180.0, 180.0);
    const std::vector<Shape> shapes = allShapes();
    const std::vector<KernelType> kernels = allKernels();
    int signedWindows = 0, settled = 0;
    for (int trial = 0; trial < 8000; ++trial) {
        const double n = std::array<double, 6>{0.8, 1.0, 2.5, 3.0, 4.5, 6.0}[rng() % 6];
        Key key = lone(shapes[rng() % shapes.size()], kernels[rng() % kernels.size()], n);
        key.exponents = Vec3d(0.8, 1.5, n);
        key.axes = Vec3d(1.0, 1.5, 2.0);
        if (key.shape == Shape::Sphere) key.axes = Vec3d(1.5);
        key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
        const KeyEvaluator evaluator(key);
        const Vec3d origin = Vec3d(u(rng), u(rng), u(rng)) * 3.0, direction = Vec3d(u(rng), u(rng), u(rng)).unit();
        GaugeLine line;
        if (!evaluator.gaugeLine(origin, direction, line)) continue;
        const double a = line.k0 + (line.k1 - line.k0) * 0.5 * (u(rng) + 1.0), b = a + 1e-3;
        const double fa = evaluator.value(origin + direction * a), fb = evaluator.value(origin + direction * b);
        const double fm = evaluator.value(origin + direction * (0.5 * (a + b)));
        if (fa == 0.0 || fb == 0.0) continue;
        const double mean = (fb - fa) / (b - a);
        // Clearly monotone: both halves have the same sign and a slope well away from 0.
        if (!((fm - fa) * (fb - fm) > 0.0 && std::abs(mean) > 1e-2)) continue;
        ++signedWindows;
        const SegmentBound bound = evaluator.segmentBound(line, a, b);
        if (mean > 0.0 ? bound.slopeLow > 0.0 : bound.slopeHigh < 0.0) ++settled;
    }
    EXPECT_GT(signedWindows, 1000);
    // Only windows meeting an axis plane of an exponent < 1 may stay unsettled.
    EXPECT_GT(settled, 0.98 * signedWindows) << settled << " of " << signedWindows;
}

TEST(Render, LoneSphereCoverageIsItsProjectedArea)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    Scene scene = sceneOf({key}, 0.2, 256, 256);
    scene.render.samples = 16;
    const RenderResult r = renderFrame(scene, 0, {});
    // Surface radius ρ = g*·R = 5 (Wyvill: K(1/4) = 1/2); on the view axis at
    // distance d it covers a disc of angular radius asin(ρ/d).
    const double rho = 10.0 * std::sqrt(key.kernel.inverse(0.5)), d = 60.0;
    const double pixelsPerUnit = 256.0 / (2.0 * std::tan(15.0 * M_PI / 180.0));
    const double expected = M_PI * std::pow(std::tan(std::asin(rho / d)) * pixelsPerUnit, 2);
    // 16 stratified samples leave about a pixel of noise per boundary pixel;
    // the perimeter is ~300 pixels against an area of ~7000.
    EXPECT_NEAR(r.coverage, expected, 0.005 * expected);
    // Depth at the centre pixel is d - ρ along the axis.
    EXPECT_NEAR(r.image.depth[r.image.index(128, 128)], d - rho, 0.01);
}

TEST(Render, ACameraInsideTheSolidSeesTheInnerSurfaceAtItsDepth)
{
    // A lone sphere of surface radius ρ = 5, the camera inside it on the
    // axis at z = 1 looking along +z: every route sees F = M where the ray
    // leaves the solid, not a region's face (the exact route used to return
    // each region's entry, where F > M, as a hit).
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    const double rho = 10.0 * std::sqrt(key.kernel.inverse(0.5));
    for (const SurfaceMode mode : {SurfaceMode::Exact, SurfaceMode::Guided, SurfaceMode::Mesh}) {
        Scene scene = sceneOf({key}, 0.2, 64, 36);
        scene.camera.position = Vec3d(0.0, 0.0, 1.0);
        scene.camera.lookAt = Vec3d(0.0, 0.0, 10.0);
        RenderOptions options;
        options.surface = mode;
        const RenderResult r = renderFrame(scene, 0, options);
        const double tolerance = mode == SurfaceMode::Mesh ? 0.05 : 1e-3; // the pixel is 0.5 px off the axis
        EXPECT_NEAR(r.image.depth[r.image.index(32, 18)], rho - 1.0, tolerance) << surfaceModeName(mode);
        EXPECT_GT(r.image.rgba[4 * r.image.index(32, 18)], 0.05f) << surfaceModeName(mode) << ": lit, not black";
    }
}

TEST(Render, DirectAndMeshAgree)
{
    Scene scene = sceneOf(chapterSixPair(-1.0), 0.2, 240, 160);
    scene.camera.position = Vec3d(30.0, 20.0, 38.0);
    scene.camera.lookAt = Vec3d(2.0, 0.0, 0.0);
    RenderOptions direct, mesh;
    mesh.surface = SurfaceMode::Mesh;
    const RenderResult a = renderFrame(scene, 0, direct), b = renderFrame(scene, 0, mesh);
    EXPECT_GE(iou(a.image, b.image), 0.995);
    std::size_t shared = 0, within = 0;
    double sum = 0.0;
    for (std::size_t i = 0; i < std::size_t(a.image.width) * a.image.height; ++i) {
        if (a.image.rgba[4 * i + 3] < 1.0f || b.image.rgba[4 * i + 3] < 1.0f) continue;
        const Vec3d n(a.image.normal[3 * i], a.image.normal[3 * i + 1], a.image.normal[3 * i + 2]);
        const Vec3d m(b.image.normal[3 * i], b.image.normal[3 * i + 1], b.image.normal[3 * i + 2]);
        const double degrees = std::acos(std::clamp(n.dot(m), -1.0, 1.0)) * 180.0 / M_PI;
        sum += degrees;
        within += degrees < 3.0;
        ++shared;
    }
    ASSERT_GT(shared, 3000u);
    // Mesh normals are interpolated across voxel-sized facets; at creases
    // (the carved rim) they differ more.
    EXPECT_LT(sum / double(shared), 1.0);
    EXPECT_GT(double(within) / double(shared), 0.98);
}

TEST(Render, AgreesWithPovRaysBlob)
{
    if (std::system("command -v povray >/dev/null 2>&1") != 0) GTEST_SKIP() << "povray is not installed";
    const int width = 256, height = 192;
    Scene scene = sceneOf(ellipsoidTrio(), 0.15, width, height);
    scene.camera.position = Vec3d(25.0, 18.0, 50.0);
    scene.camera.lookAt = Vec3d(1.0, 0.0, 0.0);
    RenderOptions options;
    const RenderResult ours = renderFrame(scene, 0, options);

    // The same field in POV-Ray: blob component sphere { <0,0,0>, 1, w scale <a,b,c> }
    // is the quartic n = 2 key; threshold is Magic. `right -x·W/H` makes POV's
    // camera right-handed like ours; `angle` is POV's horizontal field of view.
    const double hfov = 2.0 * std::atan(std::tan(15.0 * M_PI / 180.0) * width / height) * 180.0 / M_PI;
    const std::string pov = tempPath("blob.pov"), tga = tempPath("blob.tga");
    {
        std::ofstream out(pov);
        out << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n";
        const Camera& c = scene.camera;
        out << "camera { perspective location <" << c.position[0] << "," << c.position[1] << "," << c.position[2]
            << "> right -x*" << double(width) / height << " up y sky <0,1,0> angle " << hfov << " look_at <"
            << c.lookAt[0] << "," << c.lookAt[1] << "," << c.lookAt[2] << "> }\n";
        out << "blob { threshold " << scene.magic << "\n";
        for (const Key& k : scene.keys) {
            out << "  sphere { <0,0,0>, 1, " << k.weight << " scale <" << k.axes[0] << "," << k.axes[1] << ","
                << k.axes[2] << "> " << povRotation(k) << " translate <" << k.center[0] << "," << k.center[1] << ","
                << k.center[2] << "> }\n";
        }
        out << "  pigment { color rgb 1 } finish { ambient 1 diffuse 0 } }\n";
    }
    const std::string command = "povray +I" + pov + " +O" + tga + " +FT +UA -D -V -GA +W" + std::to_string(width)
        + " +H" + std::to_string(height) + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const Image theirs = readTarga(tga);
    ASSERT_EQ(theirs.width, width);
    ASSERT_EQ(theirs.height, height);
    const double agreement = iou(ours.image, theirs);
    EXPECT_GE(agreement, 0.995);
    std::printf("coverage IoU against POV-Ray: %.5f\n", agreement);
    std::filesystem::remove(pov);
    std::filesystem::remove(tga);
}

TEST(Render, ExrChannelsAndAttributes)
{
    Scene scene = sceneOf({lone(Shape::Superellipsoid, KernelType::Quartic)}, 0.4, 96, 64);
    const std::string path = tempPath("attributes.exr");
    const RenderResult r = renderFrameToExr(scene, 0, path, {});
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    EXPECT_EQ(header.compression(), Imf::ZIP_COMPRESSION);
    for (const char* name : {"R", "G", "B", "A"}) {
        ASSERT_NE(header.channels().findChannel(name), nullptr) << name;
        EXPECT_EQ(header.channels().findChannel(name)->type, Imf::HALF);
    }
    ASSERT_NE(header.channels().findChannel("Z"), nullptr);
    EXPECT_EQ(header.channels().findChannel("Z")->type, Imf::FLOAT);
    for (const char* name : {"N.X", "N.Y", "N.Z"}) {
        ASSERT_NE(header.channels().findChannel(name), nullptr) << name;
        EXPECT_EQ(header.channels().findChannel(name)->type, Imf::HALF);
    }
    ASSERT_TRUE(Imf::hasWorldToCamera(header));
    ASSERT_TRUE(Imf::hasWorldToNDC(header));
    const Imath::M44f w2c = Imf::worldToCamera(header);
    // The camera at (0, 0, 60) looking down -z: the origin is 60 ahead.
    const Imath::V3f origin = Imath::V3f(0, 0, 0) * w2c;
    EXPECT_NEAR(origin.z, 60.0f, 1e-4f);

    const Image back = readExr(path);
    ASSERT_EQ(back.width, 96);
    for (std::size_t i = 0; i < back.depth.size(); ++i) {
        EXPECT_EQ(back.depth[i], r.image.depth[i]);
        EXPECT_NEAR(back.rgba[4 * i + 3], r.image.rgba[4 * i + 3], 1e-3); // half precision
        // Premultiplied: colour never exceeds coverage times the brightest light.
        EXPECT_LE(back.rgba[4 * i + 0], back.rgba[4 * i + 3] * 2.0f + 1e-3f);
    }
    std::filesystem::remove(path);
}

TEST(Render, IdenticalAtOneAndTwoThreads)
{
    Scene scene = sceneOf(chapterSixPair(1.0), 0.3, 120, 80);
    scene.render.samples = 4;
    scene.render.ambientOcclusionSamples = 4;
    scene.ground.enabled = true;
    scene.ground.height = -12.0;
    EXPECT_TRUE(sameBytesAtOneAndTwoThreads("render.exr",
                                            [&](const std::string& path) { renderFrameToExr(scene, 0, path, {}); }));
}

TEST(Render, GroundReceivesShadows)
{
    // A sphere of surface radius 5 floating at y = 8 over the ground, seen
    // from straight above (+x to the right); the light travels along (1, -1, 0),
    // so the shadow's centre lies at x = +8 on the ground, its mirror image is lit.
    Scene scene = sphereOverSunlitGround();
    const RenderResult r = renderFrame(scene, 0, {});
    const PinholeCamera& camera = r.camera;
    // The pixel that sees a ground point: project it with worldToNDC.
    const auto pixelOf = [&](const Vec3d& p) {
        const openvdb::Vec4d h = openvdb::Vec4d(p[0], p[1], p[2], 1.0) * camera.worldToNdc();
        return std::pair<int, int>(int(h[0] / h[3] * 64), int(h[1] / h[3] * 64));
    };
    const auto red = [&](const Vec3d& p) {
        const auto [x, y] = pixelOf(p);
        return r.image.rgba[4 * r.image.index(x, y)];
    };
    const float shadowed = red(Vec3d(8.0, 0.0, 0.0)), mirror = red(Vec3d(-12.0, 0.0, 0.0));
    // In the shadow only the ambient term is left.
    EXPECT_LT(shadowed, 0.2f * mirror) << shadowed << " vs " << mirror;
    EXPECT_GT(mirror, 0.0f);

    // render.ambient is that term: ρ · k_a exactly, without ambient occlusion.
    for (const double ambient : {0.0, 0.3}) {
        scene.render.ambient = ambient;
        const RenderResult s = renderFrame(scene, 0, {});
        const auto [x, y] = pixelOf(Vec3d(8.0, 0.0, 0.0));
        EXPECT_NEAR(s.image.rgba[4 * s.image.index(x, y)], 0.5 * ambient, 1e-6) << ambient;
    }
}

TEST(Render, MatteGroundIsAShadowCatcher)
{
    // The sphere over the ground of GroundReceivesShadows, lit by one sun
    // along (1, -1, 0) and an ambient term; the ground a shadow catcher.
    Scene scene = sphereOverSunlitGround();
    scene.render.samples = 4;
    scene.render.ambient = 0.25;
    Scene matte = scene;
    matte.ground.matte = true;
    const RenderResult caught = renderFrame(matte, 0, {});
    const Image& image = caught.image;
    const auto pixelOf = [&](const Vec3d& p) {
        const openvdb::Vec4d h = openvdb::Vec4d(p[0], p[1], p[2], 1.0) * caught.camera.worldToNdc();
        return image.index(int(h[0] / h[3] * 64), int(h[1] / h[3] * 64));
    };
    // Lit ground: alpha 0 and no colour. Full shadow: the ambient term is all
    // that is left of 0.25 + cos 45°, so the opacity is 1 − 0.25/(0.25 + cos 45°).
    const std::size_t lit = pixelOf(Vec3d(-12.0, 0.0, 0.0)), shadow = pixelOf(Vec3d(8.0, 0.0, 0.0));
    EXPECT_EQ(image.rgba[4 * lit + 3], 0.0f);
    const double opacity = 1.0 - 0.25 / (0.25 + std::sqrt(0.5));
    EXPECT_NEAR(image.rgba[4 * shadow + 3], opacity, 1e-6);
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(image.rgba[4 * lit + c], 0.0f);
        EXPECT_EQ(image.rgba[4 * shadow + c], 0.0f);
    }
    EXPECT_TRUE(std::isfinite(image.depth[lit])); // the ground keeps its depth and normal

    // Over a constant plate P, the comp C + (1 − A)·P is the render with an
    // opaque ground of albedo P / (0.25 + cos 45°), the one whose unshadowed
    // colour is P: on the body, on the ground, in the shadow and at the edges.
    const Vec3d plate(0.6, 0.4, 0.2);
    scene.ground.color = plate / (0.25 + std::sqrt(0.5));
    const Image opaque = renderFrame(scene, 0, {}).image;
    double worst = 0.0;
    int partial = 0;
    for (std::size_t i = 0; i < image.depth.size(); ++i) {
        const float a = image.rgba[4 * i + 3];
        if (a > 0.01f && a < 0.99f) ++partial;
        for (int c = 0; c < 3; ++c) {
            const double comp = image.rgba[4 * i + c] + (1.0 - a) * plate[c];
            worst = std::max(worst, std::abs(comp - opaque.rgba[4 * i + c]));
        }
        EXPECT_EQ(opaque.rgba[4 * i + 3], 1.0f);
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(partial, 10); // the shadow's and the body's edges were in the comparison
}
