#pragma once
/// @file Shading.h
/// @brief Surface and ground shading: Lambertian diffuse plus a Blinn–Phong
/// specular lobe, directional and point lights with hard shadows traced
/// through the RayScene, optional ambient occlusion.
///
/// Outgoing radiance at a point with albedo ρ (the blended key colour) and
/// normal n, for lights j with colour c_j, intensity I_j and direction l_j:
///   ρ · (k_a · AO + Σ_j E_j · max(0, n·l_j) · V_j) + k_s · Σ_j E_j · max(0, n·h_j)^e · V_j
/// with E_j = I_j c_j for a directional light and I_j c_j / d² for a point
/// light at distance d, V_j the shadow visibility (0 or 1, or the visible
/// fraction of a soft light), h_j the half vector. A sky light replaces
/// k_a · AO by the mean, over cosine-weighted rays that nothing blocks, of
/// its radiance I (g + (c − g)(1 + d_y)/2).

#include "softvdb/render/RayScene.h"
#include "softvdb/scene/Scene.h"

#include <cstdint>
#include <utility>

namespace softvdb {

struct ShadingSettings
{
    double ambient = 0.08;   ///< k_a
    double specular = 0.2;   ///< k_s (surfaces only; the ground is matte)
    double shininess = 40.0; ///< e
    bool shadows = true;
    int ambientOcclusionSamples = 0;
    double ambientOcclusionDistance = 1.0; ///< world units an occluder counts within
    double rayOffset = 1e-3;               ///< world units a secondary ray starts off the surface
};

/// A small deterministic generator, seeded from pixel coordinates so that
/// images do not depend on which thread rendered which pixel (SplitMix64).
class PixelRandom
{
public:
    PixelRandom(std::uint64_t x, std::uint64_t y, std::uint64_t sample)
        : mState((x * 0x9E3779B97F4A7C15ull) ^ (y * 0xC2B2AE3D27D4EB4Full) ^ (sample * 0x165667B19E3779F9ull))
    {}

    double uniform() ///< in [0, 1)
    {
        std::uint64_t z = (mState += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    }

private:
    std::uint64_t mState;
};

/// What a shaded point is made of, for the passes: `color` is what shade()
/// returns; ambient + diffuse + specular equal it up to rounding.
struct ShadeParts
{
    Vec3d color{0.0};
    Vec3d ambient{0.0};         ///< ρ · k_a · AO
    Vec3d diffuse{0.0};         ///< ρ · Σ E_j max(0, n·l_j) V_j
    Vec3d specular{0.0};        ///< k_s · Σ E_j max(0, n·h_j)^e V_j
    Vec3d shadow{0.0};          ///< per channel, 1 − Σ E cos V / Σ E cos (0 where no light arrives)
    double open = 1.0;          ///< AO's open fraction (1 without AO)
    double shadowOpacity = 0.0; ///< a shadow catcher's alpha here (see Shader::shadowOpacity)
};

/// The rays one shading point traces at most: ambient occlusion's, a sky's
/// (always, as they gather its light), and with shadows one a hard light and
/// a soft light's stratified samples.
int raysPerShadingPoint(const std::vector<Light>& lights, const ShadingSettings& settings);

class Shader
{
public:
    /// The ground, when enabled, occludes too (shadows and ambient occlusion).
    Shader(const RayScene& surfaces, const Ground& ground, std::vector<Light> lights, const ShadingSettings& settings);

    /// Radiance leaving `point` towards `toViewer` (unit).
    Vec3d shade(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, const Vec3d& albedo, bool glossy,
                PixelRandom& random) const;

    /// shade(), with its parts.
    ShadeParts shadeParts(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, const Vec3d& albedo,
                          bool glossy, PixelRandom& random) const;

    /// A shadow catcher's alpha at a ground point: 1 − (diffuse light
    /// received, with shadows and occlusion) / (the same unoccluded), summed
    /// over R, G and B. 0 in full light, 1 in full shadow; 0 where no light
    /// could arrive at all.
    double shadowOpacity(const Vec3d& point, const Vec3d& normal, PixelRandom& random) const;

private:
    /// The light at a point, summed in one fixed order so that shade() does
    /// not depend on which parts are asked for.
    struct Lighting
    {
        Vec3d diffuse;     ///< k_a · AO + Σ E cos V: the irradiance ρ multiplies
        Vec3d unoccluded;  ///< k_a + Σ E cos: the same with every shadow and AO ray open
        Vec3d direct;      ///< Σ E cos V
        Vec3d unshadowed;  ///< Σ E cos
        Vec3d specular;    ///< k_s Σ E (n·h)^e V
        Vec3d ambient;     ///< the part of `diffuse` from no light's direction: k_a · AO, or the sky
        double open = 1.0; ///< AO
    };
    /// The sky's share of a point's light: what arrives and what would with
    /// nothing in the way, each the mean over cosine-weighted rays of the
    /// sky's radiance (so ρ times it is the outgoing light).
    void skyLight(const Light& sky, const Vec3d& origin, const Vec3d& normal, PixelRandom& random, Vec3d& received,
                  Vec3d& open) const;
    /// The visible fraction of a soft light from a point: shadow rays to
    /// stratified points of its disk (point light) or directions of its cone
    /// (directional light).
    double softVisibility(const Light& light, const Vec3d& origin, const Vec3d& toLight, PixelRandom& random) const;
    Lighting light(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, bool glossy,
                   PixelRandom& random) const;
    static double shadowOpacityOf(const Lighting& l);
    double ambientOcclusion(const Vec3d& point, const Vec3d& normal, PixelRandom& random) const;
    bool occluded(const Ray& ray, double tMax) const;

    const RayScene& mSurfaces;
    Ground mGround;
    std::vector<Light> mLights;
    ShadingSettings mSettings;
    bool mHasSky = false; // a sky replaces the ambient term
};

} // namespace softvdb
