// The particle field against its formula summed by brute force: splashsurf's
// cubic spline W(r) = σ C(2r/s), σ = 8/s³ (its kernel.rs), and the volumes
// Vⱼ = 1 / Σₖ W(|xⱼ − xₖ|) (its density_map.rs), at random points, for
// every kernel (normalised to integrate to 1) and both volume modes.

#include <softvdb/field/FieldSampler.h>
#include <softvdb/field/ParticleField.h>

#include <gtest/gtest.h>

#include "test_util.h"

#include <cmath>
#include <random>

using namespace softvdb;
using softvdb::test::allKernels;

namespace {

/// splashsurf's cubic spline, written from its formula.
double splashsurfW(double r, double s)
{
    const double sigma = 8.0 / (s * s * s);
    const double q = 2.0 * r / s;
    if (q < 1.0) return sigma * (3.0 / (2.0 * M_PI)) * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
    if (q < 2.0) return sigma * (1.0 / (4.0 * M_PI)) * (2.0 - q) * (2.0 - q) * (2.0 - q);
    return 0.0;
}

Particles randomBlock(int count, std::uint32_t seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 0.5);
    Particles p;
    for (int i = 0; i < count; ++i) p.positions.emplace_back(u(rng), u(rng), u(rng));
    return p;
}

} // namespace

TEST(ParticleField, CubicSplineIsSplashsurfsKernel)
{
    const Kernel k(KernelType::CubicSpline);
    const double s = 0.1;
    for (double r = 0.0; r < s; r += s / 97.0) {
        const double ours = kernelNormalization(k) / (s * s * s) * k.value(r * r / (s * s));
        EXPECT_NEAR(ours, splashsurfW(r, s), 1e-12 * splashsurfW(0.0, s)) << r;
    }
}

TEST(ParticleField, EveryKernelIntegratesToOne)
{
    for (KernelType type : allKernels()) {
        const Kernel k(type);
        // ∫ σ K(r²) 4πr² dr over [0, 1] by the midpoint rule on 20000 shells.
        double sum = 0.0;
        constexpr int n = 20000;
        for (int i = 0; i < n; ++i) {
            const double r = (i + 0.5) / n;
            sum += kernelNormalization(k) * k.value(r * r) * 4.0 * M_PI * r * r / n;
        }
        EXPECT_NEAR(sum, 1.0, 1e-6) << kernelName(type);
    }
}

TEST(ParticleField, FieldIsTheSphSumByBruteForce)
{
    const Particles p = randomBlock(400, 3);
    const double r = 0.025, s = 4.0 * r;
    ParticleFieldSettings settings;
    settings.radius = r;
    for (ParticleVolume volume : {ParticleVolume::Density, ParticleVolume::Rest}) {
        settings.volume = volume;
        // Brute force: every pair.
        std::vector<double> v(p.size());
        for (std::size_t j = 0; j < p.size(); ++j) {
            double rho = 0.0;
            for (std::size_t k = 0; k < p.size(); ++k)
                rho += splashsurfW((p.positions[j] - p.positions[k]).length(), s);
            v[j] = volume == ParticleVolume::Density ? 1.0 / rho : 8.0 * r * r * r;
        }
        const FieldSampler field(particleKeys(p, settings));
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-0.1, 0.6);
        double largest = 0.0;
        for (int i = 0; i < 2000; ++i) {
            const Vec3d x(u(rng), u(rng), u(rng));
            double phi = 0.0;
            for (std::size_t j = 0; j < p.size(); ++j) phi += v[j] * splashsurfW((x - p.positions[j]).length(), s);
            EXPECT_NEAR(field.value(x), phi, 1e-12 * std::max(1.0, phi));
            largest = std::max(largest, phi);
        }
        EXPECT_GT(largest, 0.3); // the points meet the fluid
    }
}

TEST(ParticleField, DensitiesAreTheSumOverNeighboursItselfIncluded)
{
    const Particles p = randomBlock(300, 9);
    ParticleFieldSettings settings;
    settings.radius = 0.02;
    const std::vector<double> densities = particleDensities(p, settings);
    for (std::size_t j = 0; j < p.size(); ++j) {
        double rho = 0.0;
        for (std::size_t k = 0; k < p.size(); ++k) rho += splashsurfW((p.positions[j] - p.positions[k]).length(), 0.08);
        EXPECT_NEAR(densities[j], rho, 1e-12 * rho);
        EXPECT_GE(densities[j], splashsurfW(0.0, 0.08)); // the particle itself
    }
}

TEST(ParticleField, InsideAFilledLatticeTheFieldIsNearOne)
{
    // Particles on a cubic lattice of spacing 2r, as a fluid at rest: Φ ≈ 1
    // away from the boundary (to the kernel's discretisation error).
    Particles p;
    const double r = 0.025;
    for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j)
            for (int k = 0; k < 20; ++k) p.positions.emplace_back(2 * r * i, 2 * r * j, 2 * r * k);
    ParticleFieldSettings settings;
    settings.radius = r;
    const FieldSampler field(particleKeys(p, settings));
    EXPECT_NEAR(field.value(Vec3d(0.5, 0.5, 0.5)), 1.0, 0.02);
    EXPECT_LT(field.value(Vec3d(-0.2, 0.5, 0.5)), 1e-9);
}

TEST(ParticleField, KeysDoNotDependOnTheThreadCount)
{
    const Particles p = randomBlock(2000, 11);
    ParticleFieldSettings settings;
    settings.radius = 0.01;
    std::vector<Key> one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = particleKeys(p, settings);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = particleKeys(p, settings);
    }
    ASSERT_EQ(one.size(), two.size());
    for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i].weight, two[i].weight);
}

TEST(ParticleField, BadParticlesAreRefusedByIndex)
{
    Particles p = randomBlock(10, 1);
    p.source = "fluid.ply";
    ParticleFieldSettings settings;
    EXPECT_THROW(particleKeys(p, settings), InputError); // no radius anywhere
    settings.radius = 0.01;
    p.positions[7][1] = NAN;
    try {
        particleKeys(p, settings);
        FAIL() << "a NaN position was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("fluid.ply: particle 7: position is not finite"), std::string::npos)
            << e.what();
    }
    p.positions[7][1] = 0.0;
    p.radii.assign(10, 0.01f);
    p.radii[3] = -1.0f;
    EXPECT_THROW(particleKeys(p, settings), InputError);
    EXPECT_TRUE(particleKeys(Particles(), settings).empty()); // zero particles: a valid, empty field
}
