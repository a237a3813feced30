// Meshes of the Magic surface: volumes of lone keys against docs/model.md §8's closed
// forms, blends against a brute-force voxel count, closure, orientation and
// normals.

#include "test_util.h"

#include <softvdb/field/FieldSampler.h>
#include <softvdb/grid/Mesh.h>
#include <softvdb/grid/MeshStats.h>
#include <softvdb/grid/Rasterize.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

using namespace softvdb;
using namespace softvdb::test;

namespace {

constexpr double kMagic = 0.5;
constexpr double kVoxel = 0.15; // the resolution for a = b = 10, c = 15

Mesh meshOf(const std::vector<Key>& keys, double h = kVoxel, double adaptivity = 0.0)
{
    RasterSettings settings;
    settings.voxelSize = h;
    const auto field = buildField(keys, settings);
    MeshSettings meshSettings;
    meshSettings.magic = kMagic;
    meshSettings.adaptivity = adaptivity;
    return extractMesh(*field, FieldSampler(keys), meshSettings);
}

/// Volume of |X/a|^n1 + |Y/b|^n2 + |Z/c|^n3 ≤ w (docs/model.md §8).
double superVolume(Vec3d abc, Vec3d n, double w)
{
    const double s = 1.0 / n[0] + 1.0 / n[1] + 1.0 / n[2];
    return 8.0 * abc[0] * abc[1] * abc[2] * std::tgamma(1 + 1 / n[0]) * std::tgamma(1 + 1 / n[1])
        * std::tgamma(1 + 1 / n[2]) / std::tgamma(1 + s) * std::pow(w, s);
}

/// The closed-form volume inside F = M of a lone key.
double loneVolume(const Key& key, double magic)
{
    if (key.shape == Shape::Algebraic) return superVolume(key.axes, key.exponents, 1.0 - magic);
    const double g = std::sqrt(key.kernel.inverse(magic)); // every level set is the boundary scaled by g*
    const double a = key.axes[0], b = key.axes[1], c = key.axes[2], n = key.n;
    switch (key.shape) {
    case Shape::Sphere: return 4.0 / 3.0 * M_PI * std::pow(g * a, 3);
    case Shape::Superellipsoid: return superVolume(key.axes * g, Vec3d(n), 1.0);
    case Shape::Cylinder:
        // Superellipse area 4ab Γ(1+1/n)² / Γ(1+2/n), times the height 2c.
        return 4.0 * a * b * std::pow(std::tgamma(1 + 1 / n), 2) / std::tgamma(1 + 2 / n) * 2.0 * c * g * g * g;
    case Shape::Algebraic: break;
    }
    return 0.0;
}

void expectClosedOutward(const MeshStats& stats)
{
    EXPECT_GT(stats.points, 0u);
    EXPECT_EQ(stats.boundaryEdges, 0u);
    EXPECT_EQ(stats.nonManifoldEdges, 0u);
    EXPECT_EQ(stats.misorientedEdges, 0u);
    EXPECT_GT(stats.signedVolume, 0.0);
}

struct LoneCase
{
    const char* name;
    Shape shape;
    KernelType kernel;
    double n;
    Vec3d exponents;
};

class LoneKeyVolume : public ::testing::TestWithParam<LoneCase>
{};

} // namespace

TEST_P(LoneKeyVolume, MatchesClosedFormWithinOnePercent)
{
    const LoneCase& c = GetParam();
    Key key = lone(c.shape, c.kernel, c.n);
    key.exponents = c.exponents;
    const Mesh mesh = meshOf({key});
    const MeshStats stats = measureMesh(mesh);
    expectClosedOutward(stats);
    const double expected = loneVolume(key, kMagic);
    EXPECT_NEAR(stats.signedVolume, expected, 0.01 * expected) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    EveryShapeAndKernel, LoneKeyVolume,
    ::testing::Values(LoneCase{"sphere_wyvill", Shape::Sphere, KernelType::Wyvill, 2, Vec3d(2)},
                      LoneCase{"sphere_quartic", Shape::Sphere, KernelType::Quartic, 2, Vec3d(2)},
                      LoneCase{"superellipsoid_n3_quartic", Shape::Superellipsoid, KernelType::Quartic, 3, Vec3d(2)},
                      LoneCase{"superellipsoid_n3_wyvill", Shape::Superellipsoid, KernelType::Wyvill, 3, Vec3d(2)},
                      LoneCase{"superellipsoid_n3_hermite", Shape::Superellipsoid, KernelType::Hermite, 3, Vec3d(2)},
                      LoneCase{"superellipsoid_n3_blinn", Shape::Superellipsoid, KernelType::Blinn, 3, Vec3d(2)},
                      LoneCase{"superellipsoid_n1", Shape::Superellipsoid, KernelType::Quartic, 1, Vec3d(2)},
                      LoneCase{"cylinder_n3_quartic", Shape::Cylinder, KernelType::Quartic, 3, Vec3d(2)},
                      LoneCase{"cylinder_n2_wyvill", Shape::Cylinder, KernelType::Wyvill, 2, Vec3d(2)},
                      LoneCase{"algebraic_2_2_05", Shape::Algebraic, KernelType::Quartic, 2, Vec3d(2, 2, 0.5)},
                      LoneCase{"algebraic_1_2_05", Shape::Algebraic, KernelType::Quartic, 2, Vec3d(1, 2, 0.5)},
                      LoneCase{"algebraic_1_2_3", Shape::Algebraic, KernelType::Quartic, 2, Vec3d(1, 2, 3)}),
    [](const ::testing::TestParamInfo<LoneCase>& info) { return std::string(info.param.name); });

