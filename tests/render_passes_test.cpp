// The EXR passes beside the beauty: each against what it must equal (the
// camera ray, the key colours, the beauty's own sum, the closed-form shadow),
// the Cryptomatte layer read back from the file as a compositor reads it,
// and the beauty unchanged by asking for passes.

#include "test_util.h"

#include <softvdb/core/Error.h>
#include <softvdb/pipeline/Exports.h>
#include <softvdb/render/Cryptomatte.h>
#include <softvdb/render/Render.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

using namespace softvdb;
using namespace softvdb::test;

namespace {

std::string tempPath(const std::string& name) { return test::tempPath("render_passes", name); }

/// Two coloured spheres, one carved by a negative key, over a ground, lit by
/// a sun along (1, -1, 0) and seen from above and in front.
Scene passScene(int samples)
{
    Key red = lone(Shape::Sphere, KernelType::Wyvill);
    red.axes = Vec3d(8.0);
    red.center = Vec3d(-5.0, 6.0, 0.0);
    red.color = Vec3d(0.9, 0.1, 0.1);
    red.id = "red";
    Key blue = red;
    blue.center = Vec3d(5.0, 6.0, 0.0);
    blue.color = Vec3d(0.1, 0.2, 0.9);
    blue.id = "blue";
    Key hole = lone(Shape::Superellipsoid, KernelType::Quartic, 0.8);
    hole.axes = Vec3d(2.0, 2.0, 2.0);
    hole.center = Vec3d(5.0, 9.0, 3.0);
    hole.sign = -1.0; // no id: it is key_2
    Scene scene;
    scene.source = "passes";
    scene.voxelSize = 0.25;
    scene.keys = {red, blue, hole};
    scene.camera.specified = true;
    scene.camera.position = Vec3d(0.0, 30.0, 40.0);
    scene.camera.lookAt = Vec3d(0.0, 3.0, 0.0);
    scene.camera.fovDegrees = 45.0;
    scene.camera.width = 96;
    scene.camera.height = 64;
    scene.render.samples = samples;
    scene.ground.enabled = true;
    Light sun;
    sun.direction = Vec3d(1.0, -1.0, 0.0).unit();
    scene.lights = {sun};
    scene.render.passes = allRenderPasses();
    return scene;
}

const ImageLayer& layerOf(const Image& image, const std::string& name)
{
    for (const ImageLayer& layer : image.layers) {
        if (layer.name == name) return layer;
    }
    throw std::runtime_error("no layer " + name);
}

} // namespace

TEST(RenderPasses, PositionAlbedoFieldAndShadowAtOneSample)
{
    const Scene scene = passScene(1);
    const RenderResult r = renderFrame(scene, 0, {});
    const Image& image = r.image;
    const ImageLayer& p = layerOf(image, "P");
    const ImageLayer& albedo = layerOf(image, "albedo");
    const ImageLayer& field = layerOf(image, "field");
    const ImageLayer& shadow = layerOf(image, "shadow");
    const ImageLayer& ao = layerOf(image, "AO");
    EXPECT_TRUE(p.fullFloat);
    EXPECT_EQ(p.channels, (std::vector<std::string>{"X", "Y", "Z"}));
    int surface = 0, groundLit = 0, groundShadowed = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const std::size_t i = image.index(x, y);
            if (image.rgba[4 * i + 3] == 0.0f) continue;
            // P lies on the pixel centre's ray, at the depth Z.
            const Vec3d point(p.data[3 * i], p.data[3 * i + 1], p.data[3 * i + 2]);
            const Ray ray = r.camera.ray(x + 0.5, y + 0.5);
            const Vec3d off = point - ray.origin;
            EXPECT_LT((off - ray.direction * off.dot(ray.direction)).length(), 1e-4 * off.length()) << x << "," << y;
            EXPECT_NEAR(r.camera.depth(point), image.depth[i], 1e-5 * image.depth[i]);
            EXPECT_EQ(ao.data[3 * i], 1.0f); // no AO rays: all open
            if (point[1] > 1e-3) {
                ++surface;
                // On the surface F = M, to the march's tolerance.
                EXPECT_NEAR(field.data[i], 0.5, 1e-4) << x << "," << y;
                // Far from the seam, a lone key's own colour.
                const Key& key = point[0] < -6.0 ? scene.keys[0] : point[0] > 6.0 ? scene.keys[1] : scene.keys[0];
                if (std::abs(point[0]) > 6.0 && point[1] > 4.0 && std::abs(point[2] - 3.0) > 4.0) {
                    for (int c = 0; c < 3; ++c) EXPECT_NEAR(albedo.data[3 * i + c], key.color[c], 1e-3);
                }
            } else {
                // The ground: its colour, and shadow 1 or 0 (one sun, hard shadows).
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(albedo.data[3 * i + c], scene.ground.color[c], 1e-3);
                const float s = shadow.data[3 * i];
                EXPECT_TRUE(s == 0.0f || s == 1.0f) << s;
                (s == 1.0f ? groundShadowed : groundLit) += 1;
            }
        }
    }
    EXPECT_GT(surface, 250);
    EXPECT_GT(groundShadowed, 100);
    EXPECT_GT(groundLit, 100);
}

