"""Overhead of the Python binding over the Rust refine (issue 17).

For meshes of about 10^4 and 10^6 triangles: mark every triangle, then time
``mesh.refine()`` from Python (``time.perf_counter`` around the call) and
compare it with the refine's own time measured in Rust around
``Mesh::refine_within`` (``stats.seconds``). The difference is what the
binding costs per call: argument conversion, releasing and retaking the GIL,
building the statistics. Also times reading the arrays back (copies).

    python bench/python/overhead.py [--repeat 7]

Not run in CI (timings).
"""

import argparse
import time

import numpy as np

import lepp


def mesh_of(triangles):
    """A quality mesh of the unit square with about ``triangles`` triangles."""
    m = lepp.Mesh.from_pslg([[0, 0], [1, 0], [1, 1], [0, 1]])
    m.refine_quality(min_angle=25, max_area=1.5 / triangles)
    return m


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    print(f"lepp {lepp.__version__}, numpy {np.__version__}; median of {args.repeat} runs")
    print(f"{'triangles':>10} {'after':>10} {'python [ms]':>12} {'rust [ms]':>10} {'overhead [us]':>14} "
          f"{'overhead':>9} {'read back [ms]':>15}")
    for target in (10_000, 1_000_000):
        base = mesh_of(target)
        py, rs, back = [], [], []
        for _ in range(args.repeat):
            m = base.copy()
            m.mark_all()
            t0 = time.perf_counter()
            s = m.refine()
            t1 = time.perf_counter()
            py.append(t1 - t0)
            rs.append(s.seconds)
            t2 = time.perf_counter()
            _ = (m.points, m.triangles, m.neighbors, m.triangle_parents, m.vertex_parents)
            back.append(time.perf_counter() - t2)
        py_t, rs_t = np.median(py), np.median(rs)
        over = np.median(np.array(py) - np.array(rs))
        print(f"{base.num_triangles:10d} {m.num_triangles:10d} {py_t * 1e3:12.3f} {rs_t * 1e3:10.3f} "
              f"{over * 1e6:14.1f} {100 * over / rs_t:8.2f}% {np.median(back) * 1e3:15.2f}")


if __name__ == "__main__":
    main()
