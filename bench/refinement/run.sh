#!/usr/bin/env bash
# Peer comparison for Lepp-bisection local refinement.
#
#   bash bench/refinement/run.sh          # from the repo root (or anywhere)
#
# Uses the shared peer harness (MFEM + scikit-fem via PyPI wheels) at
# ${LEPP_SHARED:-../shared}/peers/refinement (relative to the repo root), copies it
# to target/peer-bench/refinement/, installs the peer venvs there, generates the
# input meshes, exports them for lepp (target/peer-bench/inputs/), runs the peers and
# `lepp-bench bisection` (bench/src/bin/lepp-bench/), and prints the comparison (target/peer-bench/compare.md).
#
# Environment:
#   LEPP_SHARED=DIR        shared dir (default ../shared); harness is DIR/peers/refinement
#   LEPP_REQUIRE_SHARED=1  missing harness is an error (exit 1) instead of SKIPPED (exit 0)
#   PEERS="mfem skfem"     peers to run (scikit-fem's venv is always installed: it makes the inputs)
#   QUICK=1                skip workload d (10 rounds to ~11M triangles, ~30 min) for peers and lepp
#   SMOKE=1                adapter check only: install, gen, export, peers' SMOKE bench; no lepp
#   SKIP_INSTALL=1         don't install; use the venvs already in target/peer-bench/refinement/venvs
#   SKIP_PEERS=1           reuse the peers' existing out/*.json (no peer run)
#   SKIP_LEPP=1            don't build/run lepp; compare against an existing target/peer-bench/lepp.json
#   LEPP_THREADS="1 2"     thread counts lepp is timed at, in one process, taking turns run by run
#                          (default "1 2"; "1" alone: the speed-up target is not judged)
#   LEPP_REPS=R            fresh runs per lepp workload and thread count, median reported (default 11,
#                          lepp's whole run ~5 s; on a busy VM the median of a 1.0x speed-up came out
#                          0.73x-1.31x at 3 runs, 0.86x-1.05x at 7, 0.90x-1.02x at 21)
#   STRICT=1               exit 1 unless the targets PASS: 2 threads >= 1.7x 1 thread on a and b,
#                          >= 10x MFEM per new triangle at 2 threads on a and b (default: report only)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
HERE="$ROOT/bench/refinement"

. "$ROOT/bench/shared.sh" refinement
for f in install.sh common.py bench.py gen_meshes.py peer_mfem.py peer_skfem.py; do
  [ -f "$SRC/$f" ] || { echo "ERROR: $SRC/$f missing (incomplete harness)" >&2; exit 1; }
done

PB="$ROOT/target/peer-bench"
WORK="$PB/refinement"
INPUTS="$PB/inputs"
LEPP_JSON="$PB/lepp.json"
PEERS="${PEERS:-mfem skfem}"
LEPP_THREADS="${LEPP_THREADS:-1 2}"
QUICK="${QUICK:-0}"
SMOKE="${SMOKE:-0}"
if [ "$QUICK" = 1 ]; then SEL=abc; else SEL=abcd; fi
unset TAG   # bench.py appends $TAG to its out/ file name

export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 \
       NUMEXPR_NUM_THREADS=1 VECLIB_MAXIMUM_THREADS=1 RAYON_NUM_THREADS=1

ts() { date +%T; }
log() { echo "== $(ts) $*"; }

# ---- 1. copy the harness (shared dir is read-only; copies must be writable) ----
mkdir -p "$WORK/logs" "$WORK/out" "$INPUTS"
for f in "$SRC"/*.py "$SRC"/*.sh "$SRC"/*.md; do
  [ -f "$f" ] || continue
  case "$f" in *.sh) mode=0755 ;; *) mode=0644 ;; esac
  install -m "$mode" "$f" "$WORK/"
done
log "harness $SRC -> $WORK"

# ---- 2. venvs (wheels only, via the harness' install.sh) ----
modname() { case "$1" in mfem) echo mfem.ser ;; skfem) echo skfem ;; ngsolve) echo ngsolve ;;
                          gmsh) echo gmsh ;; dolfinx) echo dolfinx_solver ;; *) echo "$1" ;; esac; }
venv_ok() { [ -x "$WORK/venvs/$1/bin/python" ] && "$WORK/venvs/$1/bin/python" -c "import numpy, $(modname "$1")" >/dev/null 2>&1; }
NEED="skfem"
for p in $PEERS; do case " $NEED " in *" $p "*) ;; *) NEED="$NEED $p" ;; esac; done
for p in $NEED; do
  [ -f "$WORK/peer_$p.py" ] || { echo "ERROR: unknown peer '$p' (no peer_$p.py in harness)" >&2; exit 1; }
  if [ "${SKIP_INSTALL:-0}" = 1 ]; then
    venv_ok "$p" || { echo "ERROR: SKIP_INSTALL=1 but venv $WORK/venvs/$p is missing/broken" >&2; exit 1; }
    log "install $p: skipped (SKIP_INSTALL=1)"
  elif venv_ok "$p"; then
    log "install $p: reusing existing venv"
  else
    log "install $p (pip --only-binary=:all:, log $WORK/logs/install-$p.log)"
    t0=$(date +%s)
    (cd "$WORK" && ./install.sh "$p")
    venv_ok "$p" || { echo "ERROR: install of $p failed, see $WORK/logs/install-$p.log" >&2; tail -20 "$WORK/logs/install-$p.log" >&2 || true; exit 1; }
    log "install $p: $(( $(date +%s) - t0 )) s"
  fi
done

# /usr/bin/time -v for peak RSS
if [ ! -x /usr/bin/time ] && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
  log "installing Debian 'time' for peak RSS"
  apt-get install -y time >/dev/null 2>&1 || (apt-get update >/dev/null 2>&1 && apt-get install -y time >/dev/null 2>&1) || true
fi
if [ -x /usr/bin/time ] && /usr/bin/time -v true >/dev/null 2>&1; then
  TIMEV_OK=1
else
  TIMEV_OK=0; echo "WARNING: /usr/bin/time -v unavailable: no peak RSS" >&2
fi
timev() { # OUTFILE cmd...
  local out=$1; shift
  if [ "$TIMEV_OK" = 1 ]; then /usr/bin/time -v -o "$out" "$@"; else rm -f "$out"; "$@"; fi
}
rss() { [ -f "$1" ] && grep -h 'Maximum resident' "$1" | sed 's/.*: *//;s/$/ kB/' || echo "n/a"; }

