// softvdb: the command line. Parses arguments, builds jobs, reports progress
// and picks exit codes; every algorithm lives in lib/.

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
#include <cstring>
#include <filesystem>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

namespace {

enum ExitCode { kSuccess = 0, kFailure = 1, kUsage = 2 };

/// Options every command but worm and farm takes.
struct CommonOptions
{
    std::string scene;
    std::optional<int> frame;
    std::string frames; // "A-B"
    std::optional<double> voxelSize;
    std::optional<double> magic;
    int threads = 0;
    double maxMemoryGiB = 0.0;
    double maxRays = 0.0;
    std::optional<double> particleRadius;
    std::optional<double> supportRadius;
    std::string particleVolume;
    bool anisotropic = false;
    bool quiet = false;
    bool verbose = false;
    bool skipExisting = false;
};

/// What vdb, mesh and render take beyond the common options.
struct OutputOptions
{
    std::string output;
    std::string grids = "field,surface";
    bool half = false;
    double adaptivity = 0.0;
    bool fullField = false;
    std::optional<int> samples;
    std::string resolution;
    std::string surface = "auto";
    std::string compression = "zip";
    std::optional<std::string> passes;
    std::optional<std::string> shutter;
    std::optional<std::string> up;
    std::optional<std::string> velocityUnit;
};

struct FarmOptions
{
    std::string command;
    std::string scene;
    std::string output;
    std::string frames;
    softvdb::FarmSettings settings;
    bool wait = false;
    bool dryRun = false;
    std::vector<std::string> forwarded;
};

/// The whole command line: the parser and where it puts what it reads.
struct Cli
{
    CLI::App app{"softvdb: soft objects (metaballs) from scene files to OpenVDB grids, meshes and images"};
    CommonOptions common;
    OutputOptions out;
    FarmOptions farm;
    std::string rigPath;
    bool wormQuiet = false;
    CLI::App* info = nullptr;
    CLI::App* vdb = nullptr;
    CLI::App* mesh = nullptr;
    CLI::App* render = nullptr;
    CLI::App* worm = nullptr;
    CLI::App* farmCommand = nullptr;

    Cli();
    Cli(const Cli&) = delete;
    Cli& operator=(const Cli&) = delete;
};

/// A number as a person writes one: decimal digits with an optional sign,
/// point and exponent, or inf/nan (which the ranges then name). CLI11 reads
/// through strtod, which takes hex ("0x10") and an empty value as well.
std::string decimalError(const std::string& value)
{
    if (softvdb::isDecimalNumber(value)) return {};
    return "expected a decimal number, got '" + softvdb::escapeControl(value) + "'";
}

const CLI::Validator kDecimal([](std::string& value) { return decimalError(value); }, "");

/// A lower bound as a check with a message of our own (CLI11's prints its
/// range to 300 digits).
CLI::Validator between(double minimum, double maximum, const std::string& message)
{
    return CLI::Validator(
        [minimum, maximum, message](std::string& value) -> std::string {
            if (std::string bad = decimalError(value); !bad.empty()) return bad;
            try {
                std::size_t used = 0;
                const double v = std::stod(value, &used);
                if (used == value.size() && v >= minimum && v <= maximum) return {}; // NaN fails both
            } catch (const std::exception&) {}
            return message + ", got " + softvdb::escapeControl(value);
        },
        "");
}

CLI::Validator atLeast(double minimum, const std::string& message) { return between(minimum, INFINITY, message); }

/// An empty value where the option has no meaning for one: CLI11 keeps
/// the default, so `--resolution ""` rendered at the scene's size without a
/// word. `--passes ""` (no passes) is the one option for which "" says
/// something.
const CLI::Validator kNotEmpty(
    [](std::string& value) -> std::string {
        if (!value.empty()) return {};
        return "an empty value; give one, or leave the option out";
    },
    "");

void refuseEmptyValues(CLI::App& app)
{
    for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
        for (CLI::Option* option : command->get_options()) {
            if (option->get_type_size() == 0 || option->check_lname("passes")) continue; // a flag, or ""'s meaning
            option->check(kNotEmpty);
        }
    }
}

/// Every option that takes a number, in every command, read as decimal.
void requireDecimals(CLI::App& app)
{
    static const char* const kNumeric[] = {"--frame",        "--voxel-size",      "--magic",          "--threads",
                                           "--max-memory",   "--particle-radius", "--support-radius", "--adaptivity",
                                           "--samples",      "--max-rays",        "--chunk",          "--max-running",
                                           "--cpus-per-task"};
    for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
        for (const char* name : kNumeric) {
            if (CLI::Option* option = command->get_option_no_throw(name)) option->check(kDecimal);
        }
    }
}

