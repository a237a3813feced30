#pragma once
/// @file KeyFileReader.h
/// @brief The seed thesis's own key files (docs/model.md §9, `.key`).

#include "softvdb/scene/Scene.h"

#include <istream>
#include <string>

namespace softvdb {

/// Parses a legacy key file: one key per line, `x y z a b c Ra Rb Rc Sign Tag N`
/// or `x y z a b c ax ay az bx by bz cx cy cz Sign Tag N` (Tag 0 superellipsoid,
/// 1 cylinder; Sign 1 positive, 0 negative; angles in degrees). Blank lines and
/// text after `#` are ignored. Magic and voxel size keep Scene's defaults.
/// Throws ParseError at the line and column of the offending number.
Scene parseKeyFile(std::istream& in, const std::string& sourceName);

} // namespace softvdb
