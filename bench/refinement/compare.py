#!/usr/bin/env python3
"""Compare `lepp-bench bisection` (JSON lines) with the peer harness' out/<peer>.json.

    python compare.py --peers-dir target/peer-bench/refinement/out --peers mfem skfem \
        --lepp target/peer-bench/lepp.json [MORE.json ...] [--time-dir DIR] [--lepp-time FILE] \
        [--markdown OUT.md] [--strict]

Prints a summary (one line per workload: lepp at each thread count it was run
at, the peers, the speed-up over 1 thread, MFEM / lepp per new triangle and for
the same marking at each thread count), one markdown table per workload, and
the PASS/FAIL lines for the issue's targets: lepp at 2 threads >= 1.7x faster
than at 1 thread on a and b (judged when both counts were run), and lepp >= 10x
faster than MFEM per new triangle on a and b at 2 threads (at the most threads
run when there is no 2-thread row, e.g. old JSON). Only the standard library
is used.

lepp.json: one JSON object per line with keys workload ("a_global", "b_random10",
"c_point", "d_random_rounds"), tri_in, tri_out, verts_out, time_s,
ns_per_new_tri, min_angle, mean_min_angle and optionally threads (1 when absent),
time_s_all, output_hash, output_stable, peak_bytes, peak_bytes_per_tri
(a JSON list of such objects or {"rows": [...]} is accepted too). Rows of
several files are merged; a (workload, threads) pair seen twice keeps the last.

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
TARGET_THREADS = 2          # the 10x-vs-MFEM target is judged at this thread count
SPEEDUP_THREADS = 2         # ... and time(1 thread) / time(SPEEDUP_THREADS) must reach
SPEEDUP_TARGET = 1.7        # this on TARGET_WORKLOADS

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

# short names for the summary table
SHORT = {"a_global": "a) all of 250k", "b_random10": "b) 10 % random of 250k",
         "c_point": "c) 20 rounds at a point, 2k", "d_random_rounds": "d) 10 rounds of 10 %, 10k"}

# the peer's main local-refinement variant (used for the ratios); others are reference only
MAIN_VARIANT = {"MFEM": "GeneralRefinement(conforming)", "scikit-fem": "refined(ix)"}

CAPTION = ("Ratios are peer / lepp, so > 1 means lepp is faster. **per new tri** = peer ns_per_new_tri / "
           "lepp ns_per_new_tri; **same marking** = peer refine time / lepp refine time. "
           "The peers split each marked triangle into 4 (red refinement + closure), Lepp-bisection "
           "bisects it into 2 (plus the Lepp closure), so for the same marking the peers create more "
           "triangles: *per new tri* normalises for that, *same marking* is the wall time an adaptive "
           "loop would see for the same marks. Uniform variants are listed for reference only (no ratio).")


def load_lepp(paths, warnings):
    """{(workload, threads): row} from the files that exist; None if none does."""
    paths = [p for p in (paths or []) if p and os.path.exists(p)]
    if not paths:
        return None
    out = {}
    for path in paths:
        txt = open(path).read().strip()
        if not txt:
            continue
        try:
            obj = json.loads(txt)
            rows = obj["rows"] if isinstance(obj, dict) and "rows" in obj else obj
            if isinstance(rows, dict):
                rows = [rows]
        except json.JSONDecodeError:
            rows = [json.loads(l) for l in txt.splitlines() if l.strip()]
        for r in rows:
            key = (r["workload"], int(r.get("threads", 1)))
            if key in out:
                warnings.append(f"{key[0]}: lepp at {key[1]} thread(s) given twice; {path}'s row kept")
            out[key] = r
    return out


def thr(n):
    return f"{n} thread" + ("" if n == 1 else "s")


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


def fms(t):
    return "—" if t is None else (f"{t * 1e3:.3g} ms" if t < 1 else f"{t:.3g} s")


def fx(x):
    return "—" if x is None else f"{x:.2f}x"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peers-dir", required=True)
    ap.add_argument("--peers", nargs="+", default=["mfem", "skfem"])
    ap.add_argument("--lepp", nargs="+", default=None,
                    help="lepp JSON file(s) (JSON lines), one thread count or several each")
    ap.add_argument("--time-dir", default=None, help="dir with time_<peer>.txt from /usr/bin/time -v")
    ap.add_argument("--lepp-time", default=None, help="/usr/bin/time -v output of the lepp run")
    ap.add_argument("--markdown", default=None, help="also write the report here")
    ap.add_argument("--strict", action="store_true", help="exit 1 unless every target PASSes")
    a = ap.parse_args()

    warnings = []
    lepp = load_lepp(a.lepp, warnings)
    peers = load_peers(a.peers_dir, a.peers)
    threads = sorted({t for (_, t) in (lepp or {})}) or [1]
    multi = threads != [1]
    out = []
    w = out.append

    at = f"lepp at {', '.join(map(str, threads))} thread{'s' if multi else ''}, " if lepp else ""
    w(f"# lepp vs peers: local refinement ({at}peers single-threaded)\n")
    if lepp is None:
        w(f"**No lepp results** ({' '.join(a.lepp) if a.lepp else 'no --lepp given'} missing): "
          "peer numbers only.\n")
    meta = []
    for p, d in peers.items():
        m = d.get("meta", {})
        meta.append(f"{p} {m.get('version', '?')} (python {m.get('python', '?')}, reps {m.get('reps', '?')})")
    if meta:
        w("Peers: " + "; ".join(meta) + ".\n")

    # per workload: lepp rows by thread count, the peers' main rows by peer name
    lrows = {lw: {t: r for (k, t), r in (lepp or {}).items() if k == lw} for lw, *_ in WORKLOADS}
    prows = {lw: [(p, r) for p, d in peers.items() for r in d.get("rows", []) if r["workload"] == pw]
             for lw, pw, *_ in WORKLOADS}
    mains = {}  # lw -> {peer name: main row}
    for lw, rows in prows.items():
        for p, r in rows:
            if is_main(r["peer"], r["variant"], [x for (q, x) in rows if q == p]):
                mains.setdefault(lw, {}).setdefault(r["peer"], r)

    # ---- checks of lepp's rows: one output for every thread count ----
    same_output = {}  # lw -> False if two thread counts gave different outputs
    for lw, by_t in lrows.items():
        for t, r in by_t.items():
            new = r["tri_out"] - r["tri_in"]
            if r.get("ns_per_new_tri") is not None and new > 0 and r.get("time_s"):
                chk = r["time_s"] * 1e9 / new
                if abs(chk - r["ns_per_new_tri"]) > 0.01 * chk:
                    warnings.append(f"{lw} ({thr(t)}): lepp ns_per_new_tri {r['ns_per_new_tri']:.1f} != "
                                    f"time_s/(tri_out-tri_in) {chk:.1f}")
            if r.get("output_stable") is False:
                warnings.append(f"{lw}: lepp's output differs between the runs at {thr(t)}")
        if len(by_t) > 1:
            t0 = min(by_t)
            for t, r in by_t.items():
                base = by_t[t0]
                keys = ["tri_out", "verts_out"] + (["output_hash"] if "output_hash" in r and "output_hash" in base else [])
                diff = [k for k in keys if r[k] != base[k]]
                if diff:
                    same_output[lw] = False
                    warnings.append(f"{lw}: lepp's output at {thr(t)} differs from {thr(t0)} ({', '.join(diff)})")
                else:
                    same_output.setdefault(lw, True)

    def speedup(lw):
        by_t = lrows[lw]
        if 1 in by_t and SPEEDUP_THREADS in by_t:
            return ratio(by_t[1].get("time_s"), by_t[SPEEDUP_THREADS].get("time_s"))
        return None

    # ---- summary: one line per workload ----
    if lepp:
        peer_names = []
        for lw in mains:
            for name in mains[lw]:
                if name not in peer_names:
                    peer_names.append(name)
        w("## Summary\n")
        show_speedup = multi and 1 in threads and SPEEDUP_THREADS in threads
        w("Refine time per new triangle (and in all) for lepp at each thread count and the peers' main "
          "variant" + (f"; the speed-up is lepp's time at 1 thread / at {SPEEDUP_THREADS} threads" if show_speedup
                       else "") + f"; {TARGET_PEER} / lepp > 1 means lepp is faster.\n")
        hdr = ["workload"] + [f"lepp {thr(t)}" for t in threads]
        if show_speedup:
            hdr.append(f"speed-up {SPEEDUP_THREADS} / 1 thread")
        hdr += peer_names
        hdr += [f"{TARGET_PEER} / lepp per new tri" + (f", {thr(t)}" if multi else "") for t in threads]
        hdr += [f"{TARGET_PEER} / lepp same marking" + (f", {thr(t)}" if multi else "") for t in threads]
        w("| " + " | ".join(hdr) + " |")
        w("|---|" + "|".join("---:" for _ in hdr[1:]) + "|")
        for lw, pw, title, _ in WORKLOADS:
            by_t = lrows[lw]
            if not by_t:
                continue
            cells = [SHORT.get(lw, lw)]
            for t in threads:
                r = by_t.get(t)
                cells.append("—" if r is None else f"{fnum(lepp_ns(r), '.0f')} ns/new tri ({fms(r.get('time_s'))})")
            if show_speedup:
                cells.append(fx(speedup(lw)))
            for name in peer_names:
                r = mains.get(lw, {}).get(name)
                cells.append("—" if r is None else f"{fnum(r.get('ns_per_new_tri'), '.0f')} ns "
                                                   f"({fms(r.get('time_s_median'))})")
            tp = mains.get(lw, {}).get(TARGET_PEER)
            for t in threads:
                r = by_t.get(t)
                cells.append(fx(ratio(tp.get("ns_per_new_tri"), lepp_ns(r))) if tp and r else "—")
            for t in threads:
                r = by_t.get(t)
                cells.append(fx(ratio(tp["time_s_median"], r.get("time_s"))) if tp and r else "—")
            w("| " + " | ".join(cells) + " |")
        w("")
        for lw in TARGET_WORKLOADS:
            by_t = lrows[lw]
            pk = [(t, r) for t, r in sorted(by_t.items()) if r.get("peak_bytes_per_tri") is not None]
            if not pk:
                continue
            parts = [f"{r['peak_bytes_per_tri']:.0f} B/tri at {thr(t)}"
                     + (f" ({r['peak_over_budget']:.2f} of the budget)" if r.get("peak_over_budget") is not None else "")
                     for t, r in pk]
            line = f"- {lw}: peak resident memory of the refine call " + ", ".join(parts)
            t0, r0 = pk[0]
            extra = [f"{thr(t)} {(r['peak_bytes'] - r0['peak_bytes']) / 1024:+.0f} KiB"
                     for t, r in pk[1:] if r.get("peak_bytes") is not None and r0.get("peak_bytes") is not None]
            if extra:
                line += f"; against {thr(t0)}: " + ", ".join(extra)
            w(line)
        spread = []
        for lw in TARGET_WORKLOADS:
            parts = [f"{thr(t)} {min(r['time_s_all']) * 1e3:.3g}–{max(r['time_s_all']) * 1e3:.3g} ms"
                     for t, r in sorted(lrows[lw].items()) if r.get("time_s_all")]
            if parts:
                spread.append(f"{lw} " + ", ".join(parts))
        if spread:
            w("- lepp's fresh runs, fastest–slowest (the median is reported): " + "; ".join(spread))
        if any(r.get("peak_bytes_per_tri") is not None for by_t in lrows.values() for r in by_t.values()):
            w("\nBudget: 64 B per output triangle + 24 B per output vertex (plus a per-thread constant "
              "with threads).\n")

    w(CAPTION + "\n")
    for lw, pw, title, same_caption in WORKLOADS:
        by_t = lrows[lw]
        prow = prows[lw]
        if not by_t and not prow:
            continue
        w(f"## {title}\n")
        w(f"{same_caption} Ratios: peer / lepp (> 1: lepp faster); see the note above.\n")
        has_pb = any(r.get("peak_bytes_per_tri") is not None for r in by_t.values())
        ts = sorted(by_t) or threads
        suffix = (lambda t: f", {thr(t)}") if multi else (lambda t: "")
        hdr = ["impl", "variant", "role", "tri in", "tri out", "verts out", "refine time s",
               "ns / new tri", "mean min angle °", "min angle °"]
        if has_pb:
            hdr.append("peak bytes / tri")
        hdr += [f"per new tri (peer/lepp{suffix(t)})" for t in ts]
        hdr += [f"same marking (peer/lepp{suffix(t)})" for t in ts]
        w("| " + " | ".join(hdr) + " |")
        w("|" + "|".join("---" if i < 3 else "---:" for i in range(len(hdr))) + "|")
        for t in ts:
            lr = by_t.get(t)
            if lr is None:
                continue
            cells = ["**lepp**", "Lepp-bisection" + (f", {thr(t)}" if multi else ""), "—",
                     fint(lr["tri_in"]), fint(lr["tri_out"]), fint(lr.get("verts_out")),
                     fnum(lr.get("time_s"), ".4g") + (f" ({len(lr['time_s_all'])})" if lr.get("time_s_all") else ""),
                     fnum(lepp_ns(lr), ".0f"),
                     fnum(lr.get("mean_min_angle"), ".2f"), fnum(lr.get("min_angle"), ".2f")]
            if has_pb:
                cells.append(fnum(lr.get("peak_bytes_per_tri"), ".0f"))
            cells += ["(base)" if u == t else "—" for u in ts] * 2
            w("| " + " | ".join(cells) + " |")
        for p, r in prow:
            rows_of_peer = [x for (q, x) in prow if q == p]
            main_v = is_main(r["peer"], r["variant"], rows_of_peer)
            for lr in list(by_t.values())[:1]:
                if r["tri_in"] != lr["tri_in"]:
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
                rn = [ratio(r.get("ns_per_new_tri"), lepp_ns(by_t[t])) if t in by_t else None for t in ts]
                rt = [ratio(r["time_s_median"], by_t[t].get("time_s")) if t in by_t else None for t in ts]
                cells += [fnum(x, ".2f") + ("×" if x else "") for x in rn + rt]
            else:
                cells += ["—"] * (2 * len(ts))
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

    # ---- targets ----
    verdicts = []  # True (PASS), False (FAIL), None (missing)
    tt = TARGET_THREADS if TARGET_THREADS in threads else max(threads)
    w(f"## Targets\n")
    w(f"lepp at {thr(SPEEDUP_THREADS)} >= {SPEEDUP_TARGET:g}x faster than at 1 thread on a) and b):\n")
    for lw in TARGET_WORKLOADS:
        by_t = lrows[lw]
        sp = speedup(lw)
        if lepp is None or not by_t:
            w(f"- {lw}: **n/a** (no lepp result)")
            verdicts.append(None)
        elif 1 not in by_t or SPEEDUP_THREADS not in by_t:
            # only one thread count requested: nothing to judge, not a failure
            ran = sorted(by_t)
            w(f"- {lw}: n/a (lepp ran at {', '.join(map(str, ran))} thread{'s' if ran != [1] else ''} only)")
        elif same_output.get(lw) is False:
            w(f"- {lw}: **FAIL** (the outputs at 1 and {SPEEDUP_THREADS} threads differ)")
            verdicts.append(False)
        elif sp is None:
            w(f"- {lw}: **n/a** (no time)")
            verdicts.append(None)
        elif sp >= SPEEDUP_TARGET:
            w(f"- {lw}: **PASS** (time 1 thread / {thr(SPEEDUP_THREADS)} = {sp:.2f}x >= {SPEEDUP_TARGET:g}x)")
            verdicts.append(True)
        else:
            w(f"- {lw}: **FAIL** (time 1 thread / {thr(SPEEDUP_THREADS)} = {sp:.2f}x < {SPEEDUP_TARGET:g}x)")
            verdicts.append(False)
    w(f"\nlepp at {thr(tt)} >= {TARGET_RATIO:g}x faster than {TARGET_PEER} per new triangle on a) and b)"
      + ("" if tt == TARGET_THREADS else f" (no {thr(TARGET_THREADS)} run: judged at {thr(tt)})") + ":\n")
    for lw in TARGET_WORKLOADS:
        lr = lrows[lw].get(tt)
        tp = mains.get(lw, {}).get(TARGET_PEER)
        rn = ratio(tp.get("ns_per_new_tri"), lepp_ns(lr)) if tp and lr else None
        if rn is None:
            why = "no lepp result" if lr is None else f"no {TARGET_PEER} result"
            w(f"- {lw}: **n/a** ({why})")
            verdicts.append(None)
        elif rn >= TARGET_RATIO:
            w(f"- {lw}: **PASS** ({TARGET_PEER}/lepp ns per new tri at {thr(tt)} = {rn:.2f}x >= {TARGET_RATIO:g}x)")
            verdicts.append(True)
        else:
            w(f"- {lw}: **FAIL** ({TARGET_PEER}/lepp ns per new tri at {thr(tt)} = {rn:.2f}x < {TARGET_RATIO:g}x)")
            verdicts.append(False)
    ok_all = all(v is True for v in verdicts)
    missing = any(v is None for v in verdicts)
    w(f"\nTARGET: {'PASS' if ok_all else ('INCOMPLETE' if missing and False not in verdicts else 'FAIL')}")
    if warnings:
        w("\nWarnings:\n" + "\n".join(f"- {x}" for x in dict.fromkeys(warnings)))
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
