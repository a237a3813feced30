#pragma once
/// @file YamlReader.h
/// @brief Typed reads out of yaml-cpp nodes for the scene and rig readers:
/// every problem becomes a ParseError at the node's line and column, naming
/// the field by its path (`keys[2].axes[1]`). Internal to the library.

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Math.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace softvdb {

/// The deepest nesting of flow collections ([ ] and { }) outside quotes and
/// comments, with the line and column where it is reached (1-based).
inline int flowNesting(const std::string& text, int& line, int& column)
{
    int depth = 0, deepest = 0, row = 1, col = 0;
    char quote = 0;
    bool comment = false;
    line = column = 0;
    for (const char c : text) {
        ++col;
        if (c == '\n') {
            ++row;
            col = 0;
            comment = false;
            continue;
        }
        if (comment) continue;
        if (quote) {
            if (c == quote) quote = 0;
            continue;
        }
        if (c == '"' || c == '\'')
            quote = c;
        else if (c == '#')
            comment = true;
        else if (c == '[' || c == '{') {
            if (++depth > deepest) {
                deepest = depth;
                line = row;
                column = col;
            }
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return deepest;
}

/// A hint for the usual causes of a YAML syntax error at `line` (1-based):
/// a tab in the indentation, entries that do not line up.
inline std::string yamlSyntaxHint(const std::string& text, int line)
{
    std::size_t start = 0;
    for (int row = 1; row < line - 1 && start != std::string::npos; ++row) start = text.find('\n', start) + 1;
    // The error line and the one before it.
    for (int k = 0; k < 2 && start != std::string::npos && start < text.size(); ++k) {
        const std::size_t end = text.find('\n', start);
        const std::string row = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
        const std::size_t indent = row.find_first_not_of(" \t");
        if (row.substr(0, indent).find('\t') != std::string::npos) {
            return " (a line is indented with a tab: YAML indents with spaces only)";
        }
        start = end == std::string::npos ? end : end + 1;
    }
    return " (check the indentation: the entries of one list or mapping must line up, and each list entry "
           "starts with '- ')";
}

/// Parses YAML text; a syntax error becomes a ParseError at its line and
/// column, with a hint; nesting deeper than kMaxNesting is refused before
/// the parser meets it.
/// The line of a document marker ('---' at a line's start) that begins a
/// second document with content, or 0. YAML::Load reads the first document
/// only, so a second would be dropped unseen; yaml-cpp's LoadAll, which
/// would tell, loops forever on some malformed streams. A marker before any
/// content opens the first document, and one with nothing after it ends
/// the file: neither counts.
inline int secondDocumentLine(const std::string& text)
{
    const auto isMarker = [](std::string_view line) {
        return line.substr(0, 3) == "---" && (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
    };
    const auto hasContent = [](std::string_view line) {
        const std::size_t at = line.find_first_not_of(" \t\r");
        return at != std::string_view::npos && line[at] != '#';
    };
    bool content = false; // the first document has some
    int marker = 0;       // the line of the first marker after it
    int number = 0;
    for (std::size_t start = 0; start <= text.size();) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view line(text.data() + start, end - start);
        start = end + 1;
        ++number;
        if (isMarker(line)) {
            if (!content) {
                content = hasContent(line.substr(3)); // "--- {keys: …}" opens the first document
                continue;
            }
            if (marker == 0) marker = number;
            if (hasContent(line.substr(3))) return marker;
            continue;
        }
        if (line.substr(0, 3) == "..." || !hasContent(line)) continue;
        if (marker != 0) return marker;
        content = true;
    }
    return 0;
}

inline YAML::Node loadYaml(const std::string& text, const std::string& sourceName)
{
    int line = 0, column = 0;
    const int nesting = flowNesting(text, line, column);
    if (nesting > kMaxNesting) {
        throw ParseError(sourceName, line, column, "",
                         "lists and mappings nest " + std::to_string(nesting) + " levels deep here, more than the "
                             + std::to_string(kMaxNesting) + " a file may");
    }
    if (const int second = secondDocumentLine(text)) {
        throw ParseError(sourceName, second, 1, "",
                         "a second YAML document (after '---'); a scene file is one document");
    }
    try {
        return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        throw ParseError(sourceName, e.mark.line + 1, e.mark.column + 1, "",
                         e.msg + yamlSyntaxHint(text, e.mark.line + 1));
    }
}

/// Reads typed values out of YAML nodes and turns every problem into a
/// ParseError at the node's line and column, naming the field by its path.
class YamlReader
{
public:
    explicit YamlReader(std::string file, std::vector<std::string>* warnings = nullptr)
        : mFile(std::move(file))
        , mWarnings(warnings)
    {}

    /// A located warning, kept when the reader was given a list for them.
    void warn(const YAML::Node& node, const std::string& field, const std::string& what) const
    {
        if (!mWarnings) return;
        const YAML::Mark mark = node.Mark();
        const bool known = !mark.is_null();
        mWarnings->push_back(
            ParseError(mFile, known ? mark.line + 1 : 0, known ? mark.column + 1 : 0, field, what).what());
    }

    [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& what) const
    {
        const YAML::Mark mark = node.Mark();
        const bool known = !mark.is_null();
        throw ParseError(mFile, known ? mark.line + 1 : 0, known ? mark.column + 1 : 0, field, what);
    }

    void requireMap(const YAML::Node& node, const std::string& field) const
    {
        if (!node.IsMap()) fail(node, field, "expected a mapping of fields");
    }

    /// Unknown fields are errors (a typo must not be silently ignored).
    void checkFields(const YAML::Node& node, const std::string& field, std::initializer_list<const char*> allowed) const
    {
        checkFields(node, field, std::vector<std::string>(allowed.begin(), allowed.end()));
    }
    void checkFields(const YAML::Node& node, const std::string& field, const std::vector<std::string>& allowed) const
    {
        requireMap(node, field);
        std::vector<std::string> seen; // a mapping's fields are few: a list is enough
        for (auto it = node.begin(); it != node.end(); ++it) {
            const std::string name = it->first.Scalar();
            // yaml-cpp keeps both of a repeated field and reads the first:
            // the second would be ignored without a word.
            if (std::find(seen.begin(), seen.end(), name) != seen.end())
                fail(it->first, join(field, name), "appears twice in this mapping");
            seen.push_back(name);
            if (std::none_of(allowed.begin(), allowed.end(), [&](const std::string& a) { return name == a; })) {
                std::string list;
                for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
                fail(it->first, join(field, name), "unknown field (expected one of: " + list + ")");
            }
        }
    }

    static std::string join(const std::string& parent, const std::string& child)
    {
        return parent.empty() ? child : parent + "." + child;
    }

    YAML::Node required(const YAML::Node& map, const std::string& field, const char* name) const
    {
        const YAML::Node node = map[name];
        if (!node) fail(map, join(field, name), "required field is missing");
        return node;
    }

    double number(const YAML::Node& node, const std::string& field) const
    {
        if (!node.IsScalar()) fail(node, field, "expected a number");
        double value = 0.0;
        try {
            value = node.as<double>();
        } catch (const YAML::Exception&) {
            fail(node, field, "expected a number, got '" + node.Scalar() + "'");
        }
        if (!std::isfinite(value)) fail(node, field, "must be a finite number, got '" + node.Scalar() + "'");
        return value;
    }

    double positive(const YAML::Node& node, const std::string& field) const
    {
        const double value = number(node, field);
        if (!(value > 0.0)) fail(node, field, "must be > 0, got " + node.Scalar());
        return value;
    }

    int integer(const YAML::Node& node, const std::string& field, int minimum) const
    {
        const double value = number(node, field);
        if (value != std::floor(value)) fail(node, field, "expected an integer, got " + node.Scalar());
        if (std::abs(value) > 1e9) fail(node, field, "an integer must be within ±1e9, got " + node.Scalar());
        if (value < minimum) fail(node, field, "must be ≥ " + std::to_string(minimum) + ", got " + node.Scalar());
        return int(value);
    }

    bool boolean(const YAML::Node& node, const std::string& field) const
    {
        if (!node.IsScalar()) fail(node, field, "expected true or false");
        try {
            return node.as<bool>();
        } catch (const YAML::Exception&) {
            fail(node, field, "expected true or false, got '" + node.Scalar() + "'");
        }
    }

    std::string string(const YAML::Node& node, const std::string& field) const
    {
        if (!node.IsScalar()) fail(node, field, "expected a string");
        return node.Scalar();
    }

    Vec3d vec3(const YAML::Node& node, const std::string& field) const
    {
        if (!node.IsSequence() || node.size() != 3) fail(node, field, "expected a list of 3 numbers");
        Vec3d v;
        for (int i = 0; i < 3; ++i) v[i] = number(node[i], field + "[" + std::to_string(i) + "]");
        return v;
    }

    Vec3d positiveVec3(const YAML::Node& node, const std::string& field) const
    {
        const Vec3d v = vec3(node, field);
        for (int i = 0; i < 3; ++i) positive(node[i], field + "[" + std::to_string(i) + "]");
        return v;
    }

    Vec3d direction(const YAML::Node& node, const std::string& field) const
    {
        const Vec3d v = vec3(node, field);
        if (!(v.length() > 0.0)) fail(node, field, "must not be the zero vector");
        return v;
    }

    /// A number in [lo, hi] (both finite), with the range in the message.
    double inRange(const YAML::Node& node, const std::string& field, double lo, double hi) const
    {
        const double value = number(node, field);
        if (lo > 0.0 && !(value > 0.0)) fail(node, field, "must be > 0, got " + node.Scalar());
        if (!(value >= lo && value <= hi)) {
            std::ostringstream range;
            range << "must be between " << lo << " and " << hi << ", got " << node.Scalar();
            fail(node, field, range.str());
        }
        return value;
    }

    /// A vector whose components are each in [lo, hi].
    Vec3d vec3InRange(const YAML::Node& node, const std::string& field, double lo, double hi) const
    {
        const Vec3d v = vec3(node, field);
        for (int i = 0; i < 3; ++i) inRange(node[i], field + "[" + std::to_string(i) + "]", lo, hi);
        return v;
    }

    /// An integer in [minimum, maximum].
    int integerInRange(const YAML::Node& node, const std::string& field, int minimum, int maximum) const
    {
        const int value = integer(node, field, minimum);
        if (value > maximum) {
            fail(node, field, "must be at most " + std::to_string(maximum) + ", got " + node.Scalar());
        }
        return value;
    }

private:
    std::string mFile;
    std::vector<std::string>* mWarnings;
};

} // namespace softvdb
