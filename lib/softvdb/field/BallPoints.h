#pragma once
/// @file BallPoints.h
/// @brief Which of many points lie in a ball, in vector lanes. The mesh's
/// normals ask it for each key of a sampler cell over the cell's points: a
/// fluid's cell holds a couple of hundred keys, so this test is most of
/// the normals' own time.

#include "softvdb/core/Simd.h"

#include <cstddef>
#include <cstdint>

namespace softvdb {

/// Writes to `hits`, in ascending order, each j < count with
/// dx² + dy² + dz² ≤ radiusSquared, d = (x[j], y[j], z[j]) − centre (the
/// sum in that order, as the scalar test), and returns how many. `hits`
/// has room for count entries.
std::size_t pointsInBall(const double* centre, double radiusSquared, std::size_t count, const double* x,
                         const double* y, const double* z, std::uint32_t* hits, SimdPath path);

} // namespace softvdb
