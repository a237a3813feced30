// The `softvdb` Python module: scenes, keys and particles in; meshes,
// images, grids and field values out, as numpy arrays.
#include "Bindings.h"

#include <cmath>

namespace softvdb::python {

CallContext::CallContext(std::optional<int> threads, std::optional<py::function> progress,
                         std::optional<double> maxMemoryGiB, std::optional<double> maxRays)
    : mProgress(std::move(progress))
{
    if (maxMemoryGiB) {
        if (!(*maxMemoryGiB > 0.0 && std::isfinite(*maxMemoryGiB)))
            throw py::value_error("max_memory must be a finite number of GiB > 0");
        mRun.maxMemoryBytes = *maxMemoryGiB * double(1ull << 30);
    }
    if (maxRays) {
        if (!(*maxRays >= 1.0 && std::isfinite(*maxRays))) throw py::value_error("max_rays must be finite and ≥ 1");
        mRun.maxRays = *maxRays;
    }
    if (threads) {
        if (*threads < 0) throw py::value_error("threads must be 0 (all cores) or more");
        if (*threads > 0) {
            mThreads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                             std::size_t(*threads));
        }
    }
    mRun.progress = [this](const std::string& stage, double fraction) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (mProgress) (*mProgress)(stage, fraction);
    };
}

Scene frameScene(const PyScene& scene, std::optional<int> frame, const SceneOverrides& overrides, int& frameNumber)
{
    const Scene& s = *scene.scene;
    frameNumber = frame.value_or(s.animated() ? s.frames.front().number : 0);
    selectFrames(s, frameNumber, std::nullopt); // a frame the scene lacks, or < 0, is an error now
    Scene out = overrides.any() ? applyOverrides(s, overrides) : s;
    if (hasParticles(out)) out = withParticles(out, frameNumber);
    return out;
}

} // namespace softvdb::python

namespace {

using namespace softvdb;

/// A library message as a Python caller reads it: the command line's
/// options it names become the keyword arguments that do the same.
std::string pythonWords(std::string text)
{
    static const std::pair<const char*, const char*> kWords[] = {{"--voxel-size", "voxel_size="},
                                                                 {"--max-memory", "max_memory="},
                                                                 {"--max-rays", "max_rays="},
                                                                 {"--resolution", "resolution="},
                                                                 {"--samples", "samples="},
                                                                 {"--magic", "magic="},
                                                                 {"--particle-radius", "particle_radius="},
                                                                 {"--support-radius", "support_radius="},
                                                                 {"--passes", "passes="},
                                                                 {"--shutter", "shutter="},
                                                                 {"--adaptivity", "adaptivity="},
                                                                 {"--velocity-unit", "velocity_unit="}};
    for (const auto& [flag, word] : kWords) {
        for (std::size_t at = text.find(flag); at != std::string::npos; at = text.find(flag, at)) {
            text.replace(at, std::string_view(flag).size(), word);
        }
    }
    return text;
}

/// The module's exception classes (defined in softvdb/__init__.py), raised
/// with the attributes of the C++ error.
void translateErrors()
{
    py::register_exception_translator([](std::exception_ptr p) {
        const auto raise = [](const char* name, const py::tuple& args) {
            py::object cls = py::module_::import("softvdb").attr(name);
            py::object error = cls(*args);
            PyErr_SetObject(cls.ptr(), error.ptr());
        };
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ParseError& e) {
            raise("ParseError", py::make_tuple(e.what(), e.file(), e.line(), e.column(), e.field()));
        } catch (const MemoryLimitError& e) {
            raise("MemoryLimitError", py::make_tuple(pythonWords(std::string(e.what()) + "; " + e.hint())));
        } catch (const IoError& e) {
            raise("IoError", py::make_tuple(e.what()));
        } catch (const InputError& e) {
            raise("InputError", py::make_tuple(pythonWords(e.what())));
        } catch (const Error& e) {
            raise("Error", py::make_tuple(e.what()));
        } catch (const py::cast_error& e) {
            // A value of the wrong type inside a call (pybind11 would raise RuntimeError).
            PyErr_SetString(PyExc_TypeError, (std::string("a value has the wrong type: ") + e.what()).c_str());
        }
    });
}

} // namespace

PYBIND11_MODULE(_softvdb, m)
{
    m.doc() = "softvdb: soft objects (metaballs, particles) to OpenVDB grids, meshes and images.";
    m.attr("__version__") = softvdb::kVersion;
    translateErrors();
    softvdb::python::bindScene(m);
    softvdb::python::bindWork(m);
}