void addCommonOptions(CLI::App& command, CommonOptions& options, bool writes)
{
    command
        .add_option("SCENE", options.scene,
                    "Scene file (.yaml, .json, a thesis .key file) or particle file (.ply, .vtk, .vdb points; #### for "
                    "a sequence)")
        ->required();
    command.add_option("--frame", options.frame, "Frame of an animated scene (default: every frame)");
    command.add_option("--frames", options.frames, "Inclusive frame range A-B of an animated scene");
    command.add_option("--voxel-size", options.voxelSize, "Voxel size h in world units (overrides the scene)");
    command.add_option("--magic", options.magic, "Iso value M of the surface (overrides the scene)");
    command.add_option("--threads", options.threads, "Worker threads (default: all cores)")
        ->check(atLeast(0.0, "must be 0 (all cores) or more"));
    command
        .add_option("--max-memory", options.maxMemoryGiB,
                    "Refuse scenes whose field needs more than this many GiB (default: 3/4 of RAM)")
        ->check(atLeast(1e-6, "must be at least 1e-06 GiB (a KiB)"));
    command
        .add_option("--particle-radius", options.particleRadius,
                    "Particle radius r in world units, for particle files without radii (splashsurf's -r)")
        ->check(between(1e-6, 1e9, "must be between 1e-06 and 1e+09 world units"));
    command
        .add_option("--support-radius", options.supportRadius,
                    "The particles' kernel support in radii (default 4: splashsurf's -l 2.0)")
        ->check(between(softvdb::kMinSupportRadii, softvdb::kMaxSupportRadii, "must be between 0.01 and 100 radii"));
    command
        .add_option("--particle-volume", options.particleVolume,
                    "density (default: V = m/rho from the neighbours, as splashsurf) or rest (V = (2r)^3)")
        ->check(CLI::IsMember({"density", "rest"}));
    command.add_flag("--anisotropic", options.anisotropic,
                     "Particles as Yu & Turk's anisotropic kernels: ellipsoids along their neighbours' spread "
                     "(flat surfaces, thin sheets; parameters in a scene's particles[].anisotropy)");
    command.add_flag("-q,--quiet", options.quiet, "No progress output");
    command.add_flag("-v,--verbose", options.verbose, "Print the time each stage takes (on stderr)");
    if (writes) {
        command.add_flag("--skip-existing", options.skipExisting,
                         "Skip frames whose output file exists (a finished frame: outputs appear only when whole)");
    }
}

/// The client's conventions (docs/clients.md): its up axis and velocity unit.
void addClientOptions(CLI::App& command, OutputOptions& out, bool velocities)
{
    command
        .add_option("--up", out.up,
                    "y or z: the world's +y written as +z, for z-up clients (overrides export.up; default y)")
        ->check(CLI::IsMember({"y", "z"}));
    if (velocities) {
        command
            .add_option("--velocity-unit", out.velocityUnit,
                        "second (world units per second, as OpenVDB and Houdini) or frame (per frame) (overrides "
                        "export.velocity_unit; default second)")
            ->check(CLI::IsMember({"second", "frame"}));
    }
}

Cli::Cli()
{
    app.set_version_flag("--version", std::string("softvdb ") + softvdb::kVersion);
    app.require_subcommand(1);

    info = app.add_subcommand("info", "Print the keys, bounds and voxel estimate of a scene");
    addCommonOptions(*info, common, false);

    vdb = app.add_subcommand("vdb", "Write the summed field and the surface level set as a .vdb file");
    addCommonOptions(*vdb, common, true);
    vdb->add_option("-o,--output", out.output, "Output .vdb file; #### receives the frame number")->required();
    vdb->add_option(
        "--grids", out.grids,
        "Grids to write, comma-separated: field (the full summed field), surface (the level set), "
        "density (a 0-1 fog of the inside), Cd (the key colours over the band), v (velocity, animated scenes); "
        "default field,surface");
    vdb->add_flag("--half", out.half, "Store the grids as 16-bit floats (half the size, about 3 digits)");
    addClientOptions(*vdb, out, true);

    mesh = app.add_subcommand("mesh", "Write the Magic surface as an .obj or .ply mesh");
    addCommonOptions(*mesh, common, true);
    mesh->add_option("-o,--output", out.output, "Output .obj or .ply file; #### receives the frame number")->required();
    mesh->add_option("--adaptivity", out.adaptivity, "Merge flat regions into larger polygons, 0 (off) to 1")
        ->check(between(0.0, 1.0, "must be between 0 and 1"));
    addClientOptions(*mesh, out, true);
    mesh->add_flag("--full-field", out.fullField,
                   "Mesh the full field (every key's whole box) instead of the band around the surface: the same "
                   "polygons at adaptivity 0, at the cost of the keys' volume; for comparisons");

    render = app.add_subcommand("render", "Ray-trace the Magic surface into an OpenEXR image");
    addCommonOptions(*render, common, true);
    render->add_option("-o,--output", out.output, "Output .exr file; #### receives the frame number")->required();
    render->add_option("--samples", out.samples, "Stratified samples per pixel (overrides the scene)")
        ->check(between(1, softvdb::kMaxSamples, fmt::format("must be between 1 and {}", softvdb::kMaxSamples)));
    render->add_option("--resolution", out.resolution, "Image size WIDTHxHEIGHT (overrides the scene's camera)");
    render
        ->add_option(
            "--surface", out.surface,
            "auto (default): exact where its rays cost less than a mesh of the surface (a particle "
            "frame, a small preview), else guided; guided: the mesh finds each hit and the exact field settles "
            "it; exact: march the exact field along every ray (direct is its old name); mesh: trace "
            "the extracted mesh")
        ->check(CLI::IsMember({"auto", "guided", "exact", "direct", "mesh"}));
    render
        ->add_option("--compression", out.compression,
                     "EXR compression: zip (default, lossless), piz (lossless), dwaa (lossy; refused with P, motion "
                     "and cryptomatte), none")
        ->check(CLI::IsMember({"zip", "piz", "dwaa", "none"}));
    render->add_option(
        "--shutter", out.shutter,
        "Motion blur: OPEN,CLOSE in frames relative to the frame, e.g. -0.25,0.25 (overrides render.shutter)");
    render
        ->add_option("--max-rays", common.maxRays,
                     fmt::format("Refuse a frame that would trace more rays than this (default {:.0e}; info prints "
                                 "the estimate)",
                                 softvdb::kDefaultMaxRays))
        ->check(atLeast(1.0, "must be at least 1 ray"));
    render->add_option("--passes", out.passes,
                       "EXR passes, comma-separated (overrides render.passes; \"\" for none): "
                           + softvdb::renderPassNames());
    addClientOptions(*render, out, false);

    worm = app.add_subcommand("worm", "Write the crawling larva of a rig as an animated scene");
    worm->add_option("RIG", rigPath, "Rig file (.yaml); default: the seed thesis's example");
    worm->add_option("-o,--output", out.output, "Output scene file (.yaml)")->required();
    worm->add_flag("-q,--quiet", wormQuiet, "No summary output");

    farmCommand = app.add_subcommand(
        "farm", "Render, mesh or export the frames of a scene as a Slurm job array (options after -- go to COMMAND)");
    farmCommand->add_option("COMMAND", farm.command, "render, mesh or vdb")
        ->required()
        ->check(CLI::IsMember({"render", "mesh", "vdb"}));
    farmCommand->add_option("SCENE", farm.scene, "Scene file")->required();
    farmCommand->add_option("OPTIONS", farm.forwarded, "Options for COMMAND, after --");
    farmCommand->add_option("-o,--output", farm.output, "Output file pattern with #### for the frame number")
        ->required();
    farmCommand->add_option("--frames", farm.frames, "Inclusive frame range A-B (default: every frame)");
    farmCommand->add_option("--chunk", farm.settings.chunk, "Consecutive frames per array task (default 1)")
        ->check(between(1, 1000000, "must be between 1 and 1000000"));
    farmCommand
        ->add_option("--max-running", farm.settings.maxRunning, "Array tasks running at once (default: no limit)")
        ->check(between(0, 1000000, "must be between 0 (no limit) and 1000000"));
    farmCommand
        ->add_option("--cpus-per-task", farm.settings.cpusPerTask,
                     "CPUs Slurm gives each task, and its --threads (default 1)")
        ->check(between(1, 4096, "must be between 1 and 4096"));
    farmCommand->add_option("--partition", farm.settings.partition, "Slurm partition (default: the cluster's)");
    farmCommand->add_option("--time-limit", farm.settings.timeLimit,
                            "Time limit per task in Slurm's format, e.g. 30 or 2:00:00 (default: the partition's)");
    farmCommand->add_option("--log-dir", farm.settings.logDir,
                            "Folder for the batch script, task logs and status files (default: the output's folder)");
    farmCommand->add_option("--executable", farm.settings.executable,
                            "softvdb as the nodes see it (default: this program's absolute path)");
    farmCommand->add_flag("--wait", farm.wait, "Block until the array ends; exit 1 naming any failed chunks");
    farmCommand->add_flag("--dry-run", farm.dryRun, "Print the batch script; submit nothing");
    requireDecimals(app);
    refuseEmptyValues(app);
}

