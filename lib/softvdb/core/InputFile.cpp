#include "softvdb/core/InputFile.h"

#include "softvdb/core/Error.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace softvdb {

std::string readInputFile(const std::string& path, const char* kind)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw ParseError(path, 0, 0, "", std::string("is a folder, not a ") + kind + " file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw ParseError(path, 0, 0, "",
                         std::string("cannot open the ") + kind + " file (" + std::strerror(errno) + ")");
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw ParseError(path, 0, 0, "", std::string("cannot read the ") + kind + " file");
    return text.str();
}

} // namespace softvdb
