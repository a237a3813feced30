// The VDB grids beside the level set, as a DCC reads them back from the file:
// `density` against the level set's own distances, `Cd` against the key
// colours, and the file the same at one and two threads.

#include "test_util.h"

#include <softvdb/core/Error.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/field/ParticleField.h>
#include <softvdb/io/VdbIO.h>
#include <softvdb/pipeline/Exports.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <filesystem>

using namespace softvdb;
using namespace softvdb::test;

namespace {

std::string tempPath(const std::string& name) { return test::tempPath("surface_attributes", name); }

template <typename GridT> typename GridT::Ptr gridNamed(const openvdb::GridPtrVec& grids, const std::string& name)
{
    for (const auto& grid : grids) {
        if (grid->getName() == name) return openvdb::gridPtrCast<GridT>(grid);
    }
    return nullptr;
}

/// A big sphere (surface radius 30; its inside holds 128³-voxel tiles at
/// h = 0.25), a small sphere of another colour blending into it at x = 44
/// (surface radius 4), and a negative key carving the top at y = 28.
Scene attributeScene()
{
    Scene scene;
    scene.source = "attributes";
    scene.voxelSize = 0.25;
    Key big = lone(Shape::Sphere, KernelType::Wyvill);
    big.axes = Vec3d(60.0);
    big.color = Vec3d(0.8, 0.2, 0.1);
    Key small = lone(Shape::Sphere, KernelType::Wyvill);
    small.axes = Vec3d(8.0);
    small.center = Vec3d(44.0, 0.0, 0.0);
    small.color = Vec3d(0.1, 0.3, 0.9);
    Key hole = lone(Shape::Superellipsoid, KernelType::Quartic, 0.8);
    hole.axes = Vec3d(10.0, 10.0, 20.0);
    hole.center = Vec3d(0.0, 28.0, 0.0);
    hole.sign = -1.0;
    hole.color = Vec3d(0.0, 1.0, 0.0);
    scene.keys = {big, small, hole};
    return scene;
}

openvdb::GridPtrVecPtr exportAll(const Scene& scene, const std::string& path)
{
    VdbExportOptions options;
    options.field = false;
    options.surface = options.density = options.color = true;
    exportVdb(scene, 0, path, options);
    return readVdb(path);
}

} // namespace

TEST(SurfaceAttributes, DensityIsTheInsideAsAZeroToOneFog)
{
    const Scene scene = attributeScene();
    const std::string path = tempPath("density.vdb");
    const auto grids = exportAll(scene, path);
    const auto surface = gridNamed<openvdb::FloatGrid>(*grids, "surface");
    const auto density = gridNamed<openvdb::FloatGrid>(*grids, "density");
    ASSERT_TRUE(surface && density);
    EXPECT_EQ(density->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(density->background(), 0.0f);
    const double band = 3.0 * scene.voxelSize;

    // Across the band: 0 outside and at the surface, −d / (3h) inside, 1 from
    // the band's inner edge on.
    const auto densityAt = density->getConstAccessor();
    std::size_t inside = 0, outside = 0;
    for (auto it = surface->cbeginValueOn(); it; ++it) {
        const double d = *it;
        const double expected = std::clamp(-d / band, 0.0, 1.0);
        ASSERT_NEAR(densityAt.getValue(it.getCoord()), expected, 1e-6) << it.getCoord() << " d " << d;
        (d < 0.0 ? inside : outside) += 1;
    }
    EXPECT_GT(inside, 1000u);
    EXPECT_GT(outside, 1000u);
    // Deep inside: 1 and active (tiles); far outside and in the hole: 0.
    const FieldSampler sampler(scene.keys);
    const openvdb::math::Transform& xform = density->transform();
    for (const Vec3d& p : {Vec3d(0.0), Vec3d(15.0, 0.0, 0.0), Vec3d(0.0, -20.0, 5.0)}) {
        const openvdb::Coord c = xform.worldToIndexNodeCentered(openvdb::Vec3d(p));
        EXPECT_EQ(densityAt.getValue(c), 1.0f) << p;
        EXPECT_TRUE(densityAt.isValueOn(c)) << p;
        EXPECT_GT(sampler.value(p), 0.5);
    }
    for (const Vec3d& p : {Vec3d(0.0, 28.0, 0.0), Vec3d(37.0, 0.0, 0.0), Vec3d(0.0, 0.0, -80.0)}) {
        const openvdb::Coord c = xform.worldToIndexNodeCentered(openvdb::Vec3d(p));
        EXPECT_EQ(densityAt.getValue(c), 0.0f) << p;
        EXPECT_LT(sampler.value(p), 0.5);
    }
    // The inside is held sparsely: tiles, not a voxel each.
    EXPECT_LE(density->tree().leafCount(), surface->tree().leafCount());
    std::filesystem::remove(path);
}

TEST(SurfaceAttributes, ColourIsTheBlendOfTheKeysOverTheBand)
{
    const Scene scene = attributeScene();
    const std::string path = tempPath("cd.vdb");
    const auto grids = exportAll(scene, path);
    const auto surface = gridNamed<openvdb::FloatGrid>(*grids, "surface");
    const auto cd = gridNamed<openvdb::Vec3SGrid>(*grids, "Cd");
    ASSERT_TRUE(surface && cd);
    EXPECT_EQ(cd->getVectorType(), openvdb::VEC_INVARIANT);
    const FieldSampler sampler(scene.keys);
    const auto cdAt = cd->getConstAccessor();
    std::size_t pure = 0, blended = 0;
    for (auto it = surface->cbeginValueOn(); it; ++it) {
        ASSERT_TRUE(cdAt.isValueOn(it.getCoord()));
        const Vec3d world(surface->indexToWorld(it.getCoord()));
        const openvdb::Vec3s got = cdAt.getValue(it.getCoord());
        const Vec3d expected = sampler.color(world, Vec3d(0.8), scene.render.colorSharpness);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], expected[c], 1e-6) << world;
        // Far from the other keys, a lone key's own colour.
        if (world[0] < 0.0 && world[1] < 0.0) {
            ++pure;
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], scene.keys[0].color[c], 1e-6) << world;
        } else if (std::abs(got[2] - 0.1) > 0.05) {
            ++blended;
        }
    }
    EXPECT_GT(pure, 1000u);
    EXPECT_GT(blended, 100u);
    // Inside, the tiles hold the colour at their centres; the big key's deep inside is its own.
    const openvdb::Coord centre = cd->transform().worldToIndexNodeCentered(openvdb::Vec3d(-10.0, -10.0, 0.0));
    EXPECT_TRUE(cdAt.isValueOn(centre));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(cdAt.getValue(centre)[c], scene.keys[0].color[c], 1e-6);
    std::filesystem::remove(path);
}

