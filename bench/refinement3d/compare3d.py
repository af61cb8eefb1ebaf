#!/usr/bin/env python3
"""Report of the 3-D refinement benchmark (bench/refinement3d/run.sh).

    python compare3d.py --peers-dir OUT --peers skfem mfem ... --lepp lepp3d.json \
        [--markdown FILE] [--strict] [--title-note TEXT]

OUT/<peer>-<workload>.json: one row each (peers3d.py); lepp3d.json: one JSON object
per line (`lepp-bench bisection3d --json`). Prints, per workload, a table of every
implementation (tetrahedra in and out, marks, refine seconds, new tetrahedra per
second, time per new tetrahedron, lepp's speed ratio against it per new
tetrahedron, peak bytes per output tetrahedron, smallest dihedral angle, conforming),
then lepp against the fastest peer and the issue's targets, PASS/FAIL each; --strict
exits 1 on a FAIL. Standard library only.
"""
import argparse
import json
import os
import sys

WORKLOADS = [
    ("a_all", "a) every tetrahedron marked, one refine call"),
    ("b_centroid10", "b) ~10 % of the cells by the centroid rule (the same cells for everyone), one call"),
    ("c_corner10", "c) 10 rounds, each marking the cells at the corner (0, 0, 0) (time = sum of 10 calls)"),
]
TARGETS = {"b_centroid10": 10.0, "a_all": 4.0}  # lepp / fastest peer, per new tetrahedron
PEAK_TARGET = 80.0  # bytes per tetrahedron
SAME_SIZE = ("a_all", "b_centroid10")  # lepp's count must equal scikit-fem's
NOTES = {
    "MFEM": "3 bisections per marked tetrahedron (each becomes 8), reported as is",
    "DOLFINx": "Plaza: every edge of a marked cell split, the cell into 8 (its own numbering)",
}


def load_rows(path):
    rows = []
    if path and os.path.exists(path):
        for line in open(path):
            if line.strip():
                rows.append(json.loads(line))
    return rows


def ns_per_new(r):
    new = r["tet_out"] - r["tet_in"]
    return r["time_s"] * 1e9 / new if new > 0 else None


def fint(x):
    return "—" if x is None else f"{int(x):,}"


