#!/usr/bin/env bash
# One run of the moving-front benchmark: MFEM's nonconforming refine +
# derefine (mfem_front.py, PyPI `mfem`) and lepp's conforming Lepp-Bisection
# + coarsening (lepp_front.c) on the same front, then the ratio of their
# times per element touched. Not part of CI.
#
#   bash bench/coarsening/run.sh [STEPS] [MAX_LEVEL]     (default 10 5)
#
# The MFEM module goes into a venv under /tmp (VENV=... to choose another);
# its wheel exists for CPython 3.11.
set -euo pipefail
cd "$(dirname "$0")/../.."
STEPS=${1:-10}
LEVEL=${2:-5}
VENV=${VENV:-/tmp/lepp-mfem-venv}
PY=${PYTHON:-python3.11}
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import mfem.ser' 2>/dev/null; then
    "$PY" -m venv "$VENV"
    "$VENV/bin/pip" install -q mfem
fi
cargo build --release --lib -p lepp-capi
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
cc -std=c11 -O2 -Iinclude bench/coarsening/lepp_front.c "${CARGO_TARGET_DIR:-target}/release/liblepp.a" -lpthread -ldl -lm \
    -o "$OUT/lepp_front"
lepp=$("$OUT/lepp_front" "$STEPS" "$LEVEL")
echo "$lepp"
mfem=$("$VENV/bin/python" bench/coarsening/mfem_front.py "$STEPS" "$LEVEL")
echo "$mfem"
per() { sed -E 's/.*per element touched ([0-9.]+) ns.*/\1/' <<< "$1"; }
step() { sed -E 's/.*per adapt step ([0-9.]+) ms.*/\1/' <<< "$1"; }
awk -v l="$(per "$lepp")" -v m="$(per "$mfem")" -v ls="$(step "$lepp")" -v ms="$(step "$mfem")" \
    'BEGIN { printf "ratio MFEM / lepp: %.1fx per element touched, %.1fx per adapt step\n", m / l, ms / ls }'
