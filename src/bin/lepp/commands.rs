//! `lepp mesh`, `lepp refine`, `lepp coarsen`, `lepp quality`: the library on Triangle-format
//! files, gmsh `.msh`, MFEM `.mesh` and VTK `.vtk`/`.vtu`, output as VTK
//! (legacy or XML), SVG, Triangle `.node`/`.ele`, gmsh `.msh` (MSH 4.1, or
//! 2.2 with `--msh-version 2.2`) or MFEM `.mesh` (v1.0).

use crate::cli::{check_flags, option, CliError};
use crate::progress::Bar;
use crate::{errln, noteln};
use lepp::formats::{
    read_node, read_poly, write_file_with, writes_format, MshVersion, NodeFile, PolyFile, PolyLines, SvgColour,
    VtkEncoding, WriteError, WriteOptions, WRITE_FORMATS,
};
use lepp::quality::angle_histogram;
use lepp::{Mesh, Pslg, QualityParams, Strategy};
use std::path::{Path, PathBuf};

pub(crate) fn read_text(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| CliError::Failed(format!("cannot read {}: {e}", path.display())))
}

pub(crate) fn number<T: std::str::FromStr>(flag: &str, value: &str) -> Result<T, CliError> {
    value.parse().map_err(|_| CliError::Usage(format!("{flag}: cannot read {value:?} as a number")))
}

pub(crate) fn failed(e: impl std::fmt::Display) -> CliError {
    CliError::Failed(e.to_string())
}

/// Reads a mesh from a `.node`/`.ele` pair given by stem (Triangle's
/// numbered names included: `box.1` is `box.1.node` + `box.1.ele`) or by
/// its `.node`, `.ele` or `.poly` path, from a gmsh `.msh` file, an MFEM
/// `.mesh` file or a VTK `.vtk`/`.vtu` file; also
/// returns the number of the first triangle (the file's numbering: 1 for
/// `.msh`, whose triangles lepp numbers from 1 in the order of their element
/// tags; 0 for VTK and MFEM, whose triangles are numbered from 0 in file
/// order).
pub fn read_mesh(arg: &str) -> Result<(Mesh, i64), CliError> {
    // A command on a mesh given a `.poly` name reads the mesh of that stem,
    // as Triangle's -rp does (`read_file` would mesh the PSLG).
    let arg = arg.strip_suffix(".poly").unwrap_or(arg);
    let f = lepp::formats::read_file(Path::new(arg)).map_err(failed)?;
    for note in &f.notes {
        errln!("warning: {note}");
    }
    Ok((f.mesh, f.first_triangle))
}

/// Writes `mesh` to `out` by its extension (see [`write_file_with`]).
/// Returns the files written.
pub fn write_mesh(mesh: &Mesh, out: &str, options: &WriteOptions) -> Result<Vec<PathBuf>, CliError> {
    write_file_with(mesh, Path::new(out), options).map_err(|e| match e {
        WriteError::UnknownFormat { .. } => {
            CliError::Usage(format!("-o {out}: the output must end in {WRITE_FORMATS}"))
        }
        e => CliError::Failed(e.to_string()),
    })
}

/// `--colour angle|region|level` (SVG output only; default angle). `level`
/// (refinement generations since the input) only where `level_ok`.
fn colour(args: &[&str], level_ok: bool) -> Result<SvgColour, CliError> {
    match option(args, "--colour")? {
        None | Some("angle") => Ok(SvgColour::MinAngle),
        Some("region") => Ok(SvgColour::Region),
        Some("level") if level_ok => Ok(SvgColour::Level { max: 0 }),
        Some("level") => Err(CliError::Usage(
            "--colour level: Lepp-Delaunay flips edges, so its triangles have no refinement level; \
             use it with lepp refine"
                .into(),
        )),
        Some(c) => Err(CliError::Usage(format!(
            "--colour {c}: expected angle or region{}",
            if level_ok { " or level" } else { "" }
        ))),
    }
}

/// `--vtk-encoding ascii|binary|zlib` (`.vtu` output only; default ascii).
pub(crate) fn vtk_encoding(args: &[&str], out: &str) -> Result<VtkEncoding, CliError> {
    let e = match option(args, "--vtk-encoding")? {
        None => return Ok(VtkEncoding::Ascii),
        Some("ascii") => VtkEncoding::Ascii,
        Some("binary") => VtkEncoding::Base64,
        Some("zlib") => VtkEncoding::Zlib,
        Some(e) => return Err(CliError::Usage(format!("--vtk-encoding {e}: expected ascii, binary or zlib"))),
    };
    if !out.ends_with(".vtu") {
        return Err(CliError::Usage(format!("--vtk-encoding is for .vtu output, not {out}")));
    }
    Ok(e)
}

