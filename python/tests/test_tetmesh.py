"""lepp.TetMesh: construction faults, Lepp-Bisection of tetrahedra checked
independently in NumPy (conformity, every mark bisected, P1 transfer, order
independence), the interop round trips, and a peer check against
scikit-fem's longest-edge bisection (issue 26)."""

import copy
import itertools
import os

import numpy as np
import pytest

import lepp


# ------------------------------------------------------------ meshes


def kuhn_cube(n, jitter=0.0, seed=0):
    """The unit cube as (n+1)^3 grid points and 6 n^3 tetrahedra, six per
    cell around its main diagonal (the Kuhn / Freudenthal triangulation),
    positively oriented.
    With ``jitter`` (a fraction of the spacing) every point moves at random,
    boundary points only along the cube's faces, so that no two edges tie."""
    g = np.linspace(0.0, 1.0, n + 1)
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    points = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    idx = np.arange((n + 1) ** 3).reshape(n + 1, n + 1, n + 1)
    cells = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    tets = []
    for perm in itertools.permutations(range(3)):
        corner = cells.copy()
        row = [idx[corner[:, 0], corner[:, 1], corner[:, 2]]]
        for axis in perm:
            corner = corner.copy()
            corner[:, axis] += 1
            row.append(idx[corner[:, 0], corner[:, 1], corner[:, 2]])
        tets.append(np.stack(row, axis=1))
    tets = np.concatenate(tets)
    negative = signed_volumes(points, tets) < 0  # the odd permutations
    tets[negative] = tets[negative][:, [0, 1, 3, 2]]
    if jitter:
        rng = np.random.default_rng(seed)
        move = rng.uniform(-jitter / n, jitter / n, points.shape)
        on_face = (points == 0.0) | (points == 1.0)
        points = points + np.where(on_face, 0.0, move)
    return points, tets


def signed_volumes(points, tets):
    p = points[tets]
    d = p[:, 1:] - p[:, :1]
    return np.einsum("ij,ij->i", d[:, 0], np.cross(d[:, 1], d[:, 2])) / 6.0


FACES = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])


def check_conforming_cube(mesh):
    """Checks, without lepp: positive volumes summing to the cube's, every
    face of at most two tetrahedra, neighbours symmetric and across the
    shared face, and every face of one tetrahedron on the cube's boundary
    (a hanging vertex would leave an interior face with one side)."""
    p, t, nb = mesh.points, mesh.tetrahedra, mesh.neighbors
    vol = signed_volumes(p, t)
    assert np.all(vol > 0)
    assert vol.sum() == pytest.approx(1.0, abs=1e-12)
    keys = np.sort(t[:, FACES], axis=2).reshape(-1, 3)  # face i of tet k at row 4k + i
    uniq, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    assert counts.max() <= 2, "a face is shared by three tetrahedra"
    m = len(t)
    for k, i in zip(*np.nonzero(nb >= 0)):
        u = nb[k, i]
        assert u != k
        assert np.count_nonzero(nb[u] == k) == 1, f"neighbours {k} and {u} are not symmetric"
        j = int(np.nonzero(nb[u] == k)[0][0])
        assert np.array_equal(keys[4 * k + i], keys[4 * u + j]), f"{k} and {u} do not meet across the face"
    # A face with two tetrahedra is linked; one with one is boundary.
    owners = counts[inverse].reshape(m, 4)
    assert np.array_equal(owners == 2, nb >= 0)
    bp = p[t[:, FACES][nb < 0]]  # (b, 3, 3): the corners of every boundary face
    on_plane = np.any(np.all((bp == 0.0) | (bp == 1.0), axis=1), axis=1)
    assert np.all(on_plane), "a boundary face is not on the cube's boundary: the mesh is not conforming"


def canonical(points, tets):
    """The mesh as a set: sorted vertex coordinates and the sorted list of
    tetrahedra as sorted coordinate tuples."""
    pts = points[np.lexsort(points.T[::-1])]
    cells = sorted(tuple(sorted(map(tuple, points[row]))) for row in tets)
    return pts, cells


