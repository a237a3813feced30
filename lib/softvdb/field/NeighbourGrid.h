#pragma once
/// @file NeighbourGrid.h
/// @brief Particles binned in a uniform grid, for the neighbour passes of the
/// particle field (densities, anisotropy).

#include "softvdb/core/Math.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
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
        : mCell(cellSize)
    {
        BBoxd bounds(positions.front(), positions.front());
        for (const Vec3d& p : positions) bounds.expand(p);
        mOrigin = bounds.min();
        for (int a = 0; a < 3; ++a) {
            const double cells = std::floor(bounds.extents()[a] / mCell) + 1.0;
            mDims[a] = std::int64_t(std::min(cells, 1e6));
        }
        // Cell indices overflow nothing: at most 10¹⁸ cells, in int64.
        // (cell, index) pairs are distinct: sorted, they give the particles
        // by cell and by index within a cell, whoever sorts.
        std::vector<std::pair<std::int64_t, std::uint32_t>> byCell(positions.size());
        tbb::parallel_for(std::size_t(0), positions.size(), [&](std::size_t i) {
            byCell[i] = {flat(cellCoord(positions[i])), std::uint32_t(i)};
        });
        tbb::parallel_sort(byCell.begin(), byCell.end());
        mOrder.resize(positions.size());
        mCellIds.reserve(positions.size());
        for (std::size_t k = 0; k < byCell.size(); ++k) {
            mOrder[k] = byCell[k].second;
            const std::int64_t c = byCell[k].first;
            if (mCellIds.empty() || mCellIds.back() != c) {
                mCellIds.push_back(c);
                mCellStart.push_back(std::uint32_t(k));
            }
        }
        mCellStart.push_back(std::uint32_t(mOrder.size()));
    }

    /// Calls visit(j, near) for every particle j, in parallel over the
    /// occupied cells, where near(each) calls each(k) for every particle k
    /// in the 27 cells around j's, in a fixed order (cells by index,
    /// particles by index within a cell). The neighbour cells are looked up
    /// once a cell, not once a particle: a 10 M particle frame's 270 M
    /// lookups among its millions of cells miss the cache.
    template <typename Visit> void forEachWithNeighbours(Visit&& visit) const
    {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mCellIds.size()),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              std::array<std::pair<std::uint32_t, std::uint32_t>, 27> near;
                              for (std::size_t cell = range.begin(); cell != range.end(); ++cell) {
                                  const std::size_t count = neighbourRuns(mCellIds[cell], near);
                                  const auto each = [&](auto&& f) {
                                      for (std::size_t r = 0; r < count; ++r)
                                          for (std::uint32_t k = near[r].first; k < near[r].second; ++k) f(mOrder[k]);
                                  };
                                  for (std::uint32_t k = mCellStart[cell]; k < mCellStart[cell + 1]; ++k) {
                                      visit(mOrder[k], each);
                                  }
                              }
                          });
    }

private:
    /// The ranges of mOrder in the occupied cells around cell `id`, by cell
    /// index; returns how many.
    std::size_t neighbourRuns(std::int64_t id, std::array<std::pair<std::uint32_t, std::uint32_t>, 27>& runs) const
    {
        const std::array<std::int64_t, 3> c{id / (mDims[1] * mDims[2]), (id / mDims[2]) % mDims[1], id % mDims[2]};
        std::size_t count = 0;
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
                    runs[count++] = {mCellStart[cell], mCellStart[cell + 1]};
                }
        return count;
    }

    std::array<std::int64_t, 3> cellCoord(const Vec3d& p) const
    {
        std::array<std::int64_t, 3> c;
        for (int a = 0; a < 3; ++a)
            // Clamped as a double: far outliers would overflow int64.
            c[a] = std::int64_t(std::clamp(std::floor((p[a] - mOrigin[a]) / mCell), 0.0, double(mDims[a] - 1)));
        return c;
    }
    std::int64_t flat(const std::array<std::int64_t, 3>& c) const { return (c[0] * mDims[1] + c[1]) * mDims[2] + c[2]; }

    double mCell;
    Vec3d mOrigin{0.0};
    std::int64_t mDims[3] = {1, 1, 1};
    std::vector<std::uint32_t> mOrder;     // particle indices in cell order
    std::vector<std::int64_t> mCellIds;    // the occupied cells, ascending
    std::vector<std::uint32_t> mCellStart; // of each occupied cell in mOrder
};

} // namespace softvdb
