#include "softvdb/core/Error.h"

namespace softvdb {

namespace {
std::string formatParseError(const std::string& file, int line, int column, const std::string& field,
                             const std::string& what)
{
    std::string location = file;
    if (line > 0) {
        location += ":" + std::to_string(line);
        if (column > 0) location += ":" + std::to_string(column);
    }
    std::string message = location + ": ";
    if (!field.empty()) message += field + ": ";
    return message + what;
}
} // namespace

ParseError::ParseError(const std::string& file, int line, int column, const std::string& field, const std::string& what)
    : Error(formatParseError(file, line, column, field, what))
    , mFile(file)
    , mField(field)
    , mLine(line)
    , mColumn(column)
{}

} // namespace softvdb
