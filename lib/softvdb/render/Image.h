#pragma once
/// @file Image.h
/// @brief A rendered frame: premultiplied RGBA (coverage in A), depth along
/// the view axis, and world-space normals.

#include <cstddef>
#include <limits>
#include <vector>

namespace softvdb {

struct Image
{
    int width = 0, height = 0;
    std::vector<float> rgba;    ///< 4 per pixel, colour premultiplied by alpha
    std::vector<float> depth;   ///< nearest surface, view-axis distance; +inf where nothing was hit
    std::vector<float> normal;  ///< 3 per pixel, average outward world normal of the covered samples

    Image() = default;
    Image(int w, int h)
        : width(w), height(h), rgba(std::size_t(w) * h * 4, 0.0f),
          depth(std::size_t(w) * h, std::numeric_limits<float>::infinity()), normal(std::size_t(w) * h * 3, 0.0f)
    {
    }

    std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
    float alpha(int x, int y) const { return rgba[4 * index(x, y) + 3]; }
};

} // namespace softvdb
