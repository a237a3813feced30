#include "softvdb/render/Render.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Memory.h"
#include "softvdb/core/Text.h"
#include "softvdb/field/FieldSampler.h"
#include "softvdb/grid/BandField.h"
#include "softvdb/grid/Lattice.h"
#include "softvdb/grid/Mesh.h"
#include "softvdb/grid/Rasterize.h"
#include "softvdb/render/Cryptomatte.h"
#include "softvdb/render/Ground.h"
#include "softvdb/render/GuideMesh.h"
#include "softvdb/render/RayScene.h"
#include "softvdb/render/Shading.h"
#include "softvdb/render/SurfaceRegions.h"
#include "softvdb/scene/FrameMotion.h"

#include <fmt/format.h>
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
    shrunk.axes = key.falloff().surfaceAxes(key.axes, level);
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
    case RenderPass::Motion: return 4;
    case RenderPass::Cryptomatte: return 0; // its own layers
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
    case RenderPass::Position:
        layer.channels = {"X", "Y", "Z"};
        layer.fullFloat = true;
        break;
    case RenderPass::Field:
        layer.channels = {"V"};
        layer.fullFloat = true;
        break;
    case RenderPass::Motion:
        layer.channels = {"X", "Y", "Z", "W"};
        layer.fullFloat = true;
        break;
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
    for (std::size_t k = 0; k < keys.size(); ++k)
        names.push_back(keys[k].id.empty() ? "key_" + std::to_string(k) : keys[k].id);
    if (ground.enabled && !ground.matte) names.push_back("ground");
    return names;
}

/// A shutter [open, close] softvdb renders: finite, in order, within the limit.
bool validShutter(double open, double close)
{
    return std::isfinite(open) && std::isfinite(close) && open <= close && std::abs(open) <= kMaxShutterFrames
        && std::abs(close) <= kMaxShutterFrames;
}

/// Refuses a frame that would trace more rays than the limit, naming what
/// makes them.
void checkRays(const RenderPlan& plan, double maxRays)
{
    const double limit = maxRays > 0.0 ? maxRays : kDefaultMaxRays;
    if (plan.rays <= limit) return;
    const double perSample = plan.rays / (double(plan.camera.width()) * plan.camera.height() * plan.samplesPerPixel());
    throw InputError(fmt::format(
        "a render of {}x{} pixels at {} per pixel, each with up to {:.0f} rays (1 camera ray, then shadow, "
        "sky and ambient-occlusion rays), traces up to {:.6g} rays, more than the limit of {:.6g}; lower --samples, "
        "--resolution, render.ambient_occlusion or the lights' samples, or raise --max-rays",
        plan.camera.width(), plan.camera.height(), plural(std::size_t(plan.samplesPerPixel()), "sample"), perSample,
        plan.rays, limit));
}

/// Stratified grid of at least `samples` cells: columns × rows.
std::pair<int, int> strata(int samples)
{
    const int columns = int(std::ceil(std::sqrt(double(samples)) - 1e-9));
    const int rows = (samples + columns - 1) / columns;
    return {columns, rows};
}

} // namespace

const char* surfaceModeName(SurfaceMode mode)
{
    switch (mode) {
    case SurfaceMode::Auto: return "auto";
    case SurfaceMode::Guided: return "guided";
    case SurfaceMode::Exact: return "exact";
    case SurfaceMode::Mesh: return "mesh";
    }
    return "guided";
}

SurfaceMode parseSurfaceMode(const std::string& name)
{
    if (name == "auto") return SurfaceMode::Auto;
    if (name == "guided") return SurfaceMode::Guided;
    if (name == "exact" || name == "direct") return SurfaceMode::Exact;
    if (name == "mesh") return SurfaceMode::Mesh;
    throw InputError("surface: expected auto, guided, exact or mesh, got '" + name + "'");
}

