#include "softvdb/scene/KeyFileReader.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace softvdb {

Scene parseKeyFile(std::istream& in, const std::string& sourceName)
{
    static const char* const kShortFields[] = {"x", "y", "z", "a", "b", "c", "Ra", "Rb", "Rc", "Sign", "Tag", "N"};
    static const char* const kLongFields[] = {"x",  "y",  "z",  "a",  "b",  "c",  "ax",   "ay",  "az",
                                              "bx", "by", "bz", "cx", "cy", "cz", "Sign", "Tag", "N"};
    Scene scene;
    scene.source = sourceName;
    std::string line;
    int lineNumber = 0;
    while (std::getline(in, line)) {
        ++lineNumber;
        const std::string content = line.substr(0, line.find('#'));
        // Tokens with their 1-based columns, so errors point at the number.
        std::vector<std::pair<std::string, int>> tokens;
        for (std::size_t pos = 0; pos < content.size();) {
            const std::size_t start = content.find_first_not_of(" \t\r,", pos);
            if (start == std::string::npos) break;
            const std::size_t end = content.find_first_of(" \t\r,", start);
            tokens.emplace_back(content.substr(start, end - start), int(start) + 1);
            pos = end == std::string::npos ? content.size() : end;
        }
        if (tokens.empty()) continue;
        if (tokens.size() != 12 && tokens.size() != 18) {
            throw ParseError(sourceName, lineNumber, 1, "",
                             "expected 12 numbers (x y z a b c Ra Rb Rc Sign Tag N) or 18 "
                             "(x y z a b c ax ay az bx by bz cx cy cz Sign Tag N), got "
                                 + std::to_string(tokens.size()));
        }
        const bool longForm = tokens.size() == 18;
        std::vector<double> v(tokens.size());
        for (std::size_t i = 0; i < tokens.size(); ++i) {
            const char* field = longForm ? kLongFields[i] : kShortFields[i];
            std::size_t used = 0;
            try {
                v[i] = std::stod(tokens[i].first, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used != tokens[i].first.size() || !std::isfinite(v[i])) {
                throw ParseError(sourceName, lineNumber, tokens[i].second, field,
                                 "expected a finite number, got '" + tokens[i].first + "'");
            }
        }
        const auto fail = [&](std::size_t index, const std::string& what) {
            throw ParseError(sourceName, lineNumber, tokens[index].second,
                             longForm ? kLongFields[index] : kShortFields[index], what);
        };
        const std::size_t tail = tokens.size() - 3; // Sign, Tag, N
        Key key;
        key.sourceLine = lineNumber;
        key.center = Vec3d(v[0], v[1], v[2]);
        for (int i = 0; i < 3; ++i) {
            if (!(v[3 + i] > 0.0)) fail(3 + i, "must be > 0");
            if (!(v[3 + i] >= kMinKeySize && v[3 + i] <= kMaxKeySize)) fail(3 + i, "must be between 1e-06 and 1e+09");
        }
        key.axes = Vec3d(v[3], v[4], v[5]);
        if (longForm) {
            const Vec3d ua(v[6], v[7], v[8]), ub(v[9], v[10], v[11]), uc(v[12], v[13], v[14]);
            try {
                key.worldFromLocal = rotationFromAxes(ua, ub);
            } catch (const InputError& e) {
                fail(6, e.what());
            }
            // The file gives c too: it must agree with a × b, or the frame is left-handed.
            const Vec3d expected = key.worldFromLocal.col(2);
            if (!(uc.length() > 0.0) || expected.dot(uc.unit()) < 1.0 - 1e-6) {
                fail(12, "axis c must be a × b (a right-handed orthonormal frame)");
            }
        } else {
            key.worldFromLocal = rotationFromDegrees(Vec3d(v[6], v[7], v[8]));
        }
        if (v[tail] != 0.0 && v[tail] != 1.0) fail(tail, "must be 1 (positive) or 0 (negative)");
        key.sign = v[tail] == 1.0 ? 1.0 : -1.0;
        if (v[tail + 1] != 0.0 && v[tail + 1] != 1.0) fail(tail + 1, "must be 0 (superellipsoid) or 1 (cylinder)");
        key.shape = v[tail + 1] == 0.0 ? Shape::Superellipsoid : Shape::Cylinder;
        key.kernel = Kernel(defaultKernel(key.shape));
        if (!(v[tail + 2] > 0.0)) fail(tail + 2, "must be > 0");
        if (!(v[tail + 2] >= kMinExponent && v[tail + 2] <= kMaxExponent))
            fail(tail + 2, "must be between 0.01 and 100");
        key.n = v[tail + 2];
        scene.keys.push_back(key);
    }
    if (in.bad()) throw IoError(sourceName + ": read failed");
    return scene;
}

} // namespace softvdb