def rule(c):
    """The marking rule of the peer check: a slab and a ball's worth."""
    return (c[:, 0] + 0.5 * c[:, 1] < 0.45) | (np.linalg.norm(c - 0.7, axis=1) < 0.2)


# ---------------------------------------------------------- construction


UNIT = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 1.0]]


@pytest.mark.parametrize(
    "points, tets, words",
    [
        (UNIT, [[0, 1, 2, 3], [1, 2, 3, 9]], "tetrahedron 1, corner 3: vertex index 9 out of range (mesh has 5 vertices)"),
        (UNIT, [[0, 1, 2, 3], [1, 2, -1, 4]], "tetrahedron 1, corner 2: vertex index -1 out of range"),
        (UNIT, [[0, 1, 1, 3]], "tetrahedron 0 uses vertex 1 twice"),
        (UNIT + [[0.5, 0.5, 0.0]], [[0, 1, 2, 3], [0, 1, 2, 5]], "tetrahedron 1 has zero volume"),
        ([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, np.nan, 0.0], [0.0, 0.0, 1.0]], [[0, 1, 2, 3]], "vertex 2"),
        ([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, np.inf]], [[0, 1, 2, 3]], "vertex 3"),
        (UNIT, [[0, 1, 2, 3], [0, 1, 3, 2]], "tetrahedra 0 and 1 have the same four vertices"),
        (UNIT, [[0, 1, 2, 3], [0, 2, 1, 4]], "tetrahedra 0 and 1 overlap"),  # both above z = 0
    ],
)
def test_construction_faults_name_the_culprit(points, tets, words):
    with pytest.raises(lepp.LeppError) as info:
        lepp.TetMesh(points, tets)
    assert words in str(info.value), str(info.value)


def test_non_finite_message_says_what():
    with pytest.raises(lepp.LeppError) as info:
        lepp.TetMesh([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, np.nan, 0.0], [0.0, 0.0, 1.0]], [[0, 1, 2, 3]])
    msg = str(info.value)
    assert "vertex 2" in msg and "y" in msg and "nan" in msg.lower(), msg


def test_a_failed_keyword_leaves_nothing_and_failed_calls_change_nothing():
    p, t = kuhn_cube(1)
    with pytest.raises(lepp.LeppError, match="region markers: expected 6 entries, got 5"):
        lepp.TetMesh(p, t, regions=np.ones(5, int))
    m = lepp.TetMesh(p, t, regions=np.arange(6))
    before = (m.tetrahedra, m.regions, m.face_markers)
    with pytest.raises(lepp.LeppError, match="entry 2: tetrahedron index 6 out of range"):
        m.mark([0, 1, 6])
    with pytest.raises(lepp.LeppError, match="mask: expected 6 entries, got 7"):
        m.mark(np.ones(7, bool))
    with pytest.raises(lepp.LeppError, match="region markers"):
        m.regions = [1, 2]
    with pytest.raises(lepp.LeppError, match="is not a face"):
        m.set_face_markers_by_vertices([[0, 1, 2], [0, 3, 7]], 5)  # the first is a face, the second is not
    assert len(m.marked) == 0
    for a, b in zip(before, (m.tetrahedra, m.regions, m.face_markers)):
        assert np.array_equal(a, b)
    m.verify()


def test_wrong_shapes_and_dtypes():
    with pytest.raises(lepp.LeppError, match="transpose"):
        lepp.TetMesh(np.zeros((3, 5)), [[0, 1, 2, 3]])
    with pytest.raises(lepp.LeppError, match=r"expected shape \(n, 4\)"):
        lepp.TetMesh(UNIT, [[0, 1, 2]])
    with pytest.raises(TypeError):
        lepp.TetMesh(UNIT, [[0.0, 1.0, 2.0, 3.0]])


def test_one_based_tetrahedra_get_a_hint():
    with pytest.raises(lepp.LeppError, match="look 1-based"):
        lepp.TetMesh(UNIT[:4], [[1, 2, 3, 4]])


