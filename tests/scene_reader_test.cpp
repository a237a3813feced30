// The scene readers: what they accept, and the located errors they promise
// for what they do not (the README's scene files: file, line, column and field).

#include <softvdb/core/Error.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/scene/Overrides.h>
#include <softvdb/scene/SceneReader.h>
#include <softvdb/scene/SceneWriter.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

using namespace softvdb;

namespace {

const char* kMinimal = R"(magic: 0.4
voxel_size: 0.5
keys:
  - shape: superellipsoid
    center: [1, 2, 3]
    axes: [10, 10, 15]
    n: 3
)";

/// The ParseError that parse(text) raises; fails the test if it raises none.
template <typename Parse> ParseError failureOf(Parse&& parse, const std::string& text)
{
    try {
        parse(text);
    } catch (const ParseError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return ParseError("", 0, 0, "", "");
}

/// The ParseError a scene text raises.
ParseError parseFailure(const std::string& text)
{
    return failureOf([](const std::string& t) { parseSceneYaml(t, "bad.yaml"); }, text);
}

} // namespace

TEST(SceneReader, ReadsAMinimalScene)
{
    const Scene scene = parseSceneYaml(kMinimal, "min.yaml");
    EXPECT_EQ(scene.magic, 0.4);
    EXPECT_EQ(scene.voxelSize, 0.5);
    ASSERT_EQ(scene.keys.size(), 1u);
    const Key& key = scene.keys[0];
    EXPECT_EQ(key.shape, Shape::Superellipsoid);
    EXPECT_EQ(key.kernel.type(), KernelType::Quartic); // default for superellipsoids
    EXPECT_EQ(key.center, Vec3d(1, 2, 3));
    EXPECT_EQ(key.axes, Vec3d(10, 10, 15));
    EXPECT_EQ(key.n, 3.0);
    EXPECT_EQ(key.sign, 1.0);
    EXPECT_EQ(key.sourceLine, 4);
    EXPECT_FALSE(scene.animated());
}

TEST(SceneReader, ReadsEveryDocumentedField)
{
    const Scene scene = parseSceneYaml(R"(
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: sphere, center: [0, 0, 0], radius: 4, color: [1, 0, 0], id: "left \"eye\""}
  - {shape: cylinder, center: [0, 0, 0], axes: [1, 2, 3], n: 2, kernel: blinn, blobbiness: 5,
     frame: {a: [0, 1, 0], b: [1, 0, 0]}, sign: -1, weight: 0.5}
  - {shape: algebraic, center: [0, 0, 0], axes: [1, 2, 3], exponents: [2, 2, 0.5], rotate: [0, 90, 0]}
camera: {position: [40, 60, 140], look_at: [40, 8, 0], up: [0, 1, 0], fov: 30, resolution: [1280, 720]}
lights:
  - {direction: [-0.5, -1, -0.3], color: [1, 1, 1], intensity: 1.0}
  - {position: [0, 50, 0], intensity: 2}
render: {samples: 4, shadows: false, ambient_occlusion: 8, ambient: 0.2, color_sharpness: 4, passes: [P, motion, cryptomatte]}
ground: {height: -1, matte: true}
)",
                                       "all.yaml");
    ASSERT_EQ(scene.keys.size(), 3u);
    EXPECT_EQ(scene.keys[0].kernel.type(), KernelType::Wyvill); // default for spheres
    EXPECT_EQ(scene.keys[0].axes, Vec3d(4.0));
    EXPECT_EQ(scene.keys[0].id, "left \"eye\"");
    EXPECT_EQ(scene.keys[1].id, "");
    EXPECT_EQ(scene.keys[1].kernel.type(), KernelType::Blinn);
    EXPECT_EQ(scene.keys[1].kernel.blobbiness(), 5.0);
    EXPECT_EQ(scene.keys[1].sign, -1.0);
    // frame {a: y, b: x} gives u_c = y × x = -z.
    EXPECT_NEAR((scene.keys[1].worldFromLocal.col(2) - Vec3d(0, 0, -1)).length(), 0.0, 1e-15);
    EXPECT_EQ(scene.keys[2].exponents, Vec3d(2, 2, 0.5));
    EXPECT_TRUE(scene.camera.specified);
    EXPECT_EQ(scene.camera.width, 1280);
    ASSERT_EQ(scene.lights.size(), 2u);
    EXPECT_EQ(scene.lights[1].kind, Light::Kind::Point);
    EXPECT_EQ(scene.render.samples, 4);
    EXPECT_FALSE(scene.render.shadows);
    EXPECT_EQ(scene.render.ambientOcclusionSamples, 8);
    EXPECT_EQ(scene.render.ambient, 0.2);
    EXPECT_EQ(scene.render.colorSharpness, 4.0);
    EXPECT_EQ(scene.render.passes,
              (std::vector<RenderPass>{RenderPass::Position, RenderPass::Motion, RenderPass::Cryptomatte}));
    EXPECT_TRUE(scene.ground.enabled);
    EXPECT_EQ(scene.ground.height, -1.0);
    EXPECT_TRUE(scene.ground.matte);
    EXPECT_FALSE(scene.animated());
}

