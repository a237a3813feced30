#pragma once
/// @file SceneReader.h
/// @brief Reads scenes: YAML scene files (docs/scene-format.md; JSON
/// with the same structure is YAML too) and the thesis's own key files
/// (KeyFileReader.h).
///
/// Everything is checked: unknown fields, missing required fields, wrong types,
/// non-finite numbers and values out of range throw ParseError naming the
/// file, line, column and field (e.g. `s.yaml:12:11: keys[2].axes[1]: must be > 0`).

#include "softvdb/scene/KeyFileReader.h"
#include "softvdb/scene/Scene.h"

#include <string>

namespace softvdb {

/// Reads a scene file; a name ending in `.key` is read as a legacy key file,
/// anything else as YAML. Throws ParseError (also for a missing file) and
/// MemoryLimitError when parsing the text would need more than
/// maxMemoryBytes (0: the default limit; yaml-cpp holds about 80 bytes for
/// every byte of text).
Scene readScene(const std::string& path, double maxMemoryBytes = 0.0);

/// Parses YAML scene text; `sourceName` is used in messages and Scene::source.
Scene parseSceneYaml(const std::string& text, const std::string& sourceName);

} // namespace softvdb
