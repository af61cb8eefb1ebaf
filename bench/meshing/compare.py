#!/usr/bin/env python3
"""Runs the meshing peers and lepp's strategies on the same inputs, checks every output
with the harness's check_mesh.py, prints the comparison with ratios and PASS/FAIL.

Called by bench/meshing/run.sh (which installs and builds everything) as
  compare.py --harness target/peer-bench/meshing --lepp target/release/lepp-bench [--runs 3] [--only NAME]
             [--reuse-peers compare.json]   (peers' records from an earlier run: only lepp runs)
Exit status 3 when a target FAILs, 0 when all PASS.
"""
import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import time

# Same list as WORKLOADS in bench/src/bin/lepp-bench/delaunay.rs (checked against lepp's JSON).
WORKLOADS = [
    ("uniform~1M", "unit_square", 30.0, 1.5e-6),
    ("rand100k", "rand100k", 30.0, 0.0),
    ("rand10k", "rand10k", 30.0, 0.0),
    ("ruppert_d148", "ruppert_d148", 20.0, 0.0),
    ("ruppert_d22", "ruppert_d22", 30.0, 0.0),
    ("ruppert_d22_q33", "ruppert_d22", 33.0, 0.0),
    ("star_a", "star", 30.0, 0.000525),
    ("comb_a", "comb", 30.0, 0.00194),
]
PEERS = ["triangle-c", "cgal", "spade"]
STRATEGIES = ["improved", "original", "centroid"]
TIME_LIMIT_1M = 0.6  # s, the ~1M case
MEMORY_LIMIT_MIB = 96.0  # the ~1M case
NV_VS_TRIANGLE = 1.25


