"""lepp: Rivara's longest-edge (Lepp) refinement of triangle and tetrahedral meshes, and triangle mesh generation.

A NumPy-first binding of the Rust library (``lepp._lepp``, built by PyO3)::

    import numpy as np, lepp

    mesh = lepp.Mesh([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3]])
    mesh.mark([0])                    # or a bool mask: mesh.mark(mesh.centroids[:, 0] < 0.5)
    stats = mesh.refine()             # Lepp-Bisection; the mesh stays conforming
    u = mesh.interpolate(u_old)        # P1 data of the previous mesh, exactly

Conventions:

* Coordinates are float64 arrays of shape (n, 2). Inputs may be any
  array-like of that shape (lists, any float or integer dtype, C or Fortran
  order); they are converted once. (n, 3) points are accepted when every z
  is 0; a nonzero z is refused (lepp meshes are planar).
* Index inputs may be any integer dtype; index outputs are **int32** arrays
  (lepp's indices fit a C ``int32_t``, as in the C ABI), 0-based, with ``-1``
  for "none" (a boundary side in ``neighbors``). Indices that look 1-based
  get a hint in the error. :meth:`Mesh.mark` takes triangle indices or a
  boolean mask (one entry per triangle).
* Per-triangle arrays are properties (``corners``, ``centroids``,
  ``triangle_areas``, ``triangle_min_angles``, ...); the older methods
  ``areas()``, ``min_angles()``, ... return the same arrays.
* Output arrays are copies: changing them does not change the mesh.
* A fault lepp finds raises :class:`LeppError` (a ``ValueError``) with lepp's
  message naming the culprit (the triangle, vertex, entry, ...); a call that
  raises leaves the mesh as it was. Wrong dtypes (floats as indices, ...)
  raise ``TypeError``; file system faults ``OSError``.
* Refinement and meshing release the GIL. A ``progress`` callable is called
  every ``progress_interval`` insertions with a :class:`Progress`; returning
  ``False`` cancels (the mesh stays valid and conforming), and an exception
  raised in it cancels too and is re-raised by the call.

Coarsening undoes Lepp-Bisection: mark with :meth:`Mesh.mark_coarsen` (or
``mark_coarsen_where``), call :meth:`Mesh.coarsen`, then move data with
:attr:`Mesh.vertex_origins`, :attr:`Mesh.triangle_targets` and
:meth:`Mesh.restrict`.

Tetrahedra: :class:`TetMesh` is the 3-D mesh, with the same conventions
(points (n, 3), ``tetrahedra`` (m, 4) positively oriented, ``neighbors``
(m, 4) across the face opposite each corner, int32 indices, ``-1`` for
none, copies out, :class:`LeppError` naming the culprit)::

    mesh = lepp.TetMesh(points, tetrahedra)   # mesh.reoriented: input given negative
    mesh.mark(mesh.centroids[:, 0] < 0.5)    # indices or a bool mask
    stats = mesh.refine()                     # Lepp-Bisection of tetrahedra: a TetRefineStats
    u = mesh.interpolate(u_old)                # P1, exactly
    mesh.min_dihedral_angles()                 # degrees, one per tetrahedron

It has ``regions`` and ``face_markers`` (inherited by the children), the
budgets of :meth:`TetMesh.refine` (``max_tetrahedra``, ``max_vertices``,
``max_seconds``, ``progress``), :attr:`TetMesh.tetrahedron_parents`,
:attr:`TetMesh.vertex_parents`, and ``to_meshio``/``from_meshio``
(``tetra`` cells) and ``to_skfem``/``from_skfem`` (``MeshTet``).
:func:`read` reads triangle meshes only.
"""

from __future__ import annotations

import dataclasses
import operator
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _lepp
from ._lepp import LeppError

__version__ = _lepp.__version__

MAX_THREADS: int = _lepp.MAX_THREADS
"""Most threads :meth:`Mesh.set_num_threads` accepts (``LEPP_MAX_THREADS`` of the C ABI)."""

__all__ = [
    "Mesh",
    "TetMesh",
    "TetRefineStats",
    "TetProgress",
    "LeppError",
    "MAX_THREADS",
    "RefineStats",
    "CoarsenStats",
    "QualityStats",
    "Progress",
    "read",
    "to_skfem",
    "__version__",
]


# ---------------------------------------------------------------- arrays in


def _float_rows(a: Any, cols: int, what: str) -> np.ndarray:
    """A float64 array of shape (n, cols), refusing the transpose by name."""
    arr = np.asarray(a)
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)
    ) or arr.dtype == np.bool_:
        raise TypeError(f"{what}: expected real numbers, got dtype {arr.dtype}")
    if arr.size == 0 and arr.ndim == 1:
        arr = arr.reshape(0, cols)
    _check_shape(arr, cols, what)
    return np.asarray(arr, dtype=np.float64)


def _planar_points(a: Any, what: str) -> np.ndarray:
    """Vertex coordinates as float64 (n, 2). (n, 3) points are accepted when
    every z is 0 (z is dropped); a nonzero z is refused by point and value."""
    arr = np.asarray(a)
    if arr.ndim == 2 and arr.shape[1] == 3 and arr.shape[0] != 2:
        z = _float_rows(arr, 3, what)[:, 2]
        if np.any(z != 0):
            k = int(np.argmax(z != 0))
            raise LeppError(
                f"{what}: point {k}: z = {z[k]} is not 0 (lepp meshes are planar: (n, 3) points are "
                f"accepted only when every z is 0; pass {what}[:, :2] to drop z on purpose)"
            )
        arr = arr[:, :2]
    return _float_rows(arr, 2, what)


def _one_based_hint(e: LeppError, indices: np.ndarray, n: int, what: str) -> LeppError:
    """``e`` with a hint about the index base when ``indices`` look 1-based
    (no 0 and the largest equals the number of points ``n``)."""
    msg = str(e)
    if "out of range" in msg and indices.size and int(indices.min()) >= 1 and int(indices.max()) == n:
        return LeppError(
            f"{msg}; the {what} look 1-based (no index 0, largest = number of points = {n}): "
            f"indices are 0-based, subtract 1"
        )
    return e


def _int_rows(a: Any, cols: int, what: str) -> np.ndarray:
    """An int64 array of shape (n, cols) from any integer array-like."""
    arr = np.asarray(a)
    if arr.size == 0 and arr.ndim == 1:
        arr = arr.reshape(0, cols)
    if not np.issubdtype(arr.dtype, np.integer) or arr.dtype == np.bool_:
        raise TypeError(f"{what}: expected integer indices, got dtype {arr.dtype}")
    _check_shape(arr, cols, what)
    return _as_int64(arr, what)


def _int_vector(a: Any, what: str) -> np.ndarray:
    arr = np.asarray(a)
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.size == 0:
        arr = arr.reshape(0).astype(np.int64)
    if not np.issubdtype(arr.dtype, np.integer) or arr.dtype == np.bool_:
        raise TypeError(f"{what}: expected integers, got dtype {arr.dtype}")
    if arr.ndim != 1:
        raise LeppError(f"{what}: expected a 1-D array, got shape {arr.shape}")
    return _as_int64(arr, what)


def _as_int64(arr: np.ndarray, what: str) -> np.ndarray:
    if arr.dtype == np.uint64 and arr.size and int(arr.max()) > np.iinfo(np.int64).max:
        k = int(np.argmax(arr > np.iinfo(np.int64).max))
        raise LeppError(f"{what}: entry {k} = {int(arr.reshape(-1)[k])} is out of range")
    return np.asarray(arr, dtype=np.int64)


def _check_shape(arr: np.ndarray, cols: int, what: str) -> None:
    if arr.ndim == 2 and arr.shape[1] == cols:
        return
    if arr.ndim == 2 and arr.shape[0] == cols:
        raise LeppError(
            f"{what}: expected shape (n, {cols}), got {arr.shape}: this looks like the "
            f"transpose; pass {what}.T"
        )
    raise LeppError(f"{what}: expected shape (n, {cols}), got {arr.shape}")


# ------------------------------------------------------------- results out


