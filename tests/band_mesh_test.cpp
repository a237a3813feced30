// Meshing from the band around the surface against meshing the full field:
// the band's values are the full field's, bit for bit, and volumeToMesh gives
// the same polygons with the same vertex positions (compared as sorted
// lists, since the order differs) on every bundled scene and on random blends
// with negative keys; adaptivity keeps volume and closure.

#include "test_util.h"

#include <softvdb/anim/CrawlScene.h>
#include <softvdb/anim/WormModel.h>
#include <softvdb/anim/WormRig.h>
#include <softvdb/core/Memory.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/grid/BandField.h>
#include <softvdb/grid/Mesh.h>
#include <softvdb/grid/MeshStats.h>
#include <softvdb/grid/Rasterize.h>
#include <softvdb/scene/SceneReader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <random>
#include <set>

using namespace softvdb;
using softvdb::test::allKernels;
using softvdb::test::allShapes;
using namespace softvdb::test;

namespace {

using Point = std::array<float, 3>;
using Polygon = std::vector<Point>;

/// Each polygon as its vertex positions, rotated to start at the smallest
/// (so the winding is kept), the list sorted.
std::vector<Polygon> polygonsOf(const Mesh& mesh)
{
    std::vector<Polygon> polygons;
    const auto add = [&](const auto& face, int count) {
        Polygon p;
        for (int i = 0; i < count; ++i) {
            const openvdb::Vec3s& v = mesh.points[face[i]];
            p.push_back({v[0], v[1], v[2]});
        }
        std::rotate(p.begin(), std::min_element(p.begin(), p.end()), p.end());
        polygons.push_back(std::move(p));
    };
    for (const auto& t : mesh.triangles) add(t, 3);
    for (const auto& q : mesh.quads) add(q, 4);
    std::sort(polygons.begin(), polygons.end());
    return polygons;
}

Mesh meshFrom(const openvdb::FloatGrid& field, const std::vector<Key>& keys, double magic, double adaptivity = 0.0)
{
    MeshSettings settings;
    settings.magic = magic;
    settings.adaptivity = adaptivity;
    return extractMesh(field, FieldSampler(keys), settings);
}

/// The band's leaves against the full field's, voxel by voxel and bit for bit.
void expectBandValuesExact(const openvdb::FloatGrid& band, const openvdb::FloatGrid& full, const std::string& what)
{
    auto fullAccess = full.getConstAccessor();
    std::size_t compared = 0, differing = 0;
    for (auto leaf = band.tree().cbeginLeaf(); leaf; ++leaf) {
        for (openvdb::Index i = 0; i < leaf->SIZE; ++i) {
            const openvdb::Coord ijk = leaf->offsetToGlobalCoord(i);
            float expected = 0.0f;
            const bool active = fullAccess.probeValue(ijk, expected);
            const float value = leaf->getValue(i);
            if (std::memcmp(&value, &expected, sizeof value) != 0 || leaf->isValueOn(i) != active) ++differing;
            ++compared;
        }
    }
    EXPECT_GT(compared, 0u) << what;
    EXPECT_EQ(differing, 0u) << what << ": " << differing << " of " << compared << " voxels differ";
}

/// The leaf origins a mesh's band keeps as leaves: those of `band` (a
/// plain band's rasterised leaves) that come within two voxels of either
/// end of a voxel edge of `full` whose ends lie on either side of M as
/// volumeToMesh sees them (inside is v < M). Found voxel by voxel, without
/// the band's bit masks.
std::vector<openvdb::Coord> leavesNearCrossings(const openvdb::FloatGrid& full, const openvdb::FloatGrid& band,
                                                double magic)
{
    const float m = float(magic);
    auto value = full.getConstAccessor();
    std::set<openvdb::Coord> near;
    for (auto leaf = full.tree().cbeginLeaf(); leaf; ++leaf) {
        for (openvdb::Index i = 0; i < leaf->SIZE; ++i) {
            const openvdb::Coord v = leaf->offsetToGlobalCoord(i);
            for (int axis = 0; axis < 3; ++axis)
                for (int step : {-1, 1}) {
                    openvdb::Coord w = v;
                    w[axis] += step;
                    if ((value.getValue(v) < m) == (value.getValue(w) < m)) continue;
                    // Every leaf within two voxels of v (w's are found from w's side or here).
                    for (const openvdb::Coord& end : {v, w})
                        for (int dx : {-2, 2})
                            for (int dy : {-2, 2})
                                for (int dz : {-2, 2}) near.insert(end.offsetBy(dx, dy, dz) & ~7);
                }
        }
    }
    std::vector<openvdb::Coord> kept;
    for (auto leaf = band.tree().cbeginLeaf(); leaf; ++leaf) {
        if (near.count(leaf->origin())) kept.push_back(leaf->origin());
    }
    std::sort(kept.begin(), kept.end());
    return kept;
}

std::vector<openvdb::Coord> leafOrigins(const openvdb::FloatGrid& grid)
{
    std::vector<openvdb::Coord> origins;
    for (auto leaf = grid.tree().cbeginLeaf(); leaf; ++leaf) origins.push_back(leaf->origin());
    std::sort(origins.begin(), origins.end());
    return origins;
}

void expectSameMesh(const std::vector<Key>& keys, double magic, double h, const std::string& what)
{
    RasterSettings raster;
    raster.voxelSize = h;
    const openvdb::FloatGrid::Ptr full = buildField(keys, raster);
    const BandField band = buildBandField(keys, magic, h);
    expectBandValuesExact(*band.grid, *full, what);
    const Mesh a = meshFrom(*full, keys, magic), b = meshFrom(*band.grid, keys, magic);
    EXPECT_EQ(a.points.size(), b.points.size()) << what;
    EXPECT_EQ(a.faceCount(), b.faceCount()) << what;
    EXPECT_TRUE(polygonsOf(a) == polygonsOf(b)) << what << ": the polygons differ";
    // A mesh's band tiles the leaves deep inside: the same polygons, at
    // adaptivity 0 and 0.5.
    const BandField meshBand = buildBandField(keys, magic, h, RunSettings(), BandUse::Mesh);
    EXPECT_TRUE(polygonsOf(a) == polygonsOf(meshFrom(*meshBand.grid, keys, magic)))
        << what << ": the mesh band's polygons differ";
    EXPECT_TRUE(polygonsOf(meshFrom(*band.grid, keys, magic, 0.5))
                == polygonsOf(meshFrom(*meshBand.grid, keys, magic, 0.5)))
        << what << ": the mesh band's adaptive polygons differ";
    // It keeps as leaves exactly those within reach of a crossing edge.
    EXPECT_TRUE(leafOrigins(*meshBand.grid) == leavesNearCrossings(*full, *band.grid, magic))
        << what << ": the mesh band keeps other leaves than those near a crossing edge";
    // The band rasterises less than the full field wherever there is an inside.
    EXPECT_LE(band.grid->tree().leafCount(), full->tree().leafCount() + band.estimate.bandLeaves) << what;
}

std::vector<std::string> sceneFiles()
{
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(SOFTVDB_SCENES_DIR)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

} // namespace

TEST(BandMesh, SamePolygonsAsTheFullFieldOnEveryBundledScene)
{
    for (const std::string& path : sceneFiles()) {
        const bool rig = path.size() > 9 && path.compare(path.size() - 9, 9, ".rig.yaml") == 0;
        const Scene scene = rig ? crawlScene(WormModel(readWormRig(path))) : readScene(path);
        const std::vector<int> frames = scene.frameNumbers();
        for (int frame : {frames.front(), frames.back()}) {
            const std::vector<Key>& keys = scene.keysOfFrame(frame);
            // The scene's own voxel size, coarsened where it would take long in a test.
            BBoxd bounds = keys.front().worldBounds();
            for (const Key& key : keys) bounds.expand(key.worldBounds());
            const Vec3d e = bounds.extents();
            const double h = std::max(scene.voxelSize, std::max({e[0], e[1], e[2]}) / 160.0);
            expectSameMesh(keys, scene.magic, h, path + " frame " + std::to_string(frame));
        }
    }
}

TEST(BandMesh, SamePolygonsOnRandomBlendsWithNegativeKeys)
{
    std::mt19937 rng(808);
    std::uniform_real_distribution<double> position(-12.0, 12.0), size(1.5, 9.0), angle(-180.0, 180.0),
        exponent(0.8, 6.0), weight(0.4, 1.6);
    const std::vector<KernelType> kernels = allKernels();
    const std::vector<Shape> shapes = allShapes();
    for (int scene = 0; scene < 50; ++scene) {
        std::vector<Key> keys;
        const int count = 2 + scene % 9;
        for (int i = 0; i < count; ++i) {
            Key key;
            key.shape = shapes[(scene + i) % shapes.size()];
            key.kernel = Kernel(kernels[(scene / 4 + i) % kernels.size()], 1.0 + scene % 5);
            key.n = exponent(rng);
            key.exponents = Vec3d(exponent(rng), exponent(rng), exponent(rng));
            key.center = Vec3d(position(rng), position(rng), position(rng));
            key.axes = key.shape == Shape::Sphere ? Vec3d(size(rng)) : Vec3d(size(rng), size(rng), size(rng));
            key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
            key.sign = i > 0 && i % 3 == 0 ? -1.0 : 1.0;
            key.weight = weight(rng);
            keys.push_back(key);
        }
        const double magic = 0.3 + 0.05 * (scene % 6);
        expectSameMesh(keys, magic, 0.35, "random scene " + std::to_string(scene));
    }
}

TEST(BandMesh, AdaptivityKeepsVolumeAndClosure)
{
    // OpenVDB's merging loses some volume at high adaptivity whatever the
    // input; from the band it loses the same as from the full field, and the
    // mesh stays closed. At a small adaptivity the volume stays within 3%.
    const std::vector<Key> keys = mixedScene();
    RasterSettings raster;
    raster.voxelSize = 0.2;
    const openvdb::FloatGrid::Ptr full = buildField(keys, raster);
    const BandField band = buildBandField(keys, 0.5, 0.2);
    const MeshStats exact = measureMesh(meshFrom(*band.grid, keys, 0.5));
    for (double adaptivity : {0.05, 0.3, 0.7, 1.0}) {
        const MeshStats fromBand = measureMesh(meshFrom(*band.grid, keys, 0.5, adaptivity));
        const MeshStats fromFull = measureMesh(meshFrom(*full, keys, 0.5, adaptivity));
        EXPECT_TRUE(fromBand.closed()) << adaptivity;
        EXPECT_NEAR(fromBand.signedVolume, fromFull.signedVolume, 1e-3 * fromFull.signedVolume) << adaptivity;
        EXPECT_LT(fromBand.triangles + fromBand.quads, exact.triangles + exact.quads) << adaptivity;
        if (adaptivity <= 0.05) EXPECT_NEAR(fromBand.signedVolume, exact.signedVolume, 0.03 * exact.signedVolume);
    }
}

TEST(BandMesh, InsideReadsAsInsideAndTheWorkFollowsTheSurface)
{
    // A big sphere: the interior is held by tiles, so no polygon appears where
    // the band ends, and the rasterised leaves grow with the area.
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.axes = Vec3d(20.0);
    const std::vector<Key> keys{key};
    std::size_t previous = 0;
    for (double h : {0.4, 0.2}) {
        const BandField band = buildBandField(keys, 0.5, h);
        EXPECT_GT(band.estimate.interiorCells, 0u);
        const MeshStats stats = measureMesh(meshFrom(*band.grid, keys, 0.5));
        EXPECT_TRUE(stats.closed());
        // Surface radius 10 (Wyvill K(1/4) = 1/2); the mesh's volume within 1%.
        EXPECT_NEAR(stats.signedVolume, 4.0 / 3.0 * M_PI * 1000.0, 0.01 * 4.0 / 3.0 * M_PI * 1000.0);
        if (previous > 0) {
            const double ratio = double(band.estimate.bandLeaves) / double(previous);
            EXPECT_GT(ratio, 3.0); // area: 4× per halving of h,
            EXPECT_LT(ratio, 5.0); // not volume's 8×
        }
        previous = band.estimate.bandLeaves;
    }
}

TEST(BandMesh, AFluidIsCheckedByTheLeavesItsSurfaceNeeds)
{
    // A block of overlapping small keys, as a fluid's particles are: every
    // leaf of the block may hold the surface, and each has 26 neighbours,
    // few of which a crossing edge reaches. The guard counts
    // the leaves the surface needs: a limit between that and the upper bound
    // (estimateBand, every neighbour counted) builds the same band; a limit
    // below what the surface needs is refused before the leaves are made.
    std::vector<Key> keys;
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 24; ++j)
            for (int k = 0; k < 24; ++k) {
                Key key = lone(Shape::Sphere, KernelType::Wyvill);
                key.axes = Vec3d(0.1);
                key.center = Vec3d(i, j, k) * 0.05 + Vec3d(0.013 * (i % 3), 0.007 * (j % 5), 0.011 * (k % 2));
                keys.push_back(key);
            }
    const double magic = 0.5, h = 0.0125;
    RunSettings run;
    const BandField unlimited = buildBandField(keys, magic, h, run, BandUse::Mesh);
    const double needed = unlimited.estimate.meshBytes;
    const double upper = estimateBand(keys, magic, h).meshBytes;
    // No leaf is proved inside (a key's lower bound over a leaf is 0, as a
    // particle's is): the surface leaves fill the block, and only those on
    // its faces need neighbours.
    EXPECT_LT(needed, upper);
    EXPECT_LT(unlimited.bandLeaves.size(), estimateBand(keys, magic, h).bandLeaves);

