// Yu & Turk's anisotropic kernels against closed forms (a flat layer gives
// flat ellipsoids in its plane, a line gives needles along it) and against
// the weighted covariance summed by brute force; and the surfaces they make:
// a jittered pool's top flatter than the spheres', a thin sheet one sheet,
// a lone particle the sphere it was.

#include <softvdb/core/Error.h>
#include <softvdb/field/ParticleAnisotropy.h>
#include <softvdb/field/ParticleField.h>
#include <softvdb/pipeline/Exports.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

using namespace softvdb;

namespace {

/// A square lattice of spacing `d` in the plane through `origin` spanned by
/// the columns 0 and 1 of `frame`, `count` × `count` particles.
std::vector<Vec3d> layer(int count, double d, const Mat3d& frame, const Vec3d& origin)
{
    std::vector<Vec3d> p;
    for (int i = 0; i < count; ++i)
        for (int j = 0; j < count; ++j) p.push_back(origin + frame * Vec3d(i * d, j * d, 0.0));
    return p;
}

/// The weighted mean offset, covariance and neighbour count of particle i,
/// summed over every particle (no grid).
struct Brute
{
    Vec3d mean{0.0};
    Mat3d covariance = Mat3d::zero();
    int neighbours = 0;
};

Brute bruteForce(const std::vector<Vec3d>& p, std::size_t i, double rn)
{
    Brute b;
    double total = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
        const double r = (p[j] - p[i]).length();
        if (r >= rn) continue;
        const double w = 1.0 - std::pow(r / rn, 3.0);
        total += w;
        b.mean += w * p[j];
        if (j != i) ++b.neighbours;
    }
    b.mean = b.mean / total;
    for (std::size_t j = 0; j < p.size(); ++j) {
        const double r = (p[j] - p[i]).length();
        if (r >= rn) continue;
        const double w = 1.0 - std::pow(r / rn, 3.0);
        const Vec3d d = p[j] - b.mean;
        for (int r0 = 0; r0 < 3; ++r0)
            for (int c = 0; c < 3; ++c) b.covariance(r0, c) += w * d[r0] * d[c] / total;
    }
    b.mean -= p[i];
    return b;
}

Mesh meshOf(const Particles& particles, const ParticleFieldSettings& settings, double voxel)
{
    Scene scene;
    scene.magic = 0.6;
    scene.voxelSize = voxel;
    scene.keys = particleKeys(particles, settings);
    return meshFrame(scene, 0);
}

/// The number of connected pieces of a mesh and its Euler characteristic.
std::pair<int, long> topology(const Mesh& mesh)
{
    std::vector<std::uint32_t> parent(mesh.points.size());
    std::iota(parent.begin(), parent.end(), 0u);
    const auto find = [&](std::uint32_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    const auto face = [&](const std::vector<std::uint32_t>& v) {
        for (std::size_t k = 0; k < v.size(); ++k) {
            const std::uint32_t a = v[k], b = v[(k + 1) % v.size()];
            edges.insert({std::min(a, b), std::max(a, b)});
            parent[find(a)] = find(b);
        }
    };
    for (const auto& t : mesh.triangles) face({t[0], t[1], t[2]});
    for (const auto& q : mesh.quads) face({q[0], q[1], q[2], q[3]});
    std::set<std::uint32_t> roots;
    for (std::uint32_t v = 0; v < parent.size(); ++v) roots.insert(find(v));
    const long euler = long(mesh.points.size()) - long(edges.size()) + long(mesh.faceCount());
    return {int(roots.size()), euler};
}

const double kLayerStretch = std::cbrt(4.0); // σ̃ = (1, 1, 1/4) over (1/4)^(1/3)

} // namespace

