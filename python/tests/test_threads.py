"""Lepp-Bisection of one mesh on threads (issue 16): the setting
(``Mesh.set_num_threads`` / ``Mesh.num_threads``) and the promise that every
array is the same for any thread count. The threaded path runs for refine
calls of 16,384 marks or more on at least half the mesh's triangles, so the
calls here are that large and that dense."""

import copy

import numpy as np
import pytest

import lepp


def grid(n):
    """The unit square as an n x n grid of squares, rising diagonals."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    points = np.stack([i.reshape(-1) / n, j.reshape(-1) / n], axis=1)
    a = (np.arange(n)[None, :] + (n + 1) * np.arange(n)[:, None]).reshape(-1)
    b, d = a + 1, a + n + 1
    c = d + 1
    triangles = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return lepp.Mesh(points, triangles)


def arrays(mesh):
    """Every array of the mesh; coordinates as their bits."""
    return {
        "points": mesh.points.view(np.int64),
        "triangles": mesh.triangles,
        "neighbors": mesh.neighbors,
        "edge_markers": mesh.edge_markers,
        "triangle_markers": mesh.triangle_markers,
        "constrained": mesh.constrained,
        "triangle_parents": mesh.triangle_parents,
        "vertex_parents": mesh.vertex_parents,
    }


def assert_same_arrays(a, b):
    x, y = arrays(a), arrays(b)
    for name in x:
        assert x[name].shape == y[name].shape, name
        assert np.array_equal(x[name], y[name]), name


def test_setting():
    m = grid(2)
    assert m.num_threads == 1
    m.set_num_threads(3)
    assert m.num_threads == 3
    m.num_threads = np.int32(2)
    assert m.num_threads == 2
    m.set_num_threads(lepp.MAX_THREADS)
    assert m.num_threads == lepp.MAX_THREADS == 256
    m.num_threads = 2
    assert m.copy().num_threads == 2
    assert copy.copy(m).num_threads == 2 and copy.deepcopy(m).num_threads == 2
    other = grid(2)
    assert other.num_threads == 1


@pytest.mark.parametrize("n", [0, -1, 257, 2**70, -(2**63)])
def test_bad_count_keeps_the_setting(n):
    m = grid(2)
    m.set_num_threads(2)
    before = arrays(m)
    # An int beyond 64 bits reaches the core as the nearest 64-bit one.
    shown = max(min(n, 2**63 - 1), -(2**63))
    with pytest.raises(lepp.LeppError, match=f"^the thread count must be 1 to 256, not {shown}$") as e:
        m.set_num_threads(n)
    assert isinstance(e.value, ValueError)
    with pytest.raises(lepp.LeppError, match="the thread count must be 1 to 256"):
        m.num_threads = n
    assert m.num_threads == 2
    for name, a in arrays(m).items():
        assert np.array_equal(a, before[name])


@pytest.mark.parametrize("n", [2.0, True, np.bool_(True), "2", None])
def test_count_of_the_wrong_type(n):
    m = grid(2)
    with pytest.raises(TypeError):
        m.set_num_threads(n)
    assert m.num_threads == 1


def test_two_threads_give_the_same_arrays():
    one = grid(125)
    assert one.num_triangles == 31250
    two = one.copy()
    two.num_threads = 2
    one.mark_all()
    two.mark_all()
    s1 = one.refine()
    assert one.num_triangles != two.num_triangles  # refined one, not yet the other
    s2 = two.refine()
    assert s1.targets == s2.targets == 31250
    assert (s1.bisections, s1.new_vertices) == (s2.bisections, s2.new_vertices)
    assert_same_arrays(one, two)
    # A second call on three quarters of the 62,500 triangles.
    k1 = one.mark_where(lambda c: c[:, 0] < 0.75)
    k2 = two.mark_where(lambda c: c[:, 0] < 0.75)
    assert k1 == k2 >= 20000 and k2 >= 0.6 * two.num_triangles
    one.refine()
    two.refine()
    assert_same_arrays(one, two)
    two.verify()
    assert two.num_threads == 2 and one.num_threads == 1
