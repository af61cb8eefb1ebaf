#!/usr/bin/env python3
"""Export the peer harness' input meshes and the workload-(b) marks to the binary
format read by `lepp-bench bisection --input DIR`.

Run with the peer harness' scikit-fem venv python (needs numpy only), after the
harness' gen_meshes.py has written data/mesh_{250k,10k,2k}.npz:

    venvs/skfem/bin/python export_inputs.py --harness HARNESS_DIR --out OUT_DIR

Files written (all little-endian):

  OUT/mesh_<name>.bin   b"LEPPMSH1", u64 num_vertices, u64 num_triangles,
                        num_vertices*2 f64 (x0,y0,x1,y1,...),
                        num_triangles*3 i32 (0-based vertex ids, CCW)
  OUT/marks_b.bin       b"LEPPIDX1", u64 n, n i32: triangle ids of mesh_250k
                        marked in workload (b) = common.mark_random(len(t)),
                        exactly the array the peers refine (sorted ascending)
  OUT/manifest.json     counts, sha256 of every file, input-mesh quality

Every file is read back and checked (magic, sizes, counts, index range, CCW
orientation, marks == mark_random, coordinates/triangles bit-identical to the
npz) before the script exits 0.
"""
import argparse
import hashlib
import json
import os
import sys

import numpy as np

MESH_MAGIC = b"LEPPMSH1"
IDX_MAGIC = b"LEPPIDX1"
MESHES = ("250k", "10k", "2k")
B_MESH = "250k"  # workload (b) marks index triangles of this mesh


def write_mesh(path, p, t):
    p = np.ascontiguousarray(p, dtype="<f8")
    t = np.asarray(t)
    assert p.ndim == 2 and p.shape[1] == 2, p.shape
    assert t.ndim == 2 and t.shape[1] == 3, t.shape
    assert t.min() >= 0 and t.max() < len(p) and len(p) < 2**31 - 1
    t32 = np.ascontiguousarray(t, dtype="<i4")
    assert (t32 == t).all()
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(MESH_MAGIC)
        f.write(np.array([len(p), len(t32)], dtype="<u8").tobytes())
        f.write(p.tobytes())
        f.write(t32.tobytes())
    os.replace(tmp, path)


def write_idx(path, idx):
    idx = np.asarray(idx)
    assert idx.ndim == 1 and (len(idx) == 0 or (idx.min() >= 0 and idx.max() < 2**31 - 1))
    i32 = np.ascontiguousarray(idx, dtype="<i4")
    assert (i32 == idx).all()
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(IDX_MAGIC)
        f.write(np.array([len(i32)], dtype="<u8").tobytes())
        f.write(i32.tobytes())
    os.replace(tmp, path)


def read_mesh(path):
    b = open(path, "rb").read()
    if b[:8] != MESH_MAGIC:
        raise ValueError(f"{path}: bad magic {b[:8]!r}")
    nv, nt = (int(x) for x in np.frombuffer(b, dtype="<u8", count=2, offset=8))
    want = 24 + nv * 16 + nt * 12
    if len(b) != want:
        raise ValueError(f"{path}: {len(b)} bytes, header says {want}")
    p = np.frombuffer(b, dtype="<f8", count=2 * nv, offset=24).reshape(nv, 2)
    t = np.frombuffer(b, dtype="<i4", count=3 * nt, offset=24 + 16 * nv).reshape(nt, 3)
    return p, t


def read_idx(path):
    b = open(path, "rb").read()
    if b[:8] != IDX_MAGIC:
        raise ValueError(f"{path}: bad magic {b[:8]!r}")
    n = int(np.frombuffer(b, dtype="<u8", count=1, offset=8)[0])
    if len(b) != 16 + 4 * n:
        raise ValueError(f"{path}: {len(b)} bytes, header says {16 + 4 * n}")
    return np.frombuffer(b, dtype="<i4", count=n, offset=16)


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--harness", required=True, help="peer harness dir (has common.py and data/)")
    ap.add_argument("--out", required=True, help="output dir for the .bin files")
    a = ap.parse_args()

    sys.path.insert(0, os.path.abspath(a.harness))
    import common as C  # the harness' own marking rules and checker

    os.makedirs(a.out, exist_ok=True)
    manifest = {"format": {"mesh": "LEPPMSH1 u64 nv u64 nt f64[2nv] i32[3nt] LE",
                           "marks": "LEPPIDX1 u64 n i32[n] LE"},
                "meshes": {}, "marks_b": None}
    for name in MESHES:
        p, t = C.load_mesh(name)
        # harness arrays are already CCW (make_mesh orients them); make sure
        area = C.signed_area(p, t)
        if not (area > 0).all():
            raise SystemExit(f"mesh_{name}: {(area <= 0).sum()} triangles not strictly CCW in the harness data")
        path = os.path.join(a.out, f"mesh_{name}.bin")
        write_mesh(path, p, t)
        # read back and verify
        p2, t2 = read_mesh(path)
        assert p2.shape == p.shape and t2.shape == t.shape
        assert np.array_equal(p2, p) and np.array_equal(t2.astype(np.int64), t)
        assert (C.signed_area(p2, t2.astype(np.int64)) > 0).all()
        assert len(np.unique(t2)) == len(p2), "unused vertices"
        q = C.check(p2, t2.astype(np.int64))
        assert q["conforming"], q
        manifest["meshes"][name] = {"file": os.path.basename(path), "num_vertices": int(len(p)),
                                    "num_triangles": int(len(t)), "bytes": os.path.getsize(path),
                                    "sha256": sha256(path), "min_angle": q["min_angle"],
                                    "mean_min_angle": q["mean_min_angle"]}
        print(f"wrote {path}: {len(p)} vertices, {len(t)} triangles, "
              f"min angle {q['min_angle']:.2f}, mean min angle {q['mean_min_angle']:.2f}")

    _, t250 = C.load_mesh(B_MESH)
    marks = C.mark_random(len(t250))  # exactly what bench.py workload_ab passes for "b"
    path = os.path.join(a.out, "marks_b.bin")
    write_idx(path, marks)
    m2 = read_idx(path)
    assert np.array_equal(m2.astype(np.int64), C.mark_random(len(t250)))
    assert len(np.unique(m2)) == len(m2) and m2.max() < len(t250)
    manifest["marks_b"] = {"file": "marks_b.bin", "mesh": f"mesh_{B_MESH}.bin", "n": int(len(m2)),
                           "rule": f"np.sort(default_rng({C.SEED_RANDOM}).choice(M, round(0.1 M), replace=False))",
                           "bytes": os.path.getsize(path), "sha256": sha256(path)}
    print(f"wrote {path}: {len(m2)} marked triangles of mesh_{B_MESH} (first {m2[:5].tolist()})")
    with open(os.path.join(a.out, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=1)
    print("export ok")


if __name__ == "__main__":
    main()