TEST(SceneReader, ReadsFrames)
{
    const Scene scene = parseSceneYaml(R"(
frames:
  rate: 24
  list:
    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 1}]}
    - {frame: 2, keys: []}
)",
                                       "anim.yaml");
    ASSERT_TRUE(scene.animated());
    EXPECT_EQ(scene.frameRate, 24.0);
    EXPECT_EQ(scene.frameNumbers(), (std::vector<int>{1, 2}));
    EXPECT_EQ(scene.keysOfFrame(1).size(), 1u);
    EXPECT_THROW(scene.keysOfFrame(3), InputError);
}

TEST(SceneReader, FramesMayCarryTheirOwnCamera)
{
    const Scene scene = parseSceneYaml(R"(
camera: {position: [0, 0, 50], look_at: [0, 0, 0], resolution: [320, 200]}
frames:
  list:
    - {frame: 1, keys: []}
    - {frame: 2, keys: [], camera: {position: [10, 0, 50], look_at: [10, 0, 0], fov: 40}}
)",
                                       "cams.yaml");
    EXPECT_EQ(scene.cameraOfFrame(1).position, Vec3d(0, 0, 50));
    const Camera& own = scene.cameraOfFrame(2);
    EXPECT_EQ(own.position, Vec3d(10, 0, 50));
    EXPECT_EQ(own.fovDegrees, 40.0);
    EXPECT_EQ(own.width, 320); // the sequence's resolution where the frame gives none
    EXPECT_EQ(own.height, 200);
    EXPECT_THROW(scene.cameraOfFrame(3), InputError);
    const ParseError bad =
        parseFailure("frames:\n  list:\n    - {frame: 1, keys: [], camera: {position: [0, 0, 1]}}\n");
    EXPECT_EQ(bad.field(), "frames.list[0].camera.look_at");
}

TEST(SceneReader, JsonIsAScene)
{
    const Scene scene =
        parseSceneYaml(R"({"magic": 0.5, "keys": [{"shape": "sphere", "center": [0, 0, 0], "radius": 2}]})", "s.json");
    ASSERT_EQ(scene.keys.size(), 1u);
    EXPECT_EQ(scene.keys[0].axes, Vec3d(2.0));
}

TEST(SceneReader, UnknownFieldNamesLineColumnAndField)
{
    const ParseError e = parseFailure(R"(magic: 0.5
keys:
  - shape: sphere
    center: [0, 0, 0]
    radius: 3
    colour: [1, 0, 0]
)");
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.column(), 5);
    EXPECT_EQ(e.field(), "keys[0].colour");
    EXPECT_NE(std::string(e.what()).find("bad.yaml:6:5: keys[0].colour: unknown field"), std::string::npos) << e.what();
}

TEST(SceneReader, WrongType)
{
    const ParseError e = parseFailure("magic: high\nkeys: []\n");
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.field(), "magic");
    EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos);
}

