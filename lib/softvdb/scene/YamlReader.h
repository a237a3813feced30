#pragma once
/// @file YamlReader.h
/// @brief Typed reads out of yaml-cpp nodes for the scene and rig readers:
/// every problem becomes a ParseError at the node's line and column, naming
/// the field by its path (`keys[2].axes[1]`). Internal to the library.

#include "softvdb/core/Error.h"
#include "softvdb/core/Math.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>

namespace softvdb {

/// Parses YAML text; a syntax error becomes a ParseError at its line and column.
inline YAML::Node loadYaml(const std::string& text, const std::string& sourceName)
{
    try {
        return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        throw ParseError(sourceName, e.mark.line + 1, e.mark.column + 1, "", e.msg);
    }
}

/// Reads typed values out of YAML nodes and turns every problem into a
/// ParseError at the node's line and column, naming the field by its path.
class YamlReader
{
public:
    explicit YamlReader(std::string file) : mFile(std::move(file)) {}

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
    void checkFields(const YAML::Node& node, const std::string& field,
                     std::initializer_list<const char*> allowed) const
    {
        requireMap(node, field);
        for (auto it = node.begin(); it != node.end(); ++it) {
            const std::string name = it->first.Scalar();
            if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; })) {
                std::string list;
                for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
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
        if (value != std::floor(value) || std::abs(value) > 1e9) {
            fail(node, field, "expected an integer, got " + node.Scalar());
        }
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

private:
    std::string mFile;
};

} // namespace softvdb
