// softvdb: the command line. Parses arguments, reports progress and picks
// exit codes; every algorithm lives in lib/.

#include <softvdb/softvdb.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <csignal>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace {

enum ExitCode { kSuccess = 0, kFailure = 1, kUsage = 2 };

/// Options every command takes.
struct CommonOptions
{
    std::string scene;
    std::optional<int> frame;
    std::string frames;  // "A-B"
    std::optional<double> voxelSize;
    std::optional<double> magic;
    int threads = 0;
    double maxMemoryGiB = 0.0;
    bool quiet = false;
    bool verbose = false;
};

void addCommonOptions(CLI::App& command, CommonOptions& options)
{
    command.add_option("SCENE", options.scene, "Scene file (.yaml, .json, or a thesis .key file)")->required();
    command.add_option("--frame", options.frame, "Frame of an animated scene (default: every frame)");
    command.add_option("--frames", options.frames, "Inclusive frame range A-B of an animated scene");
    command.add_option("--voxel-size", options.voxelSize, "Voxel size h in world units (overrides the scene)");
    command.add_option("--magic", options.magic, "Iso value M of the surface (overrides the scene)");
    command.add_option("--threads", options.threads, "Worker threads (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    command.add_option("--max-memory", options.maxMemoryGiB,
                       "Refuse scenes whose field needs more than this many GiB (default: 3/4 of RAM)")
        ->check(CLI::PositiveNumber);
    command.add_flag("-q,--quiet", options.quiet, "No progress output");
    command.add_flag("-v,--verbose", options.verbose, "Print the time each stage takes (on stderr)");
}

std::optional<std::pair<int, int>> parseRange(const std::string& text)
{
    if (text.empty()) return std::nullopt;
    const std::size_t dash = text.find('-');
    try {
        if (dash == std::string::npos) {
            const int n = std::stoi(text);
            return std::make_pair(n, n);
        }
        std::size_t usedA = 0, usedB = 0;
        const int a = std::stoi(text.substr(0, dash), &usedA);
        const int b = std::stoi(text.substr(dash + 1), &usedB);
        if (usedA == dash && usedB == text.size() - dash - 1) return std::make_pair(a, b);
    } catch (const std::exception&) {
    }
    throw softvdb::InputError("--frames: expected A-B (e.g. 1-24), got '" + text + "'");
}

/// Reads the scene and applies the overrides of the command line.
std::shared_ptr<softvdb::Scene> loadScene(const CommonOptions& options)
{
    auto scene = std::make_shared<softvdb::Scene>(softvdb::readScene(options.scene));
    if (options.voxelSize) {
        if (!(*options.voxelSize > 0.0) || !std::isfinite(*options.voxelSize)) {
            throw softvdb::InputError("--voxel-size must be finite and > 0");
        }
        scene->voxelSize = *options.voxelSize;
    }
    if (options.magic) {
        if (!(*options.magic > 0.0) || !std::isfinite(*options.magic)) {
            throw softvdb::InputError("--magic must be finite and > 0");
        }
        scene->magic = *options.magic;
        if (scene->contactMagic && *scene->contactMagic != scene->magic) {
            std::fprintf(stderr,
                         "softvdb: warning: %s rests on the ground at magic %g; at --magic %g it will float or sink\n",
                         scene->source.c_str(), *scene->contactMagic, scene->magic);
        }
    }
    return scene;
}

/// A one-line progress bar on stderr, drawn only on a terminal.
class ProgressLine
{
public:
    ProgressLine(bool enabled, bool timing)
        : mEnabled(enabled && ::isatty(STDERR_FILENO)), mTiming(timing), mStart(Clock::now()) {}
    ~ProgressLine() { finish(); }

    void setFrame(std::size_t index, std::size_t count, int number)
    {
        mPrefix = count > 1 ? fmt::format("frame {} ({}/{}) ", number, index + 1, count) : std::string();
    }

    void update(const std::string& stage, double fraction)
    {
        if (mTiming && stage != mStage) {
            const auto now = Clock::now();
            if (!mStage.empty()) {
                finish();
                std::fprintf(stderr, "softvdb: %s%s %.3f s\n", mPrefix.c_str(), mStage.c_str(),
                             std::chrono::duration<double>(now - mStart).count());
            }
            mStage = stage;
            mStart = now;
        }
        if (!mEnabled) return;
        constexpr int kWidth = 30;
        const int filled = int(std::lround(std::clamp(fraction, 0.0, 1.0) * kWidth));
        std::fprintf(stderr, "\r\033[K%s%-12s [%s%s] %3d%%", mPrefix.c_str(), stage.c_str(),
                     std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                     int(std::lround(fraction * 100.0)));
        std::fflush(stderr);
        mDrawn = true;
    }

    void finish()
    {
        if (mDrawn) std::fprintf(stderr, "\r\033[K");
        mDrawn = false;
    }

