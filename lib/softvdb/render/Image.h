#pragma once
/// @file Image.h
/// @brief A rendered frame: premultiplied RGBA (coverage in A), depth along
/// the view axis, and world-space normals.

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace softvdb {

/// Channels beyond RGBA, Z and N: a pass, written as NAME.CHANNEL.
struct ImageLayer
{
    std::string name;                  ///< "P", "albedo", "CryptoKey00"
    std::vector<std::string> channels; ///< "X", "Y", "Z" or "R", "G", "B" (, "A")
    bool fullFloat = false;            ///< 32-bit float in the EXR (positions, ids); half otherwise
    std::vector<float> data;           ///< channels.size() per pixel, in pixel order
};

struct Image
{
    int width = 0, height = 0;
    std::vector<float> rgba;        ///< 4 per pixel, colour premultiplied by alpha
    std::vector<float> depth;       ///< nearest surface, view-axis distance; +inf where nothing was hit
    std::vector<float> normal;      ///< 3 per pixel, average outward world normal of the covered samples
    std::vector<ImageLayer> layers; ///< the passes asked for
    std::vector<std::pair<std::string, std::string>> attributes; ///< string attributes for the header

    Image() = default;
    Image(int w, int h)
        : width(w)
        , height(h)
        , rgba(std::size_t(w) * h * 4, 0.0f)
        , depth(std::size_t(w) * h, std::numeric_limits<float>::infinity())
        , normal(std::size_t(w) * h * 3, 0.0f)
    {}

    std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
    float alpha(int x, int y) const { return rgba[4 * index(x, y) + 3]; }
};

} // namespace softvdb
