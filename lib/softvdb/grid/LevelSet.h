#pragma once
/// @file LevelSet.h
/// @brief The `surface` grid: a narrow-band signed distance field of F = M,
/// negative inside, in world units, computed from the exact field itself.
///
/// The band is every voxel within halfWidth voxels (Chebyshev) of a voxel
/// whose face neighbour lies on the other side of M. Each band voxel x is
/// given the distance to the first crossing of F = M along its gradient line,
/// the straight line from x along ∓∇F(x) towards the surface, bracketed
/// within the band and refined to 10⁻⁶ h, so it cannot reach past the nearest
/// sheet on that line; for a field whose gradient lines are straight near the
/// surface (a lone sphere, any round key) that is the exact distance. Every
/// crossing found is a point of the surface, so each voxel then takes the
/// smallest distance to the crossings of itself and its 26 neighbours, which
/// mends lines that bend (blends, creases). Distances are therefore exact
/// to the field, never shorter than the true distance by more than the
/// refinement tolerance, and longer only where no nearby gradient line ends
/// at the closest point. The sign is that of M − F at the voxel centre,
/// evaluated exactly.
///
/// Active voxels hold |d| < halfWidth·h; the others hold ∓ the background
/// halfWidth·h, inside tiles included.

#include "softvdb/core/Defaults.h"
#include "softvdb/core/Progress.h"
#include "softvdb/field/Key.h"
#include "softvdb/grid/BandField.h"

#include <openvdb/openvdb.h>

#include <vector>

namespace softvdb {

/// Half-width of the narrow band, in voxels (OpenVDB's default).
inline constexpr double kDefaultHalfWidthVoxels = 3.0;

struct LevelSetSettings
{
    double magic = kDefaultMagic;
    double halfWidthVoxels = kDefaultHalfWidthVoxels;
};

/// The level set of the band field's keys. Grid named "surface", level-set
/// class, voxel size that of the band, background halfWidthVoxels · h.
/// Multi-threaded; the same at any thread count.
openvdb::FloatGrid::Ptr buildLevelSet(const std::vector<Key>& keys, const BandField& band,
                                      const LevelSetSettings& settings, const RunSettings& run = {});

} // namespace softvdb
