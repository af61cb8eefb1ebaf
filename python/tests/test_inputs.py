"""Every bad input raises an exception naming the culprit; nothing crashes,
and a failed call leaves the mesh as it was. Also: accepted input forms,
files, meshio and scikit-fem."""

import numpy as np
import pytest

import lepp

SQ = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
TRI = np.array([[0, 1, 2], [0, 2, 3]])


def square():
    return lepp.Mesh(SQ, TRI)


def test_accepted_forms():
    ref = square()
    for pts, tri in [
        (SQ.tolist(), TRI.tolist()),
        (np.asfortranarray(SQ), np.asfortranarray(TRI)),
        (SQ.astype(np.float32), TRI.astype(np.int8)),
        (SQ.astype(np.int64), TRI.astype(np.uint16)),
        (SQ, TRI.astype(np.uint64)),
        (SQ[:, ::-1][:, ::-1], TRI[::-1][::-1]),  # negative strides
        (SQ, TRI[:, [0, 2, 1]]),  # clockwise is stored counter-clockwise
    ]:
        m = lepp.Mesh(pts, tri)
        assert np.array_equal(m.points, ref.points)
        assert np.array_equal(m.triangles, ref.triangles)
    assert ref.triangles.dtype == np.int32 and ref.points.dtype == np.float64
    assert np.array_equal(ref.neighbors, [[-1, 1, -1], [-1, -1, 0]])
    m = lepp.Mesh(SQ, TRI, edge_markers=[[0, 5, 1], [2, 3, 5]], triangle_markers=[7, 8])
    assert np.array_equal(m.triangle_markers, [7, 8])
    assert m.edge_markers[0, 1] == 5 and m.edge_markers[1, 2] == 5


@pytest.mark.parametrize(
    "points, triangles, exc, message",
    [
        ([[0, 0], [1, 0], [1, np.nan], [0, 1]], TRI, lepp.LeppError, "vertex 2: coordinate y is NaN"),
        ([[0, 0], [1, np.inf], [1, 1], [0, 1]], TRI, lepp.LeppError, "vertex 1: coordinate y is inf"),
        (SQ, [[0, 1, 2], [0, 2, 4]], lepp.LeppError, "triangle 1, corner 2: vertex index 4 out of range"),
        (SQ, [[0, 1, 2], [0, -1, 3]], lepp.LeppError, "triangle 1, corner 1: vertex index -1 out of range"),
        (SQ, [[0, 1, 2], [0, 2**40, 3]], lepp.LeppError, "vertex index 1099511627776 out of range"),
        (SQ, np.array([[0, 1, 2], [0, 2**64 - 1, 3]], np.uint64), lepp.LeppError, "out of range"),
        (SQ, [[0, 1, 1]], lepp.LeppError, "triangle 0 uses vertex 1 twice"),
        ([[0, 0], [1, 0], [2, 0]], [[0, 1, 2]], lepp.LeppError, "triangle 0 has zero area"),
        (SQ, [[0, 1, 2], [0, 1, 2]], lepp.LeppError, "triangles 0 and 1"),
        (SQ.T, TRI, lepp.LeppError, "points: expected shape (n, 2), got (2, 4): this looks like the transpose"),
        (SQ, TRI.T, lepp.LeppError, "triangles: expected shape (n, 3), got (3, 2): this looks like the transpose"),
        (SQ.reshape(-1), TRI, lepp.LeppError, "points: expected shape (n, 2), got (8,)"),
        (SQ, TRI.reshape(1, 2, 3), lepp.LeppError, "triangles: expected shape (n, 3), got (1, 2, 3)"),
        (SQ, TRI.astype(float), TypeError, "triangles: expected integer indices, got dtype float64"),
        (SQ, TRI.astype(bool), TypeError, "dtype bool"),
        (SQ.astype(complex), TRI, TypeError, "points: expected real numbers"),
        ([["a", "b"]] * 4, TRI, TypeError, "points: expected real numbers"),
    ],
)
def test_bad_mesh_input(points, triangles, exc, message):
    with pytest.raises(exc) as info:
        lepp.Mesh(points, triangles)
    assert message in str(info.value)


def test_lepp_error_is_a_value_error():
    assert issubclass(lepp.LeppError, ValueError)


