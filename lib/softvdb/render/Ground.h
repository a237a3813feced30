#pragma once
/// @file Ground.h
/// @brief Where a ray meets the scene's ground plane y = height.

#include "softvdb/core/Ray.h"
#include "softvdb/scene/Scene.h"

#include <cmath>

namespace softvdb {

/// The ray parameter t > 0 at which it meets the ground; +inf when the ground
/// is off, or the ray runs parallel to it or away from it.
inline double groundDistance(const Ground& ground, const Ray& ray)
{
    if (!ground.enabled || ray.direction[1] == 0.0) return INFINITY;
    const double t = (ground.height - ray.origin[1]) / ray.direction[1];
    return t > 0.0 ? t : INFINITY;
}

} // namespace softvdb
