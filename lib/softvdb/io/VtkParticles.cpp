// Legacy VTK particles: POINTS and the point or field data arrays velocity
// (or v) and id (ParticleIO.h), as SPlisHSPlasH writes them.
#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/Limits.h"
#include "softvdb/io/ParticleIO.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

namespace softvdb {

namespace {

/// Bit: 0 or 1, packed eight a byte in a binary file. String: text, one a
/// line in ASCII, each after a length prefix in binary; read past, never kept.
enum class VtkType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64, Bit, String };

std::optional<VtkType> vtkType(const std::string& name)
{
    // vtkIdType is written as a 4-byte int, whatever its size in memory
    // (vtkDataWriter and vtkDataReader both say so).
    static const std::pair<const char*, VtkType> kNames[] = {{"char", VtkType::Int8},
                                                             {"signed_char", VtkType::Int8},
                                                             {"unsigned_char", VtkType::UInt8},
                                                             {"short", VtkType::Int16},
                                                             {"unsigned_short", VtkType::UInt16},
                                                             {"int", VtkType::Int32},
                                                             {"unsigned_int", VtkType::UInt32},
                                                             {"long", VtkType::Int64},
                                                             {"unsigned_long", VtkType::UInt64},
                                                             {"vtktypeint64", VtkType::Int64},
                                                             {"vtktypeuint64", VtkType::UInt64},
                                                             {"vtkidtype", VtkType::Int32},
                                                             {"float", VtkType::Float32},
                                                             {"double", VtkType::Float64},
                                                             {"bit", VtkType::Bit},
                                                             {"string", VtkType::String},
                                                             {"utf8_string", VtkType::String}};
    // VTK's own reader takes its type names in any case (vtkIdType).
    std::string lower = name;
    for (char& ch : lower) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    for (const auto& [n, t] : kNames) {
        if (lower == n) return t;
    }
    return std::nullopt;
}

/// A word of the file as a message shows it: bytes outside printable ASCII
/// as \xNN (a binary block read as a keyword is anything).
std::string shown(const std::string& word)
{
    std::string out;
    for (const char ch : word.substr(0, 40)) {
        const auto byte = static_cast<unsigned char>(ch);
        if (byte >= 0x20 && byte < 0x7f) {
            out += ch;
        } else {
            static const char kHex[] = "0123456789ABCDEF";
            out += "\\x";
            out += kHex[byte >> 4];
            out += kHex[byte & 15];
        }
    }
    return word.size() > 40 ? out + "…" : out;
}

/// A keyword as VTK's reader compares it, in upper case.
std::string upper(std::string word)
{
    for (char& ch : word) ch = char(std::toupper(static_cast<unsigned char>(ch)));
    return word;
}

std::size_t sizeOf(VtkType t)
{
    switch (t) {
    case VtkType::Int8:
    case VtkType::UInt8: return 1;
    case VtkType::Int16:
    case VtkType::UInt16: return 2;
    case VtkType::Int32:
    case VtkType::UInt32:
    case VtkType::Float32: return 4;
    case VtkType::Int64:
    case VtkType::UInt64:
    case VtkType::Float64: return 8;
    case VtkType::Bit:
    case VtkType::String: return 0; // not a fixed size a value
    }
    return 0;
}

/// The file as text lines and binary blocks, front to back.
class VtkCursor
{
public:
    VtkCursor(std::string bytes, std::string path)
        : mBytes(std::move(bytes))
        , mPath(std::move(path))
    {}

    /// The next non-empty line's words, or none at the end.
    std::optional<std::vector<std::string>> words()
    {
        while (mAt < mBytes.size()) {
            const std::size_t end = std::min(mBytes.find('\n', mAt), mBytes.size());
            std::string line = mBytes.substr(mAt, end - mAt);
            mAt = end + 1;
            ++mLine;
            std::istringstream in(line);
            std::vector<std::string> w;
            for (std::string s; in >> s;) w.push_back(s);
            if (!w.empty()) return w;
        }
        return std::nullopt;
    }
    std::string line()
    {
        const std::size_t end = std::min(mBytes.find('\n', mAt), mBytes.size());
        std::string l = mBytes.substr(mAt, end - mAt);
        mAt = end + 1;
        ++mLine;
        if (!l.empty() && l.back() == '\r') l.pop_back();
        return l;
    }
    /// The next non-empty line's words without taking them.
    std::optional<std::vector<std::string>> peekWords()
    {
        const std::size_t at = mAt;
        const int line = mLine;
        std::optional<std::vector<std::string>> w = words();
        mAt = at;
        mLine = line;
        return w;
    }
    int lineNumber() const { return mLine; }
    std::size_t fileBytes() const { return mBytes.size(); }
    [[noreturn]] void fail(const std::string& what) const { throw ParseError(mPath, mLine, 0, "", what); }