TEST(RenderPasses, DiffuseSpecularAndAmbientSumToTheBeauty)
{
    Scene scene = passScene(4);
    scene.render.ambientOcclusionSamples = 4;
    scene.render.ambient = 0.3;
    const Image image = renderFrame(scene, 0, {}).image;
    const ImageLayer& diffuse = layerOf(image, "diffuse");
    const ImageLayer& specular = layerOf(image, "specular");
    const ImageLayer& ambient = layerOf(image, "ambient");
    const ImageLayer& ao = layerOf(image, "AO");
    double worst = 0.0, specularSum = 0.0, occluded = 0.0;
    for (std::size_t i = 0; i < image.depth.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const double sum = double(diffuse.data[3 * i + c]) + specular.data[3 * i + c] + ambient.data[3 * i + c];
            worst = std::max(worst, std::abs(sum - image.rgba[4 * i + c]));
            specularSum += specular.data[3 * i + c];
        }
        occluded += image.rgba[4 * i + 3] - ao.data[3 * i];
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(specularSum, 1.0); // the highlight is there, and in its own pass
    EXPECT_GT(occluded, 1.0);    // AO darkens somewhere (where the spheres meet the ground)
}

TEST(RenderPasses, BeautyIsTheSameWithAndWithoutPasses)
{
    Scene with = passScene(4);
    with.render.ambientOcclusionSamples = 2;
    Scene without = with;
    without.render.passes.clear();
    const Image a = renderFrame(with, 0, {}).image;
    const Image b = renderFrame(without, 0, {}).image;
    EXPECT_TRUE(a.rgba == b.rgba);
    EXPECT_TRUE(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0); // +inf too
    EXPECT_TRUE(a.normal == b.normal);
    EXPECT_TRUE(b.layers.empty());
    // A matte ground's passes read the same AO rays as its alpha.
    with.ground.matte = without.ground.matte = true;
    EXPECT_TRUE(renderFrame(with, 0, {}).image.rgba == renderFrame(without, 0, {}).image.rgba);
}

TEST(RenderPasses, MurmurHashAndTheIdConversion)
{
    // MurmurHash3_x86_32 reference values (seed 0).
    EXPECT_EQ(cryptomatteHash(""), 0u);
    EXPECT_EQ(cryptomatteHash("hello"), 0x248bfa47u);
    EXPECT_EQ(cryptomatteHash("The quick brown fox jumps over the lazy dog"), 0x2e4ff723u);
    // The id keeps sign and mantissa and is always a normal float.
    for (const char* name : {"red", "blue", "key_2", "ground", "", "seg1.ring3"}) {
        const float id = cryptomatteId(name);
        EXPECT_TRUE(std::isnormal(id)) << name;
        std::uint32_t bits;
        std::memcpy(&bits, &id, 4);
        EXPECT_EQ(bits & 0x807fffffu, cryptomatteHash(name) & 0x807fffffu) << name;
        EXPECT_EQ(cryptomatteHex(id).size(), 8u);
    }
    // "" hashes to 0: exponent 0 clamps to 1.
    std::uint32_t bits;
    const float zero = cryptomatteId("");
    std::memcpy(&bits, &zero, 4);
    EXPECT_EQ(bits, 1u << 23);
}

