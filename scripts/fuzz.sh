#!/usr/bin/env bash
# Bounded fuzzing of every cargo-fuzz target in fuzz/ (issue 6).
#
# Builds all targets once, then runs each for FUZZ_SECONDS (default 50 s),
# FUZZ_PARALLEL at a time (default 2, one per core), and prints per target
# the executions and the coverage reached (libFuzzer's cov: and ft:); the
# table also goes to target/fuzz-summary.txt. Exits non-zero if any target
# finds a crash, a timeout (an execution over 10 s: a hang) or an OOM (over
# 2048 MB); the input is then in fuzz/artifacts/TARGET/ and the log in
# target/fuzz-logs/TARGET.log. Reproduce with
#   cargo +nightly fuzz run TARGET fuzz/artifacts/TARGET/crash-...
# and turn it into a test in tests/fuzz_regressions.rs.
#
# Toolchain: nightly if rustup has it, else the stable compiler with
# RUSTC_BOOTSTRAP=1; AddressSanitizer when it builds, else --sanitizer none
# (FUZZ_SANITIZER=address|none forces one; FUZZ_NIGHTLY=0 forces stable). cargo-fuzz is installed into
# ~/.cargo/bin if missing. FUZZ_TARGETS="a b" runs a subset. FUZZ_SEED=N
# fixes libFuzzer's seed (CI sets it, so a red run replays the same inputs;
# default 0 = a new seed each run, for exploring by hand). The corpus grows
# in fuzz/corpus/ (not committed; it starts from fuzz/seeds/, the minimised
# corpus of the campaigns in fuzz/corpus-seed/TARGET.tar.gz and, when present,
# the small files of ../shared/data). To refresh fuzz/corpus-seed after a
# long run: cargo fuzz cmin TARGET fuzz/corpus/TARGET, then
# tar -C fuzz/corpus -czf fuzz/corpus-seed/TARGET.tar.gz TARGET.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
SECONDS_EACH=${FUZZ_SECONDS:-50}
PARALLEL=${FUZZ_PARALLEL:-2}
ALL_TARGETS="mesh_from_arrays pslg_quality bisection_marks read_node_ele read_poly read_msh read_mfem read_vtk ffi_sequence tet_bisection read_tet"
TARGETS=${FUZZ_TARGETS:-$ALL_TARGETS}
LOGS=$ROOT/target/fuzz-logs
SUMMARY=$ROOT/target/fuzz-summary.txt
mkdir -p "$LOGS"
# The fuzz crate has its own target directory (fuzz/target): a CARGO_TARGET_DIR
# meant for the main crate must not redirect it.
unset CARGO_TARGET_DIR
start=$(date +%s)

# --- tools -------------------------------------------------------------------
export PATH="$HOME/.cargo/bin:$PATH"
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "fuzz.sh: installing cargo-fuzz (cargo install cargo-fuzz --locked)"
    cargo install cargo-fuzz --locked --version '^0.13'
fi
TOOLCHAIN=()
if [ "${FUZZ_NIGHTLY:-1}" != 0 ] && command -v rustup >/dev/null 2>&1 &&
    rustup run nightly rustc --version >/dev/null 2>&1; then
    TOOLCHAIN=(+nightly)
    echo "fuzz.sh: $(rustup run nightly rustc --version)"
else
    export RUSTC_BOOTSTRAP=1
    echo "fuzz.sh: no nightly toolchain; $(rustc --version) with RUSTC_BOOTSTRAP=1"
fi
fuzz() { (cd "$ROOT/fuzz" && cargo "${TOOLCHAIN[@]}" fuzz "$@"); }

# --- build -------------------------------------------------------------------
SANITIZER=${FUZZ_SANITIZER:-}
build_start=$(date +%s)
if [ -z "$SANITIZER" ]; then
    if fuzz build --sanitizer address >"$LOGS/build.log" 2>&1; then
        SANITIZER=address
    else
        echo "fuzz.sh: the AddressSanitizer build failed (tail of $LOGS/build.log below); building without it"
        tail -5 "$LOGS/build.log"
        SANITIZER=none
        fuzz build --sanitizer none >"$LOGS/build.log" 2>&1 || { cat "$LOGS/build.log"; exit 1; }
    fi
else
    fuzz build --sanitizer "$SANITIZER" >"$LOGS/build.log" 2>&1 || { cat "$LOGS/build.log"; exit 1; }
fi
build_time=$(($(date +%s) - build_start))
echo "fuzz.sh: built with --sanitizer $SANITIZER in ${build_time}s; $SECONDS_EACH s per target, $PARALLEL at a time"