/// `--msh-version 4.1|2.2` (`.msh` output only; default 4.1).
pub(crate) fn msh_version(args: &[&str], out: &str) -> Result<MshVersion, CliError> {
    let v = match option(args, "--msh-version")? {
        None => return Ok(MshVersion::V41),
        Some("4.1") => MshVersion::V41,
        Some("2.2") => MshVersion::V22,
        Some(v) => return Err(CliError::Usage(format!("--msh-version {v}: expected 4.1 or 2.2"))),
    };
    if !out.ends_with(".msh") {
        return Err(CliError::Usage(format!("--msh-version is for .msh output, not {out}")));
    }
    Ok(v)
}

pub(crate) fn output<'a>(args: &[&'a str]) -> Result<&'a str, CliError> {
    let out =
        option(args, "-o")?.ok_or_else(|| CliError::Usage("-o OUT.{vtk,vtu,svg,msh,mesh,node} is required".into()))?;
    if !writes_format(Path::new(out)) {
        return Err(CliError::Usage(format!("-o {out}: the output must end in {WRITE_FORMATS}")));
    }
    Ok(out)
}

/// The one positional argument (the input file).
fn input<'a>(args: &[&'a str], with_value: &[&str]) -> Result<&'a str, CliError> {
    let mut found = Vec::new();
    let mut i = 0;
    while i < args.len() {
        if with_value.contains(&args[i]) {
            if i + 1 == args.len() {
                return Err(CliError::Usage(format!("{} needs a value", args[i])));
            }
            i += 2;
            continue;
        }
        if !args[i].starts_with('-') {
            found.push(args[i]);
        }
        i += 1;
    }
    match found.as_slice() {
        [one] => Ok(one),
        [] => Err(CliError::Usage("missing the input file".into())),
        _ => Err(CliError::Usage(format!("one input file expected, got {found:?}"))),
    }
}

/// Splits the arguments into flags (checked against `known` and
/// `with_value`) and the input.
pub(crate) fn checked<'a>(args: &[&'a str], known: &[&str], with_value: &[&str]) -> Result<&'a str, CliError> {
    let inp = input(args, with_value)?;
    let rest: Vec<&str> = args.iter().copied().filter(|a| *a != inp).collect();
    check_flags(&rest, known, with_value)?;
    Ok(inp)
}

pub(crate) fn print_written(files: &[PathBuf]) -> Result<(), CliError> {
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    noteln!("wrote {}", names.join(" and "))
}

