#include "softvdb/render/GuideMesh.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace softvdb {

GuideMesh liftedToEnclose(const Mesh& mesh, const FieldSampler& sampler, double magic, double voxelSize,
                          const GuideLift& lift)
{
    const std::size_t count = mesh.points.size();
    // Each vertex's depth inside the surface, to first order; where the
    // gradient is undefined or vanishes, as deep as the cap allows.
    std::vector<double> depth(count, 0.0);
    const auto vertex = [&](std::size_t i) { return Vec3d(mesh.points[i]); };
    sampler.gradients(count, vertex, [&](std::size_t i, const std::optional<Vec3d>& gradient) {
        const double above = sampler.value(vertex(i)) - magic;
        if (!(above > 0.0)) return;
        const double slope = gradient ? gradient->length() : 0.0;
        depth[i] = slope > 0.0 ? above / slope : INFINITY;
    });
    // The sag over each edge, at both its ends; a quad's diagonal is an
    // edge of the triangles Embree is given.
    std::vector<double> sag(count, 0.0);
    const auto edge = [&](unsigned a, unsigned b) {
        const double s = double((mesh.normals[a] - mesh.normals[b]).length())
            * double((mesh.points[a] - mesh.points[b]).length()) / 8.0;
        sag[a] = std::max(sag[a], s);
        sag[b] = std::max(sag[b], s);
    };
    for (const openvdb::Vec3I& t : mesh.triangles) {
        edge(t[0], t[1]);
        edge(t[1], t[2]);
        edge(t[2], t[0]);
    }
    for (const openvdb::Vec4I& q : mesh.quads) {
        edge(q[0], q[1]);
        edge(q[1], q[2]);
        edge(q[2], q[3]);
        edge(q[3], q[0]);
        edge(q[0], q[2]);
    }
    GuideMesh guide;
    guide.mesh.points = mesh.points;
    guide.mesh.triangles = mesh.triangles;
    guide.mesh.quads = mesh.quads;
    guide.lifts.resize(count);
    const double floor = lift.floor * voxelSize, cap = lift.cap * voxelSize;
    tbb::parallel_for(std::size_t(0), count, [&](std::size_t i) {
        const float d = float(std::clamp(lift.safety * (depth[i] + sag[i]), floor, cap));
        guide.lifts[i] = d;
        guide.mesh.points[i] += mesh.normals[i] * d;
    });
    return guide;
}

} // namespace softvdb