    // The leaves deep inside the block are tiles in a mesh's band, those
    // outside it the background, and the polygons are the full field's.
    EXPECT_LT(3 * unlimited.grid->tree().leafCount(), 2 * unlimited.bandLeaves.size());
    RasterSettings raster;
    raster.voxelSize = h;
    const openvdb::FloatGrid::Ptr full = buildField(keys, raster);
    EXPECT_TRUE(leafOrigins(*unlimited.grid)
                == leavesNearCrossings(*full, *buildBandField(keys, magic, h, run).grid, magic));
    EXPECT_TRUE(polygonsOf(meshFrom(*buildField(keys, raster), keys, magic))
                == polygonsOf(meshFrom(*unlimited.grid, keys, magic)));

    run.maxMemoryBytes = 0.5 * (needed + upper);
    const BandField limited = buildBandField(keys, magic, h, run, BandUse::Mesh);
    EXPECT_EQ(limited.bandLeaves, unlimited.bandLeaves);
    EXPECT_EQ(limited.grid->tree().activeVoxelCount(), unlimited.grid->tree().activeVoxelCount());

    run.maxMemoryBytes = 0.9 * needed;
    EXPECT_THROW(buildBandField(keys, magic, h, run, BandUse::Mesh), MemoryLimitError);
}
