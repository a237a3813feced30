#include "softvdb/field/ParticleField.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace softvdb {

namespace {

/// The particles binned in a uniform grid of cells as wide as the largest
/// support, in cell order: a particle's neighbours within its support are in
/// the 27 cells around it.
class NeighbourGrid
{
public:
    NeighbourGrid(const std::vector<Vec3d>& positions, double cellSize)
        : mPositions(positions)
        , mCell(cellSize)
    {
        BBoxd bounds(positions.front(), positions.front());
        for (const Vec3d& p : positions) bounds.expand(p);
        mOrigin = bounds.min();
        for (int a = 0; a < 3; ++a) {
            const double cells = std::floor(bounds.extents()[a] / mCell) + 1.0;
            mDims[a] = std::int64_t(std::min(cells, 1e6));
        }
        // Cell indices overflow nothing: at most 10¹⁸ cells, in int64.
        std::vector<std::int64_t> cellOf(positions.size());
        for (std::size_t i = 0; i < positions.size(); ++i) cellOf[i] = flat(cellCoord(positions[i]));
        mOrder.resize(positions.size());
        std::iota(mOrder.begin(), mOrder.end(), 0u);
        std::stable_sort(mOrder.begin(), mOrder.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return cellOf[a] < cellOf[b]; });
        mCellIds.reserve(positions.size());
        for (std::size_t k = 0; k < mOrder.size(); ++k) {
            const std::int64_t c = cellOf[mOrder[k]];
            if (mCellIds.empty() || mCellIds.back() != c) {
                mCellIds.push_back(c);
                mCellStart.push_back(std::uint32_t(k));
            }
        }
        mCellStart.push_back(std::uint32_t(mOrder.size()));
    }

    /// Calls visit(j) for every particle in the 27 cells around x, in a
    /// fixed order (cells by index, particles by index within a cell).
    template <typename Visit> void forEachNear(const Vec3d& x, Visit&& visit) const
    {
        const std::array<std::int64_t, 3> c = cellCoord(x);
        for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dz = -1; dz <= 1; ++dz) {
                    const std::array<std::int64_t, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
                    if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= mDims[0] || n[1] >= mDims[1] || n[2] >= mDims[2]) {
                        continue;
                    }
                    const auto it = std::lower_bound(mCellIds.begin(), mCellIds.end(), flat(n));
                    if (it == mCellIds.end() || *it != flat(n)) continue;
                    const std::size_t cell = std::size_t(it - mCellIds.begin());
                    for (std::uint32_t k = mCellStart[cell]; k < mCellStart[cell + 1]; ++k) visit(mOrder[k]);
                }
    }

private:
    std::array<std::int64_t, 3> cellCoord(const Vec3d& p) const
    {
        std::array<std::int64_t, 3> c;
        for (int a = 0; a < 3; ++a)
            c[a] = std::clamp(std::int64_t(std::floor((p[a] - mOrigin[a]) / mCell)), std::int64_t(0), mDims[a] - 1);
        return c;
    }
    std::int64_t flat(const std::array<std::int64_t, 3>& c) const { return (c[0] * mDims[1] + c[1]) * mDims[2] + c[2]; }

    const std::vector<Vec3d>& mPositions;
    double mCell;
    Vec3d mOrigin{0.0};
    std::int64_t mDims[3] = {1, 1, 1};
    std::vector<std::uint32_t> mOrder;     // particle indices in cell order
    std::vector<std::int64_t> mCellIds;    // the occupied cells, ascending
    std::vector<std::uint32_t> mCellStart; // of each occupied cell in mOrder
};

double radiusOf(const Particles& p, const ParticleFieldSettings& s, std::size_t i)
{
    return p.radii.empty() ? *s.radius : double(p.radii[i]);
}

void checkParticles(const Particles& p, const ParticleFieldSettings& s)
{
    const std::string where = p.source.empty() ? "particles" : p.source;
    if (p.positions.size() > std::size_t(std::numeric_limits<std::uint32_t>::max())) {
        throw InputError(where + ": more than 2³² particles");
    }
    if (p.radii.empty()) {
        if (!s.radius) {
            throw InputError(where + " gives no radius per particle: give one with --particle-radius (or 'radius:')");
        }
        if (!(*s.radius >= kMinKeySize && *s.radius <= kMaxKeySize)) {
            throw InputError(where + ": the particle radius must be between 1e-06 and 1e+09 world units");
        }
    }
    if (!(s.supportRadii > 0.0 && std::isfinite(s.supportRadii) && s.supportRadii <= 100.0)) {
        throw InputError("the support radius must be between 0 and 100 particle radii");
    }
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
        if (!isFinite(p.positions[i]))
            throw InputError(where + ": particle " + std::to_string(i) + ": position is not finite");
        if (!p.radii.empty() && !(p.radii[i] > 0.0f && std::isfinite(p.radii[i]))) {
            throw InputError(where + ": particle " + std::to_string(i) + ": radius must be finite and > 0");
        }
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
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t j) {
        const Vec3d& x = particles.positions[j];
        double sum = 0.0;
        grid.forEachNear(x, [&](std::uint32_t k) {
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
        key.weight = volume * sigma / (s * s * s);
        if (!particles.colors.empty()) key.color = Vec3d(particles.colors[j]);
        if (!particles.velocities.empty()) key.velocity = Vec3d(particles.velocities[j]);
    });
    return keys;
}

} // namespace softvdb
