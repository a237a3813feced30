#include "softvdb/render/Shading.h"

#include "softvdb/render/Ground.h"

#include <algorithm>
#include <cmath>

namespace softvdb {

Shader::Shader(const RayScene& surfaces, const Ground& ground, std::vector<Light> lights,
               const ShadingSettings& settings)
    : mSurfaces(surfaces), mGround(ground), mLights(std::move(lights)), mSettings(settings)
{
}

bool Shader::occluded(const Ray& ray, double tMax) const
{
    if (groundDistance(mGround, ray) < tMax) return true;
    return mSurfaces.occluded(ray, 0.0, tMax);
}

double Shader::ambientOcclusion(const Vec3d& point, const Vec3d& normal, PixelRandom& random) const
{
    const int samples = mSettings.ambientOcclusionSamples;
    if (samples <= 0) return 1.0;
    // An orthonormal basis around n (Frisvad's construction, branch-free but for one sign).
    const double sign = std::copysign(1.0, normal[2]);
    const double a = -1.0 / (sign + normal[2]);
    const double b = normal[0] * normal[1] * a;
    const Vec3d t1(1.0 + sign * normal[0] * normal[0] * a, sign * b, -sign * normal[0]);
    const Vec3d t2(b, sign + normal[1] * normal[1] * a, -normal[1]);
    int open = 0;
    for (int i = 0; i < samples; ++i) {
        // Cosine-weighted hemisphere direction.
        const double u = random.uniform(), v = random.uniform();
        const double r = std::sqrt(u), phi = 2.0 * M_PI * v;
        const Vec3d d = t1 * (r * std::cos(phi)) + t2 * (r * std::sin(phi)) + normal * std::sqrt(1.0 - u);
        const Ray ray{point + normal * mSettings.rayOffset, d};
        if (!occluded(ray, mSettings.ambientOcclusionDistance)) ++open;
    }
    return double(open) / double(samples);
}

std::pair<Vec3d, Vec3d> Shader::light(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, bool glossy,
                                      bool occlusion, PixelRandom& random) const
{
    Vec3d diffuse(mSettings.ambient * (occlusion ? ambientOcclusion(point, normal, random) : 1.0));
    Vec3d specular(0.0);
    const Vec3d origin = point + normal * mSettings.rayOffset;
    for (const Light& light : mLights) {
        Vec3d toLight;
        double distance = INFINITY;
        Vec3d irradiance = light.color * light.intensity;
        if (light.kind == Light::Kind::Directional) {
            toLight = -light.direction;
        } else {
            const Vec3d offset = light.position - point;
            distance = offset.length();
            if (!(distance > 0.0)) continue;
            toLight = offset / distance;
            irradiance /= distance * distance;
        }
        const double cosine = normal.dot(toLight);
        if (cosine <= 0.0) continue;
        if (occlusion && mSettings.shadows && occluded(Ray{origin, toLight}, distance)) continue;
        diffuse += irradiance * cosine;
        if (glossy) {
            const Vec3d half = (toLight + toViewer).unit();
            specular += irradiance * std::pow(std::max(0.0, normal.dot(half)), mSettings.shininess);
        }
    }
    return {diffuse, specular * mSettings.specular};
}

Vec3d Shader::shade(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, const Vec3d& albedo,
                    bool glossy, PixelRandom& random) const
{
    const auto [diffuse, specular] = light(point, normal, toViewer, glossy, /*occlusion=*/true, random);
    return Vec3d(albedo[0] * diffuse[0], albedo[1] * diffuse[1], albedo[2] * diffuse[2]) + specular;
}

double Shader::shadowOpacity(const Vec3d& point, const Vec3d& normal, PixelRandom& random) const
{
    const Vec3d none(0.0);
    const Vec3d received = light(point, normal, none, false, /*occlusion=*/true, random).first;
    const Vec3d open = light(point, normal, none, false, /*occlusion=*/false, random).first;
    const double total = open[0] + open[1] + open[2];
    if (!(total > 0.0)) return 0.0;
    return std::clamp(1.0 - (received[0] + received[1] + received[2]) / total, 0.0, 1.0);
}

} // namespace softvdb
