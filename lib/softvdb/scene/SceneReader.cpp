#include "softvdb/scene/SceneReader.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Memory.h"
#include "softvdb/core/Text.h"
#include "softvdb/scene/YamlReader.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace softvdb {

namespace {

bool endsWith(const std::string& s, const std::string& suffix)
{
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// A linear RGB colour: components ≥ 0; above 1 is allowed (an emissive
/// look) but draws a warning, since it usually means 0–255 values.
Vec3d readColor(const YamlReader& r, const YAML::Node& node, const std::string& field)
{
    const Vec3d color = r.vec3(node, field);
    for (int i = 0; i < 3; ++i) {
        if (color[i] < 0.0) r.fail(node[i], field + "[" + std::to_string(i) + "]", "must be ≥ 0");
    }
    if (color[0] > 1.0 || color[1] > 1.0 || color[2] > 1.0) {
        r.warn(node, field, "components above 1 look like 0–255 values; colours are linear RGB from 0 to 1");
    }
    return color;
}

/// A key sized by its lone surface (`surface_radius`, `surface_axes`): the
/// reach that puts that surface, at the scene's magic, where it was asked.
/// Every shape's lone surface is its axes times a factor per axis that
/// depends on the level M/w alone, so the reach is the size over the factor.
void sizeBySurface(const YamlReader& r, const YAML::Node& sizeNode, const std::string& where, Key& key,
                   const Vec3d& surface, double magic)
{
    if (key.sign < 0.0) {
        r.fail(sizeNode, where,
               "a negative key has no surface of its own to size; give its reach ('radius' or 'axes')");
    }
    const double level = magic / key.weight;
    if (!(level < 1.0)) {
        std::ostringstream what;
        what << "a lone key of weight " << key.weight << " never exceeds the magic " << magic
             << ", so it has no surface of its own to size; raise 'weight' or give its reach";
        r.fail(sizeNode, where, what.str());
    }
    const Vec3d factor = key.falloff().surfaceAxes(Vec3d(1.0), level);
    for (int a = 0; a < 3; ++a) {
        key.axes[a] = surface[a] / factor[a];
        if (!(key.axes[a] >= kMinKeySize && key.axes[a] <= kMaxKeySize)) {
            std::ostringstream what;
            what << "needs a reach of " << key.axes[a] << " at magic " << magic << ", outside " << kMinKeySize << " to "
                 << kMaxKeySize;
            r.fail(sizeNode, where, what.str());
        }
    }
}

/// A key's size: its reach into key.axes, or the lone surface's size asked
/// by `surface_radius` / `surface_axes` (solved by sizeBySurface once the
/// kernel, sign and weight are read).
std::optional<Vec3d> readSize(const YamlReader& r, const YAML::Node& node, const std::string& field,
                              const ShapeTraits& traits, Key& key)
{
    // Size: spheres take a radius, the others three half-extents; either as
    // the reach or as the lone key's surface (solved once the rest is read).
    const char* const reachName = traits.takesRadius ? "radius" : "axes";
    const char* const surfaceName = traits.takesRadius ? "surface_radius" : "surface_axes";
    for (const char* other : {"radius", "axes", "surface_radius", "surface_axes"}) {
        if (node[other] && std::string_view(other) != reachName && std::string_view(other) != surfaceName) {
            r.fail(node[other], YamlReader::join(field, other),
                   traits.takesRadius ? "a sphere takes 'radius' or 'surface_radius'"
                                      : "only a sphere takes a radius; use 'axes' or 'surface_axes'");
        }
    }
    if (node[reachName] && node[surfaceName]) {
        r.fail(node[surfaceName], YamlReader::join(field, surfaceName),
               std::string("give '") + reachName + "' or '" + surfaceName + "', not both");
    }
    if (const YAML::Node surfaceNode = node[surfaceName]) {
        const std::string where = YamlReader::join(field, surfaceName);
        return traits.takesRadius ? Vec3d(r.inRange(surfaceNode, where, kMinKeySize, kMaxKeySize))
                                  : r.vec3InRange(surfaceNode, where, kMinKeySize, kMaxKeySize);
    }
    if (traits.takesRadius) {
        key.axes = Vec3d(
            r.inRange(r.required(node, field, "radius"), YamlReader::join(field, "radius"), kMinKeySize, kMaxKeySize));
    } else {
        key.axes =
            r.vec3InRange(r.required(node, field, "axes"), YamlReader::join(field, "axes"), kMinKeySize, kMaxKeySize);
    }
    return std::nullopt;
}

/// The magic keys are sized at, and whether any key was sized by its surface.
struct Sizing
{
    double magic;
    bool bySurface = false;
};

Key readKey(const YamlReader& r, const YAML::Node& node, const std::string& field, Sizing& sizing)
{
    static const std::vector<std::string> kKeyFields = [] {
        std::vector<std::string> fields{"shape",        "center", "axes",      "radius", "surface_radius",
                                        "surface_axes", "n",      "exponents", "kernel", "rotate",
                                        "frame",        "sign",   "weight",    "color",  "id"};
        for (const KernelTraits& k : kernelTable()) {
            if (k.parameter.present) fields.emplace_back(k.parameter.name);
        }
        return fields;
    }();
    r.checkFields(node, field, kKeyFields);
    Key key;
    key.sourceLine = node.Mark().line + 1;

    const YAML::Node shapeNode = r.required(node, field, "shape");
    const auto shape = shapeFromName(r.string(shapeNode, YamlReader::join(field, "shape")));
    if (!shape) {
        r.fail(shapeNode, YamlReader::join(field, "shape"),
               "unknown shape '" + shapeNode.Scalar() + "' (expected " + shapeNameList() + ")");
    }
    key.shape = *shape;
    const ShapeTraits& traits = shapeTraits(key.shape);
    key.center = r.vec3(r.required(node, field, "center"), YamlReader::join(field, "center"));

    const std::optional<Vec3d> surface = readSize(r, node, field, traits, key);

    // Exponents, each only where the shape uses it.
    if (const YAML::Node n = node["n"]) {
        if (!traits.takesN) {
            r.fail(n, YamlReader::join(field, "n"),
                   traits.takesExponents ? "an algebraic key takes one exponent per axis, 'exponents: [n1, n2, n3]'"
                                         : "only superellipsoid and cylinder keys take 'n'");
        }
        key.n = r.inRange(n, YamlReader::join(field, "n"), kMinExponent, kMaxExponent);
    }
    if (traits.takesExponents) {
        key.exponents = r.vec3InRange(r.required(node, field, "exponents"), YamlReader::join(field, "exponents"),
                                      kMinExponent, kMaxExponent);
    } else if (node["exponents"]) {
        r.fail(node["exponents"], YamlReader::join(field, "exponents"), "only algebraic keys take 'exponents'");
    }

    // Kernel: algebraic keys have none; a kernel takes its parameter, if any.
    KernelType kernelType = defaultKernel(key.shape);
    if (const YAML::Node k = node["kernel"]) {
        if (!traits.hasKernel) r.fail(k, YamlReader::join(field, "kernel"), "algebraic keys have no kernel");
        const auto type = kernelFromName(r.string(k, YamlReader::join(field, "kernel")));
        if (!type) {
            r.fail(k, YamlReader::join(field, "kernel"),
                   "unknown kernel '" + k.Scalar() + "' (expected " + kernelNameList() + ")");
        }
        kernelType = *type;
    }
    double parameter = NAN; // the kernel's default
    for (const KernelTraits& other : kernelTable()) {
        const KernelParameter& spec = other.parameter;
        if (!spec.present) continue;
        const YAML::Node p = node[std::string(spec.name)];
        if (!p) continue;
        const std::string where = YamlReader::join(field, std::string(spec.name));
        if (other.type != kernelType)
            r.fail(p, where, "only the " + std::string(other.name) + " kernel takes '" + std::string(spec.name) + "'");
        parameter = r.inRange(p, where, spec.minimum, spec.maximum);
    }
    key.kernel = Kernel(kernelType, parameter);

    // Frame: rotations or two axis vectors, not both.
    if (node["rotate"] && node["frame"])
        r.fail(node["frame"], YamlReader::join(field, "frame"), "give 'rotate' or 'frame', not both");
    if (const YAML::Node rotate = node["rotate"]) {
        key.worldFromLocal = rotationFromDegrees(r.vec3(rotate, YamlReader::join(field, "rotate")));
    } else if (const YAML::Node f = node["frame"]) {
        const std::string frameField = YamlReader::join(field, "frame");
        r.checkFields(f, frameField, {"a", "b"});
        const Vec3d a = r.direction(r.required(f, frameField, "a"), YamlReader::join(frameField, "a"));
        const Vec3d b = r.direction(r.required(f, frameField, "b"), YamlReader::join(frameField, "b"));
        try {
            key.worldFromLocal = rotationFromAxes(a, b);
        } catch (const InputError& e) {
            r.fail(f, frameField, e.what());
        }
    }

    if (const YAML::Node s = node["sign"]) {
        const double sign = r.number(s, YamlReader::join(field, "sign"));
        if (sign != 1.0 && sign != -1.0)
            r.fail(s, YamlReader::join(field, "sign"), "must be 1 or -1, got " + s.Scalar());
        key.sign = sign;
    }
    if (const YAML::Node w = node["weight"]) {
        // A negative weight is how other tools write a negative key; say how
        // this format writes it rather than only that the value is refused.
        if (const double weight = r.number(w, YamlReader::join(field, "weight")); weight < 0.0) {
            r.fail(w, YamlReader::join(field, "weight"),
                   "must be > 0, got " + w.Scalar() + "; a negative key takes 'sign: -1' and a positive weight");
        }
        key.weight = r.positive(w, YamlReader::join(field, "weight"));
        if (key.weight > kMaxKeyWeight) {
            r.fail(w, YamlReader::join(field, "weight"), "must be at most 1e6, got " + w.Scalar());
        }
    }
    if (const YAML::Node c = node["color"]) key.color = readColor(r, c, YamlReader::join(field, "color"));
    if (const YAML::Node id = node["id"]) {
        const std::string where = YamlReader::join(field, "id");
        key.id = r.string(id, where);
        if (const std::optional<std::string> problem = keyIdProblem(key.id)) r.fail(id, where, *problem);
    }

    if (surface) {
        const char* const surfaceName = traits.takesRadius ? "surface_radius" : "surface_axes";
        sizeBySurface(r, node[surfaceName], YamlReader::join(field, surfaceName), key, *surface, sizing.magic);
        sizing.bySurface = true;
    }

    try {
        key.validate();
    } catch (const InputError& e) {
        r.fail(node, field, e.what());
    }
    return key;
}

std::vector<Key> readKeys(const YamlReader& r, const YAML::Node& node, const std::string& field, Sizing& sizing)
{
    if (!node.IsSequence()) r.fail(node, field, "expected a list of keys");
    if (double(node.size()) > kMaxKeyInstances) {
        r.fail(node, field, "has " + std::to_string(node.size()) + " keys, more than the 10000000 a scene may");
    }
    std::vector<Key> result;
    result.reserve(node.size());
    std::unordered_map<std::string, std::size_t> ids; // unique within the list
    for (std::size_t i = 0; i < node.size(); ++i) {
        result.push_back(readKey(r, node[i], field + "[" + std::to_string(i) + "]", sizing));
        const std::string& id = result.back().id;
        if (id.empty()) continue;
        const auto [at, fresh] = ids.emplace(id, i);
        if (!fresh) {
            r.fail(node[i]["id"], field + "[" + std::to_string(i) + "].id",
                   "'" + id + "' is already the id of " + field + "[" + std::to_string(at->second) + "]");
        }
    }
    return result;
}

Camera readCamera(const YamlReader& r, const YAML::Node& node, const std::string& field)
{
    r.checkFields(node, field, {"position", "look_at", "up", "fov", "resolution"});
    Camera camera;
    camera.specified = true;
    camera.position = r.vec3(r.required(node, field, "position"), YamlReader::join(field, "position"));
    camera.lookAt = r.vec3(r.required(node, field, "look_at"), YamlReader::join(field, "look_at"));
    // Rays start at the camera in double and go to Embree in float: beyond
    // this, a step along them is lost to rounding (and Embree refuses them).
    const auto near = [&](const Vec3d& v, const char* name) {
        for (int a = 0; a < 3; ++a) {
            if (!(std::abs(v[a]) > kMaxCameraCoordinate)) continue;
            std::ostringstream what;
            what << "each coordinate must be within ±" << kMaxCameraCoordinate << ", got " << v[a];
            r.fail(node[name], YamlReader::join(field, name), what.str());
        }
    };
    near(camera.position, "position");
    near(camera.lookAt, "look_at");
    if ((camera.lookAt - camera.position).length() <= 0.0) {
        r.fail(node["look_at"], YamlReader::join(field, "look_at"), "must differ from position");
    }
    if (const YAML::Node up = node["up"]) camera.up = r.direction(up, YamlReader::join(field, "up"));
    if (const YAML::Node fov = node["fov"]) {
        camera.fovDegrees = r.number(fov, YamlReader::join(field, "fov"));
        if (!(camera.fovDegrees >= kMinFieldOfView && camera.fovDegrees < 180.0)) {
            r.fail(fov, YamlReader::join(field, "fov"), "must be at least 0.001 and below 180 degrees");
        }
    }
    if (const YAML::Node res = node["resolution"]) {
        if (!res.IsSequence() || res.size() != 2)
            r.fail(res, YamlReader::join(field, "resolution"), "expected [width, height]");
        camera.width = r.integer(res[0], YamlReader::join(field, "resolution[0]"), 1);
        camera.height = r.integer(res[1], YamlReader::join(field, "resolution[1]"), 1);
        if (camera.width > kMaxResolution || camera.height > kMaxResolution) {
            r.fail(res, YamlReader::join(field, "resolution"),
                   "at most " + std::to_string(kMaxResolution) + " pixels a side");
        }
    }
    const Vec3d forward = camera.lookAt - camera.position;
    if (forward.unit().cross(camera.up.unit()).length() < 1e-9) {
        r.fail(node["up"] ? node["up"] : node, YamlReader::join(field, "up"),
               node["up"] ? "must not be parallel to the view direction"
                          : "the default up [0, 1, 0] is parallel to the view direction; give camera.up");
    }
    return camera;
}

Light readLight(const YamlReader& r, const YAML::Node& node, const std::string& field)
{
    r.checkFields(node, field, {"direction", "position", "sky", "color", "intensity", "radius", "angle", "samples"});
    Light light;
    if (int(bool(node["direction"])) + int(bool(node["position"])) + int(bool(node["sky"])) > 1) {
        r.fail(node, field,
               "give one of 'direction' (directional light), 'position' (point light) and 'sky', not more");
    }
    if (const YAML::Node sky = node["sky"]) {
        // A sky holds its own colours and intensity; the light's own fields do not apply.
        for (const char* other : {"color", "intensity", "radius", "angle", "samples"}) {
            if (node[other])
                r.fail(node[other], YamlReader::join(field, other), "belongs inside 'sky' for a sky light");
        }
        const std::string where = YamlReader::join(field, "sky");
        if (!sky.IsMap()) r.fail(sky, where, "expected {color, ground_color, intensity, samples}");
        r.checkFields(sky, where, {"color", "ground_color", "intensity", "samples"});
        light = skyLight();
        if (const YAML::Node c = sky["color"]) light.color = readColor(r, c, YamlReader::join(where, "color"));
        if (const YAML::Node c = sky["ground_color"])
            light.groundColor = readColor(r, c, YamlReader::join(where, "ground_color"));
        if (const YAML::Node i = sky["intensity"]) {
            light.intensity = r.inRange(i, YamlReader::join(where, "intensity"), 0.0, kMaxLightIntensity);
        }
        if (const YAML::Node s = sky["samples"])
            light.samples = r.integerInRange(s, YamlReader::join(where, "samples"), 1, kMaxLightSamples);
        return light;
    }
    if (const YAML::Node d = node["direction"]) {
        light.kind = Light::Kind::Directional;
        light.direction = unitDirection(r.direction(d, YamlReader::join(field, "direction")));
    } else if (const YAML::Node p = node["position"]) {
        light.kind = Light::Kind::Point;
        light.position = r.vec3(p, YamlReader::join(field, "position"));
    } else {
        r.fail(node, field, "a light needs 'direction', 'position' or 'sky'");
    }
    if (const YAML::Node a = node["angle"]) {
        if (light.kind != Light::Kind::Directional)
            r.fail(a, YamlReader::join(field, "angle"), "is for directional lights; a point light takes 'radius'");
        light.size = r.inRange(a, YamlReader::join(field, "angle"), 0.0, kMaxLightAngle);
    }
    if (const YAML::Node rad = node["radius"]) {
        if (light.kind != Light::Kind::Point)
            r.fail(rad, YamlReader::join(field, "radius"), "is for point lights; a directional light takes 'angle'");
        light.size = r.inRange(rad, YamlReader::join(field, "radius"), 0.0, kMaxKeySize);
    }
    if (const YAML::Node s = node["samples"])
        light.samples = r.integerInRange(s, YamlReader::join(field, "samples"), 1, kMaxLightSamples);
    if (const YAML::Node c = node["color"]) light.color = readColor(r, c, YamlReader::join(field, "color"));
    if (const YAML::Node i = node["intensity"]) {
        light.intensity = r.inRange(i, YamlReader::join(field, "intensity"), 0.0, kMaxLightIntensity);
    }
    return light;
}

/// The `render` mapping into the scene's render settings.
void readRender(const YamlReader& r, const YAML::Node& render, RenderSettings& settings)
{
    r.checkFields(render, "render",
                  {"samples", "shadows", "ambient_occlusion", "ambient", "color_sharpness", "passes", "shutter"});
    if (const YAML::Node s = render["samples"]) {
        settings.samples = r.integer(s, "render.samples", 1);
        if (settings.samples > kMaxSamples) {
            r.fail(s, "render.samples", "at most " + std::to_string(kMaxSamples));
        }
    }
    if (const YAML::Node s = render["shadows"]) settings.shadows = r.boolean(s, "render.shadows");
    if (const YAML::Node s = render["shutter"]) {
        if (!s.IsSequence() || s.size() != 2)
            r.fail(s, "render.shutter", "expected [open, close], in frames relative to the rendered frame");
        const double open = r.inRange(s[0], "render.shutter[0]", -kMaxShutterFrames, kMaxShutterFrames);
        const double close = r.inRange(s[1], "render.shutter[1]", -kMaxShutterFrames, kMaxShutterFrames);
        if (close < open) r.fail(s[1], "render.shutter[1]", "must not be before the shutter opens");
        settings.shutter = std::make_pair(open, close);
    }
    if (const YAML::Node list = render["passes"]) {
        if (!list.IsSequence())
            r.fail(list, "render.passes", "expected a list of pass names (" + renderPassNames() + ")");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string where = "render.passes[" + std::to_string(i) + "]";
            const std::string name = r.string(list[i], where);
            const std::optional<RenderPass> pass = renderPassFromName(name);
            if (!pass) r.fail(list[i], where, "unknown pass '" + name + "' (expected " + renderPassNames() + ")");
            auto& passes = settings.passes;
            if (std::find(passes.begin(), passes.end(), *pass) != passes.end()) {
                r.fail(list[i], where, "'" + name + "' is listed twice");
            }
            passes.push_back(*pass);
        }
    }
    if (const YAML::Node a = render["ambient_occlusion"]) {
        settings.ambientOcclusionSamples = r.integerInRange(a, "render.ambient_occlusion", 0, kMaxAmbientOcclusionRays);
    }
    if (const YAML::Node a = render["ambient"]) {
        settings.ambient = r.inRange(a, "render.ambient", 0.0, kMaxAmbient);
    }
    if (const YAML::Node p = render["color_sharpness"]) {
        settings.colorSharpness = r.inRange(p, "render.color_sharpness", kMinColorSharpness, kMaxColorSharpness);
    }
}

/// A source's `anisotropy`: true or false, or a mapping of Yu & Turk's
/// parameters (the defaults for those it leaves out).
std::optional<AnisotropySettings> readAnisotropy(const YamlReader& r, const YAML::Node& node, const std::string& field)
{
    if (node.IsScalar()) {
        if (r.boolean(node, field)) return AnisotropySettings{};
        return std::nullopt;
    }
    if (!node.IsMap())
        r.fail(node, field,
               "expected true, false or a mapping of neighbour_radius, max_ratio, min_neighbours, smoothing");
    r.checkFields(node, field, {"neighbour_radius", "max_ratio", "min_neighbours", "smoothing"});
    AnisotropySettings a;
    if (const YAML::Node v = node["neighbour_radius"])
        a.neighbourRadius = r.inRange(v, field + ".neighbour_radius", kMinNeighbourRadius, kMaxNeighbourRadius);
    if (const YAML::Node v = node["max_ratio"]) a.maxRatio = r.inRange(v, field + ".max_ratio", 1.0, kMaxAxisRatio);
    if (const YAML::Node v = node["min_neighbours"])
        a.minNeighbours = r.integerInRange(v, field + ".min_neighbours", 0, kMaxMinNeighbours);
    if (const YAML::Node v = node["smoothing"]) a.smoothing = r.inRange(v, field + ".smoothing", 0.0, 1.0);
    return a;
}

/// The `particles` list: each source's file (relative to the scene's
/// folder) and the settings of its field.
std::vector<ParticleSource> readParticleSources(const YamlReader& r, const YAML::Node& list,
                                                const std::string& sourceName)
{
    if (!list.IsSequence()) r.fail(list, "particles", "expected a list of particle sources ({file: …, radius: …})");
    std::vector<ParticleSource> sources;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string field = "particles[" + std::to_string(i) + "]";
        const YAML::Node node = list[i];
        r.checkFields(node, field, {"file", "radius", "support_radius", "volume", "kernel", "anisotropy", "color"});
        ParticleSource source;
        source.sourceLine = node.Mark().line + 1;
        source.file = r.string(r.required(node, field, "file"), field + ".file");
        if (source.file.empty()) r.fail(node["file"], field + ".file", "must not be empty");
        const std::size_t slash = sourceName.find_last_of('/');
        if (source.file[0] != '/' && slash != std::string::npos)
            source.file = sourceName.substr(0, slash + 1) + source.file;
        if (const YAML::Node v = node["radius"])
            source.settings.radius = r.inRange(v, field + ".radius", kMinKeySize, kMaxKeySize);
        if (const YAML::Node v = node["support_radius"]) {
            source.settings.supportRadii = r.inRange(v, field + ".support_radius", kMinSupportRadii, kMaxSupportRadii);
        }
        if (const YAML::Node v = node["volume"]) {
            const std::string volume = r.string(v, field + ".volume");
            if (volume == "density")
                source.settings.volume = ParticleVolume::Density;
            else if (volume == "rest")
                source.settings.volume = ParticleVolume::Rest;
            else
                r.fail(v, field + ".volume", "unknown volume '" + volume + "' (expected density or rest)");
        }
        if (const YAML::Node k = node["kernel"]) {
            const auto type = kernelFromName(r.string(k, field + ".kernel"));
            if (!type)
                r.fail(k, field + ".kernel", "unknown kernel '" + k.Scalar() + "' (expected " + kernelNameList() + ")");
            source.settings.kernel = *type;
        }
        if (const YAML::Node a = node["anisotropy"])
            source.settings.anisotropy = readAnisotropy(r, a, field + ".anisotropy");
        if (const YAML::Node c = node["color"]) source.color = readColor(r, c, field + ".color");
        sources.push_back(std::move(source));
    }
    return sources;
}

