#pragma once
/// @file NearTerms.h
/// @brief One round key's term and gradient added into sums at many points,
/// with which points it may reach: the level set's first pass over a leaf's
/// band voxels (grid/LevelSet.cpp) in vector lanes. Each lane does the
/// scalar code's operations in its order, so each point's sums have the
/// bits of the scalar loop on every path of core/Simd.h (core/Lanes.h says
/// why): KeyEvaluator::mayReachWithin, valueAndGradientAt and the sums,
/// then each voxel's gauge line (KeyEvaluator::gaugeLine) for its march.

#include "softvdb/core/Simd.h"
#include "softvdb/field/KeyEvaluator.h"
#include "softvdb/field/RayField.h"

#include <cstddef>
#include <cstdint>

namespace softvdb {

/// Whether addNearTerms runs this key on `path`: a vector path, and a
/// sphere or a superellipsoid of n = 2 (any kernel).
bool nearTermLanesRun(const KeyEvaluator& key, SimdPath path);

/// The points and the sums addNearTerms adds into: count points, each array
/// readable and writable to count rounded up to 8.
struct NearTermSums
{
    std::size_t count = 0;
    const double *x = nullptr, *y = nullptr, *z = nullptr;
    double *f = nullptr, *gx = nullptr, *gy = nullptr, *gz = nullptr;
};

/// For each point inside `box` (BBoxd::isInside's test; every point when
/// `everywhere`) where key.mayReachWithin(t, radius): sets bit h of
/// reaches[h / 64], adds s·w·f to f[h] and its gradient to (gx, gy, gz)[h],
/// and sets bit h of undefined[h / 64] where valueAndGradientAt is false.
/// The sums must hold no −0 (sums that start at +0 never do), so that the
/// +0 a point out of reach gets leaves them as they are. Only where
/// nearTermLanesRun says so.
void addNearTerms(const KeyEvaluator& key, const BBoxd& box, bool everywhere, double radius, const NearTermSums& sums,
                  std::uint64_t* reaches, std::uint64_t* undefined, SimdPath path);

/// KeyEvaluator::gaugeLine from each point (x, y, z)[h] along its own
/// direction (dx, dy, dz)[h], h < count ≤ 64, into lines[h] (with its key),
/// where bit h of `wanted` is set, and bit h of fits set where gaugeLine is
/// true; other points' lines and bits are left as they are. The arrays
/// readable to count rounded up to 8, and lines writable to count. Only
/// where nearTermLanesRun says so.
void addNearLines(const KeyEvaluator& key, std::size_t count, std::uint64_t wanted, const double* x, const double* y,
                  const double* z, const double* dx, const double* dy, const double* dz, RayKey* lines,
                  std::uint64_t& fits, SimdPath path);

} // namespace softvdb