std::pair<double, double> parseShutter(const std::string& text)
{
    const std::size_t comma = text.find(',');
    double open = NAN, close = NAN;
    // Decimal numbers, as every numeric option takes them (strtod reads hex).
    if (comma != std::string::npos && isDecimalNumber(std::string_view(text).substr(0, comma))
        && isDecimalNumber(std::string_view(text).substr(comma + 1))) {
        try {
            std::size_t used = 0;
            open = std::stod(text.substr(0, comma), &used);
            close = std::stod(text.substr(comma + 1), &used);
        } catch (const std::exception&) {
            open = close = NAN; // out of double's range
        }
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

Camera renderCamera(const Scene& scene, int frame)
{
    Camera camera = scene.cameraOfFrame(frame);
    if (!camera.specified) {
        // One camera for the whole animation, so a sequence does not jump.
        BBoxd bounds;
        bool any = false;
        const auto add = [&](const std::vector<Key>& keys) {
            for (const Key& key : keys) {
                if (key.sign < 0.0) continue; // negative keys only carve
                const BBoxd b = surfaceBounds(key, scene.magic);
                if (any)
                    bounds.expand(b);
                else
                    bounds = b;
                any = true;
            }
        };
        if (scene.animated()) {
            for (const Frame& f : scene.frames) add(f.keys);
        } else
            add(scene.keys);
        if (!any) bounds = BBoxd(Vec3d(-1.0), Vec3d(1.0));
        camera = frameBounds(bounds, camera.width, camera.height);
    }
    return camera;
}

RenderPlan planRender(const Scene& scene, int frame, const RunSettings& run)
{
    scene.keysOfFrame(frame); // throws for a frame the scene lacks
    const int samples = scene.render.samples;
    if (samples < 1 || samples > kMaxSamples) {
        throw InputError("samples must be between 1 and " + std::to_string(kMaxSamples));
    }
    RenderPlan plan(frame, PinholeCamera(renderCamera(scene, frame)));
    const PinholeCamera& camera = plan.camera;
    std::tie(plan.columns, plan.rows) = strata(samples);
    // The work and the buffers, before any is allocated.
    const double pixels = double(camera.width()) * double(camera.height());
    const double cameraSamples = pixels * double(plan.samplesPerPixel());
    if (cameraSamples > kMaxSamplesPerFrame) {
        std::ostringstream message;
        message.precision(3);
        message << camera.width() << "x" << camera.height() << " pixels at " << samples << " samples is "
                << cameraSamples << " camera samples, more than the " << kMaxSamplesPerFrame
                << " a frame may; lower the resolution or the samples";
        throw InputError(message.str());
    }
    plan.passes = scene.render.passes;
    int passFloats = 0;
    bool cryptomatte = false;
    for (const RenderPass pass : plan.passes) {
        cryptomatte = cryptomatte || pass == RenderPass::Cryptomatte;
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

    plan.lights = sceneLights(scene);
    if (plan.lights.size() > kMaxLights) {
        throw InputError(std::to_string(plan.lights.size()) + " lights, more than the " + std::to_string(kMaxLights)
                         + " a scene may have");
    }
    plan.shading.shadows = scene.render.shadows;
    plan.shading.ambientOcclusionSamples = scene.render.ambientOcclusionSamples;
    plan.shading.ambient = scene.render.ambient;
    plan.rays = cameraSamples * (1.0 + double(raysPerShadingPoint(plan.lights, plan.shading)));
    checkRays(plan, run.maxRays);

    // Motion blur: the shutter is cut into time slices, each a whole scene of
    // its own (the keys and the camera at that time), and each pixel sample
    // sees one of them, every slice as often in each pixel. Each slice keeps
    // the exactness and the no-miss guarantee of a still frame.
    const std::optional<std::pair<double, double>>& shutter = scene.render.shutter;
    // A shutter of 0,0 is the instant itself: the still frame's bytes.
    if (!shutter || (shutter->first == 0.0 && shutter->second == 0.0)) {
        plan.slices.push_back({double(frame), scene.keysOfFrame(frame), std::nullopt});
    } else {
        if (!validShutter(shutter->first, shutter->second)) {
            throw InputError("the shutter must be [open, close] with open ≤ close, within "
                             + std::to_string(int(kMaxShutterFrames)) + " frames of the frame");
        }
        int count = 1; // the largest divisor of the samples up to kMaxShutterSlices (one for an instant)
        for (int d = 1; shutter->first < shutter->second && d <= std::min(plan.samplesPerPixel(), kMaxShutterSlices);
             ++d) {
            if (plan.samplesPerPixel() % d == 0) count = d;
        }
        for (int k = 0; k < count; ++k) {
            RenderSlice slice;
            const double offset = shutter->first + (shutter->second - shutter->first) * (k + 0.5) / count;
            slice.time = frame + offset;
            slice.keys = keysAt(scene, frame, offset);
            // Moved by their velocities, keys may leave OpenVDB's range: said
            // with the scene's name, as for the frame's own keys.
            checkIndexRange(slice.keys, scene.voxelSize, scene.source);
            if (scene.animated()) {
                Camera at = cameraAt(scene, slice.time);
                if (at.specified) {
                    at.width = camera.width();
                    at.height = camera.height();
                    try {
                        slice.camera.emplace(at);
                    } catch (const InputError& e) {
                        // Each frame's camera was valid; the blend of two is not.
                        std::ostringstream where;
                        where << scene.source << ": frame " << frame << ", shutter time " << slice.time
                              << ": the camera blended between the frames around it: " << e.what()
                              << " (narrow the shutter, or add a frame between)";
                        throw InputError(where.str());
                    }
                }
            }
            plan.slices.push_back(std::move(slice));
        }
    }
    // The keys' motion to the neighbouring frame, for the motion pass.
    if (std::find(plan.passes.begin(), plan.passes.end(), RenderPass::Motion) != plan.passes.end()) {
        plan.motion.emplace(scene, frame);
        if (plan.motion->moving()) {
            // The other frame's view at this frame's resolution, as the shutter's slices take it.
            Camera other = renderCamera(scene, plan.motion->otherFrame());
            other.width = camera.width();
            other.height = camera.height();
            plan.motionCamera.emplace(other);
        }
    }
    return plan;
}

SurfaceMode autoSurfaceMode(const std::vector<Key>& keys, std::size_t regions, std::size_t regionKeys,
                            double expectedHits, int raysPerHit)
{
    if (regions == 0 || keys.empty()) return SurfaceMode::Guided;
    std::size_t other = 0;
    for (const Key& key : keys) other += !key.falloff().round();
    const double share = double(other) / double(keys.size());
    const double budget = kAutoExactBudgetRound + (kAutoExactBudgetOther - kAutoExactBudgetRound) * share;
    const double marched = expectedHits * (1.0 + double(std::max(raysPerHit, 0)));
    const double keysPerRegion = std::max(1.0, double(regionKeys) / double(regions));
    return marched * keysPerRegion < budget * double(regions) ? SurfaceMode::Exact : SurfaceMode::Guided;
}

namespace {

/// The camera's expected hits on `surface`: the fraction of a sparse grid
/// of its pixel-centre rays that hit, times every ray it will trace. The
/// same rays at any thread count, so the same choice.
double expectedCameraHits(const RayScene& surface, const CameraRays& rays)
{
    const int width = rays.camera.width(), height = rays.camera.height();
    const int columns = std::min(width, 48), rows = std::min(height, 27);
    std::size_t hits = 0;
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            const double px = (double(i) + 0.5) * double(width) / double(columns);
            const double py = (double(j) + 0.5) * double(height) / double(rows);
            hits += surface.intersect(rays.camera.ray(px, py), 0.0, INFINITY).has_value();
        }
    }
    const double fraction = double(hits) / (double(columns) * double(rows));
    return fraction * double(width) * double(height) * rays.samplesPerPixel;
}

} // namespace

/// findSurfaceRegionsWithin's budget: at least this many regions, and up to
/// this many a camera ray.
constexpr double kMinRegionBudget = 1 << 18;
constexpr double kRegionsPerCameraRay = 4.0;

RaySurface buildRayScene(const std::vector<Key>& keys, const FieldSampler& sampler, double magic, double voxelSize,
                         SurfaceMode mode, const RunSettings& run, double regionMemoryBytes,
                         const std::optional<CameraRays>& rays)
{
    const double h = voxelSize;
    MarchSettings march;
    march.magic = magic;
    // Far below a voxel: the crossing is bracketed to 1e-6 h (Embree hands
    // it back as a float, so about 1e-7 of the distance), and only
    // features thinner than 1e-3 h can slip between the smallest steps.
    march.minStep = 1e-3 * h;
    march.tolerance = 1e-6 * h;
    std::size_t regionKeys = 0; // the exact route's regions' key references, once built
    const auto exact = [&] {
        RegionSettings settings;
        settings.voxelSize = h;
        settings.maxMemoryBytes = regionMemoryBytes;
        // A region costs about what a ray does to find. Far more regions than
        // the image has camera rays (a preview of a large key at a fine voxel
        // size: millions of leaves for thousands of rays) take a coarser
        // lattice; a frame's render keeps its leaves.
        const double cameraRays =
            rays ? double(rays->camera.width()) * double(rays->camera.height()) * rays->samplesPerPixel : INFINITY;
        SurfaceRegions regions = findSurfaceRegionsWithin(
            keys, magic, settings, std::max(kMinRegionBudget, kRegionsPerCameraRay * cameraRays));
        regionKeys = regions.keys.size();
        return RayScene::fromField(std::move(regions), sampler, march, normalStep(h));
    };
    // The mesh of the field around the surface, as `mesh` makes it (the same
    // polygons as the full field's at the cost of the area), with normals.
    const auto mesh = [&] {
        openvdb::FloatGrid::Ptr field = buildBandField(keys, magic, h, run, BandUse::Mesh).grid;
        run.report("meshing", 0.0);
        MeshSettings meshSettings;
        meshSettings.magic = magic;
        Mesh triangles = polygonize(std::move(field), meshSettings); // the grid freed before the normals
        setNormals(triangles, sampler, h);
        return triangles;
    };
    RaySurface out;
    std::unique_ptr<RayScene> field; // the exact route's surface, once built
    out.route = mode;
    if (mode == SurfaceMode::Auto) {
        out.route = SurfaceMode::Guided;
        if (rays) {
            field = exact();
            out.route = autoSurfaceMode(keys, field->primitiveCount(), regionKeys, expectedCameraHits(*field, *rays),
                                        rays->raysPerHit);
        }
    }
    switch (out.route) {
    case SurfaceMode::Auto: break; // resolved above
    case SurfaceMode::Exact: out.scene = field ? std::move(field) : exact(); return out;
    case SurfaceMode::Guided: {
        const Mesh triangles = mesh();
        const GuideMesh guide = liftedToEnclose(triangles, sampler, magic, h);
        // Where the march looks around a guide's hit: from just before it
        // (the guide's least lift, so the window opens outside the surface)
        // to a margin past where the mesh lies behind it, or failing that up
        // to two voxels past it.
        GuideWindow window;
        window.before = 0.05 * h;
        window.margin = 0.1 * h;
        window.after = 2.0 * h;
        out.scene = RayScene::guided(triangles, guide, window, field ? std::move(field) : exact(), sampler, march,
                                     normalStep(h));
        return out;
    }
    case SurfaceMode::Mesh: out.scene = RayScene::fromMesh(mesh()); return out;
    }
    throw Error("unknown surface mode");
}

namespace {

/// A slice of the shutter ready to trace: its field, its surface as Embree
/// sees it, and its shader.
struct TracedSlice
{
    const RenderSlice* plan = nullptr;
    std::unique_ptr<FieldSampler> sampler;
    std::unique_ptr<RayScene> surfaces;
    std::unique_ptr<Shader> shader;
};

/// Builds each slice's surface: regions of the exact field (no grid is
/// needed), or the mesh of the field around the surface.
std::vector<TracedSlice> buildSlices(const Scene& scene, const RenderPlan& plan, const RenderOptions& options,
                                     const RunSettings& run, RenderResult& result)
{
    const double h = scene.voxelSize;
    const std::size_t sliceCount = plan.slices.size();
    std::vector<TracedSlice> slices(sliceCount);
    for (std::size_t k = 0; k < sliceCount; ++k) {
        TracedSlice& slice = slices[k];
        slice.plan = &plan.slices[k];
        const std::vector<Key>& keys = slice.plan->keys;
        slice.sampler = std::make_unique<FieldSampler>(keys);
        run.report("surface bounds", double(k) / double(sliceCount));
        const double regionMemory =
            sliceCount == 1 ? run.maxMemoryBytes : memoryLimitBytes(run.maxMemoryBytes) / double(sliceCount);
        // Auto decides on the first slice; a shutter's slices hold the same keys, moved.
        const SurfaceMode mode = k == 0 ? options.surface : result.surface;
        const CameraRays rays{slice.plan->camera ? *slice.plan->camera : plan.camera,
                              plan.samplesPerPixel() / double(sliceCount),
                              raysPerShadingPoint(plan.lights, plan.shading)};
        RaySurface surface = buildRayScene(keys, *slice.sampler, scene.magic, h, mode, run, regionMemory, rays);
        result.surface = surface.route;
        slice.surfaces = std::move(surface.scene);
        result.primitives = std::max(result.primitives, slice.surfaces->primitiveCount());
        checkFloatPrecision(keys, scene.voxelSize, "a render", scene.source);

        ShadingSettings shading = plan.shading;
        const BBoxd bounds = keyBounds(keys);
        shading.ambientOcclusionDistance = 0.1 * bounds.extents().length();
        // Off the surface by a fraction of a voxel: above float rounding of ray
        // origins (1e-7 of the scene's size), below anything the field resolves.
        shading.rayOffset = std::max(0.05 * h, 1e-6 * bounds.extents().length());
        slice.shader = std::make_unique<Shader>(*slice.surfaces, scene.ground, plan.lights, shading);
    }
    return slices;
}

/// Where each pass's channels sit in a pixel's accumulator.
std::vector<PassSlot> passSlots(const std::vector<RenderPass>& passes)
{
    std::vector<PassSlot> slots;
    int offset = 0;
    for (const RenderPass pass : passes) {
        if (pass == RenderPass::Cryptomatte) continue;
        slots.push_back({pass, offset, passChannels(pass)});
        offset += passChannels(pass);
    }
    return slots;
}

/// Traces and shades the samples of one pixel at a time into the image.
class PixelTracer
{
public:
    PixelTracer(const Scene& scene, const RenderPlan& plan, const std::vector<TracedSlice>& slices, Image& image,
                std::optional<CryptomatteLayer>& crypto)
        : mScene(scene)
        , mPlan(plan)
        , mSlices(slices)
        , mImage(image)
        , mCrypto(crypto)
        , mSlots(passSlots(plan.passes))
        , mKeyCount(scene.keysOfFrame(plan.frame).size())
        , mWorldToNdc(plan.camera.worldToNdc())
        , mMotionWorldToNdc(plan.motionCamera ? plan.motionCamera->worldToNdc() : mWorldToNdc)
        , mWithPasses(!mSlots.empty() || crypto.has_value())
    {}

    void render(int px, int py) const;

private:
    struct Accumulator
    {
        Vec3d color{0.0}, normalSum{0.0};
        double alpha = 0.0, nearest = INFINITY;
        double passSum[kMaxPassFloats] = {};
        std::vector<CryptomatteSample> objects;
    };

    void sample(const Ray& ray, const TracedSlice& slice, PixelRandom& random, Accumulator& a) const;
    void addPasses(Accumulator& a, const FieldSampler& sampler, const Vec3d& point, const Vec3d& albedo,
                   const ShadeParts& parts, int object) const;
    /// A point's pixel position (x right, y down) from a worldToNDC matrix;
    /// nothing for a point at or behind the camera's plane.
    std::optional<std::pair<double, double>> pixelOf(const Mat4d& matrix, const Vec3d& p) const
    {
        const openvdb::Vec4d h = openvdb::Vec4d(p[0], p[1], p[2], 1.0) * matrix;
        if (!(h[3] > 0.0)) return std::nullopt;
        return std::pair<double, double>(h[0] / h[3] * mImage.width, h[1] / h[3] * mImage.height);
    }

    const Scene& mScene;
    const RenderPlan& mPlan;
    const std::vector<TracedSlice>& mSlices;
    Image& mImage;
    std::optional<CryptomatteLayer>& mCrypto;
    const std::vector<PassSlot> mSlots;
    const std::size_t mKeyCount;
    const Mat4d mWorldToNdc, mMotionWorldToNdc;
    const bool mWithPasses;
};

void PixelTracer::addPasses(Accumulator& a, const FieldSampler& sampler, const Vec3d& point, const Vec3d& albedo,
                            const ShadeParts& parts, int object) const
{
    for (const PassSlot& slot : mSlots) {
        double* out = a.passSum + slot.offset;
        const auto add3 = [&](const Vec3d& v) {
            for (int c = 0; c < 3; ++c) out[c] += v[c];
        };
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
            // Blender's vector pass: where the point was a frame before less
            // where it is (X, Y), and where it is less where it will be a
            // frame later (Z, W), in pixels, +y up. The motion is linear over
            // the frame, so both halves hold minus the forward motion toward
            // the neighbouring frame's picture. The ground holds still, but
            // moves on screen when the camera does.
            const FrameMotion& motion = *mPlan.motion;
            const bool onKey = object >= 0 && object < int(mKeyCount);
            const double frames = motion.frames();
            const Vec3d moved = onKey ? point + motion.velocity(sampler, point) * frames : point;
            const auto from = pixelOf(mWorldToNdc, point), to = pixelOf(mMotionWorldToNdc, moved);
            if (!from || !to) break; // behind the other camera: no screen motion to give
            const double backX = (from->first - to->first) / frames, backY = (to->second - from->second) / frames;
            out[0] += backX;
            out[1] += backY;
            out[2] += backX;
            out[3] += backY;
            break;
        }
        case RenderPass::Cryptomatte: break;
        }
    }
    if (mCrypto && object >= 0) {
        auto it = std::find_if(a.objects.begin(), a.objects.end(),
                               [&](const CryptomatteSample& s) { return s.object == std::uint32_t(object); });
        if (it == a.objects.end())
            a.objects.push_back({std::uint32_t(object), 1.0});
        else
            it->coverage += 1.0;
    }
}

