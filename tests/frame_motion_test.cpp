// How the keys of a frame move to the next listed frame: velocities against
// closed forms for translation, rotation and stretching, the blend of two
// keys by their shares, the last frame looking back, and the errors.

#include "test_util.h"

#include <softvdb/core/Error.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/scene/FrameMotion.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace softvdb;
using namespace softvdb::test;

namespace {

/// Frames `numbers`, each holding `keys(i)`.
template <typename Keys> Scene animation(const std::vector<int>& numbers, Keys&& keys)
{
    Scene scene;
    scene.frameRate = 24.0;
    for (std::size_t i = 0; i < numbers.size(); ++i) scene.frames.push_back(Frame{numbers[i], keys(i)});
    return scene;
}

void expectNear(const Vec3d& a, const Vec3d& b, double tolerance, const std::string& what)
{
    EXPECT_LE((a - b).length(), tolerance) << what << ": " << a << " vs " << b;
}

} // namespace

TEST(FrameMotion, TranslationMovesEveryPointAlike)
{
    const Scene scene = animation({1, 3, 4}, [](std::size_t i) {
        Key key = lone(Shape::Superellipsoid, KernelType::Quartic, 3.0);
        key.id = "body";
        key.center = Vec3d(2.0 * double(i * i), 1.0, 0.0); // 0, 2, 8
        return std::vector<Key>{key};
    });
    // Frame 1 → 3: 2 units in 2 frames. Frame 3 → 4: 6 units in 1 frame.
    // Frame 4, the last, looks back to 3: 6 units in 1 frame.
    const double expected[] = {1.0, 6.0, 6.0};
    const int numbers[] = {1, 3, 4};
    for (int f = 0; f < 3; ++f) {
        const FrameMotion motion(scene, numbers[f]);
        ASSERT_TRUE(motion.moving());
        const FieldSampler sampler(scene.keysOfFrame(numbers[f]));
        for (const Vec3d& offset : {Vec3d(0.0), Vec3d(3.0, -2.0, 5.0), Vec3d(-7.0, 4.0, -9.0)}) {
            const Vec3d p = scene.keysOfFrame(numbers[f])[0].center + offset;
            expectNear(motion.keyVelocity(0, p), Vec3d(expected[f], 0.0, 0.0), 1e-12, "key");
            expectNear(motion.velocity(sampler, p), Vec3d(expected[f], 0.0, 0.0), 1e-12, "field");
        }
    }
}

TEST(FrameMotion, RotationAndStretchFollowTheKeysFrame)
{
    const double angle = 0.3; // radians about y between frames 0 and 1
    const Scene scene = animation({0, 1}, [&](std::size_t i) {
        Key key = lone(Shape::Cylinder, KernelType::Quartic, 2.0);
        key.id = "arm";
        key.center = Vec3d(1.0, 2.0, 3.0);
        key.worldFromLocal = rotationFromDegrees(Vec3d(0.0, i * angle * 180.0 / M_PI, 0.0));
        key.axes = i == 0 ? Vec3d(2.0, 3.0, 10.0) : Vec3d(2.0, 3.0, 12.5); // stretched along c
        return std::vector<Key>{key};
    });
    const FrameMotion motion(scene, 0);
    const Key& a = scene.keysOfFrame(0)[0];
    const Key& b = scene.keysOfFrame(1)[0];
    for (const Vec3d& local : {Vec3d(1.0, 0.5, 4.0), Vec3d(-1.5, 2.0, -8.0), Vec3d(0.0)}) {
        const Vec3d p = a.center + a.worldFromLocal * local;
        // Same gauge coordinates in frame 1: x, y kept, z scaled by 12.5/10, then rotated.
        const Vec3d moved = b.center + b.worldFromLocal * Vec3d(local[0], local[1], local[2] * 1.25);
        expectNear(motion.keyVelocity(0, p), moved - p, 1e-12, "rotate and stretch");
    }
    // The axis point on the centre does not move.
    expectNear(motion.keyVelocity(0, a.center), Vec3d(0.0), 1e-12, "centre");
}

TEST(FrameMotion, TheFieldBlendsTheKeysVelocitiesByTheirShares)
{
    const Scene scene = animation({0, 1}, [](std::size_t i) {
        Key left = lone(Shape::Sphere, KernelType::Wyvill);
        left.id = "left";
        left.center = Vec3d(-4.0, 0.0, 0.0);
        Key right = left;
        right.id = "right";
        right.center = Vec3d(4.0, 0.0, 0.0);
        right.sign = -1.0;                    // a negative key's motion counts by |term| too
        left.center[1] += double(i);          // up 1
        right.center[1] -= 2.0 * double(i);   // down 2
        return std::vector<Key>{right, left}; // the order differs from the ids'
    });
    const FrameMotion motion(scene, 0);
    const FieldSampler sampler(scene.keysOfFrame(0));
    for (const Vec3d& p : {Vec3d(0.0), Vec3d(-2.0, 1.0, 0.0), Vec3d(3.0, 0.0, 2.0)}) {
        const double wRight = std::abs(scene.keysOfFrame(0)[0].value(p));
        const double wLeft = std::abs(scene.keysOfFrame(0)[1].value(p));
        const Vec3d expected = (Vec3d(0.0, -2.0, 0.0) * wRight + Vec3d(0.0, 1.0, 0.0) * wLeft) / (wRight + wLeft);
        expectNear(motion.velocity(sampler, p), expected, 1e-12, "blend");
    }
    expectNear(motion.velocity(sampler, Vec3d(100.0)), Vec3d(0.0), 0.0, "outside every key");
}

TEST(FrameMotion, StillScenesDoNotMoveAndMissingKeysAreErrors)
{
    Scene still;
    still.keys = {lone(Shape::Sphere, KernelType::Wyvill)};
    EXPECT_FALSE(FrameMotion(still, 0).moving());
    EXPECT_FALSE(FrameMotion(animation({5}, [](std::size_t) { return std::vector<Key>{}; }), 5).moving());

    const Scene lost = animation({1, 2}, [](std::size_t i) {
        Key key = lone(Shape::Sphere, KernelType::Wyvill);
        key.id = i == 0 ? "eye" : "nose";
        return std::vector<Key>{key};
    });
    try {
        FrameMotion(lost, 1);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("frame 1's key 'eye' is not in frame 2"), std::string::npos) << what;
    }
    // Keys without ids pair by index, with keys without ids.
    const Scene indexed = animation({0, 1}, [](std::size_t i) {
        Key key = lone(Shape::Sphere, KernelType::Wyvill);
        key.center = Vec3d(double(i), 0.0, 0.0);
        return std::vector<Key>{key, key};
    });
    expectNear(FrameMotion(indexed, 0).keyVelocity(1, Vec3d(0.0)), Vec3d(1.0, 0.0, 0.0), 1e-12, "by index");
    const Scene shorter = animation({0, 1}, [](std::size_t i) {
        return std::vector<Key>(i == 0 ? 2 : 1, lone(Shape::Sphere, KernelType::Wyvill));
    });
    EXPECT_THROW(FrameMotion(shorter, 0), InputError);
}