    /// Ends the timing of the current stage (at the end of a frame).
    void endStage()
    {
        if (mTiming && !mStage.empty()) update("", 0.0);
    }

private:
    using Clock = std::chrono::steady_clock;
    bool mEnabled, mTiming;
    Clock::time_point mStart;
    std::string mStage;
    bool mDrawn = false;
    std::string mPrefix;
};

softvdb::RunSettings runSettings(const CommonOptions& options, ProgressLine& progress)
{
    softvdb::RunSettings settings;
    settings.maxMemoryBytes = options.maxMemoryGiB * double(1ull << 30);
    settings.progress = [&progress](const std::string& stage, double fraction) { progress.update(stage, fraction); };
    return settings;
}

std::vector<int> framesToRun(const softvdb::Scene& scene, const CommonOptions& options)
{
    return softvdb::selectFrames(scene, options.frame, parseRange(options.frames));
}

int runInfo(const CommonOptions& options)
{
    const std::shared_ptr<const softvdb::Scene> loaded = loadScene(options);
    const softvdb::Scene& scene = *loaded;
    fmt::print("scene       {}\n", scene.source);
    fmt::print("magic       {}\n", scene.magic);
    fmt::print("voxel size  {}\n", scene.voxelSize);
    if (scene.animated()) {
        fmt::print("frames      {} (from {} to {}, {} per second)\n", scene.frames.size(), scene.frames.front().number,
                   scene.frames.back().number, scene.frameRate);
    }
    for (int frame : framesToRun(scene, options)) {
        const softvdb::SceneSummary s = softvdb::summarizeFrame(scene, frame);
        if (scene.animated()) fmt::print("frame {}\n", frame);
        std::string byShape;
        for (const softvdb::ShapeTraits& shape : softvdb::shapeTable()) {
            byShape += fmt::format("{}{} {}", byShape.empty() ? "" : ", ", s.shapeCounts[std::size_t(shape.shape)],
                                   shape.name);
        }
        fmt::print("keys        {} ({}; {} negative)\n", s.keyCount, byShape, s.negativeKeys);
        if (s.keyCount > 0) {
            fmt::print("bounds      [{:.4g}, {:.4g}, {:.4g}] to [{:.4g}, {:.4g}, {:.4g}]\n", s.bounds.min()[0],
                       s.bounds.min()[1], s.bounds.min()[2], s.bounds.max()[0], s.bounds.max()[1],
                       s.bounds.max()[2]);
        }
        fmt::print("voxels      {} key-voxel evaluations (largest key: {})\n", s.estimate.keyVoxels,
                   s.estimate.largestKeyVoxels);
        fmt::print("memory      at most {:.3g} MiB for the field\n", s.estimate.fieldBytes / double(1 << 20));
    }
    return kSuccess;
}

std::optional<std::pair<int, int>> parseResolution(const std::string& text)
{
    if (text.empty()) return std::nullopt;
    const std::size_t x = text.find_first_of("xX");
    try {
        if (x != std::string::npos) {
            std::size_t usedW = 0, usedH = 0;
            const int w = std::stoi(text.substr(0, x), &usedW);
            const int h = std::stoi(text.substr(x + 1), &usedH);
            if (usedW == x && usedH == text.size() - x - 1 && w > 0 && h > 0) return std::make_pair(w, h);
        }
    } catch (const std::exception&) {
    }
    throw softvdb::InputError("--resolution: expected WIDTHxHEIGHT (e.g. 1280x720), got '" + text + "'");
}

/// Runs the jobs of a subcommand over every selected frame, printing a line per file.
int runFrames(const CommonOptions& options, softvdb::JobKind kind, const std::string& output,
              const softvdb::JobOptions& jobOptions)
{
    softvdb::checkOutputName(kind, output);
    const std::shared_ptr<const softvdb::Scene> scene = loadScene(options);
    const std::vector<softvdb::FrameJob> jobs =
        softvdb::planJobs(scene, kind, framesToRun(*scene, options), output, jobOptions);
    ProgressLine progress(!options.quiet, options.verbose);
    softvdb::SequenceEvents events;
    events.started = [&](std::size_t index, std::size_t count, const softvdb::FrameJob& job) {
        progress.setFrame(index, count, job.frame);
    };
    events.finished = [&](const softvdb::FrameJob&, const softvdb::JobResult& result, double) {
        progress.endStage();
        progress.finish();
        if (!options.quiet) {
            fmt::print("wrote {}: {}\n", result.output, result.summary());
            std::fflush(stdout);
        }
    };
    softvdb::runSequence(jobs, runSettings(options, progress), events);
    return kSuccess;
}

int runWorm(const std::string& rigPath, const std::string& output, bool quiet)
{
    const softvdb::WormRig rig = rigPath.empty() ? softvdb::WormRig() : softvdb::readWormRig(rigPath);
    const softvdb::WormModel model(rig);
    const softvdb::Scene scene = softvdb::crawlScene(model);
    softvdb::writeScene(output, scene, softvdb::crawlDescription(model));
    if (!quiet) {
        fmt::print("wrote {}: {} segments, {} steps of {:g} in {:g} s, {} frames at {:g} per second\n", output,
                   model.segmentCount(), rig.steps, rig.stepLength, rig.stepTime, scene.frames.size(), rig.frameRate);
        fmt::print("rest body length {:.4g} (maximum step {:.4g}); segments compress by at most {:.0f}% of their length\n",
                   model.restBodyLength(), model.maxStep(), 100.0 * model.largestCompressionRatio());
    }
    return kSuccess;
}

