#pragma once
/// @file NeighbourGrid.h
/// @brief Particles binned in a uniform grid, for the neighbour passes of the
/// particle field (densities, anisotropy).

#include "softvdb/core/Math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace softvdb {

/// The particles binned in a uniform grid of cells as wide as the reach of
/// the search (the largest support, for densities), in cell order: a
/// particle's neighbours within that reach are in the 27 cells around it.
/// The positions must not be empty.
class NeighbourGrid
{
public:
    NeighbourGrid(const std::vector<Vec3d>& positions, double cellSize)
        : mPositions(positions)
        , mCell(cellSize)
    {
        BBoxd bounds(positions.front(), positions.front());
        for (const Vec3d& p : positions) bounds.expand(p);
        mOrigin = bounds.min();
        for (int a = 0; a < 3; ++a) {
            const double cells = std::floor(bounds.extents()[a] / mCell) + 1.0;
            mDims[a] = std::int64_t(std::min(cells, 1e6));
        }
        // Cell indices overflow nothing: at most 10¹⁸ cells, in int64.
        std::vector<std::int64_t> cellOf(positions.size());
        for (std::size_t i = 0; i < positions.size(); ++i) cellOf[i] = flat(cellCoord(positions[i]));
        mOrder.resize(positions.size());
        std::iota(mOrder.begin(), mOrder.end(), 0u);
        std::stable_sort(mOrder.begin(), mOrder.end(),
                         [&](std::uint32_t a, std::uint32_t b) { return cellOf[a] < cellOf[b]; });
        mCellIds.reserve(positions.size());
        for (std::size_t k = 0; k < mOrder.size(); ++k) {
            const std::int64_t c = cellOf[mOrder[k]];
            if (mCellIds.empty() || mCellIds.back() != c) {
                mCellIds.push_back(c);
                mCellStart.push_back(std::uint32_t(k));
            }
        }
        mCellStart.push_back(std::uint32_t(mOrder.size()));
    }

    /// Calls visit(j) for every particle in the 27 cells around x, in a
    /// fixed order (cells by index, particles by index within a cell).
    template <typename Visit> void forEachNear(const Vec3d& x, Visit&& visit) const
    {
        const std::array<std::int64_t, 3> c = cellCoord(x);
        for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dz = -1; dz <= 1; ++dz) {
                    const std::array<std::int64_t, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
                    if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= mDims[0] || n[1] >= mDims[1] || n[2] >= mDims[2]) {
                        continue;
                    }
                    const auto it = std::lower_bound(mCellIds.begin(), mCellIds.end(), flat(n));
                    if (it == mCellIds.end() || *it != flat(n)) continue;
                    const std::size_t cell = std::size_t(it - mCellIds.begin());
                    for (std::uint32_t k = mCellStart[cell]; k < mCellStart[cell + 1]; ++k) visit(mOrder[k]);
                }
    }

private:
    std::array<std::int64_t, 3> cellCoord(const Vec3d& p) const
    {
        std::array<std::int64_t, 3> c;
        for (int a = 0; a < 3; ++a)
            // Clamped as a double: far outliers would overflow int64.
            c[a] = std::int64_t(std::clamp(std::floor((p[a] - mOrigin[a]) / mCell), 0.0, double(mDims[a] - 1)));
        return c;
    }
    std::int64_t flat(const std::array<std::int64_t, 3>& c) const { return (c[0] * mDims[1] + c[1]) * mDims[2] + c[2]; }

    const std::vector<Vec3d>& mPositions;
    double mCell;
    Vec3d mOrigin{0.0};
    std::int64_t mDims[3] = {1, 1, 1};
    std::vector<std::uint32_t> mOrder;     // particle indices in cell order
    std::vector<std::int64_t> mCellIds;    // the occupied cells, ascending
    std::vector<std::uint32_t> mCellStart; // of each occupied cell in mOrder
};

} // namespace softvdb
