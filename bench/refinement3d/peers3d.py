#!/usr/bin/env python3
"""One peer, one workload of the 3-D refinement benchmark, in a fresh process.

    python peers3d.py PEER WORKLOAD MESH.bin OUT.json [--reps R]

PEER: skfem | mfem | ngsolve | dolfinx. WORKLOAD: a_all | b_centroid10 | c_corner10.
MESH.bin: the LEPPTET1 file `lepp-bench bisection3d --write-input` writes (the same
input for every peer and lepp). Only the refine calls are timed (building the
peer's mesh and choosing the cells are not); median of R fresh runs (a fresh mesh
each). Peak memory: resident memory at its highest during the refine calls (the
counter reset through /proc/self/clear_refs just before each), minus that before
the input was loaded; first run only.

The marking rules are those of bench/src/bin/lepp-bench/bisection3d.rs, written
the same way so that the same cells are picked whatever a peer's numbering:
(b) frac(K . c) < 0.1, c the centroid with each coordinate the sum of the four
corners' sorted values, in that order, times 0.25; (c) 10 rounds of the cells
that have the corner (0, 0, 0) as a corner.
"""
import gc
import json
import os
import platform
import sys
import time

import numpy as np

K = (1414.21, 1732.05, 2236.07)
ROUNDS = 10


# ---------------------------------------------------------------- input, rules, quality
def read_input(path):
    b = np.fromfile(path, dtype=np.uint8)
    if b[:8].tobytes() != b"LEPPTET1":
        raise SystemExit(f"{path}: not a LEPPTET1 file")
    nv, nt = (int(x) for x in b[8:24].view("<u8"))
    p = b[24:24 + 24 * nv].view("<f8").reshape(nv, 3).copy()
    t = b[24 + 24 * nv:].view("<u4").reshape(nt, 4).astype(np.int64)
    return p, t


def centroid_rule(P, T):
    """Indices of the cells the (b) rule picks, in T's order."""
    c = []
    for k in range(3):
        x = np.sort(P[T, k], axis=1)
        c.append((((x[:, 0] + x[:, 1]) + x[:, 2]) + x[:, 3]) * 0.25)
    s = (c[0] * K[0] + c[1] * K[1]) + c[2] * K[2]
    return np.nonzero(s - np.floor(s) < 0.1)[0]


def corner_rule(P, T):
    """Indices of the cells with the corner (0, 0, 0) as a corner."""
    corner = np.nonzero(np.all(P == 0.0, axis=1))[0]
    return np.nonzero(np.isin(T, corner).any(axis=1))[0]


def min_dihedral(P, T, chunk=400_000):
    """Smallest dihedral angle in degrees: pi minus the angle between the
    outward normals of two faces (in chunks, to bound the memory)."""
    best = np.pi
    faces = [(1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)]
    for s in range(0, len(T), chunk):
        X = P[T[s:s + chunk]]  # (m, 4, 3)
        N = []
        for i, (a, b, c) in enumerate(faces):
            n = np.cross(X[:, b] - X[:, a], X[:, c] - X[:, a])
            sign = np.sign(np.einsum("ij,ij->i", n, X[:, a] - X[:, i]))
            n *= sign[:, None]
            N.append(n / np.linalg.norm(n, axis=1)[:, None])
        for i in range(4):
            for j in range(i + 1, 4):
                d = np.clip(np.einsum("ij,ij->i", N[i], N[j]), -1.0, 1.0)
                best = min(best, float((np.pi - np.arccos(d)).min()))
    return float(np.degrees(best))


def conforming(P, T):
    """Every face in at most two cells, those in one on the cube's boundary."""
    nv = len(P)
    if nv >= 1 << 21:
        return None  # the face key below needs 21 bits per vertex
    F = np.sort(np.concatenate([T[:, [1, 2, 3]], T[:, [0, 2, 3]], T[:, [0, 1, 3]], T[:, [0, 1, 2]]]), axis=1)
    key = (F[:, 0] << 42) | (F[:, 1] << 21) | F[:, 2]
    del F
    key.sort()
    new = np.ones(len(key), bool)
    new[1:] = key[1:] != key[:-1]
    starts = np.nonzero(new)[0]
    cnt = np.diff(np.append(starts, len(key)))
    if cnt.max() > 2:
        return False
    b = key[starts[cnt == 1]]
    bf = np.stack([b >> 42, (b >> 21) & ((1 << 21) - 1), b & ((1 << 21) - 1)], axis=1)
    Q = P[bf]
    on = np.zeros(len(bf), bool)
    for ax in range(3):
        for val in (0.0, 1.0):
            on |= np.all(np.abs(Q[:, :, ax] - val) < 1e-12, axis=1)
    return bool(on.all())


