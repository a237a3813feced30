#pragma once
/// @file VdbIO.h
/// @brief Writing and reading .vdb files.
///
/// Files are written to a temporary name and renamed. The 36-character UUID
/// that OpenVDB puts in every file header is random per write; it is replaced
/// by one derived from the file's content, so the same scene gives a
/// byte-identical file on every run and at any thread count.

#include "softvdb/core/Defaults.h"

#include <openvdb/openvdb.h>

#include <string>

namespace softvdb {

/// Provenance stored on the file and on each grid.
struct VdbMetadata
{
    double magic = kDefaultMagic;         ///< "magic": iso value M of the surface
    double voxelSize = kDefaultVoxelSize; ///< "voxel_size": h in world units
    int frame = 0;                        ///< "frame": frame number (0 for a still scene)
    std::string source;                   ///< "source": the scene file
};

struct VdbWriteSettings
{
    /// Store float grids as 16-bit halves (OpenVDB's saveFloatAsHalf): half
    /// the size, about 3 significant digits.
    bool half = false;
};

/// Writes the grids with the metadata, Blosc-compressed (ZIP where OpenVDB
/// was built without Blosc), inactive values of level sets left to the
/// reader to restore; throws IoError, leaving no file, when any part of the
/// write fails (a full disk included).
void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids, const VdbMetadata& metadata,
              const VdbWriteSettings& settings = {});

/// Whether `path` is a whole VDB: a regular file (not a symlink) whose
/// header, metadata and grid descriptors OpenVDB reads, and whose last grid
/// ends where the file does. A truncated file or another format is not.
bool vdbFileIsWhole(const std::string& path);

/// Reads every grid of a file; throws IoError.
openvdb::GridPtrVecPtr readVdb(const std::string& path);

} // namespace softvdb
