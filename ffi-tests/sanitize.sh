#!/usr/bin/env bash
# Runs the C (and C++) tests of the C API under AddressSanitizer + UBSan
# (with LeakSanitizer) and, when valgrind is installed, under Valgrind's
# memcheck; the thread test also under ThreadSanitizer and Valgrind's
# Helgrind (with the explained suppressions of ffi-tests/helgrind.supp).
# Links the static library, so what is checked is the very archive users
# link, plus the test exports (the `test-exports` feature, lepp_debug_panic,
# for the panic-boundary tests). Exits non-zero on any report. A race planted
# in the thread test (-DLEPP_PLANT_RACE) must be reported by ThreadSanitizer
# and by Helgrind: a detector that stays silent fails the script too.
#
#   ffi-tests/sanitize.sh            # debug build of liblepp.a
#   PROFILE=release ffi-tests/sanitize.sh
#   LEPP_REQUIRE_ALL=1 ...           # a missing valgrind is an error (CI)
#
# Honours CC, CXX and CARGO_TARGET_DIR (builds in its test-exports/).
set -euo pipefail

cd "$(dirname "$0")/.."
PROFILE=${PROFILE:-debug}
CC=${CC:-cc}
CXX=${CXX:-c++}
# With the test exports (lepp_debug_panic), for the panic-boundary tests; the
# archive is otherwise the one users link. In a directory of its own: cargo
# writes liblepp.a under one name whatever the features.
TARGET_DIR=${CARGO_TARGET_DIR:-target}/test-exports
export CARGO_TARGET_DIR=$TARGET_DIR
if [ "$PROFILE" = release ]; then
    cargo build --lib --release --features lepp-capi/test-exports
else
    cargo build --lib --features lepp-capi/test-exports
fi
LIB="$TARGET_DIR/$PROFILE/liblepp.a"
[ -f "$LIB" ] || { echo "sanitize.sh: $LIB not found" >&2; exit 1; }

OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

LIBS=(-lpthread -ldl -lm)
CFLAGS=(-std=c11 -Wall -Wextra -Wpedantic -Werror -g -O1 -fno-omit-frame-pointer -Iinclude -DLEPP_TEST_EXPORTS)
CXXFLAGS=(-std=c++17 -Wall -Wextra -Wpedantic -Wshadow -Werror -g -O1 -fno-omit-frame-pointer -Iinclude -DLEPP_TEST_EXPORTS)
SAN=(-fsanitize=address,undefined -fno-sanitize-recover=all)

# Rust prints a backtrace for the deliberate panic of the boundary test when
# RUST_BACKTRACE is set; it is expected output, but long.
export RUST_BACKTRACE=0
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0:exitcode=86:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=87
export TSAN_OPTIONS=halt_on_error=1:exitcode=88

failures=0

# Runs "$@", which must FAIL with a report matching $2 that names
# planted_writer (test_threads.c built with -DLEPP_PLANT_RACE): the proof
# that the race detector is running and watching.
expect_race() {
    local name=$1 pattern=$2 status
    shift 2
    local start=$SECONDS
    echo "== $name"
    if "$@" > "$OUT/$name.log" 2>&1; then
        echo "FAILED ($name): exit 0, the planted race was not reported:"
        cat "$OUT/$name.log"
        failures=$((failures + 1))
        return
    else
        status=$?
    fi
    if grep -q "$pattern" "$OUT/$name.log" && grep -q planted_writer "$OUT/$name.log"; then
        echo "reported, as it must be: $(grep -c "$pattern" "$OUT/$name.log") \"$pattern\" in planted_writer, exit $status ($((SECONDS - start)) s)"
    else
        echo "FAILED ($name, exit $status): no \"$pattern\" report in planted_writer:"
        cat "$OUT/$name.log"
        failures=$((failures + 1))
    fi
}

run() {
    local name=$1
    shift
    local start=$SECONDS
    echo "== $name"
    if "$@" > "$OUT/$name.log" 2>&1; then
        echo "$(tail -n 1 "$OUT/$name.log") ($((SECONDS - start)) s)"
    else
        echo "FAILED ($name, exit $?):"
        cat "$OUT/$name.log"
        failures=$((failures + 1))
    fi
}

