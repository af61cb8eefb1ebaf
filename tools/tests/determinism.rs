//! Determinism across processes: two runs of `lepp-demo` write the same bytes.
//! (The in-process determinism tests are the core's tests/determinism.rs.)

/// A separate process gives the same bits: nothing depends on per-process
/// state (hash seeds, addresses). The `lepp-demo` binary writes its result files.
#[test]
fn another_process_gives_the_same_bytes() {
    let dir = std::env::temp_dir().join(format!("lepp-determinism-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |name: &str| {
        let out = dir.join(name);
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_lepp-demo"))
            .arg("--out")
            .arg(&out)
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success());
        out
    };
    let (a, b) = (run("a"), run("b"));
    let mut files: Vec<_> = std::fs::read_dir(&a).unwrap().map(|e| e.unwrap().file_name()).collect();
    files.sort();
    assert!(!files.is_empty());
    for f in &files {
        let (x, y) = (std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap());
        assert!(x == y, "{f:?} differs between two runs");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
