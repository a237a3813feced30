#include "softvdb/field/ParticleField.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"
#include "softvdb/field/NeighbourGrid.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace softvdb {

namespace {

/// A radius given (--particle-radius, a source's `radius:`) is every
/// particle's, the file's own radii only where none is given: the voxel
/// size r/2 follows the same rule (pipeline/ParticleScene.cpp).
double radiusOf(const Particles& p, const ParticleFieldSettings& s, std::size_t i)
{
    return s.radius ? *s.radius : double(p.radii[i]);
}

void checkParticles(const Particles& p, const ParticleFieldSettings& s)
{
    const std::string where = p.source.empty() ? "particles" : p.source;
    if (p.positions.size() > std::size_t(std::numeric_limits<std::uint32_t>::max())) {
        throw InputError(where + ": more than 2³² particles");
    }
    if (p.radii.empty() && !p.positions.empty() && !s.radius) { // zero particles need no radius
        throw InputError(where + " gives no radius per particle: give one with --particle-radius (or 'radius:')");
    }
    if (s.radius && !(*s.radius >= kMinKeySize && *s.radius <= kMaxKeySize)) {
        throw InputError(where + ": the particle radius must be between 1e-06 and 1e+09 world units");
    }
    if (!(s.supportRadii >= kMinSupportRadii && s.supportRadii <= kMaxSupportRadii)) {
        throw InputError(fmt::format("the support radius must be between {:g} and {:g} particle radii, got {:g}",
                                     kMinSupportRadii, kMaxSupportRadii, s.supportRadii));
    }
    if (s.anisotropy) {
        if (const std::string problem = anisotropyProblem(*s.anisotropy); !problem.empty())
            throw InputError(where + ": anisotropy: " + problem);
    }
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
        if (!isFinite(p.positions[i]))
            throw InputError(where + ": particle " + std::to_string(i) + ": position is not finite");
        // A file's radius is checked even where a radius given replaces it: it is a broken file.
        if (!p.radii.empty() && !(p.radii[i] > 0.0f && std::isfinite(p.radii[i]))) {
            throw InputError(where + ": particle " + std::to_string(i) + ": radius must be finite and > 0");
        }
        if (!p.colors.empty() && !isFinite(Vec3d(p.colors[i])))
            throw InputError(where + ": particle " + std::to_string(i) + ": colour is not finite");
        if (!p.velocities.empty() && !isFinite(Vec3d(p.velocities[i]))) {
            throw InputError(where + ": particle " + std::to_string(i) + ": velocity is not finite");
        }
    }
    const auto sized = [&](std::size_t n, const char* what) {
        if (n != 0 && n != p.positions.size()) throw InputError(where + ": " + what + " for some particles only");
    };
    sized(p.radii.size(), "radii");
    sized(p.velocities.size(), "velocities");
    sized(p.colors.size(), "colours");
    sized(p.ids.size(), "ids");
}

} // namespace

double kernelNormalization(const Kernel& kernel)
{
    // The cubic spline's σ in closed form (splashsurf's 8/s³ over C(0) = 1/π).
    if (kernel.type() == KernelType::CubicSpline) return 8.0 / M_PI;
    // 1 / (4π ∫₀¹ K(g²) g² dg), by Simpson's rule on 4096 intervals: the
    // kernels are smooth on [0, 1] (hermite's and the spline's third
    // derivative jump, so the error is below 10⁻¹²).
    constexpr int kIntervals = 4096;
    double sum = 0.0;
    for (int i = 0; i <= kIntervals; ++i) {
        const double g = double(i) / kIntervals;
        const double f = kernel.value(g * g) * g * g;
        sum += f * (i == 0 || i == kIntervals ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    const double integral = sum / (3.0 * kIntervals);
    return 1.0 / (4.0 * M_PI * integral);
}

std::vector<double> particleDensities(const Particles& particles, const ParticleFieldSettings& settings)
{
    checkParticles(particles, settings);
    const std::size_t n = particles.size();
    std::vector<double> densities(n, 0.0);
    if (n == 0) return densities;
    const Kernel kernel(settings.kernel);
    const double sigma = kernelNormalization(kernel);
    double largest = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        largest = std::max(largest, settings.supportRadii * radiusOf(particles, settings, i));
    const NeighbourGrid grid(particles.positions, largest);
    grid.forEachWithNeighbours([&](std::uint32_t j, auto&& near) {
        const Vec3d& x = particles.positions[j];
        double sum = 0.0;
        near([&](std::uint32_t k) {
            const double s = settings.supportRadii * radiusOf(particles, settings, k);
            const double q = (x - particles.positions[k]).lengthSqr() / (s * s);
            if (q < 1.0) sum += sigma / (s * s * s) * kernel.value(q);
        });
        densities[j] = sum;
    });
    return densities;
}

std::vector<Key> particleKeys(const Particles& particles, const ParticleFieldSettings& settings)
{
    const std::vector<double> densities =
        settings.volume == ParticleVolume::Density ? particleDensities(particles, settings) : std::vector<double>();
    if (settings.volume == ParticleVolume::Rest) checkParticles(particles, settings);
    const Kernel kernel(settings.kernel);
    const double sigma = kernelNormalization(kernel);
    std::vector<ParticleEllipsoid> ellipsoids;
    if (settings.anisotropy) {
        std::vector<double> supports(particles.size());
        for (std::size_t j = 0; j < supports.size(); ++j)
            supports[j] = settings.supportRadii * radiusOf(particles, settings, j);
        ellipsoids = anisotropicKernels(particles.positions, supports, *settings.anisotropy);
    }
    std::vector<Key> keys(particles.size());
    tbb::parallel_for(std::size_t(0), particles.size(), [&](std::size_t j) {
        const double r = radiusOf(particles, settings, j);
        const double s = settings.supportRadii * r;
        const double volume = settings.volume == ParticleVolume::Density ? 1.0 / densities[j] : 8.0 * r * r * r;
        Key& key = keys[j];
        key.shape = Shape::Sphere;
        key.kernel = kernel;
        key.center = particles.positions[j];
        key.axes = Vec3d(s);
        if (!ellipsoids.empty()) {
            const ParticleEllipsoid& e = ellipsoids[j];
            key.center = e.center;
            if (!e.spherical()) {
                key.shape = Shape::Superellipsoid;
                key.n = 2.0;
                key.worldFromLocal = e.frame;
                key.axes = s * e.stretch;
            }
        }
        // σ/(abc) normalises the kernel over the key's box: the ellipsoid's
        // axes multiply to s³ only to rounding.
        key.weight = volume * sigma / (key.axes[0] * key.axes[1] * key.axes[2]);
        if (!particles.colors.empty()) key.color = Vec3d(particles.colors[j]);
        if (!particles.velocities.empty()) key.velocity = Vec3d(particles.velocities[j]);
    });
    return keys;
}

} // namespace softvdb