def test_bad_marks_name_the_entry_and_mark_nothing():
    m = square()
    for bad, message in [
        ([0, 1, 2], "entry 2: triangle index 2 out of range (mesh has 2 triangles)"),
        ([1, -1], "entry 1: triangle index -1 out of range"),
        (np.array([0, 2**63], np.uint64), "entry 1"),
    ]:
        with pytest.raises(lepp.LeppError) as info:
            m.mark(bad)
        assert message in str(info.value)
        assert len(m.marked) == 0
    with pytest.raises(TypeError):
        m.mark([0.5])
    with pytest.raises(lepp.LeppError, match="1-D"):
        m.mark([[0, 1]])
    with pytest.raises(TypeError, match="bool mask"):
        m.mark_where(lambda c: c[:, 0])
    with pytest.raises(lepp.LeppError, match=r"shape \(3,\), expected \(2,\)"):
        m.mark_where(lambda c: np.ones(3, bool))
    m.mark(np.array([], np.int64))
    m.mark(np.int32(1))
    assert list(m.marked) == [1]


def test_other_bad_arguments():
    m = square()
    with pytest.raises(lepp.LeppError, match=r"entry 1: \(1, 3\) is not an edge of the mesh"):
        m.set_boundary_markers([[0, 1], [1, 3]], [1, 2])
    assert (m.edge_markers == 0).all(), "nothing changes on error"
    with pytest.raises(lepp.LeppError, match="entry 0: vertex index 9 out of range"):
        m.set_boundary_markers([[9, 1]], 1)
    with pytest.raises(lepp.LeppError, match="entry 0: vertex index -2 out of range"):
        m.set_boundary_markers([[-2, 1]], 1)
    with pytest.raises(lepp.LeppError, match="markers: expected 2 entries, got 1"):
        m.set_boundary_markers([[0, 1], [1, 2]], [1])
    with pytest.raises(lepp.LeppError, match="edge markers"):
        m.edge_markers = np.zeros((3, 3), int)
    with pytest.raises(lepp.LeppError, match="triangle 0, edge 1: marker 1 differs from marker 2"):
        m.edge_markers = [[0, 1, 0], [0, 0, 2]]
    with pytest.raises(lepp.LeppError, match="triangle markers: expected 2 entries, got 3"):
        m.triangle_markers = [1, 2, 3]
    with pytest.raises(lepp.LeppError, match="does not fit a 32-bit marker"):
        m.triangle_markers = [1, 2**40]
    m.mark_all()
    m.refine()
    with pytest.raises(lepp.LeppError, match="expected 4 rows"):
        m.interpolate(np.zeros(5))
    with pytest.raises(lepp.LeppError, match="components"):
        m.interpolate(np.zeros((4, 0)))
    with pytest.raises(lepp.LeppError, match="min_angle_deg = 60"):
        m.refine_quality(min_angle=60)
    with pytest.raises(lepp.LeppError, match="max_area = -1"):
        m.refine_quality(max_area=-1)
    with pytest.raises(lepp.LeppError, match="max_area = NaN"):
        m.refine_quality(max_area=float("nan"))
    with pytest.raises(lepp.LeppError, match='strategy "best"'):
        m.refine_quality(strategy="best")
    with pytest.raises(lepp.LeppError, match="max_seconds"):
        m.refine(max_seconds=float("nan"))
    # The core's message, as the C ABI gives it (one door).
    want = r"^parameter max_seconds = -1: expected a number of seconds >= 0 \(infinity: no limit\)$"
    with pytest.raises(lepp.LeppError, match=want):
        m.refine(max_seconds=-1)
    with pytest.raises(lepp.LeppError, match=want):
        m.coarsen(max_seconds=-1)
    with pytest.raises(lepp.LeppError, match="max_triangles = -1"):
        m.refine(max_triangles=-1)
    with pytest.raises(TypeError, match="progress"):
        m.refine(progress=3)
    m.verify()
    # Infinity is no limit, as in C.
    assert m.refine(max_seconds=float("inf")).complete


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(points=[[0, 0], [1, 0], [np.nan, 1]]), "point 2: coordinate x is NaN"),
        (dict(points=[[0, 0], [1, 0], [0, 0], [0, 1]]), "points 0 and 2 have the same coordinates"),
        (dict(points=[[0, 0], [1, 0], [1, 1]], segments=[[0, 3]]), "segment 0, end 1: point index 3 out of range"),
        (dict(points=[[0, 0], [1, 0], [1, 1]], segments=[[0, -1]]), "segment 0, end 1: point index -1 out of range"),
        (dict(points=[[0, 0], [1, 0], [1, 1]], segments=[[1, 1]]), "segment 0 has zero length"),
        (
            dict(points=[[0, 0], [1, 0], [1, 1], [0, 1]], segments=[[0, 2], [1, 3]]),
            "segments 0 and 1 cross",
        ),
        (
            dict(points=[[0, 0], [1, 0], [1, 1], [0, 1]], holes=[[np.nan, 0.5]]),
            "hole point 0: coordinate x is NaN",
        ),
        (
            dict(points=[[0, 0], [1, 0], [1, 1], [0, 1]], regions=[[0.5, np.inf, 1]]),
            "coordinate y is inf",
        ),
        (dict(points=[[0, 0], [1, 0], [2, 0]]), "nothing to triangulate"),
        (dict(points=[[0, 0], [1, 0], [1, 1]], segments=[[0, 1]], segment_markers=[1, 2]), "segment markers"),
        (dict(points=[[0, 0, 0], [1, 0, 0], [1, 1, 1]]), "points: point 2: z = 1.0 is not 0"),  # z = 0 is accepted
        (dict(points=[[0, 0], [1, 0], [1, 1]], holes=[[0, 0, 0]]), "holes: expected shape (n, 2), got (1, 3)"),
        (dict(points=[[0, 1, 1, 0], [0, 0, 1, 1]]), "this looks like the transpose"),
        (dict(points=[[0, 0], [1, 0], [1, 1]], regions=[[0.6, 0.3, 1.5]]), "region 0: id 1.5"),
    ],
)
def test_bad_pslg_input(kwargs, message):
    with pytest.raises(lepp.LeppError) as info:
        lepp.Mesh.from_pslg(**kwargs)
    assert message in str(info.value)


