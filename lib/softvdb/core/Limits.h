#pragma once
/// @file Limits.h
/// @brief Documented ranges of everything a scene, a rig or the command line
/// sizes, defined once for the readers, the command line and the workers.
/// Beyond them only a typo would ask; docs/command-line.md lists each.

#include <cstddef>
#include <cstdint>

namespace softvdb {

/// Samples per pixel.
inline constexpr int kMaxSamples = 4096;
/// A camera's position and look-at, each coordinate: rays start there in
/// double, and Embree takes float origins below about 1.8e18.
inline constexpr double kMaxCameraCoordinate = 1e12;
/// The narrowest field of view, degrees (a 0.001° lens is 3.6 arcseconds).
inline constexpr double kMinFieldOfView = 1e-3;
/// Pixels along either side of an image.
inline constexpr int kMaxResolution = 65536;
/// Camera samples of one frame (pixels × samples per pixel): 2³⁶ ≈ 6.9·10¹⁰,
/// a 65536² image at 16 samples.
inline constexpr double kMaxSamplesPerFrame = 68719476736.0;
/// Rays a render of one frame may trace by default (--max-rays): camera
/// samples × (1 + the shadow, sky and ambient-occlusion rays of a shading
/// point). 10¹¹ rays take about a day on 2 cores; the limit is there to
/// refuse a typo, not a big frame.
inline constexpr double kDefaultMaxRays = 1e11;
/// Lights of a scene: each shading point loops over all of them.
inline constexpr std::size_t kMaxLights = 256;
/// A light's intensity: room for a point light far from its scene (its
/// falloff is inverse-square), and below what a float pixel overflows at.
inline constexpr double kMaxLightIntensity = 1e12;
/// Ambient-occlusion rays per shading sample.
inline constexpr int kMaxAmbientOcclusionRays = 256;
/// The ambient term k_a (a fraction of white light).
/// Shadow or sky rays per shading point of one light.
inline constexpr int kMaxLightSamples = 1024;
/// A directional light's angular diameter, degrees.
inline constexpr double kMaxLightAngle = 90.0;

/// How far the shutter may open from the rendered frame, in frames.
inline constexpr double kMaxShutterFrames = 1000.0;

/// Time slices a shutter is cut into at most (each a scene of its own).
inline constexpr int kMaxShutterSlices = 32;

/// Characters of a key's id.
inline constexpr std::size_t kMaxKeyIdLength = 256;

inline constexpr double kMaxAmbient = 10.0;
/// The colour blend's exponent p.
inline constexpr double kMinColorSharpness = 0.1;
inline constexpr double kMaxColorSharpness = 64.0;

/// Bytes of a scene or rig file: yaml-cpp holds about 100 bytes a byte.
inline constexpr std::size_t kMaxInputBytes = std::size_t(64) << 20;
/// Bytes of a particle file read whole (legacy VTK): 16 GiB, 10⁸ particles
/// with velocities and ids.
inline constexpr std::size_t kMaxParticleFileBytes = std::size_t(16) << 30;
/// Nesting of [ ] and { } in a scene or rig file.
inline constexpr int kMaxNesting = 64;
/// Keys of a scene summed over its frames (an alias of one list in every
/// frame counts once per frame).
inline constexpr double kMaxKeyInstances = 1e7;
/// Frames of a scene or a crawl.
inline constexpr int kMaxFrames = 100000;

/// The voxel size h, world units. OpenVDB refuses a transform whose voxel
/// volume is under 3·10⁻¹⁵ (h < 1.44·10⁻⁵), and a voxel wider than the
/// largest key holds nothing but a whole scene.
inline constexpr double kMinVoxelSize = 2e-5;
inline constexpr double kMaxVoxelSize = 1e9;
/// The magic M (and contact_magic): grids hold the field as floats, which
/// lose a value under 10⁻³⁸ to 0 and one over 3.4·10³⁸ to infinity.
inline constexpr double kMinMagic = 1e-30;
inline constexpr double kMaxMagic = 1e30;

/// A key's radius or half-extents, world units.
inline constexpr double kMinKeySize = 1e-6;
inline constexpr double kMaxKeySize = 1e9;
/// A key's weight.
inline constexpr double kMaxKeyWeight = 1e6;
/// A particle kernel's support, in particle radii.
inline constexpr double kMinSupportRadii = 0.01;
inline constexpr double kMaxSupportRadii = 100.0;
/// Gauge and algebraic exponents.
inline constexpr double kMinExponent = 0.01;
inline constexpr double kMaxExponent = 100.0;
/// Blinn's blobbiness B.
inline constexpr double kMinBlobbiness = 1e-6;
inline constexpr double kMaxBlobbiness = 1000.0;

/// Float coordinates must resolve a sixteenth of a voxel wherever the surface
/// is: a point further than voxel size · 2¹⁹ from the origin cannot be placed
/// that finely in a float (mesh vertices, Embree's rays).
inline constexpr double kMaxOriginDistanceVoxels = 524288.0;

/// The larva rig.
inline constexpr int kMaxSegments = 1000;
inline constexpr int kMaxRingKeys = 64;
inline constexpr int kMaxSteps = 10000;
inline constexpr double kMaxFrameRate = 1000.0;

} // namespace softvdb
