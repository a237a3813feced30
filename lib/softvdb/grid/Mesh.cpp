#include "softvdb/grid/Mesh.h"

#include "softvdb/core/Memory.h"

#include <openvdb/tools/VolumeToMesh.h>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace softvdb {

namespace {

/// Merges vertices at exactly the same position (volumeToMesh puts a copy
/// in each cell whose crossing lands on a shared corner: four at each pole
/// of a sphere centred on a voxel) into the first of them, keeps the
/// vertices' order, and drops the faces that weld to zero area: a triangle
/// with a repeated vertex, a quad with a repeated vertex opposite (a quad
/// with one repeated neighbour becomes the triangle of the other three).
void weldMesh(Mesh& mesh)
{
    const std::size_t n = mesh.points.size();
    // Each vertex as its position's bits and its index, sorted as integers:
    // equal positions (+0 and -0 made one) end up side by side, the first
    // of each run the lowest index. A total order, so any sort, parallel or
    // not, gives the one same order; and values, not indices into the
    // points, so the sort reads memory in order.
    struct Entry
    {
        std::uint64_t xy, zi;
        bool operator<(const Entry& o) const { return xy != o.xy ? xy < o.xy : zi < o.zi; }
    };
    const auto bits = [](float v) {
        std::uint32_t b;
        const float f = v == 0.0f ? 0.0f : v;
        std::memcpy(&b, &f, sizeof b);
        return std::uint64_t(b);
    };
    std::vector<Entry> order(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
        const openvdb::Vec3s& p = mesh.points[i];
        order[i] = Entry{bits(p[0]) << 32 | bits(p[1]), bits(p[2]) << 32 | i};
    });
    tbb::parallel_sort(order.begin(), order.end());
    std::vector<std::uint32_t> first(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t i = std::uint32_t(order[k].zi);
        const bool same = k > 0 && order[k].xy == order[k - 1].xy && order[k].zi >> 32 == order[k - 1].zi >> 32;
        first[i] = same ? first[std::uint32_t(order[k - 1].zi)] : i;
    }
    std::vector<Entry>().swap(order);
    std::vector<std::uint32_t> renumber(n);
    std::uint32_t kept = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (first[i] == i) {
            renumber[i] = kept;
            mesh.points[kept++] = mesh.points[i];
        }
    }
    if (kept == n) return;
    mesh.points.resize(kept);
    const auto to = [&](std::uint32_t i) { return renumber[first[i]]; };
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const openvdb::Vec3I& t : mesh.triangles) {
        const openvdb::Vec3I w(to(t[0]), to(t[1]), to(t[2]));
        if (w[0] != w[1] && w[1] != w[2] && w[2] != w[0]) triangles.push_back(w);
    }
    std::vector<openvdb::Vec4I> quads;
    quads.reserve(mesh.quads.size());
    for (const openvdb::Vec4I& q : mesh.quads) {
        const openvdb::Vec4I w(to(q[0]), to(q[1]), to(q[2]), to(q[3]));
        if (w[0] == w[2] || w[1] == w[3]) continue; // opposite corners welded: no area
        int repeated = -1, count = 0;
        for (int c = 0; c < 4; ++c) {
            if (w[c] == w[(c + 1) % 4]) {
                repeated = c;
                ++count;
            }
        }
        if (count == 0) {
            quads.push_back(w);
        } else if (count == 1) {
            triangles.emplace_back(w[(repeated + 1) % 4], w[(repeated + 2) % 4], w[(repeated + 3) % 4]);
        }
    }
    mesh.triangles.swap(triangles);
    mesh.quads.swap(quads);
}

/// What openvdb::tools::volumeToMesh copies out of a mesher that has run,
/// in its order (the points, then each pool's quads and triangles), each
/// pool freed once copied; every polygon reversed, since inside is F > M,
/// the opposite of a level set; then welded.
Mesh copyOut(openvdb::tools::VolumeToMesh& mesher)
{
    Mesh mesh;
    mesh.points.assign(mesher.pointList().get(), mesher.pointList().get() + mesher.pointListSize());
    mesher.pointList().reset();
    openvdb::tools::PolygonPoolList& pools = mesher.polygonPoolList();
    std::size_t quadCount = 0, triangleCount = 0;
    for (std::size_t n = 0; n < mesher.polygonPoolListSize(); ++n) {
        quadCount += pools[n].numQuads();
        triangleCount += pools[n].numTriangles();
    }
    mesh.quads.reserve(quadCount);
    mesh.triangles.reserve(triangleCount);
    for (std::size_t n = 0; n < mesher.polygonPoolListSize(); ++n) {
        openvdb::tools::PolygonPool& pool = pools[n];
        for (std::size_t i = 0; i < pool.numQuads(); ++i) {
            const openvdb::Vec4I& q = pool.quad(i);
            mesh.quads.emplace_back(q[0], q[3], q[2], q[1]);
        }
        for (std::size_t i = 0; i < pool.numTriangles(); ++i) {
            const openvdb::Vec3I& t = pool.triangle(i);
            mesh.triangles.emplace_back(t[0], t[2], t[1]);
        }
        pool.clearQuads();
        pool.clearTriangles();
    }
    weldMesh(mesh);
    return mesh;
}

} // namespace

