#!/usr/bin/env bash
# The MPI layer (mpi/lepp_mpi.c, include/lepp_mpi.h) on 1, 2, 3 and 4 ranks:
# ffi-tests/mpi/test_mpi.c (partitioned refinement = serial refinement,
# interfaces, numbering, bad input), built with the geometric partitioner and
# with METIS, and once under ASan/UBSan; a run with a planted wrong mark that
# must fail; and the PETSc
# example examples-c/poisson_lshape_mpi.c on 3 ranks. Run by scripts/test.sh.
#
# Needs mpicc/mpirun (Debian: libopenmpi-dev openmpi-bin), METIS
# (libmetis-dev) and PETSc (petsc-dev). A missing one is a loud SKIPPED, or a
# failure with LEPP_REQUIRE_ALL=1 (CI). Every run has a time limit
# (MPI_TIMEOUT seconds, default 120): a hang is a failure, not a stuck CI.
#
#   bash scripts/mpi-test.sh                 # all of it (about 20 s on 2 cores)
#   NP="2 3" bash scripts/mpi-test.sh        # other rank counts
#   MPICC=mpicc.mpich MPIRUN=mpirun.mpich bash scripts/mpi-test.sh   # another MPI
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
NP=${NP:-"1 2 3 4"}
TIMEOUT=${MPI_TIMEOUT:-120}
PASSED=0
FAILED=0
pass() { PASSED=$((PASSED + 1)); echo "mpi-test: ok   $*"; }
fail() { FAILED=$((FAILED + 1)); echo "mpi-test: FAIL $*"; }

# missing TOOL WHAT PACKAGE: a loud skip, or a failure under LEPP_REQUIRE_ALL=1.
missing() {
  if [ "${LEPP_REQUIRE_ALL:-}" = 1 ]; then
    fail "$2: $1 not found and LEPP_REQUIRE_ALL=1 (Debian: apt-get install -y $3)"
  else
    printf '\n*** SKIPPED: %s: %s not found. Install it (Debian: apt-get install -y %s)\n*** or set LEPP_REQUIRE_ALL=1 to make this fail.\n\n' "$2" "$1" "$3"
  fi
}

finish() {
  echo "mpi-test: $PASSED passed, $FAILED failed"
  [ "$FAILED" = 0 ]
  exit
}

MPICC=${MPICC:-mpicc}
MPIRUN_CMD=${MPIRUN:-mpirun}
if ! command -v "$MPICC" >/dev/null || ! command -v "$MPIRUN_CMD" >/dev/null; then
  missing "$MPICC or $MPIRUN_CMD" "the MPI tests" "libopenmpi-dev openmpi-bin"
  finish
fi

# OpenMPI refuses root unless told, and more ranks than cores unless told.
# (-x VAR: OpenMPI passes only the variables it is told to; MPICH passes all.)
if "$MPIRUN_CMD" --version 2>/dev/null | grep -qi "open mpi"; then
  MPIRUN=("$MPIRUN_CMD" --oversubscribe)
  if [ "$(id -u)" -eq 0 ]; then MPIRUN+=(--allow-run-as-root); fi
  PASS_ENV=(-x LEPP_MPI_TEST_PLANT_WRONG_MARK)
  ASAN_ENV=(-x ASAN_OPTIONS)
else
  MPIRUN=("$MPIRUN_CMD")
  PASS_ENV=()
  ASAN_ENV=()
fi

# The C library the programs link (default features, as a user builds it).
if ! cargo build --release --quiet -p lepp-capi; then
  fail "cargo build --release -p lepp-capi"
  finish
