#include "softvdb/field/ParticleAnisotropy.h"

#include "softvdb/field/Key.h"
#include "softvdb/field/NeighbourGrid.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace softvdb {

namespace {

/// The weighted neighbourhood of one particle: Σw, and the first and second
/// moments of the offsets d = xⱼ − xᵢ (offsets, not positions, so that the
/// covariance keeps its digits far from the origin).
struct Moments
{
    double weight = 0.0;
    Vec3d first{0.0};
    Mat3d second = Mat3d::zero();
    int neighbours = 0;
};

/// near(each) calls each(j) for the particles around i (NeighbourGrid).
template <typename Near>
Moments momentsOf(const std::vector<Vec3d>& positions, Near&& near, std::size_t i, double reach)
{
    Moments m;
    const Vec3d& x = positions[i];
    near([&](std::uint32_t j) {
        const Vec3d d = positions[j] - x;
        const double q2 = d.lengthSqr() / (reach * reach);
        if (!(q2 < 1.0)) return;
        const double q = std::sqrt(q2);
        const double w = 1.0 - q * q * q;
        m.weight += w;
        m.first += w * d;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) m.second(r, c) += w * d[r] * d[c];
        if (j != i) ++m.neighbours;
    });
    return m;
}

/// The principal axes of a covariance, largest eigenvalue first, as a
/// right-handed frame, and the eigenvalues (negative rounding clamped to 0).
std::pair<Mat3d, Vec3d> principalAxes(const Mat3d& covariance)
{
    // Scaled to unit trace: OpenVDB's Jacobi iteration stops on an absolute
    // tolerance, which must not depend on the scene's units.
    const double trace = covariance(0, 0) + covariance(1, 1) + covariance(2, 2);
    Mat3d q;
    Vec3d d;
    openvdb::math::diagonalizeSymmetricMatrix(covariance * (1.0 / trace), q, d);
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int a, int b) { return d[a] > d[b] || (d[a] == d[b] && a < b); });
    const Mat3d frame = rotationFromAxes(q.col(order[0]), q.col(order[1]));
    const Vec3d values(std::max(d[order[0]], 0.0), std::max(d[order[1]], 0.0), std::max(d[order[2]], 0.0));
    return {frame, values};
}

template <typename Near> ParticleEllipsoid ellipsoidOf(const std::vector<Vec3d>& positions, Near&& near, std::size_t i,
                                                       double support, const AnisotropySettings& settings)
{
    const Moments m = momentsOf(positions, near, i, settings.neighbourRadius * support);
    const Vec3d mean = m.first / m.weight; // the particle itself weighs 1
    ParticleEllipsoid e;
    e.neighbours = m.neighbours;
    e.center = positions[i] + settings.smoothing * mean;
    if (m.neighbours < settings.minNeighbours) return e;
    Mat3d covariance = m.second * (1.0 / m.weight);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) covariance(r, c) -= mean[r] * mean[c];
    // Neighbours (all but) on the particle spread nowhere: a sphere, and no
    // unit trace from a trace that underflows.
    if (!(covariance(0, 0) + covariance(1, 1) + covariance(2, 2) > 1e-24 * support * support)) return e;
    const auto [frame, sigma] = principalAxes(covariance);
    Vec3d clamped;
    for (int k = 0; k < 3; ++k) clamped[k] = std::max(sigma[k], sigma[0] / settings.maxRatio);
    const double scale = std::cbrt(clamped[0] * clamped[1] * clamped[2]);
    e.frame = frame;
    e.stretch = clamped / scale;
    return e;
}

} // namespace

std::string anisotropyProblem(const AnisotropySettings& s)
{
    if (!(s.neighbourRadius >= kMinNeighbourRadius && s.neighbourRadius <= kMaxNeighbourRadius))
        return "the neighbour radius must be between 0.01 and 10 supports";
    if (!(s.maxRatio >= 1.0 && s.maxRatio <= kMaxAxisRatio)) return "the largest axis ratio must be between 1 and 100";
    if (!(s.minNeighbours >= 0 && s.minNeighbours <= kMaxMinNeighbours))
        return "the least neighbour count must be between 0 and 100000";
    if (!(s.smoothing >= 0.0 && s.smoothing <= 1.0)) return "the centre smoothing must be between 0 and 1";
    return {};
}

std::vector<ParticleEllipsoid> anisotropicKernels(const std::vector<Vec3d>& positions,
                                                  const std::vector<double>& supports,
                                                  const AnisotropySettings& settings)
{
    std::vector<ParticleEllipsoid> ellipsoids(positions.size());
    if (positions.empty()) return ellipsoids;
    const double largest = *std::max_element(supports.begin(), supports.end());
    const NeighbourGrid grid(positions, settings.neighbourRadius * largest);
    grid.forEachWithNeighbours(
        [&](std::uint32_t i, auto&& near) { ellipsoids[i] = ellipsoidOf(positions, near, i, supports[i], settings); });
    return ellipsoids;
}

} // namespace softvdb
