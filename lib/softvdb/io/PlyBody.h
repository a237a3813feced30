#pragma once
/// @file PlyBody.h
/// @brief Whether a PLY file's body holds what its header says, walked
/// without being kept: the mesh completeness check wants it exact, the
/// particle reader wants no element after `vertex` cut short.

#include "softvdb/io/PlyHeader.h"

#include <cstddef>
#include <optional>

namespace softvdb {

class RegularFile;

struct PlyBodyExtent
{
    /// The index in header.elements of the element whose rows the file
    /// ends inside (or before); none when every element's rows are there.
    std::optional<std::size_t> shortIn;
    /// More after the last element's rows than nothing: bytes of a binary
    /// body, non-empty lines of an ASCII one.
    bool trailing = false;
    /// An ASCII body whose last line has no newline (a writer cut mid-line).
    bool unterminated = false;

    bool whole() const { return !shortIn && !trailing && !unterminated; }
};

/// Walks the body of `file` from header.dataOffset: a binary body row by
/// row (a list's length is read, its items skipped), an ASCII body a
/// non-empty line a row. Reads the file once, in blocks; keeps none of it.
PlyBodyExtent measurePlyBody(const RegularFile& file, const PlyHeader& header);

} // namespace softvdb