TEST(ParticleAnisotropy, AFlatLayerGivesFlatEllipsoidsInItsPlane)
{
    const Mat3d frame = rotationFromDegrees(Vec3d(30.0, -20.0, 50.0));
    const double d = 0.2, s = 0.41; // rₙ = 2s = 4.1 spacings
    const std::vector<Vec3d> p = layer(25, d, frame, Vec3d(1.0, -2.0, 3.0));
    const std::vector<ParticleEllipsoid> e = anisotropicKernels(p, std::vector<double>(p.size(), s), {});
    const ParticleEllipsoid& middle = e[12 * 25 + 12];
    EXPECT_EQ(middle.neighbours, 48); // lattice points with i² + j² ≤ 16 but the particle itself
    EXPECT_NEAR(middle.stretch[0], kLayerStretch, 1e-9);
    EXPECT_NEAR(middle.stretch[1], kLayerStretch, 1e-9);
    EXPECT_NEAR(middle.stretch[2], 1.0 / (kLayerStretch * kLayerStretch), 1e-9);
    // The short axis is the layer's normal; the frame is right-handed.
    EXPECT_NEAR(std::abs(middle.frame.col(2).dot(frame.col(2))), 1.0, 1e-9);
    EXPECT_NEAR(middle.frame.det(), 1.0, 1e-12);
    // Its neighbours are symmetric about it: the centre stays.
    EXPECT_NEAR((middle.center - p[12 * 25 + 12]).length(), 0.0, 1e-12);
    // A corner's neighbours lie on one side: its centre moves λ of the way
    // to their weighted mean, within the layer.
    const Brute corner = bruteForce(p, 0, 2.0 * s);
    EXPECT_NEAR((e[0].center - (p[0] + 0.9 * corner.mean)).length(), 0.0, 1e-12);
    EXPECT_NEAR(frame.col(2).dot(e[0].center - p[0]), 0.0, 1e-12);
}

TEST(ParticleAnisotropy, ALineGivesNeedlesAlongIt)
{
    const Vec3d along = Vec3d(1.0, 2.0, -0.5).unit();
    std::vector<Vec3d> p;
    for (int i = 0; i < 31; ++i) p.push_back(Vec3d(0.3, 0.1, 0.2) + along * (0.1 * i));
    AnisotropySettings settings;
    settings.minNeighbours = 8; // a line has 4 neighbours each side within rₙ = 4.4 spacings
    const std::vector<ParticleEllipsoid> e = anisotropicKernels(p, std::vector<double>(p.size(), 0.22), settings);
    const ParticleEllipsoid& middle = e[15];
    EXPECT_EQ(middle.neighbours, 8);
    // σ̃ = (1, 1/4, 1/4), over (1/16)^(1/3).
    EXPECT_NEAR(middle.stretch[0], std::cbrt(16.0), 1e-9);
    EXPECT_NEAR(middle.stretch[1], std::cbrt(16.0) / 4.0, 1e-9);
    EXPECT_NEAR(middle.stretch[2], std::cbrt(16.0) / 4.0, 1e-9);
    EXPECT_NEAR(std::abs(middle.frame.col(0).dot(along)), 1.0, 1e-9);
    // The default needs 25 neighbours: the line stays spheres.
    for (const ParticleEllipsoid& sphere : anisotropicKernels(p, std::vector<double>(p.size(), 0.22), {}))
        EXPECT_TRUE(sphere.spherical());
}

