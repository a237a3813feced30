#include "softvdb/core/FramePattern.h"

#include <fmt/format.h>

namespace softvdb {

namespace {

/// Where the file name starts: a '#' in a folder's name ("take#2/") is part
/// of the folder, not a frame pattern.
std::size_t fileNameStart(const std::string& path)
{
    const std::size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? 0 : slash + 1;
}

} // namespace

bool hasFramePattern(const std::string& pattern)
{
    return pattern.find('#', fileNameStart(pattern)) != std::string::npos;
}

std::string expandFramePattern(const std::string& pattern, int frame)
{
    const std::size_t name = fileNameStart(pattern);
    const std::size_t last = pattern.find_last_of('#');
    if (last == std::string::npos || last < name) return pattern;
    std::size_t start = last;
    while (start > name && pattern[start - 1] == '#') --start;
    const std::size_t end = last + 1;
    const int width = int(end - start);
    const std::string number =
        frame < 0 ? fmt::format("-{:0{}d}", -frame, width) : fmt::format("{:0{}d}", frame, width);
    return pattern.substr(0, start) + number + pattern.substr(end);
}

} // namespace softvdb