@dataclasses.dataclass(frozen=True)
class RefineStats:
    """What one :meth:`Mesh.refine` call did (the Rust ``RefineStats``)."""

    targets: int
    """Distinct marked triangles at the start of the call."""
    processed: int
    """Targets still present when their turn came."""
    bisections: int
    """Triangles bisected (= new triangles)."""
    new_vertices: int
    """Vertices inserted."""
    avg_lepp_star: float
    """Mean |Lepp*(t)| over processed targets."""
    max_lepp_length: int
    """Longest propagating path seen."""
    stop: str
    """Why the call ended: ``"finished"``, ``"size_limit"``, ``"time_limit"``,
    ``"cancelled"``, ``"index_limit"`` or ``"precision"``."""
    seconds: float
    """Time of the refinement itself, measured in Rust (without the binding)."""

    @property
    def complete(self) -> bool:
        """The call ran to the end (``stop == "finished"``)."""
        return self.stop == "finished"


@dataclasses.dataclass(frozen=True)
class CoarsenStats:
    """What one :meth:`Mesh.coarsen` call did (the Rust ``CoarsenStats``)."""

    marked: int
    """Distinct triangles marked for coarsening at the start of the call."""
    vertices_removed: int
    """Refined vertices removed (four triangles merged into two, or two into one)."""
    triangles_before: int
    triangles_after: int
    levels: int
    """Rounds that removed a vertex (refinement levels undone)."""
    stop: str
    """``"finished"``, or ``"time_limit"`` / ``"cancelled"``."""
    seconds: float
    """Time of the coarsening itself, measured in Rust."""

    @property
    def complete(self) -> bool:
        return self.stop == "finished"


@dataclasses.dataclass(frozen=True)
class QualityStats:
    """What one :meth:`Mesh.refine_quality` call did (the Rust ``QualityStats``)."""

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
    """Smallest angle between input segments, degrees."""
    small_input_angles: int
    min_angle: float
    """Smallest angle of the result, degrees."""
    max_angle: float
    bad_left: int
    """Triangles still failing the criteria."""
    bad_at_input_corners: int
    set_aside_at_floor: int
    set_aside_other: int
    stop: str
    seconds: float

    @property
    def complete(self) -> bool:
        return self.stop == "finished"


@dataclasses.dataclass(frozen=True)
class Progress:
    """What a progress callback is told."""

    targets: int
    processed: int
    vertices: int
    triangles: int
    elapsed: float
    """Seconds since the call started."""


def _progress_adapter(progress: Optional[Callable[[Progress], Any]]):
    if progress is None:
        return None
    if not callable(progress):
        raise TypeError("progress: expected a callable or None")
    return lambda d: progress(Progress(**d))


def _count(value: Optional[int], what: str) -> Optional[int]:
    if value is None:
        return None
    v = int(value)
    if v < 0:
        raise LeppError(f"{what} = {v}: expected a count >= 0 (None: no limit)")
    return v


def _bool_mask(a: Any) -> Optional[np.ndarray]:
    """``a`` as a 1-D bool array if it is boolean, else None (indices)."""
    arr = np.asarray(a)
    if arr.dtype != np.bool_:
        return None
    if arr.ndim != 1:
        raise LeppError(f"mask: expected a 1-D boolean mask (one entry per triangle), got shape {arr.shape}")
    return np.ascontiguousarray(arr)


def _check_mask_length(mask: np.ndarray, num_triangles: int) -> None:
    if len(mask) != num_triangles:
        raise LeppError(f"mask: expected {num_triangles} entries, got {len(mask)}")


# -------------------------------------------------------------------- mesh


