#include "softvdb/core/FramePattern.h"

#include <fmt/format.h>

namespace softvdb {

bool hasFramePattern(const std::string& pattern)
{
    return pattern.find('#') != std::string::npos;
}

std::string expandFramePattern(const std::string& pattern, int frame)
{
    const std::size_t start = pattern.find('#');
    if (start == std::string::npos) return pattern;
    std::size_t end = start;
    while (end < pattern.size() && pattern[end] == '#') ++end;
    const int width = int(end - start);
    const std::string number = frame < 0 ? fmt::format("-{:0{}d}", -frame, width) : fmt::format("{:0{}d}", frame, width);
    return pattern.substr(0, start) + number + pattern.substr(end);
}

} // namespace softvdb
