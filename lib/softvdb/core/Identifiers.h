#pragma once
/// @file Identifiers.h
/// @brief Names made from data: a stable hash (the same on every host and
/// run, for names another process must find again) and random tokens (for
/// names nobody may guess or reuse).

#include <cstddef>
#include <string>
#include <string_view>

namespace softvdb {

/// 16 lower-case hex digits of a 64-bit hash of `text` (XXH3): the same on
/// every machine and in every version that keeps this function.
std::string stableHashHex(std::string_view text);

/// `digits` lower-case hex digits from the kernel's random source.
std::string randomHex(std::size_t digits);

} // namespace softvdb