class Mesh:
    """A conforming triangle mesh.

    ``Mesh(points, triangles, *, edge_markers=None, triangle_markers=None)``
    builds one from vertex coordinates (n, 2) and triangles (m, 3) of vertex
    indices (0-based, any integer dtype). Clockwise triangles are stored
    counter-clockwise; every index, orientation, neighbour and manifold fault
    raises :class:`LeppError` naming the triangle. ``edge_markers`` (m, 3)
    gives the marker of edge ``i`` of each triangle (opposite corner ``i``);
    ``triangle_markers`` (m,) the region id of each triangle.

    Per-triangle arrays are read-only properties (``corners``, ``centroids``,
    ``triangle_areas``, ``triangle_min_angles``, ...); the older methods
    ``areas()``, ``min_angles()``, ``max_angles()``, ``aspect_ratios()``,
    ``radius_ratios()`` and ``edge_ratios()`` keep working and return the
    same arrays.
    """

    __slots__ = ("_m",)

    def __init__(
        self,
        points: Any,
        triangles: Any,
        *,
        edge_markers: Any = None,
        triangle_markers: Any = None,
    ) -> None:
        """A mesh from vertex coordinates and triangles.

        ``points``: (n, 2) coordinates (any real dtype); (n, 3) points are
        accepted when every z is 0 (z is dropped), a nonzero z raises
        :class:`LeppError`. ``triangles``: (m, 3) vertex indices, 0-based,
        any integer dtype; clockwise triangles are stored counter-clockwise.
        Triangles that look 1-based (no 0, an index equal to n) get a hint
        to subtract 1 in the error. ``edge_markers`` (m, 3): the marker of
        edge ``i`` of each triangle (opposite corner ``i``), 0 = none;
        ``triangle_markers`` (m,): the region id of each triangle. Every
        index, orientation, neighbour and manifold fault raises
        :class:`LeppError` naming the triangle; a (2, n) or (3, m) array is
        refused with a message that says transpose.
        """
        pts = _planar_points(points, "points")
        tris = _int_rows(triangles, 3, "triangles")
        try:
            raw = _lepp.RawMesh(pts, tris)
        except LeppError as e:
            raise _one_based_hint(e, tris, len(pts), "triangles") from None
        if edge_markers is not None:
            raw.set_edge_markers(_int_rows(edge_markers, 3, "edge_markers"))
        if triangle_markers is not None:
            raw.set_triangle_markers(_int_vector(triangle_markers, "triangle_markers"))
        self._m = raw

    @classmethod
    def _wrap(cls, raw: Any) -> "Mesh":
        mesh = cls.__new__(cls)
        mesh._m = raw
        return mesh

    # ---- construction from a PSLG

    @classmethod
    def from_pslg(
        cls,
        points: Any,
        segments: Any = None,
        *,
        segment_markers: Any = None,
        holes: Any = None,
        regions: Any = None,
        convex_hull: bool = False,
    ) -> "Mesh":
        """The constrained Delaunay triangulation of a planar straight-line graph.

        ``points`` (n, 2), or (n, 3) with every z = 0 (as for :class:`Mesh`);
        ``segments`` (k, 2) 0-based point indices (None: mesh the
        convex hull of the points); ``segment_markers`` (k,) carried by the
        mesh edges each segment becomes; ``holes`` (h, 2) points whose
        component is removed; ``regions`` (r, 3) or (r, 4) rows ``x, y, id[,
        max_area]``: the component containing ``(x, y)`` gets triangle marker
        ``id`` and, with ``max_area > 0``, that area bound for
        :meth:`refine_quality`. Every fault of the graph (NaN, duplicate
        points, crossing segments, ...) raises :class:`LeppError` naming it.
        Runs without the GIL.
        """
        pts = _planar_points(points, "points")
        segs = np.zeros((0, 2), np.int64) if segments is None else _int_rows(segments, 2, "segments")
        marks = None if segment_markers is None else _int_vector(segment_markers, "segment_markers")
        hole_pts = np.zeros((0, 2)) if holes is None else _float_rows(holes, 2, "holes")
        if regions is None:
            reg = np.zeros((0, 4))
        else:
            reg = np.asarray(regions, dtype=np.float64)
            if reg.ndim == 2 and reg.shape[1] == 3:
                reg = np.hstack([reg, np.zeros((reg.shape[0], 1))])
            reg = _float_rows(reg, 4, "regions")
        try:
            raw = _lepp.RawMesh.from_pslg(pts, segs, marks, hole_pts, reg, bool(convex_hull))
        except LeppError as e:
            raise _one_based_hint(e, segs, len(pts), "segments") from None
        return cls._wrap(raw)

    def copy(self) -> "Mesh":
        """An independent copy (marks and parent records included)."""
        return Mesh._wrap(self._m.copy())

    __copy__ = copy

    def __deepcopy__(self, memo: Dict[int, Any]) -> "Mesh":
        return self.copy()

    def __repr__(self) -> str:
        return f"<lepp.Mesh: {self.num_vertices} vertices, {self.num_triangles} triangles>"

    # ---- arrays

    @property
    def num_vertices(self) -> int:
        return self._m.num_vertices()

    @property
    def num_triangles(self) -> int:
        return self._m.num_triangles()

    @property
    def points(self) -> np.ndarray:
        """Vertex coordinates, float64 (n, 2)."""
        return self._m.points()

    @property
    def triangles(self) -> np.ndarray:
        """Corners of each triangle, counter-clockwise, int32 (m, 3)."""
        return self._m.triangles()

    @property
    def neighbors(self) -> np.ndarray:
        """Neighbour ``i`` of each triangle lies across the edge opposite
        corner ``i``; -1 on the boundary. int32 (m, 3)."""
        return self._m.neighbors()

    @property
    def edge_markers(self) -> np.ndarray:
        """Marker of edge ``i`` (opposite corner ``i``) of each triangle, int32
        (m, 3); 0 = none. Settable with an (m, 3) array (the two sides of an
        interior edge must agree, or one may be 0)."""
        return self._m.edge_markers()

    @edge_markers.setter
    def edge_markers(self, markers: Any) -> None:
        self._m.set_edge_markers(_int_rows(markers, 3, "edge_markers"))

    @property
    def triangle_markers(self) -> np.ndarray:
        """Region id of each triangle, int32 (m,). Settable."""
        return self._m.triangle_markers()

    @triangle_markers.setter
    def triangle_markers(self, markers: Any) -> None:
        self._m.set_triangle_markers(_int_vector(markers, "triangle_markers"))

    @property
    def constrained(self) -> np.ndarray:
        """Whether edge ``i`` of each triangle is constrained, bool (m, 3)."""
        return self._m.constrained()

    @property
    def corners(self) -> np.ndarray:
        """Corner coordinates of each triangle, float64 (m, 3, 2)."""
        return self.points[self.triangles]

    @property
    def centroids(self) -> np.ndarray:
        """Centroid of each triangle, float64 (m, 2)."""
        return self.corners.mean(axis=1)

    # ---- boundary markers by vertex pairs

    def set_boundary_markers(self, edges: Any, markers: Any) -> None:
        """Sets the marker of each edge given by its two vertices (k, 2), in
        either order, on both sides of the edge (interior edges too).
        ``markers`` is (k,) or one integer for all. A pair that is not an edge
        raises :class:`LeppError` naming its entry; nothing changes then.
        The markers survive refinement: both halves of a split edge keep it."""
        e = _int_rows(edges, 2, "edges")
        m = np.asarray(markers)
        if m.ndim == 0:
            m = np.full(e.shape[0], int(m), dtype=np.int64)
        self._m.set_edge_markers_by_vertices(e, _int_vector(m, "markers"))

    def boundary_edges(self) -> Tuple[np.ndarray, np.ndarray]:
        """Every boundary edge once: ``(edges, markers)``, int32 (b, 2) and
        (b,), in triangle order, each with the domain on its left
        (counter-clockwise around the outer boundary)."""
        return self._m.boundary_edges()

    # ---- marking and refinement

    def mark(self, indices: Any) -> None:
        """Marks triangles for the next :meth:`refine`: ``indices`` is an
        integer array of triangle indices (duplicates are fine) or a boolean
        mask with one entry per triangle (shape ``(num_triangles,)``). A
        negative or too large index raises :class:`LeppError` naming its
        entry and value, a mask of another length :class:`LeppError` naming
        both lengths; nothing is marked then."""
        mask = _bool_mask(indices)
        if mask is not None:
            self._m.mark_mask(mask)
        else:
            self._m.mark(_int_vector(indices, "indices"))

    def mark_where(self, predicate: Callable[[np.ndarray], Any], *, on: str = "centroids") -> int:
        """Marks the triangles where the vectorised ``predicate`` is true.

        ``predicate`` is called once, with the centroids (m, 2) (``on="centroids"``)
        or the corner coordinates (m, 3, 2) (``on="corners"``), and returns a
        bool mask (m,). Returns how many triangles the mask selects."""
        if on == "centroids":
            arg = self.centroids
        elif on == "corners":
            arg = self.corners
        else:
            raise LeppError(f'on={on!r}: expected "centroids" or "corners"')
        mask = np.asarray(predicate(arg))
        if mask.dtype != np.bool_:
            raise TypeError(f"mark_where: the predicate must return a bool mask, got dtype {mask.dtype}")
        if mask.shape != (self.num_triangles,):
            raise LeppError(
                f"mark_where: the predicate returned shape {mask.shape}, expected ({self.num_triangles},)"
            )
        self._m.mark_mask(np.ascontiguousarray(mask))
        return int(mask.sum())

    def mark_all(self) -> None:
        """Marks every triangle (one round of uniform refinement)."""
        self._m.mark_all()

    def clear_marks(self) -> None:
        self._m.clear_marks()

    @property
    def marked(self) -> np.ndarray:
        """The pending marks, int32, in the order first marked."""
        return self._m.marked()

    def set_num_threads(self, n: int) -> None:
        """Lets Lepp-Bisection (:meth:`refine`) on this mesh use up to ``n``
        threads, 1 to :data:`MAX_THREADS` (1, the default, runs on the
        calling thread only). The arrays are the same for every ``n``. Any
        other integer raises :class:`LeppError` and the setting stays; a
        non-integer raises ``TypeError``. :meth:`copy` keeps the setting.
        ``mesh.num_threads = n`` does the same."""
        if isinstance(n, (bool, np.bool_)):
            raise TypeError(f"the thread count must be an integer, not {type(n).__name__}")
        self._m.set_num_threads(operator.index(n))

    @property
    def num_threads(self) -> int:
        """The threads :meth:`refine` may use (1 by default); settable, as
        :meth:`set_num_threads`."""
        return self._m.num_threads()

    @num_threads.setter
    def num_threads(self, n: int) -> None:
        self.set_num_threads(n)

    def refine(
        self,
        *,
        max_seconds: Optional[float] = None,
        max_triangles: Optional[int] = None,
        max_vertices: Optional[int] = None,
        progress: Optional[Callable[[Progress], Any]] = None,
        progress_interval: int = 0,
    ) -> RefineStats:
        """Refines the marked triangles by Lepp-Bisection (without the GIL).

        The result does not depend on the order of the marks. A limit
        (``max_seconds``: seconds >= 0, infinity or ``None`` for none;
        ``max_triangles``, ``max_vertices``, or ``progress``
        returning ``False``) stops between two bisections: the mesh is
        conforming and the marks not reached stay pending; ``stats.stop``
        says why. Afterwards :attr:`triangle_parents`, :attr:`vertex_parents`
        and :meth:`interpolate` refer to the mesh before this call."""
        d = self._m.refine(
            max_seconds,
            _count(max_triangles, "max_triangles"),
            _count(max_vertices, "max_vertices"),
            _progress_adapter(progress),
            _count(progress_interval, "progress_interval") or 0,
        )
        return RefineStats(**d)

    # ---- coarsening

    def mark_coarsen(self, indices: Any) -> None:
        """Marks triangles for the next :meth:`coarsen`: an integer array of
        triangle indices or a boolean mask of shape ``(num_triangles,)``, as
        for :meth:`mark`. A bad index or a mask of another length raises
        :class:`LeppError`; nothing is marked then."""
        mask = _bool_mask(indices)
        if mask is not None:
            _check_mask_length(mask, self.num_triangles)
            self._m.mark_coarsen(np.flatnonzero(mask).astype(np.int64))
        else:
            self._m.mark_coarsen(_int_vector(indices, "indices"))

    def mark_coarsen_where(self, predicate: Callable[[np.ndarray], Any], *, on: str = "centroids") -> int:
        """As :meth:`mark_where`, for coarsening. Returns how many triangles
        the mask selects."""
        arg = self.centroids if on == "centroids" else self.corners if on == "corners" else None
        if arg is None:
            raise LeppError(f'on={on!r}: expected "centroids" or "corners"')
        mask = np.asarray(predicate(arg))
        if mask.dtype != np.bool_ or mask.shape != (self.num_triangles,):
            raise LeppError(
                f"mark_coarsen_where: the predicate must return a bool mask of shape ({self.num_triangles},), "
                f"got dtype {mask.dtype} and shape {mask.shape}"
            )
        self._m.mark_coarsen(np.flatnonzero(mask).astype(np.int64))
        return int(mask.sum())

    def mark_coarsen_all(self) -> None:
        self._m.mark_coarsen_all()

    def clear_coarsen_marks(self) -> None:
        self._m.clear_coarsen_marks()

    def coarsen(
        self,
        *,
        max_seconds: Optional[float] = None,
        progress: Optional[Callable[[Progress], Any]] = None,
        progress_interval: int = 0,
    ) -> CoarsenStats:
        """Conforming coarsening (without the GIL): every vertex refinement
        inserted whose triangles are all marked and are still the children
        born with it is removed, as many levels as the marks allow. The
        result depends only on the mesh and the set of marks; refining then
        coarsening everything gives back the earlier arrays exactly. Input
        vertices (and those of quality refinement) are never removed. A limit
        (``max_seconds``, or ``progress`` returning ``False``) stops between
        two merges: the mesh is conforming and the marks not used stay
        pending, so the next call goes on; ``stats.stop`` says why.
        Afterwards :attr:`vertex_origins`, :attr:`triangle_targets` and
        :meth:`restrict` refer to the mesh before this call."""
        d = self._m.coarsen(max_seconds, _progress_adapter(progress), _count(progress_interval, "progress_interval") or 0)
        return CoarsenStats(**d)

    @property
    def vertex_origins(self) -> np.ndarray:
        """For each vertex, its index in the mesh before the last coarsen
        call, int32 (n,): P1 data by injection."""
        return self._m.vertex_origins()

    @property
    def triangle_targets(self) -> np.ndarray:
        """For each triangle of the mesh before the last coarsen call, the
        triangle that now contains it, int32 (m_prev,): cell data."""
        return self._m.triangle_targets()

    def restrict(self, values: Any) -> np.ndarray:
        """P1 restriction over the last coarsen call: ``values`` per vertex of
        the previous mesh, (n_prev,) or (n_prev, k); returns them for the
        current vertices."""
        v = np.asarray(values, dtype=np.float64)
        if v.ndim == 1:
            return self._m.restrict(v.reshape(-1, 1))[:, 0]
        if v.ndim != 2:
            raise LeppError(f"values: expected shape (n,) or (n, k), got {v.shape}")
        return self._m.restrict(np.ascontiguousarray(v))

    def refine_quality(
        self,
        min_angle: Optional[float] = 20.0,
        max_area: Optional[float] = None,
        *,
        strategy: str = "improved",
        constrained_first: bool = True,
        max_new_vertices: Optional[int] = None,
        min_edge_fraction: Optional[float] = 0.125,
        max_seconds: Optional[float] = None,
        max_triangles: Optional[int] = None,
        max_vertices: Optional[int] = None,
        progress: Optional[Callable[[Progress], Any]] = None,
        progress_interval: int = 0,
    ) -> QualityStats:
        """Quality refinement by Lepp-Delaunay (without the GIL) until no
        angle is below ``min_angle`` degrees (in [0, 60); None: no angle
        criterion) and no triangle is larger than ``max_area`` (None: none;
        region bounds from :meth:`from_pslg` apply too). ``strategy``:
        ``"improved"``, ``"original"`` or ``"centroid"``. Budget arguments as
        for :meth:`refine`. Parents are not recorded by this call."""
        d = self._m.refine_quality(
            None if min_angle is None else float(min_angle),
            None if max_area is None else float(max_area),
            strategy,
            bool(constrained_first),
            _count(max_new_vertices, "max_new_vertices"),
            None if min_edge_fraction is None else float(min_edge_fraction),
            max_seconds,
            _count(max_triangles, "max_triangles"),
            _count(max_vertices, "max_vertices"),
            _progress_adapter(progress),
            _count(progress_interval, "progress_interval") or 0,
        )
        return QualityStats(**d)

    # ---- the last refine call

    @property
    def previous_num_vertices(self) -> int:
        """Vertices of the mesh before the last refine call."""
        return self._m.previous_num_vertices()

    @property
    def previous_num_triangles(self) -> int:
        """Triangles of the mesh before the last refine call."""
        return self._m.previous_num_triangles()

    @property
    def triangle_parents(self) -> np.ndarray:
        """For each triangle, the triangle of the mesh before the last refine
        call that contains it (itself for an old index), int32 (m,)."""
        return self._m.triangle_parents()

    @property
    def vertex_parents(self) -> np.ndarray:
        """For each vertex, the endpoints of the edge it was born on in the
        last refine call (``[v, v]`` for older vertices), int32 (n, 2). Both
        are smaller than ``v``."""
        return self._m.vertex_parents()

    def interpolate(self, values: Any) -> np.ndarray:
        """P1 transfer: ``values`` per vertex of the mesh before the last
        refine call, shape (n_prev,) or (n_prev, k) for k components; returns
        the same for every current vertex (a new vertex gets the mean of its
        two vertex parents, in index order: exact for linear fields)."""
        v = np.asarray(values, dtype=np.float64)
        if v.ndim == 1:
            return self._m.interpolate(v.reshape(-1, 1))[:, 0]
        if v.ndim != 2:
            raise LeppError(f"values: expected shape (n,) or (n, k), got {v.shape}")
        return self._m.interpolate(v)

    # ---- quality, checks, files

    def quality(self) -> Dict[str, np.ndarray]:
        """The eight ``vtkMeshQuality`` measures of each triangle, float64 (m,)
        arrays by name: ``min_angle``, ``max_angle`` (degrees),
        ``aspect_ratio``, ``radius_ratio``, ``edge_ratio``, ``shape``,
        ``scaled_jacobian``, ``area``."""
        return self._m.quality()

    # Per-triangle arrays are properties, as ``corners`` and ``centroids``
    # (one convention); the methods below them are the older spelling, kept
    # working (the Python API only grows) and returning the same arrays.

    @property
    def triangle_areas(self) -> np.ndarray:
        """Area of each triangle, float64 (m,)."""
        return self.quality()["area"]

    @property
    def triangle_min_angles(self) -> np.ndarray:
        """Smallest angle of each triangle, degrees, float64 (m,)."""
        return self.quality()["min_angle"]

    @property
    def triangle_max_angles(self) -> np.ndarray:
        """Largest angle of each triangle, degrees, float64 (m,)."""
        return self.quality()["max_angle"]

    @property
    def triangle_aspect_ratios(self) -> np.ndarray:
        """``vtkMeshQuality`` aspect ratio of each triangle, float64 (m,)."""
        return self.quality()["aspect_ratio"]

    @property
    def triangle_radius_ratios(self) -> np.ndarray:
        """``vtkMeshQuality`` radius ratio of each triangle, float64 (m,)."""
        return self.quality()["radius_ratio"]

    @property
    def triangle_edge_ratios(self) -> np.ndarray:
        """``vtkMeshQuality`` edge ratio of each triangle, float64 (m,)."""
        return self.quality()["edge_ratio"]

    def min_angles(self) -> np.ndarray:
        """Smallest angle of each triangle, degrees: the older spelling of
        the property :attr:`triangle_min_angles`, kept working."""
        return self.triangle_min_angles

    def max_angles(self) -> np.ndarray:
        """Largest angle of each triangle, degrees: the older spelling of
        :attr:`triangle_max_angles`, kept working."""
        return self.triangle_max_angles

    def areas(self) -> np.ndarray:
        """Area of each triangle: the older spelling of the property
        :attr:`triangle_areas`, kept working."""
        return self.triangle_areas

    def aspect_ratios(self) -> np.ndarray:
        """The older spelling of :attr:`triangle_aspect_ratios`, kept working."""
        return self.triangle_aspect_ratios

    def radius_ratios(self) -> np.ndarray:
        """The older spelling of :attr:`triangle_radius_ratios`, kept working."""
        return self.triangle_radius_ratios

    def edge_ratios(self) -> np.ndarray:
        """The older spelling of :attr:`triangle_edge_ratios`, kept working."""
        return self.triangle_edge_ratios

    def verify(self) -> None:
        """Checks every invariant (orientation, neighbours, markers, ...);
        raises :class:`LeppError` on the first violation."""
        self._m.verify()

    def write(self, path: Any, msh_version: str = "4.1") -> list:
        """Writes the mesh in the format the extension names: ``.vtk``,
        ``.vtu``, ``.msh`` (gmsh 4.1, or 2.2 with ``msh_version="2.2"``, for
        older codes), ``.mesh`` (MFEM mesh v1.0: regions as element
        attributes, edge markers as boundary attributes, 0 written as 1),
        ``.node`` (with ``.ele``) or ``.svg``. Returns the files written."""
        return self._m.write(str(path), msh_version)

    # ---- interop

    @classmethod
    def from_meshio(
        cls,
        m: Any,
        *,
        triangle_marker_key: Optional[str] = None,
        edge_marker_key: Optional[str] = None,
    ) -> "Mesh":
        """A mesh from a ``meshio.Mesh``: its triangle cells (z must be 0),
        triangle markers from the cell data ``triangle_marker_key`` (default:
        the first of ``"region"``, ``"gmsh:physical"``, ``"medit:ref"``
        present) and edge markers from its line cells with the cell data
        ``edge_marker_key`` (default: the first of ``"edge_marker"``,
        ``"gmsh:physical"``, ``"medit:ref"``). Other cell types are ignored."""
        pts = np.asarray(m.points, dtype=np.float64)
        if pts.ndim == 2 and pts.shape[1] == 3:
            if pts.size and np.any(pts[:, 2] != 0):
                k = int(np.argmax(pts[:, 2] != 0))
                raise LeppError(f"point {k}: z = {pts[k, 2]} is not 0 (lepp meshes are planar)")
            pts = pts[:, :2]
        tri_key = triangle_marker_key or _first_key(m, ("region", "gmsh:physical", "medit:ref"))
        line_key = edge_marker_key or _first_key(m, ("edge_marker", "gmsh:physical", "medit:ref"))
        tris, tri_marks, lines, line_marks = [], [], [], []
        for k, block in enumerate(m.cells):
            data = np.asarray(block.data)
            if block.type == "triangle":
                tris.append(data)
                if tri_key is not None:
                    tri_marks.append(np.asarray(m.cell_data[tri_key][k]).reshape(-1))
            elif block.type == "line" and line_key is not None:
                lines.append(data)
                line_marks.append(np.asarray(m.cell_data[line_key][k]).reshape(-1))
        if not tris:
            raise LeppError("the meshio mesh has no triangle cells")
        mesh = cls(pts, np.concatenate(tris))
        if tri_key is not None:
            mesh.triangle_markers = np.concatenate(tri_marks).astype(np.int64)
        if lines:
            mesh.set_boundary_markers(np.concatenate(lines), np.concatenate(line_marks).astype(np.int64))
        return mesh

    def to_meshio(self) -> Any:
        """A ``meshio.Mesh``: points (n, 3) with z = 0 (VTK's points are 3-D:
        meshio writes ``.vtu`` without a warning), a ``triangle`` block with
        cell data ``region`` (triangle markers), and a ``line`` block of
        every boundary edge and every marked interior edge with cell data
        ``edge_marker`` (0 on the triangles; 0 region on the lines).
        :meth:`from_meshio` reads it back (z = 0 is dropped). Needs meshio
        (``ImportError`` from this call only)."""
        import meshio

        edges, marks = self.edge_list()
        tris = self.triangles
        pts = self.points
        return meshio.Mesh(
            np.hstack([pts, np.zeros((len(pts), 1))]),
            [("triangle", tris), ("line", edges)],
            cell_data={
                "region": [self.triangle_markers, np.zeros(len(edges), np.int32)],
                "edge_marker": [np.zeros(len(tris), np.int32), marks],
            },
        )

    @classmethod
    def from_skfem(cls, mesh: Any, names: Optional[Dict[int, str]] = None) -> "Mesh":
        """A mesh from a scikit-fem ``MeshTri`` (``mesh.p`` (2, n), ``mesh.t``
        (3, m)): the inverse of :func:`to_skfem`. Element ``i`` becomes lepp
        triangle ``i``. Each boundary (a set of facets) becomes an edge
        marker and each subdomain (a set of elements) a triangle marker: the
        marker ``k`` with ``names[k]`` equal to its name, else the integer
        its name spells (``"3"``, as :func:`to_skfem` names them). A name
        that is neither, or a facet or element in two of them, raises
        :class:`LeppError`. Needs no scikit-fem import (any object with
        ``p`` and ``t`` will do)."""
        try:
            p, t = mesh.p, mesh.t
        except AttributeError:
            raise TypeError(
                f"from_skfem: expected a scikit-fem MeshTri (with p (2, n) and t (3, m)), got {type(mesh).__name__}"
            ) from None
        p, t = np.asarray(p), np.asarray(t)
        if p.ndim != 2 or p.shape[0] != 2:
            raise LeppError(f"from_skfem: mesh.p: expected shape (2, n), got {p.shape} (a 2-D MeshTri)")
        if t.ndim != 2 or t.shape[0] != 3:
            raise LeppError(f"from_skfem: mesh.t: expected shape (3, m), got {t.shape} (triangles)")
        out = cls(p.T, t.T)
        facets, marks, regions = _skfem_markers(mesh, names, out.num_triangles, ("edge", "triangle"))
        if facets is not None:
            out.set_boundary_markers(facets, marks)
        if regions is not None:
            out.triangle_markers = regions
        return out

    def to_skfem(self, names: Optional[Dict[int, str]] = None) -> Any:
        """``lepp.to_skfem(self, names)``: a scikit-fem ``MeshTri`` with the
        markers as boundaries and subdomains (:meth:`from_skfem` reads it
        back). Needs scikit-fem (``ImportError`` from this call only)."""
        return to_skfem(self, names)

    def edge_list(self) -> Tuple[np.ndarray, np.ndarray]:
        """Every boundary edge (domain on the left) and every interior edge
        with a nonzero marker (once, lower vertex first): ``(edges, markers)``,
        int32 (e, 2) and (e,)."""
        b_edges, b_marks = self.boundary_edges()
        t, mk, nb = self.triangles, self.edge_markers, self.neighbors
        rows, cols = np.nonzero((mk != 0) & (nb >= 0))
        a = t[rows, (cols + 1) % 3]
        b = t[rows, (cols + 2) % 3]
        keep = a < b  # each interior edge from one side
        inner = np.stack([a[keep], b[keep]], axis=1).astype(np.int32)
        return (
            np.concatenate([b_edges, inner.reshape(-1, 2)]),
            np.concatenate([b_marks, mk[rows, cols][keep].astype(np.int32)]),
        )


