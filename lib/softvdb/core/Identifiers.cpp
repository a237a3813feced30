#include "softvdb/core/Identifiers.h"

#include <xxhash.h>

#include <sys/random.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>

namespace softvdb {

std::string stableHashHex(std::string_view text)
{
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(XXH3_64bits(text.data(), text.size())));
    return hex;
}

std::string randomHex(std::size_t digits)
{
    static const char kDigits[] = "0123456789abcdef";
    std::string out;
    out.reserve(digits);
    while (out.size() < digits) {
        std::uint64_t bits = 0;
        // getrandom never blocks for 8 bytes once the pool is initialised;
        // the clock and PID mix is a fallback where it is missing.
        if (::getrandom(&bits, sizeof bits, 0) != ssize_t(sizeof bits)) {
            const auto now = std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
            bits = XXH3_64bits_withSeed(&now, sizeof now, std::uint64_t(::getpid()) << 32 | out.size());
        }
        for (int i = 0; i < 16 && out.size() < digits; ++i, bits >>= 4) out += kDigits[bits & 15];
    }
    return out;
}

} // namespace softvdb
