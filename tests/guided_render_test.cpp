// The default renderer, mesh-guided exact hits, against the exact march on
// every bundled scene and every benchmark scene: where both hit, the same
// crossing to 1e-5 h; the same coverage and colour in the image; a guide
// that lies ahead of the surface; and occlusion that a shading point just
// inside the mesh does not shadow, nor the mesh just off an exact point.

#include "test_util.h"

#include <softvdb/field/FieldSampler.h>
#include <softvdb/grid/BandField.h>
#include <softvdb/grid/Mesh.h>
#include <softvdb/render/Camera.h>
#include <softvdb/render/GuideMesh.h>
#include <softvdb/render/RayScene.h>
#include <softvdb/render/Render.h>
#include <softvdb/scene/SceneReader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

using namespace softvdb;

namespace {

/// Every still scene the project ships: the bundled ones and the benchmark's.
std::vector<std::string> sceneFiles()
{
    std::vector<std::string> files;
    for (const char* dir : {SOFTVDB_SCENES_DIR, SOFTVDB_BENCH_SCENES_DIR}) {
        for (const auto& entry : std::filesystem::directory_iterator(dir)) {
            const std::string path = entry.path().string();
            if (entry.path().extension() == ".yaml" && path.find(".rig.") == std::string::npos) files.push_back(path);
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

int firstFrame(const Scene& scene) { return scene.animated() ? scene.frameNumbers().front() : 0; }

} // namespace

TEST(GuidedRender, FindsTheExactMarchsCrossingsOnEveryScene)
{
    const std::vector<std::string> files = sceneFiles();
    ASSERT_GE(files.size(), 10u);
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        const Scene scene = readScene(file);
        const int frame = firstFrame(scene);
        const std::vector<Key>& keys = scene.keysOfFrame(frame);
        const FieldSampler sampler(keys);
        const double h = scene.voxelSize;
        const auto guided = buildRayScene(keys, sampler, scene.magic, h, SurfaceMode::Guided).scene;
        const auto exact = buildRayScene(keys, sampler, scene.magic, h, SurfaceMode::Exact).scene;
        Camera camera = renderCamera(scene, frame);
        camera.width = 160;
        camera.height = 90;
        const PinholeCamera pinhole(camera);
        std::size_t both = 0, either = 0, apart = 0;
        for (int py = 0; py < camera.height; ++py) {
            for (int px = 0; px < camera.width; ++px) {
                const Ray ray = pinhole.ray(px + 0.5, py + 0.5);
                const auto a = guided->intersect(ray, 0.0, INFINITY), b = exact->intersect(ray, 0.0, INFINITY);
                either += a || b;
                if (!a || !b) continue;
                ++both;
                // Both crossings to 1e-6 h, then kept by Embree as floats.
                const double t = std::max(a->t, b->t);
                const double tolerance = 1e-5 * h + 2.0 * (std::nextafter(float(t), INFINITY) - float(t));
                if (std::abs(a->t - b->t) * ray.direction.length() > tolerance) {
                    ++apart;
                    continue;
                }
                // The normal turns fast near creases and the axis planes of
                // exponents < 1, so a float's step along the ray moves it.
                EXPECT_LT((a->normal - b->normal).length(), 2e-3);
            }
        }
        ASSERT_GT(both, 100u);
        // A ray the exact march sees meet a feature thinner than a voxel (the
        // tips of the n = 0.8 stars) can pass the guide as it passes the mesh:
        // it then misses, or meets the surface behind.
        EXPECT_GE(double(both) / double(either), 0.995);
        EXPECT_LE(double(apart), 5e-3 * double(both));
    }
}

TEST(GuidedRender, ImagesMatchTheExactMarchsOnEveryScene)
{
    for (const std::string& file : sceneFiles()) {
        SCOPED_TRACE(file);
        Scene scene = readScene(file);
        scene.render.samples = 4;
        scene.render.ambientOcclusionSamples = 4;
        const int frame = firstFrame(scene);
        RenderOptions guided, exact;
        guided.surface = SurfaceMode::Guided;
        exact.surface = SurfaceMode::Exact;
        Camera camera = renderCamera(scene, frame);
        camera.width = 240;
        camera.height = 135;
        camera.specified = true;
        scene.camera = camera;
        scene.frames.clear();
        const RenderResult a = renderFrame(scene, frame, guided), b = renderFrame(scene, frame, exact);
        const std::size_t pixels = std::size_t(a.image.width) * std::size_t(a.image.height);
        double both = 0.0, either = 0.0, difference = 0.0;
        for (std::size_t i = 0; i < pixels; ++i) {
            const double p = a.image.rgba[4 * i + 3], q = b.image.rgba[4 * i + 3];
            both += std::min(p, q);
            either += std::max(p, q);
            for (int c = 0; c < 3; ++c)
                difference += std::abs(double(a.image.rgba[4 * i + c]) - b.image.rgba[4 * i + c]);
        }
        EXPECT_GE(both / either, 0.999);
        EXPECT_LE(difference / (3.0 * double(pixels)), 0.002);
    }
}

// Random keys of every kind at a coarse voxel: the mesh parts from the exact
// surface by a good part of a voxel at the creases, and shadow rays leaving
// exact points at grazing angles entered it within a voxel or two. The
// guided image had 7 pixels below 0.6 of the exact one's brightness, single
// dark dots on lit faces; the mesh's own shadow edges differ by less.
TEST(GuidedRender, TheMeshNearAnExactPointDoesNotShadowIt)
{
    const Scene scene = parseSceneYaml(R"(
magic: 0.3
voxel_size: 4.0
camera: {position: [160, 120, 200], look_at: [0, 0, 0], fov: 40, resolution: [160, 90]}
keys:
  - {shape: algebraic, center: [30.541, -47.812, -16.032], axes: [40.288, 9.232, 55.213], exponents: [6, 2, 2], rotate: [39, 60, 74], color: [0.22, 0.61, 0.53]}
  - {shape: superellipsoid, center: [-7.604, -30.426, -14.353], axes: [59.466, 73.311, 69.893], n: 2.5, kernel: cubic_spline, sign: -1, rotate: [32, 14, 16], color: [0.09, 0.77, 0.29]}
  - {shape: superellipsoid, center: [-17.287, 49.212, -1.395], axes: [53.131, 19.237, 25.547], n: 4, kernel: quartic, rotate: [66, 72, 31], color: [0.74, 0.03, 0.86]}
  - {shape: algebraic, center: [48.165, -31.288, -16.314], axes: [10.938, 74.039, 78.997], exponents: [6, 2, 6], rotate: [18, 87, 56], weight: 2, color: [0.06, 0.6, 0.05]}
  - {shape: algebraic, center: [35.885, -42.557, -43.139], axes: [44.366, 61.669, 49.433], exponents: [2, 1, 0.8], rotate: [3, 10, 59], weight: 2, color: [0.55, 0.99, 0.28]}
  - {shape: superellipsoid, center: [-9.804, -57.518, -23.992], axes: [23.752, 9.106, 44.825], n: 0.8, kernel: cubic_spline, color: [0.7, 0.01, 0.41]}
  - {shape: algebraic, center: [47.715, -3.319, -22.012], axes: [21.965, 47.918, 13.962], exponents: [2, 6, 2], rotate: [73, 31, 27], weight: 2, color: [0.31, 0.96, 0.95]}
)",
                                       "creases.yaml");
    RenderOptions guided, exact;
    guided.surface = SurfaceMode::Guided;
    exact.surface = SurfaceMode::Exact;
    const RenderResult a = renderFrame(scene, 0, guided), b = renderFrame(scene, 0, exact);
    const std::size_t pixels = std::size_t(a.image.width) * std::size_t(a.image.height);
    std::size_t lit = 0, darkDots = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
        const double p = a.image.rgba[4 * i] + a.image.rgba[4 * i + 1] + a.image.rgba[4 * i + 2];
        const double q = b.image.rgba[4 * i] + b.image.rgba[4 * i + 1] + b.image.rgba[4 * i + 2];
        if (!(q > 0.05)) continue;
        ++lit;
        if (p < 0.6 * q) ++darkDots;
    }
    EXPECT_GT(lit, pixels / 10); // the scene is in view, and lit
    EXPECT_EQ(darkDots, 0u);
}