/// Ctrl-C or a kill during a long render must not leave temporary files.
extern "C" void onTerminate(int signal)
{
    softvdb::removeTemporaryFiles();
    static const char message[] = "\nsoftvdb: interrupted\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof(message) - 1);
    ::_exit(128 + signal);
}

} // namespace

int main(int argc, char** argv)
{
    std::signal(SIGINT, onTerminate);
    std::signal(SIGTERM, onTerminate);

    CLI::App app{"softvdb: soft objects (metaballs) from scene files to OpenVDB grids, meshes and images"};
    app.set_version_flag("--version", std::string("softvdb ") + softvdb::kVersion);
    app.require_subcommand(1);

    CommonOptions options;
    std::string output;
    double adaptivity = 0.0;

    CLI::App* info = app.add_subcommand("info", "Print the keys, bounds and voxel estimate of a scene");
    addCommonOptions(*info, options);

    CLI::App* vdb = app.add_subcommand("vdb", "Write the summed field and the surface level set as a .vdb file");
    addCommonOptions(*vdb, options);
    vdb->add_option("-o,--output", output, "Output .vdb file; #### receives the frame number")->required();

    CLI::App* mesh = app.add_subcommand("mesh", "Write the Magic surface as an .obj or .ply mesh");
    addCommonOptions(*mesh, options);
    mesh->add_option("-o,--output", output, "Output .obj or .ply file; #### receives the frame number")->required();
    mesh->add_option("--adaptivity", adaptivity, "Merge flat regions into larger polygons, 0 (off) to 1")
        ->check(CLI::Range(0.0, 1.0));

    CLI::App* render = app.add_subcommand("render", "Ray-trace the Magic surface into an OpenEXR image");
    addCommonOptions(*render, options);
    render->add_option("-o,--output", output, "Output .exr file; #### receives the frame number")->required();
    std::optional<int> samples;
    std::string resolution, surfaceMode = "direct", compression = "zip";
    render->add_option("--samples", samples, "Stratified samples per pixel (overrides the scene)")
        ->check(CLI::Range(1, softvdb::kMaxSamples));
    render->add_option("--resolution", resolution, "Image size WIDTHxHEIGHT (overrides the scene's camera)");
    render->add_option("--surface", surfaceMode,
                       "direct: march the exact field (default); mesh: trace the extracted mesh")
        ->check(CLI::IsMember({"direct", "mesh"}));
    render->add_option("--compression", compression,
                       "EXR compression: zip (default, lossless), piz (lossless), dwaa (lossy), none")
        ->check(CLI::IsMember({"zip", "piz", "dwaa", "none"}));

    CLI::App* worm = app.add_subcommand("worm", "Write the crawling larva of a rig as an animated scene");
    std::string rigPath;
    bool wormQuiet = false;
    worm->add_option("RIG", rigPath, "Rig file (.yaml); default: the seed thesis's example");
    worm->add_option("-o,--output", output, "Output scene file (.yaml)")->required();
    worm->add_flag("-q,--quiet", wormQuiet, "No summary output");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "softvdb: error: %s\nRun 'softvdb --help' for usage.\n", e.what());
        return kUsage;
    }

    try {
        std::unique_ptr<tbb::global_control> threadLimit;
        if (options.threads > 0) {
            threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                                std::size_t(options.threads));
        }
        if (info->parsed()) return runInfo(options);
        if (worm->parsed()) return runWorm(rigPath, output, wormQuiet);
        softvdb::JobOptions jobOptions;
        if (vdb->parsed()) return runFrames(options, softvdb::JobKind::Vdb, output, jobOptions);
        if (mesh->parsed()) {
            jobOptions.mesh.adaptivity = adaptivity;
            return runFrames(options, softvdb::JobKind::Mesh, output, jobOptions);
        }
        if (render->parsed()) {
            softvdb::RenderOptions& r = jobOptions.render;
            r.surface = surfaceMode == "mesh" ? softvdb::SurfaceMode::Mesh : softvdb::SurfaceMode::Direct;
            r.samples = samples;
            r.resolution = parseResolution(resolution);
            jobOptions.exr.compression = *softvdb::exrCompressionFromName(compression);
            return runFrames(options, softvdb::JobKind::Render, output, jobOptions);
        }
    } catch (const softvdb::MemoryLimitError& e) {
        std::fprintf(stderr, "softvdb: error: %s; raise --voxel-size or --max-memory\n", e.what());
        return kFailure;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "softvdb: error: %s\n", e.what());
        return kFailure;
    }
    return kFailure;
}