TEST(SceneReader, KeyIdsAreUniqueWithinAFrame)
{
    const ParseError twice = parseFailure("keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1, id: eye}\n"
                                          "  - {shape: sphere, center: [1, 0, 0], radius: 1, id: eye}\n");
    EXPECT_EQ(twice.line(), 3);
    EXPECT_EQ(twice.field(), "keys[1].id");
    EXPECT_NE(std::string(twice.what()).find("'eye' is already the id of keys[0]"), std::string::npos) << twice.what();
    EXPECT_EQ(parseFailure("keys: [{shape: sphere, center: [0, 0, 0], radius: 1, id: \"\"}]\n").field(), "keys[0].id");
    EXPECT_EQ(parseFailure("keys: [{shape: sphere, center: [0, 0, 0], radius: 1, id: \"a\\tb\"}]\n").field(),
              "keys[0].id");
    EXPECT_EQ(parseFailure("keys: [{shape: sphere, center: [0, 0, 0], radius: 1, id: [a]}]\n").field(), "keys[0].id");
    // The same id in two frames is the same key, not a clash.
    const Scene frames =
        parseSceneYaml("frames:\n  list:\n"
                       "    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 1, id: eye}]}\n"
                       "    - {frame: 2, keys: [{shape: sphere, center: [1, 0, 0], radius: 1, id: eye}]}\n",
                       "frames.yaml");
    EXPECT_EQ(frames.keysOfFrame(2)[0].id, "eye");
}

TEST(SceneReader, RenderSettingsOutOfRange)
{
    const ParseError ambient = parseFailure("keys: []\nrender: {ambient: -0.1}\n");
    EXPECT_EQ(ambient.field(), "render.ambient");
    EXPECT_NE(std::string(ambient.what()).find("between 0 and 10"), std::string::npos) << ambient.what();
    const ParseError sharpness = parseFailure("keys: []\nrender:\n  color_sharpness: 0\n");
    EXPECT_EQ(sharpness.line(), 3);
    EXPECT_EQ(sharpness.field(), "render.color_sharpness");
    EXPECT_NE(std::string(sharpness.what()).find("must be > 0"), std::string::npos) << sharpness.what();
    EXPECT_EQ(parseFailure("keys: []\nrender: {color_sharpness: 65}\n").field(), "render.color_sharpness");
    const ParseError pass = parseFailure("keys: []\nrender: {passes: [P, normals]}\n");
    EXPECT_EQ(pass.field(), "render.passes[1]");
    EXPECT_NE(std::string(pass.what()).find("unknown pass 'normals' (expected P, albedo"), std::string::npos)
        << pass.what();
    EXPECT_EQ(parseFailure("keys: []\nrender: {passes: [AO, AO]}\n").field(), "render.passes[1]");
    EXPECT_EQ(parseFailure("keys: []\nrender: {passes: AO}\n").field(), "render.passes");
}

TEST(SceneReader, NotANumber)
{
    const ParseError e = parseFailure(R"(keys:
  - {shape: superellipsoid, center: [0, .nan, 0], axes: [1, 1, 1]}
)");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "keys[0].center[1]");
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos);
}

TEST(SceneReader, ZeroAndNegativeSizes)
{
    ParseError e = parseFailure(R"(keys:
  - shape: superellipsoid
    center: [0, 0, 0]
    axes: [1, 0, 1]
)");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "keys[0].axes[1]");
    EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos);
    e = parseFailure("voxel_size: -0.1\nkeys: []\n");
    EXPECT_EQ(e.field(), "voxel_size");
    e = parseFailure("keys:\n  - {shape: sphere, center: [0, 0, 0], radius: -2}\n");
    EXPECT_EQ(e.field(), "keys[0].radius");
}

