// Scenes, keys and particles from Python.
#include "Bindings.h"

#include <fmt/format.h>

#include <sstream>

namespace softvdb::python {

namespace {

Vec3d vec3(const py::handle& v, const char* what)
{
    std::vector<double> seq;
    try {
        seq = py::cast<std::vector<double>>(v);
    } catch (const py::cast_error&) {
        throw py::type_error(std::string(what) + " must be 3 numbers, got " + py::repr(v).cast<std::string>());
    }
    if (seq.size() != 3) throw py::value_error(std::string(what) + " must have 3 components");
    return Vec3d(seq[0], seq[1], seq[2]);
}

py::tuple tuple3(const Vec3d& v) { return py::make_tuple(v[0], v[1], v[2]); }

/// The ranges of Limits.h, as a scene file's magic and voxel_size have them.
void checkMagic(double magic)
{
    if (!(magic >= kMinMagic && magic <= kMaxMagic)) {
        throw py::value_error(
            fmt::format("magic must be between {:g} and {:g}, got {:g}", kMinMagic, kMaxMagic, magic));
    }
}
void checkVoxelSize(double voxelSize, const char* what = "voxel_size")
{
    if (!(voxelSize >= kMinVoxelSize && voxelSize <= kMaxVoxelSize)) {
        throw py::value_error(
            fmt::format("{} must be between {:g} and {:g}, got {:g}", what, kMinVoxelSize, kMaxVoxelSize, voxelSize));
    }
}

Kernel kernelNamed(const std::string& name, Shape shape)
{
    if (name.empty()) return Kernel(defaultKernel(shape));
    const std::optional<KernelType> type = kernelFromName(name);
    if (!type) throw py::value_error("unknown kernel '" + name + "' (expected " + kernelNameList() + ")");
    return Kernel(*type);
}

/// A key of the given shape, checked as the scene reader checks it.
Key makeKey(Shape shape, const py::handle& center, const Vec3d& axes, double n, const Vec3d& exponents,
            const std::string& kernel, double weight, double sign, const py::object& color, const py::object& id,
            const py::object& rotate)
{
    Key key;
    key.shape = shape;
    key.center = vec3(center, "center");
    key.axes = axes;
    key.n = n;
    key.exponents = exponents;
    if (shapeTraits(shape).hasKernel) key.kernel = kernelNamed(kernel, shape);
    key.weight = weight;
    key.sign = sign;
    if (!color.is_none()) key.color = vec3(color, "color");
    if (!id.is_none()) {
        if (!py::isinstance<py::str>(id)) {
            throw py::type_error("id must be a str, got " + py::repr(id).cast<std::string>());
        }
        key.id = py::cast<std::string>(id);
    }
    if (!rotate.is_none()) key.worldFromLocal = rotationFromDegrees(vec3(rotate, "rotate"));
    key.validate();
    // The scene reader's ranges, so that to_yaml writes what from_yaml reads.
    const char* size = shapeTraits(shape).takesRadius ? "radius" : "axes";
    for (int a = 0; a < 3; ++a) {
        if (!(axes[a] >= kMinKeySize && axes[a] <= kMaxKeySize))
            throw py::value_error(
                fmt::format("{} must be between {:g} and {:g}, got {:g}", size, kMinKeySize, kMaxKeySize, axes[a]));
    }
    const bool algebraic = shape == Shape::Algebraic;
    for (int a = 0; a < (algebraic ? 3 : 1); ++a) {
        const double e = algebraic ? exponents[a] : n;
        if (!(e >= kMinExponent && e <= kMaxExponent))
            throw py::value_error(fmt::format("{} must be between {:g} and {:g}, got {:g}",
                                              algebraic ? "exponents" : "n", kMinExponent, kMaxExponent, e));
    }
    if (!(weight <= kMaxKeyWeight))
        throw py::value_error(fmt::format("weight must be at most {:g}, got {:g}", kMaxKeyWeight, weight));
    for (int i = 0; i < 3; ++i) {
        if (!(key.color[i] >= 0.0)) throw py::value_error(fmt::format("color must be ≥ 0, got {:g}", key.color[i]));
    }
    if (key.color[0] > 1.0 || key.color[1] > 1.0 || key.color[2] > 1.0) {
        if (PyErr_WarnEx(PyExc_UserWarning,
                         "color components above 1 look like 0–255 values; colours are linear RGB from 0 to 1", 1)
            != 0)
            throw py::error_already_set();
    }
    return key;
}

/// Particle files named by absolute paths: a session may change its folder
/// between reading a scene and the work that opens them.
Scene withAbsoluteSources(Scene scene)
{
    for (ParticleSource& source : scene.particles) {
        std::error_code ec;
        const std::filesystem::path path = std::filesystem::absolute(source.file, ec);
        if (!ec) source.file = path.string();
    }
    return scene;
}

std::shared_ptr<const Scene> sceneOfYaml(const std::string& text, const std::string& source)
{
    // The size a scene file may be holds for a scene's text too.
    if (text.size() > kMaxInputBytes) {
        throw ParseError(source, 0, 0, "",
                         "is larger than the " + std::to_string(kMaxInputBytes >> 20) + " MiB a scene may be");
    }
    // Particle sources as a scene file's: their files are read frame by
    // frame when the work needs them (to_yaml writes the paths it read).
    Scene scene = withAbsoluteSources(openSceneText(text, source));
    // read_scene's (and the command line's) warning for a default h too coarse for the keys.
    if (std::optional<std::string> note = coarseDefaultVoxelSize(scene)) scene.warnings.push_back(*note);
    return std::make_shared<const Scene>(std::move(scene));
}

/// An (N, 3) or (N,) array as doubles: numpy casts float32 and makes a
/// non-contiguous array contiguous, in one copy at most.
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<Vec3d> points3(const Doubles& a, const char* what)
{
    if (a.ndim() != 2 || a.shape(1) != 3) throw py::value_error(std::string(what) + " must be an (N, 3) array");
    std::vector<Vec3d> out(std::size_t(a.shape(0)));
    const double* d = a.data();
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3d(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    return out;
}

/// anisotropic=: False or None (spheres), True (Yu & Turk's defaults), or a
/// dict of their parameters, named as in a scene file.
std::optional<AnisotropySettings> anisotropySettings(const py::object& value)
{
    if (value.is_none()) return std::nullopt;
    if (py::isinstance<py::bool_>(value)) {
        if (value.cast<bool>()) return AnisotropySettings{};
        return std::nullopt;
    }
    if (!py::isinstance<py::dict>(value))
        throw py::type_error("anisotropic must be True, False or a dict of neighbour_radius, max_ratio, "
                             "min_neighbours, smoothing");
    AnisotropySettings a;
    for (const auto& [name, v] : value.cast<py::dict>()) {
        const std::string key = py::str(name);
        const auto number = [&, &v = v] {
            if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v))
                throw py::type_error("anisotropic: " + key + " must be a number");
            return v.cast<double>();
        };
        if (key == "neighbour_radius")
            a.neighbourRadius = number();
        else if (key == "max_ratio")
            a.maxRatio = number();
        else if (key == "min_neighbours") {
            if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v))
                throw py::type_error("anisotropic: min_neighbours must be an integer");
            const long long count = v.cast<long long>();
            a.minNeighbours = count < 0 ? -1 : int(std::min<long long>(count, kMaxMinNeighbours + 1));
        } else if (key == "smoothing")
            a.smoothing = number();
        else
            throw py::value_error("anisotropic: unknown parameter '" + key
                                  + "' (expected neighbour_radius, max_ratio, min_neighbours, smoothing)");
    }
    if (const std::string problem = anisotropyProblem(a); !problem.empty())
        throw py::value_error("anisotropic: " + problem);
    return a;
}

