// The work from Python: meshes, images, grids, field values and info, each
// with the GIL released, threads=, progress= and Ctrl-C.
#include "Bindings.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace softvdb::python {

namespace {

/// The overrides of an export call: None keeps the scene's own (its
/// `export` mapping for up and velocity_unit).
SceneOverrides exportOverrides(std::optional<double> voxelSize, std::optional<double> magic,
                               const std::optional<std::string>& up, const std::optional<std::string>& velocityUnit)
{
    SceneOverrides o;
    o.voxelSize = voxelSize;
    o.magic = magic;
    if (up) {
        o.up = upAxisFromName(*up);
        if (!o.up) throw py::value_error("up must be 'y' or 'z'");
    }
    if (velocityUnit) {
        o.velocityUnit = velocityUnitFromName(*velocityUnit);
        if (!o.velocityUnit) throw py::value_error("velocity_unit must be 'second' or 'frame'");
    }
    return o;
}

/// A mesh and its measures, its arrays read in place.
struct PyMesh
{
    Mesh mesh;
    MeshStats stats;
    std::shared_ptr<const Scene> scene; ///< what it was made from, whose files write() never replaces
    int frame = 0;
};

/// An image and the camera its header needs.
struct PyImage
{
    RenderResult result;
    UpAxis up = UpAxis::Y;              ///< the frame of its world-space data, for its file
    std::shared_ptr<const Scene> scene; ///< what it was made from, whose files write() never replaces
    int frame = 0;
};

/// An (N, 3) view; None for an optional attribute the mesh lacks.
py::object meshArray(const std::vector<openvdb::Vec3s>& v, py::handle owner, bool optional = false)
{
    if (v.empty() && optional) return py::none();
    return view(v.empty() ? nullptr : v.front().asPointer(), v.size(), 3, owner);
}

} // namespace