std::optional<std::pair<int, int>> parseRange(const std::string& text)
{
    if (text.empty()) return std::nullopt;
    const std::size_t dash = text.find('-');
    try {
        if (dash == std::string::npos) {
            std::size_t used = 0;
            const int n = std::stoi(text, &used);
            if (used == text.size()) return std::make_pair(n, n); // not "1e3", "2.9" or "1,5"
        } else {
            std::size_t usedA = 0, usedB = 0;
            const int a = std::stoi(text.substr(0, dash), &usedA);
            const int b = std::stoi(text.substr(dash + 1), &usedB);
            if (usedA == dash && usedB == text.size() - dash - 1) return std::make_pair(a, b);
        }
    } catch (const std::exception&) {}
    throw softvdb::InputError("--frames: expected A-B (e.g. 1-24) or one frame number, got '" + text + "'");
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
            // Sizes out of range are applyOverrides's to refuse, with the range.
            if (usedW == x && usedH == text.size() - x - 1) return std::make_pair(w, h);
        }
    } catch (const std::exception&) {}
    throw softvdb::InputError("--resolution: expected WIDTHxHEIGHT (e.g. 1280x720), got '" + text + "'");
}

/// Reads the scene and applies the overrides of the command line.
/// The scene as its file says (a scene file, or particle files), its
/// reader's warnings printed.
std::shared_ptr<const softvdb::Scene> loadScene(const CommonOptions& options)
{
    softvdb::ParticleOverrides particles;
    particles.radius = options.particleRadius;
    particles.supportRadii = options.supportRadius;
    if (options.particleVolume == "density") particles.volume = softvdb::ParticleVolume::Density;
    if (options.particleVolume == "rest") particles.volume = softvdb::ParticleVolume::Rest;
    particles.anisotropic = options.anisotropic;
    auto scene = std::make_shared<const softvdb::Scene>(
        softvdb::openScene(options.scene, particles, options.maxMemoryGiB * double(1ull << 30)));
    for (const std::string& warning : scene->warnings) {
        std::fprintf(stderr, "softvdb: warning: %s\n", softvdb::escapeControl(warning).c_str());
    }
    return scene;
}

/// Prints the warnings `overridden` has beyond those of `loaded`: what the
/// overrides raised.
void printOverrideWarnings(const softvdb::Scene& loaded, const softvdb::Scene& overridden)
{
    for (std::size_t i = loaded.warnings.size(); i < overridden.warnings.size(); ++i) {
        std::fprintf(stderr, "softvdb: warning: %s\n", softvdb::escapeControl(overridden.warnings[i]).c_str());
    }
}

