#pragma once
/// @file Version.h

namespace softvdb {
inline constexpr const char* kVersion = "0.1.0";
} // namespace softvdb