# ------------------------------------------------------ tetrahedral meshes


@dataclasses.dataclass(frozen=True)
class TetRefineStats:
    """What one :meth:`TetMesh.refine` call did (the Rust ``TetRefineStats``)."""

    targets: int
    """Distinct marked tetrahedra at the start of the call."""
    processed: int
    """Targets still unbisected when their turn came (the others were
    bisected on an earlier target's path)."""
    bisections: int
    """Tetrahedra bisected (= new tetrahedra)."""
    new_vertices: int
    """Vertices inserted (one per terminal edge)."""
    max_path_length: int
    """Longest propagating path seen (tetrahedra on it, the target included;
    0 when no target's path went beyond the target itself)."""
    stop: str
    """Why the call ended: ``"finished"``, ``"size_limit"``, ``"time_limit"``,
    ``"cancelled"``, ``"index_limit"`` or ``"precision"``."""
    seconds: float
    """Time of the refinement itself, measured in Rust (without the binding)."""

    @property
    def complete(self) -> bool:
        """The call ran to the end (``stop == "finished"``)."""
        return self.stop == "finished"


@dataclasses.dataclass(frozen=True)
class TetProgress:
    """What a progress callback of :meth:`TetMesh.refine` is told."""

    targets: int
    processed: int
    vertices: int
    tetrahedra: int
    elapsed: float
    """Seconds since the call started."""


