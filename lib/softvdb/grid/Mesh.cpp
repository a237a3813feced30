#include "softvdb/grid/Mesh.h"

#include <openvdb/tools/VolumeToMesh.h>

#include <tbb/parallel_for.h>

#include <algorithm>

namespace softvdb {

Mesh extractMesh(const openvdb::FloatGrid& field, const FieldSampler& sampler, const MeshSettings& settings)
{
    Mesh mesh;
    openvdb::tools::volumeToMesh(field, mesh.points, mesh.triangles, mesh.quads, settings.magic, settings.adaptivity,
                                 /*relaxDisorientedTriangles=*/true);
    // Inside is F > M, the opposite of a level set: reverse every polygon.
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    for (auto& q : mesh.quads) std::swap(q[1], q[3]);

    const double step = normalStep(field.voxelSize()[0]);
    mesh.normals.resize(mesh.points.size());
    tbb::parallel_for(std::size_t(0), mesh.points.size(), [&](std::size_t i) {
        const Vec3d p(mesh.points[i]);
        std::optional<Vec3d> n = sampler.normal(p, step);
        // Where the field is 0 around the vertex, the nearest point of the
        // supports has the normal the surface there has.
        if (!n) {
            if (const std::optional<Vec3d> at =
                    sampler.nearestContributingPoint(p, attributeSearchRadius(field.voxelSize()[0]))) {
                n = sampler.normal(*at, step);
            }
        }
        mesh.normals[i] = n ? openvdb::Vec3s(*n) : openvdb::Vec3s(0.0f, 1.0f, 0.0f);
    });
    return mesh;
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
    tbb::parallel_for(std::size_t(0), mesh.points.size(), [&](std::size_t i) {
        const Vec3d at = attributePoint(sampler, Vec3d(mesh.points[i]), attributeSearchRadius(voxelSize));
        mesh.velocities[i] = openvdb::Vec3s(motion.velocity(sampler, at) * framesPerSecond);
    });
}

void colorMesh(Mesh& mesh, const FieldSampler& sampler, double sharpness, double voxelSize)
{
    mesh.colors.resize(mesh.points.size());
    tbb::parallel_for(std::size_t(0), mesh.points.size(), [&](std::size_t i) {
        const Vec3d vertex(mesh.points[i]);
        std::optional<Vec3d> color = sampler.blendedColor(vertex, sharpness);
        if (!color)
            color = sampler.blendedColor(attributePoint(sampler, vertex, attributeSearchRadius(voxelSize)), sharpness);
        mesh.colors[i] = openvdb::Vec3s(color.value_or(Vec3d(0.8)));
    });
}

} // namespace softvdb
