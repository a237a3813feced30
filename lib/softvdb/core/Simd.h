#pragma once
/// @file Simd.h
/// @brief Which vector width the exact field's hot loops run at. Every path
/// gives the same bits (core/Lanes.h says why), so the choice is only
/// speed: the widest the CPU has, unless SOFTVDB_SIMD or setSimdPath asks
/// for another (the tests run each and compare the outputs).

#include <string>
#include <string_view>

namespace softvdb {

enum class SimdPath { Scalar, Sse2, Avx, Avx512 };

/// "scalar", "sse2", "avx", "avx512".
std::string_view simdPathName(SimdPath path);

/// The widest path this CPU runs.
SimdPath widestSimdPath();

/// The path in force: setSimdPath's, else the environment's SOFTVDB_SIMD
/// (a name above, or "auto"), else widestSimdPath(). Throws InputError for an
/// unknown name or a path this CPU cannot run, naming SOFTVDB_SIMD.
SimdPath simdPath();

/// Forces a path for the whole process (InputError when the CPU lacks it).
void setSimdPath(SimdPath path);

/// Parses a name as simdPath() does; `source` names where it came from in
/// the error.
SimdPath parseSimdPath(std::string_view name, const std::string& source);

} // namespace softvdb
