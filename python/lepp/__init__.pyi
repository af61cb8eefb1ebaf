"""Type hints of the lepp package (see __init__.py for the documentation)."""

from dataclasses import dataclass
from os import PathLike
from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
MAX_THREADS: int

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
IndexArray = npt.NDArray[np.int32]
BoolArray = npt.NDArray[np.bool_]
StrPath = Union[str, "PathLike[str]"]
StopReason = Literal["finished", "size_limit", "time_limit", "cancelled", "index_limit", "precision"]

class LeppError(ValueError):
    """A fault lepp found, with lepp's message naming the culprit."""

@dataclass(frozen=True)
class RefineStats:
    targets: int
    processed: int
    bisections: int
    new_vertices: int
    avg_lepp_star: float
    max_lepp_length: int
    stop: StopReason
    seconds: float
    @property
    def complete(self) -> bool: ...

@dataclass(frozen=True)
class QualityStats:
    targets: int
    processed: int
    new_vertices: int
    terminal_midpoints: int
    constrained_midpoints: int
    midsize_midpoints: int
    centroids: int
    flips: int
    newly_constrained_edges: int
    min_input_angle: float
    small_input_angles: int
    min_angle: float
    max_angle: float
    bad_left: int
    bad_at_input_corners: int
    set_aside_at_floor: int
    set_aside_other: int
    stop: StopReason
    seconds: float
    @property
    def complete(self) -> bool: ...

@dataclass(frozen=True)
class Progress:
    targets: int
    processed: int
    vertices: int
    triangles: int
    elapsed: float

ProgressCallback = Callable[[Progress], Any]

@dataclass(frozen=True)
class CoarsenStats:
    marked: int
    vertices_removed: int
    triangles_before: int
    triangles_after: int
    levels: int
    stop: str
    seconds: float
    @property
    def complete(self) -> bool: ...

