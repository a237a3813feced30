#include "softvdb/io/PlyHeader.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"

#include <algorithm>
#include <charconv>
#include <sstream>

namespace softvdb {

namespace {
constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 16;

std::vector<std::string> words(const std::string& line)
{
    std::istringstream in(line);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}
} // namespace

std::size_t plyTypeSize(PlyType type)
{
    switch (type) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
    }
    return 0;
}

std::optional<PlyType> plyTypeFromName(std::string_view name)
{
    static const std::pair<std::string_view, PlyType> kNames[] = {
        {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const auto& [n, t] : kNames) {
        if (n == name) return t;
    }
    return std::nullopt;
}

std::size_t PlyElement::fixedRowBytes() const
{
    std::size_t bytes = 0;
    for (const PlyProperty& p : properties) {
        if (p.isList) return 0;
        bytes += plyTypeSize(p.type);
    }
    return bytes;
}

int PlyElement::find(std::string_view property) const
{
    for (std::size_t i = 0; i < properties.size(); ++i) {
        if (properties[i].name == property) return int(i);
    }
    return -1;
}

const PlyElement* PlyHeader::find(std::string_view element) const
{
    for (const PlyElement& e : elements) {
        if (e.name == element) return &e;
    }
    return nullptr;
}

PlyHeader readPlyHeader(const RegularFile& file, const std::string& path)
{
    std::string text(std::size_t(std::min<std::uint64_t>(file.size(), kMaxHeaderBytes)), '\0');
    if (!file.readAt(text.data(), text.size(), 0)) throw ParseError(path, 0, 0, "", "cannot read the PLY header");
    // "ply", then only white space to the end of the line (as for every line after it).
    const std::size_t firstEnd = text.find('\n');
    if (text.compare(0, 3, "ply") != 0
        || text.find_first_not_of(" \t\r", 3) != (firstEnd == std::string::npos ? text.size() : firstEnd)) {
        throw ParseError(path, 1, 1, "", "is not a PLY file (it does not start with 'ply')");
    }
    PlyHeader header;
    bool format = false;
    std::size_t at = 0;
    for (int line = 1;; ++line) {
        const std::size_t end = text.find('\n', at);
        if (end == std::string::npos) {
            throw ParseError(path, line, 0, "",
                             "no end_header in the first " + std::to_string(kMaxHeaderBytes >> 10)
                                 + " KiB: the header is cut short or is not a PLY header");
        }
        std::string content = text.substr(at, end - at);
        if (!content.empty() && content.back() == '\r') content.pop_back();
        at = end + 1;
        const std::vector<std::string> w = words(content);
        const auto fail = [&](const std::string& what) { throw ParseError(path, line, 1, "", what); };
        if (line == 1 || w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "end_header") {
            if (!format) fail("end_header before the format line");
            header.dataOffset = at;
            header.lines = line;
            return header;
        }
        if (w[0] == "format") {
            if (w.size() != 3 || w[2] != "1.0")
                fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            if (w[1] == "ascii")
                header.encoding = PlyEncoding::Ascii;
            else if (w[1] == "binary_little_endian")
                header.encoding = PlyEncoding::BinaryLittleEndian;
            else if (w[1] == "binary_big_endian")
                header.encoding = PlyEncoding::BinaryBigEndian;
            else
                fail("unknown format '" + w[1] + "' (expected ascii, binary_little_endian or binary_big_endian)");
            format = true;
        } else if (w[0] == "element") {
            if (w.size() != 3) fail("expected 'element NAME COUNT'");
            if (header.find(w[1])) fail("a second element " + w[1]);
            PlyElement element;
            element.name = w[1];
            element.line = line;
            const auto [ptr, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), element.count);
            if (ec != std::errc() || ptr != w[2].data() + w[2].size())
                fail("element " + w[1] + ": count '" + w[2] + "' is not a whole number");
            header.elements.push_back(std::move(element));
        } else if (w[0] == "property") {
            if (header.elements.empty()) fail("a property before any element");
            PlyProperty property;
            if (w.size() == 5 && w[1] == "list") {
                const auto count = plyTypeFromName(w[2]);
                const auto item = plyTypeFromName(w[3]);
                if (!count || !item) fail("unknown type '" + (count ? w[3] : w[2]) + "'");
                if (*count == PlyType::Float32 || *count == PlyType::Float64)
                    fail("a list's length must have an integer type");
                property = {w[4], *item, true, *count};
            } else if (w.size() == 3) {
                const auto type = plyTypeFromName(w[1]);
                if (!type)
                    fail("unknown type '" + w[1]
                         + "' (expected char, uchar, short, ushort, int, uint, float or double)");
                property = {w[2], *type, false, PlyType::UInt8};
            } else {
                fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME'");
            }
            PlyElement& element = header.elements.back();
            if (element.find(property.name) >= 0)
                fail("element " + element.name + " has a second property " + property.name);
            element.properties.push_back(std::move(property));
        } else {
            fail("unknown header line '" + w[0] + "'");
        }
    }
}

} // namespace softvdb