# AddressSanitizer + UndefinedBehaviorSanitizer.
"$CC" "${CFLAGS[@]}" "${SAN[@]}" ffi-tests/test_api.c "$LIB" "${LIBS[@]}" -o "$OUT/api-asan"
"$CC" "${CFLAGS[@]}" "${SAN[@]}" -pthread ffi-tests/test_threads.c "$LIB" "${LIBS[@]}" -o "$OUT/threads-asan"
"$CC" "${CFLAGS[@]}" "${SAN[@]}" ffi-tests/test_pslg.c "$LIB" "${LIBS[@]}" -o "$OUT/pslg-asan"
"$CC" "${CFLAGS[@]}" "${SAN[@]}" ffi-tests/test_hostile.c "$LIB" "${LIBS[@]}" -o "$OUT/hostile-asan"
"$CC" "${CFLAGS[@]}" "${SAN[@]}" ffi-tests/test_budget.c "$LIB" "${LIBS[@]}" -o "$OUT/budget-asan"
"$CC" "${CFLAGS[@]}" "${SAN[@]}" ffi-tests/test_coarsen.c "$LIB" "${LIBS[@]}" -o "$OUT/coarsen-asan"
"$CC" "${CFLAGS[@]}" "${SAN[@]}" ffi-tests/test_partition.c "$LIB" "${LIBS[@]}" -o "$OUT/partition-asan"
"$CC" "${CFLAGS[@]}" "${SAN[@]}" ffi-tests/test_tetmesh.c "$LIB" "${LIBS[@]}" -o "$OUT/tetmesh-asan"
run "test_api (asan+ubsan)" "$OUT/api-asan"
run "test_pslg (asan+ubsan)" "$OUT/pslg-asan"
run "test_threads (asan+ubsan)" "$OUT/threads-asan"
run "test_hostile (asan+ubsan)" "$OUT/hostile-asan"
run "test_budget (asan+ubsan)" "$OUT/budget-asan"
run "test_coarsen (asan+ubsan)" "$OUT/coarsen-asan"
run "test_partition (asan+ubsan)" "$OUT/partition-asan"
run "test_tetmesh (asan+ubsan)" "$OUT/tetmesh-asan"
if command -v "$CXX" > /dev/null 2>&1; then
    "$CXX" "${CXXFLAGS[@]}" "${SAN[@]}" ffi-tests/test_cpp.cpp "$LIB" "${LIBS[@]}" -o "$OUT/cpp-asan"
    run "test_cpp (asan+ubsan)" "$OUT/cpp-asan"
fi

# ThreadSanitizer on the thread test (the C side is instrumented; lepp's
# Rust code is not, so this checks the documented sharing rules from C, and
# sees lepp's own threads only through the pthread calls it intercepts). Then
# the planted race, which it must report.
if "$CC" "${CFLAGS[@]}" -fsanitize=thread -pthread ffi-tests/test_threads.c "$LIB" "${LIBS[@]}" \
    -o "$OUT/threads-tsan" 2> "$OUT/tsan-build.log"; then
    "$CC" "${CFLAGS[@]}" -DLEPP_PLANT_RACE -fsanitize=thread -pthread ffi-tests/test_threads.c "$LIB" "${LIBS[@]}" \
        -o "$OUT/plant-tsan"
    run "test_threads (tsan)" "$OUT/threads-tsan"
    expect_race "planted race (tsan)" "WARNING: ThreadSanitizer: data race" "$OUT/plant-tsan"
else
    echo "== test_threads (tsan): SKIPPED, the compiler cannot build with -fsanitize=thread:"
    cat "$OUT/tsan-build.log"
    if [ "${LEPP_REQUIRE_ALL:-0}" = 1 ]; then
        echo "sanitize.sh: LEPP_REQUIRE_ALL=1 and ThreadSanitizer is missing" >&2
        exit 1
    fi
fi

