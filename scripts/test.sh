#!/usr/bin/env bash
# The full test suite: formatting, lints, every cargo test (Rust property
# tests, the C/C++/Fortran tests of the C ABI, VTK and data conformance
# checks), the installed-library projects, the MPI layer and the Python
# package, then the C tests under the sanitizers and Valgrind, then the
# fuzz targets.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
# Lints without and with the test exports of the C ABI (`lepp_debug_panic`,
# only in builds with lepp-capi's `test-exports` feature), of every member
# but the Python extension (pip builds it): the default members and bench/.
cargo clippy --release --workspace --exclude lepp-python --all-targets -- -D warnings
cargo clippy --release --workspace --exclude lepp-python --all-targets --features lepp-capi/test-exports -- -D warnings
# The Rust API documentation builds without a warning (fixtures included).
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --quiet --features fixtures
# With the test exports, so the panic-boundary tests of the C ABI run. In a
# target directory of their own: cargo writes liblepp.so and liblepp.a under
# one name whatever the features, and a later `cargo build --release` could
# call them fresh and leave the test export in target/release.
# `cargo test` does not build the C library (lepp-capi has no rlib): build it.
TEST_TARGET_DIR="${CARGO_TARGET_DIR:-target}/test-exports"
CARGO_TARGET_DIR="$TEST_TARGET_DIR" cargo build --release --features lepp-capi/test-exports
CARGO_TARGET_DIR="$TEST_TARGET_DIR" cargo test --release --features lepp-capi/test-exports
# The benchmark code (bench/, not a default member): lepp-bench's usage and
# `lepp-bench bisection` on meshes built in code (about 10 s).
CARGO_TARGET_DIR="$TEST_TARGET_DIR" cargo test --release -p lepp-bench
# The refinement tests again on 2 threads (src/generate.rs's meshes read
# these variables): the golden hashes at the default block threshold (the
# arrays of 1 thread), the rest in blocks from the first mark, so that small
# meshes cross many block borders (about 20 s).
LEPP_TEST_THREADS=2 CARGO_TARGET_DIR="$TEST_TARGET_DIR" cargo test --release -p lepp --test golden
LEPP_TEST_THREADS=2 LEPP_TEST_BLOCK_MIN_MARKS=1 CARGO_TARGET_DIR="$TEST_TARGET_DIR" cargo test --release -p lepp \
  --test bisection --test budget --test coarsening --test determinism --test lepp_delaunay --test partition \
  --test hostile_input --test scale
# What `make install` gives a user, from the outside: a CMake, a pkg-config
# and a Fortran project over a temporary prefix, two Rust static libraries in
# one program, a plugin .so (default features, in target/release; about 10 s
# after the build). With LEPP_REQUIRE_ALL=1 (CI) also `make dist` and an
# offline build of the tarball (about 30 s more).
bash ffi-tests/install/run.sh
# The MPI layer (mpi/lepp_mpi.c) on 1-4 ranks: partitioned = serial
# refinement, interfaces, numbering, bad input, and the PETSc example
# (about a minute; a loud SKIPPED without MPI, a failure under LEPP_REQUIRE_ALL=1).
bash scripts/mpi-test.sh
# The Python package: pip install ., pytest, the scikit-fem example (small).
bash scripts/python-test.sh
if [ -f ffi-tests/sanitize.sh ]; then
  bash ffi-tests/sanitize.sh
fi
# Every cargo-fuzz target for a bounded time (about 4 minutes in all; the
# script installs cargo-fuzz if needed and fails on any crash, hang or OOM).
bash scripts/fuzz.sh
# The report command must keep working (quick mode: seconds).
CARGO_TARGET_DIR="$TEST_TARGET_DIR" cargo run --release --quiet --bin lepp-report -- paper bisection --quick \
  > target/paper-quick.md
grep -q "Table 4.4" target/paper-quick.md
echo "scripts/test.sh: all checks passed"