TEST(SurfaceAttributes, IdenticalFilesAtOneAndTwoThreads)
{
    // Two frames of the scene, the small key moving, so that v is written too.
    Scene scene;
    scene.voxelSize = 0.25;
    for (int f = 0; f < 2; ++f) {
        std::vector<Key> keys = attributeScene().keys;
        keys[0].axes = Vec3d(20.0);
        keys[1].center = Vec3d(16.0 + f, 0.5 * f, 0.0);
        for (std::size_t k = 0; k < keys.size(); ++k) keys[k].id = "k" + std::to_string(k);
        scene.frames.push_back(Frame{f, keys});
    }
    const auto exportAll = [](const Scene& s, const std::string& path) {
        VdbExportOptions options;
        options.surface = options.density = options.color = options.velocity = true;
        exportVdb(s, 0, path, options);
    };
    EXPECT_TRUE(
        sameBytesAtOneAndTwoThreads("attributes.vdb", [&](const std::string& path) { exportAll(scene, path); }));
}

TEST(SurfaceAttributes, VelocityIsTheKeysMotionTimesTheFrameRate)
{
    // A sphere moving by (0.5, 0, -0.25) a frame at 24 frames a second, and a
    // still one beside it: v is the displacement times the rate on the
    // moving one's lone part, 0 on the still one's, a blend between.
    Scene scene;
    scene.voxelSize = 0.25;
    scene.frameRate = 24.0;
    for (int f = 0; f < 2; ++f) {
        Key moving = lone(Shape::Sphere, KernelType::Wyvill);
        moving.id = "moving";
        moving.center = Vec3d(0.5 * f, 0.0, -0.25 * f);
        Key still = lone(Shape::Sphere, KernelType::Wyvill);
        still.id = "still";
        still.center = Vec3d(12.0, 0.0, 0.0);
        scene.frames.push_back(Frame{f, {moving, still}});
    }
    const std::string path = tempPath("v.vdb");
    VdbExportOptions options;
    options.field = false;
    options.surface = options.velocity = true;
    exportVdb(scene, 0, path, options);
    const auto grids = readVdb(path);
    const auto surface = gridNamed<openvdb::FloatGrid>(*grids, "surface");
    const auto v = gridNamed<openvdb::Vec3SGrid>(*grids, "v");
    ASSERT_TRUE(surface && v);
    EXPECT_EQ(v->getVectorType(), openvdb::VEC_CONTRAVARIANT_RELATIVE);
    const auto at = v->getConstAccessor();
    const openvdb::Vec3s expected(12.0f, 0.0f, -6.0f);
    std::size_t lone = 0, still = 0, blended = 0;
    for (auto it = surface->cbeginValueOn(); it; ++it) {
        const Vec3d world(surface->indexToWorld(it.getCoord()));
        const openvdb::Vec3s got = at.getValue(it.getCoord());
        if (world[0] < 2.0) { // beyond the still key's reach (its box starts at x = 2)
            ++lone;
            ASSERT_LT((got - expected).length(), 1e-4f) << world;
        } else if (world[0] > 10.0) { // beyond the moving key's box
            ++still;
            ASSERT_EQ(got, openvdb::Vec3s(0.0f)) << world;
        } else {
            ++blended;
            ASSERT_LE(got.length(), expected.length() + 1e-4f);
        }
    }
    EXPECT_GT(lone, 1000u);
    EXPECT_GT(still, 1000u);
    EXPECT_GT(blended, 100u);
    // Per frame and z-up, as Blender takes them: the same velocities over
    // the frame rate, turned (x, y, z) → (x, −z, y), on grids whose index
    // space is the same and whose world is turned.
    Scene zUp = scene;
    zUp.exports = {UpAxis::Z, VelocityUnit::Frame};
    const std::string zPath = tempPath("v_z.vdb");
    exportVdb(zUp, 0, zPath, options);
    const auto zGrids = readVdb(zPath);
    const auto vz = gridNamed<openvdb::Vec3SGrid>(*zGrids, "v");
    const auto surfaceZ = gridNamed<openvdb::FloatGrid>(*zGrids, "surface");
    ASSERT_TRUE(vz && surfaceZ);
    EXPECT_EQ(vz->metaValue<std::string>("velocity_unit"), "world units per frame");
    EXPECT_EQ(v->metaValue<std::string>("velocity_unit"), "world units per second");
    const auto atZ = vz->getConstAccessor();
    for (auto it = v->cbeginValueOn(); it; ++it) {
        const openvdb::Vec3s a = *it / 24.0f, b = atZ.getValue(it.getCoord());
        ASSERT_LT((b - openvdb::Vec3s(a[0], -a[2], a[1])).length(), 1e-6f);
    }
    const openvdb::Coord ijk(3, 7, -2);
    const Vec3d y(surface->indexToWorld(ijk)), z(surfaceZ->indexToWorld(ijk));
    EXPECT_NEAR((z - Vec3d(y[0], -y[2], y[1])).length(), 0.0, 1e-12);
    std::filesystem::remove(zPath);
    // A still scene has no velocity to write.
    Scene frame;
    frame.keys = scene.frames[0].keys;
    EXPECT_THROW(exportVdb(frame, 0, path, options), InputError);
    std::filesystem::remove(path);
}

