// Every scene in scenes/ is read and run small: parsed, rasterised at a coarse
// voxel size, meshed, and the mesh is closed with positive volume.

#include <softvdb/anim/CrawlScene.h>
#include <softvdb/anim/WormModel.h>
#include <softvdb/anim/WormRig.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/grid/Mesh.h>
#include <softvdb/grid/MeshStats.h>
#include <softvdb/pipeline/Exports.h>
#include <softvdb/pipeline/Summary.h>
#include <softvdb/render/Render.h>
#include <softvdb/scene/Overrides.h>
#include <softvdb/scene/SceneReader.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace softvdb;

namespace {

std::vector<std::string> sceneFiles()
{
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(SOFTVDB_SCENES_DIR)) {
        const std::string ext = entry.path().extension().string();
        if (ext == ".yaml" || ext == ".json" || ext == ".key") files.push_back(entry.path().string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

class EveryScene : public ::testing::TestWithParam<std::string>
{};

} // namespace

bool isRig(const std::string& path) { return path.size() > 9 && path.compare(path.size() - 9, 9, ".rig.yaml") == 0; }

TEST_P(EveryScene, ParsesAndMeshesSmall)
{
    // A rig runs through softvdb worm first; its crawl is the scene.
    Scene scene = isRig(GetParam()) ? crawlScene(WormModel(readWormRig(GetParam()))) : readScene(GetParam());
    const std::vector<int> frames = scene.frameNumbers();
    // First and last frames of an animation; the only frame of a still scene.
    for (int frame : {frames.front(), frames.back()}) {
        const SceneSummary summary = summarizeFrame(scene, frame);
        ASSERT_GT(summary.keyCount, 0u);
        // About 40 voxels across the scene: small enough to run fast.
        const Vec3d extent = summary.bounds.extents();
        scene.voxelSize = std::max({extent[0], extent[1], extent[2]}) / 40.0;
        const auto field = buildFrameField(scene, frame, {});
        MeshSettings settings;
        settings.magic = scene.magic;
        const MeshStats stats = measureMesh(extractMesh(*field, FieldSampler(scene.keysOfFrame(frame)), settings));
        EXPECT_GT(stats.points, 0u) << GetParam();
        EXPECT_TRUE(stats.closed()) << GetParam();
        EXPECT_GT(stats.signedVolume, 0.0) << GetParam();

        // And it renders, small: something of the surface is in view.
        SceneOverrides small;
        small.resolution = std::make_pair(48, 27);
        small.samples = 1;
        const RenderResult render = renderFrame(applyOverrides(scene, small), frame, {});
        EXPECT_GT(render.coverage, 0.0) << GetParam();
        EXPECT_GT(render.primitives, 0u) << GetParam();
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene, ::testing::ValuesIn(sceneFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             std::string name = std::filesystem::path(info.param).filename().string();
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

// Keys sized by their surfaces keep their reach under --magic, and say so;
// info's table gives each key's reach and lone surface.
TEST(Scenes, SurfaceSizedKeysWarnUnderAnotherMagic)
{
    const Scene scene = parseSceneYaml("magic: 0.5\nkeys:\n  - {shape: sphere, center: [0, 0, 0], surface_radius: 4}\n"
                                       "  - {shape: sphere, center: [20, 0, 0], radius: 3, sign: -1}\n",
                                       "sized.yaml");
    EXPECT_DOUBLE_EQ(scene.keys[0].axes[0], 8.0); // Wyvill: K(1/4) = 1/2
    SceneOverrides same, other;
    same.magic = 0.5;
    other.magic = 0.4;
    EXPECT_TRUE(applyOverrides(scene, same).warnings.empty());
    const Scene moved = applyOverrides(scene, other);
    ASSERT_EQ(moved.warnings.size(), 1u);
    EXPECT_NE(moved.warnings[0].find("surfaces change size"), std::string::npos);
    EXPECT_EQ(moved.keys[0].axes, scene.keys[0].axes);
    const SceneSummary summary = summarizeFrame(scene, 0);
    ASSERT_EQ(summary.keys.size(), 2u);
    EXPECT_NEAR((*summary.keys[0].loneSurface)[0], 4.0, 1e-12);
    EXPECT_FALSE(summary.keys[1].loneSurface.has_value());
}
