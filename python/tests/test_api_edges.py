"""The Python API's edges (issue 30, item 5): one convention for per-triangle
arrays, boolean masks in mark(), 3-D points with z = 0, a hint for 1-based
triangles, scikit-fem both ways, a docstring on Mesh.__init__, and 3-D points
in to_meshio."""

import sys
import warnings

import numpy as np
import pytest

import lepp

SQ = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
TRI = np.array([[0, 1, 2], [0, 2, 3]])


def refined():
    m = lepp.Mesh.from_pslg(SQ, [[0, 1], [1, 2], [2, 3], [3, 0]], segment_markers=[1, 2, 3, 4])
    m.refine_quality(30, 0.02)
    return m


# ---- one convention: per-triangle arrays are properties, the old methods stay


def test_per_triangle_arrays_are_properties_and_the_old_methods_still_work():
    m = refined()
    q = m.quality()
    for prop, method, key in [
        ("triangle_areas", "areas", "area"),
        ("triangle_min_angles", "min_angles", "min_angle"),
        ("triangle_max_angles", "max_angles", "max_angle"),
        ("triangle_aspect_ratios", "aspect_ratios", "aspect_ratio"),
        ("triangle_radius_ratios", "radius_ratios", "radius_ratio"),
        ("triangle_edge_ratios", "edge_ratios", "edge_ratio"),
    ]:
        assert isinstance(getattr(lepp.Mesh, prop), property), prop
        value = getattr(m, prop)
        assert isinstance(value, np.ndarray) and value.shape == (m.num_triangles,)
        np.testing.assert_array_equal(value, q[key])
        np.testing.assert_array_equal(getattr(m, method)(), value)
    for prop in ("corners", "centroids"):
        assert isinstance(getattr(lepp.Mesh, prop), property), prop
    assert np.isclose(m.triangle_areas.sum(), 1.0)


# ---- mark() with a boolean mask


def test_mark_accepts_a_boolean_mask():
    m = refined()
    mask = m.centroids[:, 0] < 0.5
    m.mark(mask)
    np.testing.assert_array_equal(np.sort(m.marked), np.flatnonzero(mask))
    m.clear_marks()
    m.mark(mask.tolist())  # a list of bools is a mask too
    np.testing.assert_array_equal(np.sort(m.marked), np.flatnonzero(mask))
    assert m.refine().complete
    m.verify()


def test_a_mask_of_the_wrong_length_names_both_lengths_and_marks_nothing():
    m = lepp.Mesh(SQ, TRI)
    for bad in (np.ones(3, bool), [True]):
        with pytest.raises(lepp.LeppError, match=r"mask: expected 2 entries, got (3|1)"):
            m.mark(bad)
        assert len(m.marked) == 0
    with pytest.raises(lepp.LeppError, match=r"mask: expected a 1-D boolean mask.*\(1, 2\)"):
        m.mark(np.ones((1, 2), bool))
    with pytest.raises(lepp.LeppError, match=r"mask: expected 2 entries, got 3"):
        m.mark_coarsen(np.ones(3, bool))


def test_mark_coarsen_accepts_a_boolean_mask():
    m = refined()
    before = (m.points.copy(), m.triangles.copy())
    m.mark_all()
    m.refine()
    m.mark_coarsen(np.ones(m.num_triangles, bool))
    m.coarsen()
    np.testing.assert_array_equal(m.points, before[0])
    np.testing.assert_array_equal(m.triangles, before[1])


# ---- (n, 3) points


def test_points_with_z_zero_are_accepted():
    pts3 = np.hstack([SQ, np.zeros((4, 1))])
    m = lepp.Mesh(pts3, TRI)
    np.testing.assert_array_equal(m.points, SQ)
    p = lepp.Mesh.from_pslg(pts3.tolist(), [[0, 1], [1, 2], [2, 3], [3, 0]])
    assert p.num_triangles == 2 and p.points.shape == (4, 2)


def test_points_with_nonzero_z_are_refused_with_a_clear_message():
    pts3 = np.hstack([SQ, np.zeros((4, 1))])
    pts3[2, 2] = 0.5
    with pytest.raises(lepp.LeppError) as info:
        lepp.Mesh(pts3, TRI)
    msg = str(info.value)
    assert "point 2: z = 0.5 is not 0" in msg and "planar" in msg and "points[:, :2]" in msg
    with pytest.raises(lepp.LeppError, match="point 2: z = 0.5 is not 0"):
        lepp.Mesh.from_pslg(pts3)
    pts3[2, 2] = np.nan
    with pytest.raises(lepp.LeppError, match="point 2: z = nan is not 0"):
        lepp.Mesh(pts3, TRI)


# ---- 1-based indices


