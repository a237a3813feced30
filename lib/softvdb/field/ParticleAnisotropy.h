#pragma once
/// @file ParticleAnisotropy.h
/// @brief Anisotropic particle kernels (Yu & Turk, "Reconstructing Surfaces of
/// Particle-Based Fluids Using Anisotropic Kernels", 2013): each particle's
/// spherical support becomes an ellipsoid of the same volume, stretched
/// along the spread of its neighbours, so a flat surface of jittered
/// particles meshes flat and a thin sheet stays thin.
///
/// For particle i with support s and neighbour radius rₙ = k·s, the weights
/// wᵢⱼ = 1 − (|xⱼ − xᵢ|/rₙ)³ within rₙ (the particle itself included) give
/// the weighted mean x̄ᵢ = Σ wᵢⱼ xⱼ / Σ wᵢⱼ and covariance
/// Cᵢ = Σ wᵢⱼ (xⱼ − x̄ᵢ)(xⱼ − x̄ᵢ)ᵀ / Σ wᵢⱼ, with eigenvalues σ₁ ≥ σ₂ ≥ σ₃.
/// Clamped to σ̃ₖ = max(σₖ, σ₁/kᵣ), they give the ellipsoid's half-axes
/// s·σ̃ₖ / (σ̃₁σ̃₂σ̃₃)^(1/3) along the eigenvectors: the longest at most kᵣ
/// times the shortest, and the volume of the sphere. A particle with fewer
/// than N neighbours stays a sphere. The centre moves to
/// (1 − λ) xᵢ + λ x̄ᵢ.

#include "softvdb/core/Math.h"

#include <string>
#include <vector>

namespace softvdb {

/// The ranges the parameters are held to (scene files, Python, the library).
inline constexpr double kMinNeighbourRadius = 0.01, kMaxNeighbourRadius = 10.0; // supports
inline constexpr double kMaxAxisRatio = 100.0;
inline constexpr int kMaxMinNeighbours = 100000;

/// Yu & Turk's parameters, with their defaults (docs/particles.md).
struct AnisotropySettings
{
    double neighbourRadius = 2.0; ///< rₙ in supports s
    double maxRatio = 4.0;        ///< kᵣ: the longest axis over the shortest, at most
    int minNeighbours = 25;       ///< N: fewer neighbours within rₙ keep the sphere
    double smoothing = 0.9;       ///< λ: how far the centre moves to the neighbours' mean
};

/// One particle's kernel: an ellipsoid of the sphere's volume.
struct ParticleEllipsoid
{
    Vec3d center{0.0};               ///< the smoothed centre
    Mat3d frame = Mat3d::identity(); ///< columns: the principal axes, longest first, right-handed
    Vec3d stretch{1.0};              ///< each half-axis over the support s; their product is 1
    int neighbours = 0;              ///< particles within rₙ, itself left out

    bool spherical() const { return stretch == Vec3d(1.0); }
};

/// What is wrong with the settings, in words for a message, or empty.
std::string anisotropyProblem(const AnisotropySettings& settings);

/// The ellipsoid of each particle, in particle order; `supports` holds each
/// particle's s (one entry a particle). Runs in parallel; each particle's
/// sums are taken in a fixed order, so the result does not depend on the
/// thread count.
std::vector<ParticleEllipsoid> anisotropicKernels(const std::vector<Vec3d>& positions,
                                                  const std::vector<double>& supports,
                                                  const AnisotropySettings& settings);

} // namespace softvdb