def test_reorientation_is_reported():
    p, t = kuhn_cube(2)
    flip = np.array([1, 4, 5, 30])
    given = t.copy()
    given[flip] = given[flip][:, [1, 0, 2, 3]]
    m = lepp.TetMesh(p, given)
    assert m.reoriented.tolist() == flip.tolist()
    assert m.reoriented.dtype == np.int32
    expect = given.copy()
    expect[flip] = given[flip][:, [0, 1, 3, 2]]
    assert np.array_equal(m.tetrahedra, expect)
    assert np.all(signed_volumes(m.points, m.tetrahedra) > 0)
    assert lepp.TetMesh(p, t).reoriented.size == 0


def test_arrays_and_repr():
    p, t = kuhn_cube(2)
    m = lepp.TetMesh(p, t)
    assert repr(m) == "<lepp.TetMesh: 27 vertices, 48 tetrahedra>"
    assert m.points.shape == (27, 3) and m.points.dtype == np.float64
    assert m.tetrahedra.shape == (48, 4) and m.tetrahedra.dtype == np.int32
    assert m.neighbors.shape == (48, 4) and m.neighbors.dtype == np.int32
    assert np.count_nonzero(m.neighbors < 0) == 6 * 2 * 2 * 2  # 2 triangles per boundary square
    assert m.volumes.sum() == pytest.approx(1.0)
    assert np.allclose(m.centroids, p[t].mean(axis=1))
    check_conforming_cube(m)


# ------------------------------------------------------------ refinement


@pytest.mark.parametrize("jitter", [0.0, 0.2])
def test_refine_is_conforming_and_bisects_every_mark(jitter):
    p, t = kuhn_cube(3, jitter=jitter, seed=1)
    m = lepp.TetMesh(p, t)
    for rnd in range(3):
        old = m.tetrahedra
        old_keys = {tuple(sorted(r)) for r in old}
        mask = rule(m.centroids) if rnd != 1 else np.arange(m.num_tetrahedra) % 7 == 0
        m.mark(mask)
        stats = m.refine()
        assert stats.complete and stats.stop == "finished"
        assert stats.targets == mask.sum()
        assert stats.bisections == m.num_tetrahedra - len(old)
        assert stats.new_vertices == m.num_vertices - m.previous_num_vertices
        assert stats.max_path_length >= 0
        new_keys = {tuple(sorted(r)) for r in m.tetrahedra}
        for k in np.flatnonzero(mask):
            assert tuple(sorted(old[k])) not in new_keys, f"marked tetrahedron {k} was not bisected"
        # Children lie in their parents: every new tetrahedron's centroid is inside its parent.
        parents = m.tetrahedron_parents
        assert parents.shape == (m.num_tetrahedra,)
        assert np.array_equal(parents[: len(old)], np.arange(len(old)))
        vol_by_parent = np.bincount(parents, weights=m.volumes, minlength=len(old))
        assert np.allclose(vol_by_parent, signed_volumes(m.points, old))
        unchanged = np.array([tuple(sorted(r)) in new_keys for r in old])
        assert set(np.flatnonzero(~unchanged)) >= set(np.flatnonzero(mask))
        check_conforming_cube(m)
        m.verify()


def test_vertex_parents_and_p1_interpolation_are_exact():
    p, t = kuhn_cube(3, jitter=0.2, seed=2)
    m = lepp.TetMesh(p, t)

    def f(x):
        return np.stack([1.5 * x[:, 0] - 2 * x[:, 1] + 0.25 * x[:, 2] + 3, x[:, 2] - x[:, 0]], axis=1)

    u = f(m.points)
    for _ in range(3):
        m.mark_where(lambda c: c[:, 0] < 0.4)
        m.refine()
        vp = m.vertex_parents
        n0 = m.previous_num_vertices
        assert vp.shape == (m.num_vertices, 2)
        assert np.array_equal(vp[:n0], np.repeat(np.arange(n0)[:, None], 2, axis=1))
        new = np.arange(n0, m.num_vertices)
        assert np.all(vp[new, 0] < vp[new, 1]) and np.all(vp[new, 1] < new[:, None].ravel())
        assert np.allclose(m.points[new], 0.5 * (m.points[vp[new, 0]] + m.points[vp[new, 1]]), atol=0, rtol=0)
        scalar = m.interpolate(u[:, 0])
        u = m.interpolate(u)
        assert scalar.shape == (m.num_vertices,)
        assert np.array_equal(scalar, u[:, 0])
        assert np.max(np.abs(u - f(m.points))) < 1e-12
    with pytest.raises(lepp.LeppError, match="expected"):
        m.interpolate(np.zeros(m.previous_num_vertices + 1))


