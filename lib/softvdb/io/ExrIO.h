#pragma once
/// @file ExrIO.h
/// @brief OpenEXR output: channels R, G, B, A (half, premultiplied), Z (float,
/// view-axis depth), N.X, N.Y, N.Z (half, world normals: 3 digits is ample); the standard
/// worldToCamera and worldToNDC attributes; ZIP compression by default.
/// OpenEXR is included by ExrIO.cpp alone.

#include "softvdb/render/Camera.h"
#include "softvdb/render/Image.h"

#include "softvdb/core/Conventions.h"

#include <optional>
#include <string>
#include <string_view>

namespace softvdb {

enum class ExrCompression { None, Zip, Piz, Dwaa };

/// The compression of a name: "zip", "piz", "dwaa" (lossy) or "none";
/// nothing for an unknown name.
std::optional<ExrCompression> exrCompressionFromName(std::string_view name);

struct ExrSettings
{
    ExrCompression compression = ExrCompression::Zip;
    /// The client's up axis: worldToCamera and worldToNDC take points of a
    /// z-up world (whose +z is the scene's +y) when it is z.
    UpAxis up = UpAxis::Y;
};

/// Throws InputError where `compression` would corrupt data layers: DWAA
/// compresses every channel named R, G, B or Y lossily, which garbles
/// Cryptomatte's ids (CryptoKey00.R, …) and the .Y of positions (P) and
/// motion vectors, and leaves their other channels exact. Colour layers and
/// the normals may be lossy; that is what DWAA is for.
void checkExrCompression(ExrCompression compression, const std::vector<std::string>& layerNames);

/// Writes atomically (temporary file, then rename); throws IoError
/// (InputError for checkExrCompression's refusals).
void writeExr(const std::string& path, const Image& image, const PinholeCamera& camera,
              const ExrSettings& settings = {});

/// Whether `path` is a whole OpenEXR file: a regular file (not a symlink)
/// that OpenEXR opens, with every line block present and decodable. An
/// existing output that is not is redone by --skip-existing and the farm.
bool exrFileIsWhole(const std::string& path);

/// Reads the channels writeExr writes (missing ones stay at their defaults);
/// throws IoError. For tests and tools.
Image readExr(const std::string& path);

} // namespace softvdb
