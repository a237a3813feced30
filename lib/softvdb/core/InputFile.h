#pragma once
/// @file InputFile.h
/// @brief Reading an input file (a scene, a rig) whole, with the errors a
/// user can act on.

#include <string>

namespace softvdb {

/// The whole text of an input file; `kind` names it in messages ("scene",
/// "rig"). Throws ParseError for a folder or a file that cannot be opened or read.
std::string readInputFile(const std::string& path, const char* kind);

} // namespace softvdb
