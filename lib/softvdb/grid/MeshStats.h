#pragma once
/// @file MeshStats.h
/// @brief What a user checks of a mesh: counts, closure, orientation,
/// enclosed volume and area.

#include "softvdb/core/Math.h"
#include "softvdb/grid/Mesh.h"

#include <cstddef>
#include <string>

namespace softvdb {

/// What a user checks of a mesh: counts, closure and enclosed volume.
struct MeshStats
{
    std::size_t points = 0, triangles = 0, quads = 0;
    std::size_t edges = 0;
    std::size_t boundaryEdges = 0;    ///< edges used by one face
    std::size_t nonManifoldEdges = 0; ///< edges used by three or more faces
    std::size_t misorientedEdges = 0; ///< edges two faces traverse in the same direction
    double signedVolume = 0.0;        ///< world units³; > 0 for an outward mesh
    double area = 0.0;                ///< world units²
    BBoxd bounds;

    /// Every edge shared by exactly two faces, traversed once each way.
    bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0; }
    /// "closed", or what keeps it from being: "open (3 boundary edges)",
    /// "not manifold (4 edges of more than two faces)", misoriented edges.
    std::string closure() const;
};

MeshStats measureMesh(const Mesh& mesh);

} // namespace softvdb
