#pragma once
/// @file SurfaceAttributes.h
/// @brief The grids a DCC reads beside the level set, on its topology: a 0–1
/// `density` fog for volume renderers, the blended key colour `Cd` and the
/// velocity `v`.

#include "softvdb/field/FieldSampler.h"
#include "softvdb/scene/FrameMotion.h"

#include <openvdb/openvdb.h>

namespace softvdb {

/// `density`: OpenVDB's sdfToFogVolume of the level set. 0 outside and at
/// the surface, a linear ramp to 1 across the band's inner half (the band's
/// half-width in), 1 through the inside (active tiles). Fog-volume class.
openvdb::FloatGrid::Ptr densityFromLevelSet(const openvdb::FloatGrid& surface);

/// `Cd`: the key colours blended as the renderer blends them
/// (FieldSampler::color with that sharpness, 0.8 grey where no key reaches),
/// linear RGB, at every active voxel of the level set's band, and on each of
/// its inside tiles the colour at the tile's centre, so a volume renderer that
/// sees past the band still reads a colour. Background 0; vector type
/// invariant (a colour, not a direction).
openvdb::Vec3SGrid::Ptr colorOverBand(const openvdb::FloatGrid& surface, const FieldSampler& sampler, double sharpness);

/// `v`: the field's velocity (FrameMotion::velocity) in world units per
/// second (`framesPerSecond` times the per-frame motion), at every active
/// voxel of the level set's band, and on each inside tile the velocity at
/// its centre. Background 0; vector type contravariant relative, as OpenVDB
/// documents for velocities.
openvdb::Vec3SGrid::Ptr velocityOverBand(const openvdb::FloatGrid& surface, const FieldSampler& sampler,
                                         const FrameMotion& motion, double framesPerSecond);

} // namespace softvdb