// Particles carrying their own velocities: a block moving as one gives its
// velocity everywhere on the band, per second (the file's unit), and a
// block without velocities asked for v is refused, saying what is missing.
TEST(SurfaceAttributes, ParticleVelocitiesAreTheVelocityGrid)
{
    Particles particles;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int k = 0; k < 8; ++k) particles.positions.emplace_back(0.1 * i, 0.1 * j, 0.1 * k);
    ParticleFieldSettings settings;
    settings.radius = 0.05;
    Scene scene;
    scene.source = "block";
    scene.magic = 0.6;
    scene.voxelSize = 0.025;
    scene.keys = particleKeys(particles, settings);
    VdbExportOptions options;
    options.field = false;
    options.velocity = true;
    try {
        exportVdb(scene, 0, tempPath("no_v.vdb"), options);
        ADD_FAILURE() << "v without velocities was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("or particles with velocities"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(tempPath("no_v.vdb")));

    const Vec3f u(1.5f, -0.25f, 3.0f); // world units per second
    particles.velocities.assign(particles.size(), u);
    scene.keys = particleKeys(particles, settings);
    const std::string path = tempPath("v_particles.vdb");
    exportVdb(scene, 0, path, options);
    const auto grids = readVdb(path);
    const auto v = gridNamed<openvdb::Vec3SGrid>(*grids, "v");
    ASSERT_TRUE(v);
    EXPECT_GT(v->activeVoxelCount(), 1000u);
    for (auto it = v->cbeginValueOn(); it; ++it) {
        ASSERT_LT((Vec3d(*it) - Vec3d(u)).length(), 1e-5 * Vec3d(u).length()) << it.getCoord();
    }
    // The mesh's vertices carry it too.
    const Mesh mesh = meshFrame(scene, 0);
    ASSERT_EQ(mesh.velocities.size(), mesh.points.size());
    for (const openvdb::Vec3s& w : mesh.velocities) ASSERT_LT((Vec3d(w) - Vec3d(u)).length(), 1e-5);
}