    /// `count` values of `type`, as doubles (binary: big-endian, then the
    /// line break that follows; ASCII: whitespace-separated).
    std::vector<double> values(std::size_t count, VtkType type, bool binary)
    {
        std::vector<double> out;
        if (type == VtkType::String) {
            skipStrings(count, binary);
            return std::vector<double>(count, 0.0);
        }
        if (binary && type == VtkType::Bit) {
            // Packed, the first value in a byte's high bit (vtkDataWriter).
            const std::size_t bytes = count / 8 + (count % 8 != 0);
            if (bytes > mBytes.size() - std::min(mAt, mBytes.size())) {
                fail(std::to_string(count) + " bits need more bytes than the file holds: it is truncated");
            }
            out.resize(count);
            for (std::size_t i = 0; i < count; ++i) {
                out[i] = double((static_cast<unsigned char>(mBytes[mAt + i / 8]) >> (7 - i % 8)) & 1);
            }
            mAt += bytes;
            if (mAt < mBytes.size() && mBytes[mAt] == '\n') ++mAt;
            return out;
        }
        if (binary) {
            const std::size_t size = sizeOf(type);
            if (double(count) * double(size) > double(mBytes.size() - std::min(mAt, mBytes.size()))) {
                fail(std::to_string(count) + " values need more bytes than the file holds: it is truncated");
            }
            out.resize(count);
            for (std::size_t i = 0; i < count; ++i) {
                unsigned char b[8];
                for (std::size_t k = 0; k < size; ++k) b[k] = static_cast<unsigned char>(mBytes[mAt + size - 1 - k]);
                mAt += size;
                switch (type) {
                case VtkType::Int8: out[i] = double(std::int8_t(b[0])); break;
                case VtkType::UInt8: out[i] = double(b[0]); break;
                case VtkType::Int16: {
                    std::int16_t v;
                    std::memcpy(&v, b, 2);
                    out[i] = v;
                    break;
                }
                case VtkType::UInt16: {
                    std::uint16_t v;
                    std::memcpy(&v, b, 2);
                    out[i] = v;
                    break;
                }
                case VtkType::Int32: {
                    std::int32_t v;
                    std::memcpy(&v, b, 4);
                    out[i] = v;
                    break;
                }
                case VtkType::UInt32: {
                    std::uint32_t v;
                    std::memcpy(&v, b, 4);
                    out[i] = v;
                    break;
                }
                case VtkType::Int64: {
                    std::int64_t v;
                    std::memcpy(&v, b, 8);
                    out[i] = double(v);
                    break;
                }
                case VtkType::UInt64: {
                    std::uint64_t v;
                    std::memcpy(&v, b, 8);
                    out[i] = double(v);
                    break;
                }
                case VtkType::Float32: {
                    float v;
                    std::memcpy(&v, b, 4);
                    out[i] = v;
                    break;
                }
                case VtkType::Float64: {
                    double v;
                    std::memcpy(&v, b, 8);
                    out[i] = v;
                    break;
                }
                case VtkType::Bit:
                case VtkType::String: break; // read above
                }
            }
            // The line break after a binary block.
            if (mAt < mBytes.size() && mBytes[mAt] == '\n') ++mAt;
            return out;
        }
        // ASCII: at least two bytes a value.
        if (double(count) * 2.0 > double(mBytes.size()))
            fail(std::to_string(count) + " values are more than the file can hold");
        out.reserve(count);
        while (out.size() < count) {
            const std::optional<std::vector<std::string>> w = words();
            if (!w)
                fail("the file ends after " + std::to_string(out.size()) + " of " + std::to_string(count) + " values");
            for (const std::string& s : *w) {
                char* end = nullptr;
                const double v = std::strtod(s.c_str(), &end);
                if (end == s.c_str() || *end != '\0') fail("'" + s + "' is not a number");
                out.push_back(v);
            }
        }
        if (out.size() != count) fail("more values on a line than the array holds");
        return out;
    }

private:
    /// `count` strings read past. ASCII: a line each (VTK escapes spaces as
    /// %20). Binary: each after a big-endian length whose top two bits say
    /// its size (vtkDataWriter): 11 one byte, 10 two, 01 four, 00 eight.
    void skipStrings(std::size_t count, bool binary)
    {
        if (!binary) {
            if (count > mBytes.size() - std::min(mAt, mBytes.size()))
                fail(std::to_string(count) + " strings are more than the file can hold");
            for (std::size_t i = 0; i < count; ++i) {
                if (mAt >= mBytes.size())
                    fail("the file ends after " + std::to_string(i) + " of " + std::to_string(count) + " strings");
                line();
            }
            return;
        }
        for (std::size_t i = 0; i < count; ++i) {
            if (mAt >= mBytes.size())
                fail("the file ends after " + std::to_string(i) + " of " + std::to_string(count) + " strings");
            const unsigned char first = static_cast<unsigned char>(mBytes[mAt]);
            const int tag = first >> 6;
            const std::size_t prefix = tag == 3 ? 1 : tag == 2 ? 2 : tag == 1 ? 4 : 8;
            if (prefix > mBytes.size() - mAt) fail("the file ends inside a string's length: it is truncated");
            std::uint64_t length = first & 0x3f;
            for (std::size_t k = 1; k < prefix; ++k) length = length << 8 | static_cast<unsigned char>(mBytes[mAt + k]);
            mAt += prefix;
            if (length > mBytes.size() - mAt)
                fail("a string of " + std::to_string(length) + " bytes runs past the end of the file: it is truncated");
            mAt += std::size_t(length);
        }
        if (mAt < mBytes.size() && mBytes[mAt] == '\n') ++mAt;
    }