TEST(GuidedRender, TheGuideEnclosesTheSurface)
{
    // Keys of every shape and kernel, from a few voxels across to many,
    // where the mesh's chords and interpolated vertices lie inside the
    // surface by up to about a voxel.
    for (const double h : {0.1, 0.25}) {
        SCOPED_TRACE(h);
        std::vector<Key> keys;
        int i = 0;
        for (const Shape shape : test::allShapes()) {
            for (const KernelType kernel : test::allKernels()) {
                Key key = test::lone(shape, kernel, 0.8 + 0.9 * (i % 6));
                key.center = Vec3d(4.0 * (i % 6), 4.0 * (i / 6), 0.0);
                key.axes *= 0.4 + 0.2 * (i % 5);
                keys.push_back(key);
                ++i;
            }
        }
        const FieldSampler sampler(keys);
        MeshSettings settings;
        Mesh mesh = polygonize(buildBandField(keys, settings.magic, h, {}, BandUse::Mesh).grid, settings);
        setNormals(mesh, sampler, h);
        const GuideMesh guide = liftedToEnclose(mesh, sampler, settings.magic, h);
        ASSERT_EQ(guide.mesh.points.size(), mesh.points.size());
        // Each guide face's corners, edge midpoints and centre lie outside.
        std::size_t samples = 0, inside = 0;
        const auto check = [&](const Vec3d& p) {
            ++samples;
            inside += sampler.value(p) >= settings.magic;
        };
        const auto face = [&](std::initializer_list<unsigned> corners) {
            Vec3d centre(0.0);
            std::vector<Vec3d> p;
            for (const unsigned c : corners) p.emplace_back(guide.mesh.points[c]);
            for (std::size_t k = 0; k < p.size(); ++k) {
                check(p[k]);
                check(0.5 * (p[k] + p[(k + 1) % p.size()]));
                centre += p[k] / double(p.size());
            }
            check(centre);
        };
        for (const auto& t : guide.mesh.triangles) face({t[0], t[1], t[2]});
        for (const auto& q : guide.mesh.quads) face({q[0], q[1], q[2], q[3]});
        ASSERT_GT(samples, 10000u);
        EXPECT_LE(double(inside) / double(samples), 1e-4) << inside << " of " << samples;
        // and no point is lifted more than the cap of a voxel.
        for (const float lift : guide.lifts) EXPECT_LE(lift, GuideLift().cap * h * (1.0 + 1e-6));
    }
}

