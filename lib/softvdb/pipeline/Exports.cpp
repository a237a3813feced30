#include "softvdb/pipeline/Exports.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Memory.h"
#include "softvdb/field/FieldSampler.h"
#include "softvdb/grid/BandField.h"
#include "softvdb/grid/LevelSet.h"
#include "softvdb/grid/Mesh.h"
#include "softvdb/grid/Rasterize.h"
#include "softvdb/grid/SurfaceAttributes.h"
#include "softvdb/io/MeshIO.h"
#include "softvdb/io/VdbIO.h"
#include "softvdb/scene/FrameMotion.h"

#include <filesystem>
#include <optional>
#include <utility>

namespace softvdb {

namespace {

/// Frames a second, or 1 for velocities per frame.
double velocityScale(const Scene& scene, VelocityUnit unit)
{
    return unit == VelocityUnit::Second ? scene.frameRate : 1.0;
}

/// Takes the grid, and frees it once the polygons are out: the sampler and
/// the vertex attributes then never share memory with it.
Mesh buildFrameMesh(const Scene& scene, int frame, openvdb::FloatGrid::Ptr field, double adaptivity,
                    const RunSettings& run)
{
    const ExportConventions& conventions = scene.exports;
    run.report("meshing", 0.0);
    MeshSettings meshSettings;
    meshSettings.magic = scene.magic;
    meshSettings.adaptivity = adaptivity;
    const double voxelSize = field->voxelSize()[0];
    Mesh mesh = polygonize(std::move(field), meshSettings); // frees the grid once the polygons are found
    const FieldSampler sampler = FieldSampler::borrowing(scene.keysOfFrame(frame));
    setNormals(mesh, sampler, voxelSize);
    if (scene.keyColors) colorMesh(mesh, sampler, scene.render.colorSharpness, voxelSize);
    // Velocities where the keys can be followed to the neighbouring frame; a
    // sequence whose frames hold unrelated keys meshes as before, without.
    std::optional<FrameMotion> motion;
    try {
        motion.emplace(scene, frame);
    } catch (const InputError&) {
        motion.reset();
    }
    if (motion && motion->moving()) {
        moveMesh(mesh, sampler, *motion, velocityScale(scene, conventions.velocity), voxelSize);
    }
    if (conventions.up != UpAxis::Y) {
        const auto turn = [&](std::vector<openvdb::Vec3s>& v) {
            for (openvdb::Vec3s& x : v) x = openvdb::Vec3s(toExportFrame(Vec3d(x), conventions.up));
        };
        turn(mesh.points);
        turn(mesh.normals);
        turn(mesh.velocities);
    }
    run.report("meshing", 1.0);
    return mesh;
}

} // namespace

openvdb::FloatGrid::Ptr buildFrameField(const Scene& scene, int frame, const RunSettings& run)
{
    return buildField(scene.keysOfFrame(frame), scene.voxelSize, run);
}

std::optional<FrameMotion> checkVdbExport(const Scene& scene, int frame, const VdbExportOptions& options)
{
    if (!options.field && !options.surface && !options.density && !options.color && !options.velocity) {
        throw InputError("a VDB needs at least one grid (field, surface, density, Cd or v)");
    }
    scene.keysOfFrame(frame); // throws for a frame the scene lacks
    // The motion first: a key the next frame lacks is an error before any work.
    std::optional<FrameMotion> motion;
    if (options.velocity) {
        motion.emplace(scene, frame);
        if (!motion->moving()) {
            throw InputError("the grid v needs an animated scene of at least two frames, or particles with "
                             "velocities (vx vy vz in a PLY, a velocity or v array in a VTK, v in VDB points)");
        }
    }
    return motion;
}

void checkMeshExport(const Scene& scene, int frame, const std::string& path, const MeshExportOptions& options)
{
    if (!(options.adaptivity >= 0.0 && options.adaptivity <= 1.0)) {
        throw InputError("adaptivity must be between 0 and 1");
    }
    meshFormatOf(path); // refuse a bad extension before the work
    checkFloatPrecision(scene.keysOfFrame(frame), scene.voxelSize, "a mesh", scene.source);
}

VdbStats exportVdb(const Scene& scene, int frame, const std::string& path, const VdbExportOptions& options,
                   const RunSettings& run)
{
    const std::optional<FrameMotion> motion = checkVdbExport(scene, frame, options);
    const std::vector<Key>& keys = scene.keysOfFrame(frame);
    openvdb::GridPtrVec grids;
    VdbStats stats;
    if (options.field) {
        openvdb::FloatGrid::Ptr field = buildFrameField(scene, frame, run);
        stats.fieldVoxels = field->activeVoxelCount();
        grids.push_back(field);
    }
    if (options.surface || options.density || options.color || options.velocity) {
        // From the exact field around the surface, not from a mesh.
        const int attributes = (options.density ? 1 : 0) + (options.color ? 3 : 0) + (options.velocity ? 3 : 0);
        const BandField band = buildBandField(keys, scene.magic, scene.voxelSize, run, BandUse::LevelSet, attributes);
        LevelSetSettings levelSet;
        levelSet.magic = scene.magic;
        openvdb::FloatGrid::Ptr surface = buildLevelSet(keys, band, levelSet, run);
        if (options.surface) {
            stats.surfaceVoxels = surface->activeVoxelCount();
            grids.push_back(surface);
        }
        if (options.density) {
            openvdb::FloatGrid::Ptr density = densityFromLevelSet(*surface);
            stats.densityVoxels = density->activeVoxelCount();
            grids.push_back(density);
        }
        if (options.color) {
            openvdb::Vec3SGrid::Ptr cd =
                colorOverBand(*surface, FieldSampler::borrowing(keys), scene.render.colorSharpness);
            stats.colorVoxels = cd->activeVoxelCount();
            grids.push_back(cd);
        }
        if (options.velocity) {
            openvdb::Vec3SGrid::Ptr v = velocityOverBand(*surface, FieldSampler::borrowing(keys), *motion,
                                                         velocityScale(scene, scene.exports.velocity));
            v->insertMeta("velocity_unit",
                          openvdb::StringMetadata(scene.exports.velocity == VelocityUnit::Second
                                                      ? "world units per second"
                                                      : "world units per frame"));
            if (scene.exports.up != UpAxis::Y) {
                for (auto it = v->tree().beginValueAll(); it; ++it) {
                    it.setValue(openvdb::Vec3s(toExportFrame(Vec3d(*it), scene.exports.up)));
                }
            }
            stats.velocityVoxels = v->activeVoxelCount();
            grids.push_back(v);
        }
    }
    if (scene.exports.up != UpAxis::Y) {
        // The grids' index space stays; their world turns, +y to +z.
        // A copy each: grids made from one another may share a transform.
        for (const openvdb::GridBase::Ptr& grid : grids) {
            openvdb::math::Transform::Ptr turned = grid->transform().copy();
            turned->postMult(exportFrameMatrix(scene.exports.up));
            grid->setTransform(turned);
        }
    }
    for (const openvdb::GridBase::Ptr& grid : grids)
        stats.grids.emplace_back(grid->getName(), grid->activeVoxelCount());
    run.report("writing", 0.0);
    VdbMetadata metadata;
    metadata.magic = scene.magic;
    metadata.voxelSize = scene.voxelSize;
    metadata.frame = frame;
    metadata.source = scene.source;
    VdbWriteSettings write;
    write.half = options.half;
    writeVdb(path, grids, metadata, write);
    std::error_code ec;
    stats.fileBytes = std::filesystem::file_size(path, ec);
    run.report("writing", 1.0);
    return stats;
}

Mesh meshFrame(const Scene& scene, int frame, const MeshExportOptions& options, const RunSettings& run)
{
    if (!(options.adaptivity >= 0.0 && options.adaptivity <= 1.0))
        throw InputError("adaptivity must be between 0 and 1");
    checkFloatPrecision(scene.keysOfFrame(frame), scene.voxelSize, "a mesh", scene.source);
    openvdb::FloatGrid::Ptr field = options.fullField
        ? buildFrameField(scene, frame, run)
        : buildBandField(scene.keysOfFrame(frame), scene.magic, scene.voxelSize, run, BandUse::Mesh).grid;
    return buildFrameMesh(scene, frame, std::move(field), options.adaptivity, run);
}

MeshStats exportMesh(const Scene& scene, int frame, const std::string& path, const MeshExportOptions& options,
                     const RunSettings& run)
{
    checkMeshExport(scene, frame, path, options);
    const Mesh mesh = meshFrame(scene, frame, options, run); // the grid's memory is back before the file's buffers
    returnFreedMemory(); // the grid's leaves and the sampler's index, before the file and the edge table
    run.report("writing", 0.0);
    writeMesh(path, mesh);
    run.report("writing", 1.0);
    return measureMesh(mesh);
}

void turnImage(Image& image, UpAxis up)
{
    if (up == UpAxis::Y) return;
    const auto turn = [&](std::vector<float>& data) {
        for (std::size_t i = 0; i + 2 < data.size(); i += 3) {
            const Vec3d v = toExportFrame(Vec3d(data[i], data[i + 1], data[i + 2]), up);
            for (int c = 0; c < 3; ++c) data[i + c] = float(v[c]);
        }
    };
    turn(image.normal);
    for (ImageLayer& layer : image.layers) {
        if (layer.name == "P") turn(layer.data);
    }
}

RenderResult renderFrameToExr(const Scene& scene, int frame, const std::string& path, const RenderOptions& options,
                              const ExrSettings& exr, const RunSettings& run)
{
    RenderResult result = renderFrame(scene, frame, options, run);
    turnImage(result.image, scene.exports.up);
    run.report("writing", 0.0);
    ExrSettings settings = exr;
    settings.up = scene.exports.up;
    writeExr(path, result.image, result.camera, settings);
    run.report("writing", 1.0);
    return result;
}

} // namespace softvdb