    std::string mBytes, mPath;
    std::size_t mAt = 0;
    int mLine = 0;
};

/// A count in a header. Each thing counted takes at least a byte of the
/// file, so a count beyond the file's size is refused before anything is
/// allocated or multiplied.
std::size_t count(VtkCursor& c, const std::string& word)
{
    char* end = nullptr;
    errno = 0;
    const unsigned long long n = std::strtoull(word.c_str(), &end, 10);
    if (end == word.c_str() || *end != '\0' || word[0] == '-' || errno == ERANGE)
        c.fail("'" + word + "' is not a count");
    if (n > c.fileBytes()) c.fail("the count " + word + " is more than the file can hold: it is truncated or corrupt");
    return std::size_t(n);
}

/// a · b values, refused where that is more than the file can hold (which
/// also keeps the product from wrapping).
std::size_t valueCount(VtkCursor& c, std::size_t a, std::size_t b)
{
    if (a != 0 && b > c.fileBytes() / a) {
        c.fail(std::to_string(a) + " × " + std::to_string(b) + " values are more than the file can hold");
    }
    return a * b;
}

VtkType typeOf(VtkCursor& c, const std::string& word)
{
    const std::optional<VtkType> t = vtkType(word);
    if (!t) c.fail("unknown data type '" + shown(word) + "'");
    return *t;
}

/// The attribute section arrays belong to: POINT_DATA's, CELL_DATA's, or
/// none before either (a dataset's FIELD).
enum class Section { Dataset, Points, Cells };

/// An array by name: keeps id and velocity (v), skips the rest. Point data
/// of those names must hold a value (id) or three (velocity) for each
/// point. A dataset's field array of another size is not per point, and
/// cell data never is: both are skipped.
void takeArray(Particles& out, const std::string& name, std::size_t components, const std::vector<double>& data,
               std::size_t points, Section section, VtkCursor& c)
{
    if (section == Section::Cells) return;
    const bool perPoint = section == Section::Points;
    const bool ours = name == "id" || name == "velocity" || name == "v";
    const std::size_t wanted = name == "id" ? 1 : 3;
    if (ours && perPoint && (components != wanted || data.size() != components * points)) {
        c.fail(name + ": " + std::to_string(components) + " component" + (components == 1 ? "" : "s") + " × "
               + std::to_string(components == 0 ? 0 : data.size() / components) + " tuples, where "
               + std::to_string(points) + " points need " + std::to_string(wanted) + " × " + std::to_string(points));
    }
    if (data.size() != components * points) return; // cell data or another size: not per point
    if (name == "id" && components == 1) {
        out.ids.resize(points);
        for (std::size_t i = 0; i < points; ++i) out.ids[i] = std::int64_t(data[i]);
    } else if ((name == "velocity" || name == "v") && components == 3) {
        out.velocities.resize(points);
        for (std::size_t i = 0; i < points; ++i) {
            out.velocities[i] = Vec3f(float(data[3 * i]), float(data[3 * i + 1]), float(data[3 * i + 2]));
        }
    }
    (void)c;
}

} // namespace

