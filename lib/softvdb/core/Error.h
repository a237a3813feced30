#pragma once
/// @file Error.h
/// @brief The exceptions the library throws. Apps catch softvdb::Error, print
/// its message as `softvdb: error: …` and exit non-zero.

#include <stdexcept>
#include <string>

namespace softvdb {

/// Base of every error the library reports.
class Error : public std::runtime_error
{
public:
    explicit Error(const std::string& message)
        : std::runtime_error(message)
    {}
};

/// A scene or key file that cannot be read as written. The message reads
/// `FILE:LINE:COLUMN: FIELD: what is wrong` (line and column 1-based; 0 when
/// unknown, e.g. a missing file), so editors can jump to it.
class ParseError : public Error
{
public:
    ParseError(const std::string& file, int line, int column, const std::string& field, const std::string& what);

    const std::string& file() const { return mFile; }
    int line() const { return mLine; }
    int column() const { return mColumn; }
    const std::string& field() const { return mField; }

private:
    std::string mFile, mField;
    int mLine, mColumn;
};

/// A request that is well formed but cannot be carried out: a scene that would
/// need more memory than allowed, a frame that does not exist, an unwritable path.
class InputError : public Error
{
public:
    explicit InputError(const std::string& message)
        : Error(message)
    {}
};

/// Reading or writing a file failed.
class IoError : public Error
{
public:
    explicit IoError(const std::string& message)
        : Error(message)
    {}
};

} // namespace softvdb