/// `lepp mesh IN.poly [-q DEG] [-a AREA] [-c] [--strategy S] [--quiet] -o OUT`,
/// or `lepp mesh -r IN ...` (also implied by a mesh file: `.ele`, `.msh`,
/// `.mesh`, `.vtk`, `.vtu`): Triangle's `-rq`, quality refinement of an existing mesh.
pub fn mesh(args: &[&str]) -> Result<(), CliError> {
    let with_value = ["-q", "-a", "--strategy", "-o", "--colour", "--vtk-encoding", "--msh-version"];
    let inp = checked(args, &["--quiet", "-c", "-r"], &with_value)?;
    let out = output(args)?;
    let options = WriteOptions {
        colour: colour(args, false)?,
        vtk_encoding: vtk_encoding(args, out)?,
        msh_version: msh_version(args, out)?,
    };
    let mut params = QualityParams::default();
    if let Some(q) = option(args, "-q")? {
        let theta: f64 = number("-q", q)?;
        if !(0.0..60.0).contains(&theta) {
            return Err(CliError::Usage(format!("-q {q}: the angle must be in [0, 60)")));
        }
        params.min_angle_deg = Some(theta);
    }
    if let Some(a) = option(args, "-a")? {
        let area: f64 = number("-a", a)?;
        if !area.is_finite() {
            return Err(CliError::Usage(format!("-a {a}: the area must be finite")));
        }
        // As before: an area <= 0 means no bound.
        params.max_area = Some(area).filter(|&a| a > 0.0);
    }
    params.strategy = match option(args, "--strategy")? {
        None | Some("improved") => Strategy::Improved,
        Some("original") => Strategy::Original,
        Some("centroid") => Strategy::Centroid,
        Some(s) => return Err(CliError::Usage(format!("--strategy {s}: expected improved, original or centroid"))),
    };
    let p = Path::new(inp);
    let name = p.display().to_string();
    let ext = p.extension().and_then(|e| e.to_str());
    let existing = args.contains(&"-r") || matches!(ext, Some("ele" | "msh" | "mesh" | "vtk" | "vtu"));
    let mut mesh = if existing {
        if args.contains(&"-c") {
            return Err(CliError::Usage(format!("-c meshes a PSLG's convex hull; {inp} is a mesh (-r)")));
        }
        read_mesh(inp)?.0
    } else {
        pslg_mesh(inp, args.contains(&"-c"))?
    };
    let mut bar = Bar::new(args.contains(&"--quiet"));
    bar.phase("Lepp-Delaunay", false);
    let stats = {
        let mut show = |p: &lepp::Progress| bar.update(p);
        let mut budget = lepp::Budget { progress: Some(&mut show), ..lepp::Budget::default() };
        mesh.refine_quality(&params, Some(&mut budget), None)
    };
    bar.finish();
    let stats = stats.map_err(|e| CliError::Failed(format!("{name}: {e}")))?;
    noteln!(
        "{name}: {} vertices, {} triangles, angles {:.2}..{:.2} degrees, complete: {}",
        mesh.num_vertices(),
        mesh.num_triangles(),
        stats.min_angle_deg,
        stats.max_angle_deg,
        if stats.is_complete() { "yes" } else { "no" }
    )?;
    print_written(&write_mesh(&mesh, out, &options)?)?;
    Ok(())
}

/// The constrained Delaunay mesh of the PSLG of a `.poly` file (or of a
/// `.node` file's points). Errors and the warnings about hole points outside
/// the domain (ignored, as Triangle does) name the file, the line and the
/// file's numbering.
fn pslg_mesh(inp: &str, convex_hull: bool) -> Result<Mesh, CliError> {
    let p = Path::new(inp);
    let name = p.display().to_string();
    let mut poly = match p.extension().and_then(|e| e.to_str()) {
        Some("poly") => {
            let text = read_text(p)?;
            let node_path = p.with_extension("node");
            // A .poly with an empty vertex section takes the sibling .node.
            let first_word = text.lines().flat_map(|l| l.split('#').next().unwrap_or("").split_whitespace()).next();
            let nodes: Option<NodeFile> = if first_word == Some("0") && node_path.exists() {
                Some(read_node(&node_path.display().to_string(), &read_text(&node_path)?).map_err(failed)?)
            } else {
                None
            };
            read_poly(&name, &text, nodes.as_ref()).map_err(failed)?
        }
        Some("node") => {
            let nodes = read_node(&name, &read_text(p)?).map_err(failed)?;
            let lines =
                PolyLines { file: name.clone(), point_file: name.clone(), points: nodes.lines, ..PolyLines::default() };
            PolyFile {
                pslg: Pslg::from_points(nodes.vertices),
                first_index: nodes.first_index,
                point_markers: nodes.markers,
                lines,
            }
        }
        _ => {
            return Err(CliError::Usage(format!(
                "{inp}: the input must be a .poly or .node file, or a mesh with -r (a .node/.ele stem, .ele, .msh, \
                 .mesh, .vtk or .vtu)"
            )))
        }
    };
    poly.pslg.convex_hull |= convex_hull;
    let (mesh, report) = Mesh::from_pslg_with_report(&poly.pslg).map_err(|e| CliError::Failed(poly.explain(&e)))?;
    for &h in &report.exterior_holes {
        errln!("warning: {} lies outside the domain: ignored, as Triangle does", poly.hole(h));
    }
    Ok(mesh)
}

