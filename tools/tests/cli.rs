//! `lepp-demo` and `lepp-report` end to end: their usage and exit codes, the
//! demo's pictures and convergence rates, a closed stdout.

#[path = "../../tests/programs/mod.rs"]
mod programs;

use programs::{ends_quietly, text, tmp};
use std::process::{Command, Output};

fn lepp_demo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lepp-demo")).args(args).output().expect("run lepp-demo")
}

fn lepp_report(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lepp-report")).args(args).output().expect("run lepp-report")
}

/// Their own usage, the exit codes of `lepp`.
#[test]
fn demo_and_report_usage() {
    let o = lepp_demo(&["--bogus"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("usage:\n  lepp-demo [--out DIR]"), "{:?}", text(&o));
    let o = lepp_demo(&["--help"]);
    assert!(o.status.success() && text(&o).0.contains("--unknowns N") && !text(&o).0.contains("lepp mesh"));
    for args in [vec![], vec!["paper"], vec!["bench", "bisection", "--bogus"], vec!["mesh"]] {
        let o = lepp_report(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {:?}", text(&o));
        assert!(text(&o).1.contains("usage:\n  lepp-report paper bisection"), "{args:?}");
    }
    let o = lepp_report(&["--help"]);
    assert!(o.status.success() && text(&o).0.contains("lepp-report bench delaunay --input DIR"));
}

#[test]
fn demo_writes_pictures_and_converges() {
    let d = tmp("demo");
    let o = lepp_demo(&["--out", d.to_str().unwrap()]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    // The number after `prefix` on its line of the output.
    let number = |prefix: &str| -> f64 {
        out.lines()
            .find_map(|l| l.strip_prefix(prefix))
            .and_then(|l| l.split_whitespace().next())
            .unwrap_or_else(|| panic!("no {prefix:?} line in\n{out}"))
            .parse()
            .unwrap()
    };
    let rate = number("fitted rate: ");
    assert!(rate <= -0.4, "{rate}");
    let uniform = number("uniform refinement rate: ");
    assert!((-0.42..=-0.2).contains(&uniform), "uniform rate {uniform}: the singularity should show");
    assert!(out.contains("energy err") && out.contains("estimator"), "{out}");
    for f in ["initial-mesh.svg", "middle-mesh.svg", "final-mesh.svg", "convergence.svg", "angles.svg"] {
        let svg = std::fs::read_to_string(d.join(f)).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{f}");
        assert!(out.contains(&d.join(f).display().to_string()), "{f} not named in\n{out}");
    }
}

/// `lepp-report bench bisection --threads 1,2`: a row per workload and
/// thread count in the JSON, each with its count, the same output hash at
/// both counts, and the memory probe run at both (or, without /proc, at
/// neither). Bad thread counts are command-line errors. No timing is checked.
#[test]
fn report_bench_bisection_at_two_thread_counts() {
    for bad in ["0", "1,1", "257", "two", "1,"] {
        let o = lepp_report(&["bench", "bisection", "--threads", bad]);
        assert_eq!(o.status.code(), Some(2), "--threads {bad}: {:?}", text(&o));
    }
    let o = lepp_report(&["bench", "bisection", "--probe-memory", "a", "--threads", "1,2"]);
    assert_eq!(o.status.code(), Some(2), "{:?}", text(&o));

    let d = tmp("bench-threads");
    let json = d.join("lepp.json");
    let o = lepp_report(&[
        "bench",
        "bisection",
        "--threads",
        "1,2",
        "--reps",
        "1",
        "--skip-d",
        "--json",
        json.to_str().unwrap(),
    ]);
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

/// `lepp-demo ... | head -0`: a closed stdout ends every command quietly
/// (exit 0, nothing on stderr, no panic); the demo still writes its pictures.
#[test]
fn a_closed_stdout_ends_quietly() {
    let d = tmp("closed-stdout-tools");
    let (demo, report) = (env!("CARGO_BIN_EXE_lepp-demo"), env!("CARGO_BIN_EXE_lepp-report"));
    let runs: [(&str, &[&str], Option<&str>); 6] = [
        (demo, &["--version"], None),
        (demo, &["--help"], None),
        (demo, &["--out", "OUT/demo"], Some("demo/angles.svg")),
        (report, &["--version"], None),
        (report, &["--help"], None),
        (report, &["paper", "bisection", "--quick"], None),
    ];
    for (exe, args, product) in runs {
        ends_quietly(exe, args, &d, product);
    }
}
