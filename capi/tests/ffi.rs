//! The C ABI from the outside: the committed header is what cbindgen makes of
//! capi/src/, and the C, C++ and Fortran tests in ffi-tests/ compile against
//! it, link the static library this very `cargo test` built, and pass.
//!
//! Compilers: `$CC` (default `cc`), `$CXX` (default `c++`), `$FC` (default
//! `gfortran`). A missing compiler makes its test print a loud SKIPPED line
//! and pass, unless `LEPP_REQUIRE_ALL=1` (CI sets it): then it fails.
//!
//! The panic-boundary tests call `lepp_debug_panic`, which only a library
//! built with the `test-exports` feature has: run
//! `cargo test --release --features lepp-capi/test-exports` (as
//! scripts/test.sh does). Without it they are left out with a loud SKIPPED
//! line, or fail under `LEPP_REQUIRE_ALL=1`.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// What a static link of liblepp.a needs besides the library (see the header).
const NATIVE_LIBS: &[&str] = &["-lpthread", "-ldl", "-lm"];

const C_FLAGS: &[&str] = &["-std=c11", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-g"];
// -Wshadow: lepp.hpp stays clean for users who build with it (issue 30).
const CXX_FLAGS: &[&str] = &["-std=c++17", "-Wall", "-Wextra", "-Wpedantic", "-Wshadow", "-Werror", "-g"];
// The Fortran test compares reals exactly on purpose (dyadic meshes).
const F_FLAGS: &[&str] =
    &["-std=f2008", "-Wall", "-Wextra", "-Werror", "-Wno-compare-reals", "-fimplicit-none", "-fcheck=all", "-g"];

/// The repository (the workspace root, one above this crate).
fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("capi/ is inside the repository")
}

/// The directory of this test executable, `target/<profile>/deps`.
fn deps_dir() -> PathBuf {
    std::env::current_exe().expect("current_exe").parent().expect("deps dir").to_path_buf()
}

/// The C library `name` (liblepp.a, liblepp.so) of this profile. `cargo
/// test` does not build it: lepp-capi has no rlib, so its integration tests
/// do not depend on its library target. `cargo build` (scripts/test.sh does,
/// with the same features) must have, after the last change of a source.
fn c_library(name: &str) -> PathBuf {
    let deps = deps_dir();
    let profile = deps.parent().expect("profile dir");
    let candidates = [profile.join(name), deps.join(name)];
    let Some(lib) = candidates.iter().find(|c| c.exists()) else {
        panic!(
            "{name} not found in {candidates:?}: `cargo test` does not build lepp-capi's C library; \
             run `cargo build --release` (with this test's features) first, as scripts/test.sh does"
        );
    };
    check_fresh(lib);
    lib.clone()
}

/// A library older than a source of the core or the C ABI would test old
/// code: refuse it. (The programs in src/bin are not in the library: a change
/// there does not rebuild it.)
fn check_fresh(lib: &Path) {
    let built = std::fs::metadata(lib).and_then(|m| m.modified()).expect("library mtime");
    let mut dirs = vec![root().join("src"), root().join("capi/src")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("read source dir").flatten() {
            let path = entry.path();
            if path == root().join("src/bin") {
                continue;
            }
            if path.is_dir() {
                dirs.push(path);
            } else if entry.metadata().and_then(|m| m.modified()).is_ok_and(|t| t > built) {
                panic!("{} is older than {}: run `cargo build --release` again", lib.display(), path.display());
            }
        }
    }
}

fn static_lib() -> PathBuf {
    static LIB: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    LIB.get_or_init(|| {
        let lib = c_library("liblepp.a");
        check_test_exports(&lib);
        lib
    })
    .clone()
}

