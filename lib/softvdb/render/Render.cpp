#include "softvdb/render/Render.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Memory.h"
#include "softvdb/field/FieldSampler.h"
#include "softvdb/grid/Mesh.h"
#include "softvdb/grid/Rasterize.h"
#include "softvdb/render/Ground.h"
#include "softvdb/render/RayScene.h"
#include "softvdb/render/Shading.h"
#include "softvdb/render/SurfaceRegions.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace softvdb {

namespace {

BBoxd keyBounds(const std::vector<Key>& keys)
{
    if (keys.empty()) return BBoxd(Vec3d(-1.0), Vec3d(1.0));
    BBoxd bounds = keys.front().worldBounds();
    for (const Key& key : keys) bounds.expand(key.worldBounds());
    return bounds;
}

/// The world box of where a key's surface likely lies: its box shrunk to the
/// level of half the Magic (half, to leave room for blending with neighbours).
BBoxd surfaceBounds(const Key& key, double magic)
{
    const double level = std::min(1.0, 0.5 * magic / key.weight);
    Key shrunk = key;
    if (level >= 1.0) return key.worldBounds();
    switch (key.shape) {
    case Shape::Algebraic:
        for (int a = 0; a < 3; ++a) shrunk.axes[a] *= std::pow(1.0 - level, 1.0 / key.exponents[a]);
        break;
    case Shape::Sphere:
    case Shape::Superellipsoid:
    case Shape::Cylinder: shrunk.axes *= std::sqrt(key.kernel.inverse(level)); break;
    }
    return shrunk.worldBounds();
}

std::vector<Light> sceneLights(const Scene& scene)
{
    if (!scene.lights.empty()) return scene.lights;
    Light key;  // a default key light from above, front, left
    key.direction = Vec3d(-0.5, -1.0, -0.3).unit();
    return {key};
}

/// Stratified grid of at least `samples` cells: columns × rows.
std::pair<int, int> strata(int samples)
{
    const int columns = int(std::ceil(std::sqrt(double(samples)) - 1e-9));
    const int rows = (samples + columns - 1) / columns;
    return {columns, rows};
}

} // namespace

Camera renderCamera(const Scene& scene, const std::optional<std::pair<int, int>>& resolution)
{
    Camera camera = scene.camera;
    if (resolution) {
        if (resolution->first < 1 || resolution->second < 1 || resolution->first > kMaxResolution
            || resolution->second > kMaxResolution) {
            throw InputError("resolution must be between 1 and " + std::to_string(kMaxResolution) + " pixels a side");
        }
        camera.width = resolution->first;
        camera.height = resolution->second;
    }
    if (!camera.specified) {
        // One camera for the whole animation, so a sequence does not jump.
        BBoxd bounds;
        bool any = false;
        const auto add = [&](const std::vector<Key>& keys) {
            for (const Key& key : keys) {
                if (key.sign < 0.0) continue;  // negative keys only carve
                const BBoxd b = surfaceBounds(key, scene.magic);
                if (any) bounds.expand(b); else bounds = b;
                any = true;
            }
        };
        if (scene.animated()) { for (const Frame& f : scene.frames) add(f.keys); } else add(scene.keys);
        if (!any) bounds = BBoxd(Vec3d(-1.0), Vec3d(1.0));
        camera = frameBounds(bounds, camera.width, camera.height);
    }
    return camera;
}

