#!/usr/bin/env bash
# The Python package (issue 17): lint the extension crate, `pip install .`
# into a venv (target/python-venv, reused between runs), then pytest and the
# adaptive scikit-fem example at a small size (it asserts the convergence
# rate). Needs python3 with venv (Debian: python3-venv; no python3-dev: the
# abi3 build links no libpython), cargo, and PyPI for numpy, meshio,
# scikit-fem, pytest and the build backend maturin. About a minute with a
# warm target directory.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
VENV=${LEPP_PYTHON_VENV:-${CARGO_TARGET_DIR:-target}/python-venv}
cargo clippy --release --quiet -p lepp-python --all-targets -- -D warnings
if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet numpy meshio scikit-fem pytest
# What a user runs: pip builds the wheel with maturin (PEP 517, in an
# isolated build environment) from the repository root.
"$VENV/bin/python" -m pip install --quiet --force-reinstall --no-deps .
"$VENV/bin/python" -c "import lepp, sys; print('lepp', lepp.__version__, 'on Python', sys.version.split()[0])"
"$VENV/bin/python" -m pytest -q python/tests
"$VENV/bin/python" examples/python/adaptive_skfem.py --max-dofs 3000 --check
echo "scripts/python-test.sh: all checks passed"