/// The `frames` mapping: the rate and every frame's keys and camera, after
/// the keys of all frames are counted against the limit.
/// The `export` mapping: the conventions of the outputs' client.
ExportConventions readExport(const YamlReader& r, const YAML::Node& node)
{
    r.checkFields(node, "export", {"up", "velocity_unit"});
    ExportConventions conventions;
    if (const YAML::Node u = node["up"]) {
        const std::optional<UpAxis> up = upAxisFromName(r.string(u, "export.up"));
        if (!up) r.fail(u, "export.up", "expected y or z");
        conventions.up = *up;
    }
    if (const YAML::Node v = node["velocity_unit"]) {
        const std::optional<VelocityUnit> unit = velocityUnitFromName(r.string(v, "export.velocity_unit"));
        if (!unit) r.fail(v, "export.velocity_unit", "expected second or frame");
        conventions.velocity = *unit;
    }
    return conventions;
}

void readFrames(const YamlReader& r, const YAML::Node& root, const YAML::Node& frames, Scene& scene)
{
    r.checkFields(frames, "frames", {"rate", "list"});
    if (const YAML::Node rate = frames["rate"]) scene.frameRate = r.inRange(rate, "frames.rate", 1e-3, kMaxFrameRate);
    const YAML::Node list = r.required(frames, "frames", "list");
    if (!list.IsSequence() || list.size() == 0) r.fail(list, "frames.list", "expected a non-empty list of frames");
    if (list.size() > std::size_t(kMaxFrames)) {
        r.fail(list, "frames.list",
               "has " + std::to_string(list.size()) + " frames, more than the " + std::to_string(kMaxFrames)
                   + " a scene may");
    }
    // The keys of all frames, counted before any is read: a list aliased
    // (*anchor) by every frame is read once per frame.
    double instances = 0.0;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const YAML::Node keys = list[i].IsMap() ? list[i]["keys"] : YAML::Node();
        if (keys && keys.IsSequence()) instances += double(keys.size());
    }
    if (instances > kMaxKeyInstances) {
        std::ostringstream what;
        what << "holds " << instances << " keys over its " << list.size() << " frames, more than the "
             << kMaxKeyInstances << " a scene may (an alias of one key list counts in every frame)";
        r.fail(list, "frames.list", what.str());
    }
    std::set<int> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string field = "frames.list[" + std::to_string(i) + "]";
        r.checkFields(list[i], field, {"frame", "keys", "camera"});
        Frame frame;
        const YAML::Node number = r.required(list[i], field, "frame");
        frame.number = r.integer(number, field + ".frame", 0);
        if (!seen.insert(frame.number).second) r.fail(number, field + ".frame", "frame number appears twice");
        Sizing sizing{scene.magic};
        frame.keys = readKeys(r, r.required(list[i], field, "keys"), field + ".keys", sizing);
        if (sizing.bySurface) scene.surfaceSizeMagic = scene.magic;
        if (const YAML::Node c = list[i]["camera"]) {
            frame.camera = readCamera(r, c, field + ".camera");
            // Without its own resolution a frame keeps the sequence's.
            if (!c["resolution"]) {
                frame.camera->width = scene.camera.width;
                frame.camera->height = scene.camera.height;
            }
        }
        scene.frames.push_back(std::move(frame));
    }
    // Each frame replaces the scene's keys: top-level keys would never be used.
    if (!scene.keys.empty()) {
        r.fail(root["keys"], "keys", "unused: every frame replaces the scene's keys; list them in each frame");
    }
}