def kib(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line.split()[1])
    return None


def reset_peak():
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


# ---------------------------------------------------------------- peers
# Each: build(p, t) -> mesh; arrays(mesh) -> (P, T) int64; refine(mesh, cells) -> (mesh, seconds).

class Skfem:
    name, variant = "scikit-fem", "MeshTet.refined(cells): longest-edge bisection to conformity"

    def __init__(self):
        import skfem
        self.skfem = skfem
        self.version = getattr(skfem, "__version__", "?")

    def build(self, p, t):
        # int32 corners, as the shared harness (int64 measured ~20 % slower)
        return self.skfem.MeshTet(np.ascontiguousarray(p.T), np.ascontiguousarray(t.T.astype(np.int32)))

    def arrays(self, m):
        return m.p.T, m.t.T.astype(np.int64)

    def refine(self, m, cells):
        cells = np.asarray(cells, dtype=np.int64)
        t0 = time.perf_counter()
        m2 = m.refined(cells)
        return m2, time.perf_counter() - t0


class Mfem:
    name, variant = "MFEM", "GeneralRefinement(cells, 0): conforming tetrahedral bisection, 3 bisections per mark"

    def __init__(self):
        import mfem.ser as mfem
        self.mfem = mfem
        import importlib.metadata as md
        self.version = md.version("mfem")
        self.path = f"mfem_in_{os.getpid()}.mesh"

    def build(self, p, t):
        # MFEM's own mesh format with the boundary faces; read with
        # generate_edges=1, refine=1 (Finalize(refine): tetrahedra marked for bisection).
        F = np.sort(np.concatenate([t[:, [1, 2, 3]], t[:, [0, 2, 3]], t[:, [0, 1, 3]], t[:, [0, 1, 2]]]), axis=1)
        u, cnt = np.unique(F, axis=0, return_counts=True)
        bf = u[cnt == 1]
        with open(self.path, "w") as fh:
            fh.write("MFEM mesh v1.0\n\ndimension\n3\n\nelements\n%d\n" % len(t))
            np.savetxt(fh, np.hstack([np.ones((len(t), 1), np.int64), 4 * np.ones((len(t), 1), np.int64), t]), fmt="%d")
            fh.write("\nboundary\n%d\n" % len(bf))
            np.savetxt(fh, np.hstack([np.ones((len(bf), 1), np.int64), 2 * np.ones((len(bf), 1), np.int64), bf]), fmt="%d")
            fh.write("\nvertices\n%d\n3\n" % len(p))
            np.savetxt(fh, p, fmt="%.17g")
        m = self.mfem.Mesh(self.path, 1, 1)
        os.remove(self.path)
        return m

    def arrays(self, m):
        P = np.array(m.GetVertexArray()).reshape(-1, 3)
        T = np.array([m.GetElementVertices(i) for i in range(m.GetNE())], dtype=np.int64).reshape(-1, 4)
        return P, T

    def corner_cells(self, m):
        # no bulk element array in PyMFEM: the vertex-to-element table's rows
        P = np.array(m.GetVertexArray()).reshape(-1, 3)
        table = m.GetVertexToElementTable()
        cells = [c for v in np.nonzero(np.all(P == 0.0, axis=1))[0] for c in table.GetRowList(int(v))]
        return np.unique(np.array(cells, dtype=np.int64))

    def refine(self, m, cells):
        arr = self.mfem.intArray([int(c) for c in cells])
        t0 = time.perf_counter()
        m.GeneralRefinement(arr, 0, 0)
        return m, time.perf_counter() - t0


class Ngsolve:
    name, variant = "NGSolve", "Mesh.Refine(onlyonce=True) with SetRefinementFlags: one bisection per mark"

    def __init__(self):
        import netgen.meshing as nm
        import ngsolve
        self.nm, self.ngsolve = nm, ngsolve
        self.version = ngsolve.__version__

    def build(self, p, t):
        nm = self.nm
        ng = nm.Mesh(dim=3)
        ng.AddPoints(np.ascontiguousarray(p))
        ng.Add(nm.FaceDescriptor(bc=1, domin=1, surfnr=1))
        ng.AddElements(dim=3, index=1, data=np.ascontiguousarray(t.astype(np.int32)), base=0)
        return self.ngsolve.Mesh(ng)

    def arrays(self, m):
        ng = m.ngmesh
        try:
            P = np.array(ng.Coordinates())
        except AttributeError:
            P = np.array([tuple(q.p) for q in ng.Points()])
        try:
            T = ng.Elements3D().NumPy()["nodes"][:, :4].astype(np.int64) - 1
        except (AttributeError, KeyError, ValueError, TypeError):
            T = np.array([[v.nr - 1 for v in el.vertices] for el in ng.Elements3D()], dtype=np.int64)
        return P, T

    def refine(self, m, cells):
        flags = np.zeros(m.ne, bool)
        flags[cells] = True
        m.SetRefinementFlags(flags.tolist())
        t0 = time.perf_counter()
        m.Refine(onlyonce=True)
        return m, time.perf_counter() - t0