TEST(ParticleAnisotropy, EllipsoidsAreTheWeightedCovarianceByBruteForce)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vec3d> p;
    // A slab thinner in z, so the spread is anisotropic but not clamped everywhere.
    for (int i = 0; i < 600; ++i) p.emplace_back(u(rng), 0.6 * u(rng), 0.25 * u(rng));
    std::vector<double> supports(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) supports[i] = 0.1 + 0.05 * u(rng);
    AnisotropySettings settings;
    settings.maxRatio = 3.0;
    settings.smoothing = 0.5;
    const std::vector<ParticleEllipsoid> e = anisotropicKernels(p, supports, settings);
    int checked = 0;
    for (std::size_t i = 0; i < p.size(); i += 7) {
        const Brute b = bruteForce(p, i, 2.0 * supports[i]);
        EXPECT_EQ(e[i].neighbours, b.neighbours) << i;
        EXPECT_NEAR((e[i].center - (p[i] + 0.5 * b.mean)).length(), 0.0, 1e-12) << i;
        if (b.neighbours < 25) {
            EXPECT_TRUE(e[i].spherical()) << i;
            continue;
        }
        ++checked;
        const double scale = b.covariance(0, 0) + b.covariance(1, 1) + b.covariance(2, 2);
        Vec3d sigma;
        for (int k = 0; k < 3; ++k) {
            const Vec3d axis = e[i].frame.col(k);
            sigma[k] = axis.dot(b.covariance * axis);
            // Each axis is an eigenvector of the covariance.
            EXPECT_LT((b.covariance * axis - sigma[k] * axis).length(), 1e-9 * scale) << i << " axis " << k;
        }
        EXPECT_GE(sigma[0], sigma[1]);
        EXPECT_GE(sigma[1], sigma[2]);
        Vec3d clamped;
        for (int k = 0; k < 3; ++k) clamped[k] = std::max(sigma[k], sigma[0] / 3.0);
        const Vec3d expected = clamped / std::cbrt(clamped[0] * clamped[1] * clamped[2]);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[i].stretch[k], expected[k], 1e-8) << i << " axis " << k;
        EXPECT_NEAR(e[i].stretch[0] * e[i].stretch[1] * e[i].stretch[2], 1.0, 1e-12);
        EXPECT_LE(e[i].stretch[0] / e[i].stretch[2], 3.0 * (1.0 + 1e-12));
    }
    EXPECT_GT(checked, 40);
}

TEST(ParticleAnisotropy, KeysKeepTheSpheresVolumeAndDoNotDependOnTheThreadCount)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 0.6);
    Particles p;
    for (int i = 0; i < 3000; ++i) p.positions.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    ParticleFieldSettings settings;
    settings.radius = 0.02;
    const std::vector<Key> spheres = particleKeys(p, settings);
    settings.anisotropy = AnisotropySettings{};
    std::vector<Key> one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = particleKeys(p, settings);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = particleKeys(p, settings);
    }
    int stretched = 0;
    for (std::size_t i = 0; i < one.size(); ++i) {
        EXPECT_EQ(one[i].center, two[i].center);
        EXPECT_EQ(one[i].axes, two[i].axes);
        EXPECT_EQ(one[i].worldFromLocal, two[i].worldFromLocal);
        EXPECT_EQ(one[i].weight, two[i].weight);
        EXPECT_NO_THROW(one[i].validate());
        // The ellipsoid's kernel integrates to the sphere's: the same weight.
        EXPECT_NEAR(one[i].weight, spheres[i].weight, 1e-12 * spheres[i].weight);
        if (one[i].shape == Shape::Superellipsoid) {
            ++stretched;
            EXPECT_EQ(one[i].n, 2.0);
            EXPECT_NEAR(one[i].axes[0] * one[i].axes[1] * one[i].axes[2], std::pow(0.08, 3.0), 1e-15);
        } else {
            EXPECT_EQ(one[i].shape, Shape::Sphere);
        }
    }
    EXPECT_GT(stretched, 1000);
}

TEST(ParticleAnisotropy, BadSettingsAreRefused)
{
    Particles p;
    p.source = "pool.ply";
    p.positions = {Vec3d(0.0)};
    ParticleFieldSettings settings;
    settings.radius = 0.1;
    for (const auto& bad : {AnisotropySettings{0.0, 4.0, 25, 0.9}, AnisotropySettings{2.0, 0.5, 25, 0.9},
                            AnisotropySettings{2.0, 4.0, -1, 0.9}, AnisotropySettings{2.0, 4.0, 25, 1.5},
                            AnisotropySettings{std::nan(""), 4.0, 25, 0.9}}) {
        settings.anisotropy = bad;
        try {
            particleKeys(p, settings);
            ADD_FAILURE() << "accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("pool.ply: anisotropy: "), std::string::npos) << e.what();
        }
    }
}

