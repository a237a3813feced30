#pragma once
/// @file GaugeRows.h
/// @brief The terms of a superellipsoid or a super-elliptic cylinder of any
/// exponent over a leaf's voxel rows in vector lanes, pow included
/// (core/LanesLibm.h): f = K(g²) with g² = (Σ|t_i|ⁿ)^(2/n), the cylinder's
/// max'ed with t_3². Each lane gives the scalar loop's bits (fillRows in
/// Rasterize.cpp), on every path of core/Simd.h.

#include "softvdb/core/Simd.h"
#include "softvdb/field/KeyEvaluator.h"

#include <openvdb/openvdb.h>

namespace softvdb {

/// Whether fillGaugeRows runs this key on `path`: a vector path, and a
/// superellipsoid or a cylinder.
bool gaugeRowsRun(const Falloff& falloff, SimdPath path);

/// The key's terms s·w·f over the voxels of `span` (inside one leaf), each
/// rounded to float, into `values` (the leaf's 512, in offset order) with
/// their bits set in `active`; voxels where the term is 0 are left as they
/// are. False when the key contributes nothing there. Only where
/// gaugeRowsRun says so.
bool fillGaugeRows(const KeyEvaluator& key, double voxelSize, const openvdb::CoordBBox& span, float* values,
                   openvdb::util::NodeMask<3>& active, SimdPath path);

} // namespace softvdb