Mesh extractMesh(const openvdb::FloatGrid& field, const FieldSampler& sampler, const MeshSettings& settings)
{
    Mesh mesh = polygonize(field, settings);
    setNormals(mesh, sampler, field.voxelSize()[0]);
    return mesh;
}

Mesh polygonize(const openvdb::FloatGrid& field, const MeshSettings& settings)
{
    openvdb::tools::VolumeToMesh mesher(settings.magic, settings.adaptivity, /*relaxDisorientedTriangles=*/true);
    mesher(field);
    return copyOut(mesher);
}

Mesh polygonize(openvdb::FloatGrid::Ptr field, const MeshSettings& settings)
{
    openvdb::tools::VolumeToMesh mesher(settings.magic, settings.adaptivity, /*relaxDisorientedTriangles=*/true);
    mesher(*field);
    // On a 10 M particle frame the grid and the pools are gigabytes each.
    field.reset();
    returnFreedMemory();
    return copyOut(mesher);
}

void setNormals(Mesh& mesh, const FieldSampler& sampler, double voxelSize)
{
    const double step = normalStep(voxelSize);
    mesh.normals.resize(mesh.points.size());
    const auto vertex = [&](std::size_t i) { return Vec3d(mesh.points[i]); };
    sampler.gradients(mesh.points.size(), vertex, [&](std::size_t i, const std::optional<Vec3d>& gradient) {
        const Vec3d p = vertex(i);
        std::optional<Vec3d> n = sampler.normalFromGradient(p, gradient, step);
        // Where the field is 0 around the vertex, the nearest point of the
        // supports has the normal the surface there has.
        if (!n) {
            if (const std::optional<Vec3d> at = sampler.nearestContributingPoint(p, attributeSearchRadius(voxelSize))) {
                n = sampler.normal(*at, step);
            }
        }
        mesh.normals[i] = n ? openvdb::Vec3s(*n) : openvdb::Vec3s(0.0f, 1.0f, 0.0f);
    });
}

namespace {
/// Where a vertex's attributes come from: the vertex, or where no key
/// contributes there, the nearest point where one does.
Vec3d attributePoint(const FieldSampler& sampler, const Vec3d& vertex, double searchRadius)
{
    if (sampler.dominantKey(vertex) >= 0) return vertex;
    return sampler.nearestContributingPoint(vertex, searchRadius).value_or(vertex);
}
} // namespace

void moveMesh(Mesh& mesh, const FieldSampler& sampler, const FrameMotion& motion, double framesPerSecond,
              double voxelSize)
{
    mesh.velocities.resize(mesh.points.size());
    mesh.moving = true;
    tbb::parallel_for(std::size_t(0), mesh.points.size(), [&](std::size_t i) {
        const Vec3d at = attributePoint(sampler, Vec3d(mesh.points[i]), attributeSearchRadius(voxelSize));
        mesh.velocities[i] = openvdb::Vec3s(motion.velocity(sampler, at) * framesPerSecond);
    });
}

void colorMesh(Mesh& mesh, const FieldSampler& sampler, double sharpness, double voxelSize)
{
    mesh.colors.resize(mesh.points.size());
    mesh.colored = true;
    // Keys of one colour (a particle frame without colours) blend to that
    // colour wherever one contributes: the blend's sums need not be taken.
    const std::optional<Vec3d> shared = sampler.sharedColor();
    tbb::parallel_for(std::size_t(0), mesh.points.size(), [&](std::size_t i) {
        const Vec3d vertex(mesh.points[i]);
        std::optional<Vec3d> color;
        if (shared) {
            if (sampler.contributes(vertex)) {
                color = shared;
            } else if (const std::optional<Vec3d> at =
                           sampler.nearestContributingPoint(vertex, attributeSearchRadius(voxelSize))) {
                if (sampler.contributes(*at)) color = shared;
            }
        } else {
            color = sampler.blendedColor(vertex, sharpness);
            if (!color)
                color =
                    sampler.blendedColor(attributePoint(sampler, vertex, attributeSearchRadius(voxelSize)), sharpness);
        }
        mesh.colors[i] = openvdb::Vec3s(color.value_or(Vec3d(0.8)));
    });
}

} // namespace softvdb
