// The sky light and soft shadows against closed forms and an independent
// estimate: the irradiance of an open hemisphere of the sky's gradient, and
// the visible fraction of a sun disk behind a sphere.

#include "test_util.h"

#include <softvdb/core/Error.h>
#include <softvdb/render/Render.h>
#include <softvdb/scene/SceneReader.h>
#include <softvdb/scene/SceneWriter.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>
#include <sstream>

using namespace softvdb;
using namespace softvdb::test;

namespace {

/// A white sphere of surface radius 4 (Wyvill, radius 8) centred `height`
/// above the ground y = 0, seen straight down.
Scene sphereOverGround(double height, int resolution)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.axes = Vec3d(8.0);
    key.center = Vec3d(0.0, height, 0.0);
    key.color = Vec3d(1.0);
    Scene scene;
    scene.source = "lights";
    scene.voxelSize = 0.25;
    scene.keys = {key};
    scene.camera.specified = true;
    scene.camera.position = Vec3d(0.0, 90.0, 1e-3);
    scene.camera.lookAt = Vec3d(0.0);
    scene.camera.fovDegrees = 60.0;
    scene.camera.width = scene.camera.height = resolution;
    scene.ground.enabled = true;
    scene.render.ambient = 0.0;
    return scene;
}

/// The pixel whose centre sees a world point.
std::size_t pixelOf(const RenderResult& r, const Vec3d& p)
{
    const openvdb::Vec4d h = openvdb::Vec4d(p[0], p[1], p[2], 1.0) * r.camera.worldToNdc();
    return r.image.index(int(h[0] / h[3] * r.image.width), int(h[1] / h[3] * r.image.height));
}

/// The ground point a pixel's centre ray meets.
Vec3d groundSeenBy(const RenderResult& r, std::size_t pixel)
{
    const int x = int(pixel % r.image.width), y = int(pixel / r.image.width);
    const Ray ray = r.camera.ray(x + 0.5, y + 0.5);
    return ray.origin + ray.direction * (-ray.origin[1] / ray.direction[1]);
}

} // namespace

TEST(Lights, SkyOnAnOpenHemisphereIsItsClosedFormIrradiance)
{
    // A point facing up under an open sky receives the mean over cosine-
    // weighted directions of I (g + (c − g)(1 + μ)/2), μ = cos θ:
    // I (g/6 + 5c/6), since E[μ] = 2/3 under the cosine density 2μ.
    Scene scene = sphereOverGround(10.0, 96);
    Light sky;
    sky.kind = Light::Kind::Sky;
    sky.color = Vec3d(0.6, 0.7, 0.9);
    sky.groundColor = Vec3d(0.2, 0.15, 0.1);
    sky.intensity = 1.5;
    sky.samples = 64;
    scene.lights = {sky};
    scene.render.samples = 16;
    const RenderResult r = renderFrame(scene, 0, {});
    const Vec3d expected = (sky.groundColor / 6.0 + sky.color * (5.0 / 6.0)) * sky.intensity;
    // Sampling error: the radiance's spread over the hemisphere is
    // |c − g| I / √72 per ray; 1024 rays (16 pixel samples × 64), stratified,
    // bring it below 0.004 |c − g| I. The tolerance is 5 times that.
    const double tolerance = 5.0 * 0.004 * (sky.color - sky.groundColor).length() * sky.intensity;
    const std::size_t top = pixelOf(r, Vec3d(0.0, 14.0, 0.0));
    const std::size_t far = pixelOf(r, Vec3d(40.0, 0.0, 30.0));
    for (int c = 0; c < 3; ++c) {
        // The sphere's top (white) and far ground (0.5 grey), both open to the whole sky.
        EXPECT_NEAR(r.image.rgba[4 * top + c], expected[c], tolerance) << c;
        EXPECT_NEAR(r.image.rgba[4 * far + c], 0.5 * expected[c], 0.5 * tolerance) << c;
    }
    // Beside the sphere the sky is partly blocked (about a tenth of it, seen
    // from 6 off the axis): darker, not black.
    const std::size_t beside = pixelOf(r, Vec3d(6.0, 0.0, 0.0));
    EXPECT_LT(r.image.rgba[4 * beside], 0.97 * 0.5 * expected[0]);
    EXPECT_GT(r.image.rgba[4 * beside], 0.7 * 0.5 * expected[0]);
}

