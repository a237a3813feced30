#pragma once
/// @file SphereGradients.h
/// @brief Key::gradient of one sphere key (every isotropic particle) at many
/// points in vector lanes, with its operations in its order, so each lane
/// has the scalar call's bits on every path of core/Simd.h (core/Lanes.h
/// says why). The mesh's exact normals sum these over a cell's keys.

#include "softvdb/core/Simd.h"
#include "softvdb/field/Key.h"

#include <cstddef>

namespace softvdb {

/// Whether addSphereGradients runs keys of this kernel on `path`: a vector
/// path, and a kernel with lanes (every kernel).
bool sphereGradientLanesRun(KernelType kernel, SimdPath path);

/// Points (x[h], y[h], z[h]), h < count, each array readable to count
/// rounded up to 8. Sets (gx[h], gy[h], gz[h]) to the sphere key's
/// Key::gradient at each point, 0 where it is exactly 0 (outside the ball),
/// and returns false when some point's gradient is not finite (then
/// Key::gradient gives nothing there; the caller asks it point by point).
/// Only where sphereGradientLanesRun says so.
bool sphereGradients(const Key& key, std::size_t count, const double* x, const double* y, const double* z, double* gx,
                     double* gy, double* gz, SimdPath path);

} // namespace softvdb
