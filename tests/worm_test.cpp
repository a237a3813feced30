// The larva (docs/model.md §7): volume per key, the anchored ends, the schedule, the
// compression limits, the meshed body's volume and ground contact over a
// step, the maximum-step check, and the scene it writes.

#include "test_util.h"

#include <softvdb/anim/CrawlScene.h>
#include <softvdb/anim/WormModel.h>
#include <softvdb/anim/WormRig.h>
#include <softvdb/core/Error.h>
#include <softvdb/field/FieldSampler.h>
#include <softvdb/grid/Mesh.h>
#include <softvdb/grid/MeshStats.h>
#include <softvdb/grid/Rasterize.h>
#include <softvdb/scene/SceneReader.h>
#include <softvdb/scene/SceneWriter.h>

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

using namespace softvdb;

namespace {

WormRig seedRig()
{
    return WormRig(); // the defaults are the seed example
}

/// Times that sample every phase finely, and the exact phase boundaries.
std::vector<double> sampleTimes(const WormModel& model)
{
    std::vector<double> times;
    const WormRig& rig = model.rig();
    for (int i = 0; i <= 100 * rig.steps; ++i) times.push_back(i * rig.stepTime / 100.0);
    for (int s = 0; s < rig.steps; ++s) times.push_back(s * rig.stepTime + model.contractionTime());
    std::sort(times.begin(), times.end());
    return times;
}

} // namespace

TEST(Worm, MainKeysKeepTheirVolumeExactly)
{
    const WormModel model(seedRig());
    const std::size_t perSegment = 1 + model.rig().ringKeys;
    for (double t : sampleTimes(model)) {
        const std::vector<Key> keys = model.keysOf(model.poseAt(t));
        ASSERT_EQ(keys.size(), model.segmentCount() * perSegment);
        for (std::size_t i = 0; i < model.segmentCount(); ++i) {
            const Key& main = keys[i * perSegment];
            EXPECT_EQ(main.shape, Shape::Cylinder);
            const Vec3d rest = model.rig().segments[i];
            const double restVolume = rest[0] * rest[1] * rest[2];
            EXPECT_NEAR(main.axes[0] * main.axes[1] * main.axes[2] / restVolume, 1.0, 1e-9) << "t=" << t << " i=" << i;
        }
    }
}

TEST(Worm, EndsMoveAsThePhasesSay)
{
    WormRig rig = seedRig();
    rig.steps = 3;
    const WormModel model(rig);
    const double P = rig.stepLength;
    double previousTail = -INFINITY, previousHead = -INFINITY;
    WormPose previous = model.poseAt(0.0);
    EXPECT_DOUBLE_EQ(previous.tailEnd, 0.0);
    EXPECT_NEAR(previous.headEnd, model.restBodyLength(), 1e-12);
    for (double t : sampleTimes(model)) {
        const WormPose pose = model.poseAt(t);
        // Never backwards (a little rounding slack).
        EXPECT_GE(pose.tailEnd, previousTail - 1e-12) << t;
        EXPECT_GE(pose.headEnd, previousHead - 1e-12) << t;
        // Head still in phase 1, tail still in phases 2–3, within a step.
        if (pose.step == previous.step && pose.phase == 1 && previous.phase == 1) {
            EXPECT_NEAR(pose.headEnd, previous.headEnd, 1e-12) << t;
        }
        if (pose.step == previous.step && pose.phase == 2 && previous.phase == 2) {
            EXPECT_NEAR(pose.tailEnd, previous.tailEnd, 1e-12) << t;
        }
        previousTail = pose.tailEnd;
        previousHead = pose.headEnd;
        previous = pose;
    }
    // Each step moves each end by exactly P.
    for (int s = 0; s <= rig.steps; ++s) {
        const WormPose pose = model.poseAt(s * rig.stepTime);
        EXPECT_NEAR(pose.tailEnd, s * P, 1e-9) << s;
        EXPECT_NEAR(pose.headEnd, s * P + model.restBodyLength(), 1e-9) << s;
        for (const SegmentPose& segment : pose.segments) EXPECT_NEAR(segment.compression, 0.0, 1e-9);
    }
}