TEST(Mesh, BlendsAndNegativeKeysMatchABruteForceCount)
{
    for (double sign : {1.0, -1.0}) {
        const std::vector<Key> keys = chapterSixPair(sign);
        const Mesh mesh = meshOf(keys);
        const MeshStats stats = measureMesh(mesh);
        expectClosedOutward(stats);
        // Brute force: voxels of side h whose centre has F > M, F summed over
        // every key directly. Its error is about area · h / 10 or less.
        const double h = kVoxel;
        std::size_t inside = 0;
        const openvdb::CoordBBox box = indexBoxOf(keys, h);
        for (auto it = box.begin(); it != box.end(); ++it) {
            const Vec3d x = Vec3d((*it).x(), (*it).y(), (*it).z()) * h;
            inside += bruteForceField(keys, x) > kMagic;
        }
        const double counted = double(inside) * h * h * h;
        EXPECT_NEAR(stats.signedVolume, counted, 0.005 * counted) << "sign " << sign;
        if (sign < 0) {
            // The negative cylinder carves the superellipsoid: less than the lone volume.
            EXPECT_LT(stats.signedVolume, loneVolume(keys[0], kMagic));
        } else {
            EXPECT_GT(stats.signedVolume, loneVolume(keys[0], kMagic));
        }
    }
}

TEST(Mesh, NormalsAreOutwardUnitGradients)
{
    const std::vector<Key> keys = chapterSixPair(1.0);
    const Mesh mesh = meshOf(keys, 0.3);
    const FieldSampler sampler(keys);
    ASSERT_EQ(mesh.normals.size(), mesh.points.size());
    for (std::size_t i = 0; i < mesh.points.size(); i += 7) {
        const Vec3d p(mesh.points[i]), n(mesh.normals[i]);
        EXPECT_NEAR(n.length(), 1.0, 1e-6);
        // Outward: the field drops along the normal (inside is F > M).
        EXPECT_LT(sampler.value(p + n * 0.05), sampler.value(p - n * 0.05));
    }
    // Normals agree with the faces they surround (within the faceting of a voxel mesh).
    double agreement = 0.0;
    for (const auto& q : mesh.quads) {
        const Vec3d a(mesh.points[q[0]]), b(mesh.points[q[1]]), c(mesh.points[q[2]]), d(mesh.points[q[3]]);
        const Vec3d faceNormal = (c - a).cross(d - b).unit();
        agreement += faceNormal.dot(Vec3d(mesh.normals[q[0]]));
    }
    EXPECT_GT(agreement / double(mesh.quads.size()), 0.95);
}

TEST(Mesh, AdaptiveMeshKeepsTheVolumeWithFewerFaces)
{
    const std::vector<Key> keys = {lone(Shape::Superellipsoid, KernelType::Quartic)};
    const Mesh full = meshOf(keys, 0.3, 0.0);
    const Mesh adaptive = meshOf(keys, 0.3, 0.05);
    const MeshStats a = measureMesh(full), b = measureMesh(adaptive);
    EXPECT_LT(3 * adaptive.faceCount(), full.faceCount());
    EXPECT_TRUE(b.closed());
    // Merged polygons are chords of a convex surface: they lose a little
    // volume (2% measured at 0.05; 6% at 0.5).
    EXPECT_LT(b.signedVolume, a.signedVolume);
    EXPECT_NEAR(b.signedVolume, a.signedVolume, 0.03 * a.signedVolume);
}

TEST(Mesh, EmptySceneGivesAnEmptyMesh)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.weight = 0.4; // never reaches M = 0.5
    const Mesh mesh = meshOf({key}, 0.5);
    EXPECT_EQ(mesh.faceCount(), 0u);
}

// volumeToMesh puts a copy of a vertex in each cell whose crossing lands on
// a shared corner (four at each pole of a sphere centred on a voxel): the
// mesh welds them, keeps no face of zero area, and stays closed and outward.
TEST(Mesh, NoCoincidentVerticesAndNoDegenerateFaces)
{
    for (const std::vector<Key>& keys :
         {std::vector<Key>{lone(Shape::Sphere, KernelType::Wyvill)}, mixedScene(), chapterSixPair(-1.0)}) {
        const double h = 0.25;
        const auto field = buildField(keys, h, {});
        MeshSettings settings;
        const Mesh mesh = extractMesh(*field, FieldSampler(keys), settings);
        std::vector<std::tuple<float, float, float>> points;
        for (const auto& p : mesh.points) points.emplace_back(p[0], p[1], p[2]);
        std::sort(points.begin(), points.end());
        EXPECT_EQ(std::adjacent_find(points.begin(), points.end()), points.end()) << "coincident vertices";
        const auto area = [&](const openvdb::Vec3s& a, const openvdb::Vec3s& b, const openvdb::Vec3s& c) {
            return (b - a).cross(c - a).length();
        };
        for (const auto& t : mesh.triangles)
            EXPECT_GT(area(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]), 0.0f);
        for (const auto& q : mesh.quads) {
            EXPECT_TRUE(q[0] != q[1] && q[1] != q[2] && q[2] != q[3] && q[3] != q[0] && q[0] != q[2] && q[1] != q[3]);
        }
        const MeshStats stats = measureMesh(mesh);
        EXPECT_TRUE(stats.closed());
        EXPECT_GT(stats.signedVolume, 0.0);
    }
}
