#pragma once
/// @file LevelSet.h
/// @brief The `surface` grid: a narrow-band signed distance field of F = M,
/// negative inside, in world units.

#include "softvdb/grid/Mesh.h"

#include <openvdb/openvdb.h>

namespace softvdb {

/// Half-width of the narrow band, in voxels (OpenVDB's default).
inline constexpr double kDefaultHalfWidthVoxels = 3.0;

/// Distances to the (closed) mesh of F = M, exact to the mesh, computed by
/// OpenVDB's meshToLevelSet. Grid named "surface", level-set class, background
/// = halfWidthVoxels · voxelSize.
openvdb::FloatGrid::Ptr buildLevelSet(const Mesh& mesh, double voxelSize,
                                      double halfWidthVoxels = kDefaultHalfWidthVoxels);

} // namespace softvdb
