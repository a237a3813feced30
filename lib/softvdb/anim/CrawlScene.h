#pragma once
/// @file CrawlScene.h
/// @brief The larva's crawl staged as an animated scene: the frames of the
/// model sampled at the rig's frame rate, a camera that holds the whole
/// crawl, two lights and the ground.

#include "softvdb/anim/WormModel.h"
#include "softvdb/scene/Scene.h"

namespace softvdb {

/// Frames 1 … round(steps·stepTime·rate) + 1 at t = (frame - 1)/rate. The
/// scene records the rig's Magic as its contactMagic: the keys rest on the
/// ground at that Magic and no other.
Scene crawlScene(const WormModel& model);

/// The description `softvdb worm` writes at the top of the scene.
std::string crawlDescription(const WormModel& model);

} // namespace softvdb
