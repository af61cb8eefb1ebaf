#!/usr/bin/env bash
# Instructions per new triangle of Lepp-Bisection (the refinement issue's
# table), measured through the public C ABI: count.c built against
# target/release/liblepp.a and run under callgrind, collecting only inside
# lepp_mesh_refine (marking and construction excluded). Deterministic: the
# same library gives the same counts on every machine of one architecture.
#
#   bash bench/instructions/run.sh          # builds the library first
#   LIB=path/to/liblepp.a bash bench/instructions/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v valgrind >/dev/null || { echo "SKIPPED: valgrind is not installed"; exit 0; }
if [ -z "${LIB:-}" ]; then
  cargo build --release -q -p lepp-capi
  LIB="${CARGO_TARGET_DIR:-target}/release/liblepp.a"
fi
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
cc -O2 -std=c11 -Iinclude bench/instructions/count.c "$LIB" -lpthread -ldl -lm -o "$OUT/count"
echo "| workload | triangles in | new triangles | instructions in lepp_mesh_refine | per new triangle |"
echo "|---|---:|---:|---:|---:|"
for w in a b c; do
  line=$(valgrind --tool=callgrind --collect-atstart=no --toggle-collect=lepp_mesh_refine \
    --callgrind-out-file="$OUT/cg.$w" "$OUT/count" "$w" 2>"$OUT/err.$w")
  read -r _ before after <<<"$line"
  ir=$(grep -o 'Collected : [0-9]*' "$OUT/err.$w" | grep -o '[0-9]*$')
  new=$((after - before))
  printf '| %s | %d | %d | %d | %d |\n' "$w" "$before" "$new" "$ir" $(( (ir + new / 2) / new ))
done