/// `lepp refine IN (--mark FILE | --area A | --angle DEG | --near X,Y,R) [--rounds N] [--quiet] -o OUT`.
pub fn refine(args: &[&str]) -> Result<(), CliError> {
    let with_value = [
        "--mark",
        "--area",
        "--volume",
        "--angle",
        "--near",
        "--rounds",
        "-o",
        "--colour",
        "--vtk-encoding",
        "--msh-version",
        "--view",
    ];
    let inp = checked(args, &["--quiet"], &with_value)?;
    let out = output(args)?;
    let colour = colour(args, true)?;
    let vtk_encoding = vtk_encoding(args, out)?;
    let msh_version = msh_version(args, out)?;
    let rounds: usize = match option(args, "--rounds")? {
        Some(r) => number("--rounds", r)?,
        None => 1,
    };
    if rounds == 0 || rounds > 64 {
        return Err(CliError::Usage(format!("--rounds {rounds}: expected 1..64")));
    }
    if lepp::formats::holds_tetrahedra(Path::new(inp)).unwrap_or(false) {
        return crate::tets::refine(args, inp, out, rounds, &WriteOptions { colour, vtk_encoding, msh_version });
    }
    for flag in ["--volume", "--view"] {
        if option(args, flag)?.is_some() {
            return Err(CliError::Usage(format!("{flag} is for tetrahedral meshes, and {inp} holds none")));
        }
    }
    let mut bar = Bar::new(args.contains(&"--quiet"));
    enum How {
        Mark(String),
        Area(f64),
        Angle(f64),
        Near([f64; 2], f64),
    }
    let mut hows = Vec::new();
    if let Some(f) = option(args, "--mark")? {
        hows.push(How::Mark(f.to_string()));
    }
    if let Some(a) = option(args, "--area")? {
        hows.push(How::Area(number("--area", a)?));
    }
    if let Some(a) = option(args, "--angle")? {
        hows.push(How::Angle(number("--angle", a)?));
    }
    if let Some(n) = option(args, "--near")? {
        let v: Vec<f64> = n.split(',').map(|w| number("--near", w.trim())).collect::<Result<_, _>>()?;
        match v.as_slice() {
            [x, y, r] if x.is_finite() && y.is_finite() && *r >= 0.0 => hows.push(How::Near([*x, *y], *r)),
            _ => return Err(CliError::Usage(format!("--near {n}: expected X,Y,R with R >= 0"))),
        }
    }
    let how = match hows.len() {
        1 => hows.pop().unwrap(),
        0 => return Err(CliError::Usage("give one of --mark FILE, --area A, --angle DEG, --near X,Y,R".into())),
        _ => return Err(CliError::Usage("give only one of --mark, --area, --angle, --near".into())),
    };
    if matches!(how, How::Mark(_)) && rounds > 1 {
        return Err(CliError::Usage("--mark names triangles of the input mesh: it takes no --rounds".into()));
    }
    let (mut mesh, base) = read_mesh(inp)?;
    // Refinement level of each triangle (bisections since the input mesh),
    // tracked only for --colour level.
    let track = matches!(colour, SvgColour::Level { .. }) && out.ends_with(".svg");
    let mut level = vec![0u32; if track { mesh.num_triangles() } else { 0 }];
    for round in 1..=rounds {
        match &how {
            How::Mark(file) => {
                let text = read_text(Path::new(file))?;
                // Numbered like the mesh file (from `base`).
                let (first, n) = (base, mesh.num_triangles() as i64);
                let mut ids = Vec::new();
                for (l, line) in text.lines().enumerate() {
                    for w in line.split('#').next().unwrap_or("").split_whitespace() {
                        let at = |what: String| CliError::Failed(format!("{file}:{}: {what}", l + 1));
                        let raw = w.parse::<i64>().map_err(|_| at(format!("cannot read {w:?} as a triangle index")))?;
                        if !(first..first + n).contains(&raw) {
                            let last = first + n - 1;
                            return Err(at(format!("triangle {raw} out of range (the mesh has {first}..={last})")));
                        }
                        ids.push((raw - first) as u32);
                    }
                }
                mesh.mark(&ids).map_err(|e| CliError::Failed(format!("{file}: {e}")))?;
            }
            How::Area(a) => mesh.mark_area_above(*a).map_err(|e| CliError::Usage(e.to_string()))?,
            How::Angle(d) => mesh.mark_min_angle_below(*d).map_err(|e| CliError::Usage(e.to_string()))?,
            How::Near(p, r) => mesh.mark_near(*p, *r).map_err(|e| CliError::Usage(e.to_string()))?,
        }
        // Nothing left to refine: later rounds would mark nothing either
        // (the marks depend only on the mesh), so stop here and say so.
        if mesh.num_marked() == 0 {
            let done = round - 1;
            noteln!(
                "round {round}: nothing marked ({} total); stopped after {done} round{} of {rounds}",
                mesh.num_triangles(),
                if done == 1 { "" } else { "s" }
            )?;
            break;
        }
        let areas: Vec<f64> =
            if track { (0..mesh.num_triangles() as u32).map(|t| area(&mesh, t)).collect() } else { Vec::new() };
        bar.phase(&if rounds > 1 { format!("round {round}/{rounds}") } else { "refining".into() }, true);
        let before = mesh.statistics();
        let stats = {
            let mut show = |p: &lepp::Progress| bar.update(p);
            let mut budget = lepp::Budget { progress: Some(&mut show), ..lepp::Budget::default() };
            mesh.refine_within(&mut budget)
        };
        bar.finish();
        let r = lepp::bisection::RefineReport { stats, before, after: mesh.statistics() };
        if track {
            level = next_levels(&mesh, &level, &areas);
        }
        noteln!(
            "round {round}: {} targets, {} new triangles ({} total), Avg Lepp* {:.3}, min angle {:.2} -> {:.2} degrees{}",
            r.stats.targets,
            r.stats.bisections,
            mesh.num_triangles(),
            r.stats.avg_lepp_star,
            r.before.quality.min_angle.min,
            r.after.quality.min_angle.min,
            if r.stats.is_complete() { "" } else { " (stopped early)" }
        )?;
    }
    if track {
        // The picture carries the levels as triangle markers.
        let mut picture = mesh.clone();
        let markers: Vec<i32> = level.iter().map(|&l| l.min(i32::MAX as u32) as i32).collect();
        picture.set_triangle_markers(&markers).map_err(failed)?;
        let max = markers.iter().copied().max().unwrap_or(0);
        noteln!("refinement levels 0..{max}")?;
        print_written(&write_mesh(
            &picture,
            out,
            &WriteOptions { colour: SvgColour::Level { max }, vtk_encoding, msh_version },
        )?)?;
    } else {
        print_written(&write_mesh(&mesh, out, &WriteOptions { colour, vtk_encoding, msh_version })?)?;
    }
    Ok(())
}

