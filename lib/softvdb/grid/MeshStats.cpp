#include "softvdb/grid/MeshStats.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

namespace softvdb {

MeshStats measureMesh(const Mesh& mesh)
{
    MeshStats stats;
    stats.points = mesh.points.size();
    stats.triangles = mesh.triangles.size();
    stats.quads = mesh.quads.size();
    if (!mesh.points.empty()) {
        stats.bounds = BBoxd(Vec3d(mesh.points[0]), Vec3d(mesh.points[0]));
        for (const auto& p : mesh.points) stats.bounds.expand(Vec3d(p));
    }

    // Per undirected edge: how many faces use it, and the net direction count
    // (+1 for a→b with a < b, -1 for b→a): 0 when two faces agree in orientation.
    struct EdgeUse { int faces = 0; int net = 0; };
    std::unordered_map<std::uint64_t, EdgeUse> edges;
    edges.reserve(2 * (mesh.triangles.size() + 2 * mesh.quads.size()));
    const auto addEdge = [&](std::uint32_t a, std::uint32_t b) {
        const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
        EdgeUse& use = edges[(lo << 32) | hi];
        ++use.faces;
        use.net += a < b ? 1 : -1;
    };
    const auto addTriangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        const Vec3d pa(mesh.points[a]), pb(mesh.points[b]), pc(mesh.points[c]);
        stats.signedVolume += pa.dot(pb.cross(pc)) / 6.0;
        stats.area += 0.5 * (pb - pa).cross(pc - pa).length();
    };
    for (const auto& t : mesh.triangles) {
        for (int e = 0; e < 3; ++e) addEdge(t[e], t[(e + 1) % 3]);
        addTriangle(t[0], t[1], t[2]);
    }
    for (const auto& q : mesh.quads) {
        for (int e = 0; e < 4; ++e) addEdge(q[e], q[(e + 1) % 4]);
        addTriangle(q[0], q[1], q[2]);
        addTriangle(q[0], q[2], q[3]);
    }
    stats.edges = edges.size();
    for (const auto& entry : edges) {
        const EdgeUse& use = entry.second;
        if (use.faces == 1) ++stats.boundaryEdges;
        else if (use.faces > 2) ++stats.nonManifoldEdges;
        else if (use.net != 0) ++stats.misorientedEdges;
    }
    return stats;
}

} // namespace softvdb