def fnum(x, fmt):
    return "—" if x is None else format(x, fmt)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peers-dir", required=True)
    ap.add_argument("--peers", nargs="*", default=[])
    ap.add_argument("--lepp", required=True)
    ap.add_argument("--markdown")
    ap.add_argument("--strict", action="store_true")
    ap.add_argument("--title-note", default="")
    ap.add_argument("--lepp-load", help="/proc/loadavg after lepp's run")
    a = ap.parse_args()

    lepp = {r["workload"]: r for r in load_rows(a.lepp)}
    if a.lepp_load and os.path.exists(a.lepp_load):
        load = [float(x) for x in open(a.lepp_load).read().split()[:3]]
        for r in lepp.values():
            r["loadavg"] = load
    peers = {}  # workload -> [row]
    missing = []
    for p in a.peers:
        for w, _ in WORKLOADS:
            f = os.path.join(a.peers_dir, f"{p}-{w}.json")
            rows = load_rows(f)
            if rows:
                peers.setdefault(w, []).append(rows[-1])
            else:
                missing.append(f"{p}/{w}")

    out = []
    w_ = out.append
    note = f" ({a.title_note})" if a.title_note else ""
    w_(f"# lepp vs peers: 3-D local refinement, one thread{note}\n")
    anyrow = next(iter(lepp.values()), None) or next((r for rs in peers.values() for r in rs), None)
    if anyrow:
        w_(f"Input: Kuhn cube, {anyrow['tet_in']:,} tetrahedra, interior vertices jittered 0.15 h "
           f"(seeded), written once by `lepp-bench bisection3d --write-input` and read by every peer; "
           f"smallest dihedral angle in {anyrow.get('min_dihedral_in', 0):.2f}°.\n")
    vers = sorted({f"{r['peer']} {r.get('version', '?')} (python {r.get('python', '?')})"
                   for rs in peers.values() for r in rs})
    if vers:
        w_("Peers: " + "; ".join(vers) + ". lepp: `lepp-bench bisection3d`.\n")
    w_("Only the refine calls are timed; lepp: median of its runs, peers: median of theirs (reps column). "
       "Peak: resident memory at its highest during the marks and refine calls (the input built, the "
       "peak counter reset just before), minus that before the input was loaded, over the output's "
       "tetrahedra; a peer's includes its Python objects of the mesh. **lepp ×** = the peer's time per "
       "new tetrahedron over lepp's (> 1: lepp faster); **× same marks** = the peer's refine time over "
       "lepp's for the same marks (what an adaptive loop sees; MFEM and DOLFINx make ~4x the "
       "tetrahedra per mark). **load** = the machine's 1-minute load average at the end of the run "
       "(2 cores, shared: above 1 the timings carry other work's noise).\n")
    for name, why in NOTES.items():
        w_(f"- {name}: {why}.")
    w_("")
    if missing:
        w_(f"**Missing peer results:** {', '.join(missing)}.\n")
    if not lepp:
        w_(f"**No lepp results** ({a.lepp} missing).\n")

    verdicts = []  # (ok, text)
    for w, title in WORKLOADS:
        w_(f"## {title}\n")
        w_("| implementation | reps | tet in | marked | tet out | refine s | new tet/s | ns / new tet | lepp × | "
           "× same marks | peak B/tet | min dihedral ° in → out | conforming | load |")
        w_("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
        L = lepp.get(w)
        lns = ns_per_new(L) if L else None
        rows = ([("lepp", L)] if L else []) + [(r["peer"], r) for r in peers.get(w, [])]
        for name, r in rows:
            ns = ns_per_new(r)
            ratio = ns / lns if (name != "lepp" and ns and lns) else None
            same = r["time_s"] / L["time_s"] if (name != "lepp" and L and L["time_s"] > 0) else None
            load = r.get("loadavg")
            conf = r.get("conforming")
            conf = "verify ok" if name == "lepp" and conf else ("yes" if conf else ("—" if conf is None else "NO"))
            if name == "lepp" and not r.get("conforming"):
                conf = f"verify FAILED: {r.get('verify')}"
            nreps = r.get("reps", len(r.get("time_s_all", [])) or 1)
            w_(f"| {name} | {nreps} | {fint(r['tet_in'])} | {fint(r['marked'])} | {fint(r['tet_out'])} | "
               f"{r['time_s']:.4g} | {fnum(1e9 / ns if ns else None, ',.0f')} | {fnum(ns, '.1f')} | "
               f"{fnum(ratio, '.1f')} | {fnum(same, '.1f')} | {fnum(r.get('peak_bytes_per_tet'), '.1f')} | "
               f"{fnum(r.get('min_dihedral_in'), '.2f')} → {fnum(r.get('min_dihedral_out'), '.2f')} | {conf} | "
               f"{fnum(load[0] if load else None, '.2f')} |")
        prs = [r for r in peers.get(w, []) if ns_per_new(r)]
        if L and lns and prs:
            fast = min(prs, key=ns_per_new)
            ratio = ns_per_new(fast) / lns
            w_(f"\nFastest peer per new tetrahedron: {fast['peer']} ({ns_per_new(fast):.1f} ns); "
               f"lepp {lns:.1f} ns: **{ratio:.1f}x**.")
            if w in TARGETS:
                ok = ratio >= TARGETS[w]
                verdicts.append((ok, f"{w}: lepp {ratio:.1f}x the fastest peer ({fast['peer']}) per new "
                                     f"tetrahedron, target >= {TARGETS[w]:g}x"))
        elif w in TARGETS:
            verdicts.append((False, f"{w}: no ratio (lepp or peer results missing)"))
        marks = {r["peer"]: r["marked"] for r in peers.get(w, [])}
        if L and w == "b_centroid10":
            marks["lepp"] = L["marked"]
            same = len(set(marks.values())) == 1
            verdicts.append((same, f"{w}: the centroid rule picked the same number of cells everywhere: "
                                   + ", ".join(f"{k} {v:,}" for k, v in marks.items())))
        if L and w in SAME_SIZE:
            sk = next((r for r in peers.get(w, []) if r["peer"] == "scikit-fem"), None)
            if sk:
                verdicts.append((sk["tet_out"] == L["tet_out"],
                                 f"{w}: lepp {L['tet_out']:,} tetrahedra, scikit-fem {sk['tet_out']:,} "
                                 "(both the minimal longest-edge refinement: must be equal)"))
            else:
                verdicts.append((False, f"{w}: no scikit-fem result to compare lepp's tetrahedron count with"))
        if L:
            verdicts.append((bool(L.get("conforming")), f"{w}: lepp's output verify: {L.get('verify')}"))
            pk = L.get("peak_bytes_per_tet")
            if pk is None:
                verdicts.append((False, f"{w}: lepp's peak memory not measured"))
            else:
                verdicts.append((pk <= PEAK_TARGET, f"{w}: lepp's peak {pk:.1f} bytes per tetrahedron, "
                                                    f"target <= {PEAK_TARGET:g}"))
        w_("")
    w_("## Targets (issue 26)\n")
    for ok, text in verdicts:
        w_(f"- {'PASS' if ok else 'FAIL'}: {text}")
    allok = all(ok for ok, _ in verdicts) and bool(verdicts)
    w_(f"\nOverall: {'PASS' if allok else 'FAIL'}" + ("" if a.strict else " (report only; STRICT=1 exits 1 on FAIL)"))
    text = "\n".join(out) + "\n"
    sys.stdout.write(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)
        print(f"(written to {a.markdown})")
    if a.strict and not allok:
        sys.exit(1)


if __name__ == "__main__":
    main()