PyScene particlesScene(const Doubles& positions, std::optional<double> radius, std::optional<Doubles> radii,
                       std::optional<Doubles> velocities, std::optional<Doubles> colors, double supportRadius,
                       const std::string& volume, const std::string& kernel, const py::object& anisotropic,
                       double magic, std::optional<double> voxelSize, std::optional<int> threads)
{
    checkMagic(magic);
    if (radius && !(*radius >= kMinKeySize && *radius <= kMaxKeySize)) {
        throw py::value_error(
            fmt::format("radius must be between {:g} and {:g}, got {:g}", kMinKeySize, kMaxKeySize, *radius));
    }
    if (voxelSize) checkVoxelSize(*voxelSize);
    Particles p;
    p.source = "particles";
    p.positions = points3(positions, "positions");
    const std::size_t n = p.positions.size();
    if (radii) {
        if (radii->ndim() != 1 || std::size_t(radii->shape(0)) != n)
            throw py::value_error("radii must be an (N,) array");
        p.radii.assign(radii->data(), radii->data() + n);
    }
    const auto floats3 = [&](const Doubles& a, const char* what) {
        const std::vector<Vec3d> v = points3(a, what);
        if (v.size() != n) throw py::value_error(std::string(what) + " must have one row a particle");
        std::vector<Vec3f> out(n);
        for (std::size_t i = 0; i < n; ++i) out[i] = Vec3f(v[i]);
        return out;
    };
    if (velocities) p.velocities = floats3(*velocities, "velocities");
    if (colors) {
        p.colors = floats3(*colors, "colors");
        for (std::size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) {
                if (!(p.colors[i][c] >= 0.0f && p.colors[i][c] <= 1.0f))
                    throw py::value_error(fmt::format(
                        "colors are linear RGB from 0 to 1; particle {} has {:g} (0–255 values: divide by 255)", i,
                        p.colors[i][c]));
            }
        }
    }
    ParticleFieldSettings settings;
    settings.radius = radius;
    settings.supportRadii = supportRadius;
    if (volume == "density")
        settings.volume = ParticleVolume::Density;
    else if (volume == "rest")
        settings.volume = ParticleVolume::Rest;
    else
        throw py::value_error("volume must be 'density' or 'rest'");
    const std::optional<KernelType> type = kernelFromName(kernel);
    if (!type) throw py::value_error("unknown kernel '" + kernel + "' (expected " + kernelNameList() + ")");
    settings.kernel = *type;
    settings.anisotropy = anisotropySettings(anisotropic);
    if (!radius && p.radii.empty()) throw py::value_error("give radius= (or radii=) for the particles");
    const CallContext call(threads, std::nullopt);
    auto scene = std::make_shared<Scene>();
    scene->source = "particles";
    scene->magic = magic;
    double r = radius.value_or(0.0);
    if (!radius) {
        std::vector<float> sorted = p.radii;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        r = sorted.empty() ? 1.0 : sorted[sorted.size() / 2];
    }
    if (!voxelSize) checkVoxelSize(0.5 * r, "voxel_size (radius/2 by default)");
    scene->voxelSize = voxelSize.value_or(0.5 * r);
    scene->voxelSizeChosen = true;
    scene->keys = withoutGil([&] { return particleKeys(p, settings); });
    scene->keyColors = !p.colors.empty();
    return PyScene{scene};
}

} // namespace