# ---- 3. input meshes + lepp export ----
log "gen_meshes.py (log $WORK/logs/gen_meshes.log)"
(cd "$WORK" && venvs/skfem/bin/python gen_meshes.py > logs/gen_meshes.log 2>&1) \
  || { cat "$WORK/logs/gen_meshes.log" >&2; exit 1; }
log "export_inputs.py -> $INPUTS"
"$WORK/venvs/skfem/bin/python" "$HERE/export_inputs.py" --harness "$WORK" --out "$INPUTS"

# ---- 4. peers ----
if [ "$SMOKE" = 1 ]; then
  for p in $PEERS; do
    log "SMOKE $p"
    (cd "$WORK" && SMOKE=1 "venvs/$p/bin/python" bench.py "$p" "$SEL")
  done
  log "SMOKE done (no lepp run; results in $WORK/out/*_smoke.json)"
  exit 0
fi
if [ "${SKIP_PEERS:-0}" = 1 ]; then
  log "peers: skipped (SKIP_PEERS=1), reusing $WORK/out/*.json"
else
  for p in $PEERS; do
    log "peer $p workloads=$SEL (log $WORK/logs/run_$p.log)"
    rm -f "$WORK/out/$p.json"
    t0=$(date +%s)
    rc=0
    (cd "$WORK" && timev "logs/time_$p.txt" "venvs/$p/bin/python" bench.py "$p" "$SEL" \
        > "logs/run_$p.log" 2> "logs/run_$p.err") || rc=$?
    if [ "$rc" != 0 ]; then
      echo "ERROR: peer $p failed rc=$rc; tail of $WORK/logs/run_$p.err:" >&2
      tail -20 "$WORK/logs/run_$p.err" >&2; exit 1
    fi
    log "peer $p: $(( $(date +%s) - t0 )) s, peak RSS $(rss "$WORK/logs/time_$p.txt")"
  done
fi

# ---- 5. lepp ----
LEPP_RC=0
if [ "${SKIP_LEPP:-0}" = 1 ]; then
  log "lepp: skipped (SKIP_LEPP=1), using existing $LEPP_JSON"
else
  rm -f "$LEPP_JSON"
  # all thread counts in one process: their runs alternate, so noise hits them alike
  LEPP_ARGS=(bisection --input "$INPUTS" --json "$LEPP_JSON" --threads "$(echo $LEPP_THREADS | tr ' ' ',')")
  LEPP_ARGS+=(--reps "${LEPP_REPS:-11}")
  [ "$QUICK" = 1 ] && LEPP_ARGS+=(--skip-d)
  log "cargo build --release -p lepp-bench --bin lepp-bench"
  if cargo build --release -p lepp-bench --bin lepp-bench; then
    log "cargo run --release -p lepp-bench --bin lepp-bench -- ${LEPP_ARGS[*]}"
    t0=$(date +%s)
    # built above, so the time -v peak RSS is lepp's (cargo's own few tens of MB aside)
    timev "$PB/time_lepp.txt" cargo run --release --quiet -p lepp-bench --bin lepp-bench -- "${LEPP_ARGS[@]}" || LEPP_RC=$?
    log "lepp: rc=$LEPP_RC $(( $(date +%s) - t0 )) s, peak RSS $(rss "$PB/time_lepp.txt")"
  else
    LEPP_RC=$?
  fi
  if [ "$LEPP_RC" != 0 ]; then
    echo "ERROR: lepp-bench bisection failed (rc=$LEPP_RC); comparing peers only" >&2
    rm -f "$LEPP_JSON"
  fi
fi

# ---- 6. compare ----
CMP_ARGS=(--peers-dir "$WORK/out" --peers $PEERS --lepp "$LEPP_JSON"
          --time-dir "$WORK/logs" --lepp-time "$PB/time_lepp.txt" --markdown "$PB/compare.md")
[ "${STRICT:-0}" = 1 ] && CMP_ARGS+=(--strict)
CMP_RC=0
"$WORK/venvs/skfem/bin/python" "$HERE/compare.py" "${CMP_ARGS[@]}" || CMP_RC=$?
[ "$LEPP_RC" = 0 ] || exit 1
exit "$CMP_RC"