def test_marks_are_order_independent():
    p, t = kuhn_cube(3, jitter=0.2, seed=3)
    base = lepp.TetMesh(p, t)
    chosen = np.flatnonzero(rule(base.centroids))
    results = []
    rng = np.random.default_rng(0)
    for k in range(4):
        m = base.copy()
        order = rng.permutation(chosen)
        if k == 3:
            order = np.concatenate([order, order[:5]])  # duplicates are fine
            m.mark(order[:10])
            m.mark(order[10:])
        else:
            m.mark(order)
        m.refine()
        results.append((m.points, m.tetrahedra, m.neighbors, m.vertex_parents, m.tetrahedron_parents))
    for other in results[1:]:
        for a, b in zip(results[0], other):
            assert np.array_equal(a, b)
    assert base.num_tetrahedra == len(t)  # copies are independent


def test_boolean_masks_equal_index_lists():
    p, t = kuhn_cube(2, jitter=0.1)
    a, b = lepp.TetMesh(p, t), lepp.TetMesh(p, t)
    mask = np.zeros(len(t), bool)
    mask[[3, 7, 8, 20]] = True
    a.mark(mask)
    b.mark(np.flatnonzero(mask).astype(np.uint16))
    assert np.array_equal(np.sort(a.marked), [3, 7, 8, 20])
    a.refine(), b.refine()
    assert np.array_equal(a.tetrahedra, b.tetrahedra) and np.array_equal(a.points, b.points)


def test_the_other_marking_calls():
    p, t = kuhn_cube(2)
    m = lepp.TetMesh(p, t)
    m.mark_all()
    assert len(m.marked) == 48
    m.clear_marks()
    assert len(m.marked) == 0
    m.mark_volume_above(1.0 / 48 - 1e-9)
    assert len(m.marked) == 48
    m.clear_marks()
    m.mark_volume_above(1.0)
    assert len(m.marked) == 0
    m.mark_near([0.0, 0.0, 0.0], 0.0)
    assert sorted(m.marked) == sorted(np.flatnonzero(np.any(m.tetrahedra == 0, axis=1)))
    with pytest.raises(lepp.LeppError, match="radius"):
        m.mark_near([0, 0, 0], -1.0)
    with pytest.raises(lepp.LeppError, match="max_volume"):
        m.mark_volume_above(float("nan"))
    with pytest.raises(lepp.LeppError, match="3 coordinates"):
        m.mark_near([0, 0], 1.0)
    m.clear_marks()
    assert m.mark_where(lambda c: c[:, 2] > 0.5) == 24
    assert m.mark_where(lambda x: np.all(x[:, :, 0] <= 0.5, axis=1), on="corners") == 24
    with pytest.raises(TypeError):
        m.mark_where(lambda c: c[:, 0])
    with pytest.raises(lepp.LeppError):
        m.mark_where(lambda c: c[:, 0] > 0, on="faces")
    stats = m.refine()
    assert stats.targets == 36


def test_uniform_rounds_double_the_count():
    p, t = kuhn_cube(2, jitter=0.2)
    m = lepp.TetMesh(p, t)
    m.mark_all()
    s = m.refine()
    # Every tetrahedron bisected at least once: at least twice as many.
    assert m.num_tetrahedra >= 2 * len(t) and s.processed <= s.targets == len(t)
    check_conforming_cube(m)


