#!/usr/bin/env bash
# The full test suite: formatting, lints, every cargo test (Rust property
# tests, the C/C++/Fortran tests of the C ABI, VTK and data conformance
# checks), then the C tests under the sanitizers and Valgrind, then the
# fuzz targets.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --release --all-targets -- -D warnings
cargo test --release
if [ -f ffi-tests/sanitize.sh ]; then
  bash ffi-tests/sanitize.sh
fi
# Every cargo-fuzz target for a bounded time (about 4 minutes in all; the
# script installs cargo-fuzz if needed and fails on any crash, hang or OOM).
bash scripts/fuzz.sh
# The report command must keep working (quick mode: seconds).
cargo run --release --quiet --features fixtures --bin lepp-report -- paper bisection --quick > target/paper-quick.md
grep -q "Table 4.4" target/paper-quick.md
echo "scripts/test.sh: all checks passed"
