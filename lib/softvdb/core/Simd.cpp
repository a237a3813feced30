#include "softvdb/core/Simd.h"

#include "softvdb/core/Error.h"

#include <atomic>
#include <cstdlib>

namespace softvdb {

namespace {

bool cpuRuns(SimdPath path)
{
    switch (path) {
    case SimdPath::Scalar: return true;
#if defined(__x86_64__)
    case SimdPath::Sse2: return true; // part of x86-64
#if defined(__OPTIMIZE__)
    case SimdPath::Avx: return __builtin_cpu_supports("avx");
    case SimdPath::Avx512: return __builtin_cpu_supports("avx512f");
#else
    // Unoptimised, the AVX lanes would be passed between functions built
    // with and without AVX, whose calling conventions differ.
    case SimdPath::Avx:
    case SimdPath::Avx512: return false;
#endif
#else
    case SimdPath::Sse2:
    case SimdPath::Avx:
    case SimdPath::Avx512: return false;
#endif
    }
    return false;
}

constexpr int kUnset = -1;
std::atomic<int> gForced{kUnset};

SimdPath fromEnvironment()
{
    const char* value = std::getenv("SOFTVDB_SIMD");
    if (!value || !*value) return widestSimdPath();
    return parseSimdPath(value, "SOFTVDB_SIMD");
}

} // namespace

std::string_view simdPathName(SimdPath path)
{
    switch (path) {
    case SimdPath::Scalar: return "scalar";
    case SimdPath::Sse2: return "sse2";
    case SimdPath::Avx: return "avx";
    case SimdPath::Avx512: return "avx512";
    }
    return "scalar";
}

SimdPath widestSimdPath()
{
    for (const SimdPath path : {SimdPath::Avx512, SimdPath::Avx, SimdPath::Sse2}) {
        if (cpuRuns(path)) return path;
    }
    return SimdPath::Scalar;
}

SimdPath parseSimdPath(std::string_view name, const std::string& source)
{
    if (name == "auto") return widestSimdPath();
    for (const SimdPath path : {SimdPath::Scalar, SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
        if (name != simdPathName(path)) continue;
        if (!cpuRuns(path)) {
            throw InputError(source + ": this CPU cannot run " + std::string(name) + " (the widest it runs is "
                             + std::string(simdPathName(widestSimdPath())) + ")");
        }
        return path;
    }
    throw InputError(source + ": unknown vector path '" + std::string(name)
                     + "' (expected auto, scalar, sse2, avx or avx512)");
}

SimdPath simdPath()
{
    const int forced = gForced.load(std::memory_order_relaxed);
    if (forced != kUnset) return SimdPath(forced);
    // Read once: the path must not change in the middle of a frame.
    static const SimdPath fromEnv = fromEnvironment();
    return fromEnv;
}

void setSimdPath(SimdPath path)
{
    if (!cpuRuns(path)) {
        throw InputError("this CPU cannot run the " + std::string(simdPathName(path)) + " path");
    }
    gForced.store(int(path), std::memory_order_relaxed);
}

} // namespace softvdb