def test_budgets_stop_and_resume_to_the_same_mesh():
    p, t = kuhn_cube(3, jitter=0.2, seed=4)
    full = lepp.TetMesh(p, t)
    full.mark_all()
    full.refine()
    m = lepp.TetMesh(p, t)
    m.mark_all()
    s = m.refine(max_tetrahedra=len(t) + 40)
    assert s.stop == "size_limit" and not s.complete
    assert m.num_tetrahedra <= len(t) + 40
    check_conforming_cube(m)
    assert len(m.marked) > 0
    seen = []
    s = m.refine(max_vertices=m.num_vertices + 3)
    assert s.stop == "size_limit"
    s = m.refine(progress=lambda pr: seen.append(pr) or len(seen) < 2, progress_interval=1)
    assert s.stop == "cancelled" and len(seen) == 2
    assert isinstance(seen[0], lepp.TetProgress) and seen[0].tetrahedra > 0
    while m.marked.size:
        m.refine()
    check_conforming_cube(m)
    assert canonical(m.points, m.tetrahedra)[1] == canonical(full.points, full.tetrahedra)[1]
    with pytest.raises(lepp.LeppError, match="max_tetrahedra"):
        m.refine(max_tetrahedra=-1)
    with pytest.raises(lepp.LeppError):
        m.refine(max_seconds=-1.0)

    def boom(_):
        raise RuntimeError("from the callback")

    m.mark_all()
    with pytest.raises(RuntimeError, match="from the callback"):
        m.refine(progress=boom, progress_interval=1)
    m.verify()


def test_regions_and_face_markers_are_inherited():
    p, t = kuhn_cube(2, jitter=0.1)
    m = lepp.TetMesh(p, t, regions=np.where(p[t].mean(axis=1)[:, 0] < 0.5, 1, 2))
    bottom = np.all(m.points[m.tetrahedra[:, FACES]][..., 2] == 0.0, axis=2)  # (m, 4) faces on z = 0
    m.face_markers = np.where(bottom & (m.neighbors < 0), 7, 0)
    area_before = m.face_markers.sum()
    m.mark_all()
    m.refine()
    parents = m.tetrahedron_parents
    regions = m.regions
    first = lepp.TetMesh(p, t, regions=np.where(p[t].mean(axis=1)[:, 0] < 0.5, 1, 2)).regions
    assert np.array_equal(regions, first[parents])
    marked_faces = m.face_markers == 7
    bottom = np.all(m.points[m.tetrahedra[:, FACES]][..., 2] == 0.0, axis=2)
    assert np.array_equal(marked_faces, bottom & (m.neighbors < 0))
    assert area_before > 0
    faces, marks = m.boundary_faces()
    assert len(faces) == np.count_nonzero(m.neighbors < 0)
    assert np.count_nonzero(marks == 7) == np.count_nonzero(marked_faces)


def test_min_dihedral_angles():
    s = np.sqrt(8.0 / 9.0)
    regular = [[0, 0, 1], [s, 0, -1 / 3], [-s / 2, np.sqrt(2 / 3), -1 / 3], [-s / 2, -np.sqrt(2 / 3), -1 / 3]]
    m = lepp.TetMesh(regular, [[0, 1, 2, 3]])
    assert m.min_dihedral_angles() == pytest.approx([np.degrees(np.arccos(1 / 3))], abs=1e-12)
    corner = lepp.TetMesh(UNIT[:4], [[0, 1, 2, 3]])
    assert corner.min_dihedral_angles() == pytest.approx([np.degrees(np.arccos(1 / np.sqrt(3)))], abs=1e-12)
    # Against a plain loop: the angle at edge ab between the other two corners,
    # projected on the plane normal to ab.
    p, t = kuhn_cube(2, jitter=0.3, seed=5)
    jm = lepp.TetMesh(p, t)
    expect = []
    for row in jm.corners:
        angles = []
        for a, b in itertools.combinations(range(4), 2):
            c, d = [k for k in range(4) if k not in (a, b)]
            e = (row[b] - row[a]) / np.linalg.norm(row[b] - row[a])
            u = row[c] - row[a] - np.dot(row[c] - row[a], e) * e
            v = row[d] - row[a] - np.dot(row[d] - row[a], e) * e
            angles.append(np.degrees(np.arccos(np.dot(u, v) / np.linalg.norm(u) / np.linalg.norm(v))))
        expect.append(min(angles))
    assert np.allclose(jm.min_dihedral_angles(), expect, atol=1e-9)
    kuhn = lepp.TetMesh(*kuhn_cube(1))
    assert np.allclose(kuhn.min_dihedral_angles(), 45.0)


