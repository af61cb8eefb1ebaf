#!/usr/bin/env bash
# Peer comparison for Lepp-Bisection of tetrahedral meshes (issue 26).
#
#   bash bench/refinement3d/run.sh          # from the repo root (or anywhere)
#
# One input for everyone: `lepp-bench bisection3d --write-input` writes the Kuhn cube of
# n^3 cells x 6 tetrahedra (n = 55: 998,250 tetrahedra), interior vertices jittered 0.15 h
# (seeded), to target/peer-bench/refinement3d/kuhn_n<N>.bin; the peers (peers3d.py: scikit-fem,
# MFEM, NGSolve from PyPI wheels in venvs under target/, DOLFINx from Debian's python3-dolfinx)
# and `lepp-bench bisection3d` read it. Workloads: (a) a_all every tetrahedron, (b) b_centroid10
# ~10 % of the cells by a rule on their centroids (the same cells whatever the numbering),
# (c) c_corner10 10 rounds marking the cells at the corner (0, 0, 0). Each peer and workload
# runs in a fresh process; only the refine calls are timed. compare3d.py prints the report
# and writes target/peer-bench/refinement3d.md. The starting harness of the shared dir
# (${LEPP_SHARED:-../shared}/peers/refinement3d, its README has the peers' measured speeds)
# is copied beside for reference. Not part of CI: the full run takes ~15 minutes.
#
# Environment:
#   LEPP_SHARED=DIR        shared dir (default ../shared); harness is DIR/peers/refinement3d
#   LEPP_REQUIRE_SHARED=1  missing harness is an error (exit 1) instead of SKIPPED (exit 0)
#   LEPP_REQUIRE_ALL=1     a peer that cannot run (DOLFINx not importable) is an error, not skipped
#   PEERS="skfem mfem ngsolve dolfinx"   peers to run (default all four)
#   QUICK=1                n = 20 (48,000 tetrahedra) instead of 55
#   SMOKE=1                adapter check: n = 8, one run each, everything else the same
#   SKIP_INSTALL=1         don't install; use the venvs already in target/peer-bench/refinement3d/venvs
#   SKIP_PEERS=1           reuse the peers' existing out/*.json
#   SKIP_LEPP=1            reuse target/peer-bench/lepp3d.json
#   PEER_REPS=R            fresh runs per peer and workload (default 3 for scikit-fem and NGSolve,
#                          1 for MFEM and DOLFINx, whose runs take up to a minute)
#   LEPP_REPS=R            fresh runs per lepp workload, median reported (default 5)
#   STRICT=1               exit 1 unless every target PASSes (lepp >= 10x the fastest peer per new
#                          tetrahedron on b, >= 4x on a, peak <= 80 bytes per tetrahedron, lepp's
#                          output conforming and of scikit-fem's size on a and b)
#
# DOLFINx: `apt-get install -y --no-install-recommends python3-dolfinx` (root; Debian 12 has 0.5.2),
# run by /usr/bin/python3.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
HERE="$ROOT/bench/refinement3d"

. "$ROOT/bench/shared.sh" refinement3d
for f in README.md peers.py; do
  [ -f "$SRC/$f" ] || { echo "ERROR: $SRC/$f missing (incomplete harness)" >&2; exit 1; }
done

PB="$ROOT/target/peer-bench"
WORK="$PB/refinement3d"
LEPP_JSON="$PB/lepp3d.json"
PEERS="${PEERS:-skfem mfem ngsolve dolfinx}"
SMOKE="${SMOKE:-0}"
QUICK="${QUICK:-0}"
if [ "$SMOKE" = 1 ]; then N=8; elif [ "$QUICK" = 1 ]; then N=20; else N=55; fi
WORKLOADS="a_all b_centroid10 c_corner10"
PY=${PY:-python3.11}

export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 \
       NUMEXPR_NUM_THREADS=1 VECLIB_MAXIMUM_THREADS=1 RAYON_NUM_THREADS=1

log() { echo "== $(date +%T) $*"; }

