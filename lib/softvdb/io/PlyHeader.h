#pragma once
/// @file PlyHeader.h
/// @brief The header of a PLY file (Turk's format as MeshLab, Houdini and
/// Blender write it): its encoding, its elements with their counts, and the
/// properties of each with their types. Read by the mesh completeness check
/// and the particle reader.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace softvdb {

class RegularFile;

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };
enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

/// Bytes of one value of `type`.
std::size_t plyTypeSize(PlyType type);
/// The type of a PLY type name: char uchar short ushort int uint float
/// double, or int8 … float64; nothing for any other.
std::optional<PlyType> plyTypeFromName(std::string_view name);

struct PlyProperty
{
    std::string name;
    PlyType type = PlyType::Float32; ///< of the value, or of each list item
    bool isList = false;
    PlyType countType = PlyType::UInt8; ///< of a list's length
};

struct PlyElement
{
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    int line = 0; ///< of its `element` line in the header, 1-based

    /// Bytes of one binary row when no property is a list; 0 otherwise.
    std::size_t fixedRowBytes() const;
    /// The index of a property by name, or -1.
    int find(std::string_view property) const;
};

struct PlyHeader
{
    PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;
    std::vector<PlyElement> elements;
    std::uint64_t dataOffset = 0; ///< bytes of the header, `end_header\n` included
    int lines = 0;                ///< lines of the header

    /// The element of that name, or null.
    const PlyElement* find(std::string_view element) const;
};

/// Reads and parses the header at the start of `file`. Throws ParseError
/// naming `path`, the header's line and what is wrong: not a PLY file, an
/// unknown format or type, a property before any element, a count that is
/// not a number, no `end_header` within 64 KiB.
PlyHeader readPlyHeader(const RegularFile& file, const std::string& path);

} // namespace softvdb
