#!/usr/bin/env bash
# The scaling table of lepp_mpi_refine on this machine (docs/mpi.md):
# 1, 2 and 4 ranks on a random Delaunay mesh of about 250,000 triangles;
# rounds per refine, splits and bytes exchanged, the refine's time (the
# slowest rank, median of REPEAT=5) and root's serial lepp_mesh_refine of the same
# marks. With METIS when metis.h is there, else the coordinate bisection.
#
#   bash bench/mpi/run.sh                 # about a minute on 2 cores
#   POINTS=500000 NP="1 2 4 8" bash bench/mpi/run.sh
#
# More ranks than cores are oversubscribed: then the times measure the
# machine's sharing, not lepp (the rounds and bytes do not depend on it).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
POINTS=${POINTS:-125000}
NP=${NP:-"1 2 4"}
command -v mpicc >/dev/null || { echo "SKIPPED: mpicc not found (Debian: libopenmpi-dev openmpi-bin)" >&2; exit 0; }
cargo build --release --quiet -p lepp-capi
OUT=${CARGO_TARGET_DIR:-$ROOT/target}/bench-mpi
mkdir -p "$OUT"
METIS=()
PARTITIONER="coordinate bisection"
if echo '#include <metis.h>' | mpicc -E - >/dev/null 2>&1; then METIS=(-DLEPP_WITH_METIS -lmetis) PARTITIONER=METIS; fi
mpicc -std=c11 -O2 -Wall -Wextra -Werror -Iinclude -Iffi-tests/mpi bench/mpi/bench_mpi.c mpi/lepp_mpi.c \
  "${METIS[@]}" "${CARGO_TARGET_DIR:-$ROOT/target}/release/liblepp.a" -lpthread -ldl -lm -o "$OUT/bench_mpi"
RUN=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && RUN+=(--allow-run-as-root)
echo "lepp_mpi_refine, random Delaunay mesh of $POINTS points, partitioner: $PARTITIONER; $(nproc) cores"
echo
echo "| ranks | marks | triangles after | rounds | splits sent | bytes sent | refine s (slowest rank) | serial refine s |"
echo "|---|---|---|---|---|---|---|---|"
for np in $NP; do
  timeout 600 "${RUN[@]}" -np "$np" "$OUT/bench_mpi" "$POINTS" "${REPEAT:-5}" | grep -v '^<!--'
done
