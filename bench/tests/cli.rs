//! `lepp-bench` end to end: its usage and exit codes, and `lepp-bench
//! bisection` at two thread counts on the meshes it builds in code (the
//! run.sh harnesses are not run here: they need ../shared and minutes).

#[path = "../../tests/programs/mod.rs"]
mod programs;

use programs::{ends_quietly, text, tmp};
use std::process::{Command, Output};

fn lepp_bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lepp-bench")).args(args).output().expect("run lepp-bench")
}

/// Its own usage, the exit codes of `lepp`; a closed stdout ends `--help`
/// and `--version` quietly.
#[test]
fn usage() {
    for args in [vec![], vec!["bench", "bisection"], vec!["bisection", "--bogus"], vec!["delaunay"]] {
        let o = lepp_bench(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {:?}", text(&o));
        assert!(text(&o).1.contains("usage:\n  lepp-bench bisection"), "{args:?}: {:?}", text(&o));
    }
    let o = lepp_bench(&["--help"]);
    assert!(o.status.success() && text(&o).0.contains("lepp-bench delaunay --input DIR"), "{:?}", text(&o));
    let d = tmp("closed-stdout-bench");
    for args in [&["--help"][..], &["--version"]] {
        ends_quietly(env!("CARGO_BIN_EXE_lepp-bench"), args, &d, None);
    }
}

/// `lepp-bench bisection --threads 1,2`: a row per workload and
/// thread count in the JSON, each with its count, the same output hash at
/// both counts, and the memory probe run at both (or, without /proc, at
/// neither). Bad thread counts are command-line errors. No timing is checked.
#[test]
fn bisection_at_two_thread_counts() {
    for bad in ["0", "1,1", "257", "two", "1,"] {
        let o = lepp_bench(&["bisection", "--threads", bad]);
        assert_eq!(o.status.code(), Some(2), "--threads {bad}: {:?}", text(&o));
    }
    let o = lepp_bench(&["bisection", "--probe-memory", "a", "--threads", "1,2"]);
    assert_eq!(o.status.code(), Some(2), "{:?}", text(&o));

    let d = tmp("bench-threads");
    let json = d.join("lepp.json");
    let o = lepp_bench(&["bisection", "--threads", "1,2", "--reps", "1", "--skip-d", "--json", json.to_str().unwrap()]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("refine call only, 1, 2 threads, taking turns"), "{out}");
    assert!(out.contains("2000 calls at 1 thread:") && out.contains("2000 calls at 2 threads:"), "{out}");
    assert!(!out.contains("WARNING"), "{out}");
    let rows: Vec<String> = std::fs::read_to_string(&json).unwrap().lines().map(String::from).collect();
    let field = |row: &str, key: &str| -> Option<String> {
        let at = row.find(&format!("\"{key}\": "))? + key.len() + 4;
        Some(row[at..].split([',', '}']).next()?.trim_matches('"').to_string())
    };
    assert_eq!(rows.len(), 6, "{rows:?}");
    for (k, w) in ["a_global", "b_random10", "c_point"].into_iter().enumerate() {
        let (one, two) = (&rows[2 * k], &rows[2 * k + 1]);
        for (row, n) in [(one, "1"), (two, "2")] {
            assert_eq!(field(row, "workload").as_deref(), Some(w), "{row}");
            assert_eq!(field(row, "threads").as_deref(), Some(n), "{row}");
            assert_eq!(field(row, "output_stable").as_deref(), Some("true"), "{row}");
        }
        for key in ["tri_out", "verts_out", "output_hash"] {
            assert_eq!(field(one, key), field(two, key), "{w} {key}");
        }
        let probed = |row: &str| field(row, "peak_bytes_per_tri").is_some();
        assert_eq!(probed(one), probed(two), "{w}: the memory probe at one thread count only");
        assert!(!probed(one) || k < 2, "{w}: probed");
    }
}

/// `lepp-bench bisection3d`: the input file written once and read back, a
/// verified row per workload in the JSON, the same output size as the
/// peer benchmark's rules give on a small cube (as scikit-fem's at n = 8);
/// a missing or foreign input is a failure, not a panic. No timing is checked.
#[test]
fn bisection3d_on_a_small_cube() {
    let d = tmp("bench-3d");
    let (input, json) = (d.join("kuhn.bin"), d.join("lepp3d.json"));
    let o = lepp_bench(&["bisection3d", "--write-input", input.to_str().unwrap(), "--n", "8"]);
    assert!(o.status.success() && text(&o).0.contains("3072 tetrahedra"), "{:?}", text(&o));
    let o = lepp_bench(&[
        "bisection3d",
        "--input",
        input.to_str().unwrap(),
        "--reps",
        "2",
        "--json",
        json.to_str().unwrap(),
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    let rows: Vec<String> = std::fs::read_to_string(&json).unwrap().lines().map(String::from).collect();
    assert_eq!(rows.len(), 3, "{rows:?}");
    // scikit-fem's and NGSolve's counts on the same input and marks
    for (row, (w, marked, out)) in
        rows.iter().zip([("a_all", 3072, 6172), ("b_centroid10", 301, 4476), ("c_corner10", 60, 3132)])
    {
        for want in [format!("\"workload\": \"{w}\""), format!("\"marked\": {marked},"), format!("\"tet_out\": {out},")]
        {
            assert!(row.contains(&want), "{want} in {row}");
        }
        assert!(row.contains("\"verify\": \"ok\""), "{row}");
    }
    for args in [
        vec!["bisection3d"],
        vec!["bisection3d", "--input", "Cargo.toml"],
        vec!["bisection3d", "--write-input", "x", "--n", "0"],
    ] {
        let o = lepp_bench(&args);
        assert!(matches!(o.status.code(), Some(1 | 2)), "{args:?}: {:?}", text(&o));
    }
}
