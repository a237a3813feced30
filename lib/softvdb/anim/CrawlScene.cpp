#include "softvdb/anim/CrawlScene.h"

#include "softvdb/core/Libm.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace softvdb {

Scene crawlScene(const WormModel& model)
{
    const WormRig& r = model.rig();
    const Vec3d& direction = model.direction();
    const Vec3d& up = model.up();
    const Vec3d& side = model.side();
    Scene scene;
    scene.source = r.source;
    scene.magic = r.magic;
    scene.contactMagic = r.magic;
    scene.voxelSize = r.voxelSize;
    scene.frameRate = r.frameRate;
    const int frames = int(std::lround(r.steps * r.stepTime * r.frameRate));
    scene.frames.resize(std::size_t(frames) + 1);
    tbb::parallel_for(0, frames + 1, [&](int f) {
        scene.frames[f].number = f + 1;
        scene.frames[f].keys = model.keysOf(model.poseAt(f / r.frameRate));
    });

    // A three-quarter view from the side that holds the whole crawl.
    double radius = 0.0;
    for (const Vec3d& s : r.segments) radius = std::max(radius, s[0]);
    const double travel = model.restBodyLength() + r.steps * r.stepLength;
    const Vec3d start(r.start[0], 0.0, r.start[2]);
    scene.camera.specified = true;
    scene.camera.width = 960;
    scene.camera.height = 540;
    scene.camera.fovDegrees = 30.0;
    scene.camera.lookAt = start + direction * (0.5 * travel) + up * (0.4 * radius);
    const double halfWidth = 0.5 * travel + 2.0 * radius;
    const double tanHalfHorizontal =
        libm::tan(0.5 * scene.camera.fovDegrees * M_PI / 180.0) * scene.camera.width / scene.camera.height;
    const double distance = halfWidth / tanHalfHorizontal * 1.1;
    scene.camera.position = scene.camera.lookAt + (side * 0.85 + up * 0.45 - direction * 0.2).unit() * distance;
    if (r.camera == WormRig::CameraMode::Track) {
        // Per frame: the body's centre (its main keys' mean) from the side, at
        // a distance that holds the rest body, so the larva stays the same size.
        const double bodyHalfWidth = 0.5 * model.restBodyLength() + 2.0 * radius;
        const double trackDistance = bodyHalfWidth / tanHalfHorizontal * 1.1;
        const std::size_t perSegment = 1 + std::size_t(std::max(0, r.ringKeys));
        for (Frame& frame : scene.frames) {
            Vec3d centre(0.0);
            std::size_t mains = 0;
            for (std::size_t k = 0; k < frame.keys.size(); k += perSegment, ++mains) centre += frame.keys[k].center;
            centre = centre / double(std::max<std::size_t>(1, mains));
            Camera camera = scene.camera;
            camera.lookAt = Vec3d(centre[0], 0.0, centre[2]) + up * (0.4 * radius);
            camera.position = camera.lookAt + (side * 0.95 + up * 0.3).unit() * trackDistance;
            frame.camera = camera;
        }
    }
    Light sun;
    sun.direction = (-up * 1.0 + side * 0.4 + direction * 0.3).unit();
    sun.intensity = 1.0;
    Light fill;
    fill.direction = (-up * 0.6 - side * 0.5 - direction * 0.4).unit();
    fill.intensity = 0.3;
    scene.lights = {sun, fill};
    scene.render.samples = 4;
    scene.render.shadows = true;
    scene.ground.enabled = true;
    scene.ground.height = 0.0;
    return scene;
}

std::string crawlDescription(const WormModel& model)
{
    return fmt::format("The crawling larva of {}, written by softvdb worm. Its segments rest on the ground at "
                       "magic {:g}, where their contact was solved; at another magic the body floats or sinks.",
                       model.rig().source, model.rig().magic);
}

} // namespace softvdb
