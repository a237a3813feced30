# Type stub for the softvdb module: signatures for editors and help().
import os
from typing import Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Vec3 = Union[Tuple[float, float, float], Sequence[float]]
Progress = Callable[[str, float], None]

class Error(Exception): ...
class ParseError(Error, ValueError):
    file: str
    line: int
    column: int
    field: str
    def __init__(self, message: str, file: str = ..., line: int = ..., column: int = ..., field: str = ...) -> None: ...
class InputError(Error, ValueError): ...
class MemoryLimitError(Error, MemoryError): ...
class IoError(Error, OSError): ...

class Key:
    shape: str
    kernel: Optional[str]
    center: Tuple[float, float, float]
    axes: Tuple[float, float, float]
    n: float
    exponents: Tuple[float, float, float]
    sign: float
    weight: float
    color: Tuple[float, float, float]
    rotation: Tuple[Tuple[float, float, float], Tuple[float, float, float], Tuple[float, float, float]]
    id: Optional[str]
    @staticmethod
    def sphere(center: Vec3, radius: float, kernel: str = ..., weight: float = ..., sign: float = ...,
               color: Optional[Vec3] = ..., id: Optional[str] = ...) -> Key: ...
    @staticmethod
    def superellipsoid(center: Vec3, axes: Vec3, n: float = ..., kernel: str = ..., weight: float = ...,
                       sign: float = ..., color: Optional[Vec3] = ..., id: Optional[str] = ...,
                       rotate: Optional[Vec3] = ...) -> Key: ...
    @staticmethod
    def cylinder(center: Vec3, axes: Vec3, n: float = ..., kernel: str = ..., weight: float = ..., sign: float = ...,
                 color: Optional[Vec3] = ..., id: Optional[str] = ..., rotate: Optional[Vec3] = ...) -> Key: ...
    @staticmethod
    def algebraic(center: Vec3, axes: Vec3, exponents: Vec3, weight: float = ..., sign: float = ...,
                  color: Optional[Vec3] = ..., id: Optional[str] = ..., rotate: Optional[Vec3] = ...) -> Key: ...

class Scene:
    magic: float
    voxel_size: float
    source: str
    animated: bool
    frames: List[int]
    warnings: List[str]
    def __init__(self, keys: Sequence[Key] = ..., magic: float = ..., voxel_size: float = ...) -> None: ...
    @staticmethod
    def from_yaml(text: str, source: str = ...) -> Scene: ...
    @staticmethod
    def from_dict(d: dict) -> Scene: ...
    def to_yaml(self) -> str: ...
    def keys(self, frame: Optional[int] = ...) -> List[Key]: ...

class Mesh:
    vertices: npt.NDArray[np.float32]
    normals: npt.NDArray[np.float32]
    colors: Optional[npt.NDArray[np.float32]]
    velocities: Optional[npt.NDArray[np.float32]]
    triangles: npt.NDArray[np.uint32]
    quads: npt.NDArray[np.uint32]
    volume: float
    area: float
    closed: bool
    def write(self, path: Union[str, os.PathLike]) -> None: ...

class Image:
    rgba: npt.NDArray[np.float32]
    z: npt.NDArray[np.float32]
    n: npt.NDArray[np.float32]
    passes: Dict[str, npt.NDArray[np.float32]]
    def write(self, path: Union[str, os.PathLike], compression: str = ...) -> None: ...

def read_scene(path: Union[str, os.PathLike], particle_radius: Optional[float] = ..., support_radius: Optional[float] = ...,
               volume: Optional[str] = ..., anisotropic: bool = ...) -> Scene: ...
def particles(positions: npt.ArrayLike, radius: Optional[float] = ..., radii: Optional[npt.ArrayLike] = ...,
              velocities: Optional[npt.ArrayLike] = ..., colors: Optional[npt.ArrayLike] = ...,
              support_radius: float = ..., volume: str = ..., kernel: str = ...,
              anisotropic: Union[bool, None, Dict[str, float]] = ..., magic: float = ...,
              voxel_size: Optional[float] = ..., threads: Optional[int] = ...) -> Scene: ...
def mesh(scene: Scene, frame: Optional[int] = ..., voxel_size: Optional[float] = ..., magic: Optional[float] = ...,
         adaptivity: float = ..., up: Optional[str] = ..., velocity_unit: Optional[str] = ...,
         threads: Optional[int] = ..., progress: Optional[Progress] = ..., max_memory: Optional[float] = ...) -> Mesh: ...
def render(scene: Scene, frame: Optional[int] = ..., resolution: Optional[Tuple[int, int]] = ...,
           samples: Optional[int] = ..., passes: Sequence[str] = ..., surface: str = ...,
           shutter: Optional[Tuple[float, float]] = ..., up: Optional[str] = ..., threads: Optional[int] = ...,
           progress: Optional[Progress] = ..., voxel_size: Optional[float] = ..., magic: Optional[float] = ...,
           max_memory: Optional[float] = ..., max_rays: Optional[float] = ...) -> Image: ...
def write_vdb(scene: Scene, path: Union[str, os.PathLike], frame: Optional[int] = ..., grids: Sequence[str] = ..., half: bool = ...,
              voxel_size: Optional[float] = ..., magic: Optional[float] = ..., up: Optional[str] = ...,
              velocity_unit: Optional[str] = ..., threads: Optional[int] = ..., progress: Optional[Progress] = ...,
              max_memory: Optional[float] = ...) -> Dict[str, int]: ...
def field_values(scene: Scene, points: npt.ArrayLike, frame: Optional[int] = ...,
                 threads: Optional[int] = ...) -> npt.NDArray[np.float64]: ...
def info(scene: Scene, frame: Optional[int] = ...) -> dict: ...