# Corners of face i (opposite corner i), counter-clockwise seen from outside
# a positive tetrahedron (the core's FACE_CORNERS).
_FACE_CORNERS = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])


def _find_rows(table: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """For each row of ``rows`` (k, 3), the index of the equal row of
    ``table`` (f, 3), rows of both sorted and ``table``'s distinct; -1 where
    none is equal."""
    both = np.concatenate([table, rows]).astype(np.int64)
    order = np.lexsort(both.T[::-1])
    s = both[order]
    new = np.ones(len(s), bool)
    new[1:] = np.any(s[1:] != s[:-1], axis=1)
    first = np.maximum.accumulate(np.where(new, np.arange(len(s)), 0))
    owner = order[first]  # a stable sort puts the table's row first in its group
    found = np.empty(len(both), np.int64)
    found[order] = owner
    out = found[len(table):]
    return np.where(out < len(table), out, -1)


class TetMesh:
    """A conforming tetrahedral mesh, refined by Lepp-Bisection (Rivara's
    longest-edge bisection in 3-D).

    ``TetMesh(points, tetrahedra, *, regions=None, face_markers=None)`` builds
    one from vertex coordinates (n, 3) and tetrahedra (m, 4) of vertex indices
    (0-based, any integer dtype). Negatively oriented tetrahedra are stored
    with corners 2 and 3 swapped and listed in :attr:`reoriented`. Every
    index, repeated vertex, zero volume, non-finite coordinate, face and
    duplicate fault raises :class:`LeppError` naming the culprit; nothing is
    built then. Face ``i`` of a tetrahedron is the one opposite corner ``i``
    (``neighbors[:, i]`` and ``face_markers[:, i]`` belong to it).
    """

    __slots__ = ("_m",)

    def __init__(self, points: Any, tetrahedra: Any, *, regions: Any = None, face_markers: Any = None) -> None:
        """A mesh from vertex coordinates and tetrahedra.

        ``points``: (n, 3) coordinates (any real dtype). ``tetrahedra``: (m,
        4) vertex indices, 0-based, any integer dtype; indices that look
        1-based get a hint to subtract 1 in the error. ``regions`` (m,): the
        region id of each tetrahedron; ``face_markers`` (m, 4): the marker of
        face ``i`` of each tetrahedron (opposite corner ``i``), 0 = none.
        A (3, n) or (4, m) array is refused with a message that says
        transpose."""
        pts = _float_rows(points, 3, "points")
        tets = _int_rows(tetrahedra, 4, "tetrahedra")
        try:
            raw = _lepp.RawTetMesh(pts, tets)
        except LeppError as e:
            raise _one_based_hint(e, tets, len(pts), "tetrahedra") from None
        if regions is not None:
            raw.set_regions(_int_vector(regions, "regions"))
        if face_markers is not None:
            raw.set_face_markers(_int_rows(face_markers, 4, "face_markers"))
        self._m = raw

    @classmethod
    def _wrap(cls, raw: Any) -> "TetMesh":
        mesh = cls.__new__(cls)
        mesh._m = raw
        return mesh

    def copy(self) -> "TetMesh":
        """An independent copy (marks, parent records and :attr:`reoriented`
        included)."""
        return TetMesh._wrap(self._m.copy())

    __copy__ = copy

    def __deepcopy__(self, memo: Dict[int, Any]) -> "TetMesh":
        return self.copy()

    def __repr__(self) -> str:
        return f"<lepp.TetMesh: {self.num_vertices} vertices, {self.num_tetrahedra} tetrahedra>"

    # ---- arrays

    @property
    def num_vertices(self) -> int:
        return self._m.num_vertices()

    @property
    def num_tetrahedra(self) -> int:
        return self._m.num_tetrahedra()

    @property
    def points(self) -> np.ndarray:
        """Vertex coordinates, float64 (n, 3)."""
        return self._m.points()

    @property
    def tetrahedra(self) -> np.ndarray:
        """Corners of each tetrahedron, positively oriented
        (``det[b - a, c - a, d - a] > 0``), int32 (m, 4)."""
        return self._m.tetrahedra()

    @property
    def neighbors(self) -> np.ndarray:
        """Neighbour ``i`` of each tetrahedron lies across the face opposite
        corner ``i``; -1 on the boundary. int32 (m, 4)."""
        return self._m.neighbors()

    @property
    def reoriented(self) -> np.ndarray:
        """The input tetrahedra that were given negatively oriented (stored
        with corners 2 and 3 swapped), int32, increasing."""
        return self._m.reoriented()

    @property
    def regions(self) -> np.ndarray:
        """Region id of each tetrahedron, int32 (m,); 0 unless set. Settable;
        both children of a bisection keep it."""
        return self._m.regions()

    @regions.setter
    def regions(self, regions: Any) -> None:
        self._m.set_regions(_int_vector(regions, "regions"))

    @property
    def face_markers(self) -> np.ndarray:
        """Marker of face ``i`` (opposite corner ``i``) of each tetrahedron,
        int32 (m, 4); 0 = none. Settable with an (m, 4) array (the two sides
        of an interior face must agree, or one may be 0). The pieces of a
        split face keep its marker; the new faces inside get 0."""
        return self._m.face_markers()

    @face_markers.setter
    def face_markers(self, markers: Any) -> None:
        self._m.set_face_markers(_int_rows(markers, 4, "face_markers"))

    def set_face_markers_by_vertices(self, faces: Any, markers: Any) -> None:
        """Sets the marker of each face given by its three vertices (k, 3),
        in any order, on both of its sides (interior faces too). ``markers``
        is (k,) or one integer for all. A triple that is not a face raises
        :class:`LeppError` naming its entry; nothing changes then."""
        f = _int_rows(faces, 3, "faces")
        m = np.asarray(markers)
        if m.ndim == 0:
            m = np.full(f.shape[0], int(m), dtype=np.int64)
        self._m.set_face_markers_by_vertices(f, _int_vector(m, "markers"))

    @property
    def corners(self) -> np.ndarray:
        """Corner coordinates of each tetrahedron, float64 (m, 4, 3)."""
        return self.points[self.tetrahedra]

    @property
    def centroids(self) -> np.ndarray:
        """Centroid of each tetrahedron, float64 (m, 3)."""
        return self.corners.mean(axis=1)

    @property
    def volumes(self) -> np.ndarray:
        """Volume of each tetrahedron (> 0), float64 (m,)."""
        p = self.corners
        d = p[:, 1:] - p[:, :1]
        return np.einsum("ij,ij->i", d[:, 0], np.cross(d[:, 1], d[:, 2])) / 6.0

    def min_dihedral_angles(self) -> np.ndarray:
        """Smallest dihedral angle of each tetrahedron, degrees, float64
        (m,): the core's measure (accurate for slivers; see
        ``lepp::tet_quality``)."""
        return np.asarray(self._m.min_dihedral_angles())

    def write(self, path: Any) -> List[str]:
        """Writes the mesh, the format by the extension: ``.vtu``, ``.vtk``
        (with cell data ``region``, ``parent``, ``min_dihedral``), ``.msh``
        (gmsh 4.1) or ``.node`` (TetGen's ``.node``/``.ele``/``.face``).
        Returns the files written."""
        return list(self._m.write(str(path)))

    def boundary_faces(self) -> Tuple[np.ndarray, np.ndarray]:
        """Every boundary face once: ``(faces, markers)``, int32 (b, 3) and
        (b,), in tetrahedron order, each counter-clockwise seen from outside
        the domain."""
        t, nb = self.tetrahedra, self.neighbors
        rows, cols = np.nonzero(nb < 0)
        faces = t[rows[:, None], _FACE_CORNERS[cols]]
        return faces.reshape(-1, 3).astype(np.int32), self.face_markers[rows, cols].astype(np.int32)

    def face_list(self) -> Tuple[np.ndarray, np.ndarray]:
        """Every boundary face (outward) and every interior face with a
        nonzero marker (once, from its tetrahedron of lower index):
        ``(faces, markers)``, int32 (f, 3) and (f,)."""
        b_faces, b_marks = self.boundary_faces()
        t, mk, nb = self.tetrahedra, self.face_markers, self.neighbors
        rows, cols = np.nonzero((mk != 0) & (nb > np.arange(len(t))[:, None]))
        inner = t[rows[:, None], _FACE_CORNERS[cols]].reshape(-1, 3).astype(np.int32)
        return np.concatenate([b_faces, inner]), np.concatenate([b_marks, mk[rows, cols].astype(np.int32)])

    # ---- marking and refinement

    def mark(self, indices: Any) -> None:
        """Marks tetrahedra for the next :meth:`refine`: ``indices`` is an
        integer array of tetrahedron indices (duplicates are fine) or a
        boolean mask with one entry per tetrahedron. A negative or too large
        index raises :class:`LeppError` naming its entry and value, a mask of
        another length :class:`LeppError` naming both lengths; nothing is
        marked then."""
        mask = _bool_mask(indices)
        if mask is not None:
            self._m.mark_mask(mask)
        else:
            self._m.mark(_int_vector(indices, "indices"))

    def mark_where(self, predicate: Callable[[np.ndarray], Any], *, on: str = "centroids") -> int:
        """Marks the tetrahedra where the vectorised ``predicate`` is true.

        ``predicate`` is called once, with the centroids (m, 3)
        (``on="centroids"``) or the corner coordinates (m, 4, 3)
        (``on="corners"``), and returns a bool mask (m,). Returns how many
        tetrahedra the mask selects."""
        if on == "centroids":
            arg = self.centroids
        elif on == "corners":
            arg = self.corners
        else:
            raise LeppError(f'on={on!r}: expected "centroids" or "corners"')
        mask = np.asarray(predicate(arg))
        if mask.dtype != np.bool_:
            raise TypeError(f"mark_where: the predicate must return a bool mask, got dtype {mask.dtype}")
        if mask.shape != (self.num_tetrahedra,):
            raise LeppError(
                f"mark_where: the predicate returned shape {mask.shape}, expected ({self.num_tetrahedra},)"
            )
        self._m.mark_mask(np.ascontiguousarray(mask))
        return int(mask.sum())

    def mark_all(self) -> None:
        """Marks every tetrahedron (one round of uniform refinement)."""
        self._m.mark_all()

    def clear_marks(self) -> None:
        """Drops the pending marks."""
        self._m.clear_marks()

    def mark_volume_above(self, max_volume: float) -> None:
        """Marks the tetrahedra whose volume exceeds ``max_volume`` (NaN
        raises :class:`LeppError`)."""
        self._m.mark_volume_above(float(max_volume))

    def mark_min_dihedral_below(self, degrees: float) -> None:
        """Marks the tetrahedra whose smallest dihedral angle is below
        ``degrees`` (NaN raises :class:`LeppError`)."""
        self._m.mark_min_dihedral_below(float(degrees))

    def quality(self) -> Dict[str, Any]:
        """Quality over the tetrahedra with VTK's ``vtkMeshQuality``
        definitions: ``{"min_dihedral": (min, max, mean), "max_dihedral":
        ..., "radius_ratio", "aspect_ratio", "edge_ratio",
        "scaled_jacobian", "volume", "total_volume": float}`` (dihedral
        angles in degrees, the true ones)."""
        rows, total = self._m.quality()
        out: Dict[str, Any] = {name: tuple(v) for name, v in rows}
        out["total_volume"] = total
        return out

    def mark_near(self, point: Any, radius: float) -> None:
        """Marks the tetrahedra within ``radius`` (>= 0) of ``point`` (3,);
        touching counts, so radius 0 marks those containing the point."""
        p = np.asarray(point, dtype=np.float64).reshape(-1)
        if p.shape != (3,):
            raise LeppError(f"point: expected 3 coordinates, got shape {np.shape(point)}")
        self._m.mark_near([float(x) for x in p], float(radius))

    @property
    def marked(self) -> np.ndarray:
        """The pending marks, int32, in the order first marked."""
        return self._m.marked()

    def refine(
        self,
        *,
        max_seconds: Optional[float] = None,
        max_tetrahedra: Optional[int] = None,
        max_vertices: Optional[int] = None,
        progress: Optional[Callable[[TetProgress], Any]] = None,
        progress_interval: int = 0,
    ) -> TetRefineStats:
        """Refines the marked tetrahedra by Lepp-Bisection (without the GIL):
        terminal edges on each target's longest-edge path are bisected, with
        every tetrahedron around them, until the target is bisected.

        The result is the smallest conforming longest-edge refinement in
        which every marked tetrahedron is bisected, whatever the order of
        the marks or the numbering. A limit (``max_seconds``: seconds >= 0,
        infinity or ``None`` for none; ``max_tetrahedra``, ``max_vertices``,
        or ``progress`` returning ``False``) stops between two terminal
        edges: the mesh is conforming and the marks not reached stay
        pending; ``stats.stop`` says why. ``progress`` gets a
        :class:`TetProgress` every ``progress_interval`` bisected edges.
        Afterwards :attr:`tetrahedron_parents`, :attr:`vertex_parents` and
        :meth:`interpolate` refer to the mesh before this call."""
        if progress is None:
            cb = None
        elif not callable(progress):
            raise TypeError("progress: expected a callable or None")
        else:
            cb = lambda d: progress(TetProgress(**d))  # noqa: E731
        d = self._m.refine(
            max_seconds,
            _count(max_tetrahedra, "max_tetrahedra"),
            _count(max_vertices, "max_vertices"),
            cb,
            _count(progress_interval, "progress_interval") or 0,
        )
        return TetRefineStats(**d)

    # ---- the last refine call

    @property
    def previous_num_vertices(self) -> int:
        """Vertices of the mesh before the last refine call."""
        return self._m.previous_num_vertices()

    @property
    def previous_num_tetrahedra(self) -> int:
        """Tetrahedra of the mesh before the last refine call."""
        return self._m.previous_num_tetrahedra()

    @property
    def tetrahedron_parents(self) -> np.ndarray:
        """For each tetrahedron, the tetrahedron of the mesh before the last
        refine call that contains it (itself for an old index), int32 (m,)."""
        return self._m.tetrahedron_parents()

    @property
    def vertex_parents(self) -> np.ndarray:
        """For each vertex, the endpoints of the edge it was born on in the
        last refine call (``[v, v]`` for older vertices), int32 (n, 2). Both
        are smaller than ``v``."""
        return self._m.vertex_parents()

    def interpolate(self, values: Any) -> np.ndarray:
        """P1 transfer: ``values`` per vertex of the mesh before the last
        refine call, shape (n_prev,) or (n_prev, k) for k components; returns
        the same for every current vertex (a new vertex gets the mean of its
        two vertex parents, in index order: exact for linear fields)."""
        v = np.asarray(values, dtype=np.float64)
        if v.ndim == 1:
            return self._m.interpolate(v.reshape(-1, 1))[:, 0]
        if v.ndim != 2:
            raise LeppError(f"values: expected shape (n,) or (n, k), got {v.shape}")
        return self._m.interpolate(v)

    # ---- inspection and checks

    def lepp(self, t: int) -> np.ndarray:
        """The propagating path from tetrahedron ``t``: tetrahedra whose
        longest edges grow, up to one whose longest edge is terminal, int32."""
        return self._m.lepp(operator.index(t))

    @property
    def longest_edges(self) -> np.ndarray:
        """The longest edge of each tetrahedron (lepp's total order on edges:
        length, then coordinates), as vertex pairs, int32 (m, 2)."""
        return self._m.longest_edges()

    def verify(self) -> None:
        """Checks every invariant (orientation, neighbours, faces, markers,
        ...); raises :class:`LeppError` on the first violation."""
        self._m.verify()

    # ---- interop

    @classmethod
    def from_meshio(
        cls,
        m: Any,
        *,
        region_key: Optional[str] = None,
        face_marker_key: Optional[str] = None,
    ) -> "TetMesh":
        """A mesh from a ``meshio.Mesh``: its ``tetra`` cells, regions from the
        cell data ``region_key`` (default: the first of ``"region"``,
        ``"gmsh:physical"``, ``"medit:ref"`` present) and face markers from
        its ``triangle`` cells with the cell data ``face_marker_key``
        (default: the first of ``"face_marker"``, ``"gmsh:physical"``,
        ``"medit:ref"``); a triangle that is no face raises
        :class:`LeppError`. Other cell types are ignored."""
        pts = np.asarray(m.points, dtype=np.float64)
        tet_key = region_key or _first_key(m, ("region", "gmsh:physical", "medit:ref"))
        tri_key = face_marker_key or _first_key(m, ("face_marker", "gmsh:physical", "medit:ref"))
        tets, tet_marks, tris, tri_marks = [], [], [], []
        for k, block in enumerate(m.cells):
            data = np.asarray(block.data)
            if block.type == "tetra":
                tets.append(data)
                if tet_key is not None:
                    tet_marks.append(np.asarray(m.cell_data[tet_key][k]).reshape(-1))
            elif block.type == "triangle" and tri_key is not None:
                tris.append(data)
                tri_marks.append(np.asarray(m.cell_data[tri_key][k]).reshape(-1))
        if not tets:
            raise LeppError("the meshio mesh has no tetra cells")
        mesh = cls(pts, np.concatenate(tets))
        if tet_key is not None:
            mesh.regions = np.concatenate(tet_marks).astype(np.int64)
        if tris:
            mesh.set_face_markers_by_vertices(np.concatenate(tris), np.concatenate(tri_marks).astype(np.int64))
        return mesh

    def to_meshio(self) -> Any:
        """A ``meshio.Mesh``: points (n, 3), a ``tetra`` block with cell data
        ``region``, and a ``triangle`` block of every boundary face
        (outward) and every marked interior face with cell data
        ``face_marker`` (0 on the tetrahedra; 0 region on the triangles).
        :meth:`from_meshio` reads it back. Needs meshio (``ImportError``
        from this call only)."""
        import meshio

        faces, marks = self.face_list()
        tets = self.tetrahedra
        return meshio.Mesh(
            self.points,
            [("tetra", tets), ("triangle", faces)],
            cell_data={
                "region": [self.regions, np.zeros(len(faces), np.int32)],
                "face_marker": [np.zeros(len(tets), np.int32), marks],
            },
        )

    @classmethod
    def from_skfem(cls, mesh: Any, names: Optional[Dict[int, str]] = None) -> "TetMesh":
        """A mesh from a scikit-fem ``MeshTet`` (``mesh.p`` (3, n), ``mesh.t``
        (4, m)): the inverse of :meth:`to_skfem`. Element ``i`` becomes lepp
        tetrahedron ``i``. Each boundary (a set of facets) becomes a face
        marker and each subdomain (a set of elements) a region: the marker
        ``k`` with ``names[k]`` equal to its name, else the integer its name
        spells. A name that is neither, or a facet or element in two of
        them, raises :class:`LeppError`. Needs no scikit-fem import."""
        try:
            p, t = mesh.p, mesh.t
        except AttributeError:
            raise TypeError(
                f"from_skfem: expected a scikit-fem MeshTet (with p (3, n) and t (4, m)), got {type(mesh).__name__}"
            ) from None
        p, t = np.asarray(p), np.asarray(t)
        if p.ndim != 2 or p.shape[0] != 3:
            raise LeppError(f"from_skfem: mesh.p: expected shape (3, n), got {p.shape} (a 3-D MeshTet)")
        if t.ndim != 2 or t.shape[0] != 4:
            raise LeppError(f"from_skfem: mesh.t: expected shape (4, m), got {t.shape} (tetrahedra)")
        out = cls(p.T, t.T)
        facets, marks, regions = _skfem_markers(mesh, names, out.num_tetrahedra, ("face", "tetrahedron"))
        if facets is not None:
            out.set_face_markers_by_vertices(facets, marks)
        if regions is not None:
            out.regions = regions
        return out

    def to_skfem(self, names: Optional[Dict[int, str]] = None) -> Any:
        """A scikit-fem ``MeshTet`` (element ``i`` is lepp tetrahedron ``i``,
        corners as stored) with each nonzero face marker ``k`` as a boundary
        (named ``names[k]``, or ``str(k)``) of the facets that carry it and
        each nonzero region ``r`` as a subdomain (``names[r]`` or
        ``str(r)``). :meth:`from_skfem` reads it back. Needs scikit-fem
        (``ImportError`` from this call only)."""
        import skfem

        names = names or {}
        m = skfem.MeshTet(
            np.ascontiguousarray(self.points.T), np.ascontiguousarray(self.tetrahedra.T, dtype=np.int64)
        )
        faces, marks = self.face_list()
        keep = marks != 0
        boundaries = {}
        if np.any(keep):
            pos = _find_rows(np.sort(np.asarray(m.facets).T, axis=1), np.sort(faces[keep], axis=1))
            for k in np.unique(marks[keep]):
                boundaries[names.get(int(k), str(int(k)))] = np.sort(pos[marks[keep] == k])
        subdomains = {}
        regions = self.regions
        for r in np.unique(regions):
            if r != 0:
                subdomains[names.get(int(r), str(int(r)))] = np.nonzero(regions == r)[0]
        if boundaries:
            m = m.with_boundaries(boundaries)
        if subdomains:
            m = m.with_subdomains(subdomains)
        return m


def _first_key(m: Any, keys: Sequence[str]) -> Optional[str]:
    for key in keys:
        if key in getattr(m, "cell_data", {}):
            return key
    return None



def _skfem_markers(mesh: Any, names: Optional[Dict[int, str]], num_cells: int, what: Tuple[str, str]) -> Tuple[Any, Any, Any]:
    """The markers of a scikit-fem mesh, for ``from_skfem`` of either kind:
    ``(facets, markers, regions)``, the facets (as vertex rows) of its
    boundaries with their markers and the region of each cell, ``None``
    where it has none. A boundary or subdomain is marker ``k`` when
    ``names[k]`` is its name, else the integer its name spells; a name that
    is neither, or a facet or cell in two of them, raises
    :class:`LeppError`. ``what`` names a facet and a cell in messages."""
    by_name = {v: k for k, v in (names or {}).items()}

    def marker(kind: str, name: Any) -> int:
        if name in by_name:
            return int(by_name[name])
        try:
            return int(str(name))
        except ValueError:
            raise LeppError(
                f"from_skfem: {kind} {name!r} has no marker: name it in names={{k: {name!r}}} "
                f"or call it by an integer"
            ) from None

    facets_out = marks_out = regions = None
    boundaries = getattr(mesh, "boundaries", None) or {}
    if boundaries:
        facets = np.asarray(mesh.facets)
        owner = np.full(facets.shape[1], -1, np.int64)
        owner_name: Dict[int, Any] = {}
        rows, marks = [], []
        for name, idx in boundaries.items():
            idx = np.asarray(idx, dtype=np.int64).reshape(-1)
            k = marker("boundary", name)
            clash = idx[(owner[idx] >= 0) & (owner[idx] != k)]
            if clash.size:
                raise LeppError(
                    f"from_skfem: facet {int(clash[0])} is in boundary {owner_name[int(owner[clash[0]])]!r} "
                    f"and in boundary {name!r}: {'an' if what[0][0] in 'aeiou' else 'a'} {what[0]} has one marker"
                )
            owner[idx] = k
            owner_name[k] = name
            rows.append(facets[:, idx].T)
            marks.append(np.full(len(idx), k, np.int64))
        facets_out, marks_out = np.concatenate(rows), np.concatenate(marks)
    subdomains = getattr(mesh, "subdomains", None) or {}
    if subdomains:
        regions = np.zeros(num_cells, np.int64)
        region_name: Dict[int, Any] = {}
        for name, idx in subdomains.items():
            idx = np.asarray(idx, dtype=np.int64).reshape(-1)
            k = marker("subdomain", name)
            clash = idx[(regions[idx] != 0) & (regions[idx] != k)]
            if clash.size:
                raise LeppError(
                    f"from_skfem: element {int(clash[0])} is in subdomain "
                    f"{region_name[int(regions[clash[0]])]!r} and in subdomain {name!r}: a {what[1]} has one marker"
                )
            regions[idx] = k
            region_name[k] = name
    return facets_out, marks_out, regions

def read(path: Any) -> Union[Mesh, "TetMesh"]:
    """Reads a mesh: ``.vtk``, ``.vtu``, ``.msh`` (gmsh 2.x or 4.1 ASCII),
    ``.mesh`` (MFEM mesh v1.0 triangles, attributes as markers),
    ``.node``/``.ele`` (a Triangle pair, by either name or the stem) or
    ``.poly`` (a PSLG, returned as its constrained Delaunay triangulation).
    A file of tetrahedra (VTK cells of type 10, gmsh elements of type 4, a
    TetGen ``.node`` of dimension 3 with its ``.ele`` and ``.face``) comes
    back as a :class:`TetMesh`. Malformed files raise :class:`LeppError`
    with the file and line."""
    if _lepp.holds_tetrahedra(str(path)):
        return TetMesh._wrap(_lepp.RawTetMesh.read(str(path)))
    return Mesh._wrap(_lepp.RawMesh.read(str(path)))


def to_skfem(mesh: Mesh, names: Optional[Dict[int, str]] = None) -> Any:
    """A scikit-fem ``MeshTri`` of ``mesh`` with its boundaries and subdomains.

    Each nonzero edge marker ``k`` becomes a boundary (named ``names[k]``, or
    ``str(k)``) holding the facets that carry it, and each nonzero triangle
    marker ``r`` a subdomain (``names[r]`` or ``str(r)``, by element index).
    Elements keep lepp's triangle order, so element ``i`` of the result is
    lepp triangle ``i`` (mark skfem's elements with :meth:`Mesh.mark`)."""
    import skfem

    names = names or {}
    m = skfem.MeshTri(np.ascontiguousarray(mesh.points.T), np.ascontiguousarray(mesh.triangles.T, dtype=np.int64))
    edges, marks = mesh.edge_list()
    facets = m.facets  # (2, nf), each column sorted
    n = np.int64(m.p.shape[1])
    keys = facets[0].astype(np.int64) * n + facets[1]
    order = np.argsort(keys)
    lo, hi = np.minimum(edges[:, 0], edges[:, 1]), np.maximum(edges[:, 0], edges[:, 1])
    want = lo.astype(np.int64) * n + hi
    pos = order[np.searchsorted(keys, want, sorter=order)]
    boundaries = {}
    for k in np.unique(marks):
        if k != 0:
            boundaries[names.get(int(k), str(int(k)))] = np.sort(pos[marks == k])
    subdomains = {}
    regions = mesh.triangle_markers
    for r in np.unique(regions):
        if r != 0:
            subdomains[names.get(int(r), str(int(r)))] = np.nonzero(regions == r)[0]
    if boundaries:
        m = m.with_boundaries(boundaries)
    if subdomains:
        m = m.with_subdomains(subdomains)
    return m