/// cargo writes liblepp.a (and .so) under one name whatever lepp-capi's
/// features, so a build with other features can leave its archive in place
/// while cargo calls this build's fresh. Say so, rather than fail to link.
fn check_test_exports(lib: &Path) {
    let bytes = std::fs::read(lib).expect("read liblepp.a");
    let has = bytes.windows(16).any(|w| w == b"lepp_debug_panic");
    let want = cfg!(feature = "test-exports");
    assert_eq!(
        has,
        want,
        "{} is left over from a build {} the test-exports feature, but this test was built {} it \
         (cargo keeps one liblepp.a for every feature set). Touch capi/src/lib.rs and rerun, or give \
         the feature builds a CARGO_TARGET_DIR of their own, as scripts/test.sh does.",
        lib.display(),
        if has { "with" } else { "without" },
        if want { "with" } else { "without" },
    );
}

/// A scratch directory for this test run (unique per process, so engineers
/// and CI running tests at the same time do not collide).
fn scratch(name: &str) -> PathBuf {
    let dir =
        deps_dir().parent().expect("profile dir").join("ffi-tests").join(format!("{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// Says something the test harness does not capture.
fn shout(msg: &str) {
    let _ = writeln!(std::io::stderr(), "{msg}");
}

/// The compiler named by `var` (or `default`), if it runs. Without it: a
/// loud SKIPPED, or a failure under LEPP_REQUIRE_ALL=1.
fn compiler(var: &str, default: &str, what: &str) -> Option<String> {
    let cmd = std::env::var(var).unwrap_or_else(|_| default.to_string());
    let ok = Command::new(&cmd).arg("--version").output().map(|o| o.status.success()).unwrap_or(false);
    if ok {
        return Some(cmd);
    }
    if std::env::var("LEPP_REQUIRE_ALL").as_deref() == Ok("1") {
        panic!("{what}: compiler `{cmd}` not found and LEPP_REQUIRE_ALL=1");
    }
    shout(&format!(
        "\n**********************************************************************\n\
         SKIPPED: {what}: compiler `{cmd}` (${var}) not found.\n\
         Install it (Debian: apt-get install -y {default}) or set LEPP_REQUIRE_ALL=1 to make this fail.\n\
         **********************************************************************\n"
    ));
    None
}

fn run(cmd: &mut Command, what: &str) -> Output {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: cannot run {cmd:?}: {e}"));
    if !out.status.success() {
        panic!(
            "{what} failed ({}):\n{cmd:?}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    out
}

/// Compiles and links `sources` (paths relative to the repository) with
/// `compiler` against liblepp.a, runs the program, and checks it exits 0.
/// Returns its standard output.
fn build_and_run(compiler: &str, flags: &[&str], sources: &[&str], extra: &[&str], name: &str) -> String {
    build_and_run_with_args(compiler, flags, sources, extra, name, &[])
}

/// As [`build_and_run`], passing `args` to the program.
fn build_and_run_with_args(
    compiler: &str,
    flags: &[&str],
    sources: &[&str],
    extra: &[&str],
    name: &str,
    args: &[&std::ffi::OsStr],
) -> String {
    let dir = scratch(name);
    let exe = dir.join(name);
    let mut cc = Command::new(compiler);
    cc.args(flags).arg("-I").arg(root().join("include")).current_dir(&dir);
    cc.args(sources.iter().map(|s| root().join(s)));
    cc.arg(static_lib()).args(extra).args(NATIVE_LIBS).arg("-o").arg(&exe);
    run(&mut cc, &format!("compiling {name}"));
    let out = run(Command::new(&exe).args(args).current_dir(&dir), &format!("running {name}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    shout(&format!("{name}: {}", stdout.lines().last().unwrap_or("(no output)")));
    let _ = std::fs::remove_dir_all(&dir);
    stdout
}

/// The program's closing line must say "N passed, 0 failed" with N > 0.
fn assert_passed(stdout: &str, at_least: usize) {
    let last = stdout.lines().last().unwrap_or("");
    let words: Vec<&str> = last.split_whitespace().collect();
    let passed = words.iter().position(|w| *w == "passed,").and_then(|i| words[i - 1].parse::<usize>().ok());
    assert!(last.ends_with(" passed, 0 failed") || last.contains(" passed, 0 failed"), "closing line: {last}");
    assert!(passed.unwrap_or(0) >= at_least, "expected at least {at_least} tests, closing line: {last}");
}

#[test]
fn header_is_generated_from_the_capi_crate() {
    let config = cbindgen::Config::from_file(root().join("capi/cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(root().join("capi/src/lib.rs"))
        .generate()
        .expect("cbindgen failed on capi/src/");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let path = root().join("include/lepp.h");
    if std::env::var("LEPP_UPDATE_HEADER").as_deref() == Ok("1") {
        std::fs::write(&path, &fresh).expect("write include/lepp.h");
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    if committed != fresh {
        let fresh = String::from_utf8_lossy(&fresh);
        let committed = String::from_utf8_lossy(&committed);
        let first = fresh.lines().zip(committed.lines()).position(|(a, b)| a != b);
        panic!(
            "include/lepp.h is not what cbindgen 0.29.2 makes of capi/src/ (first difference at line {}).\n\
             Regenerate it with: LEPP_UPDATE_HEADER=1 cargo test -p lepp-capi --test ffi header",
            first.map_or(fresh.lines().count().min(committed.lines().count()) + 1, |i| i + 1)
        );
    }
}

#[test]
fn header_version_matches_cargo_toml() {
    let header = std::fs::read_to_string(root().join("include/lepp.h")).expect("include/lepp.h");
    let define = |name: &str| -> u32 {
        let line = header
            .lines()
            .find(|l| l.split_whitespace().take(2).eq(["#define", name]))
            .unwrap_or_else(|| panic!("no #define {name} in lepp.h"));
        line.split_whitespace().nth(2).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("bad line: {line}"))
    };
    let cargo = |v: &str| v.parse::<u32>().unwrap();
    let (major, minor, patch) = (
        cargo(env!("CARGO_PKG_VERSION_MAJOR")),
        cargo(env!("CARGO_PKG_VERSION_MINOR")),
        cargo(env!("CARGO_PKG_VERSION_PATCH")),
    );
    assert_eq!(define("LEPP_VERSION_MAJOR"), major);
    assert_eq!(define("LEPP_VERSION_MINOR"), minor);
    assert_eq!(define("LEPP_VERSION_PATCH"), patch);
    // The library against the header: ffi-tests/test_api.c asserts
    // lepp_version() == LEPP_VERSION.
}

/// The header alone compiles cleanly in every C and C++ standard we claim
/// (lepp.hpp also under -Wshadow).
#[test]
fn header_compiles_in_c_and_cpp_standards() {
    let dir = scratch("header");
    let src_c = dir.join("h.c");
    std::fs::write(
        &src_c,
        "#include \"lepp.h\"\n#include \"lepp.h\"\nint main(void) { return lepp_version() == 0; }\n",
    )
    .unwrap();
    if let Some(cc) = compiler("CC", "cc", "header check (C)") {
        for std in ["-std=c99", "-std=c11", "-std=c17"] {
            let mut cmd = Command::new(&cc);
            cmd.args([std, "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fsyntax-only", "-I"]);
            cmd.arg(root().join("include")).arg(&src_c);
            run(&mut cmd, &format!("lepp.h with {std}"));
        }
    }
    if let Some(cxx) = compiler("CXX", "c++", "header check (C++)") {
        let src_cpp = dir.join("h.cpp");
        std::fs::write(&src_cpp, "#include \"lepp.h\"\n#include \"lepp.hpp\"\nint main() { return 0; }\n").unwrap();
        for std in ["-std=c++17", "-std=c++20"] {
            let mut cmd = Command::new(&cxx);
            cmd.args([std, "-Wall", "-Wextra", "-Wpedantic", "-Wshadow", "-Werror", "-fsyntax-only", "-I"]);
            cmd.arg(root().join("include")).arg(&src_cpp);
            run(&mut cmd, &format!("lepp.h and lepp.hpp with {std}"));
        }
        let src_cpp11 = dir.join("h11.cpp");
        std::fs::write(&src_cpp11, "#include \"lepp.h\"\nint main() { return lepp_version() == 0; }\n").unwrap();
        let mut cmd = Command::new(&cxx);
        cmd.args(["-std=c++11", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fsyntax-only", "-I"]);
        cmd.arg(root().join("include")).arg(&src_cpp11);
        run(&mut cmd, "lepp.h with -std=c++11");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `-DLEPP_TEST_EXPORTS` when the library has the test exports (the
/// `test-exports` feature), so that `what` includes its panic-boundary test;
/// otherwise nothing, and a loud SKIPPED (a failure under LEPP_REQUIRE_ALL=1).
fn test_exports(what: &str) -> Vec<&'static str> {
    if cfg!(feature = "test-exports") {
        return vec!["-DLEPP_TEST_EXPORTS"];
    }
    if std::env::var("LEPP_REQUIRE_ALL").as_deref() == Ok("1") {
        panic!("{what}: built without the test-exports feature and LEPP_REQUIRE_ALL=1");
    }
    shout(&format!(
        "\n**********************************************************************\n\
         *** SKIPPED: the panic-boundary test of {what}: lepp-capi was built\n\
         *** without the test-exports feature. Run cargo test --features\n\
         *** lepp-capi/test-exports (as scripts/test.sh does), or set\n\
         *** LEPP_REQUIRE_ALL=1 to make this fail.\n\
         **********************************************************************\n"
    ));
    Vec::new()
}

#[test]
fn c_api() {
    let Some(cc) = compiler("CC", "cc", "C API tests") else { return };
    let flags = [C_FLAGS, &test_exports("test_api.c")].concat();
    let out = build_and_run(&cc, &flags, &["ffi-tests/test_api.c"], &[], "test_api");
    assert_passed(&out, if cfg!(feature = "test-exports") { 32 } else { 31 });
}

/// Coarsening through the C ABI (ffi-tests/test_coarsen.c).
#[test]
fn c_coarsen() {
    let Some(cc) = compiler("CC", "cc", "C coarsening tests") else { return };
    let flags = [C_FLAGS, &test_exports("test_coarsen.c")].concat();
    let out = build_and_run(&cc, &flags, &["ffi-tests/test_coarsen.c"], &[], "test_coarsen");
    assert_passed(&out, if cfg!(feature = "test-exports") { 7 } else { 6 });
}

/// The tetrahedral mesh through the C ABI (ffi-tests/test_tetmesh.c).
#[test]
fn c_tetmesh() {
    let Some(cc) = compiler("CC", "cc", "C tetrahedral mesh tests") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["ffi-tests/test_tetmesh.c"], &[], "test_tetmesh");
    assert_passed(&out, 7);
}

/// Partitioned refinement through the C ABI, without MPI (ffi-tests/test_partition.c).
#[test]
fn c_partition() {
    let Some(cc) = compiler("CC", "cc", "C partition tests") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["ffi-tests/test_partition.c"], &[], "test_partition");
    assert_passed(&out, 6);
}

#[test]
fn c_pslg() {
    let Some(cc) = compiler("CC", "cc", "C Lepp-Delaunay tests") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["ffi-tests/test_pslg.c"], &[], "test_pslg");
    assert_passed(&out, 14);
}

/// Budgets: size and time limits, the progress/cancel callback, resuming,
/// older stats layouts (ffi-tests/test_budget.c).
#[test]
fn c_budget() {
    let Some(cc) = compiler("CC", "cc", "C budget tests") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["ffi-tests/test_budget.c"], &[], "test_budget");
    assert_passed(&out, 9);
}

#[test]
fn c_example_refine_front() {
    let Some(cc) = compiler("CC", "cc", "C example refine_front") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["examples-c/refine_front.c"], &[], "refine_front");
    assert!(out.lines().last().unwrap_or("").ends_with(": ok"), "{out}");
    assert!(out.lines().count() > 10, "{out}");
}

/// The moving front of examples-c/moving_front.c: refine ahead, coarsen
/// behind, a linear field exact both ways, the mesh size bounded.
#[test]
fn c_example_moving_front() {
    let Some(cc) = compiler("CC", "cc", "C example moving_front") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["examples-c/moving_front.c"], &["-O2"], "moving_front");
    assert!(out.lines().last().unwrap_or("").ends_with(": ok"), "{out}");
    assert_eq!(out.lines().count(), 202, "{out}");
}

/// 8 threads, each a full adaptive loop on handles of its own (bit-equal to
/// the single-threaded run); 8 threads, each refining a handle of its own on
/// 2 lepp threads in calls of 21,632 and 32,448 marks (bit-equal to 1 lepp
/// thread); 4 threads reading one handle, 4 threads making failing const
/// calls on one handle. -O1: the estimator is the test's own C.
#[test]
fn c_threads() {
    let Some(cc) = compiler("CC", "cc", "C thread test") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["ffi-tests/test_threads.c"], &["-pthread", "-O1"], "test_threads");
    assert_passed(&out, 4);
}

/// Hostile input through the C ABI (ffi-tests/test_hostile.c): one `CASE`
/// line per input (the README's table of bad input comes from them). A
/// wrong status or message, a crash or a hang prints a `BUG` line, and any
/// `BUG` line fails the test (the six it found are fixed).
#[test]
fn c_hostile() {
    let Some(cc) = compiler("CC", "cc", "C hostile-input test") else { return };
    let out = build_and_run(&cc, C_FLAGS, &["ffi-tests/test_hostile.c"], &[], "test_hostile");
    let cases = out.lines().filter(|l| l.starts_with("CASE ")).count();
    let bugs: Vec<&str> = out.lines().filter(|l| l.starts_with("BUG ")).collect();
    shout(&format!("test_hostile: {cases} CASE lines, {} BUG lines", bugs.len()));
    for b in &bugs {
        shout(b);
    }
    assert!(cases >= 100, "expected at least 100 CASE lines, got {cases}:\n{out}");
    assert!(bugs.is_empty(), "{} BUG lines:\n{}", bugs.len(), bugs.join("\n"));
    assert_passed(&out, 12);
}

#[test]
fn cpp_wrapper() {
    let Some(cxx) = compiler("CXX", "c++", "C++ wrapper test") else { return };
    let flags = [CXX_FLAGS, &test_exports("test_cpp.cpp")].concat();
    let out = build_and_run(&cxx, &flags, &["ffi-tests/test_cpp.cpp"], &[], "test_cpp");
    assert_passed(&out, if cfg!(feature = "test-exports") { 23 } else { 22 });
}

#[test]
fn fortran_module() {
    let Some(fc) = compiler("FC", "gfortran", "Fortran module test") else { return };
    let out = build_and_run(&fc, F_FLAGS, &["include/lepp.f90", "ffi-tests/test_fortran.f90"], &[], "test_fortran");
    assert_passed(&out, 19);
}

/// A loud SKIPPED, or a failure under LEPP_REQUIRE_ALL=1.
fn skip_or_fail(what: &str, why: &str, install: &str) {
    if std::env::var("LEPP_REQUIRE_ALL").as_deref() == Ok("1") {
        panic!("{what}: {why} and LEPP_REQUIRE_ALL=1");
    }
    shout(&format!(
        "\n**********************************************************************\n\
         *** SKIPPED: {what}: {why}.\n\
         *** Install it ({install}) or set LEPP_REQUIRE_ALL=1 to make this fail.\n\
         **********************************************************************\n"
    ));
}

/// The real PSLGs, `$LEPP_SHARED/data/pslg`, if present; required under
/// LEPP_REQUIRE_SHARED=1.
fn shared_pslg_dir() -> Option<PathBuf> {
    common::shared_data("pslg", "the CGAL check runs on generated PSLGs only")
}

/// lepp's CDT and refined meshes against CGAL's Constrained_Delaunay_triangulation_2
/// (Debian libcgal-dev: header-only, with GMP and MPFR for the exact predicates'
/// fallback), on generated PSLGs and the real ones of ../shared/data/pslg.
#[test]
fn cgal_reference() {
    let Some(cxx) = compiler("CXX", "c++", "CGAL reference test") else { return };
    let header = Path::new("/usr/include/CGAL/Constrained_Delaunay_triangulation_2.h");
    let cgal_dir = std::env::var_os("CGAL_INCLUDE_DIR").map(PathBuf::from);
    if !header.exists()
        && !cgal_dir.as_ref().is_some_and(|d| d.join("CGAL/Constrained_Delaunay_triangulation_2.h").exists())
    {
        skip_or_fail("CGAL reference test", "CGAL headers not found", "Debian: apt-get install -y libcgal-dev");
        return;
    }
    let include = cgal_dir.map(|d| format!("-I{}", d.display()));
    let mut flags = CXX_FLAGS.to_vec();
    // CGAL's interval arithmetic needs the rounding mode respected (CGAL's own
    // CMake adds -frounding-math for GCC); -O2 keeps the test quick.
    flags.extend(["-O2", "-frounding-math"]);
    if let Some(i) = &include {
        flags.push(i);
    }
    let dir = shared_pslg_dir();
    let args: Vec<&std::ffi::OsStr> = dir.iter().map(|d| d.as_os_str()).collect();
    let out =
        build_and_run_with_args(&cxx, &flags, &["ffi-tests/test_cgal.cpp"], &["-lgmp", "-lmpfr"], "test_cgal", &args);
    shout(&out);
    // 10 generated PSLGs (and 13 real ones), each: the CDT and 3 refinements.
    assert_passed(&out, if dir.is_some() { 4 * 23 } else { 4 * 10 });
}

/// `name = value` pairs of the status codes: from lepp.h's enum and from
/// lepp.f90's enumerators, which must agree.
fn status_codes(text: &str, prefix: &str) -> Vec<(String, i64)> {
    text.lines()
        .map(|l| l.trim().trim_start_matches(prefix).trim())
        .filter(|l| l.starts_with("LEPP_OK") || l.starts_with("LEPP_ERR_"))
        .filter_map(|l| {
            let (name, value) = l.split_once('=')?;
            Some((name.trim().to_string(), value.trim().trim_end_matches(',').parse().ok()?))
        })
        .collect()
}

#[test]
fn fortran_status_codes_match_the_header() {
    let h = std::fs::read_to_string(root().join("include/lepp.h")).unwrap();
    let f = std::fs::read_to_string(root().join("include/lepp.f90")).unwrap();
    let from_h = status_codes(&h, "");
    let from_f = status_codes(&f, "enumerator ::");
    assert_eq!(from_h.len(), 28, "{from_h:?}");
    assert_eq!(from_h, from_f);
}

/// lepp.f90's LEPP_MAX_THREADS is lepp.h's.
#[test]
fn fortran_max_threads_matches_the_header() {
    let h = std::fs::read_to_string(root().join("include/lepp.h")).unwrap();
    let f = std::fs::read_to_string(root().join("include/lepp.f90")).unwrap();
    let from_h = h.lines().find_map(|l| l.strip_prefix("#define LEPP_MAX_THREADS ")).map(str::trim);
    let from_f = f
        .lines()
        .find_map(|l| l.trim().strip_prefix("integer, parameter, public :: LEPP_MAX_THREADS = "))
        .map(str::trim);
    assert!(from_h.is_some(), "no #define LEPP_MAX_THREADS in lepp.h");
    assert_eq!(from_h, from_f, "LEPP_MAX_THREADS in lepp.h and lepp.f90");
}

/// The cdylib carries a SONAME (set in build.rs), so packagers can version it.
#[cfg(target_os = "linux")]
#[test]
fn shared_library_has_soname() {
    let so = c_library("liblepp.so");
    let Ok(out) = Command::new("readelf").arg("-d").arg(&so).output() else {
        shout("SKIPPED: shared_library_has_soname: readelf not found");
        return;
    };
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Library soname: [liblepp.so.0]"), "no SONAME in {}:\n{text}", so.display());
}

/// Unknowns the adaptive-loop examples run to under `cargo test` (their
/// default, 10^6, is for runs by hand). About 1e5 keeps each well under
/// 10 s in release on a 2-core machine.
const POISSON_UNKNOWNS: &str = "100000";

/// The arguments of the adaptive-loop examples under `cargo test`.
fn poisson_args() -> [&'static std::ffi::OsStr; 2] {
    [std::ffi::OsStr::new(POISSON_UNKNOWNS), std::ffi::OsStr::new("--uniform")]
}

/// An adaptive loop exited 0 (its own rate and effectivity checks passed)
/// and printed its fitted rates, for adaptive and uniform refinement.
fn assert_poisson_passed(name: &str, stdout: &str) {
    let rates = stdout
        .lines()
        .find(|l| l.starts_with("fitted rates"))
        .unwrap_or_else(|| panic!("{name}: no rate line in\n{stdout}"));
    shout(&format!("{name}: {rates}"));
    assert!(rates.contains("adaptive") && rates.contains("uniform"), "{name}: {rates}");
    assert!(stdout.lines().last().unwrap_or("").ends_with("all checks passed"), "{name}:\n{stdout}");
}

/// examples-c/poisson_lshape.c: P1 FEM on the L-shape, Dörfler marking,
/// Lepp-Bisection, solution carried by the vertex parents; N^(-1/2) adaptive
/// against about N^(-1/3) uniform. -O2: the solver is the example's own C.
#[test]
fn c_example_poisson_lshape() {
    let Some(cc) = compiler("CC", "cc", "C example poisson_lshape") else { return };
    let out = build_and_run_with_args(
        &cc,
        C_FLAGS,
        &["examples-c/poisson_lshape.c"],
        &["-O2"],
        "poisson_lshape_c",
        &[&poisson_args()[..], &[std::ffi::OsStr::new("--out"), std::ffi::OsStr::new("final.vtu")]].concat(),
    );
    assert_poisson_passed("poisson_lshape.c", &out);
    assert!(out.lines().any(|l| l.starts_with("wrote final.vtu (")), "{out}");
}

/// examples-c/poisson_fichera.c: the 3-D loop, P1 on the Fichera corner
/// with Lepp-Bisection of tetrahedra (lepp_tetmesh_*): Dörfler marking,
/// the solution carried by the vertex parents, lepp_tetmesh_verify after
/// every refine; the adaptive rate near the optimal N^(-1/3), uniform
/// refinement slower. 40,000 unknowns (its default, 10^5, is for runs by
/// hand) keeps it near 4 s on a 2-core machine, with the adaptive rate
/// fitted over 1.8e3..4e4 unknowns (-0.316 against the check's -0.30);
/// `--out-svg` is written too.
#[test]
fn c_example_poisson_fichera() {
    let Some(cc) = compiler("CC", "cc", "C example poisson_fichera") else { return };
    let args: Vec<&std::ffi::OsStr> =
        ["40000", "--uniform", "--out-svg", "surface.svg"].iter().map(std::ffi::OsStr::new).collect();
    let out =
        build_and_run_with_args(&cc, C_FLAGS, &["examples-c/poisson_fichera.c"], &["-O2"], "poisson_fichera", &args);
    assert_poisson_passed("poisson_fichera.c", &out);
    assert!(out.lines().any(|l| l.starts_with("wrote surface.svg (")), "{out}");
}

/// examples-c/poisson_lshape.cpp: the same loop through lepp.hpp.
#[test]
fn cpp_example_poisson_lshape() {
    let Some(cxx) = compiler("CXX", "c++", "C++ example poisson_lshape") else { return };
    let out = build_and_run_with_args(
        &cxx,
        CXX_FLAGS,
        &["examples-c/poisson_lshape.cpp"],
        &["-O2"],
        "poisson_lshape_cpp",
        &poisson_args(),
    );
    assert_poisson_passed("poisson_lshape.cpp", &out);
}

/// examples-c/poisson_lshape.f90: the same loop through the lepp module, 1-based.
#[test]
fn fortran_example_poisson_lshape() {
    let Some(fc) = compiler("FC", "gfortran", "Fortran example poisson_lshape") else { return };
    let out = build_and_run_with_args(
        &fc,
        F_FLAGS,
        &["include/lepp.f90", "examples-c/poisson_lshape.f90"],
        &["-O2"],
        "poisson_lshape_f90",
        &poisson_args(),
    );
    assert_poisson_passed("poisson_lshape.f90", &out);
}