void PixelTracer::sample(const Ray& ray, const TracedSlice& slice, PixelRandom& random, Accumulator& a) const
{
    const Ground& ground = mScene.ground;
    const FieldSampler& sampler = *slice.sampler;
    const Shader& shader = *slice.shader;
    const double groundT = groundDistance(ground, ray);
    const std::optional<SurfaceHit> hit = slice.surfaces->intersect(ray, 0.0, groundT);
    if (!hit && !std::isfinite(groundT)) return;
    const bool onSurface = hit.has_value();
    const double t = onSurface ? hit->t : groundT;
    const Vec3d point = ray.origin + ray.direction * t;
    const Vec3d normal = onSurface ? hit->normal : Vec3d(0.0, ray.origin[1] >= ground.height ? 1.0 : -1.0, 0.0);
    a.normalSum += normal;
    a.nearest = std::min(a.nearest, mPlan.camera.depth(point));
    if (!onSurface && ground.matte) {
        // A shadow catcher: no colour, the shadow's opacity as alpha.
        if (mWithPasses) {
            const ShadeParts parts = shader.shadeParts(point, normal, -ray.direction, Vec3d(0.0), false, random);
            a.alpha += parts.shadowOpacity;
            addPasses(a, sampler, point, Vec3d(0.0), parts, -1);
        } else {
            a.alpha += shader.shadowOpacity(point, normal, random);
        }
        return;
    }
    const Vec3d albedo = onSurface ? sampler.color(point, Vec3d(0.8), mScene.render.colorSharpness) : ground.color;
    if (mWithPasses) {
        const ShadeParts parts = shader.shadeParts(point, normal, -ray.direction, albedo, onSurface, random);
        a.color += parts.color;
        const int object = onSurface ? sampler.owningKey(point) : int(mKeyCount);
        addPasses(a, sampler, point, albedo, parts, object);
    } else {
        a.color += shader.shade(point, normal, -ray.direction, albedo, onSurface, random);
    }
    a.alpha += 1.0;
}

