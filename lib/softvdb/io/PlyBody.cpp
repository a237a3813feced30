#include "softvdb/io/PlyBody.h"

#include "softvdb/core/InputFile.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace softvdb {

namespace {

/// A binary body: false from `rows` when the file ends inside the element.
bool walkBinaryElement(BlockReader& in, const PlyElement& element, bool big)
{
    if (const std::size_t row = element.fixedRowBytes(); row > 0 || element.properties.empty()) {
        if (row > 0 && element.count > UINT64_MAX / row) return false;
        return in.skip(std::uint64_t(row) * element.count);
    }
    for (std::uint64_t r = 0; r < element.count; ++r) {
        for (const PlyProperty& p : element.properties) {
            if (!p.isList) {
                if (!in.skip(plyTypeSize(p.type))) return false;
                continue;
            }
            std::uint64_t length = 0;
            const std::size_t size = plyTypeSize(p.countType);
            for (std::size_t b = 0; b < size; ++b) {
                const int c = in.next();
                if (c < 0) return false;
                length = big ? (length << 8) | std::uint64_t(c) : length | (std::uint64_t(c) << (8 * b));
            }
            // A signed length's high bit makes a count no file can hold.
            if (length > UINT64_MAX / 8 || !in.skip(length * plyTypeSize(p.type))) return false;
        }
    }
    return true;
}

} // namespace

PlyBodyExtent measurePlyBody(const RegularFile& file, const PlyHeader& header)
{
    PlyBodyExtent extent;
    BlockReader in(file, header.dataOffset);
    if (header.encoding != PlyEncoding::Ascii) {
        const bool big = header.encoding == PlyEncoding::BinaryBigEndian;
        for (std::size_t e = 0; e < header.elements.size(); ++e) {
            if (!walkBinaryElement(in, header.elements[e], big)) {
                extent.shortIn = e;
                return extent;
            }
        }
        extent.trailing = in.offset() < file.size();
        return extent;
    }
    std::uint64_t lines = 0;
    bool content = false;
    int last = '\n';
    for (int c; (c = in.next()) >= 0; last = c) {
        if (c == '\n') {
            lines += content;
            content = false;
        } else if (c != ' ' && c != '\r' && c != '\t') {
            content = true;
        }
    }
    lines += content; // a last line without its newline still holds a row
    extent.unterminated = last != '\n';
    for (std::size_t e = 0; e < header.elements.size(); ++e) {
        if (lines < header.elements[e].count) {
            extent.shortIn = e;
            return extent;
        }
        lines -= header.elements[e].count;
    }
    extent.trailing = lines > 0;
    return extent;
}

} // namespace softvdb