TEST(GuidedRender, AutoMarchesRoundKeysWhereItTracesFewRaysAndGuidesTheRest)
{
    // A grid of small spheres, as a particle frame's keys are.
    const auto spheres = [](std::size_t count) {
        std::vector<Key> keys;
        for (std::size_t i = 0; i < count; ++i) {
            Key key = test::lone(Shape::Sphere, KernelType::Wyvill);
            key.axes = Vec3d(0.6);
            key.center = Vec3d(0.5 * double(i % 10), 0.5 * double(i / 10), 0.0);
            keys.push_back(key);
        }
        return keys;
    };
    // The rule: exact while the marched rays (each camera hit and its
    // shading point's rays) times the keys per region stay under the budget
    // per region, 2500 for round keys and 1000 for the others.
    const std::vector<Key> round = spheres(100);
    const double budget = kAutoExactBudgetRound;
    EXPECT_EQ(autoSurfaceMode(round, 1000, 1000, 0.99 * budget * 1000.0 / 3.0, 2), SurfaceMode::Exact);
    EXPECT_EQ(autoSurfaceMode(round, 1000, 1000, 1.01 * budget * 1000.0 / 3.0, 2), SurfaceMode::Guided);
    EXPECT_EQ(autoSurfaceMode(round, 1000, 1000, 0.99 * budget * 1000.0, 0), SurfaceMode::Exact);
    // 80 keys in each region (a particle frame's): 80 times fewer rays.
    EXPECT_EQ(autoSurfaceMode(round, 1000, 80000, 0.99 * budget * 1000.0 / 80.0, 0), SurfaceMode::Exact);
    EXPECT_EQ(autoSurfaceMode(round, 1000, 80000, 1.01 * budget * 1000.0 / 80.0, 0), SurfaceMode::Guided);
    EXPECT_EQ(autoSurfaceMode(round, 0, 0, 0.0, 0), SurfaceMode::Guided);
    EXPECT_EQ(autoSurfaceMode({}, 1000, 0, 0.0, 0), SurfaceMode::Guided);
    // n = 2 ellipsoids and cylinders are round too.
    std::vector<Key> keys = round;
    keys[3].shape = Shape::Superellipsoid;
    keys[3].n = 2.0;
    keys[3].axes = Vec3d(0.6, 0.4, 0.8);
    keys[7].shape = Shape::Cylinder;
    keys[7].n = 2.0;
    EXPECT_EQ(autoSurfaceMode(keys, 1000, 1000, 0.99 * budget * 1000.0, 0), SurfaceMode::Exact);
    // Any other key is not: every key of another exponent, or of any other
    // shape, takes the lower budget, and half of them the budget halfway.
    const double other = kAutoExactBudgetOther, half = 0.5 * (kAutoExactBudgetRound + kAutoExactBudgetOther);
    for (const Shape shape : test::allShapes()) {
        for (const double n : {0.8, 2.5, 6.0}) {
            if (shape == Shape::Sphere) continue;
            std::vector<Key> mixed = round;
            for (std::size_t i = 0; i < mixed.size(); ++i) {
                if (i % 2 == 0) continue;
                mixed[i].shape = shape;
                mixed[i].n = n;
                mixed[i].exponents = Vec3d(1.0, 2.0, 0.5);
                mixed[i].axes = Vec3d(0.6, 0.5, 0.7);
            }
            EXPECT_EQ(autoSurfaceMode(mixed, 1000, 1000, 0.99 * half * 1000.0, 0), SurfaceMode::Exact)
                << int(shape) << " " << n;
            EXPECT_EQ(autoSurfaceMode(mixed, 1000, 1000, 1.01 * half * 1000.0, 0), SurfaceMode::Guided)
                << int(shape) << " " << n;
            for (std::size_t i = 0; i < mixed.size(); i += 2) mixed[i] = mixed[i + 1];
            EXPECT_EQ(autoSurfaceMode(mixed, 1000, 1000, 0.99 * other * 1000.0, 0), SurfaceMode::Exact)
                << int(shape) << " " << n;
            EXPECT_EQ(autoSurfaceMode(mixed, 1000, 1000, 1.01 * other * 1000.0, 0), SurfaceMode::Guided)
                << int(shape) << " " << n;
        }
    }
    EXPECT_EQ(parseSurfaceMode("auto"), SurfaceMode::Auto);
    EXPECT_STREQ(surfaceModeName(SurfaceMode::Auto), "auto");

    // A render takes the route it reports, to the bit: the exact march for a
    // small image of a crowd of spheres, or of superellipsoids, and the guide
    // for many samples of either.
    struct Case
    {
        int samples;
        bool superellipsoids;
        SurfaceMode expected;
    };
    for (const Case c : {Case{1, false, SurfaceMode::Exact}, Case{4096, false, SurfaceMode::Guided},
                         Case{1, true, SurfaceMode::Exact}, Case{4096, true, SurfaceMode::Guided}}) {
        SCOPED_TRACE(std::to_string(c.samples) + (c.superellipsoids ? " superellipsoids" : " spheres"));
        Scene scene;
        scene.voxelSize = 0.1;
        scene.magic = 0.5;
        scene.keys = spheres(100);
        if (c.superellipsoids) {
            for (Key& key : scene.keys) {
                key.shape = Shape::Superellipsoid;
                key.n = 3.0;
            }
        }
        Camera camera;
        camera.position = Vec3d(2.5, 2.5, 12.0);
        camera.lookAt = Vec3d(2.5, 2.5, 0.0);
        camera.width = 8;
        camera.height = 6;
        camera.specified = true;
        scene.camera = camera;
        scene.render.samples = c.samples;
        RenderOptions automatic, chosen;
        chosen.surface = c.expected;
        const RenderResult a = renderFrame(scene, 0, automatic), b = renderFrame(scene, 0, chosen);
        EXPECT_EQ(a.surface, c.expected);
        EXPECT_EQ(b.surface, c.expected);
        ASSERT_EQ(a.image.rgba.size(), b.image.rgba.size());
        EXPECT_TRUE(a.image.rgba == b.image.rgba);
        EXPECT_GT(a.coverage, 0.0);
    }
}
