#include "softvdb/render/Shading.h"

#include "softvdb/core/Libm.h"
#include "softvdb/render/Ground.h"

#include <algorithm>
#include <cmath>

namespace softvdb {

Shader::Shader(const RayScene& surfaces, const Ground& ground, std::vector<Light> lights,
               const ShadingSettings& settings)
    : mSurfaces(surfaces)
    , mGround(ground)
    , mLights(std::move(lights))
    , mSettings(settings)
{
    for (const Light& light : mLights) mHasSky = mHasSky || light.kind == Light::Kind::Sky;
}

namespace {

/// An orthonormal basis around a unit vector (Frisvad's construction,
/// branch-free but for one sign).
std::pair<Vec3d, Vec3d> basisAround(const Vec3d& n)
{
    const double sign = std::copysign(1.0, n[2]);
    const double a = -1.0 / (sign + n[2]);
    const double b = n[0] * n[1] * a;
    return {Vec3d(1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]), Vec3d(b, sign + n[1] * n[1] * a, -n[1])};
}

/// A stratified grid of at least `samples` cells, as for pixels.
std::pair<int, int> lightStrata(int samples)
{
    const int columns = int(std::ceil(std::sqrt(double(samples)) - 1e-9));
    return {columns, (samples + columns - 1) / columns};
}

/// A batch of sample directions' angles: u and φ drawn one sample after
/// another, in the order the samples take them, then sin φ and cos φ for
/// the whole batch in one libm::sinCos (the same bits as one by one, in
/// vector lanes).
struct SampleAngles
{
    static constexpr int kBatch = 8;
    double u[kBatch], phi[kBatch], sine[kBatch], cosine[kBatch];

    /// Samples [first, min(first + kBatch, end)), each drawn by draw(index,
    /// u, φ); returns how many.
    template <typename Draw> int draw(int first, int end, Draw&& drawOne)
    {
        const int count = std::min(kBatch, end - first);
        for (int n = 0; n < count; ++n) drawOne(first + n, u[n], phi[n]);
        libm::sinCos(phi, sine, cosine, std::size_t(count));
        return count;
    }

    /// draw() over a grid of columns × rows strata, each sample jittered in
    /// its cell: u along the rows, φ = 2π v along the columns.
    int drawStrata(int first, int columns, int rows, PixelRandom& random)
    {
        return draw(first, columns * rows, [&](int cell, double& u, double& phi) {
            const int j = cell / columns, i = cell % columns;
            u = (j + random.uniform()) / rows;
            phi = 2.0 * M_PI * ((i + random.uniform()) / columns);
        });
    }
};

} // namespace

int raysPerShadingPoint(const std::vector<Light>& lights, const ShadingSettings& settings)
{
    int rays = std::max(0, settings.ambientOcclusionSamples);
    for (const Light& light : lights) {
        if (light.kind == Light::Kind::Sky) {
            rays += lightStrata(light.samples).first * lightStrata(light.samples).second;
        } else if (settings.shadows) {
            rays += light.size > 0.0 ? lightStrata(light.samples).first * lightStrata(light.samples).second : 1;
        }
    }
    return rays;
}

void Shader::skyLight(const Light& sky, const Vec3d& origin, const Vec3d& normal, PixelRandom& random, Vec3d& received,
                      Vec3d& open) const
{
    const auto [t1, t2] = basisAround(normal);
    const auto [columns, rows] = lightStrata(sky.samples);
    const double weight = 1.0 / double(columns * rows);
    SampleAngles angles;
    const int cells = columns * rows;
    for (int first = 0; first < cells; first += SampleAngles::kBatch) {
        // Cosine-weighted over the hemisphere, one jittered ray per cell.
        const int count = angles.drawStrata(first, columns, rows, random);
        for (int n = 0; n < count; ++n) {
            const double u = angles.u[n], r = std::sqrt(u);
            const Vec3d d = t1 * (r * angles.cosine[n]) + t2 * (r * angles.sine[n]) + normal * std::sqrt(1.0 - u);
            const Vec3d radiance =
                (sky.groundColor + (sky.color - sky.groundColor) * (0.5 * (1.0 + d[1]))) * sky.intensity;
            open += radiance * weight;
            if (!occluded(Ray{origin, d}, INFINITY)) received += radiance * weight;
        }
    }
}