TEST(ParticleAnisotropy, AJitteredPoolsTopIsAtLeastTwiceAsFlat)
{
    // A pool of 24 × 24 × 6 particles 2r apart, each moved by up to ±0.3 of
    // the spacing: the top surface's height varies with the particles under
    // it; the ellipsoids spread along the surface and average it out.
    const double r = 0.05, d = 2.0 * r;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> jitter(-0.3 * d, 0.3 * d);
    Particles p;
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 24; ++j)
            for (int k = 0; k < 6; ++k)
                p.positions.emplace_back(i * d + jitter(rng), j * d + jitter(rng), k * d + jitter(rng));
    ParticleFieldSettings settings;
    settings.radius = r;
    const auto topRms = [&](const Mesh& mesh) {
        std::vector<double> heights;
        for (std::size_t v = 0; v < mesh.points.size(); ++v) {
            const Vec3d x(mesh.points[v]);
            // The top, away from the walls by four spacings.
            if (mesh.normals[v][2] > 0.5 && x[2] > 3.0 * d && x[0] > 4.0 * d && x[0] < 19.0 * d && x[1] > 4.0 * d
                && x[1] < 19.0 * d) {
                heights.push_back(x[2]);
            }
        }
        EXPECT_GT(heights.size(), 1000u);
        const double mean = std::accumulate(heights.begin(), heights.end(), 0.0) / double(heights.size());
        double sum = 0.0;
        for (double h : heights) sum += (h - mean) * (h - mean);
        return std::sqrt(sum / double(heights.size()));
    };
    const double spheres = topRms(meshOf(p, settings, r / 2.0));
    settings.anisotropy = AnisotropySettings{};
    const double ellipsoids = topRms(meshOf(p, settings, r / 2.0));
    RecordProperty("spheres_rms", std::to_string(spheres));
    RecordProperty("ellipsoids_rms", std::to_string(ellipsoids));
    std::printf("top RMS height: spheres %.5f, anisotropic %.5f (%.2fx)\n", spheres, ellipsoids, spheres / ellipsoids);
    EXPECT_LE(ellipsoids, 0.5 * spheres);
}

TEST(ParticleAnisotropy, AOneParticleThickSheetStaysOneSheet)
{
    // A sheet of 30 × 30 particles 2r apart, tilted, each moved by up to
    // ±0.2 of the spacing in the plane and ±0.1 across it.
    const double r = 0.05, d = 2.0 * r;
    const Mat3d frame = rotationFromDegrees(Vec3d(20.0, 35.0, 0.0));
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Particles p;
    for (const Vec3d& x : layer(30, d, frame, Vec3d(0.0)))
        p.positions.push_back(x + frame * Vec3d(0.2 * d * u(rng), 0.2 * d * u(rng), 0.1 * d * u(rng)));
    ParticleFieldSettings settings;
    settings.radius = r;
    settings.anisotropy = AnisotropySettings{};
    const Mesh mesh = meshOf(p, settings, r / 2.0);
    ASSERT_GT(mesh.faceCount(), 0u);
    const auto [pieces, euler] = topology(mesh);
    EXPECT_EQ(pieces, 1);
    EXPECT_EQ(euler, 2); // a closed surface without holes through it
    // And it is a sheet: thin across, as wide as the particles.
    double across = 0.0;
    for (const auto& x : mesh.points) across = std::max(across, std::abs(frame.col(2).dot(Vec3d(x))));
    EXPECT_LT(across, 2.0 * r);
}

TEST(ParticleAnisotropy, ALoneParticleStaysItsSphere)
{
    Particles p;
    p.positions = {Vec3d(0.3, -0.2, 0.1)};
    ParticleFieldSettings settings;
    settings.radius = 0.1;
    const Mesh sphere = meshOf(p, settings, 0.02);
    settings.anisotropy = AnisotropySettings{};
    const std::vector<Key> keys = particleKeys(p, settings);
    ASSERT_EQ(keys.size(), 1u);
    EXPECT_EQ(keys[0].shape, Shape::Sphere);
    EXPECT_EQ(keys[0].center, p.positions[0]);
    const Mesh alone = meshOf(p, settings, 0.02);
    ASSERT_GT(alone.points.size(), 100u);
    EXPECT_EQ(alone.points, sphere.points);
    EXPECT_EQ(alone.quads, sphere.quads);
    EXPECT_EQ(alone.triangles, sphere.triangles);
}
