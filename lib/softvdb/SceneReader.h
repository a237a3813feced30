#pragma once
/// @file SceneReader.h
/// @brief Reads scenes: YAML scene files (SPEC §7; JSON with the same
/// structure is YAML too) and the thesis's own key files (SPEC §6, `.key`).
///
/// Everything is checked: unknown fields, missing required fields, wrong types,
/// non-finite numbers and values out of range throw ParseError naming the
/// file, line, column and field (e.g. `s.yaml:12:11: keys[2].axes[1]: must be > 0`).

#include "softvdb/Scene.h"

#include <istream>
#include <string>

namespace softvdb {

/// Reads a scene file; a name ending in `.key` is read as a legacy key file,
/// anything else as YAML. Throws ParseError (also for a missing file).
Scene readScene(const std::string& path);

/// Parses YAML scene text; `sourceName` is used in messages and Scene::source.
Scene parseSceneYaml(const std::string& text, const std::string& sourceName);

/// Parses a legacy key file: one key per line, `x y z a b c Ra Rb Rc Sign Tag N`
/// or `x y z a b c ax ay az bx by bz cx cy cz Sign Tag N` (Tag 0 superellipsoid,
/// 1 cylinder; Sign 1 positive, 0 negative; angles in degrees). Blank lines and
/// text after `#` are ignored. Magic and voxel size keep Scene's defaults.
Scene parseKeyFile(std::istream& in, const std::string& sourceName);

} // namespace softvdb
