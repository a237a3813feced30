#include "softvdb/render/Render.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Memory.h"
#include "softvdb/field/FieldSampler.h"
#include "softvdb/grid/Mesh.h"
#include "softvdb/grid/Rasterize.h"
#include "softvdb/render/Cryptomatte.h"
#include "softvdb/render/Ground.h"
#include "softvdb/render/RayScene.h"
#include "softvdb/render/Shading.h"
#include "softvdb/render/SurfaceRegions.h"
#include "softvdb/scene/FrameMotion.h"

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

// The lights of a scene that gives none: the key carries the form, the sky
// (about 0.3 of the key's light on a face turned up) fills the shadows.
constexpr double kDefaultKeyIntensity = 1.0;
constexpr double kDefaultSkyIntensity = 0.4;
constexpr int kDefaultSkySamples = 8;

std::vector<Light> sceneLights(const Scene& scene)
{
    if (!scene.lights.empty()) return scene.lights;
    // A key light from above, front, left, and a dim sky in place of the flat
    // ambient term, so a side turned from the key is lit softly, not black;
    // a scene that sets an ambient term of its own keeps it, with the key.
    Light key;
    key.direction = Vec3d(-0.5, -1.0, -0.3).unit();
    key.intensity = kDefaultKeyIntensity;
    if (scene.render.ambient != kDefaultAmbient) return {key};
    Light sky = skyLight();
    sky.intensity = kDefaultSkyIntensity;
    sky.samples = kDefaultSkySamples;
    return {key, sky};
}

/// Where each pass's channels sit in a pixel's accumulator.
struct PassSlot
{
    RenderPass pass;
    int offset = 0;
    int count = 0;
};

int passChannels(RenderPass pass)
{
    switch (pass) {
    case RenderPass::Field: return 1;
    case RenderPass::Motion: return 2;
    case RenderPass::Cryptomatte: return 0;  // its own layers
    default: return 3;
    }
}

constexpr int kMaxPassFloats = 32;

/// A pass's image layer: its EXR name and channels, filled with zeros.
ImageLayer passLayer(RenderPass pass, std::size_t pixels)
{
    ImageLayer layer;
    layer.name = std::string(renderPassName(pass));
    switch (pass) {
    case RenderPass::Position: layer.channels = {"X", "Y", "Z"}; layer.fullFloat = true; break;
    case RenderPass::Field: layer.channels = {"V"}; layer.fullFloat = true; break;
    case RenderPass::Motion: layer.channels = {"X", "Y"}; layer.fullFloat = true; break;
    default: layer.channels = {"R", "G", "B"}; break;
    }
    layer.data.assign(pixels * layer.channels.size(), 0.0f);
    return layer;
}

/// The names the Cryptomatte manifest lists: each key's id (key_<index>
/// where it has none), then the ground where it is seen as an object.
std::vector<std::string> cryptomatteNames(const std::vector<Key>& keys, const Ground& ground)
{
    std::vector<std::string> names;
    names.reserve(keys.size() + 1);
    for (std::size_t k = 0; k < keys.size(); ++k) names.push_back(keys[k].id.empty() ? "key_" + std::to_string(k) : keys[k].id);
    if (ground.enabled && !ground.matte) names.push_back("ground");
    return names;
}

/// A shutter [open, close] softvdb renders: finite, in order, within the limit.
bool validShutter(double open, double close)
{
    return std::isfinite(open) && std::isfinite(close) && open <= close && std::abs(open) <= kMaxShutterFrames
           && std::abs(close) <= kMaxShutterFrames;
}

/// Stratified grid of at least `samples` cells: columns × rows.
std::pair<int, int> strata(int samples)
{
    const int columns = int(std::ceil(std::sqrt(double(samples)) - 1e-9));
    const int rows = (samples + columns - 1) / columns;
    return {columns, rows};
}

} // namespace

std::pair<double, double> parseShutter(const std::string& text)
{
    const std::size_t comma = text.find(',');
    double open = NAN, close = NAN;
    try {
        std::size_t used = 0;
        if (comma != std::string::npos) {
            open = std::stod(text.substr(0, comma), &used);
            if (used != comma) open = NAN;
            const std::string rest = text.substr(comma + 1);
            close = std::stod(rest, &used);
            if (used != rest.size()) close = NAN;
        }
    } catch (const std::exception&) {
        open = close = NAN;
    }
    if (!(std::isfinite(open) && std::isfinite(close))) {
        throw InputError("--shutter: expected OPEN,CLOSE in frames, for example -0.25,0.25, got '" + text + "'");
    }
    if (!validShutter(open, close)) {
        throw InputError("--shutter: the shutter must open before it closes, within "
                         + std::to_string(int(kMaxShutterFrames)) + " frames of the frame, got '" + text + "'");
    }
    return {open, close};
}