# Valgrind memcheck on uninstrumented builds.
if command -v valgrind > /dev/null 2>&1; then
    # The thread test under Valgrind links the release archive (optimised,
    # with line tables; the same sources and features): its calls of 20,000+
    # marks are about ten times slower in the debug build, which Valgrind
    # slows about fifty times more (memcheck near 3 minutes, Helgrind near 2).
    if [ "$PROFILE" = release ]; then
        REL_LIB=$LIB
    else
        cargo build --lib --release --features lepp-capi/test-exports
        REL_LIB="$TARGET_DIR/release/liblepp.a"
    fi
    VG=(valgrind --quiet --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect
        --show-leak-kinds=definite,indirect --track-origins=yes)
    "$CC" "${CFLAGS[@]}" ffi-tests/test_api.c "$LIB" "${LIBS[@]}" -o "$OUT/api"
    "$CC" "${CFLAGS[@]}" -pthread ffi-tests/test_threads.c "$REL_LIB" "${LIBS[@]}" -o "$OUT/threads"
    "$CC" "${CFLAGS[@]}" -DLEPP_PLANT_RACE -pthread ffi-tests/test_threads.c "$REL_LIB" "${LIBS[@]}" -o "$OUT/plant"
    "$CC" "${CFLAGS[@]}" ffi-tests/test_pslg.c "$LIB" "${LIBS[@]}" -o "$OUT/pslg"
    "$CC" "${CFLAGS[@]}" ffi-tests/test_hostile.c "$LIB" "${LIBS[@]}" -o "$OUT/hostile"
    "$CC" "${CFLAGS[@]}" ffi-tests/test_budget.c "$LIB" "${LIBS[@]}" -o "$OUT/budget"
    "$CC" "${CFLAGS[@]}" ffi-tests/test_coarsen.c "$LIB" "${LIBS[@]}" -o "$OUT/coarsen"
    "$CC" "${CFLAGS[@]}" ffi-tests/test_partition.c "$LIB" "${LIBS[@]}" -o "$OUT/partition"
    "$CC" "${CFLAGS[@]}" ffi-tests/test_tetmesh.c "$LIB" "${LIBS[@]}" -o "$OUT/tetmesh"
    "$CC" "${CFLAGS[@]}" ffi-tests/test_partition.c "$REL_LIB" "${LIBS[@]}" -o "$OUT/partition-release"
    run "test_api (valgrind)" "${VG[@]}" "$OUT/api"
    run "test_pslg (valgrind)" "${VG[@]}" "$OUT/pslg"
    run "test_budget (valgrind)" "${VG[@]}" "$OUT/budget"
    run "test_coarsen (valgrind)" "${VG[@]}" "$OUT/coarsen"
    run "test_partition (valgrind)" "${VG[@]}" "$OUT/partition"
    run "test_tetmesh (valgrind)" "${VG[@]}" "$OUT/tetmesh"
    run "test_threads (valgrind)" "${VG[@]}" "$OUT/threads"
    # test_hostile forks a child per group of cases; memcheck follows a fork
    # (no exec), and a child with a report exits 1, which fails the run.
    run "test_hostile (valgrind)" "${VG[@]}" "$OUT/hostile"
    # Helgrind sees every instruction, the Rust code's included (unlike TSan,
    # which sees only the instrumented C side). ffi-tests/helgrind.supp says
    # what it suppresses and why.
    HG=(valgrind --quiet --tool=helgrind --error-exitcode=1 --suppressions=ffi-tests/helgrind.supp)
    run "test_threads (helgrind)" "${HG[@]}" "$OUT/threads"
    # lepp_parts_refine_threaded runs the parts on lepp's own threads.
    run "test_partition (helgrind)" "${HG[@]}" "$OUT/partition-release"
    expect_race "planted race (helgrind)" "Possible data race" "${HG[@]}" "$OUT/plant"
else
    echo "**********************************************************************"
    echo "SKIPPED: valgrind not found (Debian: apt-get install -y valgrind)"
    echo "**********************************************************************"
    if [ "${LEPP_REQUIRE_ALL:-0}" = 1 ]; then
        echo "sanitize.sh: LEPP_REQUIRE_ALL=1 and valgrind is missing" >&2
        exit 1
    fi
fi

if [ "$failures" -ne 0 ]; then
    echo "sanitize.sh: $failures run(s) reported errors" >&2
    exit 1
fi
echo "sanitize.sh: all runs clean"
