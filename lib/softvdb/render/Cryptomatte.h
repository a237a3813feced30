#pragma once
/// @file Cryptomatte.h
/// @brief Cryptomatte (the public specification, 1.2): per-pixel coverage of
/// named objects, here the keys, as ranked (id, coverage) pairs in RGBA layers
/// NAME00, NAME01, …, with the ids and their names in the header, so that
/// Nuke's, Blender's and other Cryptomatte nodes can pick a key by name.
///
/// An id is MurmurHash3_32 (seed 0) of the name, its exponent clamped to
/// [1, 254] so that it is a normal float, and stored as that float's bits.

#include "softvdb/render/Image.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace softvdb {

/// Ranks kept per pixel: three RGBA layers of two (id, coverage) pairs.
inline constexpr int kCryptomatteRanks = 6;

/// MurmurHash3_32 (x86, seed 0) of the bytes of a name.
std::uint32_t cryptomatteHash(std::string_view name);

/// The id of a name as Cryptomatte stores it: the hash as a normal float.
float cryptomatteId(std::string_view name);

/// The 8 hex digits of the id's bits, as the manifest writes them.
std::string cryptomatteHex(float id);

/// One pixel's coverage by object: indices into the names, with the
/// fraction of the pixel's samples that saw each.
struct CryptomatteSample
{
    std::uint32_t object = 0;
    double coverage = 0.0;
};

/// The Cryptomatte layer of an image: the rank layers and the header.
class CryptomatteLayer
{
public:
    /// `layer` is the typename ("CryptoKey"); `names` every object the
    /// frame can show, indexed as the pixels' samples index them.
    CryptomatteLayer(std::string layer, std::vector<std::string> names, int width, int height);

    /// Stores a pixel's coverages: sorted by coverage (largest first; equal
    /// ones in the names' order), the first kCryptomatteRanks kept.
    void setPixel(std::size_t pixel, std::vector<CryptomatteSample>& samples);

    /// Moves the rank layers into the image and adds the header attributes
    /// cryptomatte/<key>/name, hash, conversion and manifest.
    void addTo(Image& image);

private:
    std::string mLayer;
    std::vector<std::string> mNames;
    std::vector<float> mIds; // per name
    std::vector<ImageLayer> mRanks;
};

} // namespace softvdb