TEST(RenderPasses, CryptomatteCoveragesSumToAlphaInTheFile)
{
    const Scene scene = passScene(9);
    const std::string path = tempPath("crypto.exr");
    renderFrameToExr(scene, 0, path, {});

    // Read back as a compositor does: the header names the layer and its
    // manifest, the rank channels are float (id, coverage) pairs.
    Imf::InputFile file(path.c_str());
    const Imf::Header& header = file.header();
    std::map<std::string, std::string> meta;
    for (auto it = header.begin(); it != header.end(); ++it) {
        const std::string name = it.name();
        if (name.rfind("cryptomatte/", 0) != 0) continue;
        meta[name.substr(name.rfind('/') + 1)] = static_cast<const Imf::StringAttribute&>(it.attribute()).value();
        EXPECT_EQ(name.substr(12, 7), fmt::format("{:08x}", cryptomatteHash("CryptoKey")).substr(0, 7));
    }
    EXPECT_EQ(meta["name"], "CryptoKey");
    EXPECT_EQ(meta["hash"], "MurmurHash3_32");
    EXPECT_EQ(meta["conversion"], "uint32_to_float32");
    std::map<std::uint32_t, std::string> names; // id bits → name, from the manifest
    for (const char* name : {"red", "blue", "key_2", "ground"}) {
        const std::string entry = fmt::format("\"{}\":\"{}\"", name, cryptomatteHex(cryptomatteId(name)));
        EXPECT_NE(meta["manifest"].find(entry), std::string::npos) << entry << " in " << meta["manifest"];
        const float id = cryptomatteId(name);
        std::uint32_t bits;
        std::memcpy(&bits, &id, 4);
        names[bits] = name;
    }

    const int width = scene.camera.width, height = scene.camera.height;
    const std::size_t pixels = std::size_t(width) * height;
    std::vector<float> alpha(pixels), ranks(pixels * 12);
    Imf::FrameBuffer frame;
    frame.insert("A",
                 Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(alpha.data()), sizeof(float), sizeof(float) * width));
    for (int layer = 0; layer < 3; ++layer) {
        const char* channels[] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c) {
            const std::string name = fmt::format("CryptoKey{:02d}.{}", layer, channels[c]);
            ASSERT_NE(header.channels().findChannel(name), nullptr) << name;
            EXPECT_EQ(header.channels().findChannel(name)->type, Imf::FLOAT) << name;
            frame.insert(name,
                         Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(ranks.data() + 4 * layer + c),
                                    12 * sizeof(float), 12 * sizeof(float) * width));
        }
    }
    file.setFrameBuffer(frame);
    file.readPixels(0, height - 1);

    std::map<std::string, double> coverage;
    double worst = 0.0;
    for (std::size_t i = 0; i < pixels; ++i) {
        double sum = 0.0, previous = 2.0;
        for (int rank = 0; rank < kCryptomatteRanks; ++rank) {
            const float id = ranks[12 * i + 2 * rank], share = ranks[12 * i + 2 * rank + 1];
            if (share == 0.0f) continue;
            EXPECT_LE(share, previous); // ranked, largest first
            previous = share;
            std::uint32_t bits;
            std::memcpy(&bits, &id, 4);
            ASSERT_TRUE(names.count(bits)) << "an id the manifest does not list";
            coverage[names[bits]] += share;
            sum += share;
        }
        // At most 4 objects in this scene, so no rank is dropped: the sum is
        // alpha (the EXR's A is half, hence the tolerance).
        worst = std::max(worst, std::abs(sum - alpha[i]));
    }
    EXPECT_LT(worst, 2e-3);
    EXPECT_GT(coverage["red"], 100.0);
    EXPECT_GT(coverage["blue"], 100.0);
    EXPECT_GT(coverage["ground"], 1000.0);
    // The carving key is listed but owns no pixel: where F = M > 0 some
    // positive term is always larger than a lone negative one.
    EXPECT_EQ(coverage.count("key_2"), 0u);
    std::filesystem::remove(path);
}

TEST(RenderPasses, IdenticalFilesAtOneAndTwoThreads)
{
    Scene scene = passScene(4);
    scene.render.ambientOcclusionSamples = 2;
    EXPECT_TRUE(sameBytesAtOneAndTwoThreads("passes.exr",
                                            [&](const std::string& path) { renderFrameToExr(scene, 0, path, {}); }));
}