RenderResult renderFrame(const Scene& scene, int frame, const RenderOptions& options, const RunSettings& run)
{
    const std::vector<Key>& keys = scene.keysOfFrame(frame);
    const int samples = options.samples.value_or(scene.render.samples);
    if (samples < 1 || samples > kMaxSamples) {
        throw InputError("samples must be between 1 and " + std::to_string(kMaxSamples));
    }
    RenderResult result{Image(), PinholeCamera(renderCamera(scene, options.resolution))};
    const PinholeCamera& camera = result.camera;
    // The work and the buffers, before any is allocated.
    const double pixels = double(camera.width()) * double(camera.height());
    const double cameraSamples = pixels * double(strata(samples).first * strata(samples).second);
    if (cameraSamples > kMaxSamplesPerFrame) {
        std::ostringstream message;
        message.precision(3);
        message << camera.width() << "x" << camera.height() << " pixels at " << samples << " samples is "
                << cameraSamples << " camera samples, more than the " << kMaxSamplesPerFrame
                << " a frame may; lower the resolution or the samples";
        throw InputError(message.str());
    }
    // RGBA, depth and normals in float, their half copies for the EXR.
    constexpr double kImageBytesPerPixel = (4 + 1 + 3) * sizeof(float) + (4 + 3) * 2;
    std::ostringstream imageDetail;
    imageDetail << camera.width() << "x" << camera.height() << " pixels";
    checkMemory("image", pixels * kImageBytesPerPixel, run.maxMemoryBytes, imageDetail.str(),
                MemoryLimitError::kImageHint);

    // The surface as Embree sees it: regions of the exact field (no grid is
    // needed), or the mesh of the summed grid.
    const FieldSampler sampler(keys);
    const double h = scene.voxelSize;
    std::unique_ptr<RayScene> surfaces;
    if (options.surface == SurfaceMode::Direct) {
        run.report("surface bounds", 0.0);
        RegionSettings regions;
        regions.voxelSize = h;
        regions.maxMemoryBytes = run.maxMemoryBytes;
        MarchSettings march;
        march.magic = scene.magic;
        // Far below a voxel: the crossing is bracketed to 1e-6 h (Embree hands
        // it back as a float, so about 1e-7 of the distance), and only
        // features thinner than 1e-3 h can slip between the smallest steps.
        march.minStep = 1e-3 * h;
        march.tolerance = 1e-6 * h;
        surfaces = RayScene::fromField(findSurfaceRegions(keys, scene.magic, regions), sampler, march, normalStep(h));
    } else {
        const openvdb::FloatGrid::Ptr field = buildField(keys, scene.voxelSize, run);
        run.report("meshing", 0.0);
        MeshSettings meshSettings;
        meshSettings.magic = scene.magic;
        surfaces = RayScene::fromMesh(extractMesh(*field, sampler, meshSettings));
    }
    result.primitives = surfaces->primitiveCount();
    checkFloatPrecision(keys, scene.voxelSize, "a render");

    ShadingSettings shading;
    shading.shadows = scene.render.shadows;
    shading.ambientOcclusionSamples = scene.render.ambientOcclusionSamples;
    shading.ambient = scene.render.ambient;
    const BBoxd bounds = keyBounds(keys);
    shading.ambientOcclusionDistance = 0.1 * bounds.extents().length();
    // Off the surface by a fraction of a voxel: above float rounding of ray
    // origins (1e-7 of the scene's size), below anything the field resolves.
    shading.rayOffset = std::max(0.05 * h, 1e-6 * bounds.extents().length());
    const Shader shader(*surfaces, scene.ground, sceneLights(scene), shading);

    const auto [columns, rows] = strata(samples);
    result.samplesPerPixel = columns * rows;
    const double weight = 1.0 / double(result.samplesPerPixel);
    const int width = camera.width(), height = camera.height();
    result.image = Image(width, height);
    Image& image = result.image;
    const Ground& ground = scene.ground;

    const auto renderPixel = [&](int px, int py) {
        Vec3d color(0.0), normalSum(0.0);
        double alpha = 0.0, nearest = INFINITY;
        int sampleIndex = 0;
        for (int sy = 0; sy < rows; ++sy) {
            for (int sx = 0; sx < columns; ++sx, ++sampleIndex) {
                PixelRandom random{std::uint64_t(px), std::uint64_t(py), std::uint64_t(sampleIndex)};
                // One sample: the pixel centre; more: jittered strata.
                const double ox = result.samplesPerPixel == 1 ? 0.5 : (sx + random.uniform()) / columns;
                const double oy = result.samplesPerPixel == 1 ? 0.5 : (sy + random.uniform()) / rows;
                const Ray ray = camera.ray(px + ox, py + oy);
                const double groundT = groundDistance(ground, ray);
                const std::optional<SurfaceHit> hit = surfaces->intersect(ray, 0.0, groundT);
                if (!hit && !std::isfinite(groundT)) continue;
                const bool onSurface = hit.has_value();
                const double t = onSurface ? hit->t : groundT;
                const Vec3d point = ray.origin + ray.direction * t;
                const Vec3d normal = onSurface ? hit->normal : Vec3d(0.0, ray.origin[1] >= ground.height ? 1.0 : -1.0, 0.0);
                normalSum += normal;
                nearest = std::min(nearest, camera.depth(point));
                if (!onSurface && ground.matte) {
                    // A shadow catcher: no colour, the shadow's opacity as alpha.
                    alpha += shader.shadowOpacity(point, normal, random);
                    continue;
                }
                const Vec3d albedo = onSurface ? sampler.color(point, Vec3d(0.8), scene.render.colorSharpness) : ground.color;
                color += shader.shade(point, normal, -ray.direction, albedo, onSurface, random);
                alpha += 1.0;
            }
        }
        const std::size_t i = image.index(px, py);
        for (int c = 0; c < 3; ++c) image.rgba[4 * i + c] = float(color[c] * weight);
        image.rgba[4 * i + 3] = float(alpha * weight);
        image.depth[i] = float(nearest);
        const double length = normalSum.length();
        if (length > 0.0) {
            for (int c = 0; c < 3; ++c) image.normal[3 * i + c] = float(normalSum[c] / length);
        }
    };

    // Bands of rows, so progress is reported from this thread between them.
    constexpr int kBandRows = 32;
    for (int band = 0; band < height; band += kBandRows) {
        run.report("rendering", double(band) / height);
        const int bandEnd = std::min(height, band + kBandRows);
        tbb::parallel_for(tbb::blocked_range2d<int>(band, bandEnd, 8, 0, width, 16),
                          [&](const tbb::blocked_range2d<int>& r) {
                              for (int py = r.rows().begin(); py != r.rows().end(); ++py)
                                  for (int px = r.cols().begin(); px != r.cols().end(); ++px) renderPixel(px, py);
                          });
    }
    run.report("rendering", 1.0);
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) result.coverage += image.alpha(px, py);
    return result;
}

} // namespace softvdb
