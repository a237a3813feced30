#include "softvdb/Pipeline.h"

#include "softvdb/Error.h"
#include "softvdb/FieldSampler.h"
#include "softvdb/LevelSet.h"
#include "softvdb/MeshIO.h"
#include "softvdb/VdbIO.h"

#include <algorithm>

namespace softvdb {

namespace {

void report(const PipelineSettings& settings, const std::string& stage, double fraction)
{
    if (settings.progress) settings.progress(stage, fraction);
}

Mesh buildFrameMesh(const Scene& scene, int frame, const openvdb::FloatGrid& field, double adaptivity,
                    const PipelineSettings& settings)
{
    report(settings, "meshing", 0.0);
    const FieldSampler sampler(scene.keysOfFrame(frame));
    MeshSettings meshSettings;
    meshSettings.magic = scene.magic;
    meshSettings.adaptivity = adaptivity;
    Mesh mesh = extractMesh(field, sampler, meshSettings);
    report(settings, "meshing", 1.0);
    return mesh;
}

} // namespace

std::vector<int> selectFrames(const Scene& scene, std::optional<int> frame, std::optional<std::pair<int, int>> range)
{
    if (frame && range) throw InputError("give a frame or a frame range, not both");
    if (frame) {
        scene.keysOfFrame(*frame);  // throws for a missing frame
        return {*frame};
    }
    const std::vector<int> all = scene.frameNumbers();
    if (!range) return all;
    if (range->first > range->second) {
        throw InputError("frame range " + std::to_string(range->first) + "-" + std::to_string(range->second)
                         + " is empty");
    }
    if (!scene.animated()) throw InputError(scene.source + " is not animated; it has no frame range");
    std::vector<int> selected;
    for (int n : all) if (n >= range->first && n <= range->second) selected.push_back(n);
    if (selected.empty()) {
        throw InputError(scene.source + " has no frames in " + std::to_string(range->first) + "-"
                         + std::to_string(range->second));
    }
    return selected;
}

SceneSummary summarizeFrame(const Scene& scene, int frame)
{
    const std::vector<Key>& keys = scene.keysOfFrame(frame);
    SceneSummary summary;
    summary.keyCount = keys.size();
    for (const Key& key : keys) {
        ++summary.shapeCounts[int(key.shape)];
        if (key.sign < 0) ++summary.negativeKeys;
        if (&key == &keys.front()) summary.bounds = key.worldBounds();
        else summary.bounds.expand(key.worldBounds());
    }
    summary.estimate = estimateRaster(keys, scene.voxelSize);
    return summary;
}

openvdb::FloatGrid::Ptr buildFrameField(const Scene& scene, int frame, const PipelineSettings& settings)
{
    RasterSettings raster;
    raster.voxelSize = scene.voxelSize;
    raster.maxMemoryBytes = settings.maxMemoryBytes;
    raster.progress = [&](std::size_t done, std::size_t total) {
        report(settings, "rasterising", total ? double(done) / double(total) : 1.0);
    };
    report(settings, "rasterising", 0.0);
    return buildField(scene.keysOfFrame(frame), raster);
}

MeshStats exportVdb(const Scene& scene, int frame, const std::string& path, const PipelineSettings& settings)
{
    openvdb::FloatGrid::Ptr field = buildFrameField(scene, frame, settings);
    // The level set is built from the full-resolution mesh whatever the
    // adaptivity asked for a mesh export.
    const Mesh mesh = buildFrameMesh(scene, frame, *field, 0.0, settings);
    report(settings, "level set", 0.0);
    openvdb::FloatGrid::Ptr surface = buildLevelSet(mesh, scene.voxelSize);
    report(settings, "writing", 0.0);
    VdbMetadata metadata;
    metadata.magic = scene.magic;
    metadata.voxelSize = scene.voxelSize;
    metadata.frame = frame;
    metadata.source = scene.source;
    writeVdb(path, {field, surface}, metadata);
    report(settings, "writing", 1.0);
    return measureMesh(mesh);
}

MeshStats exportMesh(const Scene& scene, int frame, const std::string& path, const PipelineSettings& settings)
{
    if (!(settings.adaptivity >= 0.0 && settings.adaptivity <= 1.0)) {
        throw InputError("adaptivity must be between 0 and 1");
    }
    meshFormatOf(path);  // refuse a bad extension before the work
    openvdb::FloatGrid::Ptr field = buildFrameField(scene, frame, settings);
    const Mesh mesh = buildFrameMesh(scene, frame, *field, settings.adaptivity, settings);
    report(settings, "writing", 0.0);
    writeMesh(path, mesh);
    report(settings, "writing", 1.0);
    return measureMesh(mesh);
}

} // namespace softvdb