TEST(RenderPasses, PassListsFromTheCommandLine)
{
    EXPECT_EQ(parseRenderPassList("P,cryptomatte"),
              (std::vector<RenderPass>{RenderPass::Position, RenderPass::Cryptomatte}));
    EXPECT_THROW(parseRenderPassList("P,P"), InputError);
    EXPECT_THROW(parseRenderPassList("position"), InputError);
    EXPECT_TRUE(parseRenderPassList("").empty()); // --passes "": none, whatever the scene asks
    EXPECT_THROW(parseRenderPassList("P,"), InputError);
    EXPECT_THROW(parseRenderPassList(",P"), InputError);
}

TEST(RenderPasses, MotionIsTheHitsScreenMotionOverAFrame)
{
    // A sphere moving (1.5, 0.5, -2) a frame, seen at one sample per pixel:
    // each covered pixel's motion is where its P lands a frame later, in
    // pixels (x right, y up), written as Blender's vector pass.
    Scene scene;
    scene.source = "motion";
    scene.voxelSize = 0.25;
    scene.camera.specified = true;
    scene.camera.position = Vec3d(5.0, 8.0, 40.0);
    scene.camera.lookAt = Vec3d(0.0);
    scene.camera.fovDegrees = 30.0;
    scene.camera.width = 64;
    scene.camera.height = 48;
    const Vec3d step(1.5, 0.5, -2.0);
    for (int f = 0; f < 2; ++f) {
        Key key = lone(Shape::Sphere, KernelType::Wyvill);
        key.id = "ball";
        key.center = step * double(f);
        scene.frames.push_back(Frame{f, {key}});
    }
    scene.render.passes = {RenderPass::Position, RenderPass::Motion};
    const RenderResult r = renderFrame(scene, 0, {});
    const ImageLayer& p = layerOf(r.image, "P");
    const ImageLayer& motion = layerOf(r.image, "motion");
    EXPECT_EQ(motion.channels, (std::vector<std::string>{"X", "Y", "Z", "W"}));
    const auto pixelOf = [&](const Vec3d& x) {
        const openvdb::Vec4d h = openvdb::Vec4d(x[0], x[1], x[2], 1.0) * r.camera.worldToNdc();
        return Vec3d(h[0] / h[3] * 64, h[1] / h[3] * 48, 0.0);
    };
    int covered = 0;
    double largest = 0.0;
    for (std::size_t i = 0; i < r.image.depth.size(); ++i) {
        if (r.image.rgba[4 * i + 3] == 0.0f) {
            EXPECT_EQ(motion.data[4 * i], 0.0f);
            continue;
        }
        ++covered;
        const Vec3d point(p.data[3 * i], p.data[3 * i + 1], p.data[3 * i + 2]);
        const Vec3d shift = pixelOf(point + step) - pixelOf(point);
        // Blender's layout: back toward the frame before (X, Y) and from the
        // frame after (Z, W), y up; linear, so both are minus the forward shift.
        for (int half = 0; half < 4; half += 2) {
            EXPECT_NEAR(motion.data[4 * i + half], -shift[0], 1e-3);
            EXPECT_NEAR(motion.data[4 * i + half + 1], shift[1], 1e-3);
        }
        largest = std::max(largest, std::abs(double(motion.data[4 * i])));
    }
    EXPECT_GT(covered, 100);
    EXPECT_GT(largest, 1.0); // it moves by pixels
}

