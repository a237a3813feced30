#pragma once
/// @file Lattice.h
/// @brief The voxel lattice of voxel size h: voxel (i, j, k) has its centre
/// at h·(i, j, k) (docs/model.md §5), and the index boxes of keys on it.

#include "softvdb/field/Key.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <string>
#include <vector>

namespace softvdb {

/// Edge of an OpenVDB leaf node, in voxels.
inline constexpr int kLeafDim = int(openvdb::FloatTree::LeafNodeType::DIM);

/// Bytes of a float leaf node: 512 values and two bit masks, with the
/// allocator's overhead on top.
inline constexpr double kLeafBytes = 512 * sizeof(float) + 2 * 64 + 48;
/// Bytes of OpenVDB's internal nodes: 16³ and 32³ slots of a value or a
/// child pointer, with their masks.
inline constexpr double kLevel1NodeBytes = 4096 * 8 + 2 * 512;
inline constexpr double kLevel2NodeBytes = 32768 * 8 + 2 * 4096;

/// The linear transform of voxel size h (centres at h·ijk).
openvdb::math::Transform::Ptr voxelTransform(double voxelSize);

/// The index box of the voxel centres inside a key's world box. Throws
/// InputError when it leaves OpenVDB's coordinate range.
openvdb::CoordBBox keyIndexBounds(const Key& key, double voxelSize);

/// Refuses (InputError) keys whose index boxes leave OpenVDB's coordinate
/// range, the message starting with `source` (the scene file) and the key's
/// line: what every command checks of a frame before any work.
void checkIndexRange(const std::vector<Key>& keys, double voxelSize, const std::string& source);

/// Refuses (InputError) keys that reach so far from the origin that float
/// coordinates there are coarser than a sixteenth of a voxel: mesh vertices
/// and Embree's rays are floats, and such geometry would come out wrong
/// without a word. `what` names the output ("a mesh", "a render"), and the
/// message starts with `source` (the scene file) and the key's line.
void checkFloatPrecision(const std::vector<Key>& keys, double voxelSize, const char* what, const std::string& source);

/// Voxels in an index box (0 for an empty box); a double, since a box of
/// OpenVDB's range holds more than 2⁶⁴.
double voxelCount(const openvdb::CoordBBox& box);

/// Nodes of edge 2^log2Edge voxels (3: leaves, 7: level-1, 12: level-2
/// internal nodes) that an index box touches (0 for an empty box).
double nodeCount(const openvdb::CoordBBox& box, int log2Edge);

/// Leaf nodes an index box touches.
inline double leafCount(const openvdb::CoordBBox& box) { return nodeCount(box, 3); }

/// The bytes of a tree whose nodes are those an index box touches: its
/// leaves and the internal nodes above them.
double treeBytes(const openvdb::CoordBBox& box);

} // namespace softvdb