class Mesh:
    def __init__(
        self,
        points: ArrayLike,
        triangles: ArrayLike,
        *,
        edge_markers: Optional[ArrayLike] = None,
        triangle_markers: Optional[ArrayLike] = None,
    ) -> None: ...
    @classmethod
    def from_pslg(
        cls,
        points: ArrayLike,
        segments: Optional[ArrayLike] = None,
        *,
        segment_markers: Optional[ArrayLike] = None,
        holes: Optional[ArrayLike] = None,
        regions: Optional[ArrayLike] = None,
        convex_hull: bool = False,
    ) -> "Mesh": ...
    @classmethod
    def from_meshio(
        cls, m: Any, *, triangle_marker_key: Optional[str] = None, edge_marker_key: Optional[str] = None
    ) -> "Mesh": ...
    def to_meshio(self) -> Any: ...
    @classmethod
    def from_skfem(cls, mesh: Any, names: Optional[Mapping[int, str]] = None) -> "Mesh": ...
    def to_skfem(self, names: Optional[Mapping[int, str]] = None) -> Any: ...
    def copy(self) -> "Mesh": ...
    def __copy__(self) -> "Mesh": ...
    def __deepcopy__(self, memo: Dict[int, Any]) -> "Mesh": ...
    @property
    def num_vertices(self) -> int: ...
    @property
    def num_triangles(self) -> int: ...
    @property
    def points(self) -> FloatArray: ...
    @property
    def triangles(self) -> IndexArray: ...
    @property
    def neighbors(self) -> IndexArray: ...
    @property
    def edge_markers(self) -> IndexArray: ...
    @edge_markers.setter
    def edge_markers(self, markers: ArrayLike) -> None: ...
    @property
    def triangle_markers(self) -> IndexArray: ...
    @triangle_markers.setter
    def triangle_markers(self, markers: ArrayLike) -> None: ...
    @property
    def constrained(self) -> BoolArray: ...
    @property
    def corners(self) -> FloatArray: ...
    @property
    def centroids(self) -> FloatArray: ...
    def set_boundary_markers(self, edges: ArrayLike, markers: Union[int, ArrayLike]) -> None: ...
    def boundary_edges(self) -> Tuple[IndexArray, IndexArray]: ...
    def edge_list(self) -> Tuple[IndexArray, IndexArray]: ...
    def mark(self, indices: Union[ArrayLike, BoolArray]) -> None: ...
    def mark_where(
        self, predicate: Callable[[FloatArray], ArrayLike], *, on: Literal["centroids", "corners"] = "centroids"
    ) -> int: ...
    def mark_all(self) -> None: ...
    def clear_marks(self) -> None: ...
    @property
    def marked(self) -> IndexArray: ...
    def set_num_threads(self, n: int) -> None: ...
    @property
    def num_threads(self) -> int: ...
    @num_threads.setter
    def num_threads(self, n: int) -> None: ...
    def refine(
        self,
        *,
        max_seconds: Optional[float] = None,
        max_triangles: Optional[int] = None,
        max_vertices: Optional[int] = None,
        progress: Optional[ProgressCallback] = None,
        progress_interval: int = 0,
    ) -> RefineStats: ...
    def mark_coarsen(self, indices: Union[ArrayLike, BoolArray]) -> None: ...
    def mark_coarsen_where(
        self, predicate: Callable[[FloatArray], ArrayLike], *, on: Literal["centroids", "corners"] = "centroids"
    ) -> int: ...
    def mark_coarsen_all(self) -> None: ...
    def clear_coarsen_marks(self) -> None: ...
    def coarsen(
        self,
        *,
        max_seconds: Optional[float] = None,
        progress: Optional[ProgressCallback] = None,
        progress_interval: int = 0,
    ) -> CoarsenStats: ...
    @property
    def vertex_origins(self) -> IndexArray: ...
    @property
    def triangle_targets(self) -> IndexArray: ...
    def restrict(self, values: ArrayLike) -> FloatArray: ...
    def refine_quality(
        self,
        min_angle: Optional[float] = 20.0,
        max_area: Optional[float] = None,
        *,
        strategy: Literal["improved", "original", "centroid"] = "improved",
        constrained_first: bool = True,
        max_new_vertices: Optional[int] = None,
        min_edge_fraction: Optional[float] = 0.125,
        max_seconds: Optional[float] = None,
        max_triangles: Optional[int] = None,
        max_vertices: Optional[int] = None,
        progress: Optional[ProgressCallback] = None,
        progress_interval: int = 0,
    ) -> QualityStats: ...
    @property
    def previous_num_vertices(self) -> int: ...
    @property
    def previous_num_triangles(self) -> int: ...
    @property
    def triangle_parents(self) -> IndexArray: ...
    @property
    def vertex_parents(self) -> IndexArray: ...
    def interpolate(self, values: ArrayLike) -> FloatArray: ...
    def quality(self) -> Dict[str, FloatArray]: ...
    @property
    def triangle_areas(self) -> FloatArray: ...
    @property
    def triangle_min_angles(self) -> FloatArray: ...
    @property
    def triangle_max_angles(self) -> FloatArray: ...
    @property
    def triangle_aspect_ratios(self) -> FloatArray: ...
    @property
    def triangle_radius_ratios(self) -> FloatArray: ...
    @property
    def triangle_edge_ratios(self) -> FloatArray: ...
    def min_angles(self) -> FloatArray: ...
    def max_angles(self) -> FloatArray: ...
    def areas(self) -> FloatArray: ...
    def aspect_ratios(self) -> FloatArray: ...
    def radius_ratios(self) -> FloatArray: ...
    def edge_ratios(self) -> FloatArray: ...
    def verify(self) -> None: ...
    def write(self, path: StrPath) -> List[str]: ...

def read(path: StrPath) -> Mesh: ...
def to_skfem(mesh: Mesh, names: Optional[Mapping[int, str]] = None) -> Any: ...
