// VDB export: what is read back equals the field at voxel centres, the
// surface is a proper level set, the metadata is there, and the same scene
// gives the same bytes at one and two threads.

#include "test_util.h"

#include <softvdb/core/Error.h>
#include <softvdb/io/VdbIO.h>
#include <softvdb/pipeline/Exports.h>
#include <softvdb/scene/SceneReader.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <fstream>
#include <iterator>

using namespace softvdb;
using namespace softvdb::test;

namespace {

std::string tempPath(const std::string& name) { return test::tempPath("vdb_io", name); }

Scene pairScene(double voxelSize)
{
    Scene scene;
    scene.source = "pair";
    scene.voxelSize = voxelSize;
    scene.keys = chapterSixPair(-1.0);
    return scene;
}

openvdb::FloatGrid::Ptr gridNamed(const openvdb::GridPtrVec& grids, const std::string& name)
{
    for (const auto& grid : grids) {
        if (grid->getName() == name) return openvdb::gridPtrCast<openvdb::FloatGrid>(grid);
    }
    return nullptr;
}

} // namespace

TEST(VdbIO, ReadBackEqualsTheFieldAtVoxelCentres)
{
    const Scene scene = pairScene(0.5);
    const std::string path = tempPath("readback.vdb");
    exportVdb(scene, 0, path, {});
    const auto grids = readVdb(path);
    ASSERT_EQ(grids->size(), 2u);
    const auto field = gridNamed(*grids, "field");
    const auto surface = gridNamed(*grids, "surface");
    ASSERT_TRUE(field && surface);
    EXPECT_EQ(field->getGridClass(), openvdb::GRID_FOG_VOLUME);
    EXPECT_EQ(surface->getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_DOUBLE_EQ(field->voxelSize()[0], 0.5);

    const auto accessor = field->getConstAccessor();
    const openvdb::CoordBBox box = indexBoxOf(scene.keys, scene.voxelSize);
    for (auto it = box.begin(); it != box.end(); ++it) {
        const Vec3d x = field->indexToWorld(*it);
        // Two float-rounded terms summed in float: within 2 ulps of 1.
        EXPECT_NEAR(accessor.getValue(*it), bruteForceField(scene.keys, x), 2.5e-7) << *it;
    }

    // The level set: negative inside (F > M), positive outside, in world units.
    const auto ls = surface->getConstAccessor();
    EXPECT_LT(ls.getValue(openvdb::Coord(-6, 0, 0)), 0.0f); // inside the superellipsoid
    EXPECT_GT(ls.getValue(openvdb::Coord(0, 0, 40)), 0.0f); // outside, beyond its top
    EXPECT_FLOAT_EQ(surface->background(), float(3.0 * scene.voxelSize));

    // Metadata on the grids.
    EXPECT_EQ(field->metaValue<double>("magic"), 0.5);
    EXPECT_EQ(field->metaValue<double>("voxel_size"), 0.5);
    EXPECT_EQ(field->metaValue<int>("frame"), 0);
    EXPECT_EQ(field->metaValue<std::string>("source"), "pair");
    std::filesystem::remove(path);
}

TEST(VdbIO, LevelSetDistancesAreWorldUnits)
{
    // A lone sphere's surface F = M is the sphere of radius g*·R.
    Scene scene;
    scene.source = "sphere";
    scene.voxelSize = 0.25;
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    scene.keys = {key};
    const std::string path = tempPath("sphere.vdb");
    exportVdb(scene, 0, path, {});
    const auto surface = gridNamed(*readVdb(path), "surface");
    const double radius = 10.0 * std::sqrt(key.kernel.inverse(0.5)); // = 5 for Wyvill (K(1/4) = 1/2)
    const auto acc = surface->getConstAccessor();
    for (auto it = surface->cbeginValueOn(); it; ++it) {
        const Vec3d x = surface->indexToWorld(it.getCoord());
        // Exact distance to the mesh; the mesh is within a small fraction of a voxel of the sphere.
        EXPECT_NEAR(*it, x.length() - radius, 0.05) << it.getCoord();
    }
    std::filesystem::remove(path);
}

TEST(VdbIO, IdenticalFilesAtOneAndTwoThreads)
{
    const Scene scene = pairScene(0.3);
    const std::string one = tempPath("t1.vdb"), two = tempPath("t2.vdb");
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        exportVdb(scene, 0, one, {});
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        exportVdb(scene, 0, two, {});
    }
    const std::string a = readBytes(one), b = readBytes(two);
    EXPECT_GT(a.size(), 1000u);
    EXPECT_TRUE(a == b) << "files differ";
    std::filesystem::remove(one);
    std::filesystem::remove(two);
}

TEST(VdbIO, FailedWriteLeavesNoFile)
{
    const Scene scene = pairScene(0.5);
    EXPECT_THROW(exportVdb(scene, 0, "/nonexistent-folder/out.vdb", {}), IoError);
    EXPECT_FALSE(std::filesystem::exists("/nonexistent-folder/out.vdb"));
    // A write that fails half-way (here: the memory guard) leaves nothing either.
    const std::string path = tempPath("refused.vdb");
    std::filesystem::remove(path);
    RunSettings tiny;
    tiny.maxMemoryBytes = 1024.0;
    EXPECT_THROW(exportVdb(scene, 0, path, {}, tiny), InputError);
    EXPECT_FALSE(std::filesystem::exists(path));
    for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
        EXPECT_EQ(entry.path().filename().string().find("softvdb_vdb_io_refused.vdb.tmp"), std::string::npos);
    }
}