TEST(Lights, SoftShadowsMatchTheVisibleFractionOfTheSunDisk)
{
    // A sun at 45° with an angular diameter of 8°, the sphere 30 above the
    // ground: its shadow falls around x = 30, in the camera's view. The
    // ground's light is the visible fraction V of the sun's cap, estimated
    // here independently by 20000 rays against the analytic iso-sphere
    // (radius 4).
    const double height = 30.0, radius = 4.0, angle = 8.0;
    Scene scene = sphereOverGround(height, 160);
    Light sun;
    sun.direction = Vec3d(1.0, -1.0, 0.0).unit();
    const Vec3d toSun = -sun.direction;
    sun.size = angle;
    sun.samples = 1024;
    scene.lights = {sun};
    const RenderResult r = renderFrame(scene, 0, {});

    const double beta = 0.5 * angle * M_PI / 180.0;
    std::mt19937 random(3);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const auto visible = [&](const Vec3d& ground) {
        int open = 0;
        const int rays = 20000;
        for (int i = 0; i < rays; ++i) {
            const double cosTheta = 1.0 - uniform(random) * (1.0 - std::cos(beta));
            const double sinTheta = std::sqrt(1.0 - cosTheta * cosTheta), phi = 2.0 * M_PI * uniform(random);
            // Around the sun's direction: a basis (b1, b2, toSun).
            const Vec3d b1 = Vec3d(0.0, 0.0, 1.0), b2 = toSun.cross(b1);
            const Vec3d d = b1 * (sinTheta * std::cos(phi)) + b2 * (sinTheta * std::sin(phi)) + toSun * cosTheta;
            const Vec3d toCentre = Vec3d(0.0, height, 0.0) - ground;
            const double along = toCentre.dot(d);
            if (!(along > 0.0 && (toCentre - d * along).length() < radius)) ++open;
        }
        return double(open) / rays;
    };
    // The penumbra's geometric edges: where the sun's cap first and last
    // touches the sphere's silhouette, θ = γ ∓ β, θ the angle between the
    // sun and the sphere's centre and sin γ = r / (distance to the centre).
    int inPenumbra = 0;
    double worst = 0.0;
    for (double x = 20.0; x < 40.0; x += 0.25) {
        const std::size_t pixel = pixelOf(r, Vec3d(x, 0.0, 0.0));
        const Vec3d ground = groundSeenBy(r, pixel);
        // ρ_ground = 0.5, E cos = cos 45°, no ambient.
        const double got = r.image.rgba[4 * pixel] / (0.5 * std::sqrt(0.5));
        const double expected = visible(ground);
        worst = std::max(worst, std::abs(got - expected));
        const Vec3d toCentre = Vec3d(0.0, height, 0.0) - ground;
        const double theta = std::acos(toCentre.unit().dot(toSun)), gamma = std::asin(radius / toCentre.length());
        if (theta < gamma - beta) {
            EXPECT_EQ(got, 0.0) << "umbra at " << x;
        } else if (theta > gamma + beta) {
            EXPECT_NEAR(got, 1.0, 1e-6) << "full light at " << x;
        } else {
            ++inPenumbra;
        }
    }
    EXPECT_LT(worst, 0.03);    // 1024 stratified shadow rays
    EXPECT_GE(inPenumbra, 12); // about 2·42·β/cos 45° ≈ 8 wide along x: the check saw it
}

TEST(Lights, HardLightsAreUnchangedAndTheSkyRendersTheSameAtAnyThreadCount)
{
    Scene scene = sphereOverGround(10.0, 48);
    Light sun;
    sun.direction = Vec3d(0.3, -1.0, 0.2).unit();
    scene.lights = {sun};
    const Image hard = renderFrame(scene, 0, {}).image;
    Light sky;
    sky.kind = Light::Kind::Sky;
    sky.samples = 4;
    scene.lights = {sun, sky};
    scene.render.samples = 4;
    Image one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = renderFrame(scene, 0, {}).image;
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = renderFrame(scene, 0, {}).image;
    }
    EXPECT_TRUE(one.rgba == two.rgba);
    // The sky lights what the sun leaves in shadow.
    double hardSum = 0.0, skySum = 0.0;
    for (std::size_t i = 0; i < hard.depth.size(); ++i) hardSum += hard.rgba[4 * i];
    for (std::size_t i = 0; i < one.depth.size(); ++i) skySum += one.rgba[4 * i];
    EXPECT_GT(skySum, hardSum * 1.1);
    // A size of 0 is a hard light, the same bits as before sizes existed.
    Light zero = sun;
    zero.size = 0.0;
    zero.samples = 64;
    scene.lights = {zero};
    scene.render.samples = 1;
    EXPECT_TRUE(renderFrame(scene, 0, {}).image.rgba == hard.rgba);
}

