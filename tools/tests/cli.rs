//! `lepp-demo` and `lepp-report` end to end: their usage and exit codes, the
//! demo's pictures and convergence rates, a closed stdout. (`lepp-bench`:
//! bench/tests/cli.rs.)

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
    let o = lepp_report(&["bench", "bisection"]);
    assert!(text(&o).1.contains("\"bench\" is now the program lepp-bench"), "{:?}", text(&o));
    let o = lepp_report(&["--help"]);
    assert!(o.status.success() && text(&o).0.contains("lepp-report paper delaunay"), "{:?}", text(&o));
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

/// `lepp-report tets`: Kuhn tetrahedra keep their 45 degrees and one
/// similarity class per round of global refinement; the gmsh mesh is read.
#[test]
fn report_tets_runs() {
    let o = lepp_report(&["tets", "--rounds", "3"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let kuhn = out.split("## ").find(|s| s.starts_with("Kuhn cube 2^3 x 6, global")).expect("Kuhn section");
    assert!(kuhn.contains("| 3 | 384 | 45.000000 | 90.000000 | 1 |"), "{kuhn}");
    assert!(out.contains("Fichera corner"), "{out}");
    assert_eq!(lepp_report(&["tets", "--rounds", "x"]).status.code(), Some(2));
}
