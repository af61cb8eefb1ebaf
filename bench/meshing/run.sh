#!/usr/bin/env bash
# Lepp-Delaunay against the peer meshing benchmark (Triangle, CGAL, spade).
#
#   bash bench/meshing/run.sh            # from anywhere
#
# Copies the shared harness ${LEPP_SHARED:-../shared}/peers/meshing (relative to the
# repo root) to target/peer-bench/meshing/, installs and builds what it needs the way
# its own run.sh does (apt libcgal-dev if missing, a venv with requirements.txt,
# triangle/build.sh for the C builds of Triangle 1.6, g++ for cgal_bench.cpp, cargo for
# spade-bench), generates its inputs, builds `lepp-bench`, then compare.py runs the peers and
# lepp's three strategies on the same inputs in the same run, checks every output with
# the harness's check_mesh.py and prints the table with ratios and PASS/FAIL
# (target/peer-bench/meshing/compare.md, compare.json).
#
# Environment:
#   LEPP_SHARED=DIR        shared dir (default ../shared)
#   LEPP_REQUIRE_SHARED=1  a missing harness is an error (exit 1) instead of SKIPPED (exit 0)
#   RUNS=3                 processes per configuration (medians)
#   ONLY=NAME              one workload (see WORKLOADS in bench/src/bin/lepp-bench/delaunay.rs)
#   SKIP_INSTALL=1         reuse the venv and peer builds already in target/peer-bench/meshing
#   REUSE_PEERS=1          run only lepp; the peers' rows come from the last full run
#                          (target/peer-bench/meshing/peers.json, saved by every full run)
#   STRICT=1               exit 1 when a target FAILs (default: report only)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
HERE="$ROOT/bench/meshing"
. "$ROOT/bench/shared.sh" meshing

W="$ROOT/target/peer-bench/meshing"
mkdir -p "$W"
# The shared dir is read-only: work on a copy (keep our venv, builds and outputs).
(cd "$SRC" && tar --exclude=.venv --exclude=results --exclude=logs --exclude=target -cf - .) | (cd "$W" && tar xf -)
# The copy of the spade harness lies under lepp's workspace (target/ is in
# it), and cargo refuses a package that a parent Cargo.toml's [workspace]
# does not list ("current package believes it's in a workspace when it's
# not"): an empty [workspace] table makes the copy a workspace of its own.
grep -q '^\[workspace\]' "$W/spade-bench/Cargo.toml" ||
  printf '\n# Added by bench/meshing/run.sh: a workspace of its own, not lepp'"'"'s.\n[workspace]\n' >>"$W/spade-bench/Cargo.toml"
cd "$W"
mkdir -p logs

if [ "${SKIP_INSTALL:-0}" != 1 ]; then
  need=()
  dpkg -s libcgal-dev >/dev/null 2>&1 || need+=(libcgal-dev libgmp-dev libmpfr-dev libboost-dev)
  command -v gcc >/dev/null 2>&1 || need+=(gcc)
  command -v g++ >/dev/null 2>&1 || need+=(g++)
  [ -x /usr/bin/time ] || need+=(time)
  python3 -c 'import ensurepip' >/dev/null 2>&1 || need+=(python3-venv)
  if [ ${#need[@]} -gt 0 ]; then
    if [ "$(id -u)" != 0 ]; then echo "need root to apt-get install ${need[*]}" >&2; exit 1; fi
    apt-get update >logs/apt_update.log 2>&1
    apt-get install -y --no-install-recommends "${need[@]}" >logs/apt_install.log 2>&1
  fi
  [ -x .venv/bin/python ] || python3 -m venv .venv
  .venv/bin/pip install -q -r requirements.txt
  echo "== build peers"
  bash triangle/build.sh
  [ cgal/cgal_bench -nt cgal/cgal_bench.cpp ] ||
    g++ -O2 -DNDEBUG -std=c++17 -o cgal/cgal_bench cgal/cgal_bench.cpp -lgmp -lmpfr
  (cd spade-bench && CARGO_TARGET_DIR=target cargo build --release --locked -q)
fi
for b in triangle/tri_c_bench cgal/cgal_bench spade-bench/target/release/spade-bench; do
  [ -x "$b" ] || { echo "missing peer build $W/$b (run without SKIP_INSTALL)" >&2; exit 1; }
done

echo "== inputs"
.venv/bin/python gen_inputs.py >logs/gen_inputs.log

echo "== build lepp"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
(cd "$ROOT" && cargo build --release -q -p lepp-bench --bin lepp-bench)
LEPP="$CARGO_TARGET_DIR/release/lepp-bench"

echo "== run and compare"
STATUS=0
REUSE=()
if [ "${REUSE_PEERS:-0}" = 1 ]; then
  [ -f "$W/peers.json" ] || { echo "REUSE_PEERS=1: no $W/peers.json (run once without it)" >&2; exit 1; }
  REUSE=(--reuse-peers "$W/peers.json")
fi
.venv/bin/python "$HERE/compare.py" --harness "$W" --lepp "$LEPP" --runs "${RUNS:-3}" ${ONLY:+--only "$ONLY"} \
  ${REUSE[@]+"${REUSE[@]}"} --md "$W/compare.md" --json "$W/compare.json" || STATUS=$?
# A full run (all workloads, peers measured) is the reference for REUSE_PEERS=1.
if [ "${REUSE_PEERS:-0}" != 1 ] && [ -z "${ONLY:-}" ] && [ -f "$W/compare.json" ]; then
  cp "$W/compare.json" "$W/peers.json"
fi
if [ "$STATUS" = 3 ]; then
  echo "some targets FAIL (see above)"
  [ "${STRICT:-0}" = 1 ] && exit 1
  exit 0
fi
exit "$STATUS"
