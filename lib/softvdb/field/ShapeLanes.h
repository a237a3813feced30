#pragma once
/// @file ShapeLanes.h
/// @brief ShapeUnit.h's power() and signOf() on the vector lanes of
/// core/Lanes.h, with their operations: the rows (grid/GaugeRows.cpp) and
/// the gradients (field/GaugeGradients.cpp) of the gauge shapes share them.
/// Include only in the .cpp files that run lanes, as Lanes.h.

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"

#if defined(__x86_64__)

namespace softvdb::lanes {

/// power(s, p) in each lane: its exact forms for the common exponents, pow
/// for the rest.
template <typename D> SOFTVDB_LANE_INLINE D powerLanes(D s, double p)
{
    if (p == 2.0) return s * s;
    if (p == 1.0) return s;
    if (p == 2.5) return s * s * sqrt(s);
    if (p == 0.5) return sqrt(s);
    if (p == 4.0) {
        const D s2 = s * s;
        return s2 * s2;
    }
    if (p == 1.5) return s * sqrt(s);
    if (p == 3.0) return s * s * s;
    if (p == 0.25) return sqrt(sqrt(s));
    return powLanes(s, p);
}

/// signOf(x) in each lane.
template <typename D> SOFTVDB_LANE_INLINE D signOfLanes(D x)
{
    return select(x > 0.0, D(1.0), select(x < 0.0, D(-1.0), D(0.0)));
}

} // namespace softvdb::lanes

#endif
