#pragma once
/// @file ExrIO.h
/// @brief OpenEXR output: channels R, G, B, A (half, premultiplied), Z (float,
/// view-axis depth), N.X, N.Y, N.Z (half, world normals: 3 digits is ample); the standard
/// worldToCamera and worldToNDC attributes; ZIP compression by default.
/// OpenEXR is included by ExrIO.cpp alone.

#include "softvdb/Camera.h"
#include "softvdb/Image.h"

#include <string>

namespace softvdb {

enum class ExrCompression { None, Zip, Piz, Dwaa };

struct ExrSettings
{
    ExrCompression compression = ExrCompression::Zip;
};

/// Writes atomically (temporary file, then rename); throws IoError.
void writeExr(const std::string& path, const Image& image, const PinholeCamera& camera,
              const ExrSettings& settings = {});

/// Reads the channels writeExr writes (missing ones stay at their defaults);
/// throws IoError. For tests and tools.
Image readExr(const std::string& path);

} // namespace softvdb