def test_lepp_paths_and_longest_edges():
    p, t = kuhn_cube(2, jitter=0.2, seed=6)
    m = lepp.TetMesh(p, t)
    le = m.longest_edges
    assert le.shape == (len(t), 2)
    lengths = np.linalg.norm(m.points[le[:, 0]] - m.points[le[:, 1]], axis=1)
    for k in range(len(t)):
        c = m.points[m.tetrahedra[k]]
        assert lengths[k] == pytest.approx(max(np.linalg.norm(c[i] - c[j]) for i, j in itertools.combinations(range(4), 2)))
        path = m.lepp(k)
        assert path[0] == k
        assert np.all(np.diff(lengths[path]) > 0)
    with pytest.raises(lepp.LeppError, match="tetrahedron index 48 out of range"):
        m.lepp(48)


def test_copy_is_independent():
    p, t = kuhn_cube(1)
    m = lepp.TetMesh(p, t)
    m.mark([0])
    c, d = copy.copy(m), copy.deepcopy(m)
    m.refine()
    assert c.num_tetrahedra == d.num_tetrahedra == 6 and list(c.marked) == [0]
    c.refine()
    assert np.array_equal(c.tetrahedra, m.tetrahedra)


# ---------------------------------------------------------------- interop


def test_meshio_round_trip(tmp_path):
    meshio = pytest.importorskip("meshio")
    p, t = kuhn_cube(2, jitter=0.2)
    m = lepp.TetMesh(p, t, regions=np.arange(len(t)) % 3)
    faces, _ = m.boundary_faces()
    m.set_face_markers_by_vertices(faces[:5], [1, 2, 3, 4, 5])
    k, i = np.argwhere(m.neighbors >= 0)[0]
    m.set_face_markers_by_vertices([m.tetrahedra[k, FACES[i]]], 9)  # an internal surface
    assert np.count_nonzero(m.face_markers == 9) == 2  # both sides
    m.mark([0, 9])
    m.refine()
    out = m.to_meshio()
    assert [b.type for b in out.cells] == ["tetra", "triangle"]
    for back in [lepp.TetMesh.from_meshio(out), None]:
        if back is None:
            path = tmp_path / "m.vtu"
            meshio.write(path, out)
            back = lepp.TetMesh.from_meshio(meshio.read(path))
        assert np.array_equal(back.points, m.points)
        assert np.array_equal(back.tetrahedra, m.tetrahedra)
        assert np.array_equal(back.regions, m.regions)
        assert np.array_equal(back.face_markers, m.face_markers)
        back.verify()
    with pytest.raises(lepp.LeppError, match="no tetra cells"):
        lepp.TetMesh.from_meshio(meshio.Mesh(p, [("triangle", np.array([[0, 1, 2]]))]))


def test_skfem_round_trip():
    skfem = pytest.importorskip("skfem")
    p, t = kuhn_cube(2, jitter=0.2)
    m = lepp.TetMesh(p, t, regions=(np.arange(len(t)) % 2) * 4)
    faces, _ = m.boundary_faces()
    m.set_face_markers_by_vertices(faces[:6], [1, 1, 1, 2, 2, 3])
    k, i = np.argwhere(m.neighbors >= 0)[0]
    m.set_face_markers_by_vertices([m.tetrahedra[k, FACES[i]]], 3)  # an internal face in boundary "3"
    sk = m.to_skfem(names={1: "left"})
    assert isinstance(sk, skfem.MeshTet)
    assert np.array_equal(sk.t.T, m.tetrahedra) and np.array_equal(sk.p.T, m.points)
    assert set(sk.boundaries) == {"left", "2", "3"} and len(sk.boundaries["left"]) == 3
    assert len(sk.boundaries["3"]) == 2
    assert set(sk.subdomains) == {"4"} and len(sk.subdomains["4"]) == len(t) // 2
    back = lepp.TetMesh.from_skfem(sk, names={1: "left"})
    assert np.array_equal(back.tetrahedra, m.tetrahedra)
    assert np.array_equal(back.face_markers, m.face_markers)
    assert np.array_equal(back.regions, m.regions)
    with pytest.raises(lepp.LeppError, match="'left' has no marker"):
        lepp.TetMesh.from_skfem(sk)
    plain = lepp.TetMesh.from_skfem(skfem.MeshTet().refined(2))
    plain.verify()
    assert plain.num_tetrahedra == skfem.MeshTet().refined(2).t.shape[1]
    with pytest.raises(lepp.LeppError, match=r"mesh.p: expected shape \(3, n\)"):
        lepp.TetMesh.from_skfem(skfem.MeshTri())