double Shader::softVisibility(const Light& light, const Vec3d& origin, const Vec3d& toLight, PixelRandom& random) const
{
    const auto [t1, t2] = basisAround(toLight);
    const auto [columns, rows] = lightStrata(light.samples);
    // The cap of the sun's angular radius.
    const double cosMax = light.kind == Light::Kind::Directional ? libm::cos(0.5 * light.size * M_PI / 180.0) : 1.0;
    int open = 0;
    SampleAngles angles;
    const int cells = columns * rows;
    for (int first = 0; first < cells; first += SampleAngles::kBatch) {
        const int count = angles.drawStrata(first, columns, rows, random);
        for (int n = 0; n < count; ++n) {
            const double u = angles.u[n];
            if (light.kind == Light::Kind::Directional) {
                // Uniform over the cap.
                const double cosTheta = 1.0 - u * (1.0 - cosMax),
                             sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
                const Vec3d d =
                    t1 * (sinTheta * angles.cosine[n]) + t2 * (sinTheta * angles.sine[n]) + toLight * cosTheta;
                if (!occluded(Ray{origin, d}, INFINITY)) ++open;
            } else {
                // Uniform over the disk of the sphere's radius facing the point.
                const double r = light.size * std::sqrt(u);
                const Vec3d target = light.position + t1 * (r * angles.cosine[n]) + t2 * (r * angles.sine[n]);
                const Vec3d offset = target - origin;
                const double distance = offset.length();
                if (!(distance > 0.0) || !occluded(Ray{origin, offset / distance}, distance)) ++open;
            }
        }
    }
    return double(open) / double(cells);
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
    const auto [t1, t2] = basisAround(normal);
    int open = 0;
    SampleAngles angles;
    for (int first = 0; first < samples; first += SampleAngles::kBatch) {
        const int count = angles.draw(first, samples, [&](int, double& u, double& phi) {
            // Cosine-weighted hemisphere direction.
            u = random.uniform();
            phi = 2.0 * M_PI * random.uniform();
        });
        for (int n = 0; n < count; ++n) {
            const double u = angles.u[n], r = std::sqrt(u);
            const Vec3d d = t1 * (r * angles.cosine[n]) + t2 * (r * angles.sine[n]) + normal * std::sqrt(1.0 - u);
            const Ray ray{point + normal * mSettings.rayOffset, d};
            if (!occluded(ray, mSettings.ambientOcclusionDistance)) ++open;
        }
    }
    return double(open) / double(samples);
}

Shader::Lighting Shader::light(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, bool glossy,
                               PixelRandom& random) const
{
    Lighting l;
    l.open = ambientOcclusion(point, normal, random);
    const double ambient = mHasSky ? 0.0 : mSettings.ambient;
    l.diffuse = Vec3d(ambient * l.open);
    l.unoccluded = Vec3d(ambient);
    l.ambient = l.diffuse;
    l.direct = l.unshadowed = l.specular = Vec3d(0.0);
    const Vec3d origin = point + normal * mSettings.rayOffset;
    for (const Light& light : mLights) {
        if (light.kind == Light::Kind::Sky) {
            Vec3d received(0.0), open(0.0);
            skyLight(light, origin, normal, random, received, open);
            l.diffuse += received;
            l.ambient += received;
            l.unoccluded += open;
            continue;
        }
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
        if (mSettings.shadows && light.size > 0.0) {
            // A soft light: scaled by the visible fraction of its disk or cone.
            const double visible = softVisibility(light, origin, toLight, random);
            if (!(visible > 0.0)) continue;
            irradiance *= visible;
        } else if (mSettings.shadows && occluded(Ray{origin, toLight}, distance)) {
            continue;
        }
        l.diffuse += irradiance * cosine;
        l.direct += irradiance * cosine;
        if (glossy) {
            const Vec3d half = (toLight + toViewer).unit();
            l.specular += irradiance * libm::pow(std::max(0.0, normal.dot(half)), mSettings.shininess);
        }
    }
    l.specular *= mSettings.specular;
    return l;
}

namespace {

Vec3d times(const Vec3d& a, const Vec3d& b) { return Vec3d(a[0] * b[0], a[1] * b[1], a[2] * b[2]); }

} // namespace

Vec3d Shader::shade(const Vec3d& point, const Vec3d& normal, const Vec3d& toViewer, const Vec3d& albedo, bool glossy,
                    PixelRandom& random) const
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
    parts.ambient = times(albedo, l.ambient);
    parts.diffuse = times(albedo, l.direct);
    parts.specular = l.specular;
    for (int c = 0; c < 3; ++c) parts.shadow[c] = l.unshadowed[c] > 0.0 ? 1.0 - l.direct[c] / l.unshadowed[c] : 0.0;
    parts.open = l.open;
    parts.shadowOpacity = shadowOpacityOf(l);
    return parts;
}

double Shader::shadowOpacityOf(const Lighting& l)
{
    const double total = l.unoccluded[0] + l.unoccluded[1] + l.unoccluded[2];
    if (!(total > 0.0)) return 0.0;
    return std::clamp(1.0 - (l.diffuse[0] + l.diffuse[1] + l.diffuse[2]) / total, 0.0, 1.0);
}

double Shader::shadowOpacity(const Vec3d& point, const Vec3d& normal, PixelRandom& random) const
{
    return shadowOpacityOf(light(point, normal, Vec3d(0.0), false, random));
}

} // namespace softvdb