def test_pslg_with_holes_regions_and_quality():
    outer = [[0, 0], [4, 0], [4, 4], [0, 4]]
    inner = [[1, 1], [2, 1], [2, 2], [1, 2]]
    seg = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]]
    m = lepp.Mesh.from_pslg(
        outer + inner, seg, segment_markers=[1] * 4 + [2] * 4, holes=[[1.5, 1.5]], regions=[[3, 3, 7, 0.05]]
    )
    s = m.refine_quality(min_angle=28)
    assert s.complete and s.min_angle >= 28
    assert np.isclose(m.areas().sum(), 16 - 1)
    assert set(m.triangle_markers.tolist()) == {7}
    assert m.areas().max() <= 0.05
    _, marks = m.boundary_edges()
    assert set(marks.tolist()) == {1, 2}


def test_files_round_trip(tmp_path):
    m = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1], [1, 2], [2, 3], [3, 0]],
                            segment_markers=[1, 2, 3, 4])
    m.refine_quality(30, 0.02)
    for ext in ("vtu", "vtk", "msh", "node"):
        path = tmp_path / f"m.{ext}"
        written = m.write(path)
        assert str(path) in written
        back = lepp.read(path)
        assert back.num_triangles == m.num_triangles
        np.testing.assert_allclose(back.points, m.points)
        if ext == "msh":
            assert np.array_equal(np.sort(back.boundary_edges()[1]), np.sort(m.boundary_edges()[1]))
    m.write(tmp_path / "m.svg")
    with pytest.raises(lepp.LeppError, match="unknown output format"):
        m.write(tmp_path / "m.stl")
    with pytest.raises(OSError, match="no-such-dir"):
        m.write(tmp_path / "no-such-dir" / "m.vtk")
    with pytest.raises(OSError, match="cannot read"):
        lepp.read(tmp_path / "missing.vtu")
    bad = tmp_path / "bad.vtk"
    bad.write_text("not a vtk file\n")
    with pytest.raises(lepp.LeppError, match="bad.vtk:1"):
        lepp.read(bad)
    with pytest.raises(lepp.LeppError, match="unknown input format"):
        lepp.read(tmp_path / "m.stl")
    poly = tmp_path / "sq.poly"
    poly.write_text("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 1\n1 1 2 5\n2 2 3 5\n3 3 4 5\n4 4 1 5\n0\n")
    pm = lepp.read(poly)
    assert pm.num_triangles == 2 and set(pm.boundary_edges()[1].tolist()) == {5}


