#pragma once
/// @file Mesh.h
/// @brief The Magic surface F = M as a polygon mesh, and its measures.

#include "softvdb/FieldSampler.h"

#include <openvdb/openvdb.h>

#include <array>
#include <cstdint>
#include <vector>

namespace softvdb {

/// Triangles and quads over shared points, wound counter-clockwise seen from
/// outside (so the signed volume is positive), with unit per-vertex normals.
struct Mesh
{
    std::vector<openvdb::Vec3s> points;    ///< world units
    std::vector<openvdb::Vec3s> normals;   ///< one per point, outward
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;

    std::size_t faceCount() const { return triangles.size() + quads.size(); }
};

struct MeshSettings
{
    double magic = 0.5;        ///< iso value M
    /// OpenVDB's adaptivity in [0, 1]: 0 keeps every voxel-sized polygon,
    /// larger values merge flat regions into bigger ones.
    double adaptivity = 0.0;
};

/// Extracts F = M from the summed field with OpenVDB's volumeToMesh, turns the
/// polygons outwards (a fog field is inside-greater, so volumeToMesh winds them
/// inwards), and sets normals from the sampler's analytic gradient (central
/// differences of the exact field where that is undefined).
Mesh extractMesh(const openvdb::FloatGrid& field, const FieldSampler& sampler, const MeshSettings& settings);

/// What a user checks of a mesh: counts, closure and enclosed volume.
struct MeshStats
{
    std::size_t points = 0, triangles = 0, quads = 0;
    std::size_t edges = 0;
    std::size_t boundaryEdges = 0;     ///< edges used by one face
    std::size_t nonManifoldEdges = 0;  ///< edges used by three or more faces
    std::size_t misorientedEdges = 0;  ///< edges two faces traverse in the same direction
    double signedVolume = 0.0;         ///< world units³; > 0 for an outward mesh
    double area = 0.0;                 ///< world units²
    BBoxd bounds;

    /// Every edge shared by exactly two faces, traversed once each way.
    bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0; }
};

MeshStats measureMesh(const Mesh& mesh);

} // namespace softvdb