Particles readVtkParticles(const std::string& path)
{
    Particles out;
    out.source = path;
    VtkCursor c(readInputFile(path, "particle", kMaxParticleFileBytes), path);
    const std::string magic = c.line();
    if (magic.rfind("# vtk DataFile Version", 0) != 0)
        c.fail("is not a legacy VTK file (no '# vtk DataFile Version' line)");
    const double version = std::strtod(magic.c_str() + std::strlen("# vtk DataFile Version"), nullptr);
    c.line(); // the title
    const std::optional<std::vector<std::string>> format = c.words();
    if (!format || (upper(format->at(0)) != "BINARY" && upper(format->at(0)) != "ASCII")) {
        c.fail("expected BINARY or ASCII");
    }
    const bool binary = upper(format->at(0)) == "BINARY";
    const std::optional<std::vector<std::string>> dataset = c.words();
    if (!dataset || dataset->size() != 2 || upper(dataset->at(0)) != "DATASET"
        || (upper(dataset->at(1)) != "UNSTRUCTURED_GRID" && upper(dataset->at(1)) != "POLYDATA")) {
        c.fail("expected DATASET UNSTRUCTURED_GRID or POLYDATA");
    }
    std::size_t points = 0;
    bool havePoints = false;
    Section section = Section::Dataset;
    std::size_t tuples = 0; // of the section's arrays
    while (const std::optional<std::vector<std::string>> w = c.words()) {
        const std::string key = upper(w->at(0));
        if (key == "POINTS") {
            if (w->size() != 3) c.fail("expected POINTS n float|double");
            points = count(c, w->at(1));
            const VtkType type = typeOf(c, w->at(2));
            if (type != VtkType::Float32 && type != VtkType::Float64) c.fail("POINTS must be float or double");
            const std::vector<double> xyz = c.values(valueCount(c, 3, points), type, binary);
            out.positions.resize(points);
            for (std::size_t i = 0; i < points; ++i)
                out.positions[i] = Vec3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
            havePoints = true;
        } else if (key == "CELLS" || key == "VERTICES" || key == "LINES" || key == "POLYGONS"
                   || key == "TRIANGLE_STRIPS") {
            if (w->size() != 3) c.fail("expected " + key + " n size");
            const std::size_t cells = count(c, w->at(1)), size = count(c, w->at(2));
            if (version >= 5.0) {
                // VTK 5: an OFFSETS and a CONNECTIVITY array.
                const std::optional<std::vector<std::string>> offsets = c.words();
                if (!offsets || offsets->size() != 2 || offsets->at(0) != "OFFSETS") c.fail("expected OFFSETS");
                c.values(cells, typeOf(c, offsets->at(1)), binary);
                const std::optional<std::vector<std::string>> conn = c.words();
                if (!conn || conn->size() != 2 || conn->at(0) != "CONNECTIVITY") c.fail("expected CONNECTIVITY");
                c.values(size, typeOf(c, conn->at(1)), binary);
            } else {
                c.values(size, VtkType::Int32, binary); // each cell: its count, then its point indices
            }
        } else if (key == "CELL_TYPES") {
            if (w->size() != 2) c.fail("expected CELL_TYPES n");
            c.values(count(c, w->at(1)), VtkType::Int32, binary);
        } else if (key == "POINT_DATA" || key == "CELL_DATA") {
            if (w->size() != 2) c.fail("expected " + key + " n");
            const std::size_t n = count(c, w->at(1));
            if (key == "POINT_DATA" && havePoints && n != points)
                c.fail("POINT_DATA " + w->at(1) + " does not match the " + std::to_string(points) + " POINTS");
            section = key == "POINT_DATA" ? Section::Points : Section::Cells;
            tuples = n;
        } else if (key == "SCALARS") {
            if (w->size() < 3) c.fail("expected SCALARS name type [components]");
            const std::size_t components = w->size() >= 4 ? count(c, w->at(3)) : 1;
            const VtkType type = typeOf(c, w->at(2));
            const std::optional<std::vector<std::string>> table = c.words();
            if (!table || upper(table->at(0)) != "LOOKUP_TABLE") c.fail("expected LOOKUP_TABLE after SCALARS");
            takeArray(out, w->at(1), components, c.values(valueCount(c, components, tuples), type, binary), points,
                      section, c);
        } else if (key == "VECTORS" || key == "NORMALS") {
            if (w->size() != 3) c.fail("expected " + key + " name type");
            takeArray(out, w->at(1), 3, c.values(valueCount(c, 3, tuples), typeOf(c, w->at(2)), binary), points,
                      section, c);
        } else if (key == "TENSORS" || key == "TENSORS6") {
            if (w->size() != 3) c.fail("expected " + key + " name type");
            c.values(valueCount(c, key == "TENSORS" ? 9 : 6, tuples), typeOf(c, w->at(2)), binary);
        } else if (key == "TEXTURE_COORDINATES") {
            if (w->size() != 4) c.fail("expected TEXTURE_COORDINATES name dimension type");
            c.values(valueCount(c, count(c, w->at(2)), tuples), typeOf(c, w->at(3)), binary);
        } else if (key == "COLOR_SCALARS") {
            // Bytes in a binary file, floats in an ASCII one.
            if (w->size() != 3) c.fail("expected COLOR_SCALARS name components");
            c.values(valueCount(c, count(c, w->at(2)), tuples), binary ? VtkType::UInt8 : VtkType::Float32, binary);
        } else if (key == "LOOKUP_TABLE") {
            // A table of RGBA colours (bytes in a binary file).
            if (w->size() != 3) c.fail("expected LOOKUP_TABLE name size");
            c.values(valueCount(c, 4, count(c, w->at(2))), binary ? VtkType::UInt8 : VtkType::Float32, binary);
        } else if (key == "FIELD") {
            if (w->size() != 3) c.fail("expected FIELD name arrays");
            const std::size_t arrays = count(c, w->at(2));
            for (std::size_t a = 0; a < arrays; ++a) {
                const std::optional<std::vector<std::string>> head = c.words();
                if (head && head->size() == 1 && upper(head->at(0)) == "NULL_ARRAY") continue;
                if (!head || head->size() != 4) c.fail("expected NAME components tuples type");
                const std::size_t components = count(c, head->at(1)), arrayTuples = count(c, head->at(2));
                const VtkType type = typeOf(c, head->at(3));
                const std::vector<double> data = c.values(valueCount(c, components, arrayTuples), type, binary);
                if (type == VtkType::String) {
                    // Names, not numbers: an `id` of strings is no particle id.
                } else if (section == Section::Points || arrayTuples == points) {
                    takeArray(out, head->at(0), components, data, points, section, c);
                }
                // VTK 5 writes an array's METADATA block after it.
                if (const std::optional<std::vector<std::string>> next = c.peekWords();
                    next && upper(next->at(0)) == "METADATA") {
                    c.words();
                    while (!c.line().empty()) {}
                }
            }
        } else if (key == "METADATA") {
            // Skipped to its closing blank line.
            while (!c.line().empty()) {}
        } else {
            c.fail("unknown section '" + shown(w->at(0)) + "'"
                   + (binary && havePoints ? " (a count before it may not match its binary data)" : ""));
        }
    }
    if (!havePoints) c.fail("has no POINTS");
    for (std::size_t i = 0; i < out.positions.size(); ++i) {
        if (!isFinite(out.positions[i])) {
            throw ParseError(path, 0, 0, "", "particle " + std::to_string(i) + ": position is not finite");
        }
    }
    return out;
}

} // namespace softvdb
