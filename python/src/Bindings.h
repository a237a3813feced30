#pragma once
// What the parts of the Python module share: the scene handle, running C++
// work with the GIL released and Ctrl-C and progress honoured, and numpy
// views of C++ buffers.

#include <softvdb/softvdb.h>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <tbb/global_control.h>

#include <memory>
#include <optional>

namespace py = pybind11;

namespace softvdb::python {

/// A scene as Python holds it: shared and never changed in place, so the
/// C++ work can read it with the GIL released.
struct PyScene
{
    std::shared_ptr<const Scene> scene;
};

/// The settings of one call: its threads, its progress callable and Ctrl-C.
/// The work runs with the GIL released; each progress report takes it back
/// to check for KeyboardInterrupt (which then unwinds the work, removing any
/// temporary file) and to call the user's callable.
class CallContext
{
public:
    /// maxMemoryGiB and maxRays: the call's max_memory= and max_rays=, as
    /// --max-memory and --max-rays (none: their defaults).
    CallContext(std::optional<int> threads, std::optional<py::function> progress,
                std::optional<double> maxMemoryGiB = std::nullopt, std::optional<double> maxRays = std::nullopt);
    const RunSettings& run() const { return mRun; }

private:
    std::optional<py::function> mProgress;
    std::unique_ptr<tbb::global_control> mThreads;
    RunSettings mRun;
};

/// Runs f with the GIL released.
template <typename F> auto withoutGil(F&& f)
{
    py::gil_scoped_release release;
    return f();
}

/// The scene of a frame with the call's overrides and its particles read.
Scene frameScene(const PyScene& scene, std::optional<int> frame, const SceneOverrides& overrides, int& frameNumber);

/// `array` made read-only: a view of a result that its object has measured
/// (a mesh's volume, closure) and writes as it is.
template <typename A> A readOnly(A array)
{
    py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return array;
}

/// A read-only numpy array over `data` (rows × columns of T), kept alive by `owner`.
template <typename T>
py::array_t<T> view(const T* data, std::size_t rows, std::size_t columns, py::handle owner, bool matrix = true)
{
    if (!matrix) return readOnly(py::array_t<T>({rows}, {sizeof(T)}, data, owner));
    return readOnly(py::array_t<T>({rows, columns}, {columns * sizeof(T), sizeof(T)}, data, owner));
}

void bindScene(py::module_& m);
void bindWork(py::module_& m);

} // namespace softvdb::python