/// What the options override of the scene: magic and h for every command,
/// the render settings for render.
softvdb::SceneOverrides overridesOf(softvdb::JobKind kind, const CommonOptions& common, const OutputOptions& out)
{
    softvdb::SceneOverrides o;
    o.magic = common.magic;
    o.voxelSize = common.voxelSize;
    if (out.up) o.up = softvdb::upAxisFromName(*out.up);
    if (out.velocityUnit) o.velocityUnit = softvdb::velocityUnitFromName(*out.velocityUnit);
    if (kind != softvdb::JobKind::Render) return o;
    o.samples = out.samples;
    o.resolution = parseResolution(out.resolution);
    if (out.passes) o.passes = softvdb::parseRenderPassList(*out.passes);
    if (out.shutter) o.shutter = softvdb::parseShutter(*out.shutter);
    return o;
}

std::vector<int> framesToRun(const softvdb::Scene& scene, const CommonOptions& options)
{
    return softvdb::selectFrames(scene, options.frame, parseRange(options.frames));
}

/// A one-line progress bar on stderr, drawn only on a terminal.
class ProgressLine
{
public:
    ProgressLine(bool enabled, bool timing)
        : mEnabled(enabled && ::isatty(STDERR_FILENO))
        , mTiming(timing)
        , mStart(Clock::now())
    {}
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

/// "a x b x c", or one number where the three are equal (a sphere's radius).
std::string sizeText(const softvdb::Vec3d& v)
{
    if (v[0] == v[1] && v[1] == v[2]) return fmt::format("{:.4g}", v[0]);
    return fmt::format("{:.4g} x {:.4g} x {:.4g}", v[0], v[1], v[2]);
}

/// A key's reach (where its field ends) beside its lone surface's size,
/// which is what one sees: they differ by the kernel, the weight and magic.
void printKeySize(std::string& report, const softvdb::KeySize& k, double magic)
{
    const std::string name = k.id.empty() ? "" : fmt::format(" '{}'", softvdb::escapeControl(k.id));
    const std::string surface = k.loneSurface
        ? fmt::format("lone surface {} at magic {}", sizeText(*k.loneSurface), magic)
        : std::string(k.sign < 0.0 ? "negative: no surface of its own" : "never exceeds the magic alone");
    fmt::format_to(std::back_inserter(report), "key {:<7} {}{}: reach {}, {}\n", k.index,
                   softvdb::shapeTraits(k.shape).name, name, sizeText(k.reach), surface);
}

int runInfo(const CommonOptions& options)
{
    const std::shared_ptr<const softvdb::Scene> loaded = loadScene(options);
    softvdb::SceneOverrides overrides;
    overrides.magic = options.magic;
    overrides.voxelSize = options.voxelSize;
    const softvdb::Scene scene = softvdb::applyOverrides(*loaded, overrides);
    printOverrideWarnings(*loaded, scene);
    // Printed whole at the end: a frame that fails (a bad particle file)
    // leaves the error line alone, not half a report above it.
    std::string report;
    fmt::format_to(std::back_inserter(report), "scene       {}\n", scene.source);
    fmt::format_to(std::back_inserter(report), "magic       {}\n", scene.magic);
    fmt::format_to(std::back_inserter(report), "voxel size  {:.7g}\n", scene.voxelSize);
    if (scene.animated()) {
        fmt::format_to(std::back_inserter(report), "frames      {} (from {} to {}, {} per second)\n",
                       scene.frames.size(), scene.frames.front().number, scene.frames.back().number, scene.frameRate);
    }
    for (int frame : framesToRun(scene, options)) {
        // A frame of particles reads its files now.
        const std::optional<softvdb::Scene> resolved = softvdb::hasParticles(scene)
            ? std::optional<softvdb::Scene>(softvdb::withParticles(scene, frame))
            : std::nullopt;
        const softvdb::Scene& frameScene = resolved ? *resolved : scene;
        const softvdb::SceneSummary s = softvdb::summarizeFrame(frameScene, frame);
        if (scene.animated()) fmt::format_to(std::back_inserter(report), "frame {}\n", frame);
        std::string byShape;
        for (const softvdb::ShapeTraits& shape : softvdb::shapeTable()) {
            byShape += fmt::format("{}{} {}", byShape.empty() ? "" : ", ", s.shapeCounts[std::size_t(shape.shape)],
                                   shape.name);
        }
        fmt::format_to(std::back_inserter(report), "keys        {} ({}; {} negative)\n", s.keyCount, byShape,
                       s.negativeKeys);
        if (s.keyCount > 0) {
            fmt::format_to(std::back_inserter(report),
                           "bounds      [{:.4g}, {:.4g}, {:.4g}] to [{:.4g}, {:.4g}, {:.4g}]\n", s.bounds.min()[0],
                           s.bounds.min()[1], s.bounds.min()[2], s.bounds.max()[0], s.bounds.max()[1],
                           s.bounds.max()[2]);
        }
        for (const softvdb::KeySize& k : s.keys) printKeySize(report, k, scene.magic);
        if (s.keyCount > s.keys.size())
            fmt::format_to(std::back_inserter(report), "            … and {} more keys\n", s.keyCount - s.keys.size());
        fmt::format_to(std::back_inserter(report), "voxels      {:.0f} key-voxel evaluations (largest key: {:.0f})\n",
                       s.estimate.keyVoxels, s.estimate.largestKeyVoxels);
        if (s.band.counted) {
            fmt::format_to(std::back_inserter(report),
                           "band        {} surface leaves, at most {} leaves rasterised with their neighbours, {} "
                           "interior cells\n",
                           s.band.surfaceLeaves, s.band.bandLeaves, s.band.interiorCells);
        } else {
            fmt::format_to(std::back_inserter(report),
                           "band        not counted: its surface cells alone pass the memory limit (--max-memory)\n");
        }
        fmt::format_to(std::back_inserter(report),
                       "memory      at most {:.3g} MiB for the full field (vdb's field grid), {:.3g} MiB for a mesh, "
                       "{:.3g} MiB for the surface level set\n",
                       s.estimate.fieldBytes / double(1 << 20), s.band.meshBytes / double(1 << 20),
                       s.band.levelSetBytes / double(1 << 20));
        // Keys float coordinates cannot place at this voxel size: every
        // command but info refuses them, and info says so.
        try {
            softvdb::checkFloatPrecision(frameScene.keysOfFrame(frame), frameScene.voxelSize, "a mesh, vdb or render",
                                         frameScene.source);
        } catch (const softvdb::InputError& e) {
            fmt::format_to(std::back_inserter(report), "precision   refused: {}\n", softvdb::escapeControl(e.what()));
        }
        // The render as the scene asks for it; info refuses nothing for its rays.
        softvdb::RunSettings unlimited;
        unlimited.maxMemoryBytes = options.maxMemoryGiB * double(1ull << 30);
        unlimited.maxRays = INFINITY;
        try {
            const softvdb::RenderPlan plan = softvdb::planRender(frameScene, frame, unlimited);
            fmt::format_to(std::back_inserter(report),
                           "rays        at most {:.3g} for a render ({}x{}, {} per pixel, {} a shading point), the "
                           "limit is {:.3g} (--max-rays)\n",
                           plan.rays, plan.camera.width(), plan.camera.height(),
                           softvdb::plural(std::size_t(plan.samplesPerPixel()), "sample"),
                           softvdb::plural(std::size_t(softvdb::raysPerShadingPoint(plan.lights, plan.shading)), "ray"),
                           softvdb::kDefaultMaxRays);
        } catch (const softvdb::InputError& e) {
            fmt::format_to(std::back_inserter(report), "rays        a render would be refused: {}\n",
                           softvdb::escapeControl(e.what()));
        }
    }
    fmt::print("{}", report);
    return kSuccess;
}

/// The job options of a frame command from its command-line options.
softvdb::JobOptions jobOptionsOf(softvdb::JobKind kind, const CommonOptions& common, const OutputOptions& out)
{
    softvdb::JobOptions options;
    options.overrides = overridesOf(kind, common, out);
    switch (kind) {
    case softvdb::JobKind::Vdb: {
        options.vdb.field = options.vdb.surface = options.vdb.density = options.vdb.color = options.vdb.velocity =
            false;
        std::size_t start = 0;
        std::vector<std::string> seen;
        while (start <= out.grids.size()) {
            const std::size_t comma = std::min(out.grids.find(',', start), out.grids.size());
            const std::string name = out.grids.substr(start, comma - start);
            if (std::find(seen.begin(), seen.end(), name) != seen.end())
                throw softvdb::InputError("--grids: '" + name + "' is given twice");
            seen.push_back(name);
            if (name == "field")
                options.vdb.field = true;
            else if (name == "surface")
                options.vdb.surface = true;
            else if (name == "density")
                options.vdb.density = true;
            else if (name == "Cd")
                options.vdb.color = true;
            else if (name == "v")
                options.vdb.velocity = true;
            else
                throw softvdb::InputError("--grids: unknown grid '" + name
                                          + "' (expected field, surface, density, Cd or v, comma-separated)");
            start = comma + 1;
        }
        options.vdb.half = out.half;
        break;
    }
    case softvdb::JobKind::Mesh:
        options.mesh.adaptivity = out.adaptivity;
        options.mesh.fullField = out.fullField;
        break;
    case softvdb::JobKind::Render:
        options.render.surface = softvdb::parseSurfaceMode(out.surface);
        options.exr.compression = *softvdb::exrCompressionFromName(out.compression);
        break;
    }
    return options;
}

/// Runs the jobs of a frame command over every selected frame, printing a
/// line per file; without a terminal on stderr (a farm log), also a line per
/// frame with its time.
int runFrames(const CommonOptions& options, softvdb::JobKind kind, const OutputOptions& out)
{
    softvdb::checkOutputName(kind, out.output);
    const softvdb::JobOptions jobOptions = jobOptionsOf(kind, options, out);
    const std::shared_ptr<const softvdb::Scene> scene = loadScene(options);
    const std::vector<softvdb::FrameJob> jobs =
        softvdb::planJobs(scene, kind, framesToRun(*scene, options), out.output, jobOptions);
    if (!jobs.empty()) printOverrideWarnings(*scene, *jobs.front().scene);
    ProgressLine progress(!options.quiet, options.verbose);
    const bool logFrames = !options.quiet && !::isatty(STDERR_FILENO);
    softvdb::RunSettings run;
    run.maxMemoryBytes = options.maxMemoryGiB * double(1ull << 30);
    run.maxRays = options.maxRays;
    run.progress = [&progress](const std::string& stage, double fraction) { progress.update(stage, fraction); };
    softvdb::SequenceSettings sequence;
    sequence.skipExisting = options.skipExisting;
    softvdb::SequenceEvents events;
    events.started = [&](std::size_t index, std::size_t count, const softvdb::FrameJob& job) {
        progress.setFrame(index, count, job.frame);
    };
    events.finished = [&](const softvdb::FrameJob& job, const softvdb::JobResult& result, double seconds) {
        progress.endStage();
        progress.finish();
        if (options.quiet) return;
        fmt::print("wrote {}: {}\n", softvdb::escapeControl(result.output), result.summary());
        std::fflush(stdout);
        if (logFrames) {
            std::fprintf(stderr, "softvdb: frame %d: %.3f s: %s\n", job.frame, seconds,
                         softvdb::escapeControl(job.output).c_str());
        }
    };
    events.skipped = [&](const softvdb::FrameJob& job) {
        if (options.quiet) return;
        fmt::print("skipped {} (exists)\n", job.output);
        std::fflush(stdout);
    };
    events.redoing = [&](const softvdb::FrameJob& job) {
        if (options.quiet) return;
        fmt::print("redoing {} (incomplete)\n", job.output);
        std::fflush(stdout);
    };
    softvdb::runSequence(jobs, run, sequence, events);
    return kSuccess;
}

int runWorm(const std::string& rigPath, const std::string& output, bool quiet)
{
    const std::string extension = softvdb::lowerExtension(output);
    if (extension != ".yaml" && extension != ".yml") {
        throw softvdb::InputError("worm writes a YAML scene: name the output .yaml (got '" + output + "')");
    }
    std::error_code ec;
    if (!rigPath.empty() && std::filesystem::equivalent(rigPath, output, ec)) {
        throw softvdb::InputError("the output " + output + " is the rig itself; choose another name");
    }
    const softvdb::WormRig rig = rigPath.empty() ? softvdb::WormRig() : softvdb::readWormRig(rigPath);
    const softvdb::WormModel model(rig);
    const softvdb::Scene scene = softvdb::crawlScene(model);
    softvdb::writeScene(output, scene, softvdb::crawlDescription(model));
    if (!quiet) {
        fmt::print("wrote {}: {} segments, {} steps of {:g} in {:g} s, {} frames at {:g} per second\n",
                   softvdb::escapeControl(output), model.segmentCount(), rig.steps, rig.stepLength, rig.stepTime,
                   scene.frames.size(), rig.frameRate);
        fmt::print(
            "rest body length {:.4g} (maximum step {:.4g}); segments compress by at most {:.0f}% of their length\n",
            model.restBodyLength(), model.maxStep(), 100.0 * model.largestCompressionRatio());
    }
    return kSuccess;
}

/// CLI11's message in our words where it has its own: "Could not convert:
/// --threads = 99999999999" names the option and the value it could not read.
std::string usageMessage(const CLI::ParseError& e)
{
    const std::string what = e.what();
    const std::string prefix = "Could not convert: ";
    const std::size_t equals = what.find(" = ");
    if (what.rfind(prefix, 0) == 0 && equals != std::string::npos) {
        return what.substr(prefix.size(), equals - prefix.size()) + ": cannot read '" + what.substr(equals + 3)
            + "' as a value of this option (a number out of range, or not a number)";
    }
    return what;
}

/// The options after `--` as COMMAND would read them: parsed by a parser of
/// its own, so a typo is refused before anything is submitted.
void checkForwardedOptions(const FarmOptions& farm)
{
    static const char* const kSetByFarm[] = {"--frames", "--frame", "-o", "--output", "--threads", "--skip-existing"};
    for (const std::string& option : farm.forwarded) {
        // --name=value, and -oVALUE (a short option with its value joined).
        const std::string name = option.rfind("--", 0) == 0 ? option.substr(0, option.find('='))
            : option.rfind("-", 0) == 0                     ? option.substr(0, 2)
                                                            : option;
        for (const char* reserved : kSetByFarm) {
            if (name == reserved) {
                throw softvdb::InputError("farm: " + name
                                          + " is set by farm itself (--frames, -o, --cpus-per-task); "
                                            "leave it out of the options after --");
            }
        }
    }
    Cli probe;
    std::vector<std::string> args{farm.command, farm.scene, "-o", farm.output};
    args.insert(args.end(), farm.forwarded.begin(), farm.forwarded.end());
    std::reverse(args.begin(), args.end()); // CLI11 takes the arguments last first
    try {
        probe.app.parse(args);
    } catch (const CLI::CallForHelp&) {
        throw softvdb::InputError("farm: --help after -- would print " + farm.command
                                  + "'s help in every task; run 'softvdb " + farm.command + " --help' instead");
    } catch (const CLI::CallForAllHelp&) {
        throw softvdb::InputError("farm: --help-all after -- would print help in every task; leave it out");
    } catch (const CLI::CallForVersion&) {
        throw softvdb::InputError("farm: --version after -- would print the version in every task; leave it out");
    } catch (const CLI::ParseError& e) {
        throw softvdb::InputError(std::string("farm: the options after -- are not valid for '") + farm.command
                                  + "': " + usageMessage(e));
    }
}

/// A list of frame ranges, sorted and joined where they touch: "1-10, 14".
std::string rangeList(std::vector<std::pair<int, int>> ranges)
{
    std::sort(ranges.begin(), ranges.end());
    std::vector<std::pair<int, int>> merged;
    for (const auto& r : ranges) {
        if (!merged.empty() && r.first <= merged.back().second + 1)
            merged.back().second = std::max(merged.back().second, r.second);
        else
            merged.push_back(r);
    }
    std::string out;
    for (const auto& [a, b] : merged)
        out += (out.empty() ? "" : ", ") + (a == b ? std::to_string(a) : fmt::format("{}-{}", a, b));
    return out;
}

int runFarm(const FarmOptions& farm)
{
    const softvdb::JobKind kind = *softvdb::jobKindFromName(farm.command);
    softvdb::checkOutputName(kind, farm.output);
    checkForwardedOptions(farm);

    // Validate as the tasks will run: the scene parses with the forwarded
    // overrides, the frames exist, several frames have a #### to go to, and
    // each frame passes the checks its job makes before any work.
    Cli probe;
    std::vector<std::string> args{farm.command, farm.scene, "-o", farm.output};
    args.insert(args.end(), farm.forwarded.begin(), farm.forwarded.end());
    std::reverse(args.begin(), args.end());
    probe.app.parse(args);
    const std::shared_ptr<const softvdb::Scene> scene = loadScene(probe.common);
    const std::vector<int> frames = softvdb::selectFrames(*scene, std::nullopt, parseRange(farm.frames));
    softvdb::RunSettings run;
    run.maxMemoryBytes = probe.common.maxMemoryGiB * double(1ull << 30);
    run.maxRays = probe.common.maxRays;
    const std::vector<softvdb::FrameJob> jobs =
        softvdb::planJobs(scene, kind, frames, farm.output, jobOptionsOf(kind, probe.common, probe.out));
    // Said once here, before hundreds of tasks repeat it into their logs.
    if (!jobs.empty()) printOverrideWarnings(*scene, *jobs.front().scene);
    for (const softvdb::FrameJob& job : jobs) softvdb::checkJob(job, run);
    softvdb::checkFarmTargets(farm.output, farm.settings.executable);

    softvdb::FarmRequest request;
    request.kind = kind;
    request.scenePath = farm.scene;
    request.outputPattern = farm.output;
    request.frames = frames;
    request.animated = scene->animated();
    request.forwardedOptions = farm.forwarded;
    const bool submitting = !farm.dryRun && softvdb::slurmAvailable();
    softvdb::BusyFrames busy;
    if (submitting) busy = softvdb::findBusyFrames(kind, farm.output);
    request.busyRanges = busy.ranges;
    softvdb::FarmPlan plan = softvdb::planFarm(request, farm.settings);
    if (!busy.jobs.empty()) {
        fmt::print("frames {} of {} are being rendered by job {} (pending or running); left to {}\n",
                   rangeList(busy.ranges), farm.output, fmt::join(busy.jobs, ", "),
                   busy.jobs.size() == 1 ? "it" : "them");
    }
    if (plan.pending.empty()) {
        if (busy.jobs.empty())
            fmt::print("nothing to do: all {} outputs of {} exist\n", frames.size(), farm.output);
        else
            fmt::print("nothing to submit: every other output of {} exists\n", farm.output);
        return kSuccess;
    }
    if (farm.dryRun) {
        fmt::print("{}", plan.script);
        return kSuccess;
    }
    if (!submitting) {
        throw softvdb::InputError("sbatch is not installed here (Debian: apt-get install slurm-wlm munge); "
                                  "--dry-run prints the batch script without submitting it");
    }
    const std::string job = softvdb::submitFarm(plan);
    std::size_t missing = 0;
    for (std::size_t i : plan.pending) missing += plan.chunks[i].missing;
    fmt::print("submitted job {}: {} for {} of {}; script and logs in {}\n", job,
               softvdb::plural(plan.pending.size(), "array task"), softvdb::plural(missing, "missing frame"),
               frames.size(), plan.submissionDir);
    std::fflush(stdout);
    if (!farm.wait) return kSuccess;

    softvdb::FarmWaitEvents events;
    events.progress = [&](std::size_t finished, std::size_t running, std::size_t pending, const std::string& reasons) {
        std::fprintf(stderr, "softvdb: job %s: %zu of %zu tasks finished, %zu running, %zu pending%s\n", job.c_str(),
                     finished, plan.pending.size(), running, pending,
                     pending > 0 && !reasons.empty() ? (" (" + reasons + ")").c_str() : "");
    };
    events.retrying = [&](const std::string& what) {
        std::fprintf(stderr, "softvdb: job %s: %s\n", job.c_str(), softvdb::escapeControl(what).c_str());
    };
    const softvdb::FarmOutcome outcome = softvdb::waitForFarm(plan, job, events);
    if (outcome.failures.empty()) {
        fmt::print("job {} finished: {}, all {} frames of {} written and whole\n", job,
                   softvdb::plural(outcome.tasks, "task"), missing, farm.output);
        return kSuccess;
    }
    std::string list;
    for (const softvdb::FarmTaskFailure& f : outcome.failures) {
        list += fmt::format("{}frames {}-{} ({}, log {})", list.empty() ? "" : "; ", f.firstFrame, f.lastFrame,
                            f.reason, f.log);
    }
    throw softvdb::InputError(fmt::format("job {}: {} of {} failed: {}; run the same command again to redo "
                                          "only the missing frames",
                                          job, outcome.failures.size(), softvdb::plural(outcome.tasks, "chunk"), list));
}

/// A signal that ends a long render must not leave temporary files.
extern "C" void onTerminate(int signal)
{
    softvdb::removeTemporaryFiles();
    // Written whole from constants: a handler may not format.
    const char* message = "\nsoftvdb: stopped by a signal\n";
    if (signal == SIGQUIT) message = "\nsoftvdb: quit (SIGQUIT)\n";
    if (signal == SIGPIPE) message = "\nsoftvdb: stopped: its output pipe closed (SIGPIPE)\n";
    if (signal == SIGALRM || signal == SIGVTALRM || signal == SIGPROF)
        message = "\nsoftvdb: stopped by a timer's signal (SIGALRM, SIGVTALRM or SIGPROF)\n";
    if (signal == SIGINT) message = "\nsoftvdb: interrupted (Ctrl-C)\n";
    if (signal == SIGTERM) message = "\nsoftvdb: terminated (SIGTERM)\n";
    if (signal == SIGHUP) message = "\nsoftvdb: hung up (SIGHUP: the terminal or session closed)\n";
    if (signal == SIGXCPU) message = "\nsoftvdb: stopped at the CPU time limit (SIGXCPU)\n";
    if (signal == SIGUSR1 || signal == SIGUSR2)
        message = "\nsoftvdb: stopped by a signal (SIGUSR1/2: Slurm's --signal)\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, std::strlen(message));
    ::_exit(128 + signal);
}

} // namespace