# ---- 1. copy the harness (for reference: the shared dir is read-only) ----
mkdir -p "$WORK/harness" "$WORK/logs" "$WORK/out" "$WORK/venvs"
for f in "$SRC"/*.py "$SRC"/*.md; do
  [ -f "$f" ] && install -m 0644 "$f" "$WORK/harness/"
done
log "harness $SRC -> $WORK/harness"

# ---- 2. peers' Python: venvs of PyPI wheels (as bench/refinement), Debian's for DOLFINx ----
pkgs() { case "$1" in skfem) echo "numpy scipy scikit-fem" ;; mfem) echo "numpy mfem" ;;
                      ngsolve) echo "numpy ngsolve" ;; esac; }
modname() { case "$1" in skfem) echo skfem ;; mfem) echo mfem.ser ;; ngsolve) echo ngsolve ;;
                         dolfinx) echo dolfinx ;; esac; }
python_of() { if [ "$1" = dolfinx ]; then echo /usr/bin/python3; else echo "$WORK/venvs/$1/bin/python"; fi; }
py_ok() { [ -x "$(python_of "$1")" ] && "$(python_of "$1")" -c "import numpy, $(modname "$1")" >/dev/null 2>&1; }
RUN=""
for p in $PEERS; do
  case "$p" in skfem|mfem|ngsolve|dolfinx) ;; *) echo "ERROR: unknown peer '$p'" >&2; exit 1 ;; esac
  if [ "$p" = dolfinx ]; then
    if py_ok dolfinx; then
      RUN="$RUN $p"
    elif [ "${LEPP_REQUIRE_ALL:-0}" = 1 ]; then
      echo "ERROR: DOLFINx not importable by /usr/bin/python3 and LEPP_REQUIRE_ALL=1" >&2
      echo "       (apt-get install -y --no-install-recommends python3-dolfinx)" >&2
      exit 1
    else
      echo "################################################################" >&2
      echo "SKIPPED: DOLFINx (not importable by /usr/bin/python3; as root:" >&2
      echo "  apt-get install -y --no-install-recommends python3-dolfinx)" >&2
      echo "################################################################" >&2
    fi
    continue
  fi
  if [ "${SKIP_INSTALL:-0}" = 1 ]; then
    py_ok "$p" || { echo "ERROR: SKIP_INSTALL=1 but venv $WORK/venvs/$p is missing/broken" >&2; exit 1; }
    log "install $p: skipped (SKIP_INSTALL=1)"
  elif py_ok "$p"; then
    log "install $p: reusing existing venv"
  else
    log "install $p (pip --only-binary=:all: $(pkgs "$p"), log $WORK/logs/install-$p.log)"
    t0=$(date +%s)
    [ -x "$WORK/venvs/$p/bin/python" ] || "$PY" -m venv "$WORK/venvs/$p"
    # shellcheck disable=SC2046
    "$WORK/venvs/$p/bin/pip" install --only-binary=:all: -q $(pkgs "$p") > "$WORK/logs/install-$p.log" 2>&1 || true
    py_ok "$p" || { echo "ERROR: install of $p failed, see $WORK/logs/install-$p.log" >&2; tail -20 "$WORK/logs/install-$p.log" >&2; exit 1; }
    log "install $p: $(( $(date +%s) - t0 )) s"
  fi
  RUN="$RUN $p"
done
# compare3d.py needs only the standard library
CMP_PY=/usr/bin/python3
[ -x "$CMP_PY" ] || CMP_PY="$PY"

# ---- 3. lepp-bench and the input, written once ----
log "cargo build --release -p lepp-bench --bin lepp-bench"
cargo build --release -p lepp-bench --bin lepp-bench
BENCH="${CARGO_TARGET_DIR:-$ROOT/target}/release/lepp-bench"
INPUT="$WORK/kuhn_n$N.bin"
"$BENCH" bisection3d --write-input "$INPUT" --n "$N"

# ---- 4. peers: one fresh process per peer and workload ----
FAILED=""
if [ "${SKIP_PEERS:-0}" = 1 ]; then
  log "peers: skipped (SKIP_PEERS=1), reusing $WORK/out/*.json"
else
  for p in $RUN; do
    case "$p" in skfem|ngsolve) reps=3 ;; *) reps=1 ;; esac
    [ "$SMOKE" = 1 ] && reps=1
    reps="${PEER_REPS:-$reps}"
    for w in $WORKLOADS; do
      out="$WORK/out/$p-$w.json"
      rm -f "$out"
      log "peer $p $w n=$N reps=$reps (log $WORK/logs/$p-$w.log)"
      t0=$(date +%s)
      rc=0
      (cd "$WORK" && "$(python_of "$p")" "$HERE/peers3d.py" "$p" "$w" "$INPUT" "$out" --reps "$reps" \
          > "logs/$p-$w.log" 2>&1) || rc=$?
      if [ "$rc" != 0 ]; then
        echo "ERROR: peer $p $w failed rc=$rc; tail of $WORK/logs/$p-$w.log:" >&2
        tail -15 "$WORK/logs/$p-$w.log" >&2
        FAILED="$FAILED $p/$w"
        continue
      fi
      log "peer $p $w: $(( $(date +%s) - t0 )) s"
    done
  done
fi

# ---- 5. lepp ----
LEPP_RC=0
if [ "${SKIP_LEPP:-0}" = 1 ]; then
  log "lepp: skipped (SKIP_LEPP=1), using existing $LEPP_JSON"
else
  rm -f "$LEPP_JSON"
  reps="${LEPP_REPS:-5}"
  [ "$SMOKE" = 1 ] && reps="${LEPP_REPS:-1}"
  log "lepp-bench bisection3d --input $INPUT --reps $reps"
  "$BENCH" bisection3d --input "$INPUT" --json "$LEPP_JSON" --reps "$reps" > "$WORK/logs/lepp.log" 2>&1 || LEPP_RC=$?
  cat /proc/loadavg > "$PB/lepp3d.load" 2>/dev/null || true
  cat "$WORK/logs/lepp.log"
  if [ "$LEPP_RC" != 0 ]; then
    echo "ERROR: lepp-bench bisection3d failed (rc=$LEPP_RC)" >&2
    rm -f "$LEPP_JSON"
  fi
fi

# ---- 6. report ----
CMP_ARGS=(--peers-dir "$WORK/out" --peers $RUN --lepp "$LEPP_JSON" --lepp-load "$PB/lepp3d.load"
          --markdown "$PB/refinement3d.md")
[ "${STRICT:-0}" = 1 ] && CMP_ARGS+=(--strict)
[ "$SMOKE" = 1 ] && CMP_ARGS+=(--title-note "SMOKE run, n = 8: adapter check, the numbers mean nothing")
[ "$QUICK" = 1 ] && [ "$SMOKE" != 1 ] && CMP_ARGS+=(--title-note "QUICK run, n = 20")
CMP_RC=0
"$CMP_PY" "$HERE/compare3d.py" "${CMP_ARGS[@]}" || CMP_RC=$?
if [ -n "$FAILED" ]; then echo "ERROR: peer runs failed:$FAILED" >&2; exit 1; fi
[ "$LEPP_RC" = 0 ] || exit 1
exit "$CMP_RC"
