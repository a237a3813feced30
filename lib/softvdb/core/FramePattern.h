#pragma once
/// @file FramePattern.h
/// @brief Output names with a run of `#` that receives the frame number,
/// zero-padded to the run's width (`out_####.vdb`, frame 7 → `out_0007.vdb`).
/// Only the file name counts: a `#` in a folder's name (`take#2/`) stays.

#include <string>

namespace softvdb {

/// Whether the file name (not a folder above it) holds a `#`.
bool hasFramePattern(const std::string& pattern);

/// Replaces the file name's last run of `#` with the frame number; a name
/// without one is returned unchanged.
std::string expandFramePattern(const std::string& pattern, int frame);

} // namespace softvdb