/// Area of triangle `t`.
fn area(mesh: &Mesh, t: u32) -> f64 {
    let [a, b, c] = mesh.points(t);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs()
}

/// Levels after a refine call: a triangle is `log2(area of its parent / its
/// area)` bisections (rounded; each bisection halves the area) below its
/// parent, whose level was `level[parent]`; `areas` are the parents' areas.
fn next_levels(mesh: &Mesh, level: &[u32], areas: &[f64]) -> Vec<u32> {
    (0..mesh.num_triangles() as u32)
        .map(|t| {
            let p = mesh.triangle_parent(t) as usize;
            let steps = (areas[p] / area(mesh, t)).log2().round().max(0.0);
            level[p] + steps as u32
        })
        .collect()
}

/// `lepp quality FILE`: a mesh file, or a `.poly` meshed as `lepp mesh`
/// meshes it before refining (its constrained Delaunay triangulation),
/// unless a mesh of its stem (`.ele`) is next to it: then that mesh, as
/// `lepp refine` reads it (Triangle's `-rp`).
pub fn quality(args: &[&str]) -> Result<(), CliError> {
    let inp = checked(args, &[], &[])?;
    let mesh = match inp.strip_suffix(".poly") {
        Some(stem) if !Path::new(&format!("{stem}.ele")).exists() => pslg_mesh(inp, false)?,
        _ => read_mesh(inp)?.0,
    };
    crate::cli::out(format_args!("{}", report(&mesh)))
}

