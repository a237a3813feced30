#pragma once
/// @file RoundRows.h
/// @brief A round key's terms over a leaf's voxel rows in vector lanes: a
/// sphere, or an ellipsoid (a superellipsoid of n = 2, as an anisotropic
/// particle is), whose term is K(|t|²) with no power to take. The lanes give
/// the scalar loop's bits (core/Lanes.h), on every path of core/Simd.h.

#include "softvdb/core/Simd.h"
#include "softvdb/field/KeyEvaluator.h"

#include <openvdb/openvdb.h>

namespace softvdb {

/// Whether fillRoundRows runs a round key of this kernel on `path`: a
/// vector path, and a kernel with lanes (every kernel: blinn's exp is
/// core/LanesLibm.h's).
bool roundRowsRun(KernelType kernel, SimdPath path);

/// How fillRoundRows writes a term: stored over the float there, or added to
/// it in float (`values[n] += float(term)`, a key summed into a leaf in place).
enum class RowWrite { Store, Add };

/// The key's terms s·w·K(|t|²) over the voxels of `span` (inside one leaf),
/// each rounded to float, into `values` (the leaf's 512, in offset order)
/// with their bits set in `active`; voxels where the term is 0 are left as
/// they are, except that an added chunk of lanes adds +0.0f to its other
/// floats (which changes only a -0). False when the key contributes nothing
/// there. Only where roundRowsRun says so.
bool fillRoundRows(const KeyEvaluator& key, double voxelSize, const openvdb::CoordBBox& span, float* values,
                   openvdb::util::NodeMask<3>& active, SimdPath path, RowWrite write = RowWrite::Store);

} // namespace softvdb