TEST(SceneReader, MissingAndMisplacedFields)
{
    EXPECT_EQ(parseFailure("keys:\n  - {shape: sphere, radius: 2}\n").field(), "keys[0].center");
    EXPECT_EQ(parseFailure("keys:\n  - {center: [0, 0, 0], radius: 2}\n").field(), "keys[0].shape");
    EXPECT_EQ(parseFailure("magic: 0.5\n").field(), "keys");
    EXPECT_EQ(parseFailure("keys:\n  - {shape: sphere, center: [0, 0, 0], axes: [1, 1, 1]}\n").field(), "keys[0].axes");
    EXPECT_EQ(parseFailure("keys:\n  - {shape: algebraic, center: [0, 0, 0], axes: [1, 1, 1], "
                           "exponents: [1, 1, 1], kernel: quartic}\n")
                  .field(),
              "keys[0].kernel");
    EXPECT_EQ(parseFailure("keys:\n  - {shape: blob, center: [0, 0, 0], axes: [1, 1, 1]}\n").field(), "keys[0].shape");
    EXPECT_EQ(parseFailure("keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1, sign: 0}\n").field(),
              "keys[0].sign");
    EXPECT_EQ(parseFailure("keys:\n  - {shape: sphere, center: [0, 0], radius: 1}\n").field(), "keys[0].center");
    EXPECT_EQ(parseFailure("keys:\n  - {shape: superellipsoid, center: [0, 0, 0], axes: [1, 1, 1], "
                           "frame: {a: [1, 0, 0], b: [2, 0, 0]}}\n")
                  .field(),
              "keys[0].frame");
}

TEST(SceneReader, TopLevelKeysBesideFramesAreAnError)
{
    const ParseError e = parseFailure(R"(keys:
  - {shape: sphere, center: [0, 0, 0], radius: 1}
frames:
  list:
    - {frame: 1, keys: []}
)");
    EXPECT_EQ(e.field(), "keys");
    EXPECT_EQ(e.line(), 2);
}

TEST(SceneReader, SyntaxErrorHasALocation)
{
    const ParseError e = parseFailure("keys: [\n  {shape: sphere\n");
    EXPECT_GT(e.line(), 0);
}

TEST(SceneReader, MissingFile)
{
    try {
        readScene("/nonexistent/scene.yaml");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.yaml"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    }
}

TEST(SceneReader, LegacyKeyFile)
{
    std::istringstream in(R"(# comment
0 0 0  10 10 15  0 0 0  1 0 3
12 0 0 10 10 15 90 0 0  0 1 2.5

5 5 5  1 2 3  0 1 0  -1 0 0  0 0 1  1 0 2
)");
    const Scene scene = parseKeyFile(in, "t.key");
    ASSERT_EQ(scene.keys.size(), 3u);
    EXPECT_EQ(scene.keys[0].shape, Shape::Superellipsoid);
    EXPECT_EQ(scene.keys[0].sign, 1.0);
    EXPECT_EQ(scene.keys[1].shape, Shape::Cylinder);
    EXPECT_EQ(scene.keys[1].sign, -1.0);
    EXPECT_EQ(scene.keys[1].n, 2.5);
    EXPECT_EQ(scene.keys[1].sourceLine, 3);
    EXPECT_NEAR((scene.keys[2].worldFromLocal.col(0) - Vec3d(0, 1, 0)).length(), 0.0, 1e-15);
}

TEST(SceneReader, LegacyKeyFileErrors)
{
    const auto failure = [](const std::string& text) {
        return failureOf(
            [](const std::string& t) {
                std::istringstream in(t);
                parseKeyFile(in, "t.key");
            },
            text);
    };
    ParseError e = failure("0 0 0 10 10 15 0 0 0 1 0\n");
    EXPECT_EQ(e.line(), 1);
    e = failure("\n0 0 0 10 0 15 0 0 0 1 0 3\n");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "b");
    EXPECT_EQ(e.column(), 10);
    EXPECT_EQ(failure("0 0 0 10 10 15 0 0 0 2 0 3\n").field(), "Sign");
    EXPECT_EQ(failure("0 0 0 10 10 15 0 0 0 1 5 3\n").field(), "Tag");
    EXPECT_EQ(failure("0 0 nan 10 10 15 0 0 0 1 0 3\n").field(), "z");
    EXPECT_EQ(failure("0 0 0 1 1 1  1 0 0  0 1 0  0 0 -1  1 0 2\n").field(), "cx");
}

