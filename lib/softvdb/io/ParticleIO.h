#pragma once
/// @file ParticleIO.h
/// @brief Particle files, one reader each behind one dispatch by extension:
///
///   .ply  element `vertex` with x y z (float or double) and any of radius or
///         pscale, vx vy vz, red green blue (uchar as sRGB 0–255, float as
///         linear 0–1), id; binary little- and big-endian or ASCII. Other
///         properties and elements are skipped.
///   .vtk  legacy VTK, UNSTRUCTURED_GRID or POLYDATA, POINTS n float|double,
///         BINARY (big-endian) or ASCII, with the point or field data arrays
///         velocity or v (3 components) and id: what SPlisHSPlasH writes.
///   .vdb  an OpenVDB PointDataGrid (Houdini, Blender): P and, when present,
///         pscale, v, Cd and id, through OpenVDB's points API.
///
/// Each check comes before any allocation its header sizes: a count larger
/// than the file can hold is refused. Errors are ParseError naming the file
/// and, where it applies, the header line or the particle's index.

#include "softvdb/field/ParticleField.h"

#include <string>

namespace softvdb {

/// Whether a file name is a particle file by its extension (any case).
bool isParticleFile(const std::string& path);

/// Reads the particles of `path`. A file of zero particles is valid.
Particles readParticles(const std::string& path);

Particles readPlyParticles(const std::string& path);
Particles readVtkParticles(const std::string& path);
Particles readVdbPoints(const std::string& path);

} // namespace softvdb