Scene parseSceneNode(const YAML::Node& root, const std::string& sourceName)
{
    Scene scene;
    scene.source = sourceName;
    const YamlReader r(sourceName, &scene.warnings);
    if (!root || root.IsNull()) throw ParseError(sourceName, 0, 0, "", "the scene file is empty");
    r.checkFields(root, "",
                  {"description", "magic", "voxel_size", "contact_magic", "keys", "camera", "lights", "render",
                   "ground", "export", "frames", "particles"});
    if (const YAML::Node d = root["description"]) r.string(d, "description");
    if (const YAML::Node m = root["magic"]) scene.magic = r.inRange(m, "magic", kMinMagic, kMaxMagic);
    if (const YAML::Node h = root["voxel_size"]) {
        scene.voxelSize = r.inRange(h, "voxel_size", kMinVoxelSize, kMaxVoxelSize);
        scene.voxelSizeChosen = true;
    }
    if (const YAML::Node c = root["contact_magic"]) {
        scene.contactMagic = r.inRange(c, "contact_magic", kMinMagic, kMaxMagic);
    }
    if (const YAML::Node k = root["keys"]) {
        Sizing sizing{scene.magic};
        scene.keys = readKeys(r, k, "keys", sizing);
        if (sizing.bySurface) scene.surfaceSizeMagic = scene.magic;
    }
    if (const YAML::Node c = root["camera"]) scene.camera = readCamera(r, c, "camera");
    if (const YAML::Node lights = root["lights"]) {
        if (!lights.IsSequence()) r.fail(lights, "lights", "expected a list of lights");
        if (lights.size() > kMaxLights) {
            r.fail(lights, "lights",
                   "holds " + std::to_string(lights.size()) + " lights, more than the " + std::to_string(kMaxLights)
                       + " a scene may (each shading point loops over all)");
        }
        for (std::size_t i = 0; i < lights.size(); ++i) {
            scene.lights.push_back(readLight(r, lights[i], "lights[" + std::to_string(i) + "]"));
        }
    }
    if (const YAML::Node render = root["render"]) readRender(r, render, scene.render);
    if (const YAML::Node ground = root["ground"]) {
        r.checkFields(ground, "ground", {"height", "color", "matte"});
        scene.ground.enabled = true;
        if (const YAML::Node h = ground["height"]) scene.ground.height = r.number(h, "ground.height");
        if (const YAML::Node c = ground["color"]) scene.ground.color = readColor(r, c, "ground.color");
        if (const YAML::Node m = ground["matte"]) scene.ground.matte = r.boolean(m, "ground.matte");
    }
    if (const YAML::Node e = root["export"]) scene.exports = readExport(r, e);
    if (const YAML::Node particles = root["particles"]) scene.particles = readParticleSources(r, particles, sourceName);
    if (const YAML::Node frames = root["frames"]) {
        readFrames(r, root, frames, scene);
        for (const ParticleSource& source : scene.particles) {
            if (source.file.find('#') != std::string::npos) {
                r.fail(root["particles"], "particles",
                       "a particle sequence (a # pattern) makes the frames itself; leave out 'frames'");
            }
        }
    } else if (!root["keys"] && !root["particles"]) {
        r.fail(root, "keys", "required field is missing (a scene needs 'keys', 'particles' or 'frames')");
    }
    return scene;
}

