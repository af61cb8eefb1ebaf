#!/usr/bin/env bash
# What `make install` gives a user, tested from the outside: install into a
# temporary prefix, then build projects that know lepp only from there.
#
#   bash ffi-tests/install/run.sh         (scripts/test.sh runs it)
#
# 1. the installed files (exactly the list, libraries and bin/lepp without
#    debug info, the SONAME links), `make uninstall` with DESTDIR leaves
#    nothing; the installed `bin/lepp --help`, `--version` and a command run;
# 2. symbols: every global defined in liblepp.a is lepp_*, liblepp.so exports
#    only lepp_*, the two sets are equal, no test export;
# 3. a CMake project (find_package(lepp X.Y CONFIG REQUIRED); lepp::lepp,
#    lepp::lepp_static, C and C++; newer or other majors refused), installed
#    by `cmake --install`: the installed programs run without LD_LIBRARY_PATH
#    (INSTALL_RPATH_USE_LINK_PATH, INSTALL_RPATH = LEPP_LIBRARY_DIR);
# 4. a Makefile project over pkg-config (shared, --static), a Fortran
#    program compiling the installed lepp.f90, and the installed MPI layer
#    (share/lepp/lepp_mpi.c) built by mpicc and run on 2 ranks;
# 5. two Rust static libraries in one C program (liblepp.a and
#    other-rust/, built by this toolchain and by nightly when rustup has
#    it), with and without --whole-archive;
# 6. a plugin .so with liblepp.a linked in whole: exports lepp_* and its own
#    function only, and runs when dlopen'ed;
# 7. `make dist` and an offline build + `make install` of the tarball with an
#    empty CARGO_HOME (only with LEPP_REQUIRE_ALL=1, as in CI, or
#    LEPP_TEST_DIST=1: it needs the network for `cargo vendor` and a full build).
#
# A missing tool (cmake, pkg-config, gfortran, g++) is a loud SKIPPED, or a
# failure under LEPP_REQUIRE_ALL=1. Closing line: "install: N passed, M failed".
# No `set -e`: a failed check is counted and the others still run.
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
ROOT=$PWD
HERE=$ROOT/ffi-tests/install
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}
CC=${CC:-cc}
CXX=${CXX:-c++}
FC=${FC:-gfortran}
START=$SECONDS
PASSED=0
FAILED=0
FAILURES=()

pass() { PASSED=$((PASSED + 1)); echo "ok: $1"; }
fail() { FAILED=$((FAILED + 1)); FAILURES+=("$1"); echo "FAILED: $1" >&2; }
# check WHAT CMD...: runs CMD with its output in the log, passes if it exits
# 0; returns CMD's success, so that `if check ...` guards what depends on it.
check() {
  local what=$1
  shift
  if "$@" >"$WORK/log" 2>&1; then
    pass "$what"
  else
    cat "$WORK/log" >&2
    fail "$what"
    return 1
  fi
}
# have TOOL WHAT INSTALL: the tool runs, or a loud SKIPPED (a failure in CI).
have() {
  if "$1" --version >/dev/null 2>&1; then
    return 0
  fi
  if [ "${LEPP_REQUIRE_ALL:-}" = 1 ]; then
    fail "$2: $1 not found and LEPP_REQUIRE_ALL=1"
  else
    printf '\n*** SKIPPED: %s: %s not found. Install it (Debian: apt-get install -y %s)\n*** or set LEPP_REQUIRE_ALL=1 to make this fail.\n\n' "$2" "$1" "$3" >&2
  fi
  return 1
}

