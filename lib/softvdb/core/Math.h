#pragma once
/// @file Math.h
/// @brief The vector, matrix and box types every stage shares: OpenVDB's
/// light math headers (no tree or tool code), so any header may include this.

#include <openvdb/math/BBox.h>
#include <openvdb/math/Mat3.h>
#include <openvdb/math/Mat4.h>
#include <openvdb/math/Vec3.h>

#include <cmath>

namespace softvdb {

using Vec3d = openvdb::math::Vec3d;
using Vec3f = openvdb::math::Vec3s;
using Mat3d = openvdb::math::Mat3d;
using Mat4d = openvdb::math::Mat4d;
using BBoxd = openvdb::math::BBox<Vec3d>;

inline bool isFinite(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

} // namespace softvdb
