#!/usr/bin/env python3
"""Compare `lepp-report bench bisection` (JSON lines) with the peer harness' out/<peer>.json.

    python compare.py --peers-dir target/peer-bench/refinement/out --peers mfem skfem \
        --lepp target/peer-bench/lepp.json [--time-dir DIR] [--lepp-time FILE] \
        [--markdown OUT.md] [--strict]

Prints one markdown table per workload and the PASS/FAIL lines for the issue's
target (lepp >= 10x faster than MFEM per new triangle on a and b). Only the
standard library is used.

lepp.json: one JSON object per line with keys workload ("a_global", "b_random10",
"c_point", "d_random_rounds"), tri_in, tri_out, verts_out, time_s,
ns_per_new_tri, min_angle, mean_min_angle and optionally peak_bytes_per_tri
(a JSON list of such objects or {"rows": [...]} is accepted too).

Peer rows (common.row): peer, workload ("a_global", "b_random10", "c_point20",
"d_random10x10"), variant, tri_in, triangles, vertices, min_angle,
mean_min_angle, conforming, time_s_median, time_s_all, ns_per_new_tri, ...
"""
import argparse
import json
import math
import os
import re
import sys

TARGET_RATIO = 10.0
TARGET_PEER = "MFEM"
TARGET_WORKLOADS = ("a_global", "b_random10")

# lepp workload key -> (peer workload key, title, caption for the "same marking" ratio)
WORKLOADS = [
    ("a_global", "a_global",
     "a) refine every triangle of the 250k mesh once",
     "Same marking: every input triangle marked."),
    ("b_random10", "b_random10",
     "b) refine 10 % random triangles of the 250k mesh (marks_b.bin = common.mark_random)",
     "Same marking: identical set of input triangles for every implementation."),
    ("c_point", "c_point20",
     "c) 20 rounds of refining the triangles around (0.3, 0.7), 2k start (time = sum of 20 calls)",
     "Same marking *rule*: each implementation marks the triangles containing the point plus "
     "their edge neighbours on its own current mesh, so the marked sets differ after round 1."),
    ("d_random_rounds", "d_random10x10",
     "d) 10 rounds of 10 % random marking, 10k start (time = sum of 10 calls)",
     "Same marking *rule*: round r marks default_rng(1000+r).choice(NE, round(0.1 NE)) of each "
     "implementation's own current mesh, so the sets (and mesh sizes) differ after round 1."),
]

# the peer's main local-refinement variant (used for the ratios); others are reference only
MAIN_VARIANT = {"MFEM": "GeneralRefinement(conforming)", "scikit-fem": "refined(ix)"}

CAPTION = ("Ratios are peer / lepp, so > 1 means lepp is faster. **per new tri** = peer ns_per_new_tri / "
           "lepp ns_per_new_tri; **same marking** = peer refine time / lepp refine time. "
           "The peers split each marked triangle into 4 (red refinement + closure), Lepp-bisection "
           "bisects it into 2 (plus the Lepp closure), so for the same marking the peers create more "
           "triangles: *per new tri* normalises for that, *same marking* is the wall time an adaptive "
           "loop would see for the same marks. Uniform variants are listed for reference only (no ratio).")


def load_lepp(path):
    if not path or not os.path.exists(path):
        return None
    txt = open(path).read().strip()
    if not txt:
        return {}
    try:
        obj = json.loads(txt)
        rows = obj["rows"] if isinstance(obj, dict) and "rows" in obj else obj
        if isinstance(rows, dict):
            rows = [rows]
    except json.JSONDecodeError:
        rows = [json.loads(l) for l in txt.splitlines() if l.strip()]
    out = {}
    for r in rows:
        out[r["workload"]] = r
    return out


def load_peers(d, peers):
    res = {}
    for p in peers:
        f = os.path.join(d, f"{p}.json")
        if not os.path.exists(f):
            print(f"WARNING: no peer results {f}", file=sys.stderr)
            continue
        res[p] = json.load(open(f))
    return res