TEST(SceneWriter, RoundTripIsExactForRotatedFramesAndLightDirections)
{
    // A scene written and read back is the same model to the bit: frames
    // from rotations and from two axes, light directions, and a second
    // write of the read scene is the same text (the scene writer's round
    // trip drifted 1-3 ulp in rotated frames and light directions).
    const std::string text =
        "magic: 0.45\nvoxel_size: 0.3\n"
        "keys:\n"
        "  - {shape: cylinder, center: [1.1, 2.2, 3.3], axes: [3, 2, 5], n: 3.5, rotate: [31, -47, 118]}\n"
        "  - {shape: superellipsoid, center: [0, 0, 0], axes: [1, 2, 3], frame: {a: [1, 2, 3], b: [0, 1, 7]}}\n"
        "  - {shape: algebraic, center: [-1, 0, 0], axes: [2, 2, 2], exponents: [1, 2, 0.5], rotate: [0.1, 0.2, 0.3]}\n"
        "lights:\n  - {direction: [-0.3, -1, 0.7]}\n  - {position: [1, 2, 3], intensity: 40}\n"
        "camera: {position: [10, 20, 30], look_at: [0, 1, 0], up: [0.1, 1, 0]}\n";
    const Scene first = parseSceneYaml(text, "a.yaml");
    std::ostringstream once;
    writeSceneYaml(once, first, "x");
    const Scene second = parseSceneYaml(once.str(), "b.yaml");
    ASSERT_EQ(second.keys.size(), first.keys.size());
    for (std::size_t k = 0; k < first.keys.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) {
                EXPECT_EQ(first.keys[k].worldFromLocal(r, c), second.keys[k].worldFromLocal(r, c)) << k;
            }
        }
        EXPECT_EQ(first.keys[k].center, second.keys[k].center);
        EXPECT_EQ(first.keys[k].axes, second.keys[k].axes);
    }
    EXPECT_EQ(first.lights[0].direction, second.lights[0].direction);
    EXPECT_EQ(first.camera.up, second.camera.up);
    std::ostringstream twice;
    writeSceneYaml(twice, second, "x");
    EXPECT_EQ(once.str(), twice.str());
}

// surface_radius / surface_axes: the lone key's field equals the magic at the
// asked half-extents along its own axes, for every shape, kernel and a range
// of exponents, weights and magics; info's loneSurface gives them back.
TEST(SceneReader, SurfaceSizesPutTheLoneSurfaceWhereAsked)
{
    for (const ShapeTraits& shape : shapeTable()) {
        for (const KernelTraits& kernel : kernelTable()) {
            if (!shape.hasKernel && kernel.type != kernelTable().front().type) continue;
            for (const double n : {0.8, 2.0, 6.0}) {
                for (const auto [magic, weight] : {std::pair{0.5, 1.0}, std::pair{0.6, 1.3}, std::pair{0.05, 0.2}}) {
                    std::ostringstream text;
                    text << "magic: " << magic << "\nkeys:\n  - {shape: " << shape.name << ", center: [1, -2, 3]";
                    text << ", weight: " << weight;
                    const Vec3d asked = shape.takesRadius ? Vec3d(2.0) : Vec3d(1.5, 2.0, 2.5);
                    if (shape.takesRadius)
                        text << ", surface_radius: 2";
                    else
                        text << ", surface_axes: [1.5, 2, 2.5]";
                    if (shape.takesN) text << ", n: " << n;
                    if (shape.takesExponents) text << ", exponents: [" << n << ", 2, " << 6.0 / n << "]";
                    if (shape.hasKernel) text << ", kernel: " << kernel.name;
                    text << "}\n";
                    const Scene scene = parseSceneYaml(text.str(), "sizes.yaml");
                    const Key& key = scene.keys.at(0);
                    const FieldSampler sampler(scene.keys);
                    for (int a = 0; a < 3; ++a) {
                        Vec3d offset(0.0);
                        offset[a] = asked[a];
                        EXPECT_NEAR(sampler.value(key.center + offset), magic, 1e-9 * magic)
                            << text.str() << "axis " << a;
                    }
                    const std::optional<Vec3d> lone = key.loneSurface(magic);
                    ASSERT_TRUE(lone.has_value());
                    for (int a = 0; a < 3; ++a) EXPECT_NEAR((*lone)[a], asked[a], 1e-9 * asked[a]);
                    EXPECT_EQ(scene.surfaceSizeMagic, magic);
                }
            }
        }
    }
}