fi
LIB=$TARGET/release/liblepp.a
WORK=$(mktemp -d "${TMPDIR:-/tmp}/lepp-mpi-test.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
CFLAGS=(-std=c11 -O2 -Wall -Wextra -Wpedantic -Werror -I"$ROOT/include" -I"$ROOT/ffi-tests/mpi")
LIBS=("$LIB" -lpthread -ldl -lm)

# build NAME SOURCES... [-- EXTRA FLAGS]
build() {
  local name=$1
  shift
  if "$MPICC" "${CFLAGS[@]}" "$@" "${LIBS[@]}" -o "$WORK/$name" 2>"$WORK/$name.log"; then
    pass "build $name"
    return 0
  fi
  cat "$WORK/$name.log"
  fail "build $name"
  return 1
}

# run LABEL NP PROGRAM ARGS...: under timeout, the output kept in $WORK/LABEL.out.
run() {
  local label=$1 np=$2
  shift 2
  local t=$SECONDS
  timeout --kill-after=10 "$TIMEOUT" "${MPIRUN[@]}" -np "$np" "$@" >"$WORK/$label.out" 2>&1
  local rc=$?
  [ "$rc" = 124 ] && echo "mpi-test: $label: TIMED OUT after $TIMEOUT s" >>"$WORK/$label.out"
  echo "  ($label: exit $rc, $((SECONDS - t)) s)"
  return "$rc"
}

SHARED=${LEPP_SHARED:-$ROOT/../shared}/data/meshes

# 1. test_mpi with the geometric partitioner and with METIS.
VARIANTS=(rcb)
build test_mpi_rcb "$ROOT/ffi-tests/mpi/test_mpi.c" "$ROOT/mpi/lepp_mpi.c" || VARIANTS=()
if echo '#include <metis.h>' | "$MPICC" -E - >/dev/null 2>&1; then
  build test_mpi_metis -DLEPP_WITH_METIS "$ROOT/ffi-tests/mpi/test_mpi.c" "$ROOT/mpi/lepp_mpi.c" -lmetis &&
    VARIANTS+=(metis)
else
  missing "metis.h" "the METIS partitioner" "libmetis-dev"
fi
for v in "${VARIANTS[@]}"; do
  for np in $NP; do
    label="test_mpi_${v}_np$np"
    if run "$label" "$np" "$WORK/test_mpi_$v" "$SHARED"; then rc=0; else rc=$?; fi
    # The round counts, bytes and times of each step, for the log.
    grep -E "^case|step [0-9]+ \(|SKIPPED|FAIL|\[rank|^mpi " "$WORK/$label.out" | sed 's/^/    /'
    if [ "$rc" = 0 ] && grep -q "^mpi ($np ranks.*: [0-9]* passed, 0 failed" "$WORK/$label.out"; then
      pass "$label"
    else
      tail -n 40 "$WORK/$label.out"
      fail "$label"
    fi
  done
done

# 1b. Under AddressSanitizer and UBSan on 3 ranks (leak checking off: OpenMPI
#     itself leaks at exit; the layer's own allocations were checked by hand).
if build test_mpi_asan -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer \
  "$ROOT/ffi-tests/mpi/test_mpi.c" "$ROOT/mpi/lepp_mpi.c"; then
  label=test_mpi_asan_np3
  export ASAN_OPTIONS=detect_leaks=0
  if run "$label" 3 "${ASAN_ENV[@]}" "$WORK/test_mpi_asan" "$SHARED"; then rc=0; else rc=$?; fi
  unset ASAN_OPTIONS
  if [ "$rc" = 0 ] && grep -q "^mpi (3 ranks.*: [0-9]* passed, 0 failed" "$WORK/$label.out" &&
    ! grep -qE "ERROR: AddressSanitizer|runtime error" "$WORK/$label.out"; then
    pass "$label"
  else
    grep -E -A20 "ERROR: AddressSanitizer|runtime error" "$WORK/$label.out" | head -40
    tail -n 20 "$WORK/$label.out"
    fail "$label"
  fi
fi

# 2. The comparison can fail: a wrong mark on one rank must be caught.
if [ "${#VARIANTS[@]}" -gt 0 ]; then
  label=planted_wrong_mark_np2
  export LEPP_MPI_TEST_PLANT_WRONG_MARK=1
  if run "$label" 2 "${PASS_ENV[@]}" "$WORK/test_mpi_rcb" "$SHARED"; then rc=0; else rc=$?; fi
  unset LEPP_MPI_TEST_PLANT_WRONG_MARK
  if [ "$rc" != 0 ] && [ "$rc" != 124 ] && grep -q "^FAIL .*gathered parts = serial" "$WORK/$label.out"; then
    pass "$label: a wrong mark on one rank makes the comparison fail"
  else
    tail -n 40 "$WORK/$label.out"
    fail "$label: a planted wrong mark went unnoticed (exit $rc)"
  fi
fi

# 3. The PETSc example: the adaptive L-shape loop on 3 ranks.
if pkg-config --exists PETSc 2>/dev/null; then
  # shellcheck disable=SC2046 # pkg-config's flags are meant to split into words
  if build poisson_lshape_mpi "$ROOT/examples-c/poisson_lshape_mpi.c" "$ROOT/mpi/lepp_mpi.c" \
    $(pkg-config --cflags --libs PETSc); then
    label=poisson_lshape_mpi_np3
    if run "$label" 3 "$WORK/poisson_lshape_mpi" 20000; then rc=0; else rc=$?; fi
    sed 's/^/    /' "$WORK/$label.out" | grep -vE "^    (WARNING|--)" | tail -n 30
    if [ "$rc" = 0 ] && grep -q "all checks passed" "$WORK/$label.out"; then
      pass "$label"
    else
      fail "$label"
    fi
  fi
else
  missing "PETSc (pkg-config PETSc)" "the PETSc example" "petsc-dev"
fi

finish