def peak_rss_kb(path):
    if not path or not os.path.exists(path):
        return None
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(path).read())
    return int(m.group(1)) if m else None


def fnum(x, fmt):
    if x is None or (isinstance(x, float) and (math.isnan(x) or math.isinf(x))):
        return "—"
    return format(x, fmt)


def fint(x):
    return "—" if x is None else f"{int(x):,}".replace(",", " ")


def ratio(a, b):
    if a is None or b is None or b <= 0:
        return None
    return a / b


def is_main(peer_name, variant, rows_of_peer):
    pre = MAIN_VARIANT.get(peer_name)
    if pre is not None:
        return variant.startswith(pre)
    # unknown peer: first non-uniform variant of this workload
    first = next((r["variant"] for r in rows_of_peer if "niform" not in r["variant"]
                  and "(1)" not in r["variant"]), None)
    return variant == first


def lepp_ns(r):
    ns = r.get("ns_per_new_tri")
    new = r["tri_out"] - r["tri_in"]
    if ns is None and new > 0:
        ns = r["time_s"] * 1e9 / new
    return ns


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peers-dir", required=True)
    ap.add_argument("--peers", nargs="+", default=["mfem", "skfem"])
    ap.add_argument("--lepp", default=None, help="lepp.json (JSON lines)")
    ap.add_argument("--time-dir", default=None, help="dir with time_<peer>.txt from /usr/bin/time -v")
    ap.add_argument("--lepp-time", default=None, help="/usr/bin/time -v output of the lepp run")
    ap.add_argument("--markdown", default=None, help="also write the report here")
    ap.add_argument("--strict", action="store_true", help="exit 1 unless the target PASSes")
    a = ap.parse_args()

    lepp = load_lepp(a.lepp)
    peers = load_peers(a.peers_dir, a.peers)
    out = []
    w = out.append
    warnings = []

    w("# lepp vs peers: local refinement (single thread)\n")
    if lepp is None:
        w(f"**No lepp results** ({a.lepp or 'no --lepp given'} missing): peer numbers only.\n")
    meta = []
    for p, d in peers.items():
        m = d.get("meta", {})
        meta.append(f"{p} {m.get('version', '?')} (python {m.get('python', '?')}, reps {m.get('reps', '?')})")
    if meta:
        w("Peers: " + "; ".join(meta) + ".\n")

    w(CAPTION + "\n")
    verdicts = {}
    for lw, pw, title, same_caption in WORKLOADS:
        lr = (lepp or {}).get(lw)
        prow = [(p, r) for p, d in peers.items() for r in d.get("rows", []) if r["workload"] == pw]
        if lr is None and not prow:
            continue
        w(f"## {title}\n")
        w(f"{same_caption} Ratios: peer / lepp (> 1: lepp faster); see the note above.\n")
        has_pb = lr is not None and lr.get("peak_bytes_per_tri") is not None
        hdr = ["impl", "variant", "role", "tri in", "tri out", "verts out", "refine time s",
               "ns / new tri", "mean min angle °", "min angle °"]
        if has_pb:
            hdr.append("peak bytes / tri")
        hdr += ["per new tri (peer/lepp)", "same marking (peer/lepp)"]
        w("| " + " | ".join(hdr) + " |")
        w("|" + "|".join("---" if i < 3 else "---:" for i in range(len(hdr))) + "|")
        l_ns = l_t = None
        if lr is not None:
            l_ns = lepp_ns(lr)
            l_t = lr.get("time_s")
            new = lr["tri_out"] - lr["tri_in"]
            if lr.get("ns_per_new_tri") is not None and new > 0 and l_t:
                chk = l_t * 1e9 / new
                if abs(chk - lr["ns_per_new_tri"]) > 0.01 * chk:
                    warnings.append(f"{lw}: lepp ns_per_new_tri {lr['ns_per_new_tri']:.1f} != "
                                    f"time_s/(tri_out-tri_in) {chk:.1f}")
            cells = ["**lepp**", "Lepp-bisection", "—", fint(lr["tri_in"]), fint(lr["tri_out"]),
                     fint(lr.get("verts_out")), fnum(l_t, ".4g"), fnum(l_ns, ".0f"),
                     fnum(lr.get("mean_min_angle"), ".2f"), fnum(lr.get("min_angle"), ".2f")]
            if has_pb:
                cells.append(fnum(lr.get("peak_bytes_per_tri"), ".0f"))
            cells += ["(base)", "(base)"]
            w("| " + " | ".join(cells) + " |")
        for p, r in prow:
            rows_of_peer = [x for (q, x) in prow if q == p]
            main_v = is_main(r["peer"], r["variant"], rows_of_peer)
            if lr is not None and r["tri_in"] != lr["tri_in"]:
                warnings.append(f"{lw}: tri_in differs: lepp {lr['tri_in']} vs {r['peer']} {r['tri_in']}")
            if r.get("conforming") is False:
                warnings.append(f"{lw}: {r['peer']} {r['variant']} output NOT conforming")
            n_t = len(r.get("time_s_all", []))
            cells = [r["peer"], r["variant"], "main" if main_v else "reference",
                     fint(r["tri_in"]), fint(r["triangles"]), fint(r["vertices"]),
                     f"{r['time_s_median']:.4g} ({n_t})", fnum(r.get("ns_per_new_tri"), ".0f"),
                     fnum(r.get("mean_min_angle"), ".2f"), fnum(r.get("min_angle"), ".2f")]
            if has_pb:
                cells.append("—")
            if main_v:
                rn = ratio(r.get("ns_per_new_tri"), l_ns)
                rt = ratio(r["time_s_median"], l_t)
                cells += [fnum(rn, ".2f") + ("×" if rn else ""), fnum(rt, ".2f") + ("×" if rt else "")]
                if r["peer"] == TARGET_PEER and lw in TARGET_WORKLOADS:
                    verdicts[lw] = rn
            else:
                cells += ["—", "—"]
            w("| " + " | ".join(cells) + " |")
        w("")

    # peak RSS per process (a single process runs all selected workloads)
    rss = []
    lk = peak_rss_kb(a.lepp_time)
    if lk and lepp is not None:
        rss.append(f"lepp {lk / 1024:.0f} MiB")
    for p in peers:
        k = peak_rss_kb(os.path.join(a.time_dir, f"time_{p}.txt")) if a.time_dir else None
        if k:
            rss.append(f"{p} {k / 1024:.0f} MiB")
    if rss:
        w("Peak RSS per process (all workloads of the run in one process, /usr/bin/time -v): "
          + ", ".join(rss) + ".\n")

    w(f"## Target: lepp >= {TARGET_RATIO:g}x faster than {TARGET_PEER} per new triangle on a) and b)\n")
    ok_all = True
    missing = False
    for lw in TARGET_WORKLOADS:
        rn = verdicts.get(lw)
        if rn is None:
            why = "no lepp result" if lepp is None or lw not in lepp else f"no {TARGET_PEER} result"
            w(f"- {lw}: **n/a** ({why})")
            ok_all = False
            missing = True
        elif rn >= TARGET_RATIO:
            w(f"- {lw}: **PASS** ({TARGET_PEER}/lepp ns per new tri = {rn:.2f}x >= {TARGET_RATIO:g}x)")
        else:
            w(f"- {lw}: **FAIL** ({TARGET_PEER}/lepp ns per new tri = {rn:.2f}x < {TARGET_RATIO:g}x)")
            ok_all = False
    w(f"\nTARGET: {'PASS' if ok_all else ('INCOMPLETE' if missing else 'FAIL')}")
    if warnings:
        w("\nWarnings:\n" + "\n".join(f"- {x}" for x in warnings))
    text = "\n".join(out) + "\n"
    sys.stdout.write(text)
    if a.markdown:
        os.makedirs(os.path.dirname(os.path.abspath(a.markdown)), exist_ok=True)
        with open(a.markdown, "w") as f:
            f.write(text)
    if a.strict and not ok_all:
        sys.exit(1)


if __name__ == "__main__":
    main()