Camera renderCamera(const Scene& scene, int frame, const std::optional<std::pair<int, int>>& resolution)
{
    Camera camera = scene.cameraOfFrame(frame);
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
    RenderResult result{Image(), PinholeCamera(renderCamera(scene, frame, options.resolution))};
    const PinholeCamera& camera = result.camera;  // the frame's; a blurred sample may see another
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
    // The passes asked for: where each sits in a pixel's accumulator.
    const std::vector<RenderPass>& passes = options.passes ? *options.passes : scene.render.passes;
    std::vector<PassSlot> slots;
    int passFloats = 0;
    bool cryptomatte = false;
    for (const RenderPass pass : passes) {
        if (pass == RenderPass::Cryptomatte) {
            cryptomatte = true;
            continue;
        }
        slots.push_back({pass, passFloats, passChannels(pass)});
        passFloats += passChannels(pass);
    }
    // RGBA, depth and normals in float, their half copies for the EXR; the
    // passes in float and half, Cryptomatte's 12 floats.
    const double kImageBytesPerPixel = (4 + 1 + 3) * sizeof(float) + (4 + 3) * 2 + passFloats * (sizeof(float) + 2)
                                       + (cryptomatte ? 4 * kCryptomatteRanks / 2 * sizeof(float) : 0);
    std::ostringstream imageDetail;
    imageDetail << camera.width() << "x" << camera.height() << " pixels";
    checkMemory("image", pixels * kImageBytesPerPixel, run.maxMemoryBytes, imageDetail.str(),
                MemoryLimitError::kImageHint);

    // Motion blur: the shutter is cut into time slices, each a whole scene of
    // its own (the keys and the camera at that time), and each pixel sample
    // sees one of them, every slice as often in each pixel. Each slice keeps
    // the exactness and the no-miss guarantee of a still frame.
    const auto [columns, rows] = strata(samples);
    const int samplesPerPixel = columns * rows;
    const std::optional<std::pair<double, double>> shutter = options.shutter ? options.shutter : scene.render.shutter;
    std::vector<double> times;  // absolute frame times of the slices; empty: the frame's instant
    if (shutter) {
        if (!validShutter(shutter->first, shutter->second)) {
            throw InputError("the shutter must be [open, close] with open ≤ close, within "
                             + std::to_string(int(kMaxShutterFrames)) + " frames of the frame");
        }
        int count = 1;  // the largest divisor of the samples up to kMaxShutterSlices
        for (int d = 1; d <= std::min(samplesPerPixel, kMaxShutterSlices); ++d) {
            if (samplesPerPixel % d == 0) count = d;
        }
        for (int k = 0; k < count; ++k) {
            times.push_back(frame + shutter->first + (shutter->second - shutter->first) * (k + 0.5) / count);
        }
    }
    const int sliceCount = times.empty() ? 1 : int(times.size());

    const double h = scene.voxelSize;
    struct Slice
    {
        std::vector<Key> keys;
        std::optional<PinholeCamera> camera;  // none: the frame's
        std::unique_ptr<FieldSampler> sampler;
        std::unique_ptr<RayScene> surfaces;
        std::unique_ptr<Shader> shader;
    };
    std::vector<Slice> slices(sliceCount);
    for (int k = 0; k < sliceCount; ++k) {
        Slice& slice = slices[k];
        slice.keys = times.empty() ? keys : keysAt(scene, times[k]);
        if (!times.empty() && scene.animated()) {
            Camera at = cameraAt(scene, times[k]);
            if (at.specified) {
                at.width = camera.width();
                at.height = camera.height();
                slice.camera.emplace(at);
            }
        }
        // The surface as Embree sees it: regions of the exact field (no grid
        // is needed), or the mesh of the summed grid.
        slice.sampler = std::make_unique<FieldSampler>(slice.keys);
        if (options.surface == SurfaceMode::Direct) {
            run.report("surface bounds", double(k) / sliceCount);
            RegionSettings regions;
            regions.voxelSize = h;
            regions.maxMemoryBytes = sliceCount == 1 ? run.maxMemoryBytes : memoryLimitBytes(run.maxMemoryBytes) / sliceCount;
            MarchSettings march;
            march.magic = scene.magic;
            // Far below a voxel: the crossing is bracketed to 1e-6 h (Embree hands
            // it back as a float, so about 1e-7 of the distance), and only
            // features thinner than 1e-3 h can slip between the smallest steps.
            march.minStep = 1e-3 * h;
            march.tolerance = 1e-6 * h;
            slice.surfaces = RayScene::fromField(findSurfaceRegions(slice.keys, scene.magic, regions), *slice.sampler,
                                                 march, normalStep(h));
        } else {
            const openvdb::FloatGrid::Ptr field = buildField(slice.keys, scene.voxelSize, run);
            run.report("meshing", 0.0);
            MeshSettings meshSettings;
            meshSettings.magic = scene.magic;
            slice.surfaces = RayScene::fromMesh(extractMesh(*field, *slice.sampler, meshSettings));
        }
        result.primitives = std::max(result.primitives, slice.surfaces->primitiveCount());
        checkFloatPrecision(slice.keys, scene.voxelSize, "a render");

        ShadingSettings shading;
        shading.shadows = scene.render.shadows;
        shading.ambientOcclusionSamples = scene.render.ambientOcclusionSamples;
        shading.ambient = scene.render.ambient;
        const BBoxd bounds = keyBounds(slice.keys);
        shading.ambientOcclusionDistance = 0.1 * bounds.extents().length();
        // Off the surface by a fraction of a voxel: above float rounding of ray
        // origins (1e-7 of the scene's size), below anything the field resolves.
        shading.rayOffset = std::max(0.05 * h, 1e-6 * bounds.extents().length());
        slice.shader = std::make_unique<Shader>(*slice.surfaces, scene.ground, sceneLights(scene), shading);
    }

    result.samplesPerPixel = samplesPerPixel;
    const double weight = 1.0 / double(result.samplesPerPixel);
    const int width = camera.width(), height = camera.height();
    result.image = Image(width, height);
    Image& image = result.image;
    const Ground& ground = scene.ground;
    const std::size_t pixelCount = std::size_t(width) * std::size_t(height);
    for (const PassSlot& slot : slots) image.layers.push_back(passLayer(slot.pass, pixelCount));
    const std::vector<std::string> objectNames = cryptomatteNames(keys, ground);
    std::optional<CryptomatteLayer> crypto;
    if (cryptomatte) crypto.emplace("CryptoKey", objectNames, width, height);
    const bool withPasses = !slots.empty() || cryptomatte;
    // The keys' motion to the neighbouring frame, for the motion pass.
    std::optional<FrameMotion> motion;
    if (std::find(passes.begin(), passes.end(), RenderPass::Motion) != passes.end()) motion.emplace(scene, frame);
    // A point's pixel position (x right, y down) from a worldToNDC matrix:
    // this frame's, and for the motion pass the neighbouring frame's.
    const Mat4d worldToNdc = camera.worldToNdc();
    const Mat4d motionWorldToNdc = [&] {
        if (!motion || !motion->moving()) return worldToNdc;
        // The other frame's view at this frame's resolution, as the shutter's slices take it.
        Camera other = renderCamera(scene, motion->otherFrame(), options.resolution);
        other.width = camera.width();
        other.height = camera.height();
        return PinholeCamera(other).worldToNdc();
    }();
    // Nothing for a point at or behind the camera's plane.
    const auto pixelOf = [&](const Mat4d& matrix, const Vec3d& p) -> std::optional<std::pair<double, double>> {
        const openvdb::Vec4d h = openvdb::Vec4d(p[0], p[1], p[2], 1.0) * matrix;
        if (!(h[3] > 0.0)) return std::nullopt;
        return std::pair<double, double>(h[0] / h[3] * width, h[1] / h[3] * height);
    };

    const auto renderPixel = [&](int px, int py) {
        Vec3d color(0.0), normalSum(0.0);
        double alpha = 0.0, nearest = INFINITY;
        double passSum[kMaxPassFloats] = {};
        std::vector<CryptomatteSample> objects;
        // One covered sample's passes: what it adds to each.
        const auto addPasses = [&](const FieldSampler& sampler, const Vec3d& point, const Vec3d& albedo,
                                   const ShadeParts& parts, int object) {
            for (const PassSlot& slot : slots) {
                double* out = passSum + slot.offset;
                const auto add3 = [&](const Vec3d& v) { for (int c = 0; c < 3; ++c) out[c] += v[c]; };
                switch (slot.pass) {
                case RenderPass::Position: add3(point); break;
                case RenderPass::Albedo: add3(albedo); break;
                case RenderPass::Diffuse: add3(parts.diffuse); break;
                case RenderPass::Specular: add3(parts.specular); break;
                case RenderPass::Ambient: add3(parts.ambient); break;
                case RenderPass::Shadow: add3(parts.shadow); break;
                case RenderPass::AmbientOcclusion: add3(Vec3d(parts.open)); break;
                case RenderPass::Field: out[0] += sampler.value(point); break;
                case RenderPass::Motion: {
                    // Where the point is in the neighbouring frame's picture, per frame,
                    // in pixels; +y up, as Nuke's motion vectors. The ground holds still,
                    // but moves on screen when the camera does.
                    const bool onKey = object >= 0 && object < int(keys.size());
                    const double frames = motion->frames();
                    const Vec3d moved = onKey ? point + motion->velocity(sampler, point) * frames : point;
                    const auto from = pixelOf(worldToNdc, point), to = pixelOf(motionWorldToNdc, moved);
                    if (!from || !to) break;  // behind the other camera: no screen motion to give
                    out[0] += (to->first - from->first) / frames;
                    out[1] += (from->second - to->second) / frames;
                    break;
                }
                case RenderPass::Cryptomatte: break;
                }
            }
            if (crypto && object >= 0) {
                auto it = std::find_if(objects.begin(), objects.end(),
                                       [&](const CryptomatteSample& s) { return s.object == std::uint32_t(object); });
                if (it == objects.end()) objects.push_back({std::uint32_t(object), 1.0});
                else it->coverage += 1.0;
            }
        };
        int sampleIndex = 0;
        for (int sy = 0; sy < rows; ++sy) {
            for (int sx = 0; sx < columns; ++sx, ++sampleIndex) {
                PixelRandom random{std::uint64_t(px), std::uint64_t(py), std::uint64_t(sampleIndex)};
                // Each slice equally often in a pixel, in an order that differs from pixel to pixel.
                const Slice& slice = slices[sliceCount == 1 ? 0
                                                            : (std::size_t(sampleIndex) + std::size_t(px) * 7919u
                                                               + std::size_t(py) * 104729u) % std::size_t(sliceCount)];
                const PinholeCamera& camera = slice.camera ? *slice.camera : result.camera;
                const FieldSampler& sampler = *slice.sampler;
                const RayScene& surfaces = *slice.surfaces;
                const Shader& shader = *slice.shader;
                // One sample: the pixel centre; more: jittered strata.
                const double ox = result.samplesPerPixel == 1 ? 0.5 : (sx + random.uniform()) / columns;
                const double oy = result.samplesPerPixel == 1 ? 0.5 : (sy + random.uniform()) / rows;
                const Ray ray = camera.ray(px + ox, py + oy);
                const double groundT = groundDistance(ground, ray);
                const std::optional<SurfaceHit> hit = surfaces.intersect(ray, 0.0, groundT);
                if (!hit && !std::isfinite(groundT)) continue;
                const bool onSurface = hit.has_value();
                const double t = onSurface ? hit->t : groundT;
                const Vec3d point = ray.origin + ray.direction * t;
                const Vec3d normal = onSurface ? hit->normal : Vec3d(0.0, ray.origin[1] >= ground.height ? 1.0 : -1.0, 0.0);
                normalSum += normal;
                nearest = std::min(nearest, result.camera.depth(point));
                if (!onSurface && ground.matte) {
                    // A shadow catcher: no colour, the shadow's opacity as alpha.
                    if (withPasses) {
                        const ShadeParts parts = shader.shadeParts(point, normal, -ray.direction, Vec3d(0.0), false, random);
                        alpha += parts.shadowOpacity;
                        addPasses(sampler, point, Vec3d(0.0), parts, -1);
                    } else {
                        alpha += shader.shadowOpacity(point, normal, random);
                    }
                    continue;
                }
                const Vec3d albedo = onSurface ? sampler.color(point, Vec3d(0.8), scene.render.colorSharpness) : ground.color;
                if (withPasses) {
                    const ShadeParts parts = shader.shadeParts(point, normal, -ray.direction, albedo, onSurface, random);
                    color += parts.color;
                    const int object = onSurface ? sampler.dominantKey(point) : int(keys.size());
                    addPasses(sampler, point, albedo, parts, object);
                } else {
                    color += shader.shade(point, normal, -ray.direction, albedo, onSurface, random);
                }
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
        for (std::size_t l = 0; l < slots.size(); ++l) {
            for (int c = 0; c < slots[l].count; ++c) {
                image.layers[l].data[std::size_t(slots[l].count) * i + c] = float(passSum[slots[l].offset + c] * weight);
            }
        }
        if (crypto) {
            for (CryptomatteSample& s : objects) s.coverage *= weight;
            crypto->setPixel(i, objects);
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
    if (crypto) crypto->addTo(image);
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) result.coverage += image.alpha(px, py);
    return result;
}

} // namespace softvdb
