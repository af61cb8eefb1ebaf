"""The essentials of the Rust property tests, from Python: conformity,
parents, exact P1 transfer, order independence, markers through refinement."""

import numpy as np
import pytest

import lepp


def random_mesh(n, seed):
    rng = np.random.default_rng(seed)
    return lepp.Mesh.from_pslg(rng.random((n, 2)))


def signed_areas(points, triangles):
    a, b, c = (points[triangles[:, k]] for k in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def check_conforming(mesh):
    """Each interior edge in exactly two triangles, in opposite directions,
    boundary edges in one; neighbours agree with the edges; all CCW."""
    p, t, nb = mesh.points, mesh.triangles, mesh.neighbors
    assert (signed_areas(p, t) > 0).all()
    m = len(t)
    a = t[:, [1, 2, 0]].reshape(-1)  # edge i runs from corner i+1 to i+2
    b = t[:, [2, 0, 1]].reshape(-1)
    lo, hi = np.minimum(a, b).astype(np.int64), np.maximum(a, b).astype(np.int64)
    key = lo * len(p) + hi
    _, counts = np.unique(key, return_counts=True)
    assert counts.max() <= 2
    directed = set(zip(a.tolist(), b.tolist()))
    assert len(directed) == 3 * m, "no directed edge twice"
    n = nb.reshape(-1)
    tri = np.repeat(np.arange(m), 3)
    interior = n >= 0
    # Across an interior edge (a, b) the neighbour has the edge (b, a).
    for k in np.nonzero(interior)[0][:: max(1, interior.sum() // 2000)]:
        u = n[k]
        assert (b[k], a[k]) in directed
        assert tri[k] in nb[u]
    # An edge without a neighbour is used once; one with a neighbour twice.
    count_of = dict(zip(*np.unique(key, return_counts=True)))
    assert all(count_of[kk] == (2 if i else 1) for kk, i in zip(key.tolist(), interior.tolist()))
    mesh.verify()


@pytest.mark.parametrize("seed", range(6))
def test_refinement_conforms_and_parents_contain_children(seed):
    rng = np.random.default_rng(100 + seed)
    mesh = random_mesh(80 + 40 * seed, seed)
    for _ in range(3):
        before_p, before_t = mesh.points, mesh.triangles
        old_area = signed_areas(before_p, before_t)
        k = max(1, int(mesh.num_triangles * rng.uniform(0.05, 0.8)))
        mesh.mark(rng.choice(mesh.num_triangles, size=k, replace=False))
        stats = mesh.refine()
        assert stats.complete and stats.targets == k
        assert stats.bisections == mesh.num_triangles - len(before_t)
        check_conforming(mesh)
        parents = mesh.triangle_parents
        assert parents.shape == (mesh.num_triangles,) and parents.dtype == np.int32
        assert (parents[: len(before_t)] == np.arange(len(before_t))).all()
        # Children's areas sum to their parent's.
        sums = np.bincount(parents, weights=signed_areas(mesh.points, mesh.triangles), minlength=len(before_t))
        assert np.allclose(sums, old_area, rtol=1e-12, atol=1e-15)
        # Every child's corners lie in its parent (barycentric >= -eps).
        corners = mesh.corners
        par = before_p[before_t[parents]]
        for j in range(3):
            q = corners[:, j]
            for e in range(3):
                a, b = par[:, (e + 1) % 3], par[:, (e + 2) % 3]
                o = (b[:, 0] - a[:, 0]) * (q[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (q[:, 0] - a[:, 0])
                assert (o >= -1e-14).all()
        vp = mesh.vertex_parents
        old_n = len(before_p)
        assert (vp[:old_n] == np.arange(old_n)[:, None]).all()
        assert (vp[old_n:] < np.arange(old_n, mesh.num_vertices)[:, None]).all()
        mid = 0.5 * (mesh.points[vp[old_n:, 0]] + mesh.points[vp[old_n:, 1]])
        assert np.array_equal(mid, mesh.points[old_n:])


@pytest.mark.parametrize("seed", range(4))
def test_p1_transfer_is_exact_for_linear_fields(seed):
    rng = np.random.default_rng(seed)
    mesh = random_mesh(150, seed)

    def field(p):
        x, y = p[:, 0], p[:, 1]
        return np.stack([3 * x - 2 * y + 0.25, -x + 7 * y, np.full_like(x, 2.0)], axis=1)

    u = field(mesh.points)
    for _ in range(3):
        mesh.mark(rng.choice(mesh.num_triangles, size=mesh.num_triangles // 3, replace=False))
        mesh.refine()
        u = mesh.interpolate(u)
        assert u.shape == (mesh.num_vertices, 3)
        np.testing.assert_allclose(u, field(mesh.points), rtol=0, atol=1e-13)
    # One component as a 1-D array, Fortran-ordered input.
    u1 = field(mesh.points)[:, 0]
    mesh.mark_all()
    mesh.refine()
    np.testing.assert_allclose(mesh.interpolate(u1), field(mesh.points)[:, 0], atol=1e-13)
    two = np.asfortranarray(field(mesh.points[: mesh.previous_num_vertices])[:, :2])
    np.testing.assert_allclose(mesh.interpolate(two), field(mesh.points)[:, :2], atol=1e-13)


@pytest.mark.parametrize("seed", range(4))
def test_result_does_not_depend_on_the_order_of_the_marks(seed):
    rng = np.random.default_rng(seed)
    base = random_mesh(300, seed)
    marks = rng.choice(base.num_triangles, size=base.num_triangles // 2, replace=False)
    a, b = base.copy(), base.copy()
    a.mark(marks)
    shuffled = rng.permutation(np.concatenate([marks, marks[:5]])).astype(np.uint16)
    b.mark(shuffled)
    a.refine(), b.refine()
    for name in ("points", "triangles", "neighbors", "edge_markers", "triangle_parents", "vertex_parents"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    # mark_where with the same set gives the same mesh too.
    c = base.copy()
    chosen = np.zeros(base.num_triangles, bool)
    chosen[marks] = True
    assert c.mark_where(lambda centroids: chosen.copy()) == len(marks)
    c.refine()
    assert np.array_equal(a.triangles, c.triangles)


def test_markers_by_vertex_pair_survive_refinement():
    mesh = lepp.Mesh.from_pslg(
        [[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1], [1, 2], [2, 3], [3, 0]], segment_markers=[0, 0, 0, 0]
    )
    edges, marks = mesh.boundary_edges()
    assert (marks == 0).all()
    p = mesh.points
    side = lambda a, b: np.select(  # noqa: E731
        [
            (p[a, 1] == 0) & (p[b, 1] == 0),
            (p[a, 0] == 1) & (p[b, 0] == 1),
            (p[a, 1] == 1) & (p[b, 1] == 1),
        ],
        [1, 2, 3],
        4,
    )
    mesh.set_boundary_markers(edges[:, ::-1], side(edges[:, 0], edges[:, 1]))  # either order
    for _ in range(3):
        mesh.mark_where(lambda c: c[:, 0] + c[:, 1] < 0.8)
        mesh.refine()
    mesh.verify()
    edges, marks = mesh.boundary_edges()
    p = mesh.points
    assert np.array_equal(marks, side(edges[:, 0], edges[:, 1]))
    # Counter-clockwise: the centre is on the left of every boundary edge.
    a, b = p[edges[:, 0]], p[edges[:, 1]]
    assert ((b[:, 0] - a[:, 0]) * (0.5 - a[:, 1]) - (b[:, 1] - a[:, 1]) * (0.5 - a[:, 0]) > 0).all()
    assert np.isclose(np.hypot(*(b - a).T).sum(), 4.0)


def test_budget_progress_cancels_and_errors_are_reraised():
    mesh = random_mesh(2000, 1)
    for _ in range(3):
        mesh.mark_all()
        mesh.refine()
    calls = []

    def stop_soon(p):
        calls.append(p)
        return len(calls) < 3

    mesh.mark_all()
    stats = mesh.refine(progress=stop_soon, progress_interval=100)
    assert stats.stop == "cancelled" and not stats.complete and len(calls) == 3
    assert isinstance(calls[0], lepp.Progress) and calls[-1].triangles > calls[0].triangles
    mesh.verify()
    assert len(mesh.marked) > 0, "the marks not reached stay pending"

    def boom(p):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        mesh.refine(progress=boom, progress_interval=10)
    mesh.verify()
    n = mesh.num_triangles
    mesh.mark_all()
    stats = mesh.refine(max_triangles=n + 500)
    assert stats.stop == "size_limit" and mesh.num_triangles <= n + 500
    q = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1]])
    seen = []
    stats = q.refine_quality(30, 1e-5, progress=lambda p: seen.append(p) or len(seen) < 2, progress_interval=50)
    assert stats.stop == "cancelled" and len(seen) == 2
    q.verify()


def test_refine_and_meshing_release_the_gil():
    import threading
    import time

    big = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1]])
    done = []

    def work():
        t0 = time.perf_counter()
        big.refine_quality(25, 2e-6)
        done.append(time.perf_counter() - t0)

    ticks = 0
    th = threading.Thread(target=work)
    th.start()
    while th.is_alive():
        ticks += 1
        time.sleep(0.001)
    th.join()
    assert big.num_triangles > 100_000
    # Holding the GIL for the whole call would leave the loop a tick or two.
    assert ticks > 20, (ticks, done)


def test_quality_arrays():
    mesh = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1]])
    mesh.refine_quality(min_angle=30, max_area=0.01)
    q = mesh.quality()
    assert set(q) == {
        "min_angle", "max_angle", "aspect_ratio", "radius_ratio",
        "edge_ratio", "shape", "scaled_jacobian", "area",
    }
    assert all(v.shape == (mesh.num_triangles,) for v in q.values())
    assert mesh.min_angles().min() >= 30 and mesh.areas().max() <= 0.01
    assert np.isclose(mesh.areas().sum(), 1.0)
    assert (mesh.min_angles() <= 60).all() and (mesh.max_angles() >= 60).all()
