// The memory estimates against what the command line really uses: each run
// in a process of its own (posix_spawn), its peak resident set read back
// with wait4, less a baseline run of `info` on the same scene (the libraries,
// the scene, the surface cells). The estimates, for the full field, a mesh
// and the level set, must lie within 2× of that.

#include <softvdb/grid/BandField.h>
#include <softvdb/pipeline/Summary.h>
#include <softvdb/scene/SceneReader.h>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

extern char** environ;

using namespace softvdb;

namespace {

/// Peak resident set of one run of the CLI, in bytes.
double peakBytes(std::vector<std::string> args)
{
    args.insert(args.begin(), SOFTVDB_CLI);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t quiet;
    posix_spawn_file_actions_init(&quiet);
    posix_spawn_file_actions_addopen(&quiet, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, argv[0], &quiet, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&quiet);
    int status = 0;
    rusage usage{};
    EXPECT_EQ(wait4(pid, &status, 0, &usage), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << args[1] << " " << args[2];
    return double(usage.ru_maxrss) * 1024.0;
}

struct Case
{
    std::string scene;
    double voxelSize;
};

} // namespace

TEST(MemoryEstimate, WithinTwiceTheMeasuredPeak)
{
    const std::string out = (std::filesystem::temp_directory_path() / "softvdb_memory_estimate").string();
    // Cases of tens of MiB and more: below that, the baseline's own noise
    // (thread arenas, the allocator's pools) is as large as the work.
    for (const Case& c : {Case{"large.yaml", 0.25}, Case{"large.yaml", 0.125}, Case{"superellipsoid.yaml", 0.05}}) {
        const std::string path = std::string(SOFTVDB_SCENES_DIR) + "/" + c.scene;
        Scene scene = readScene(path);
        scene.voxelSize = c.voxelSize;
        const SceneSummary summary = summarizeFrame(scene, 0);
        const std::string h = std::to_string(c.voxelSize);
        const double base = peakBytes({"info", path, "--voxel-size", h});
        const double mesh = peakBytes({"mesh", path, "--voxel-size", h, "-q", "-o", out + ".ply"}) - base;
        const double levelSet =
            peakBytes({"vdb", path, "--voxel-size", h, "--grids", "surface", "-q", "-o", out + ".vdb"}) - base;
        const double field =
            peakBytes({"vdb", path, "--voxel-size", h, "--grids", "field", "-q", "-o", out + ".vdb"}) - base;
        const double attributes =
            peakBytes({"vdb", path, "--voxel-size", h, "--grids", "surface,density,Cd", "-q", "-o", out + ".vdb"})
            - base;
        const double attributesEstimate = summary.band.levelSetBytes
            + 4.0 * double(summary.band.surfaceLeaves) * kAttributeChannelBytesPerSurfaceLeaf;
        std::printf("%s: surface, density and Cd %.1f of %.1f MiB\n", (c.scene + " at h = " + h).c_str(),
                    attributesEstimate / 1048576.0, attributes / 1048576.0);
        EXPECT_LE(attributesEstimate, 2.0 * attributes) << c.scene << " at h = " << h;
        EXPECT_GE(attributesEstimate, 0.5 * attributes) << c.scene << " at h = " << h;
        const std::string what = c.scene + " at h = " + h;
        std::printf(
            "%s: mesh %.1f of %.1f MiB, level set %.1f of %.1f MiB, field %.1f of %.1f MiB (estimate of measured)\n",
            what.c_str(), summary.band.meshBytes / 1048576.0, mesh / 1048576.0, summary.band.levelSetBytes / 1048576.0,
            levelSet / 1048576.0, summary.estimate.fieldBytes / 1048576.0, field / 1048576.0);
        EXPECT_LE(summary.band.meshBytes, 2.0 * mesh) << what;
        EXPECT_GE(summary.band.meshBytes, 0.5 * mesh) << what;
        EXPECT_LE(summary.band.levelSetBytes, 2.0 * levelSet) << what;
        EXPECT_GE(summary.band.levelSetBytes, 0.5 * levelSet) << what;
        EXPECT_LE(summary.estimate.fieldBytes, 2.0 * field) << what;
        EXPECT_GE(summary.estimate.fieldBytes, 0.5 * field) << what;
    }
    std::filesystem::remove(out + ".ply");
    std::filesystem::remove(out + ".vdb");
}

TEST(MemoryEstimate, ManySmallKeysCountTheirGridsNodes)
{
    // 10 000 small keys: every per-key grid has internal nodes of its own
    // (300 KB), which the estimate once left out (133 MiB estimated, 6 GB
    // used). The full field's estimate against the measured peak, within 2×.
    const std::string scene = (std::filesystem::temp_directory_path() / "softvdb_small_keys.yaml").string();
    {
        std::ofstream out(scene);
        out << "keys:\n";
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> at(-200.0, 200.0);
        for (int i = 0; i < 10000; ++i) {
            out << "  - {shape: sphere, center: [" << at(rng) << ", " << at(rng) << ", " << at(rng)
                << "], radius: 0.6}\n";
        }
    }
    Scene parsed = readScene(scene);
    parsed.voxelSize = 0.1;
    const SceneSummary summary = summarizeFrame(parsed, 0);
    const std::string out = (std::filesystem::temp_directory_path() / "softvdb_small_keys.vdb").string();
    const double base = peakBytes({"info", scene, "--voxel-size", "0.1"});
    const double field = peakBytes({"vdb", scene, "--voxel-size", "0.1", "--grids", "field", "-q", "-o", out}) - base;
    std::printf("10000 small keys: field %.1f of %.1f MiB (estimate of measured)\n",
                summary.estimate.fieldBytes / 1048576.0, field / 1048576.0);
    EXPECT_LE(summary.estimate.fieldBytes, 2.0 * field);
    EXPECT_GE(summary.estimate.fieldBytes, 0.5 * field);
    std::filesystem::remove(scene);
    std::filesystem::remove(out);
}
