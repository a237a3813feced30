#pragma once
/// @file Defaults.h
/// @brief The defaults of what a scene may leave out, each stated once: the
/// scene model, the stage settings and the writers all start from these.

namespace softvdb {

/// The iso value M: the surface is F = M, inside is F > M. At 0.5 a lone
/// key of weight 1 has its surface where its term falls to half.
inline constexpr double kDefaultMagic = 0.5;

/// The voxel size h in world units: a key of radius 4 spans 32 voxels.
inline constexpr double kDefaultVoxelSize = 0.25;

} // namespace softvdb
