#pragma once
/// @file Lattice.h
/// @brief The voxel lattice of voxel size h: voxel (i, j, k) has its centre
/// at h·(i, j, k) (docs/model.md §5), and the index boxes of keys on it.

#include "softvdb/field/Key.h"

#include <openvdb/openvdb.h>

#include <cstdint>

namespace softvdb {

/// Edge of an OpenVDB leaf node, in voxels.
inline constexpr int kLeafDim = int(openvdb::FloatTree::LeafNodeType::DIM);

/// Bytes of a float leaf node: 512 values and two bit masks, with the
/// allocator's overhead on top.
inline constexpr double kLeafBytes = 512 * sizeof(float) + 2 * 64 + 48;

/// The linear transform of voxel size h (centres at h·ijk).
openvdb::math::Transform::Ptr voxelTransform(double voxelSize);

/// The index box of the voxel centres inside a key's world box. Throws
/// InputError when it leaves OpenVDB's coordinate range.
openvdb::CoordBBox keyIndexBounds(const Key& key, double voxelSize);

/// Voxels in an index box (0 for an empty box).
std::uint64_t voxelCount(const openvdb::CoordBBox& box);

/// Leaf nodes an index box touches (0 for an empty box).
std::uint64_t leafCount(const openvdb::CoordBBox& box);

} // namespace softvdb
