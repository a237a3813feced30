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

Shader::Lighting Shader::light(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, bool glossy,
                               PixelRandom& random) const
{
    Lighting l;
    l.open = ambientOcclusion(point, normal, random);
    l.diffuse = Vec3d(mSettings.ambient * l.open);
    l.unoccluded = Vec3d(mSettings.ambient);
    l.direct = l.unshadowed = l.specular = Vec3d(0.0);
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
        l.unoccluded += irradiance * cosine;
        l.unshadowed += irradiance * cosine;
        if (mSettings.shadows && occluded(Ray{origin, toLight}, distance)) continue;
        l.diffuse += irradiance * cosine;
        l.direct += irradiance * cosine;
        if (glossy) {
            const Vec3d half = (toLight + toViewer).unit();
            l.specular += irradiance * std::pow(std::max(0.0, normal.dot(half)), mSettings.shininess);
        }
    }
    l.specular *= mSettings.specular;
    return l;
}

namespace {

Vec3d times(const Vec3d& a, const Vec3d& b) { return Vec3d(a[0] * b[0], a[1] * b[1], a[2] * b[2]); }

} // namespace

Vec3d Shader::shade(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, const Vec3d& albedo,
                    bool glossy, PixelRandom& random) const
{
    const Lighting l = light(point, normal, toViewer, glossy, random);
    return times(albedo, l.diffuse) + l.specular;
}

ShadeParts Shader::shadeParts(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, const Vec3d& albedo,
                              bool glossy, PixelRandom& random) const
{
    const Lighting l = light(point, normal, toViewer, glossy, random);
    ShadeParts parts;
    parts.color = times(albedo, l.diffuse) + l.specular;
    parts.ambient = albedo * (mSettings.ambient * l.open);
    parts.diffuse = times(albedo, l.direct);
    parts.specular = l.specular;
    for (int c = 0; c < 3; ++c) parts.shadow[c] = l.unshadowed[c] > 0.0 ? 1.0 - l.direct[c] / l.unshadowed[c] : 0.0;
    parts.open = l.open;
    return parts;
}

double Shader::shadowOpacity(const Vec3d& point, const Vec3d& normal, PixelRandom& random) const
{
    const Lighting l = light(point, normal, Vec3d(0.0), false, random);
    const double total = l.unoccluded[0] + l.unoccluded[1] + l.unoccluded[2];
    if (!(total > 0.0)) return 0.0;
    return std::clamp(1.0 - (l.diffuse[0] + l.diffuse[1] + l.diffuse[2]) / total, 0.0, 1.0);
}

} // namespace softvdb