TEST(Lights, SkyAndSoftLightsReadAndWriteBack)
{
    const Scene scene = parseSceneYaml(R"(
keys: [{shape: sphere, center: [0, 0, 0], radius: 1}]
lights:
  - {sky: {color: [0.5, 0.6, 0.9], ground_color: [0.3, 0.2, 0.1], intensity: 0.7, samples: 32}}
  - {direction: [0, -1, 0], angle: 1.5, samples: 8}
  - {position: [0, 10, 0], radius: 0.5}
)",
                                       "lights.yaml");
    ASSERT_EQ(scene.lights.size(), 3u);
    EXPECT_EQ(scene.lights[0].kind, Light::Kind::Sky);
    EXPECT_EQ(scene.lights[0].groundColor, Vec3d(0.3, 0.2, 0.1));
    EXPECT_EQ(scene.lights[0].samples, 32);
    EXPECT_EQ(scene.lights[1].size, 1.5);
    EXPECT_EQ(scene.lights[1].samples, 8);
    EXPECT_EQ(scene.lights[2].size, 0.5);
    EXPECT_EQ(scene.lights[2].samples, 16);
    std::ostringstream out;
    writeSceneYaml(out, scene, "");
    const Scene back = parseSceneYaml(out.str(), "back.yaml");
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(back.lights[i].kind, scene.lights[i].kind);
        EXPECT_EQ(back.lights[i].color, scene.lights[i].color);
        EXPECT_EQ(back.lights[i].groundColor, scene.lights[i].groundColor);
        EXPECT_EQ(back.lights[i].intensity, scene.lights[i].intensity);
        EXPECT_EQ(back.lights[i].size, scene.lights[i].size);
        EXPECT_EQ(back.lights[i].samples, scene.lights[i].samples);
    }
    const auto fails = [](const std::string& text) {
        return parseErrorField([&] { parseSceneYaml("keys: []\nlights:\n" + text, "bad.yaml"); });
    };
    EXPECT_EQ(fails("  - {sky: {}, direction: [0, -1, 0]}\n"), "lights[0]");
    EXPECT_EQ(fails("  - {sky: {colour: [1, 1, 1]}}\n"), "lights[0].sky.colour");
    EXPECT_EQ(fails("  - {sky: {}, intensity: 2}\n"), "lights[0].intensity");
    EXPECT_EQ(fails("  - {direction: [0, -1, 0], radius: 1}\n"), "lights[0].radius");
    EXPECT_EQ(fails("  - {position: [0, 1, 0], angle: 1}\n"), "lights[0].angle");
    EXPECT_EQ(fails("  - {direction: [0, -1, 0], angle: 91}\n"), "lights[0].angle");
    EXPECT_EQ(fails("  - {position: [0, 1, 0], radius: -1}\n"), "lights[0].radius");
    EXPECT_EQ(fails("  - {position: [0, 1, 0], samples: 1025}\n"), "lights[0].samples");
    EXPECT_EQ(fails("  - {sky: {samples: 0}}\n"), "lights[0].sky.samples");
}

TEST(Lights, ASceneWithoutLightsGetsAKeyLightAndADimSky)
{
    Scene scene = sphereOverGround(10.0, 64);
    scene.render.samples = 4;
    scene.render.ambient = kDefaultAmbient; // as a scene that does not set it
    scene.lights.clear();
    const RenderResult byDefault = renderFrame(scene, 0, {});
    Light key;
    key.direction = Vec3d(-0.5, -1.0, -0.3).unit();
    Light sky = skyLight();
    sky.intensity = 0.4;
    sky.samples = 8;
    scene.lights = {key, sky};
    EXPECT_TRUE(renderFrame(scene, 0, {}).image.rgba == byDefault.image.rgba);
    // The side turned from the key, and the ground in the shadow, get the
    // sky's light rather than black: a white point facing up and away from
    // the key receives 0.4 · (g/6 + 5c/6)-ish, less what the sphere hides.
    const Vec3d away = Vec3d(-0.9, 0.3, -0.3).unit(); // n·(−l) < 0: no key light
    ASSERT_LT(away.dot(-key.direction), 0.0);
    const std::size_t side = pixelOf(byDefault, Vec3d(0.0, 10.0, 0.0) + away * 4.0);
    EXPECT_LT(byDefault.image.depth[side], 1e9);
    EXPECT_GT(byDefault.image.rgba[4 * side + 2], 0.1);
    // The ground straight below the sphere along the key light's path.
    const Vec3d shadowed = Vec3d(0.0, 10.0, 0.0) + key.direction * (10.0 / -key.direction[1]);
    const std::size_t ground = pixelOf(byDefault, shadowed);
    const double shadowGround = byDefault.image.rgba[4 * ground + 1];
    EXPECT_GT(shadowGround, 0.06); // the old flat ambient gave ρ · 0.08 = 0.04 there
    EXPECT_LT(shadowGround, 0.25); // and still in shadow
    // A scene that sets its own ambient term keeps it, with the key light alone.
    scene.lights.clear();
    scene.render.ambient = 0.3;
    const RenderResult ownAmbient = renderFrame(scene, 0, {});
    scene.lights = {key};
    EXPECT_TRUE(renderFrame(scene, 0, {}).image.rgba == ownAmbient.image.rgba);
}

