//! Shared by the integration tests that use `../shared/data`.

use std::path::PathBuf;

/// `$LEPP_SHARED/data/<sub>` (default `../shared` next to the repository) if
/// it exists. A user's clone has no `../shared`: then the caller's test says
/// loudly what it did not do (`missing`) and goes on without it, unless
/// `LEPP_REQUIRE_SHARED=1` (CI), which makes a missing folder a failure.
pub fn shared_data(sub: &str, missing: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("LEPP_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| repository().join("../shared"))
        .join("data")
        .join(sub);
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("LEPP_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("LEPP_REQUIRE_SHARED=1 but {} does not exist", dir.display());
    }
    // Straight to stderr so libtest's capture does not swallow it.
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "\n*** SKIPPED: {} not found; {missing} ***\n", dir.display());
    None
}

/// The repository root: the including crate's manifest directory, or its
/// parent for the C-ABI crate in capi/.
fn repository() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if dir.ends_with("capi") {
        dir.parent().map(PathBuf::from).unwrap_or(dir)
    } else {
        dir
    }
}