void PixelTracer::render(int px, int py) const
{
    Accumulator a;
    const int columns = mPlan.columns, rows = mPlan.rows, samplesPerPixel = mPlan.samplesPerPixel();
    const std::size_t sliceCount = mSlices.size();
    int sampleIndex = 0;
    for (int sy = 0; sy < rows; ++sy) {
        for (int sx = 0; sx < columns; ++sx, ++sampleIndex) {
            PixelRandom random{std::uint64_t(px), std::uint64_t(py), std::uint64_t(sampleIndex)};
            // Each slice equally often in a pixel, in an order that differs from pixel to pixel.
            const TracedSlice& slice =
                mSlices[sliceCount == 1
                            ? 0
                            : (std::size_t(sampleIndex) + std::size_t(px) * 7919u + std::size_t(py) * 104729u)
                                % sliceCount];
            const PinholeCamera& camera = slice.plan->camera ? *slice.plan->camera : mPlan.camera;
            // One sample: the pixel centre; more: jittered strata.
            const double ox = samplesPerPixel == 1 ? 0.5 : (sx + random.uniform()) / columns;
            const double oy = samplesPerPixel == 1 ? 0.5 : (sy + random.uniform()) / rows;
            sample(camera.ray(px + ox, py + oy), slice, random, a);
        }
    }
    const double weight = 1.0 / double(samplesPerPixel);
    const std::size_t i = mImage.index(px, py);
    for (int c = 0; c < 3; ++c) mImage.rgba[4 * i + c] = float(a.color[c] * weight);
    mImage.rgba[4 * i + 3] = float(a.alpha * weight);
    mImage.depth[i] = float(a.nearest);
    const double length = a.normalSum.length();
    if (length > 0.0) {
        for (int c = 0; c < 3; ++c) mImage.normal[3 * i + c] = float(a.normalSum[c] / length);
    }
    for (std::size_t l = 0; l < mSlots.size(); ++l) {
        for (int c = 0; c < mSlots[l].count; ++c) {
            mImage.layers[l].data[std::size_t(mSlots[l].count) * i + c] =
                float(a.passSum[mSlots[l].offset + c] * weight);
        }
    }
    if (mCrypto) {
        for (CryptomatteSample& s : a.objects) s.coverage *= weight;
        mCrypto->setPixel(i, a.objects);
    }
}

} // namespace