TEST(Lights, APointLightsPenumbraHasTheWidthItsRadiusGives)
{
    // A spherical light of radius 3 at (-40, 70, 0), the sphere (surface
    // radius 4) 30 above the ground: along the ground's x axis a point is
    // dark where the light's whole disk is behind the sphere, θ < γ − β,
    // fully lit where none of it is, θ > γ + β, and in the penumbra between
    // (θ the angle between the light's and the sphere's centres, γ and β
    // their angular radii). The render's dark, partial and lit stretches
    // must be those, to a pixel at their edges.
    const double height = 30.0, radius = 4.0, lightRadius = 3.0;
    Scene scene = sphereOverGround(height, 200);
    Light lamp;
    lamp.kind = Light::Kind::Point;
    lamp.position = Vec3d(-40.0, 70.0, 0.0);
    lamp.intensity = 5000.0;
    lamp.size = lightRadius;
    lamp.samples = 256;
    scene.lights = {lamp};
    const RenderResult r = renderFrame(scene, 0, {});
    enum class Lit { Dark, Partial, Full };
    struct Sample
    {
        double x;
        Lit expected, got;
    };
    std::vector<Sample> samples;
    const Vec3d centre(0.0, height, 0.0);
    for (double x = 8.0; x < 50.0; x += 0.05) { // beyond where the sphere hides the ground
        const std::size_t pixel = pixelOf(r, Vec3d(x, 0.0, 0.0));
        const Vec3d ground = groundSeenBy(r, pixel);
        const Vec3d toLight = lamp.position - ground, toCentre = centre - ground;
        const double theta = std::acos(toLight.unit().dot(toCentre.unit()));
        const double gamma = std::asin(radius / toCentre.length()), beta = std::asin(lightRadius / toLight.length());
        const Lit expected = theta < gamma - beta ? Lit::Dark : theta > gamma + beta ? Lit::Full : Lit::Partial;
        // The unshadowed light there: ρ E cos with ρ = 0.5.
        const double full = 0.5 * lamp.intensity / toLight.lengthSqr() * toLight.unit()[1];
        const double v = r.image.rgba[4 * pixel] / full;
        samples.push_back({ground[0], expected, v < 1e-3 ? Lit::Dark : v > 1.0 - 1e-3 ? Lit::Full : Lit::Partial});
    }
    std::vector<double> edges; // where the geometric class changes
    double expectedWidth = 0.0, gotWidth = 0.0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        if (i > 0 && samples[i].expected != samples[i - 1].expected) edges.push_back(samples[i].x);
        const double dx = i > 0 ? samples[i].x - samples[i - 1].x : 0.0;
        if (samples[i].expected == Lit::Partial) expectedWidth += dx;
        if (samples[i].got == Lit::Partial) gotWidth += dx;
    }
    ASSERT_EQ(edges.size(), 4u);                                    // lit, penumbra, umbra, penumbra, lit
    const double pixel = 2.0 * 90.0 * std::tan(M_PI / 6.0) / 200.0; // a pixel's width on the ground
    int checked = 0;
    for (const Sample& s : samples) {
        bool nearEdge = false;
        for (const double e : edges) nearEdge = nearEdge || std::abs(s.x - e) < 1.5 * pixel;
        if (nearEdge) continue;
        ++checked;
        EXPECT_EQ(int(s.got), int(s.expected)) << "at x = " << s.x;
    }
    EXPECT_GT(checked, 600);
    EXPECT_GT(expectedWidth, 20.0 * pixel); // both penumbras together span many pixels
    EXPECT_NEAR(gotWidth, expectedWidth, 4.0 * pixel);
}
