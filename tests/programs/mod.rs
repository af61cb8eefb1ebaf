//! Running the programs in a test: their output as text, a fresh directory
//! for the files they write, a closed stdout. Shared by tests/cli.rs (`lepp`)
//! and the tests of the programs in tools/ and bench/, which include this
//! file with `#[path = "../../tests/programs/mod.rs"] mod programs;`.

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

/// Stdout and stderr of `o`, lossily decoded.
pub fn text(o: &Output) -> (String, String) {
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// A fresh directory under the target directory (removed first if left over).
pub fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `exe` with stdout a pipe whose reader is gone before the program
/// writes (as `exe ... | head -c0` leaves it); `close_stderr` does the same to
/// stderr. Returns the exit code and what reached stderr.
pub fn with_closed_output(exe: &str, args: &[&str], close_stderr: bool) -> (Option<i32>, String) {
    let mut child = Command::new(exe).args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("spawn");
    drop(child.stdout.take());
    if close_stderr {
        drop(child.stderr.take());
    }
    let o = child.wait_with_output().expect("wait");
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// Runs `exe args` (every `OUT` in them replaced by `dir`) with a closed
/// stdout ([`with_closed_output`]): it must end quietly (exit 0, nothing on
/// stderr, no panic) and, for a command whose product is a file, still write
/// `dir/product`.
pub fn ends_quietly(exe: &str, args: &[&str], dir: &std::path::Path, product: Option<&str>) {
    let args: Vec<String> = args.iter().map(|a| a.replace("OUT", dir.to_str().unwrap())).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, err) = with_closed_output(exe, &args, false);
    assert!(!err.contains("panicked") && code != Some(101), "{exe} {args:?}: exit {code:?}, stderr {err:?}");
    assert_eq!((code, err.as_str()), (Some(0), ""), "{exe} {args:?}");
    if let Some(f) = product {
        assert!(dir.join(f).exists(), "{exe} {args:?} did not write {f}");
    }
}
