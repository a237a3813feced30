#pragma once
/// @file Job.h
/// @brief A frame job as data: what to make (a VDB, a mesh or an image), of
/// which scene and frame, to which file, with which options. The command
/// line, the sequence loop and the farm all build these and run them with
/// runJob, so every front end does the same work for the same request.

#include "softvdb/core/Progress.h"
#include "softvdb/grid/MeshStats.h"
#include "softvdb/io/ExrIO.h"
#include "softvdb/pipeline/Exports.h"
#include "softvdb/render/Render.h"
#include "softvdb/scene/Overrides.h"
#include "softvdb/scene/Scene.h"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace softvdb {

enum class JobKind { Vdb, Mesh, Render };

/// "vdb", "mesh", "render": the subcommand names.
std::string_view jobKindName(JobKind kind);
std::optional<JobKind> jobKindFromName(std::string_view name);

/// Options of each kind; a job uses those of its own kind, and every job
/// the overrides of its scene.
struct JobOptions
{
    SceneOverrides overrides;
    VdbExportOptions vdb;
    MeshExportOptions mesh;
    RenderOptions render;
    ExrSettings exr;
};

struct FrameJob
{
    JobKind kind = JobKind::Mesh;
    std::shared_ptr<const Scene> scene;
    int frame = 0;
    std::string output; ///< the file to write, frame number already expanded
    JobOptions options;
};

/// What render jobs report.
struct RenderSummary
{
    int width = 0, height = 0;
    int samplesPerPixel = 1;
    double coveredFraction = 0.0;              ///< of the image's pixels, in [0, 1]
    std::size_t primitives = 0;                ///< surface regions or triangles
    SurfaceMode surface = SurfaceMode::Guided; ///< the route taken
};

struct JobResult
{
    std::string output;
    std::optional<VdbStats> vdb;         ///< vdb jobs
    std::optional<MeshStats> mesh;       ///< mesh jobs
    std::optional<RenderSummary> render; ///< render jobs

    /// The line a front end prints after the file's name, e.g.
    /// "5120 vertices, 5118 faces, volume 4188.2, closed" for a mesh.
    std::string summary() const;
};

/// Throws InputError when an output name cannot be written by a kind of job
/// (the wrong extension), before any work is done.
void checkOutputName(JobKind kind, const std::string& outputPattern);

/// Throws InputError when `output` is one of the inputs of the frames (the
/// scene file, a particle file, a frame's file of a particle sequence), by
/// identity: writing it would destroy it.
void checkOutputIsNoInput(const Scene& scene, const std::vector<int>& frames, const std::string& output);

/// One job per frame, with the first run of `#` in the output name replaced
/// by the frame number, all sharing the scene with options.overrides applied
/// (applyOverrides; its warnings are in that scene's). Throws InputError for a bad output name, or when
/// several frames would share one file (no `#`).
std::vector<FrameJob> planJobs(std::shared_ptr<const Scene> scene, JobKind kind, const std::vector<int>& frames,
                               const std::string& outputPattern, const JobOptions& options = {});

/// Whether an existing output of `kind` is a whole file of its format: an
/// EXR or VDB that its library reads to the end, an OBJ or PLY as long as
/// its header says (exrFileIsWhole, vdbFileIsWhole, meshFileIsWhole). A
/// symlink, a FIFO or a truncated copy is not.
bool outputIsWhole(JobKind kind, const std::string& path);

/// The checks a job makes before any work, without the work: a frame the
/// scene has; for a render everything planRender checks (the rays, the
/// lights, each shutter time's keys and camera, the motion pass's partners);
/// for a VDB its grids and v's partners; for a mesh its format. The farm
/// runs it on every frame before it submits. Throws InputError.
void checkJob(const FrameJob& job, const RunSettings& run = {});

/// Runs one job: computes the frame and writes its file atomically.
JobResult runJob(const FrameJob& job, const RunSettings& run = {});

} // namespace softvdb