def test_one_based_triangles_get_a_hint():
    with pytest.raises(lepp.LeppError) as info:
        lepp.Mesh(SQ, TRI + 1)
    msg = str(info.value)
    assert msg.startswith("triangle 1, corner 2: vertex index 4 out of range (mesh has 4 vertices)")
    assert "look 1-based" in msg and "subtract 1" in msg
    with pytest.raises(lepp.LeppError, match="segments look 1-based.*subtract 1"):
        lepp.Mesh.from_pslg(SQ, np.array([[0, 1], [1, 2], [2, 3], [3, 0]]) + 1)


def test_no_index_base_hint_when_a_zero_appears_or_the_index_is_further_out():
    for tri in ([[0, 1, 2], [0, 2, 4]], [[1, 2, 3], [1, 3, 5]]):
        with pytest.raises(lepp.LeppError) as info:
            lepp.Mesh(SQ, tri)
        assert "out of range" in str(info.value) and "1-based" not in str(info.value)


# ---- scikit-fem


def test_from_skfem_reads_back_to_skfem():
    skfem = pytest.importorskip("skfem")
    m = refined()
    m.triangle_markers = (m.centroids[:, 0] > 0.5).astype(int) + 1
    names = {1: "bottom", 2: "right"}
    sk = m.to_skfem(names=names)
    assert isinstance(sk, skfem.MeshTri)
    back = lepp.Mesh.from_skfem(sk, names=names)
    np.testing.assert_array_equal(back.points, m.points)
    # Element i is triangle i; MeshTri sorts each element's corners, so
    # compare the corner sets and the markers by edge.
    np.testing.assert_array_equal(np.sort(back.triangles, axis=1), np.sort(m.triangles, axis=1))
    np.testing.assert_array_equal(back.triangle_markers, m.triangle_markers)

    def by_edge(mesh):
        edges, marks = mesh.edge_list()
        return {tuple(sorted(e)): k for e, k in zip(edges.tolist(), marks.tolist())}

    assert by_edge(back) == by_edge(m) and set(by_edge(m).values()) == {1, 2, 3, 4}
    back.verify()


def test_from_skfem_plain_and_named():
    skfem = pytest.importorskip("skfem")
    sk = skfem.MeshTri().refined(2)
    m = lepp.Mesh.from_skfem(sk)
    assert m.num_triangles == sk.t.shape[1] and m.num_vertices == sk.p.shape[1]
    np.testing.assert_allclose(m.points, sk.p.T)
    np.testing.assert_array_equal(np.sort(m.triangles, axis=1), np.sort(sk.t.T, axis=1))
    left = sk.with_boundaries({"left": lambda x: np.isclose(x[0], 0.0)})
    with pytest.raises(lepp.LeppError, match=r"boundary 'left' has no marker: name it in names=\{k: 'left'\}"):
        lepp.Mesh.from_skfem(left)
    lm = lepp.Mesh.from_skfem(left, names={7: "left"})
    edges, marks = lm.boundary_edges()
    assert np.allclose(lm.points[edges[marks == 7]][..., 0], 0.0)
    assert (marks == 7).sum() == len(left.boundaries["left"])
    with pytest.raises(TypeError, match="from_skfem: expected a scikit-fem MeshTri"):
        lepp.Mesh.from_skfem(object())


def test_skfem_and_meshio_are_imported_only_when_called(monkeypatch):
    m = lepp.Mesh(SQ, TRI)
    monkeypatch.setitem(sys.modules, "skfem", None)  # import skfem raises ImportError
    monkeypatch.setitem(sys.modules, "meshio", None)
    with pytest.raises(ImportError):
        m.to_skfem()
    with pytest.raises(ImportError):
        lepp.to_skfem(m)
    with pytest.raises(ImportError):
        m.to_meshio()


# ---- help(Mesh.__init__)


def test_mesh_init_has_a_docstring():
    doc = lepp.Mesh.__init__.__doc__
    assert doc and "points" in doc and "triangles" in doc and "0-based" in doc


# ---- to_meshio writes 3-D points


def test_to_meshio_points_are_3d_and_vtu_writes_without_a_warning(tmp_path):
    meshio = pytest.importorskip("meshio")
    m = refined()
    mm = m.to_meshio()
    assert mm.points.shape == (m.num_vertices, 3) and (mm.points[:, 2] == 0).all()
    path = tmp_path / "m.vtu"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        meshio.write(path, mm)
    back = lepp.Mesh.from_meshio(meshio.read(path))
    np.testing.assert_array_equal(back.points, m.points)
    np.testing.assert_array_equal(back.triangles, m.triangles)
    np.testing.assert_array_equal(back.edge_markers, m.edge_markers)
    r = lepp.read(path)
    np.testing.assert_allclose(r.points, m.points)
    assert r.num_triangles == m.num_triangles
