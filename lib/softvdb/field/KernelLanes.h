#pragma once
/// @file KernelLanes.h
/// @brief Whether a kernel's unit gives its value and its slope on vector
/// lanes (valueLanes and derivativeInsideLanes, core/Lanes.h's types), for
/// the loops that dispatch on the kernel once and then run its lanes.

#include "softvdb/core/Lanes.h"
#include "softvdb/field/KernelUnit.h"

#include <type_traits>
#include <utility>

namespace softvdb {

#if defined(__x86_64__)

template <typename Unit, typename = void> struct KernelHasLanes : std::false_type
{};
template <typename Unit> struct KernelHasLanes<
    Unit,
    std::void_t<decltype(Unit::valueLanes(std::declval<const KernelConstants&>(), std::declval<lanes::D2>())),
                decltype(Unit::derivativeInsideLanes(std::declval<const KernelConstants&>(),
                                                     std::declval<lanes::D2>()))>> : std::true_type
{};

#endif

} // namespace softvdb
