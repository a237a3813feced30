#pragma once
/// @file GaugeGradients.h
/// @brief Key::gradient of one superellipsoid or super-elliptic cylinder key
/// (any exponent; an anisotropic particle is a superellipsoid of n = 2) at
/// many points in vector lanes, pow included (core/LanesLibm.h), with the
/// scalar call's operations in its order: each lane has its bits on every
/// path of core/Simd.h. The mesh's exact normals sum these over a cell's keys.

#include "softvdb/core/Simd.h"
#include "softvdb/field/Key.h"

#include <cstddef>

namespace softvdb {

/// Whether gaugeGradients runs this key on `path`: a vector path, and a
/// superellipsoid or a cylinder.
bool gaugeGradientLanesRun(const Key& key, SimdPath path);

/// Points (x[h], y[h], z[h]), h < count, each array readable to count
/// rounded up to 8. Sets (gx[h], gy[h], gz[h]) to Key::gradient at each
/// point and returns false when some point has none (a non-finite gradient,
/// or the centre of an exponent below 1; the caller then asks Key::gradient
/// point by point). Only where gaugeGradientLanesRun says so.
bool gaugeGradients(const Key& key, std::size_t count, const double* x, const double* y, const double* z, double* gx,
                    double* gy, double* gz, SimdPath path);

} // namespace softvdb