# --- seeds -------------------------------------------------------------------
shared=$ROOT/../shared/data
seed_dir() {
    local t=$1 dir=$ROOT/fuzz/corpus/$t
    mkdir -p "$dir"
    [ -d "$ROOT/fuzz/seeds/$t" ] && cp -n "$ROOT/fuzz/seeds/$t"/* "$dir"/ 2>/dev/null || true
    # The minimised corpus of the longer runs by hand (README, Fuzzing): CI
    # starts from the coverage they reached instead of from nothing.
    if [ -f "$ROOT/fuzz/corpus-seed/$t.tar.gz" ]; then
        tar -xzf "$ROOT/fuzz/corpus-seed/$t.tar.gz" -C "$ROOT/fuzz/corpus" --skip-old-files
    fi
    if [ -d "$shared" ]; then
        local pattern
        case $t in
            read_node_ele) pattern='*.node' ;;
            read_poly) pattern='*.poly' ;;
            read_msh) pattern="*.msh" ;;
            read_mfem) pattern='*.mesh' ;;
            read_vtk) pattern="*.vt[ku]" ;;
            *) pattern='' ;;
        esac
        if [ -n "$pattern" ]; then
            find "$shared" -name "$pattern" -size -4k -exec cp -n {} "$dir"/ \; 2>/dev/null || true
        fi
    fi
}

run_one() {
    local t=$1 extra=()
    [ "$t" = read_msh ] && extra=(-dict="$ROOT/fuzz/seeds/msh.dict")
    seed_dir "$t"
    fuzz run --sanitizer "$SANITIZER" "$t" "$ROOT/fuzz/corpus/$t" -- \
        -max_total_time="$SECONDS_EACH" -seed="${FUZZ_SEED:-0}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -max_len=4096 "${extra[@]}" >"$LOGS/$t.log" 2>&1
    echo $? >"$LOGS/$t.rc"
}

# --- run ---------------------------------------------------------------------
set +e
running=0
for t in $TARGETS; do
    rm -f "$LOGS/$t.rc"
    run_one "$t" &
    running=$((running + 1))
    if [ "$running" -ge "$PARALLEL" ]; then
        wait -n
        running=$((running - 1))
    fi
done
wait
set -e

# --- report ------------------------------------------------------------------
{
    printf '%-18s %12s %9s %7s %8s %7s  %s\n' target executions exec/s cov ft corpus result
    for t in $TARGETS; do
        log=$LOGS/$t.log
        rc=$(cat "$LOGS/$t.rc" 2>/dev/null || echo 1)
        execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
        rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
        last=$(grep -E '^#[0-9]+' "$log" | grep 'cov:' | tail -1 || true)
        cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || true)
        ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || true)
        corp=$(echo "$last" | grep -o 'corp: [0-9]*' | grep -o '[0-9]*' || true)
        result=ok
        if [ "$rc" != 0 ]; then
            if grep -q 'failed to build fuzz script' "$log"; then
                result="BUILD FAILED"
            elif grep -q 'ERROR: libFuzzer: timeout' "$log"; then
                result="TIMEOUT"
            elif grep -q 'out-of-memory' "$log"; then
                result="OOM"
            else
                result="CRASH"
            fi
            art=$(grep -o 'Test unit written to [^ ]*' "$log" | tail -1 | sed 's/Test unit written to //' || true)
            result="$result (rc $rc) ${art:-see $log}"
        fi
        printf '%-18s %12s %9s %7s %8s %7s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" \
            "${corp:-?}" "$result"
    done
    echo "sanitizer $SANITIZER, $SECONDS_EACH s per target, $PARALLEL in parallel; build ${build_time}s, total $(($(date +%s) - start))s"
} >"$SUMMARY"
cat "$SUMMARY"
if grep -q -E 'CRASH|TIMEOUT|OOM|BUILD FAILED' "$SUMMARY"; then
    echo "fuzz.sh: FAILED: see the logs in $LOGS (and the panic message there)"
    for t in $TARGETS; do
        if [ "$(cat "$LOGS/$t.rc" 2>/dev/null || echo 1)" != 0 ]; then
            echo "---- $t ----"
            grep -E -m1 -A 12 'panicked at|ERROR: libFuzzer|ERROR: AddressSanitizer|^error' "$LOGS/$t.log" ||
                tail -30 "$LOGS/$t.log"
        fi
    done
    exit 1
fi
echo "fuzz.sh: no crash, timeout or OOM in $(echo $TARGETS | wc -w) targets"