def timed(argv, timeout):
    """One process under /usr/bin/time -v: its last JSON line on stdout, wall time, peak RSS."""
    t0 = time.perf_counter()
    try:
        p = subprocess.run(["/usr/bin/time", "-v"] + argv, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return dict(status="timeout", wall=time.perf_counter() - t0)
    res = dict(status="ok" if p.returncode == 0 else f"rc={p.returncode}", wall=time.perf_counter() - t0)
    err = p.stderr.decode(errors="replace")
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", err)
    res["rss_mib"] = int(m.group(1)) / 1024.0 if m else None
    lines = [l for l in p.stdout.decode().splitlines() if l.startswith("{")]
    if lines:
        res["report"] = json.loads(lines[-1])
    if p.returncode != 0:
        res["stderr"] = err[-800:]
    return res


def measure(argv, out, base, runs, timeout, check):
    rs = []
    for _ in range(runs):
        r = timed(argv, timeout)
        rs.append(r)
        if r["status"] != "ok":
            return dict(status=r["status"], stderr=r.get("stderr", ""))
    from check_mesh import read_msh

    xy, tri = read_msh(out)
    rec = dict(status="ok", t_mesh=statistics.median(r["report"]["t_mesh"] for r in rs),
               wall=statistics.median(r["wall"] for r in rs),
               rss_mib=max(r["rss_mib"] or 0 for r in rs), report=rs[-1]["report"], check=check(xy, tri, base))
    os.remove(out)
    return rec


def verdict(name, theta, rec, peers):
    """PASS/FAIL of one lepp record against the targets; returns (ok, reasons)."""
    c = rec["check"]
    bad = []
    valid = (c["area_relerr"] < 1e-9 and c["n_cw"] == 0 and c["n_zero_area"] == 0 and c["input_vertices_missing"] == 0)
    if not valid:
        bad.append("invalid mesh")
    if not rec["report"]["complete"] or c["min_angle"] < theta - 1e-9:
        bad.append(f"min angle {c['min_angle']:.2f} < {theta:g}")
    for p in ("spade", "triangle-c"):
        if p in peers and rec["t_mesh"] >= peers[p]["t_mesh"]:
            bad.append(f"slower than {p}")
    if name == "uniform~1M":
        if rec["t_mesh"] >= TIME_LIMIT_1M:
            bad.append(f"{rec['t_mesh']:.2f} s >= {TIME_LIMIT_1M} s")
        if rec["rss_mib"] >= MEMORY_LIMIT_MIB:
            bad.append(f"{rec['rss_mib']:.0f} MiB >= {MEMORY_LIMIT_MIB:.0f} MiB")
    for p in ("cgal", "spade"):
        if p in peers and c["nv"] >= peers[p]["check"]["nv"]:
            bad.append(f"nv >= {p}")
    if "triangle-c" in peers and c["nv"] > NV_VS_TRIANGLE * peers["triangle-c"]["check"]["nv"]:
        bad.append(f"nv > {NV_VS_TRIANGLE}x Triangle")
    return not bad, bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--harness", required=True)
    ap.add_argument("--lepp", required=True)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--only")
    ap.add_argument("--timeout", type=float, default=180)
    ap.add_argument("--md")
    ap.add_argument("--json")
    ap.add_argument("--reuse-peers", metavar="JSON",
                    help="take the peers' records from an earlier --json file instead of running them")
    a = ap.parse_args()
    old = {}
    if a.reuse_peers:
        for r in json.load(open(a.reuse_peers)):
            old[(r["workload"], r["angle"], r["area"], r["run"])] = r
    H = os.path.abspath(a.harness)
    sys.path.insert(0, H)
    import bench  # the harness's peer argv mapping (bench.argv_for)
    from check_mesh import check

    os.makedirs(os.path.join(H, "out"), exist_ok=True)
    md = ["| workload | θ | max area | run | vertices | min∠ | max∠ | mesh ms | peak MiB | nv/Tri | nv/CGAL | nv/spade "
          "| t/Tri | t/CGAL | t/spade | mem/spade | targets |",
          "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    records, all_ok, closest = [], True, []
    for name, inp, theta, area in WORKLOADS:
        if a.only and a.only != name:
            continue
        base = os.path.join(H, "inputs", inp)
        case = dict(input=inp, angle=theta, area=area)
        peers = {}
        for p in PEERS:
            if a.reuse_peers:
                key = (name, theta, area, p)
                if key not in old:
                    sys.exit(f"--reuse-peers: no record of {p} on {name} in {a.reuse_peers}")
                rec = {k: v for k, v in old[key].items() if k not in ("workload", "angle", "area", "run")}
            else:
                out = os.path.join(H, "out", f"{name}_{p}.msh")
                rec = measure(bench.argv_for(p, case, base + ".pslg", out), out, base, a.runs, a.timeout, check)
            peers[p] = rec
            records.append(dict(workload=name, angle=theta, area=area, run=p, **rec))
        lepp = {}
        for s in STRATEGIES:
            out = os.path.join(H, "out", f"{name}_lepp-{s}.msh")
            argv = [a.lepp, "delaunay", "--input", os.path.join(H, "inputs"), "--only", name,
                    "--strategy", s, "--out", out]
            rec = measure(argv, out, base, a.runs, a.timeout, check)
            if rec["status"] == "ok":
                r = rec["report"]
                assert (r["input"], r["angle"], r["area"]) == (inp, theta, area), (r, name)
            lepp[s] = rec
            records.append(dict(workload=name, angle=theta, area=area, run="lepp-" + s, **rec))
        ok_peers = {p: r for p, r in peers.items() if r["status"] == "ok"}

        def row(label, rec, verdict_text=""):
            if rec["status"] != "ok":
                return f"| {name} | {theta:g} | {area:g} | {label} | {rec['status']} |||||||||||| FAIL |"
            c = rec["check"]
            cells = [f"{c['nv']:,}", f"{c['min_angle']:.2f}", f"{c['max_angle']:.2f}", f"{rec['t_mesh'] * 1e3:.1f}",
                     f"{rec['rss_mib']:.0f}"]
            if label.startswith("lepp"):
                for key, fmt in (("nv", "{:.2f}"), ("t", "{:.2f}")):
                    for p in PEERS:
                        if p not in ok_peers:
                            cells.append("")
                        elif key == "nv":
                            cells.append(fmt.format(c["nv"] / ok_peers[p]["check"]["nv"]))
                        else:
                            cells.append(fmt.format(rec["t_mesh"] / max(ok_peers[p]["t_mesh"], 1e-9)))
                sp = ok_peers.get("spade")
                cells.append(f"{rec['rss_mib'] / sp['rss_mib']:.2f}" if sp else "")
            else:
                cells += [""] * 7
            return f"| {name} | {theta:g} | {area:g} | {label} | " + " | ".join(cells) + f" | {verdict_text} |"

        for p in PEERS:
            md.append(row(p, peers[p]))
        best = None
        for s in STRATEGIES:
            rec = lepp[s]
            if rec["status"] != "ok":
                all_ok = False
                md.append(row("lepp-" + s, rec))
                continue
            ok, why = verdict(name, theta, rec, ok_peers)
            all_ok &= ok
            md.append(row("lepp-" + s, rec, "PASS" if ok else "FAIL: " + "; ".join(why)))
            if "triangle-c" in ok_peers:
                q = rec["check"]["nv"] / ok_peers["triangle-c"]["check"]["nv"]
                best = min(best, (q, s)) if best else (q, s)
        if best:
            closest.append(f"- {name}: {best[1]} ({best[0]:.2f}x Triangle's vertices)")
    text = "\n".join(md)
    text += ("\n\nTargets per lepp row: complete with min angle >= θ and a valid mesh (checker), mesh time below "
             "spade's and Triangle's, vertices below CGAL's and spade's and at most 1.25x Triangle's; on "
             "uniform~1M also under 0.6 s and under 96 MiB peak RSS. Times: medians of %d processes, inside each "
             "process around CDT + refinement; peak RSS: /usr/bin/time -v (max over the runs). Triangle = "
             "triangle-c (Triangle 1.6, off-centres on).\n\nStrategy closest to Triangle's vertex count:\n"
             % a.runs) + "\n".join(closest)
    if a.reuse_peers:
        text += f"\n\nPeers' rows (and the ratios to them) reused from {a.reuse_peers}, not measured in this run."
    print(text)
    if a.md:
        open(a.md, "w").write(text + "\n")
    if a.json:
        json.dump(records, open(a.json, "w"), indent=1)
    return 0 if all_ok else 3


if __name__ == "__main__":
    sys.exit(main())
