#pragma once
/// @file Limits.h
/// @brief Documented ranges of the settings that size work, defined once for
/// the scene reader, the command line and the renderer.

namespace softvdb {

/// Samples per pixel: beyond this, only a typo would ask.
inline constexpr int kMaxSamples = 4096;
/// Pixels along either side of an image.
inline constexpr int kMaxResolution = 65536;

} // namespace softvdb
