#pragma once
/// @file Ray.h
/// @brief A ray in world space.

#include "softvdb/core/Math.h"

namespace softvdb {

struct Ray
{
    Vec3d origin;    ///< world units
    Vec3d direction; ///< unit length
};

} // namespace softvdb
