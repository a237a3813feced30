#pragma once
/// @file Render.h
/// @brief Renders a frame of a scene: primary rays find the first crossing
/// of F = M (directly in the exact field, or on the extracted mesh), are
/// shaded, and are averaged over stratified samples into an Image.

#include "softvdb/core/Progress.h"
#include "softvdb/render/Camera.h"
#include "softvdb/render/Image.h"
#include "softvdb/render/Shading.h"
#include "softvdb/scene/FrameMotion.h"
#include "softvdb/scene/Scene.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace softvdb {

enum class SurfaceMode {
    /// Exact where it is the cheaper route (autoSurfaceMode), else Guided:
    /// every camera hit is exact either way.
    Auto,
    /// The mesh finds each hit, the exact field settles it (to 10⁻⁶ h, with
    /// the exact normal); shadows and occlusion from the mesh.
    Guided,
    /// March the exact field along every ray inside Embree user geometry (no
    /// mesh): no feature wider than 10⁻³ h is missed, by primary or
    /// shadow rays.
    Exact,
    Mesh, ///< trace the extracted mesh's triangles
};

/// The name `--surface` takes for a mode, and the mode a name gives (the
/// old name "direct" is the exact march); throws InputError for others.
const char* surfaceModeName(SurfaceMode mode);
SurfaceMode parseSurfaceMode(const std::string& name);

/// Auto's rule. The exact march costs per ray and per key a ray meets in a
/// surface region; the guided route costs a mesh, about the same per
/// surface region whatever its keys. So Auto marches exactly while the rays
/// the exact march would trace (each camera hit and its shading point's
/// rays), times the keys per region, stay below a budget per region:
/// kAutoExactBudgetRound for round keys (n = 2: spheres, ellipsoids,
/// cylinders; no power in their field), kAutoExactBudgetOther for the
/// others, whose values each take a power per axis, and in between by the
/// share of keys that are not round. docs/rendering.md has the measurements.
inline constexpr double kAutoExactBudgetRound = 2500.0;
inline constexpr double kAutoExactBudgetOther = 1000.0;

/// Auto's choice: Exact or Guided, from the keys, the surface regions'
/// count and the keys they hold together (a key counted once per region it
/// reaches), the camera's expected hits on the surface, and the rays each
/// shading point traces.
SurfaceMode autoSurfaceMode(const std::vector<Key>& keys, std::size_t regions, std::size_t regionKeys,
                            double expectedHits, int raysPerHit);

/// How a frame is rendered; what it renders (samples, resolution, passes,
/// shutter) is the scene's, overridden through SceneOverrides.
struct RenderOptions
{
    SurfaceMode surface = SurfaceMode::Auto;
};

struct RenderResult
{
    Image image;
    PinholeCamera camera;
    std::size_t primitives = 0;                ///< Embree primitives: regions or triangles
    SurfaceMode surface = SurfaceMode::Guided; ///< the route taken (never Auto)
    int samplesPerPixel = 1;                   ///< stratified grid, at least the samples asked for
    double coverage = 0.0;                     ///< Σ alpha over the image, in pixels
};

/// One time slice of a frame's shutter (the frame's instant without one):
/// the keys and, for an animated camera, the camera at that time.
struct RenderSlice
{
    double time = 0.0; ///< absolute, in frames
    std::vector<Key> keys;
    std::optional<PinholeCamera> camera; ///< none: the frame's
};

/// What a render of one frame will do, settled before any grid, region or
/// ray: every check a render makes before tracing is made here (samples,
/// resolution, the image's memory, the rays, the lights, the shutter's keys
/// and cameras, the motion pass's partners), so `info` and the farm's
/// pre-check meet the same refusals as the render.
struct RenderPlan
{
    RenderPlan(int frameNumber, const PinholeCamera& frameCamera)
        : frame(frameNumber)
        , camera(frameCamera)
    {}

    int frame = 0;
    PinholeCamera camera;           ///< the frame's
    int columns = 1, rows = 1;      ///< the stratified samples of a pixel
    std::vector<RenderPass> passes; ///< as asked, Cryptomatte included
    std::vector<Light> lights;      ///< the scene's, or the default key and sky
    ShadingSettings shading;        ///< but the distances, which are per slice
    double rays = 0.0;              ///< at most: camera samples × (1 + rays a shading point traces)
    std::vector<RenderSlice> slices;
    std::optional<FrameMotion> motion;         ///< for the motion pass
    std::optional<PinholeCamera> motionCamera; ///< the neighbouring frame's, when it moves

    int samplesPerPixel() const { return columns * rows; }
};

/// Plans a render. Throws InputError for a frame the scene lacks, samples
/// or a resolution out of range, too many lights, a key lost between frames
/// or a degenerate camera at a shutter time; MemoryLimitError for an image
/// beyond run.maxMemoryBytes; InputError for more rays than run.maxRays
/// (kDefaultMaxRays when 0), naming what to lower.
RenderPlan planRender(const Scene& scene, int frame, const RunSettings& run = {});

/// "OPEN,CLOSE" (the command line's --shutter) as frames; throws InputError
/// for anything else, or close before open.
std::pair<double, double> parseShutter(const std::string& text);

/// The camera a render of a frame uses: the frame's own, the scene's, or,
/// when neither is given, one that frames where the surface can be over
/// every frame.
Camera renderCamera(const Scene& scene, int frame);

class FieldSampler;
class RayScene;

/// The camera rays a render will trace, for Auto's choice of route.
struct CameraRays
{
    PinholeCamera camera;
    double samplesPerPixel = 1.0;
    int raysPerHit = 0; ///< secondary rays a shading point traces (raysPerShadingPoint)
};

/// A render's surface and the route it took.
struct RaySurface
{
    std::unique_ptr<RayScene> scene;
    SurfaceMode route = SurfaceMode::Guided; ///< never Auto
};

/// The surface a render traces for one time's keys, built the way `mode`
/// says, over `sampler` (of the same keys, outliving the result). Auto
/// traces a sparse grid of the camera's rays (at most 48 × 27, through
/// pixel centres) through the exact route's surface to estimate its hits,
/// and guides when `rays` is not given. The band's memory is guarded by
/// run.maxMemoryBytes, the regions' by `regionMemoryBytes` (0: the default
/// limit).
RaySurface buildRayScene(const std::vector<Key>& keys, const FieldSampler& sampler, double magic, double voxelSize,
                         SurfaceMode mode, const RunSettings& run = {}, double regionMemoryBytes = 0.0,
                         const std::optional<CameraRays>& rays = std::nullopt);

/// Renders a frame. Throws InputError for a frame the scene lacks or samples
/// out of range, MemoryLimitError for work beyond run.maxMemoryBytes.
RenderResult renderFrame(const Scene& scene, int frame, const RenderOptions& options, const RunSettings& run = {});

} // namespace softvdb