@pytest.mark.parametrize("n, seed, rounds", [(3, 11, 1), (4, 12, 2), (3, 13, 3)])
def test_same_refinement_as_scikit_fem(n, seed, rounds):
    """Peer check: on a jittered Kuhn cube (no two edge lengths tie), with
    the same tetrahedra marked, lepp's Lepp-Bisection and scikit-fem's
    longest-edge bisection (MeshTet.refined(marked)) both give the unique
    smallest conforming longest-edge refinement that bisects the marks: the
    same number of tetrahedra, the same vertices and the same tetrahedra."""
    skfem = pytest.importorskip("skfem")
    pytest.importorskip("scipy")
    p, t = kuhn_cube(n, jitter=0.25, seed=seed)
    m = lepp.TetMesh(p, t)
    sk = skfem.MeshTet(np.ascontiguousarray(p.T), np.ascontiguousarray(t.T))
    for _ in range(rounds):
        # The same cells in both meshes, picked by their centroids.
        sk_marked = np.flatnonzero(rule(sk.p[:, sk.t].mean(axis=1).T))
        lepp_marked = np.flatnonzero(rule(m.centroids))
        assert len(sk_marked) == len(lepp_marked) > 0
        m.mark(lepp_marked)
        m.refine()
        sk = sk.refined(sk_marked)
        assert m.num_tetrahedra == sk.t.shape[1], (m.num_tetrahedra, sk.t.shape[1])
        assert m.num_vertices == sk.p.shape[1]
        ours, theirs = canonical(m.points, m.tetrahedra), canonical(sk.p.T, sk.t.T)
        assert np.array_equal(ours[0], theirs[0])
        assert ours[1] == theirs[1]
        check_conforming_cube(m)


def test_write_and_read_back_every_format(tmp_path):
    """A refined mesh with regions written as .vtu, .vtk, .msh and TetGen's
    files comes back from lepp.read as a TetMesh with the same arrays; a
    triangle file still comes back as a Mesh."""
    m = lepp.TetMesh(*kuhn_cube(2))
    m.regions = np.arange(m.num_tetrahedra, dtype=np.int32) % 3 + 1
    m.mark([0, 5, 17])
    m.refine()
    assert np.all(m.min_dihedral_angles() > 0)
    for ext in ["vtu", "vtk", "msh", "node"]:
        files = m.write(tmp_path / f"m.{ext}")
        assert files and all(os.path.exists(f) for f in files)
        back = lepp.read(tmp_path / f"m.{ext}")
        assert isinstance(back, lepp.TetMesh), ext
        np.testing.assert_array_equal(back.points, m.points)
        np.testing.assert_array_equal(back.tetrahedra, m.tetrahedra)
        np.testing.assert_array_equal(back.regions, m.regions)
    tri = lepp.Mesh([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]])
    tri.write(tmp_path / "t.vtu")
    assert isinstance(lepp.read(tmp_path / "t.vtu"), lepp.Mesh)
    with pytest.raises(lepp.LeppError):
        m.write(tmp_path / "m.stl")


def test_quality_and_marks_by_quality():
    """Kuhn tetrahedra: every smallest dihedral angle 45 degrees, so marks
    below 44 take none and below 46 take all; the volume sums to 1."""
    m = lepp.TetMesh(*kuhn_cube(2))
    q = m.quality()
    assert abs(q["min_dihedral"][0] - 45) < 1e-9 and abs(q["max_dihedral"][1] - 90) < 1e-9
    assert abs(q["total_volume"] - 1) < 1e-12
    m.mark_min_dihedral_below(44)
    assert len(m.marked) == 0
    m.mark_min_dihedral_below(46)
    assert len(m.marked) == m.num_tetrahedra
    with pytest.raises(lepp.LeppError):
        m.mark_min_dihedral_below(float("nan"))