class Dolfinx:
    name, variant = "DOLFINx", "refine(mesh, edges of the cells): Plaza, marked cells split in 8"

    def __init__(self):
        from mpi4py import MPI
        import dolfinx
        import dolfinx.mesh
        import ufl
        self.MPI, self.dolfinx, self.ufl = MPI, dolfinx, ufl
        self.version = dolfinx.__version__

    def build(self, p, t):
        dom = self.ufl.Mesh(self.ufl.VectorElement("Lagrange", self.ufl.tetrahedron, 1))
        return self.dolfinx.mesh.create_mesh(self.MPI.COMM_WORLD, t, p, dom)

    def arrays(self, m):
        return m.geometry.x.copy(), m.geometry.dofmap.array.reshape(-1, 4).astype(np.int64)

    def refine(self, m, cells):
        dm = self.dolfinx.mesh
        m.topology.create_entities(1)
        edges = dm.compute_incident_entities(m, np.asarray(cells, dtype=np.int32), 3, 1)
        t0 = time.perf_counter()
        m2 = dm.refine(m, edges, redistribute=False)
        return m2, time.perf_counter() - t0


PEERS = {"skfem": Skfem, "mfem": Mfem, "ngsolve": Ngsolve, "dolfinx": Dolfinx}


def run_workload(peer, workload, m, watch):
    """Marks and refines `m` through the workload; (mesh, seconds, marks, peak KiB or None)."""
    total, marked, peak = 0.0, 0, None
    for _ in range(ROUNDS if workload == "c_corner10" else 1):
        if workload == "c_corner10" and hasattr(peer, "corner_cells"):
            cells = peer.corner_cells(m)
        else:
            P, T = peer.arrays(m)
            if workload == "a_all":
                cells = np.arange(len(T))
            elif workload == "b_centroid10":
                cells = centroid_rule(P, T)
            else:
                cells = corner_rule(P, T)
            del P, T
        gc.collect()
        marked += len(cells)
        if watch:
            reset_peak()
        m, dt = peer.refine(m, cells)
        if watch:
            hwm = kib("VmHWM")
            peak = hwm if peak is None else max(peak, hwm)
        total += dt
    return m, total, marked, peak


def main():
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("peer", choices=sorted(PEERS))
    ap.add_argument("workload", choices=["a_all", "b_centroid10", "c_corner10"])
    ap.add_argument("mesh")
    ap.add_argument("out")
    ap.add_argument("--reps", type=int, default=1)
    a = ap.parse_args()

    peer = PEERS[a.peer]()
    gc.collect()
    base = kib("VmRSS")
    p, t = read_input(a.mesh)
    tet_in = len(t)
    min_in = None
    times, peak, marked = [], None, None
    m = None
    for r in range(a.reps):
        m = None
        gc.collect()
        m = peer.build(p, t)
        if r == 0:
            del p, t  # the peer holds its copy; rebuilt from the file for later runs
            gc.collect()
        m, dt, marked, pk = run_workload(peer, a.workload, m, watch=(r == 0 and base is not None))
        if r == 0:
            peak = pk
            if r + 1 < a.reps:
                p, t = read_input(a.mesh)
        times.append(dt)
        print(f"{a.peer} {a.workload} run {r + 1}/{a.reps}: {dt:.3f} s", file=sys.stderr, flush=True)
    P, T = peer.arrays(m)
    p0, t0 = read_input(a.mesh)
    min_in = min_dihedral(p0, t0)
    del p0, t0
    row = {
        "peer": peer.name, "key": a.peer, "version": peer.version, "variant": peer.variant,
        "workload": a.workload, "tet_in": tet_in, "marked": int(marked), "tet_out": int(len(T)),
        "verts_out": int(len(P)), "time_s": float(np.median(times)), "time_s_all": times, "reps": a.reps,
        "min_dihedral_in": min_in, "min_dihedral_out": min_dihedral(P, T), "conforming": conforming(P, T),
        "python": platform.python_version(), "loadavg": list(os.getloadavg()),
    }
    if peak is not None:
        row["peak_bytes"] = (peak - base) * 1024
        row["peak_bytes_per_tet"] = row["peak_bytes"] / max(len(T), 1)
    with open(a.out, "w") as f:
        json.dump(row, f)
        f.write("\n")
    print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