/// What a file that is no scene's text is, by its first bytes, for the
/// refusal: YAML would read an image's bytes as nesting or a bad token.
std::string binaryKind(const std::string& text)
{
    const auto starts = [&](std::string_view magic) { return text.compare(0, magic.size(), magic) == 0; };
    if (starts("\x76\x2f\x31\x01")) return "an OpenEXR image";
    if (starts("\x20\x42\x44\x56")) return "an OpenVDB file without points";
    if (starts("\x89PNG")) return "a PNG image";
    if (starts("ply") && (text.size() > 3 && (text[3] == '\n' || text[3] == '\r' || text[3] == ' ')))
        return "a PLY file";
    if (starts("# vtk DataFile")) return "a VTK file";
    if (text.find('\0') != std::string::npos) return "binary data";
    return {};
}

/// Refuses text that is no scene's, from a file or a caller's string.
void refuseBinary(const std::string& text, const std::string& sourceName)
{
    if (const std::string kind = binaryKind(text); !kind.empty()) {
        throw ParseError(sourceName, 0, 0, "",
                         "is " + kind
                             + ", not a scene: a scene is YAML or JSON text (.yaml, .json) or a thesis "
                               ".key file, and particles are read from files named .ply, .vtk or .vdb");
    }
}
} // namespace

Scene parseSceneYaml(const std::string& text, const std::string& sourceName)
{
    refuseBinary(text, sourceName);
    const YAML::Node root = loadYaml(text, sourceName);
    try {
        return parseSceneNode(root, sourceName);
    } catch (const YAML::Exception& e) {
        // Anything the typed reader above did not anticipate still gets a location.
        throw ParseError(sourceName, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                         "", e.msg);
    }
}

Scene readScene(const std::string& path, double maxMemoryBytes)
{
    const std::string text = readInputFile(path, "scene");
    refuseBinary(text, path);
    constexpr double kParseBytesPerByte = 80.0; // measured: yaml-cpp's nodes, then the keys
    checkMemory("scene's parse", double(text.size()) * kParseBytesPerByte, maxMemoryBytes,
                path + " is "
                    + (text.size() >= (std::size_t(1) << 20) ? std::to_string(text.size() >> 20) + " MiB"
                                                             : std::to_string(text.size()) + " bytes")
                    + " of text",
                "split the scene or raise --max-memory");
    if (lowerExtension(path) == ".key") {
        std::istringstream in(text);
        return parseKeyFile(in, path);
    }
    return parseSceneYaml(text, path);
}

} // namespace softvdb