def test_mfem_and_msh22_round_trip_exactly(tmp_path):
    m = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1], [1, 2], [2, 3], [3, 0]],
                            segment_markers=[1, 2, 3, 4])
    m.refine_quality(30, 0.02)
    m.triangle_markers = np.where(m.centroids[:, 0] < 0.5, 2, 3)
    for name, kwargs in (("m.mesh", {}), ("m.msh", {"msh_version": "2.2"})):
        path = tmp_path / name
        assert m.write(path, **kwargs) == [str(path)]
        back = lepp.read(path)
        assert np.array_equal(back.points, m.points)
        assert np.array_equal(back.triangles, m.triangles)
        assert np.array_equal(back.triangle_markers, m.triangle_markers)
        assert np.array_equal(back.edge_markers, m.edge_markers)
    assert (tmp_path / "m.msh").read_text().startswith("$MeshFormat\n2.2 0 8\n")
    assert (tmp_path / "m.mesh").read_text().startswith("MFEM mesh v1.0\n")
    with pytest.raises(lepp.LeppError, match="expected"):
        m.write(tmp_path / "x.msh", msh_version="3.0")
    with pytest.raises(lepp.LeppError, match="for .msh files"):
        m.write(tmp_path / "x.vtu", msh_version="2.2")
    bad = tmp_path / "bad.mesh"
    bad.write_text("MFEM mesh v1.0\ndimension\n2\nelements\n1\n1 3 0 1 2 3\n")
    with pytest.raises(lepp.LeppError, match="bad.mesh:6: elements: geometry 3 \\(quadrilateral\\)"):
        lepp.read(bad)


def test_meshio_round_trip():
    meshio = pytest.importorskip("meshio")
    m = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0], [0.5, 1]],
                            [[0, 4], [4, 1], [1, 2], [2, 5], [5, 3], [3, 0], [4, 5]],
                            segment_markers=[1, 1, 2, 3, 3, 4, 9], regions=[[0.2, 0.5, 1], [0.8, 0.5, 2]])
    m.refine_quality(30, 0.01)
    mm = m.to_meshio()
    assert isinstance(mm, meshio.Mesh)
    back = lepp.Mesh.from_meshio(mm)
    assert np.array_equal(back.triangles, m.triangles)
    assert np.array_equal(back.edge_markers, m.edge_markers), "the interior segment's marker 9 too"
    assert np.array_equal(back.triangle_markers, m.triangle_markers)
    # gmsh-style data, 3-D points with z = 0.
    pts3 = np.hstack([SQ, np.zeros((4, 1))])
    g = meshio.Mesh(pts3, [("triangle", TRI), ("line", np.array([[0, 1]]))],
                    cell_data={"gmsh:physical": [np.array([3, 3]), np.array([8])]})
    gm = lepp.Mesh.from_meshio(g)
    assert list(gm.triangle_markers) == [3, 3] and 8 in gm.boundary_edges()[1]
    pts3[2, 2] = 1.0
    with pytest.raises(lepp.LeppError, match="point 2: z = 1.0"):
        lepp.Mesh.from_meshio(meshio.Mesh(pts3, [("triangle", TRI)]))
    bad_line = meshio.Mesh(SQ, [("triangle", TRI), ("line", np.array([[1, 3]]))],
                           cell_data={"edge_marker": [np.zeros(2), np.array([4])]})
    with pytest.raises(lepp.LeppError, match=r"\(1, 3\) is not an edge"):
        lepp.Mesh.from_meshio(bad_line)


def test_skfem_mesh_with_boundaries():
    skfem = pytest.importorskip("skfem")
    m = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1], [1, 2], [2, 3], [3, 0]],
                            segment_markers=[1, 2, 3, 4])
    m.refine_quality(30, 0.01)
    sk = lepp.to_skfem(m, names={1: "bottom", 2: "right"})
    assert isinstance(sk, skfem.MeshTri)
    assert sk.t.shape == (3, m.num_triangles)
    assert set(sk.boundaries) == {"bottom", "right", "3", "4"}
    mid = sk.p[:, sk.facets[:, sk.boundaries["bottom"]]].mean(axis=1)
    assert np.allclose(mid[1], 0.0)
    mid = sk.p[:, sk.facets[:, sk.boundaries["right"]]].mean(axis=1)
    assert np.allclose(mid[0], 1.0)
    total = sum(len(v) for v in sk.boundaries.values())
    assert total == len(sk.boundary_facets())
