#!/usr/bin/env bash
# Regenerates docs/bad-input.md from the CASE lines of ffi-tests/test_hostile.c
# (one line per hostile input: entry point | input | status | message).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --lib --quiet
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"${CC:-cc}" -std=c11 -O1 -Iinclude ffi-tests/test_hostile.c target/release/liblepp.a -lpthread -ldl -lm \
    -o "$OUT/hostile"
"$OUT/hostile" > "$OUT/cases.txt"
if grep -q '^BUG ' "$OUT/cases.txt"; then
    grep '^BUG ' "$OUT/cases.txt" >&2
    echo "bad-input-table.sh: fix the BUG lines first" >&2
    exit 1
fi
python3 - "$OUT/cases.txt" > docs/bad-input.md <<'PY'
import sys
print("# Bad input, tried on purpose\n")
print("Every row is one case of `ffi-tests/test_hostile.c`, run by `cargo test` (natively), and by")
print("`ffi-tests/sanitize.sh` under AddressSanitizer + UBSan + LeakSanitizer and under Valgrind memcheck:")
print("no crash, no hang, no leak, no sanitizer report. A case whose status or message differs from what")
print("is written here prints a `BUG` line, and any `BUG` line fails the suite. Regenerate this file with")
print("`bash scripts/bad-input-table.sh`. Messages are exactly what `lepp_mesh_last_error()` returns.\n")
print("| entry point | input | status | message / result |")
print("|---|---|---|---|")
esc = lambda s: s.replace("|", "\\|")
for line in open(sys.argv[1]):
    if not line.startswith("CASE "):
        continue
    entry, inp, status, *msg = [p.strip() for p in line[5:].strip().split(" | ")]
    print(f"| `{entry}` | {esc(inp)} | `{status}` | {esc(' | '.join(msg))} |")
PY
echo "docs/bad-input.md: $(grep -c '^| `' docs/bad-input.md) cases"