TEST(Worm, ScheduleAndLimits)
{
    const WormModel model(seedRig());
    const double P = model.rig().stepLength, T = model.contractionTime();
    EXPECT_NEAR(model.contraction(T / 2.0), P / 2.0, 1e-12);
    EXPECT_NEAR(model.contraction(T), P, 1e-12);
    EXPECT_EQ(model.contraction(0.0), 0.0);
    // The tail alone can absorb exactly P.
    double tail = 0.0;
    for (int i = 0; i < model.rig().tailSegments; ++i) tail += model.maxCompression(i);
    EXPECT_NEAR(tail, P, 1e-12);
    // At the end of phase 1 the tail group carries P; none exceeds its maximum, ever.
    const WormPose end1 = model.poseAt(T);
    double carried = 0.0;
    for (int i = 0; i < model.rig().tailSegments; ++i) carried += end1.segments[i].compression;
    EXPECT_NEAR(carried, P, 1e-9);
    for (double t : sampleTimes(model)) {
        const WormPose pose = model.poseAt(t);
        for (std::size_t i = 0; i < pose.segments.size(); ++i) {
            EXPECT_LE(pose.segments[i].compression, model.maxCompression(i) + 1e-12);
            EXPECT_GE(pose.segments[i].compression, 0.0);
            // Far from collapse: at least half the rest length remains.
            EXPECT_GT(pose.segments[i].length, 0.5 * model.restLength(i));
        }
    }
}

TEST(Worm, MeshedBodyKeepsItsVolumeAndTouchesTheGround)
{
    const WormModel model(seedRig());
    const Scene scene = crawlScene(model);
    ASSERT_EQ(scene.frames.size(), 25u); // t = 0 … 1 s at 24 per second, inclusive
    const double h = scene.voxelSize;
    double lo = INFINITY, hi = 0.0;
    for (const Frame& frame : scene.frames) {
        RasterSettings raster;
        raster.voxelSize = h;
        const auto field = buildField(frame.keys, raster);
        MeshSettings settings;
        settings.magic = scene.magic;
        const Mesh mesh = extractMesh(*field, FieldSampler(frame.keys), settings);
        const MeshStats stats = measureMesh(mesh);
        ASSERT_TRUE(stats.closed()) << frame.number;
        lo = std::min(lo, stats.signedVolume);
        hi = std::max(hi, stats.signedVolume);
        // The lowest point of the mesh on the ground, within half a voxel.
        EXPECT_NEAR(stats.bounds.min()[1], 0.0, 0.5 * h) << "frame " << frame.number;
    }
    EXPECT_LE((hi - lo) / lo, 0.03) << "volume from " << lo << " to " << hi;
}

TEST(Worm, RefusesAStepLongerThanTheMaximum)
{
    WormRig rig = seedRig();
    rig.stepLength = 30.0;
    try {
        WormModel model(rig);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("exceeds the maximum step"), std::string::npos) << e.what();
    }
    try {
        parseWormRig("step_length: 30\n", "rig.yaml");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 1);
        EXPECT_EQ(e.field(), "step_length");
    }
}

TEST(Worm, RigErrors)
{
    const auto field = [](const std::string& text) {
        return test::parseErrorField([&] { parseWormRig(text, "rig.yaml"); });
    };
    EXPECT_EQ(field("stepz: 3\n"), "stepz");
    EXPECT_EQ(field("direction: [0, 1, 0]\n"), "direction");
    EXPECT_EQ(field("groups: {tail: 2, middle: 2, head: 2}\n"), "groups");
    EXPECT_EQ(field("segments: [[1, 2, 0]]\n"), "segments");
    EXPECT_EQ(field("segments: [[1, 2, 3], [1, 0, 3]]\n"), "segments[1][1]");
    EXPECT_EQ(field("magic: 1.5\n"), "magic");
    EXPECT_EQ(field("kernel: gauss\n"), "kernel");
    EXPECT_EQ(parseWormRig("", "empty.yaml").segments.size(), 13u); // an empty rig is the seed
}

