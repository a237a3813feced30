#pragma once
/// @file MeshIO.h
/// @brief Writes meshes as Wavefront OBJ (text) or PLY (binary little-endian),
/// chosen by the file extension, with per-vertex normals and, when the mesh
/// has them, per-vertex colours, sRGB-encoded as viewers read them (OBJ's
/// `v x y z r g b` extension, PLY's uchar red green blue). Atomic: a failed
/// write leaves no file behind.

#include "softvdb/grid/Mesh.h"

#include <string>

namespace softvdb {

enum class MeshFormat { Obj, Ply };

/// The format of a file name by its extension (.obj, .ply; any case).
/// Throws InputError for any other.
MeshFormat meshFormatOf(const std::string& path);

/// Whether `path` is a whole mesh file: a regular file (not a symlink); an
/// OBJ with softvdb's first line and as many `v`, `vn` and `f` lines as it
/// says; a PLY exactly as long as its header's elements need.
bool meshFileIsWhole(const std::string& path);

/// Writes the mesh; throws InputError (extension) or IoError.
void writeMesh(const std::string& path, const Mesh& mesh);

} // namespace softvdb