void bindScene(py::module_& m)
{
    py::class_<Key>(m, "Key", "A key point: a shape with a bounded falloff (see docs/scene-format.md).")
        .def_property_readonly("shape", [](const Key& k) { return std::string(shapeName(k.shape)); })
        .def_property_readonly("kernel",
                               [](const Key& k) -> py::object {
                                   if (!shapeTraits(k.shape).hasKernel) return py::none();
                                   return py::str(std::string(kernelName(k.kernel.type())));
                               })
        .def_property_readonly("center", [](const Key& k) { return tuple3(k.center); })
        .def_property_readonly("axes", [](const Key& k) { return tuple3(k.axes); })
        .def_readonly("n", &Key::n)
        .def_property_readonly("exponents", [](const Key& k) { return tuple3(k.exponents); })
        .def_readonly("sign", &Key::sign)
        .def_readonly("weight", &Key::weight)
        .def_property_readonly("color", [](const Key& k) { return tuple3(k.color); })
        .def_property_readonly(
            "rotation",
            [](const Key& k) {
                const Mat3d& r = k.worldFromLocal;
                return py::make_tuple(py::make_tuple(r(0, 0), r(0, 1), r(0, 2)),
                                      py::make_tuple(r(1, 0), r(1, 1), r(1, 2)),
                                      py::make_tuple(r(2, 0), r(2, 1), r(2, 2)));
            },
            "The key's frame: rows of the world-from-local rotation, whose columns are its axes u_a, u_b, u_c "
            "(what `rotate` made; the identity for an unturned key)")
        .def_property_readonly("id",
                               [](const Key& k) -> py::object {
                                   return k.id.empty() ? py::object(py::none()) : py::object(py::str(k.id));
                               })
        .def_static(
            "sphere",
            [](py::object center, double radius, const std::string& kernel, double weight, double sign,
               py::object color, py::object id) {
                return makeKey(Shape::Sphere, center, Vec3d(radius), 2.0, Vec3d(2.0), kernel, weight, sign, color, id,
                               py::none());
            },
            py::arg("center"), py::arg("radius"), py::arg("kernel") = "", py::arg("weight") = 1.0,
            py::arg("sign") = 1.0, py::arg("color") = py::none(), py::arg("id") = py::none(),
            "A sphere key of reach `radius` (world units); wyvill kernel by default.")
        .def_static(
            "superellipsoid",
            [](py::object center, py::object axes, double n, const std::string& kernel, double weight, double sign,
               py::object color, py::object id, py::object rotate) {
                return makeKey(Shape::Superellipsoid, center, vec3(axes, "axes"), n, Vec3d(2.0), kernel, weight, sign,
                               color, id, rotate);
            },
            py::arg("center"), py::arg("axes"), py::arg("n") = 2.0, py::arg("kernel") = "", py::arg("weight") = 1.0,
            py::arg("sign") = 1.0, py::arg("color") = py::none(), py::arg("id") = py::none(),
            py::arg("rotate") = py::none(),
            "A superellipsoid key of half-extents `axes` and exponent `n`; quartic kernel by default.")
        .def_static(
            "cylinder",
            [](py::object center, py::object axes, double n, const std::string& kernel, double weight, double sign,
               py::object color, py::object id, py::object rotate) {
                return makeKey(Shape::Cylinder, center, vec3(axes, "axes"), n, Vec3d(2.0), kernel, weight, sign, color,
                               id, rotate);
            },
            py::arg("center"), py::arg("axes"), py::arg("n") = 2.0, py::arg("kernel") = "", py::arg("weight") = 1.0,
            py::arg("sign") = 1.0, py::arg("color") = py::none(), py::arg("id") = py::none(),
            py::arg("rotate") = py::none(), "A super-elliptic cylinder key along its third axis.")
        .def_static(
            "algebraic",
            [](py::object center, py::object axes, py::object exponents, double weight, double sign, py::object color,
               py::object id, py::object rotate) {
                return makeKey(Shape::Algebraic, center, vec3(axes, "axes"), 2.0, vec3(exponents, "exponents"), "",
                               weight, sign, color, id, rotate);
            },
            py::arg("center"), py::arg("axes"), py::arg("exponents"), py::arg("weight") = 1.0, py::arg("sign") = 1.0,
            py::arg("color") = py::none(), py::arg("id") = py::none(), py::arg("rotate") = py::none(),
            "An algebraic density key f = max(0, 1 - Σ|t_i|^n_i).")
        .def("__repr__", [](const Key& k) {
            std::ostringstream s;
            s << "softvdb.Key(" << shapeName(k.shape) << ", center=(" << k.center[0] << ", " << k.center[1] << ", "
              << k.center[2] << "), axes=(" << k.axes[0] << ", " << k.axes[1] << ", " << k.axes[2] << ")";
            if (shapeTraits(k.shape).hasKernel) s << ", kernel=" << kernelName(k.kernel.type());
            if (k.weight != 1.0) s << ", weight=" << k.weight;
            if (k.sign < 0.0) s << ", sign=-1";
            if (!(k.worldFromLocal == Mat3d::identity())) s << ", rotated";
            if (!k.id.empty()) s << ", id='" << k.id << "'";
            s << ")";
            return s.str();
        });

    py::class_<PyScene>(m, "Scene", "A scene: keys (or particles), magic, voxel size, camera, lights, frames.")
        .def(py::init([](std::vector<Key> keys, double magic, double voxelSize) {
                 auto scene = std::make_shared<Scene>();
                 scene->source = "<python>";
                 checkMagic(magic);
                 checkVoxelSize(voxelSize);
                 scene->magic = magic;
                 scene->voxelSize = voxelSize;
                 scene->voxelSizeChosen = true; // an argument, shown with its default
                 scene->keys = std::move(keys);
                 return PyScene{scene};
             }),
             py::arg("keys") = std::vector<Key>(), py::arg("magic") = kDefaultMagic,
             py::arg("voxel_size") = kDefaultVoxelSize, "A still scene of `keys`.")
        .def_static(
            "from_yaml",
            [](const std::string& text, const std::string& source) { return PyScene{sceneOfYaml(text, source)}; },
            py::arg("text"), py::arg("source") = "<string>",
            "A scene from YAML (or JSON) text, with the reader's checks and located errors; particle sources' "
            "files are relative to source's folder (the current folder for a source without one).")
        .def_static(
            "from_dict",
            [](const py::dict& d) {
                // numpy arrays and scalars (a key's centre as np.array) go in
                // as the lists and numbers they hold.
                const py::cpp_function plain([](py::object o) -> py::object {
                    if (py::hasattr(o, "tolist")) return o.attr("tolist")();
                    throw py::type_error("a scene's field cannot be a "
                                         + std::string(py::str(o.get_type().attr("__name__"))));
                });
                const std::string json = py::cast<std::string>(
                    py::module_::import("json").attr("dumps")(d, py::arg("indent") = 1, py::arg("default") = plain));
                return PyScene{sceneOfYaml(json, "<dict>")};
            },
            py::arg("d"), "A scene from a dict with the fields of a scene file (its errors locate the field).")
        .def(
            "to_yaml",
            [](const PyScene& s) {
                std::ostringstream out;
                writeSceneYaml(out, *s.scene);
                return out.str();
            },
            "The scene as a YAML scene file's text (reads back to the same scene).")
        .def_property_readonly("magic", [](const PyScene& s) { return s.scene->magic; })
        .def_property_readonly("voxel_size", [](const PyScene& s) { return s.scene->voxelSize; })
        .def_property_readonly("source", [](const PyScene& s) { return s.scene->source; })
        .def_property_readonly("animated", [](const PyScene& s) { return s.scene->animated(); })
        .def_property_readonly(
            "frames", [](const PyScene& s) { return s.scene->frameNumbers(); },
            "The frame numbers (a single 0 for a still scene).")
        .def_property_readonly("warnings", [](const PyScene& s) { return s.scene->warnings; })
        .def(
            "keys",
            [](const PyScene& s, std::optional<int> frame) {
                int number = 0;
                const Scene scene = frameScene(s, frame, {}, number);
                return scene.keysOfFrame(number);
            },
            py::arg("frame") = py::none(), "The keys of a frame (particles read from their files) as Key objects.")
        .def("__repr__", [](const PyScene& s) {
            return "softvdb.Scene(" + s.scene->source + ", " + std::to_string(s.scene->keys.size()) + " keys, "
                + std::to_string(s.scene->frameNumbers().size()) + " frames)";
        });

    m.def(
        "read_scene",
        [](const std::filesystem::path& pathLike, std::optional<double> particleRadius,
           std::optional<double> supportRadius, std::optional<std::string> volume, bool anisotropic) {
            const std::string path = pathLike.string(); // a str or any os.PathLike
            // A missing file is an OSError, as Python's own open() makes it
            // (a sequence's pattern names files that need not exist as given).
            std::error_code ec;
            if (!hasFramePattern(path) && !std::filesystem::exists(pathLike, ec)) {
                throw IoError("cannot open " + path + ": no such file");
            }
            // The command line's ranges, checked whether or not the scene holds particles.
            if (particleRadius && !(*particleRadius >= kMinKeySize && *particleRadius <= kMaxKeySize)) {
                throw py::value_error(fmt::format("particle_radius must be between {:g} and {:g} world units, got {:g}",
                                                  kMinKeySize, kMaxKeySize, *particleRadius));
            }
            if (supportRadius && !(*supportRadius >= kMinSupportRadii && *supportRadius <= kMaxSupportRadii)) {
                throw py::value_error(fmt::format("support_radius must be between {:g} and {:g} radii, got {:g}",
                                                  kMinSupportRadii, kMaxSupportRadii, *supportRadius));
            }
            ParticleOverrides o;
            o.radius = particleRadius;
            o.supportRadii = supportRadius;
            if (volume) {
                if (*volume == "density")
                    o.volume = ParticleVolume::Density;
                else if (*volume == "rest")
                    o.volume = ParticleVolume::Rest;
                else
                    throw py::value_error("volume must be 'density' or 'rest'");
            }
            o.anisotropic = anisotropic;
            Scene scene = withoutGil([&] { return withAbsoluteSources(openScene(path, o)); });
            // The command line's warning for a default h too coarse for the keys.
            if (std::optional<std::string> note = coarseDefaultVoxelSize(scene)) scene.warnings.push_back(*note);
            return PyScene{std::make_shared<const Scene>(std::move(scene))};
        },
        py::arg("path"), py::arg("particle_radius") = py::none(), py::arg("support_radius") = py::none(),
        py::arg("volume") = py::none(), py::arg("anisotropic") = false,
        "Reads a scene file (YAML, JSON, .key) or a particle file (.ply, .vtk, .vdb, or a #### pattern); "
        "particle_radius, support_radius, volume and anisotropic set every particle source as the command "
        "line's --particle-radius, --support-radius, --particle-volume and --anisotropic do.");

    m.def(
        "particles", &particlesScene, py::arg("positions"), py::arg("radius") = py::none(),
        py::arg("radii") = py::none(), py::arg("velocities") = py::none(), py::arg("colors") = py::none(),
        py::arg("support_radius") = 4.0, py::arg("volume") = "density", py::arg("kernel") = "cubic_spline",
        py::arg("anisotropic") = false, py::arg("magic") = 0.6, py::arg("voxel_size") = py::none(),
        py::arg("threads") = py::none(),
        "A scene of particles from arrays: splashsurf's SPH field (docs/particles.md). positions is (N, 3), float32 or "
        "float64; radius (or radii (N,)) in world units; magic 0.6 and voxel size radius/2 by default; "
        "anisotropic=True "
        "(or a dict of its parameters) gives Yu & Turk's anisotropic kernels.");
}

} // namespace softvdb::python