mkdir -p "$CARGO_TARGET_DIR"
WORK=$(mktemp -d "$CARGO_TARGET_DIR/install-test.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
PREFIX=$WORK/prefix
VERSION=$(make -s --no-print-directory print-version)
[ -n "$VERSION" ] || { echo "run.sh: no version from make print-version" >&2; exit 1; }
MAJOR=${VERSION%%.*}
MINOR=${VERSION#*.}
MINOR=${MINOR%%.*}

# 1. make install, the file list, stripped libraries, links; DESTDIR + uninstall.
t=$SECONDS
if ! make --no-print-directory install PREFIX="$PREFIX" >"$WORK/make-install.log" 2>&1; then
  cat "$WORK/make-install.log" >&2
  fail "make install PREFIX=$PREFIX"
  echo "install: $PASSED passed, $FAILED failed"
  exit 1
fi
pass "make install PREFIX=... ($((SECONDS - t)) s)"
(cd "$PREFIX" && find . \( -type f -o -type l \) | sort) >"$WORK/files"
cat >"$WORK/files.expected" <<EOF
./bin/lepp
./include/lepp.f90
./include/lepp.h
./include/lepp.hpp
./include/lepp_mpi.h
./lib/cmake/lepp/leppConfig.cmake
./lib/cmake/lepp/leppConfigVersion.cmake
./lib/liblepp.a
./lib/liblepp.so
./lib/liblepp.so.$MAJOR
./lib/liblepp.so.$VERSION
./lib/pkgconfig/lepp.pc
./share/lepp/lepp_mpi.c
EOF
check "installed files are exactly the expected list" diff "$WORK/files.expected" "$WORK/files"
echo "installed (bytes):"
(cd "$PREFIX" && find . -type f -printf '  %10s %p\n' | sort -k2)
check "liblepp.so.$MAJOR -> liblepp.so.$VERSION, liblepp.so -> liblepp.so.$MAJOR" \
  test "$(readlink "$PREFIX/lib/liblepp.so.$MAJOR")" = "liblepp.so.$VERSION" -a \
  "$(readlink "$PREFIX/lib/liblepp.so")" = "liblepp.so.$MAJOR"
check "SONAME liblepp.so.$MAJOR" bash -c "readelf -d '$PREFIX/lib/liblepp.so.$VERSION' | grep -q 'Library soname: \[liblepp.so.$MAJOR\]'"
# .debug_gdb_scripts (rustc's pointer to its gdb pretty-printers, in an
# executable) is a loaded section, not debug information: strip-debug keeps it.
no_debug() { readelf -SW "$1" | awk '/ \.debug_/ && !/ \.debug_gdb_scripts / { found = 1 } END { exit found }'; }
check "liblepp.so stripped of debug info" no_debug "$PREFIX/lib/liblepp.so.$VERSION"
check "liblepp.a stripped of debug info" no_debug "$PREFIX/lib/liblepp.a"
check "bin/lepp stripped of debug info" no_debug "$PREFIX/bin/lepp"
# The command, as a user runs it from the prefix's bin/ (no cargo, no target/).
check "bin/lepp --help names every command (mesh, refine, coarsen, quality)" bash -c "
  '$PREFIX/bin/lepp' --help >'$WORK/help' &&
  for c in mesh refine coarsen quality; do grep -q \"^  lepp \$c \" '$WORK/help' || { echo \"no \$c in:\"; cat '$WORK/help'; exit 1; }; done"
check "bin/lepp --version = lepp $VERSION" test "$(env -C "$WORK" "$PREFIX/bin/lepp" --version 2>&1)" = "lepp $VERSION"
check "bin/lepp refine + quality on a two-triangle mesh" bash -c "
  cd '$WORK' && printf '4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n' >two.node && printf '2 3 0\n1 0 1 2\n2 0 2 3\n' >two.ele &&
  '$PREFIX/bin/lepp' refine two --area 0.2 --rounds 5 -o fine.vtu | grep -q 'stopped after 2 rounds of 5' &&
  '$PREFIX/bin/lepp' quality fine.vtu | grep -q '^9 vertices, 8 triangles'"
check "installed headers are the repository's" \
  cmp "$ROOT/include/lepp.h" "$PREFIX/include/lepp.h"
check "installed MPI layer is the repository's" bash -c "
  cmp '$ROOT/include/lepp_mpi.h' '$PREFIX/include/lepp_mpi.h' && cmp '$ROOT/mpi/lepp_mpi.c' '$PREFIX/share/lepp/lepp_mpi.c'"
check "make install DESTDIR=... then make uninstall leaves no file" bash -c "
  make --no-print-directory install PREFIX=/opt/lepp DESTDIR='$WORK/stage' >/dev/null &&
  test -f '$WORK/stage/opt/lepp/lib/pkgconfig/lepp.pc' &&
  grep -qx 'prefix=/opt/lepp' '$WORK/stage/opt/lepp/lib/pkgconfig/lepp.pc' &&
  make --no-print-directory uninstall PREFIX=/opt/lepp DESTDIR='$WORK/stage' >/dev/null &&
  test -z \"\$(find '$WORK/stage' -type f -o -type l)\""

# 2. Symbols. readelf loads no plugin; GNU nm may (LLVM's gold plugin skips
#    objects with bitcode as 'no symbols'), so both are asked.
defined_globals_readelf() {
  readelf -sW "$1" | awk '($5 == "GLOBAL" || $5 == "WEAK") && $7 != "UND" { print $8 }' | sort -u
}
nm -g --defined-only "$PREFIX/lib/liblepp.a" 2>"$WORK/nm.err" | awk 'NF == 3 { print $3 }' | sort -u >"$WORK/a.nm"
defined_globals_readelf "$PREFIX/lib/liblepp.a" >"$WORK/a.readelf"
nm -D --defined-only "$PREFIX/lib/liblepp.so" | awk 'NF == 3 { print $3 }' | sort -u >"$WORK/so.nm"
only_lepp() { test -s "$1" && ! grep -v '^lepp_' "$1"; }
check "liblepp.a: nm reads it without complaint" test ! -s "$WORK/nm.err"
check "liblepp.a: every defined global is lepp_* (nm: $(wc -l <"$WORK/a.nm"))" only_lepp "$WORK/a.nm"
check "liblepp.a: every defined global is lepp_* (readelf: $(wc -l <"$WORK/a.readelf"))" only_lepp "$WORK/a.readelf"
check "liblepp.so: exports only lepp_* ($(wc -l <"$WORK/so.nm"))" only_lepp "$WORK/so.nm"
check "liblepp.a globals = liblepp.so exports" diff "$WORK/a.nm" "$WORK/so.nm"
check "no test export (lepp_debug_panic) installed" bash -c "! grep -qx lepp_debug_panic '$WORK/so.nm'"
echo "symbols: liblepp.a $(wc -l <"$WORK/a.nm") global (cargo's staticlib: $(defined_globals_readelf "$CARGO_TARGET_DIR/release/liblepp.a" | wc -l)), liblepp.so $(wc -l <"$WORK/so.nm") exported"

STATIC_DEPS=$(PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig pkg-config --static --libs-only-l lepp 2>/dev/null | sed 's/-llepp//') ||
  STATIC_DEPS="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"
needs_so() { readelf -d "$1" | grep -q "NEEDED.*\[liblepp.so.$MAJOR\]"; }
no_so() { ! readelf -d "$1" | grep -q 'NEEDED.*liblepp'; }

# 3. CMake.
if have cmake "CMake project (find_package(lepp))" cmake && have "$CXX" "CMake project (C++)" g++; then
  B=$WORK/cmake-build
  if check "cmake: find_package(lepp $MAJOR.$MINOR CONFIG REQUIRED), refuses $MAJOR.$((MINOR + 1)), $((MAJOR + 1)).0" \
    cmake -S "$HERE/cmake" -B "$B" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" \
    -DLEPP_REQUEST="$MAJOR.$MINOR" -DLEPP_EXPECT_VERSION="$VERSION" \
    -DLEPP_REFUSE="$MAJOR.$((MINOR + 1));$((MAJOR + 1)).0"; then
    check "cmake --build (lepp::lepp, lepp::lepp_static, C and C++)" cmake --build "$B"
    check "cmake: app_shared runs" "$B/app_shared" cmake-shared
    check "cmake: app_shared needs liblepp.so.$MAJOR" needs_so "$B/app_shared"
    check "cmake: app_static runs" "$B/app_static" cmake-static
    check "cmake: app_static does not need liblepp.so" no_so "$B/app_static"
    check "cmake: app_cpp (lepp.hpp) runs" "$B/app_cpp"
    # What a user's installed application gets: cmake --install drops the
    # build RUNPATH, so these run only through the install RPATH they set.
    I=$WORK/cmake-installed
    if check "cmake --install (the project's programs into a prefix of their own)" cmake --install "$B" --prefix "$I"; then
      check "cmake --install: app_shared (INSTALL_RPATH_USE_LINK_PATH) runs without LD_LIBRARY_PATH" \
        env -u LD_LIBRARY_PATH "$I/bin/app_shared" cmake-installed-shared
      check "cmake --install: app_cpp (INSTALL_RPATH \${LEPP_LIBRARY_DIR}) runs without LD_LIBRARY_PATH" \
        env -u LD_LIBRARY_PATH "$I/bin/app_cpp"
      check "cmake --install: app_static runs" env -u LD_LIBRARY_PATH "$I/bin/app_static" cmake-installed-static
      check "cmake --install: app_shared's RUNPATH names $PREFIX/lib" \
        bash -c "readelf -d '$I/bin/app_shared' | grep -E 'R(UN)?PATH' | grep -qF '$PREFIX/lib'"
      if env -u LD_LIBRARY_PATH "$I/bin/app_no_rpath" >"$WORK/no-rpath.log" 2>&1; then
        echo "note: cmake --install: app_no_rpath (no install RPATH) runs here: liblepp.so.$MAJOR is on the loader's path"
      else
        echo "note: cmake --install: app_no_rpath (no install RPATH) fails, as README's run-time linking says: $(grep -o 'liblepp[^:]*: cannot open shared object file' "$WORK/no-rpath.log" | head -1)"
      fi
    fi
  fi
fi

# 4. Makefile + pkg-config, and Fortran.
if have pkg-config "Makefile project (pkg-config)" pkg-config; then
  export PKG_CONFIG_PATH=$PREFIX/lib/pkgconfig
  check "pkg-config --modversion lepp = $VERSION" test "$(pkg-config --modversion lepp)" = "$VERSION"
  M=$WORK/make-build
  mkdir -p "$M"
  MK=(make --no-print-directory -C "$M" -f "$HERE/make/Makefile" SRC="$HERE" CC="$CC" FC="$FC")
  if check "make project: app-shared (pkg-config --cflags --libs lepp)" "${MK[@]}" app-shared; then
    check "make project: app-shared runs" "$M/app-shared" make-shared
    check "make project: app-shared needs liblepp.so.$MAJOR" needs_so "$M/app-shared"
  fi
  if check "make project: app-static (pkg-config --static --libs lepp)" "${MK[@]}" app-static; then
    check "make project: app-static runs" "$M/app-static" make-static
    check "make project: app-static does not need liblepp.so" no_so "$M/app-static"
  fi
  # The MPI layer: the installed source, built by mpicc against the installed header and library.
  if have mpicc "the installed MPI layer (pkg-config --variable=mpi_source lepp)" "libopenmpi-dev openmpi-bin"; then
    MPI_RUN=(mpirun -np 2 --oversubscribe)
    [ "$(id -u)" -eq 0 ] && MPI_RUN+=(--allow-run-as-root)
    # shellcheck disable=SC2046 # pkg-config's flags are meant to split into words
    if check "mpi: mpicc app + \$(pkg-config --variable=mpi_source lepp) + liblepp.so" \
      mpicc -std=c11 -Wall -Wextra -Werror "$HERE/mpi_refine.c" "$(pkg-config --variable=mpi_source lepp)" \
      $(pkg-config --cflags --libs lepp) -Wl,-rpath,"$PREFIX/lib" -o "$M/app-mpi"; then
      check "mpi: app runs on 2 ranks" timeout 60 "${MPI_RUN[@]}" "$M/app-mpi"
    fi
  fi
  if have "$FC" "Fortran program over pkg-config" gfortran; then
    if check "fortran: the installed lepp.f90 module + liblepp.so" "${MK[@]}" app-fortran; then
      check "fortran: program runs" "$M/app-fortran"
    fi
  fi
fi

# 5. Two Rust static libraries in one program.
T=$WORK/two-rust
mkdir -p "$T"
cp -r "$HERE/other-rust" "$T/src"
TOOLCHAINS=("")
if rustup run nightly rustc --version >/dev/null 2>&1; then
  TOOLCHAINS+=("+nightly")
else
  printf '\n*** SKIPPED: the other Rust static library built by nightly: rustup has no nightly toolchain\n\n' >&2
fi
check "two_rust.c compiles against the installed header" \
  "$CC" -std=c11 -Wall -Wextra -Werror -I"$PREFIX/include" -I"$HERE" -c "$HERE/two_rust.c" -o "$T/two_rust.o" ||
  TOOLCHAINS=()
for tc in "${TOOLCHAINS[@]+"${TOOLCHAINS[@]}"}"; do
  name=${tc:-default}
  name=${name#+}
  # shellcheck disable=SC2086 # $tc is empty or one word
  if check "other-rust: cargo ${tc:+$tc }build --release --offline ($(rustc ${tc} --version 2>/dev/null | cut -d' ' -f2))" \
    cargo $tc build --release --offline --quiet --manifest-path "$T/src/Cargo.toml" --target-dir "$T/target-$name"; then
    other=$T/target-$name/release/libother_rust.a
    # shellcheck disable=SC2086 # $STATIC_DEPS is a list of -l flags
    if check "two Rust libs ($name): liblepp.a libother_rust.a" \
      "$CC" "$T/two_rust.o" "$PREFIX/lib/liblepp.a" "$other" $STATIC_DEPS -o "$T/plain-$name"; then
      check "two Rust libs ($name): runs" "$T/plain-$name"
    fi
    # shellcheck disable=SC2086
    if check "two Rust libs ($name): --whole-archive liblepp.a libother_rust.a" \
      "$CC" "$T/two_rust.o" -Wl,--whole-archive "$PREFIX/lib/liblepp.a" "$other" -Wl,--no-whole-archive $STATIC_DEPS -o "$T/whole-$name"; then
      check "two Rust libs ($name, --whole-archive): runs" "$T/whole-$name"
    fi
    # For comparison only (not a check): cargo's own staticlib fails here.
    if "$CC" "$T/two_rust.o" -Wl,--whole-archive "$CARGO_TARGET_DIR/release/liblepp.a" "$other" -Wl,--no-whole-archive \
      $STATIC_DEPS -o "$T/raw-$name" >"$WORK/raw.log" 2>&1; then
      echo "note: cargo's unprocessed liblepp.a also links next to other-rust ($name) under --whole-archive"
    else
      echo "note: cargo's unprocessed liblepp.a does not link next to other-rust ($name) under --whole-archive: $(grep -c 'multiple definition' "$WORK/raw.log") multiple definitions"
    fi
  fi
done

# 6. A plugin with liblepp.a inside.
P=$WORK/plugin
mkdir -p "$P"
if check "plugin.so: -shared plugin.c -Wl,--whole-archive liblepp.a -Wl,--no-undefined" \
  "$CC" -std=c11 -Wall -Wextra -Werror -fPIC -shared -I"$PREFIX/include" -I"$HERE" "$HERE/plugin.c" \
  -Wl,--whole-archive "$PREFIX/lib/liblepp.a" -Wl,--no-whole-archive -Wl,--no-undefined $STATIC_DEPS -o "$P/plugin.so"; then
  nm -D --defined-only "$P/plugin.so" | awk 'NF == 3 { print $3 }' | sort -u >"$P/exports"
  check "plugin.so exports plugin_run and lepp_* only ($(wc -l <"$P/exports"))" \
    bash -c "grep -qx plugin_run '$P/exports' && ! grep -v -e '^lepp_' -e '^plugin_run\$' '$P/exports'"
  check "plugin.so exports every lepp_* of liblepp.a" bash -c "diff '$WORK/a.nm' <(grep '^lepp_' '$P/exports')"
  if check "plugin host builds" "$CC" -std=c11 -Wall -Wextra -Wpedantic -Werror "$HERE/plugin_host.c" -ldl -o "$P/host"; then
    check "plugin host: dlopen(plugin.so) runs the loop" "$P/host" "$P/plugin.so"
  fi
  if "$CC" -fPIC -shared -I"$PREFIX/include" -I"$HERE" "$HERE/plugin.c" -Wl,--whole-archive "$CARGO_TARGET_DIR/release/liblepp.a" \
    -Wl,--no-whole-archive $STATIC_DEPS -o "$P/raw.so" >/dev/null 2>&1; then
    echo "note: a plugin.so over cargo's unprocessed liblepp.a exports $(nm -D --defined-only "$P/raw.so" | awk 'NF == 3' | wc -l) symbols"
  fi
fi

# 7. The tarball, built offline.
if [ "${LEPP_REQUIRE_ALL:-}" = 1 ] || [ "${LEPP_TEST_DIST:-}" = 1 ]; then
  t=$SECONDS
  D=$WORK/dist
  mkdir -p "$D"
  if check "make dist" make --no-print-directory dist DISTDIR="$D"; then
    echo "dist: lepp-$VERSION.tar.gz, $(du -k "$D/lepp-$VERSION.tar.gz" | cut -f1) kB, $(tar -tzf "$D/lepp-$VERSION.tar.gz" | wc -l) entries"
    tar -C "$D" -xzf "$D/lepp-$VERSION.tar.gz"
    U=$D/lepp-$VERSION
    check "dist: vendor/ and .cargo/config.toml, no target/" \
      test -d "$U/vendor" -a -f "$U/.cargo/config.toml" -a ! -e "$U/target"
    mkdir -p "$D/cargo-home"
    check "dist: cargo build --release --offline --frozen, empty CARGO_HOME" \
      env -C "$U" CARGO_HOME="$D/cargo-home" CARGO_TARGET_DIR="$U/target" cargo build --release --offline --frozen
    check "dist: make install from the tarball, empty CARGO_HOME" \
      env -C "$U" CARGO_HOME="$D/cargo-home" CARGO_TARGET_DIR="$U/target" make --no-print-directory install PREFIX="$D/prefix"
    check "dist: the tarball's install has the same files" \
      diff "$WORK/files" <(cd "$D/prefix" && find . \( -type f -o -type l \) | sort)
    if [ -x "$D/prefix/lib/liblepp.so.$VERSION" ]; then
      check "dist: a program over the tarball's install runs" bash -c "
        '$CC' -std=c11 -I'$D/prefix/include' '$HERE/refine.c' -L'$D/prefix/lib' -llepp -Wl,-rpath,'$D/prefix/lib' -o '$D/app' && '$D/app' dist"
    fi
  fi
  echo "dist: $((SECONDS - t)) s"
else
  printf '\n*** SKIPPED: make dist + offline build of the tarball (needs the network and a full build);\n*** LEPP_TEST_DIST=1 or LEPP_REQUIRE_ALL=1 (CI) runs it.\n\n' >&2
fi

echo "install tests: $((SECONDS - START)) s"
for f in "${FAILURES[@]+"${FAILURES[@]}"}"; do
  echo "FAILED: $f" >&2
done
echo "install: $PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
