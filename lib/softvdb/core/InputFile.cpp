#include "softvdb/core/InputFile.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace softvdb {

std::string readInputFile(const std::string& path, const char* kind)
{
    const auto tooLarge = [&] {
        return ParseError(path, 0, 0, "",
                          std::string("is larger than the ") + std::to_string(kMaxInputBytes >> 20) + " MiB a " + kind
                              + " file may be");
    };
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw ParseError(path, 0, 0, "", std::string("is a folder, not a ") + kind + " file");
    }
    // A regular file says its size; anything else (a pipe, /dev/zero) is
    // read only up to the cap.
    if (std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) > kMaxInputBytes) {
        throw tooLarge();
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw ParseError(path, 0, 0, "",
                         std::string("cannot open the ") + kind + " file (" + std::strerror(errno) + ")");
    }
    std::string text;
    std::vector<char> block(std::size_t(1) << 16);
    while (in) {
        in.read(block.data(), std::streamsize(block.size()));
        text.append(block.data(), std::size_t(in.gcount()));
        if (text.size() > kMaxInputBytes) throw tooLarge();
    }
    if (in.bad()) throw ParseError(path, 0, 0, "", std::string("cannot read the ") + kind + " file");
    return text;
}

} // namespace softvdb
