#pragma once
/// @file ParticleField.h
/// @brief A simulation's particles as soft objects: the SPH field splashsurf
/// reconstructs (its kernel.rs and dense_subdomains.rs),
///
///   Φ(x) = Σⱼ Vⱼ W(|x − xⱼ|),   W(r) = σ K(r²/s²),  ∫ W = 1,
///
/// with compact support s = supportRadii · r, and the particle volumes
/// Vⱼ = m/ρⱼ, ρⱼ = m Σₖ W(|xⱼ − xₖ|) (the particle itself included), so Φ ≈ 1
/// inside the fluid; or the rest volume Vⱼ = (2r)³. Each particle becomes a
/// sphere key of radius s and weight Vⱼ σ, so the band, exactness, meshing,
/// the level set and rendering apply to it as to any key. With the cubic
/// spline (the default) σ K = 8/(πs³)·πC(2r/s) is splashsurf's W exactly.
/// With anisotropy a particle's key is instead the ellipsoid of
/// ParticleAnisotropy.h (a superellipsoid of n = 2, the same volume, so the
/// same weight), at its smoothed centre; Vⱼ stay the spheres'.

#include "softvdb/core/Math.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/Key.h"
#include "softvdb/field/ParticleAnisotropy.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace softvdb {

/// The particles of one frame, as arrays (read from a file or given by a
/// binding). Optional arrays are empty or hold one entry per particle.
struct Particles
{
    std::vector<Vec3d> positions;  ///< world units
    std::vector<float> radii;      ///< per particle, world units; empty: the settings' radius
    std::vector<Vec3f> velocities; ///< world units per second
    std::vector<Vec3f> colors;     ///< linear RGB in [0, 1]
    std::vector<std::int64_t> ids;
    std::string source; ///< the file, for messages

    std::size_t size() const { return positions.size(); }
};

enum class ParticleVolume {
    Density, ///< Vⱼ = 1 / Σₖ W(|xⱼ − xₖ|): splashsurf's, Φ ≈ 1 inside
    Rest,    ///< Vⱼ = (2r)³: no neighbour pass
};

struct ParticleFieldSettings
{
    std::optional<double> radius; ///< r, world units; required for particles without radii
    double supportRadii = 4.0;    ///< s in radii (splashsurf's -l 2.0: s = 2·l·r)
    ParticleVolume volume = ParticleVolume::Density;
    KernelType kernel = KernelType::CubicSpline;
    /// Yu & Turk's anisotropic kernels (ParticleAnisotropy.h); nothing: spheres.
    std::optional<AnisotropySettings> anisotropy;
};

/// σ of a kernel: the factor that makes σ K(r²/s²) integrate to 1 over the
/// ball of radius s, for s = 1 (scale by 1/s³).
double kernelNormalization(const Kernel& kernel);

/// The keys of the particles' field, in particle order, and checks: a radius
/// is needed where the file has none; positions must be finite, radii finite
/// and > 0, the anisotropy's settings in range (InputError naming the source
/// and the particle's index). The
/// neighbour pass runs in parallel; each sum is taken in a fixed order, so
/// the keys do not depend on the thread count.
std::vector<Key> particleKeys(const Particles& particles, const ParticleFieldSettings& settings);

/// Φ's densities Σₖ W(|xⱼ − xₖ|) (1/Vⱼ), for tests and `info`.
std::vector<double> particleDensities(const Particles& particles, const ParticleFieldSettings& settings);

} // namespace softvdb
