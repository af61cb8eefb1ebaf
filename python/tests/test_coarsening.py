"""Coarsening from Python: refine then coarsen everything gives back the
earlier arrays exactly; a front-like local adapt keeps the mesh conforming;
the maps move P1 and cell data; bad marks raise with the culprit."""

import numpy as np
import pytest

import lepp

from test_properties import check_conforming


def random_mesh(seed):
    rng = np.random.default_rng(seed)
    pts = np.vstack([[[0, 0], [1, 0], [1, 1], [0, 1]], rng.random((40, 2))])
    return lepp.Mesh.from_pslg(pts)


@pytest.mark.parametrize("seed", range(4))
def test_refine_then_coarsen_all_is_the_identity(seed):
    m = random_mesh(seed)
    before = (m.points.copy(), m.triangles.copy(), m.neighbors.copy())
    rng = np.random.default_rng(seed)
    for _ in range(3):
        m.mark(rng.choice(m.num_triangles, size=max(1, m.num_triangles // 4), replace=False))
        m.refine()
    assert m.num_triangles > len(before[1])
    m.mark_coarsen_all()
    s = m.coarsen()
    assert s.complete and s.vertices_removed > 0 and s.triangles_after == len(before[1])
    assert np.array_equal(m.points, before[0])
    assert np.array_equal(m.triangles, before[1])
    assert np.array_equal(m.neighbors, before[2])
    check_conforming(m)


def test_local_coarsening_conforms_and_moves_data():
    m = random_mesh(7)
    for _ in range(3):
        m.mark_where(lambda c: np.hypot(c[:, 0] - 0.3, c[:, 1] - 0.3) < 0.3)
        m.refine()
    n_prev, m_prev = m.num_vertices, m.num_triangles
    p_prev = m.points.copy()
    u_prev = 2 * p_prev[:, 0] - p_prev[:, 1] + 1
    cells = np.arange(m_prev, dtype=np.float64)
    marked = m.mark_coarsen_where(lambda c: c[:, 0] < 0.4)
    s = m.coarsen()
    assert marked > 0 and 0 < s.vertices_removed and s.triangles_after < m_prev
    check_conforming(m)
    origins = m.vertex_origins
    assert origins.shape == (m.num_vertices,) and origins.max() < n_prev
    assert np.array_equal(m.points, p_prev[origins])
    u = m.restrict(np.column_stack([u_prev, 3 * u_prev]))
    assert np.allclose(u[:, 0], 2 * m.points[:, 0] - m.points[:, 1] + 1, atol=1e-14)
    assert np.allclose(u[:, 1], 3 * u[:, 0])
    targets = m.triangle_targets
    assert targets.shape == (m_prev,) and targets.min() >= 0 and targets.max() < m.num_triangles
    assert len(np.unique(targets)) == m.num_triangles
    del cells


def test_bad_coarsening_marks_raise_with_the_culprit():
    m = random_mesh(1)
    with pytest.raises(lepp.LeppError, match="entry 1.*-1"):
        m.mark_coarsen([0, -1])
    with pytest.raises(lepp.LeppError, match=str(m.num_triangles)):
        m.mark_coarsen([m.num_triangles])
    with pytest.raises(TypeError):
        m.mark_coarsen([0.5])
    with pytest.raises(lepp.LeppError):
        m.restrict(np.zeros(m.num_vertices + 1))
    s = m.coarsen()  # nothing marked, nothing refined: a no-op
    assert s.vertices_removed == 0 and s.complete
