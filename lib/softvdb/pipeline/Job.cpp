#include "softvdb/pipeline/Job.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/FramePattern.h"
#include "softvdb/core/Text.h"
#include "softvdb/grid/Lattice.h"
#include "softvdb/io/ExrIO.h"
#include "softvdb/io/MeshIO.h"
#include "softvdb/io/VdbIO.h"
#include "softvdb/pipeline/ParticleScene.h"

#include <fmt/format.h>

#include <sys/stat.h>
#include <unistd.h>

#include <map>
#include <optional>

namespace softvdb {

namespace {

bool endsWith(const std::string& s, std::string_view suffix)
{
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string describeMesh(const MeshStats& stats)
{
    return fmt::format("{} vertices, {} faces, volume {:.6g}, {}", stats.points, stats.triangles + stats.quads,
                       stats.signedVolume, stats.closure());
}

std::string describeRender(const RenderSummary& r)
{
    // The route too: the default picks one for each frame (autoSurfaceMode).
    const std::string surface = r.surface == SurfaceMode::Exact
        ? "exact march over " + plural(r.primitives, "surface region")
        : r.surface == SurfaceMode::Guided ? "exact hits guided by " + plural(r.primitives, "triangle")
                                           : plural(r.primitives, "triangle");
    return fmt::format("{}x{}, {} per pixel, {:.1f}% covered, {}", r.width, r.height,
                       plural(std::size_t(r.samplesPerPixel), "sample"), 100.0 * r.coveredFraction, surface);
}

std::string describeVdb(const VdbStats& v)
{
    // Every grid written, an empty one too (a surface of negative keys alone).
    std::string grids;
    for (const auto& [name, voxels] : v.grids) {
        grids += fmt::format("{}{} {}", grids.empty() ? "" : ", ", name,
                             voxels > 0 ? fmt::format("{} active voxels", voxels) : std::string("empty"));
    }
    return fmt::format("{}, {:.3g} MB", grids.empty() ? std::string("no grids") : grids, double(v.fileBytes) / 1e6);
}

/// A file's identity (device and inode), if it exists. A planted
/// symlink counts as its target: writing the output replaces the link, but
/// refusing is the safe side.
std::optional<std::pair<dev_t, ino_t>> fileIdentity(const std::string& path)
{
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) return std::nullopt;
    return std::make_pair(st.st_dev, st.st_ino);
}

/// Input files by identity, each with what it is for the message.
using InputFiles = std::map<std::pair<dev_t, ino_t>, std::string>;

/// The inputs of the frames: the scene file and each particle source's file
/// of every frame.
InputFiles inputFiles(const Scene& scene, const std::vector<int>& frames)
{
    InputFiles inputs;
    const auto add = [&](const std::string& path, const std::string& what) {
        if (const auto id = fileIdentity(path)) inputs.emplace(*id, what);
    };
    add(scene.source, "the scene");
    for (const ParticleSource& source : scene.particles) {
        if (!hasFramePattern(source.file)) {
            add(source.file, "the particle file");
            continue;
        }
        for (const int frame : frames) {
            add(expandFramePattern(source.file, frame), "the particle file of frame " + std::to_string(frame));
        }
    }
    return inputs;
}

void refuseInput(const InputFiles& inputs, const std::string& output)
{
    const auto id = fileIdentity(output);
    if (!id) return;
    if (const auto it = inputs.find(*id); it != inputs.end()) {
        throw InputError("the output " + output + " is an input of this run (" + it->second + "); choose another name");
    }
}

} // namespace

std::string_view jobKindName(JobKind kind)
{
    switch (kind) {
    case JobKind::Vdb: return "vdb";
    case JobKind::Mesh: return "mesh";
    case JobKind::Render: return "render";
    }
    return "unknown";
}

std::optional<JobKind> jobKindFromName(std::string_view name)
{
    for (JobKind kind : {JobKind::Vdb, JobKind::Mesh, JobKind::Render}) {
        if (jobKindName(kind) == name) return kind;
    }
    return std::nullopt;
}

std::string JobResult::summary() const
{
    if (render) return describeRender(*render);
    if (vdb) return describeVdb(*vdb);
    if (mesh) return describeMesh(*mesh);
    return {};
}

void checkOutputName(JobKind kind, const std::string& outputPattern)
{
    switch (kind) {
    case JobKind::Vdb:
        if (expandFramePattern(outputPattern, 0).size() < 4 || lowerExtension(outputPattern) != ".vdb") {
            throw InputError("the output of 'vdb' must be a .vdb file, got '" + outputPattern + "'");
        }
        break;
    case JobKind::Mesh: meshFormatOf(outputPattern); break;
    case JobKind::Render:
        if (outputPattern.size() < 4 || lowerExtension(outputPattern) != ".exr") {
            throw InputError("the output of 'render' must be an .exr file, got '" + outputPattern + "'");
        }
        break;
    }
}

std::vector<FrameJob> planJobs(std::shared_ptr<const Scene> scene, JobKind kind, const std::vector<int>& frames,
                               const std::string& outputPattern, const JobOptions& options)
{
    checkOutputName(kind, outputPattern);
    if (frames.size() > 1 && !hasFramePattern(outputPattern)) {
        throw InputError(fmt::format(
            "{} frames selected but the output name '{}' has no #### for the frame number; add one or pass --frame",
            frames.size(), outputPattern));
    }
    if (scene) checkParticleFiles(*scene, frames);
    // The overrides once for every job: they share the overridden scene.
    if (scene && (options.overrides.any() || !scene->voxelSizeChosen))
        scene = std::make_shared<const Scene>(applyOverrides(*scene, options.overrides));
    std::vector<FrameJob> jobs;
    jobs.reserve(frames.size());
    // No output may be an input of any frame: a sequence written over its
    // own particle files would destroy them.
    const InputFiles inputs = scene ? inputFiles(*scene, frames) : InputFiles();
    for (int frame : frames) {
        jobs.push_back({kind, scene, frame, expandFramePattern(outputPattern, frame), options});
        refuseInput(inputs, jobs.back().output);
    }
    return jobs;
}

void checkOutputIsNoInput(const Scene& scene, const std::vector<int>& frames, const std::string& output)
{
    refuseInput(inputFiles(scene, frames), output);
}

bool outputIsWhole(JobKind kind, const std::string& path)
{
    // Only a file of this user's counts as a finished frame: in a shared
    // folder another user's file under the name (planted, or another
    // scene's) is redone, not skipped.
    struct stat named;
    if (::lstat(path.c_str(), &named) != 0 || !S_ISREG(named.st_mode) || named.st_uid != ::geteuid()) return false;
    // What was written, byte for byte, where the file system keeps the
    // checksum; and in any case of its format's form.
    if (holdsWhatWasWritten(path) == false) return false;
    switch (kind) {
    case JobKind::Vdb: return vdbFileIsWhole(path);
    case JobKind::Mesh: return meshFileIsWhole(path);
    case JobKind::Render: return exrFileIsWhole(path);
    }
    return false;
}

void checkJob(const FrameJob& job, const RunSettings& run)
{
    if (!job.scene) throw InputError("a job needs a scene");
    const std::optional<Scene> resolved =
        hasParticles(*job.scene) ? std::optional<Scene>(withParticles(*job.scene, job.frame)) : std::nullopt;
    const Scene& scene = resolved ? *resolved : *job.scene;
    checkIndexRange(scene.keysOfFrame(job.frame), scene.voxelSize, scene.source);
    switch (job.kind) {
    case JobKind::Vdb: checkVdbExport(scene, job.frame, job.options.vdb); break;
    case JobKind::Mesh: checkMeshExport(scene, job.frame, job.output, job.options.mesh); break;
    case JobKind::Render: {
        planRender(scene, job.frame, run);
        std::vector<std::string> passes; // refused before the render, not after it
        for (const RenderPass pass : scene.render.passes) passes.emplace_back(renderPassName(pass));
        checkExrCompression(job.options.exr.compression, passes);
        break;
    }
    }
}

JobResult runJob(const FrameJob& job, const RunSettings& run)
{
    if (!job.scene) throw InputError("a job needs a scene");
    // A frame of particles reads its file now, so a sequence holds one frame's.
    const std::optional<Scene> resolved =
        hasParticles(*job.scene) ? std::optional<Scene>(withParticles(*job.scene, job.frame)) : std::nullopt;
    const Scene& scene = resolved ? *resolved : *job.scene;
    checkIndexRange(scene.keysOfFrame(job.frame), scene.voxelSize, scene.source);
    JobResult result;
    result.output = job.output;
    switch (job.kind) {
    case JobKind::Vdb: result.vdb = exportVdb(scene, job.frame, job.output, job.options.vdb, run); break;
    case JobKind::Mesh: result.mesh = exportMesh(scene, job.frame, job.output, job.options.mesh, run); break;
    case JobKind::Render: {
        const RenderResult r = renderFrameToExr(scene, job.frame, job.output, job.options.render, job.options.exr, run);
        RenderSummary summary;
        summary.width = r.image.width;
        summary.height = r.image.height;
        summary.samplesPerPixel = r.samplesPerPixel;
        summary.coveredFraction = r.coverage / (double(r.image.width) * r.image.height);
        summary.primitives = r.primitives;
        summary.surface = r.surface;
        result.render = summary;
        break;
    }
    }
    return result;
}

} // namespace softvdb