/// The quality report: VTK measures, R_T, R_QE and the smallest-angle histogram.
pub fn report(mesh: &Mesh) -> String {
    use std::fmt::Write;
    let s = mesh.statistics();
    let q = &s.quality;
    let mut o = String::new();
    let _ =
        writeln!(o, "{} vertices, {} triangles, total area {:.6}", mesh.num_vertices(), q.num_triangles, q.total_area);
    let _ = writeln!(o, "{:<16} {:>12} {:>12} {:>12}", "measure (VTK)", "min", "max", "mean");
    for (name, m) in [
        ("min angle", q.min_angle),
        ("max angle", q.max_angle),
        ("aspect ratio", q.aspect_ratio),
        ("radius ratio", q.radius_ratio),
        ("edge ratio", q.edge_ratio),
        ("shape", q.shape),
        ("scaled Jacobian", q.scaled_jacobian),
        ("area", q.area),
    ] {
        let _ = writeln!(o, "{name:<16} {:>12.6} {:>12.6} {:>12.6}", m.min, m.max, m.mean);
    }
    let _ = writeln!(
        o,
        "R_T (terminal triangles) {:.4}, R_QE (quasi-equilateral) {:.4}",
        s.terminal_ratio, s.quasi_equilateral_ratio
    );
    let _ = writeln!(o, "smallest angle histogram (5 degree bins):");
    let h = angle_histogram(mesh, 5.0);
    let most = h.iter().copied().max().unwrap_or(0).max(1);
    for (i, &c) in h.iter().enumerate() {
        let bar = "#".repeat((c * 50).div_ceil(most));
        let _ = writeln!(o, "  {:>2}-{:>2} {:>9} {bar}", 5 * i, 5 * i + 5, c);
    }
    let _ = writeln!(o, "largest angle histogram (10 degree bins):");
    let mut h = [0usize; 12];
    for t in 0..mesh.num_triangles() as u32 {
        let a = lepp::quality::triangle_quality(&mesh.points(t)).max_angle;
        h[(((a - 60.0) / 10.0).max(0.0) as usize).min(11)] += 1;
    }
    let most = h.iter().copied().max().unwrap_or(0).max(1);
    for (i, &c) in h.iter().enumerate() {
        let bar = "#".repeat((c * 50).div_ceil(most));
        let _ = writeln!(o, "  {:>3}-{:>3} {:>9} {bar}", 60 + 10 * i, 70 + 10 * i, c);
    }
    o
}

/// `X,Y,R` with finite X, Y and R >= 0.
fn circle(flag: &str, value: &str) -> Result<([f64; 2], f64), CliError> {
    let v: Vec<f64> = value.split(',').map(|w| number(flag, w.trim())).collect::<Result<_, _>>()?;
    match v.as_slice() {
        [x, y, r] if x.is_finite() && y.is_finite() && *r >= 0.0 => Ok(([*x, *y], *r)),
        _ => Err(CliError::Usage(format!("{flag} {value}: expected X,Y,R with R >= 0"))),
    }
}

/// `lepp coarsen`: refine near a point, then coarsen away from another (the
/// history of the refinement lives in memory, not in mesh files).
pub fn coarsen(args: &[&str]) -> Result<(), CliError> {
    let with_value = ["--near", "--rounds", "--outside", "-o", "--colour", "--vtk-encoding", "--msh-version"];
    let inp = checked(args, &["--all"], &with_value)?;
    let out = output(args)?;
    let colour = colour(args, false)?;
    let Some(near) = option(args, "--near")? else {
        return Err(CliError::Usage("give --near X,Y,R (where to refine first)".into()));
    };
    let (p, r) = circle("--near", near)?;
    let rounds: usize = match option(args, "--rounds")? {
        Some(k) => number("--rounds", k)?,
        None => 1,
    };
    if rounds == 0 || rounds > 64 {
        return Err(CliError::Usage(format!("--rounds {rounds}: expected 1..64")));
    }
    let outside = option(args, "--outside")?.map(|o| circle("--outside", o)).transpose()?;
    let all = args.contains(&"--all");
    if outside.is_some() == all {
        return Err(CliError::Usage("give one of --outside X,Y,R or --all (what to coarsen)".into()));
    }
    let (mut mesh, _) = read_mesh(inp)?;
    let input = (mesh.num_vertices(), mesh.num_triangles());
    for _ in 0..rounds {
        mesh.mark_near(p, r).map_err(|e| CliError::Usage(e.to_string()))?;
        mesh.refine();
    }
    noteln!("refined: {} rounds near {near}, {} -> {} triangles", rounds, input.1, mesh.num_triangles())?;
    match outside {
        Some((q, s)) => mesh.mark_coarsen_where(|_, t| t.iter().all(|c| (c[0] - q[0]).hypot(c[1] - q[1]) > s)),
        None => mesh.mark_coarsen_all(),
    }
    let st = mesh.coarsen();
    noteln!(
        "coarsened: {} marked, {} vertices removed, {} levels, {} -> {} triangles, min angle {:.2} degrees",
        st.marked,
        st.vertices_removed,
        st.levels,
        st.triangles_before,
        st.triangles_after,
        mesh.statistics().quality.min_angle.min
    )?;
    let options = WriteOptions { colour, vtk_encoding: vtk_encoding(args, out)?, msh_version: msh_version(args, out)? };
    print_written(&write_mesh(&mesh, out, &options)?)?;
    Ok(())
}
