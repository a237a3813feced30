#pragma once
/// @file Frames.h
/// @brief Which frames of a scene a run processes.

#include "softvdb/scene/Scene.h"

#include <optional>
#include <utility>
#include <vector>

namespace softvdb {

/// The frames to process: `frame` alone, the inclusive `range`, or every frame
/// of the scene (a still scene has the single frame 0). Throws InputError for
/// frames the scene lacks or an empty range.
std::vector<int> selectFrames(const Scene& scene, std::optional<int> frame, std::optional<std::pair<int, int>> range);

} // namespace softvdb
