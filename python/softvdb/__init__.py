"""softvdb: soft objects (metaballs, implicit surfaces, simulation particles)
to exact OpenVDB grids, closed meshes and ray-traced OpenEXR frames.

    import numpy as np, softvdb
    scene = softvdb.particles(np.random.rand(10000, 3), radius=0.01)
    mesh = softvdb.mesh(scene)                  # numpy vertices, triangles, quads, normals
    mesh.write("fluid.ply")                     # the same bytes as `softvdb mesh`
    image = softvdb.render(softvdb.read_scene("scene.yaml"), resolution=(640, 360))

The work runs in C++ with the GIL released; Ctrl-C stops it and leaves no
file; `threads=` and `progress=callable(stage, fraction)` go on every call.
"""


class Error(Exception):
    """Base of every error softvdb raises."""


class ParseError(Error, ValueError):
    """A scene or particle file that cannot be read as written: .file, .line,
    .column (1-based, 0 when unknown) and .field (e.g. 'keys[0].radius')."""

    def __init__(self, message, file="", line=0, column=0, field=""):
        super().__init__(message)
        self.file, self.line, self.column, self.field = file, line, column, field


class InputError(Error, ValueError):
    """A request that is well formed but cannot be carried out (a frame the
    scene lacks, a value out of range, a key lost between frames)."""


class MemoryLimitError(Error, MemoryError):
    """Work that would need more memory than the limit allows."""


class IoError(Error, OSError):
    """Reading or writing a file failed."""


from ._softvdb import (  # noqa: E402  (the exception classes come first: the module raises them)
    Image,
    Key,
    Mesh,
    Scene,
    __version__,
    field_values,
    info,
    mesh,
    particles,
    read_scene,
    render,
    write_vdb,
)

__all__ = [
    "Error", "ParseError", "InputError", "MemoryLimitError", "IoError",
    "Image", "Key", "Mesh", "Scene", "__version__",
    "field_values", "info", "mesh", "particles", "read_scene", "render", "write_vdb",
]
