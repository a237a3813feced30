#pragma once
/// @file Scene.h
/// @brief The scene model (docs/scene-format.md): keys, Magic, voxel size, camera, lights,
/// render settings, ground and an optional animation. Plain values; the
/// readers in SceneReader.h fill them in and validate them.

#include "softvdb/core/Conventions.h"
#include "softvdb/core/Defaults.h"
#include "softvdb/core/Math.h"
#include "softvdb/field/Key.h"
#include "softvdb/field/ParticleField.h"
#include "softvdb/scene/RenderPass.h"

#include <optional>
#include <string>
#include <vector>

namespace softvdb {

/// Pinhole camera (docs/model.md §6).
struct Camera
{
    Vec3d position{0.0, 0.0, 100.0}; ///< world units
    Vec3d lookAt{0.0};               ///< world units
    Vec3d up{0.0, 1.0, 0.0};
    double fovDegrees = 30.0; ///< vertical field of view
    int width = 640;          ///< pixels
    int height = 360;         ///< pixels
    bool specified = false;   ///< false: the scene has no camera (frame it automatically)
};

struct Light
{
    enum class Kind { Directional, Point, Sky };
    Kind kind = Kind::Directional;
    Vec3d direction{-0.5, -1.0, -0.3}; ///< direction the light travels (Directional)
    Vec3d position{0.0};               ///< world units (Point)
    Vec3d color{1.0};                  ///< linear RGB; a sky's zenith colour
    Vec3d groundColor{0.0};            ///< a sky's colour straight down (Sky)
    double intensity = 1.0;
    /// The light's size, for soft shadows: a point light's radius (world
    /// units), a directional light's angular diameter (degrees); 0 is hard.
    double size = 0.0;
    /// Shadow rays per shading point of a soft light, or sky rays of a sky.
    int samples = 16;
};

/// A sky light with the default colours: a pale blue zenith over a warm grey ground.
inline Light skyLight()
{
    Light sky;
    sky.kind = Light::Kind::Sky;
    sky.color = Vec3d(0.6, 0.7, 0.9);
    sky.groundColor = Vec3d(0.25, 0.22, 0.2);
    return sky;
}

/// render.ambient's default weight.
inline constexpr double kDefaultAmbient = 0.08;

struct RenderSettings
{
    int samples = 1; ///< per pixel, stratified
    bool shadows = true;
    int ambientOcclusionSamples = 0;  ///< 0: off
    double ambient = kDefaultAmbient; ///< k_a, the light every point receives (scaled by AO)
    /// p: key colours blend by |term|^p (1: in proportion to the field).
    double colorSharpness = 1.0;
    std::vector<RenderPass> passes; ///< EXR passes beside RGBA, Z and N, in the order given
    /// Motion blur: the shutter's open and close times, in frames relative to
    /// the rendered frame; none renders the frame's instant.
    std::optional<std::pair<double, double>> shutter;
};

struct Ground
{
    bool enabled = false;
    double height = 0.0; ///< the plane y = height, world units
    Vec3d color{0.5};    ///< linear albedo
    /// A shadow catcher: the ground writes no colour, and its alpha is the
    /// opacity of the shadows and occlusion the surface casts on it.
    bool matte = false;
};

/// Keys that come from a particle file (docs/particles.md): the scene reader
/// records the source, and the pipeline reads the file when a frame needs
/// its keys (pipeline/ParticleScene.h).
struct ParticleSource
{
    std::string file; ///< a particle file, or a `#` pattern: one file a frame
    ParticleFieldSettings settings;
    std::optional<Vec3d> color; ///< every particle's colour where the file gives none
    int sourceLine = 0;         ///< in the scene file, for messages
};

/// One frame of an animation: its number and the keys that replace the scene's.
struct Frame
{
    int number = 0;
    std::vector<Key> keys;
    std::optional<Camera> camera; ///< replaces the scene's camera for this frame
};

struct Scene
{
    std::string source;                   ///< the file it was read from
    double magic = kDefaultMagic;         ///< iso value M; inside is F > M
    double voxelSize = kDefaultVoxelSize; ///< h, world units
    /// Whether h was chosen (the scene's voxel_size, a particle file's
    /// radius, --voxel-size) rather than left at kDefaultVoxelSize.
    bool voxelSizeChosen = false;
    /// The Magic at which the keys were placed to rest on the ground (a crawl
    /// written by `softvdb worm`); at another Magic they float or sink.
    std::optional<double> contactMagic;
    /// The Magic at which keys given by `surface_radius` or `surface_axes`
    /// were sized; at another Magic their surfaces are another size.
    std::optional<double> surfaceSizeMagic;
    std::vector<Key> keys;
    Camera camera;
    std::vector<Light> lights;
    RenderSettings render;
    Ground ground;
    /// How outputs are written for their client (the `export` mapping, or
    /// --up and --velocity-unit): the up axis of VDBs, meshes and the EXR's
    /// world-space data, and the time unit of velocities.
    ExportConventions exports;
    double frameRate = 24.0;   ///< frames per second
    std::vector<Frame> frames; ///< empty for a still scene
    /// Particle sources whose keys join every frame's once read; a `#`
    /// pattern's files are the frames (numbered by the pattern).
    std::vector<ParticleSource> particles;
    /// Whether the keys' colours were given: false for particles read
    /// without any (no colour array, no source `color:`) and no other keys,
    /// whose meshes then carry no vertex colours rather than a uniform grey.
    bool keyColors = true;
    /// What the reader noticed but accepted, each located like a ParseError
    /// ("s.yaml:3:12: keys[0].color: …"), for front ends to show.
    std::vector<std::string> warnings;

    bool animated() const { return !frames.empty(); }

    /// The keys of frame `number` (the scene's own keys for a still scene,
    /// whatever the number). Throws InputError for a frame the scene lacks.
    const std::vector<Key>& keysOfFrame(int number) const;

    /// The camera of frame `number`: the frame's own where it has one, the
    /// scene's otherwise (which may be unspecified: frame it automatically).
    const Camera& cameraOfFrame(int number) const;

    /// The frame numbers in file order (a single 0 for a still scene).
    std::vector<int> frameNumbers() const;
};

} // namespace softvdb
