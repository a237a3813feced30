// Motion blur from the keys' own motion: keys interpolated between listed
// frames (linear, and slerp for orientation), and a blurred frame against
// the average of renders of the same scene at the sub-frame times.

#include "test_util.h"

#include <softvdb/pipeline/Exports.h>
#include <softvdb/render/Render.h>
#include <softvdb/scene/FrameMotion.h>
#include <softvdb/scene/SceneReader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace softvdb;
using namespace softvdb::test;

namespace {

/// Frames 0 and 1 of keys built by `keyAt(frame)`, seen from the front.
template <typename KeyAt> Scene twoFrames(KeyAt&& keyAt)
{
    Scene scene;
    scene.source = "blur";
    scene.voxelSize = 0.25;
    for (int f = 0; f < 2; ++f) scene.frames.push_back(Frame{f, {keyAt(f)}});
    scene.camera.specified = true;
    scene.camera.position = Vec3d(0.0, 0.0, 32.0);
    scene.camera.lookAt = Vec3d(0.0);
    scene.camera.width = 96;
    scene.camera.height = 54;
    return scene;
}

Key movingSphere(int f)
{
    Key key = lone(Shape::Sphere, KernelType::Wyvill);
    key.axes = Vec3d(8.0);
    key.id = "ball";
    key.center = Vec3d(-5.0 + 10.0 * f, 0.0, 0.0);
    key.color = Vec3d(0.9, 0.3, 0.1);
    return key;
}

Key turningCylinder(int f)
{
    Key key = lone(Shape::Cylinder, KernelType::Quartic, 4.0);
    key.axes = Vec3d(4.0, 4.0, 14.0);
    key.id = "bar";
    key.worldFromLocal = rotationFromDegrees(Vec3d(0.0, 0.0, 90.0 * f)); // about the view axis
    return key;
}

/// The mean |Δ| of alpha and of RGB between a blurred render and the mean
/// of `count` still renders at the slices' mid times.
std::pair<double, double> blurAgainstStills(const Scene& scene, int count, int samples)
{
    Scene blurred = scene;
    blurred.render.samples = samples;
    blurred.render.shutter = std::make_pair(0.0, 1.0);
    const Image blur = renderFrame(blurred, 0, {}).image;
    std::vector<double> mean(blur.rgba.size(), 0.0);
    for (int k = 0; k < count; ++k) {
        Scene still = scene;
        still.frames.clear();
        still.keys = keysAt(scene, 0, (k + 0.5) / count);
        still.render.samples = samples;
        const Image image = renderFrame(still, 0, {}).image;
        for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += image.rgba[i] / count;
    }
    double alpha = 0.0, rgb = 0.0, covered = 0.0;
    const std::size_t pixels = blur.depth.size();
    for (std::size_t i = 0; i < pixels; ++i) {
        covered += blur.rgba[4 * i + 3];
        alpha += std::abs(blur.rgba[4 * i + 3] - mean[4 * i + 3]);
        for (int c = 0; c < 3; ++c) rgb += std::abs(blur.rgba[4 * i + c] - mean[4 * i + c]) / 3.0;
    }
    EXPECT_GT(covered, 0.05 * pixels); // there is something to compare
    std::printf("blur against %d stills: mean |dA| %.4f, mean |dRGB| %.4f over %.0f covered pixels\n", count,
                alpha / pixels, rgb / pixels, covered);
    return {alpha / pixels, rgb / pixels};
}

} // namespace

TEST(MotionBlur, KeysAreInterpolatedLinearlyAndBySlerp)
{
    const Scene moving = twoFrames(movingSphere);
    EXPECT_EQ(keysAt(moving, 0.25)[0].center, Vec3d(-2.5, 0.0, 0.0));
    EXPECT_EQ(keysAt(moving, -3.0)[0].center, Vec3d(-5.0, 0.0, 0.0)); // before the first frame: still
    EXPECT_EQ(keysAt(moving, 7.0)[0].center, Vec3d(5.0, 0.0, 0.0));   // after the last: still

    // A quarter turn about z: halfway is the eighth turn, exactly as a rotation.
    const Scene turning = twoFrames(turningCylinder);
    const Mat3d half = keysAt(turning, 0.5)[0].worldFromLocal;
    const Mat3d expected = rotationFromDegrees(Vec3d(0.0, 0.0, 45.0));
    for (int c = 0; c < 3; ++c) EXPECT_LT((half.col(c) - expected.col(c)).length(), 1e-12) << c;
    const Mat3d quarter = keysAt(turning, 0.25)[0].worldFromLocal;
    const Mat3d expectedQuarter = rotationFromDegrees(Vec3d(0.0, 0.0, 22.5));
    for (int c = 0; c < 3; ++c) EXPECT_LT((quarter.col(c) - expectedQuarter.col(c)).length(), 1e-12) << c;

    // A key the next frame lacks names both frames and the key.
    Scene lost = moving;
    lost.frames[1].keys[0].id = "other";
    try {
        keysAt(lost, 0.5);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("frame 0's key 'ball' is not in frame 1"), std::string::npos) << e.what();
    }
}