TEST(SceneReader, AnAlgebraicKeysNSaysItTakesExponents)
{
    const ParseError e = parseFailure("keys:\n  - {shape: algebraic, center: [0, 0, 0], axes: [1, 1, 1], n: 2}\n");
    EXPECT_NE(std::string(e.what()).find("keys[0].n: an algebraic key takes one exponent per axis"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(parseFailure("keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1, n: 2}\n").what())
                  .find("only superellipsoid and cylinder keys take 'n'"),
              std::string::npos);
}

TEST(SceneReader, ADefaultVoxelSizeTooCoarseForTheKeysIsWarnedOf)
{
    const auto scene = [](const std::string& head, const std::string& keys) {
        return parseSceneYaml("magic: 0.5\n" + head + "keys:\n" + keys, "s.yaml");
    };
    const std::string small = "  - {shape: sphere, center: [0, 0, 0], radius: 0.1}\n";
    const std::string large = "  - {shape: sphere, center: [0, 0, 0], radius: 8}\n";
    // The default h of 0.25 for a key reaching 0.1: warned, with an eighth of the reach.
    const Scene coarse = applyOverrides(scene("", large + small), {});
    ASSERT_EQ(coarse.warnings.size(), 1u);
    EXPECT_NE(coarse.warnings[0].find("s.yaml sets no voxel_size"), std::string::npos) << coarse.warnings[0];
    EXPECT_NE(coarse.warnings[0].find("reaches 0.1 (0.4 voxels)"), std::string::npos) << coarse.warnings[0];
    EXPECT_NE(coarse.warnings[0].find("e.g. 0.013"), std::string::npos) << coarse.warnings[0];
    // Chosen by the scene or the command line, or fine for the keys: nothing.
    EXPECT_TRUE(applyOverrides(scene("voxel_size: 0.25\n", small), {}).warnings.empty());
    SceneOverrides fine;
    fine.voxelSize = 0.01;
    EXPECT_TRUE(applyOverrides(scene("", small), fine).warnings.empty());
    EXPECT_TRUE(applyOverrides(scene("", large), {}).warnings.empty());
    // A negative key makes no surface of its own, however small.
    EXPECT_TRUE(applyOverrides(scene("", large + "  - {shape: sphere, center: [0, 0, 0], radius: 0.1, sign: -1}\n"), {})
                    .warnings.empty());
    // The keys of every frame count.
    const Scene frames =
        parseSceneYaml("frames:\n  list:\n    - {frame: 1, keys: [{shape: sphere, center: [0, 0, 0], radius: 8}]}\n"
                       "    - {frame: 2, keys: [{shape: sphere, center: [0, 0, 0], radius: 0.5}]}\n",
                       "f.yaml");
    EXPECT_EQ(applyOverrides(frames, {}).warnings.size(), 1u);
    // So do particle sources' radii: r = 0.025 reaches 4r = 0.1, and an
    // eighth of that is splashsurf's cell of r/2.
    const Scene particles = parseSceneYaml("particles:\n  - {file: fluid.vtk, radius: 0.025}\n", "p.yaml");
    const std::vector<std::string> warned = applyOverrides(particles, {}).warnings;
    ASSERT_EQ(warned.size(), 1u);
    EXPECT_NE(warned[0].find("e.g. 0.013"), std::string::npos) << warned[0];
}

TEST(SceneReader, NegativeWeightsSayHowANegativeKeyIsWritten)
{
    const ParseError e = parseFailure("magic: 0.5\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1,\n"
                                      "     weight: -0.5}\n");
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("keys[0].weight"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sign: -1"), std::string::npos) << e.what();
    // Zero is refused as before, without the hint: it is no sign at all.
    const ParseError zero = parseFailure("magic: 0.5\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1, "
                                         "weight: 0}\n");
    EXPECT_EQ(std::string(zero.what()).find("sign: -1"), std::string::npos) << zero.what();
}

TEST(SceneReader, SurfaceSizesThatCannotBe)
{
    const auto key = [](const std::string& fields) {
        return "magic: 0.5\nkeys:\n  - {shape: sphere, center: [0, 0, 0], " + fields + "}\n";
    };
    EXPECT_NE(std::string(parseFailure(key("surface_radius: 2, sign: -1")).what()).find("negative key"),
              std::string::npos);
    EXPECT_NE(std::string(parseFailure(key("surface_radius: 2, weight: 0.5")).what()).find("never exceeds the magic"),
              std::string::npos);
    EXPECT_NE(std::string(parseFailure(key("surface_radius: 2, radius: 3")).what()).find("not both"),
              std::string::npos);
    EXPECT_NE(std::string(parseFailure(key("surface_axes: [1, 2, 3]")).what()).find("surface_radius"),
              std::string::npos);
    EXPECT_NE(std::string(parseFailure(key("surface_radius: -1")).what()).find("surface_radius"), std::string::npos);
    // A weight just above the magic needs a reach beyond the limit.
    EXPECT_NE(std::string(parseFailure(key("surface_radius: 1e9, weight: 0.5000001")).what()).find("needs a reach"),
              std::string::npos);
    const ParseError e = parseFailure("magic: 0.5\nkeys:\n  - {shape: cylinder, center: [0, 0, 0], n: 2,\n"
                                      "     surface_radius: 2}\n");
    EXPECT_EQ(e.line(), 4);
}

// The `export` mapping: the client's conventions travel with the scene,
// round-trip through the writer, and are checked like every other field.
TEST(SceneReader, ExportConventions)
{
    const Scene plain = parseSceneYaml("keys: []\n", "a.yaml");
    EXPECT_EQ(plain.exports.up, UpAxis::Y);
    EXPECT_EQ(plain.exports.velocity, VelocityUnit::Second);
    const Scene blender = parseSceneYaml("keys: []\nexport: {up: z, velocity_unit: frame}\n", "b.yaml");
    EXPECT_EQ(blender.exports.up, UpAxis::Z);
    EXPECT_EQ(blender.exports.velocity, VelocityUnit::Frame);
    std::ostringstream text;
    writeSceneYaml(text, blender, "x");
    const Scene again = parseSceneYaml(text.str(), "c.yaml");
    EXPECT_EQ(again.exports.up, UpAxis::Z);
    EXPECT_EQ(again.exports.velocity, VelocityUnit::Frame);
    const ParseError up = parseFailure("keys: []\nexport:\n  up: x\n");
    EXPECT_EQ(up.line(), 3);
    EXPECT_EQ(up.field(), "export.up");
    EXPECT_NE(std::string(up.what()).find("expected y or z"), std::string::npos) << up.what();
    EXPECT_EQ(parseFailure("keys: []\nexport: {velocity_unit: minute}\n").field(), "export.velocity_unit");
    EXPECT_EQ(parseFailure("keys: []\nexport: {scale: 2}\n").field(), "export.scale");
    // The command line's --up and --velocity-unit win over the scene's.
    SceneOverrides o;
    o.up = UpAxis::Y;
    const Scene overridden = applyOverrides(blender, o);
    EXPECT_EQ(overridden.exports.up, UpAxis::Y);
    EXPECT_EQ(overridden.exports.velocity, VelocityUnit::Frame);
}

// Particle sources survive writing: every setting, the file made absolute
// (the written scene may live in another folder), odd bytes in its name.
TEST(SceneReader, ParticleSourcesAreWrittenAndReadBack)
{
    const std::string text = "particles:\n"
                             "  - {file: fluid.vtk, radius: 0.025, anisotropy: true}\n"
                             "  - {file: \"sub/o\\\"dd\\tname.ply\", support_radius: 3.5, volume: rest, kernel: wyvill,"
                             " anisotropy: {neighbour_radius: 1.5, max_ratio: 6, min_neighbours: 15, smoothing: 0.25},"
                             " color: [0.1, 0.2, 0.3]}\n"
                             "keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1}\n";
    const Scene first = parseSceneYaml(text, "shots/a.yaml");
    std::ostringstream once;
    writeSceneYaml(once, first, "x");
    const Scene second = parseSceneYaml(once.str(), "elsewhere/b.yaml");
    ASSERT_EQ(second.particles.size(), 2u);
    ASSERT_EQ(second.keys.size(), 1u);
    for (std::size_t i = 0; i < 2; ++i) {
        const ParticleSource& a = first.particles[i];
        const ParticleSource& b = second.particles[i];
        EXPECT_EQ(b.file, std::filesystem::absolute(a.file).lexically_normal().string()) << once.str();
        EXPECT_EQ(b.settings.radius, a.settings.radius);
        EXPECT_EQ(b.settings.supportRadii, a.settings.supportRadii);
        EXPECT_EQ(b.settings.volume, a.settings.volume);
        EXPECT_EQ(b.settings.kernel, a.settings.kernel);
        ASSERT_EQ(b.settings.anisotropy.has_value(), a.settings.anisotropy.has_value());
        EXPECT_EQ(b.settings.anisotropy->neighbourRadius, a.settings.anisotropy->neighbourRadius);
        EXPECT_EQ(b.settings.anisotropy->maxRatio, a.settings.anisotropy->maxRatio);
        EXPECT_EQ(b.settings.anisotropy->minNeighbours, a.settings.anisotropy->minNeighbours);
        EXPECT_EQ(b.settings.anisotropy->smoothing, a.settings.anisotropy->smoothing);
        EXPECT_EQ(b.color, a.color);
    }
    EXPECT_EQ(first.particles[1].file, "shots/sub/o\"dd\tname.ply");
    EXPECT_EQ(first.particles[1].settings.kernel, KernelType::Wyvill);
    std::ostringstream twice;
    writeSceneYaml(twice, second, "x");
    EXPECT_EQ(once.str(), twice.str());
}

TEST(SceneReader, ARepeatedFieldIsAnErrorNotTheFirstOneSilently)
{
    const ParseError key = parseFailure("keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 2, radius: 3}\n");
    EXPECT_EQ(key.line(), 2);
    EXPECT_EQ(key.field(), "keys[0].radius");
    EXPECT_NE(std::string(key.what()).find("appears twice"), std::string::npos) << key.what();
    const ParseError top =
        parseFailure("voxel_size: 0.1\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 2}\nvoxel_size: 0.2\n");
    EXPECT_EQ(top.line(), 4);
    EXPECT_EQ(top.field(), "voxel_size");
}

TEST(SceneReader, ASecondDocumentIsAnErrorButATrailingSeparatorIsNot)
{
    const std::string one = "keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 2}\n";
    const ParseError e = parseFailure(one + "---\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 3}\n");
    EXPECT_EQ(e.line(), 3); // the '---' that opens it
    EXPECT_NE(std::string(e.what()).find("a second YAML document"), std::string::npos) << e.what();
    // Markers that open the first document or end the file are not a second one.
    EXPECT_EQ(parseSceneYaml("---\n" + one + "---\n\n# the end\n", "ok.yaml").keys.size(), 1u);
    EXPECT_EQ(parseFailure("--- {keys: [{shape: sphere, center: [0, 0, 0], radius: 2}]}\n--- {magic: 0.4}\n").line(),
              2);
    EXPECT_EQ(parseSceneYaml(one + "---\n", "ok.yaml").keys.size(), 1u);
}