void bindWork(py::module_& m)
{
    py::class_<PyMesh, std::shared_ptr<PyMesh>>(m, "Mesh", "A closed, outward surface mesh of triangles and quads.")
        .def_property_readonly(
            "vertices", [](py::object self) { return meshArray(self.cast<PyMesh&>().mesh.points, self); },
            "(V, 3) float32, world units")
        .def_property_readonly(
            "normals", [](py::object self) { return meshArray(self.cast<PyMesh&>().mesh.normals, self); },
            "(V, 3) float32, the exact field's outward unit normals")
        .def_property_readonly(
            "colors", [](py::object self) { return meshArray(self.cast<PyMesh&>().mesh.colors, self, true); },
            "(V, 3) float32, linear RGB, or None for particles given without colours")
        .def_property_readonly(
            "velocities", [](py::object self) { return meshArray(self.cast<PyMesh&>().mesh.velocities, self, true); },
            "(V, 3) float32 in world units per second, or None for a still frame")
        .def_property_readonly(
            "triangles",
            [](py::object self) {
                const auto& t = self.cast<PyMesh&>().mesh.triangles;
                return view(t.empty() ? nullptr : t.front().asPointer(), t.size(), 3, self);
            },
            "(T, 3) uint32 vertex indices, counter-clockwise from outside")
        .def_property_readonly(
            "quads",
            [](py::object self) {
                const auto& q = self.cast<PyMesh&>().mesh.quads;
                return view(q.empty() ? nullptr : q.front().asPointer(), q.size(), 4, self);
            },
            "(Q, 4) uint32 vertex indices")
        .def_property_readonly(
            "volume", [](const PyMesh& m) { return m.stats.signedVolume; }, "enclosed volume")
        .def_property_readonly(
            "area", [](const PyMesh& m) { return m.stats.area; }, "surface area")
        .def_property_readonly("closed", [](const PyMesh& m) { return m.stats.closed(); })
        .def(
            "write",
            [](const PyMesh& m, const std::filesystem::path& pathLike) {
                const std::string path = pathLike.string(); // a str or any os.PathLike
                checkOutputName(JobKind::Mesh, path);       // .obj or .ply, as the command line asks
                if (m.scene) checkOutputIsNoInput(*m.scene, {m.frame}, path);
                withoutGil([&] {
                    writeMesh(path, m.mesh);
                    return 0;
                });
            },
            py::arg("path"), "Writes an .obj or .ply exactly as `softvdb mesh` does.")
        .def("__repr__", [](const PyMesh& m) {
            std::ostringstream out;
            out.precision(6);
            out << "softvdb.Mesh(" << m.mesh.points.size() << " vertices, " << m.mesh.triangles.size() << " triangles, "
                << m.mesh.quads.size() << " quads, volume " << m.stats.signedVolume << ", " << m.stats.closure() << ")";
            return out.str();
        });

    py::class_<PyImage, std::shared_ptr<PyImage>>(m, "Image",
                                                  "A rendered frame: premultiplied RGBA, depth, normals, passes.")
        .def_property_readonly(
            "rgba",
            [](py::object self) {
                const Image& i = self.cast<PyImage&>().result.image;
                return readOnly(py::array_t<float>({std::size_t(i.height), std::size_t(i.width), std::size_t(4)},
                                                   {std::size_t(i.width) * 16, std::size_t(16), sizeof(float)},
                                                   i.rgba.data(), self));
            },
            "(H, W, 4) float32, premultiplied; row 0 is the top")
        .def_property_readonly(
            "z",
            [](py::object self) {
                const Image& i = self.cast<PyImage&>().result.image;
                return view(i.depth.data(), std::size_t(i.height), std::size_t(i.width), self);
            },
            "(H, W) float32 view-axis depth, inf where nothing was hit")
        .def_property_readonly(
            "n",
            [](py::object self) {
                const Image& i = self.cast<PyImage&>().result.image;
                return readOnly(py::array_t<float>({std::size_t(i.height), std::size_t(i.width), std::size_t(3)},
                                                   {std::size_t(i.width) * 12, std::size_t(12), sizeof(float)},
                                                   i.normal.data(), self));
            },
            "(H, W, 3) float32 world normals")
        .def_property_readonly(
            "passes",
            [](py::object self) {
                const Image& i = self.cast<PyImage&>().result.image;
                py::dict out;
                for (const ImageLayer& l : i.layers) {
                    const std::size_t c = l.channels.size();
                    out[py::str(l.name)] = readOnly(
                        py::array_t<float>({std::size_t(i.height), std::size_t(i.width), c},
                                           {std::size_t(i.width) * c * sizeof(float), c * sizeof(float), sizeof(float)},
                                           l.data.data(), self));
                }
                return out;
            },
            "name → (H, W, C) float32, premultiplied by coverage")
        .def(
            "write",
            [](const PyImage& i, const std::filesystem::path& pathLike, const std::string& compression) {
                const std::string path = pathLike.string(); // a str or any os.PathLike
                ExrSettings exr;
                exr.up = i.up;
                const std::optional<ExrCompression> c = exrCompressionFromName(compression);
                if (!c) throw py::value_error("compression must be zip, piz, dwaa or none");
                exr.compression = *c;
                checkOutputName(JobKind::Render, path); // .exr, as the command line asks
                if (i.scene) checkOutputIsNoInput(*i.scene, {i.frame}, path);
                withoutGil([&] {
                    writeExr(path, i.result.image, i.result.camera, exr);
                    return 0;
                });
            },
            py::arg("path"), py::arg("compression") = "zip", "Writes the OpenEXR `softvdb render` writes.")
        .def("__repr__", [](const PyImage& i) {
            const Image& image = i.result.image;
            std::string passes;
            for (const ImageLayer& l : image.layers) passes += (passes.empty() ? "" : ", ") + l.name;
            return "softvdb.Image(" + std::to_string(image.width) + "x" + std::to_string(image.height)
                + (passes.empty() ? "" : ", passes " + passes) + ")";
        });

    m.def(
        "mesh",
        [](const PyScene& s, std::optional<int> frame, std::optional<double> voxelSize, std::optional<double> magic,
           double adaptivity, const std::optional<std::string>& up, const std::optional<std::string>& velocityUnit,
           std::optional<int> threads, std::optional<py::function> progress, std::optional<double> maxMemory) {
            const CallContext call(threads, progress, maxMemory);
            const SceneOverrides overrides = exportOverrides(voxelSize, magic, up, velocityUnit);
            auto out = std::make_shared<PyMesh>();
            out->scene = s.scene;
            withoutGil([&] {
                int number = 0;
                const Scene scene = frameScene(s, frame, overrides, number);
                MeshExportOptions options;
                options.adaptivity = adaptivity;
                out->mesh = meshFrame(scene, number, options, call.run());
                out->stats = measureMesh(out->mesh);
                out->frame = number;
                return 0;
            });
            return out;
        },
        py::arg("scene"), py::arg("frame") = py::none(), py::arg("voxel_size") = py::none(),
        py::arg("magic") = py::none(), py::arg("adaptivity") = 0.0, py::arg("up") = py::none(),
        py::arg("velocity_unit") = py::none(), py::arg("threads") = py::none(), py::arg("progress") = py::none(),
        py::arg("max_memory") = py::none(),
        "The surface mesh of a frame, as `softvdb mesh` makes it; max_memory in GiB as --max-memory.");

    m.def(
        "render",
        [](const PyScene& s, std::optional<int> frame, std::optional<std::pair<int, int>> resolution,
           std::optional<int> samples, std::vector<std::string> passes, const std::string& surface,
           std::optional<std::pair<double, double>> shutter, const std::optional<std::string>& up,
           std::optional<int> threads, std::optional<py::function> progress, std::optional<double> voxelSize,
           std::optional<double> magic, std::optional<double> maxMemory, std::optional<double> maxRays) {
            const CallContext call(threads, progress, maxMemory, maxRays);
            SceneOverrides o = exportOverrides(voxelSize, magic, up, std::nullopt);
            for (const std::string& p : passes) {
                if (p.empty() || p.find(',') != std::string::npos)
                    throw py::value_error("passes: each is one pass's name, got '" + p + "'");
            }
            o.resolution = resolution;
            o.samples = samples;
            if (!passes.empty()) {
                std::string list;
                for (const std::string& p : passes) list += (list.empty() ? "" : ",") + p;
                o.passes = parseRenderPassList(list);
            }
            o.shutter = shutter;
            RenderOptions options;
            if (surface != "auto" && surface != "guided" && surface != "exact" && surface != "direct"
                && surface != "mesh")
                throw py::value_error("surface must be 'auto', 'guided', 'exact' or 'mesh'");
            options.surface = parseSurfaceMode(surface);
            auto out = std::make_shared<PyImage>(PyImage{RenderResult{Image(), PinholeCamera(Camera())}});
            out->scene = s.scene;
            withoutGil([&] {
                int number = 0;
                const Scene scene = frameScene(s, frame, o, number);
                out->result = renderFrame(scene, number, options, call.run());
                turnImage(out->result.image, scene.exports.up);
                out->up = scene.exports.up;
                out->frame = number;
                return 0;
            });
            return out;
        },
        py::arg("scene"), py::arg("frame") = py::none(), py::arg("resolution") = py::none(),
        py::arg("samples") = py::none(), py::arg("passes") = std::vector<std::string>(), py::arg("surface") = "auto",
        py::arg("shutter") = py::none(), py::arg("up") = py::none(), py::arg("threads") = py::none(),
        py::arg("progress") = py::none(), py::arg("voxel_size") = py::none(), py::arg("magic") = py::none(),
        py::arg("max_memory") = py::none(), py::arg("max_rays") = py::none(),
        "Renders a frame as `softvdb render` does (voxel_size and magic as --voxel-size and --magic, max_memory in "
        "GiB and max_rays as --max-memory and --max-rays); resolution is (width, height); up ('y' or 'z', default the "
        "scene's export.up) is the frame of n, P and the camera matrices.");

    m.def(
        "write_vdb",
        [](const PyScene& s, const std::filesystem::path& pathLike, std::optional<int> frame,
           std::vector<std::string> grids, bool half, std::optional<double> voxelSize, std::optional<double> magic,
           const std::optional<std::string>& up, const std::optional<std::string>& velocityUnit,
           std::optional<int> threads, std::optional<py::function> progress, std::optional<double> maxMemory) {
            const std::string path = pathLike.string(); // a str or any os.PathLike
            const CallContext call(threads, progress, maxMemory);
            const SceneOverrides overrides = exportOverrides(voxelSize, magic, up, velocityUnit);
            VdbExportOptions options;
            options.field = options.surface = options.density = options.color = options.velocity = false;
            for (std::size_t i = 0; i < grids.size(); ++i) {
                const std::string& g = grids[i];
                if (std::find(grids.begin(), grids.begin() + std::ptrdiff_t(i), g) != grids.begin() + std::ptrdiff_t(i))
                    throw py::value_error("the grid '" + g + "' is given twice");
                if (g == "field")
                    options.field = true;
                else if (g == "surface")
                    options.surface = true;
                else if (g == "density")
                    options.density = true;
                else if (g == "Cd")
                    options.color = true;
                else if (g == "v")
                    options.velocity = true;
                else
                    throw py::value_error("unknown grid '" + g + "' (expected field, surface, density, Cd or v)");
            }
            options.half = half;
            checkOutputName(JobKind::Vdb, path);
            const VdbStats stats = withoutGil([&] {
                int number = 0;
                const Scene scene = frameScene(s, frame, overrides, number);
                checkOutputIsNoInput(*s.scene, {number}, path);
                return exportVdb(scene, number, path, options, call.run());
            });
            py::dict out;
            out["field"] = stats.fieldVoxels;
            out["surface"] = stats.surfaceVoxels;
            out["density"] = stats.densityVoxels;
            out["Cd"] = stats.colorVoxels;
            out["v"] = stats.velocityVoxels;
            out["bytes"] = stats.fileBytes;
            return out;
        },
        py::arg("scene"), py::arg("path"), py::arg("frame") = py::none(),
        py::arg("grids") = std::vector<std::string>{"field", "surface"}, py::arg("half") = false,
        py::arg("voxel_size") = py::none(), py::arg("magic") = py::none(), py::arg("up") = py::none(),
        py::arg("velocity_unit") = py::none(), py::arg("threads") = py::none(), py::arg("progress") = py::none(),
        py::arg("max_memory") = py::none(),
        "Writes the grids of a frame as `softvdb vdb` does; returns their active voxels. max_memory in GiB as "
        "--max-memory.");

    m.def(
        "field_values",
        [](const PyScene& s, py::array_t<double, py::array::c_style | py::array::forcecast> points,
           std::optional<int> frame, std::optional<int> threads) {
            if (points.ndim() != 2 || points.shape(1) != 3) throw py::value_error("points must be an (N, 3) array");
            const CallContext call(threads, std::nullopt);
            const std::size_t n = std::size_t(points.shape(0));
            const double* p = points.data();
            for (std::size_t i = 0; i < n; ++i) {
                // F is not defined at a NaN or infinite point; 0 would pass for outside.
                if (!std::isfinite(p[3 * i]) || !std::isfinite(p[3 * i + 1]) || !std::isfinite(p[3 * i + 2])) {
                    std::ostringstream message;
                    message << "points[" << i << "] is not finite: (" << p[3 * i] << ", " << p[3 * i + 1] << ", "
                            << p[3 * i + 2] << ")";
                    throw py::value_error(message.str());
                }
            }
            py::array_t<double> out(n);
            double* values = out.mutable_data();
            withoutGil([&] {
                int number = 0;
                const Scene scene = frameScene(s, frame, {}, number);
                const FieldSampler sampler = FieldSampler::borrowing(scene.keysOfFrame(number));
                tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
                    values[i] = sampler.value(Vec3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]));
                });
                return 0;
            });
            return out;
        },
        py::arg("scene"), py::arg("points"), py::arg("frame") = py::none(), py::arg("threads") = py::none(),
        "The exact field F at each row of an (N, 3) array of world points.");

    m.def(
        "info",
        [](const PyScene& s, std::optional<int> frame) {
            int number = 0;
            const Scene scene = withoutGil([&] { return frameScene(s, frame, {}, number); });
            const SceneSummary summary = summarizeFrame(scene, number);
            py::dict out;
            out["scene"] = scene.source;
            out["frame"] = number;
            out["magic"] = scene.magic;
            out["voxel_size"] = scene.voxelSize;
            out["keys"] = summary.keyCount;
            py::dict shapes;
            for (const ShapeTraits& t : shapeTable())
                shapes[py::str(std::string(t.name))] = summary.shapeCounts[std::size_t(t.shape)];
            out["shapes"] = shapes;
            out["negative_keys"] = summary.negativeKeys;
            // A frame without keys has no bounds (not an inverted box of ±DBL_MAX).
            if (summary.keyCount == 0)
                out["bounds"] = py::none();
            else
                out["bounds"] = py::make_tuple(
                    py::make_tuple(summary.bounds.min()[0], summary.bounds.min()[1], summary.bounds.min()[2]),
                    py::make_tuple(summary.bounds.max()[0], summary.bounds.max()[1], summary.bounds.max()[2]));
            out["key_voxels"] = summary.estimate.keyVoxels;
            out["surface_leaves"] = summary.band.surfaceLeaves;
            out["field_bytes"] = summary.estimate.fieldBytes;
            out["mesh_bytes"] = summary.band.meshBytes;
            out["level_set_bytes"] = summary.band.levelSetBytes;
            RunSettings unlimited;
            unlimited.maxRays = INFINITY;
            out["rays"] = planRender(scene, number, unlimited).rays;
            return out;
        },
        py::arg("scene"), py::arg("frame") = py::none(), "What `softvdb info` prints of a frame, as a dict.");
}

} // namespace softvdb::python