TEST(Worm, KeysCarryTheSameIdsInEveryFrame)
{
    WormRig rig = seedRig();
    rig.frameRate = 4.0;
    const Scene scene = crawlScene(WormModel(rig));
    ASSERT_GE(scene.frames.size(), 2u);
    const std::vector<Key>& first = scene.frames.front().keys;
    ASSERT_EQ(first.size(), std::size_t(rig.segments.size()) * (1 + rig.ringKeys));
    EXPECT_EQ(first[0].id, "seg1");
    EXPECT_EQ(first[1].id, "seg1.ring1");
    EXPECT_EQ(first[1 + rig.ringKeys].id, "seg2");
    std::set<std::string> ids;
    for (const Key& key : first) ids.insert(key.id);
    EXPECT_EQ(ids.size(), first.size()); // unique
    for (const Frame& frame : scene.frames) {
        ASSERT_EQ(frame.keys.size(), first.size());
        for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(frame.keys[k].id, first[k].id);
    }
}

TEST(Worm, TrackingCameraFollowsTheBodyAtAConstantDistance)
{
    WormRig rig = seedRig();
    rig.frameRate = 4.0;
    rig.steps = 2;
    EXPECT_TRUE(crawlScene(WormModel(rig)).frames.front().camera == std::nullopt); // fixed: the scene's camera
    rig.camera = WormRig::CameraMode::Track;
    const Scene scene = crawlScene(WormModel(rig));
    ASSERT_GE(scene.frames.size(), 3u);
    const std::size_t perSegment = 1 + rig.ringKeys;
    double distance = -1.0;
    for (const Frame& frame : scene.frames) {
        ASSERT_TRUE(frame.camera.has_value());
        double x = 0.0;
        for (std::size_t k = 0; k < frame.keys.size(); k += perSegment) x += frame.keys[k].center[0];
        x /= double(rig.segments.size());
        EXPECT_NEAR(frame.camera->lookAt[0], x, 1e-9); // crawling along +x: the look-at follows
        const double d = (frame.camera->position - frame.camera->lookAt).length();
        if (distance < 0.0) distance = d;
        EXPECT_NEAR(d, distance, 1e-9);
        EXPECT_GT(frame.camera->position[2], frame.camera->lookAt[2]); // from the side (+z)
        EXPECT_EQ(frame.camera->width, 960);
    }
    EXPECT_GT(scene.frames.back().camera->lookAt[0], scene.frames.front().camera->lookAt[0] + 10.0);
    // Written and read back, each frame keeps its camera, and renders from it.
    std::ostringstream out;
    writeSceneYaml(out, scene, "test");
    const Scene back = parseSceneYaml(out.str(), "crawl.yaml");
    for (std::size_t f = 0; f < scene.frames.size(); ++f) {
        ASSERT_TRUE(back.frames[f].camera.has_value());
        EXPECT_EQ(back.frames[f].camera->position, scene.frames[f].camera->position);
        EXPECT_EQ(back.cameraOfFrame(back.frames[f].number).lookAt, scene.frames[f].camera->lookAt);
    }
    EXPECT_THROW(parseWormRig("camera: orbit\n", "r.yaml"), ParseError);
    EXPECT_EQ(parseWormRig("camera: track\n", "r.yaml").camera, WormRig::CameraMode::Track);
}

TEST(Worm, WrittenSceneReadsBackExactly)
{
    WormRig rig = seedRig();
    rig.frameRate = 4.0; // a few frames are enough
    const Scene scene = crawlScene(WormModel(rig));
    std::ostringstream out;
    writeSceneYaml(out, scene, "test");
    const Scene back = parseSceneYaml(out.str(), "crawl.yaml");
    ASSERT_EQ(back.frames.size(), scene.frames.size());
    EXPECT_EQ(back.frameRate, 4.0);
    EXPECT_TRUE(back.ground.enabled);
    for (std::size_t f = 0; f < scene.frames.size(); ++f) {
        ASSERT_EQ(back.frames[f].keys.size(), scene.frames[f].keys.size());
        for (std::size_t k = 0; k < scene.frames[f].keys.size(); ++k) {
            const Key& a = scene.frames[f].keys[k];
            const Key& b = back.frames[f].keys[k];
            EXPECT_EQ(a.center, b.center);
            EXPECT_EQ(a.axes, b.axes);
            EXPECT_EQ(a.shape, b.shape);
            EXPECT_EQ(a.id, b.id);
            // The frame is re-orthonormalised from two columns: equal to rounding.
            EXPECT_NEAR((a.worldFromLocal.col(2) - b.worldFromLocal.col(2)).length(), 0.0, 1e-15);
        }
    }
}