// A still scene's keys with their own velocity (particles) move along it:
// v · offset / rate, and only they.
TEST(MotionBlur, KeysWithTheirOwnVelocityMoveAlongIt)
{
    Scene scene;
    scene.frameRate = 24.0;
    Key moving = movingSphere(0);
    moving.velocity = Vec3d(48.0, -24.0, 0.0); // 2 and -1 units a frame
    Key still = movingSphere(0);
    still.id = "still";
    scene.keys = {moving, still};
    const std::vector<Key> later = keysAt(scene, 7, 0.25);
    EXPECT_EQ(later[0].center, moving.center + Vec3d(0.5, -0.25, 0.0));
    EXPECT_EQ(later[1].center, still.center);
    EXPECT_EQ(keysAt(scene, 7, 0.0)[0].center, moving.center);
    EXPECT_TRUE(hasOwnVelocities(scene.keys));
    // The motion to the next frame, per frame, for v and the motion pass.
    const FrameMotion motion(scene, 7);
    ASSERT_TRUE(motion.moving());
    EXPECT_EQ(motion.otherFrame(), 8);
    EXPECT_LT((motion.keyVelocity(0, moving.center + Vec3d(1.0, 2.0, 3.0)) - Vec3d(2.0, -1.0, 0.0)).length(), 1e-12);
    EXPECT_EQ(motion.keyVelocity(1, still.center), Vec3d(0.0));
    Scene none;
    none.keys = {still};
    EXPECT_FALSE(FrameMotion(none, 0).moving());
}

TEST(MotionBlur, AKeyMovingByItsOwnVelocityIsTheMeanOfItsSubFrameRenders)
{
    Scene scene = twoFrames(movingSphere);
    scene.keys = scene.frames[0].keys;
    scene.frames.clear();
    scene.keys[0].velocity = Vec3d(240.0, 0.0, 0.0); // 10 units a frame, as movingSphere's frames
    const auto [alpha, rgb] = blurAgainstStills(scene, 32, 64);
    EXPECT_LE(alpha, 0.01);
    EXPECT_LE(rgb, 0.02);
}

TEST(MotionBlur, AMovingKeyIsTheMeanOfItsSubFrameRenders)
{
    const auto [alpha, rgb] = blurAgainstStills(twoFrames(movingSphere), 32, 64);
    EXPECT_LE(alpha, 0.01);
    EXPECT_LE(rgb, 0.02);
}

TEST(MotionBlur, ARotatingCylinderIsTheMeanOfItsSlerpedRenders)
{
    const auto [alpha, rgb] = blurAgainstStills(twoFrames(turningCylinder), 32, 64);
    EXPECT_LE(alpha, 0.01);
    EXPECT_LE(rgb, 0.02);
}

TEST(MotionBlur, BlurSpreadsCoverageAndIsTheSameAtOneAndTwoThreads)
{
    Scene scene = twoFrames(movingSphere);
    scene.render.samples = 16;
    const Image sharp = renderFrame(scene, 0, {}).image;
    Scene blur = scene;
    blur.render.shutter = std::make_pair(0.0, 1.0);
    const Image blurred = renderFrame(blur, 0, {}).image;
    // The same coverage in total (the sphere is as large at every time), spread over more pixels.
    double sharpSum = 0.0, blurSum = 0.0;
    int sharpCovered = 0, blurCovered = 0;
    for (std::size_t i = 0; i < sharp.depth.size(); ++i) {
        sharpSum += sharp.rgba[4 * i + 3];
        blurSum += blurred.rgba[4 * i + 3];
        sharpCovered += sharp.rgba[4 * i + 3] > 0.0f;
        blurCovered += blurred.rgba[4 * i + 3] > 0.0f;
    }
    EXPECT_NEAR(blurSum, sharpSum, 0.02 * sharpSum);
    EXPECT_GT(blurCovered, sharpCovered + 100);
    scene.render.shutter = std::make_pair(-0.25, 0.25);
    scene.ground.enabled = true;
    scene.ground.height = -6.0;
    scene.render.ambientOcclusionSamples = 2;
    EXPECT_TRUE(sameBytesAtOneAndTwoThreads("blur.exr",
                                            [&](const std::string& path) { renderFrameToExr(scene, 0, path, {}); }));
}

TEST(MotionBlur, ShutterSettingsAreChecked)
{
    EXPECT_EQ(parseShutter("-0.25,0.25"), std::make_pair(-0.25, 0.25));
    EXPECT_THROW(parseShutter("0.5,0"), InputError);
    EXPECT_THROW(parseShutter("a,b"), InputError);
    EXPECT_THROW(parseShutter("0.5"), InputError);
    EXPECT_THROW(parseShutter("0,1e9"), InputError);
    const Scene scene = parseSceneYaml("keys: []\nrender: {shutter: [-0.5, 0.5]}\n", "s.yaml");
    EXPECT_EQ(scene.render.shutter, std::make_pair(-0.5, 0.5));
    EXPECT_EQ(parseErrorField([] { parseSceneYaml("keys: []\nrender: {shutter: [1, 0]}\n", "s.yaml"); }),
              "render.shutter[1]");
    EXPECT_EQ(parseErrorField([] { parseSceneYaml("keys: []\nrender: {shutter: 1}\n", "s.yaml"); }), "render.shutter");
}