int main(int argc, char** argv)
{
    // Every signal that ends a run by default and may come from outside:
    // Ctrl-C and kill, a closed ssh session (HUP), Ctrl-\ (QUIT), Slurm's
    // --signal (USR1/USR2), the CPU time limit (XCPU), a closed pipe on
    // stdout (PIPE), timers, I/O and power signals, and the real-time ones
    // (each ends the process by default, and would leave a temporary).
    for (const int signal : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGXCPU, SIGPIPE, SIGALRM, SIGVTALRM,
                             SIGPROF, SIGIO, SIGPWR}) {
        std::signal(signal, onTerminate);
    }
    for (int signal = SIGRTMIN; signal <= SIGRTMAX; ++signal) std::signal(signal, onTerminate);
    // Past the file-size limit (ulimit -f) a write then fails with EFBIG,
    // and the error names the file: "File too large", not a bare stop.
    std::signal(SIGXFSZ, SIG_IGN);

    Cli cli;
    // A first word that is no subcommand is most often a typo of one.
    if (argc > 1 && argv[1][0] != '-') {
        std::vector<std::string> names;
        for (const CLI::App* sub : cli.app.get_subcommands({})) names.push_back(sub->get_name());
        if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
            const std::string guess = softvdb::closestName(argv[1], names);
            std::fprintf(stderr, "softvdb: error: unknown command '%s'%s\nRun 'softvdb --help' for usage.\n",
                         softvdb::escapeControl(argv[1]).c_str(),
                         guess.empty() ? "" : (" (did you mean " + guess + "?)").c_str());
            return kUsage;
        }
    }
    // `--passes=` (nothing after the =) is the option with an empty value,
    // as `--passes ""` is; CLI11 would take the next argument for it.
    std::vector<std::string> args;
    for (int i = argc - 1; i >= 1; --i) {
        const std::string word = argv[i];
        if (word.size() > 3 && word.rfind("--", 0) == 0 && word.back() == '=' && word.find('=') == word.size() - 1) {
            args.push_back("");
            args.push_back(word.substr(0, word.size() - 1));
        } else {
            args.push_back(word);
        }
    }
    try {
        cli.app.parse(args); // last first, as CLI11 takes a vector
    } catch (const CLI::CallForHelp& e) {
        return cli.app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return cli.app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return cli.app.exit(e);
    } catch (const CLI::ExtrasError& e) {
        // Name the unknown option and the one it was probably meant to be.
        std::string unknown, guess;
        for (const CLI::App* sub : cli.app.get_subcommands()) {
            std::vector<std::string> options;
            for (const CLI::Option* option : sub->get_options()) {
                for (const std::string& name : option->get_lnames()) options.push_back("--" + name);
            }
            for (int i = 2; i < argc; ++i) {
                const std::string word = argv[i];
                if (word.size() < 2 || word[0] != '-' || word == "--") continue;
                const std::string name = word.substr(0, word.find('='));
                if (std::find(options.begin(), options.end(), name) != options.end()) continue;
                bool known = false;
                for (const CLI::Option* option : sub->get_options()) known = known || option->check_name(name);
                if (known) continue;
                unknown = name;
                guess = softvdb::closestName(name, options);
                break;
            }
        }
        if (!unknown.empty()) {
            std::fprintf(stderr, "softvdb: error: unknown option '%s'%s\nRun 'softvdb --help' for usage.\n",
                         softvdb::escapeControl(unknown).c_str(),
                         guess.empty() ? "" : (" (did you mean " + guess + "?)").c_str());
        } else {
            std::fprintf(stderr, "softvdb: error: %s\nRun 'softvdb --help' for usage.\n",
                         softvdb::escapeControl(usageMessage(e)).c_str());
        }
        return kUsage;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "softvdb: error: %s\nRun 'softvdb --help' for usage.\n",
                     softvdb::escapeControl(usageMessage(e)).c_str());
        return kUsage;
    }

    try {
        std::unique_ptr<tbb::global_control> threadLimit;
        if (cli.common.threads > 0) {
            threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                                std::size_t(cli.common.threads));
        }
        // A bad SOFTVDB_SIMD is refused before any work, not mid-frame.
        softvdb::simdPath();
        if (cli.info->parsed()) return runInfo(cli.common);
        if (cli.worm->parsed()) return runWorm(cli.rigPath, cli.out.output, cli.wormQuiet);
        if (cli.farmCommand->parsed()) return runFarm(cli.farm);
        if (cli.vdb->parsed()) return runFrames(cli.common, softvdb::JobKind::Vdb, cli.out);
        if (cli.mesh->parsed()) return runFrames(cli.common, softvdb::JobKind::Mesh, cli.out);
        if (cli.render->parsed()) return runFrames(cli.common, softvdb::JobKind::Render, cli.out);
    } catch (const softvdb::MemoryLimitError& e) {
        std::fprintf(stderr, "softvdb: error: %s; %s\n", softvdb::escapeControl(e.what()).c_str(), e.hint().c_str());
        return kFailure;
    } catch (const softvdb::Error& e) {
        std::fprintf(stderr, "softvdb: error: %s\n", softvdb::escapeControl(e.what()).c_str());
        return kFailure;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr,
                     "softvdb: error: ran out of memory; raise --voxel-size, lower the resolution or the "
                     "samples, or set --max-memory to what this machine can give\n");
        return kFailure;
    } catch (const std::exception& e) {
        // The library reports what a user can act on as softvdb::Error; this
        // is a fault of ours, named but not in the standard library's words.
        std::fprintf(stderr, "softvdb: error: internal error (%s); please report it with the scene\n",
                     typeid(e).name());
        return kFailure;
    }
    return kFailure;
}