TEST(RenderPasses, MotionFollowsAMovingCameraToo)
{
    // The camera of frame 1 is moved and turned; the sphere moves too, and
    // the ground holds still. Each covered pixel's motion is where its P is
    // in frame 1's picture (the sphere's point moved with it), less where it
    // is in frame 0's; for the last frame, the same back to frame 0.
    Scene scene;
    scene.source = "camera motion";
    scene.voxelSize = 0.25;
    scene.ground.enabled = true;
    scene.ground.height = -1.5;
    Camera first;
    first.specified = true;
    first.position = Vec3d(5.0, 8.0, 40.0);
    first.lookAt = Vec3d(0.0);
    first.width = 64;
    first.height = 48;
    Camera second = first;
    second.position = Vec3d(9.0, 6.0, 37.0);
    second.lookAt = Vec3d(0.5, 0.2, 0.0);
    second.width = 96; // a frame's own resolution: the motion is in this frame's pixels
    const Vec3d step(1.0, 0.0, -0.5);
    for (int f = 0; f < 2; ++f) {
        Key key = lone(Shape::Sphere, KernelType::Wyvill);
        key.id = "ball";
        key.center = step * double(f);
        scene.frames.push_back(Frame{f, {key}, f == 0 ? first : second});
    }
    scene.render.passes = {RenderPass::Position, RenderPass::Motion};
    for (int frame = 0; frame < 2; ++frame) {
        const RenderResult r = renderFrame(scene, frame, {});
        const ImageLayer& p = layerOf(r.image, "P");
        const ImageLayer& motion = layerOf(r.image, "motion");
        Camera seen = frame == 0 ? first : second, other = frame == 0 ? second : first;
        other.width = seen.width;
        other.height = seen.height;
        const PinholeCamera here(seen), there(other);
        EXPECT_EQ(r.image.width, seen.width);
        const double frames = frame == 0 ? 1.0 : -1.0;
        const auto pixelOf = [&](const PinholeCamera& camera, const Vec3d& x) {
            const openvdb::Vec4d h = openvdb::Vec4d(x[0], x[1], x[2], 1.0) * camera.worldToNdc();
            return Vec3d(h[0] / h[3] * seen.width, h[1] / h[3] * seen.height, 0.0);
        };
        int onBall = 0, onGround = 0;
        for (std::size_t i = 0; i < r.image.depth.size(); ++i) {
            if (r.image.rgba[4 * i + 3] == 0.0f) continue;
            const Vec3d point(p.data[3 * i], p.data[3 * i + 1], p.data[3 * i + 2]);
            const bool ground = std::abs(point[1] - scene.ground.height) < 1e-6;
            (ground ? onGround : onBall) += 1;
            const Vec3d moved = ground ? point : point + step * frames;
            const Vec3d shift = (pixelOf(there, moved) - pixelOf(here, point)) / frames;
            for (int half = 0; half < 4; half += 2) {
                EXPECT_NEAR(motion.data[4 * i + half], -shift[0], 2e-3) << "frame " << frame << " pixel " << i;
                EXPECT_NEAR(motion.data[4 * i + half + 1], shift[1], 2e-3) << "frame " << frame << " pixel " << i;
            }
        }
        EXPECT_GT(onBall, 100);
        EXPECT_GT(onGround, 100);
    }
}

// --up z: the world-space data of the image in a z-up world (+y to +z):
// normals turn exactly (a permutation with a sign), and the header's
// worldToCamera takes z-up points to the same camera coordinates.
TEST(RenderPasses, UpZTurnsNormalsAndTheCameraMatrices)
{
    Scene scene = passScene(1);
    scene.render.passes = {};
    const std::string yPath = tempPath("up_y.exr"), zPath = tempPath("up_z.exr");
    renderFrameToExr(scene, 0, yPath, {});
    Scene zUp = scene;
    zUp.exports.up = UpAxis::Z;
    renderFrameToExr(zUp, 0, zPath, {});
    const Image a = readExr(yPath), b = readExr(zPath);
    ASSERT_EQ(a.normal.size(), b.normal.size());
    for (std::size_t i = 0; i < a.normal.size(); i += 3) {
        EXPECT_EQ(b.normal[i], a.normal[i]);
        EXPECT_EQ(b.normal[i + 1], -a.normal[i + 2]);
        EXPECT_EQ(b.normal[i + 2], a.normal[i + 1]);
    }
    EXPECT_EQ(a.rgba, b.rgba);
    const auto worldToCamera = [](const std::string& path) {
        Imf::InputFile file(path.c_str());
        return Imf::worldToCameraAttribute(file.header()).value();
    };
    const Imath::M44f my = worldToCamera(yPath), mz = worldToCamera(zPath);
    const Imath::V3f pScene(3.0f, 5.0f, -2.0f), pClient(3.0f, 2.0f, 5.0f); // (x, -z, y)
    const Imath::V3f cy = pScene * my, cz = pClient * mz;
    EXPECT_NEAR((cy - cz).length(), 0.0f, 1e-4f);
}