RenderResult renderFrame(const Scene& scene, int frame, const RenderOptions& options, const RunSettings& run)
{
    const RenderPlan plan = planRender(scene, frame, run);
    RenderResult result{Image(), plan.camera};
    result.samplesPerPixel = plan.samplesPerPixel();
    const std::vector<TracedSlice> slices = buildSlices(scene, plan, options, run, result);

    const int width = plan.camera.width(), height = plan.camera.height();
    result.image = Image(width, height);
    Image& image = result.image;
    const std::size_t pixelCount = std::size_t(width) * std::size_t(height);
    for (const PassSlot& slot : passSlots(plan.passes)) image.layers.push_back(passLayer(slot.pass, pixelCount));
    std::optional<CryptomatteLayer> crypto;
    if (std::find(plan.passes.begin(), plan.passes.end(), RenderPass::Cryptomatte) != plan.passes.end()) {
        crypto.emplace("CryptoKey", cryptomatteNames(scene.keysOfFrame(frame), scene.ground), width, height);
    }
    const PixelTracer tracer(scene, plan, slices, image, crypto);

    // Bands of rows, so progress is reported from this thread between them.
    constexpr int kBandRows = 32;
    for (int band = 0; band < height; band += kBandRows) {
        run.report("rendering", double(band) / height);
        const int bandEnd = std::min(height, band + kBandRows);
        tbb::parallel_for(tbb::blocked_range2d<int>(band, bandEnd, 8, 0, width, 16),
                          [&](const tbb::blocked_range2d<int>& r) {
                              for (int py = r.rows().begin(); py != r.rows().end(); ++py)
                                  for (int px = r.cols().begin(); px != r.cols().end(); ++px) tracer.render(px, py);
                          });
    }
    run.report("rendering", 1.0);
    if (crypto) crypto->addTo(image);
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) result.coverage += image.alpha(px, py);
    return result;
}

} // namespace softvdb
