//! `lepp._lepp`: the native half of the Python package, over the Rust API
//! (not the C ABI). The Python half (`python/lepp/__init__.py`) turns
//! array-likes into the NumPy arrays taken here (float64 coordinates, int64
//! indices, any memory order), wraps the results in classes (`RawMesh` in
//! `lepp.Mesh`, `RawTetMesh` in `lepp.TetMesh`) and documents them; this module does the work and every check of values, so that no
//! input reaches the core unchecked.
//!
//! Output arrays are fresh copies (int32 indices, as in the C ABI; -1 for
//! "none"). Refinement and meshing run without the GIL; a progress callback
//! takes it back for each call.

use lepp::budget::Progress;
use lepp::formats::{self, SvgColour, WriteError};
use lepp::mesh::MAX_THREADS;
use lepp::quality::triangle_quality;
use lepp::{Budget, Mesh, MeshError, Pslg, QualityParams, Region, Stop, Strategy, TetMesh, NONE};
use numpy::ndarray::{Array1, Array2, ArrayView2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::Path;
use std::time::{Duration, Instant};

create_exception!(_lepp, LeppError, PyValueError, "A fault lepp found, with lepp's message naming the culprit.");

fn err(e: impl std::fmt::Display) -> PyErr {
    LeppError::new_err(e.to_string())
}

fn check_cols<T>(what: &str, a: &ArrayView2<T>, cols: usize) -> PyResult<()> {
    if a.ncols() != cols {
        return Err(err(format!("{what}: expected shape (n, {cols}), got {:?}", a.shape())));
    }
    Ok(())
}

fn points_of(what: &str, a: &PyReadonlyArray2<f64>) -> PyResult<Vec<[f64; 2]>> {
    let a = a.as_array();
    check_cols(what, &a, 2)?;
    Ok(a.rows().into_iter().map(|r| [r[0], r[1]]).collect())
}

/// Index rows as `u32`, refusing negative and too large entries with the
/// core's message for an index out of range (`out_of_range(row, col, value)`).
fn index_rows<const K: usize>(
    what: &str,
    a: &PyReadonlyArray2<i64>,
    limit: usize,
    out_of_range: impl Fn(usize, usize, i64) -> String,
) -> PyResult<Vec<[u32; K]>> {
    let a = a.as_array();
    check_cols(what, &a, K)?;
    let mut out = Vec::with_capacity(a.nrows());
    for (row, r) in a.rows().into_iter().enumerate() {
        let mut x = [0u32; K];
        for (col, &v) in r.iter().enumerate() {
            if v < 0 || v as u64 >= limit as u64 {
                return Err(err(out_of_range(row, col, v)));
            }
            x[col] = v as u32;
        }
        out.push(x);
    }
    Ok(out)
}

fn i32_vec(what: &'static str, a: &PyReadonlyArray1<i64>, expected: usize) -> PyResult<Vec<i32>> {
    let a = a.as_array();
    if a.len() != expected {
        return Err(err(MeshError::WrongLength { what, expected, got: a.len() }));
    }
    a.iter()
        .enumerate()
        .map(|(k, &v)| {
            i32::try_from(v).map_err(|_| err(format!("{what}: entry {k} = {v} does not fit a 32-bit marker")))
        })
        .collect()
}

fn stop_name(s: Stop) -> &'static str {
    match s {
        Stop::Finished => "finished",
        Stop::SizeLimit => "size_limit",
        Stop::TimeLimit => "time_limit",
        Stop::Cancelled => "cancelled",
        Stop::IndexLimit => "index_limit",
        Stop::Precision => "precision",
    }
}

fn matrix<T: numpy::Element>(py: Python<'_>, rows: usize, cols: usize, v: Vec<T>) -> Bound<'_, PyArray2<T>> {
    Array2::from_shape_vec((rows, cols), v).expect("rows * cols entries").into_pyarray(py)
}

fn index(v: u32) -> i32 {
    if v == NONE {
        -1
    } else {
        v as i32
    }
}

/// The limits of one call (the Python budget's fields).
#[derive(Clone, Copy)]
struct Limits {
    max_seconds: Option<f64>,
    max_triangles: Option<usize>,
    max_vertices: Option<usize>,
    progress_interval: usize,
}

impl Limits {
    /// The time limit (None: no limit), checked by the core.
    fn time_limit(&self) -> PyResult<Option<Duration>> {
        Ok(match self.max_seconds {
            Some(s) => Budget::time_limit_of(s).map_err(err)?,
            None => None,
        })
    }
}

/// Runs `f` without the GIL under a budget made of `limits` and the Python
/// `progress` callable (called with a dict, the element count under
/// `size_key`; `False` cancels; an exception cancels and is raised
/// afterwards). Returns `f`'s result and its time in
/// seconds, measured in Rust around `f` alone.
fn run_budgeted<R: Send>(
    py: Python<'_>,
    size_key: &'static str,
    limits: Limits,
    progress: Option<PyObject>,
    f: impl FnOnce(&mut Budget) -> R + Send,
) -> PyResult<(R, f64)> {
    let time_limit = limits.time_limit()?;
    let (r, error, secs) = py.allow_threads(move || {
        let mut error: Option<PyErr> = None;
        let mut call = |p: &Progress| -> bool {
            let Some(cb) = progress.as_ref() else { return true };
            Python::with_gil(|py| {
                let d = PyDict::new(py);
                let info = (|| -> PyResult<Py<PyAny>> {
                    d.set_item("targets", p.targets)?;
                    d.set_item("processed", p.processed)?;
                    d.set_item("vertices", p.vertices)?;
                    d.set_item(size_key, p.triangles)?;
                    d.set_item("elapsed", p.elapsed.as_secs_f64())?;
                    cb.call1(py, (d,))
                })();
                match info {
                    Ok(v) => !v.bind(py).is(&*pyo3::types::PyBool::new(py, false)),
                    Err(e) => {
                        error = Some(e);
                        false
                    }
                }
            })
        };
        let has_progress = progress.is_some();
        let mut budget = Budget {
            max_vertices: limits.max_vertices,
            max_triangles: limits.max_triangles,
            time_limit,
            progress: if has_progress { Some(&mut call) } else { None },
            progress_interval: limits.progress_interval,
        };
        let start = Instant::now();
        let r = f(&mut budget);
        let secs = start.elapsed().as_secs_f64();
        (r, error, secs)
    });
    match error {
        Some(e) => Err(e),
        None => Ok((r, secs)),
    }
}

/// The mesh (`lepp.Mesh` wraps it).
#[pyclass(module = "lepp._lepp")]
#[derive(Clone)]
struct RawMesh {
    mesh: Mesh,
}

#[pymethods]
impl RawMesh {
    #[new]
    fn new(points: PyReadonlyArray2<f64>, triangles: PyReadonlyArray2<i64>) -> PyResult<Self> {
        let vertices = points_of("points", &points)?;
        let n = vertices.len();
        let tris = index_rows::<3>("triangles", &triangles, n, |t, corner, index| {
            MeshError::VertexIndexOutOfRange { triangle: t, corner, index, num_vertices: n }.to_string()
        })?;
        Ok(RawMesh { mesh: Mesh::from_triangles(vertices, &tris).map_err(err)? })
    }

    #[staticmethod]
    #[pyo3(signature = (points, segments, segment_markers, holes, regions, convex_hull))]
    fn from_pslg(
        py: Python<'_>,
        points: PyReadonlyArray2<f64>,
        segments: PyReadonlyArray2<i64>,
        segment_markers: Option<PyReadonlyArray1<i64>>,
        holes: PyReadonlyArray2<f64>,
        regions: PyReadonlyArray2<f64>,
        convex_hull: bool,
    ) -> PyResult<Self> {
        let points = points_of("points", &points)?;
        let n = points.len();
        let segs = index_rows::<2>("segments", &segments, n, |s, end, index| {
            lepp::PslgError::SegmentIndexOutOfRange { segment: s, end, index, num_points: n }.to_string()
        })?;
        let segment_markers = match segment_markers {
            Some(m) => i32_vec("segment markers", &m, segs.len())?,
            None => Vec::new(),
        };
        let holes = points_of("holes", &holes)?;
        let regions_view = regions.as_array();
        check_cols("regions", &regions_view, 4)?;
        let mut region_list = Vec::with_capacity(regions_view.nrows());
        for (k, r) in regions_view.rows().into_iter().enumerate() {
            if !(r[2].fract() == 0.0 && (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&r[2])) {
                return Err(err(format!("region {k}: id {} is not a 32-bit integer", r[2])));
            }
            region_list.push(Region { point: [r[0], r[1]], id: r[2] as i32, max_area: r[3] });
        }
        let pslg = Pslg { points, segments: segs, segment_markers, holes, regions: region_list, convex_hull };
        let mesh = py.allow_threads(|| Mesh::from_pslg(&pslg)).map_err(err)?;
        Ok(RawMesh { mesh })
    }

    fn copy(&self) -> Self {
        self.clone()
    }

    fn num_vertices(&self) -> usize {
        self.mesh.num_vertices()
    }

    fn num_triangles(&self) -> usize {
        self.mesh.num_triangles()
    }

    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self.mesh.vertices();
        matrix(py, v.len(), 2, v.iter().flatten().copied().collect())
    }

    fn triangles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        matrix(py, m.num_triangles(), 3, m.triangles().flatten().map(index).collect())
    }

    fn neighbors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        let v = (0..m.num_triangles() as u32).flat_map(|t| m.neighbors(t)).map(index).collect();
        matrix(py, m.num_triangles(), 3, v)
    }

    fn edge_markers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        matrix(py, m.num_triangles(), 3, (0..m.num_triangles() as u32).flat_map(|t| m.edge_markers(t)).collect())
    }

    fn set_edge_markers(&mut self, markers: PyReadonlyArray2<i64>) -> PyResult<()> {
        let a = markers.as_array();
        check_cols("edge markers", &a, 3)?;
        if a.nrows() != self.mesh.num_triangles() {
            return Err(err(MeshError::WrongLength {
                what: "edge markers (rows)",
                expected: self.mesh.num_triangles(),
                got: a.nrows(),
            }));
        }
        let mut rows = Vec::with_capacity(a.nrows());
        for (t, r) in a.rows().into_iter().enumerate() {
            let mut x = [0i32; 3];
            for (i, &v) in r.iter().enumerate() {
                x[i] = i32::try_from(v).map_err(|_| {
                    err(format!("edge markers: triangle {t}, edge {i}: {v} does not fit a 32-bit marker"))
                })?;
            }
            rows.push(x);
        }
        self.mesh.set_edge_markers(&rows).map_err(err)
    }

    fn constrained<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        let m = &self.mesh;
        let v = (0..m.num_triangles() as u32).flat_map(|t| (0..3).map(move |i| m.is_constrained(t, i))).collect();
        matrix(py, m.num_triangles(), 3, v)
    }

    fn triangle_markers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        let m = &self.mesh;
        Array1::from_iter((0..m.num_triangles() as u32).map(|t| m.triangle_marker(t))).into_pyarray(py)
    }

    fn set_triangle_markers(&mut self, markers: PyReadonlyArray1<i64>) -> PyResult<()> {
        let v = i32_vec("triangle markers", &markers, self.mesh.num_triangles())?;
        self.mesh.set_triangle_markers(&v).map_err(err)
    }

    fn set_edge_markers_by_vertices(
        &mut self,
        edges: PyReadonlyArray2<i64>,
        markers: PyReadonlyArray1<i64>,
    ) -> PyResult<()> {
        let n = self.mesh.num_vertices();
        let pairs = index_rows::<2>("edges", &edges, n, |k, _, v| {
            format!("entry {k}: vertex index {v} out of range (mesh has {n} vertices)")
        })?;
        let markers = i32_vec("markers", &markers, pairs.len())?;
        let list: Vec<([u32; 2], i32)> = pairs.into_iter().zip(markers).collect();
        self.mesh.set_edge_markers_by_vertices(&list).map_err(err)
    }

    fn boundary_edges<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray2<i32>>, Bound<'py, PyArray1<i32>>) {
        let b = self.mesh.boundary_edges();
        let edges = matrix(py, b.len(), 2, b.iter().flat_map(|e| e.0).map(index).collect());
        (edges, Array1::from_iter(b.iter().map(|e| e.1)).into_pyarray(py))
    }

    fn mark(&mut self, indices: PyReadonlyArray1<i64>) -> PyResult<()> {
        let list = self.triangle_list(&indices)?;
        self.mesh.mark(&list).map_err(err)
    }

    fn mark_mask(&mut self, mask: PyReadonlyArray1<bool>) -> PyResult<()> {
        let a = mask.as_array();
        if a.len() != self.mesh.num_triangles() {
            return Err(err(MeshError::WrongLength {
                what: "mask",
                expected: self.mesh.num_triangles(),
                got: a.len(),
            }));
        }
        let list: Vec<u32> = a.iter().enumerate().filter(|(_, &b)| b).map(|(t, _)| t as u32).collect();
        self.mesh.mark(&list).map_err(err)
    }

    fn mark_all(&mut self) {
        self.mesh.mark_all();
    }

    fn clear_marks(&mut self) {
        self.mesh.clear_marks();
    }

    fn marked<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        Array1::from_iter(self.mesh.marked().iter().map(|&t| index(t))).into_pyarray(py)
    }

    /// The threads Lepp-Bisection may use, 1 to `MAX_THREADS`; the core
    /// refuses anything else (an int beyond 64 bits as the nearest 64-bit one)
    /// and the setting stays.
    fn set_num_threads(&mut self, n: &Bound<'_, PyAny>) -> PyResult<()> {
        let k = n.extract::<i64>().unwrap_or(if n.lt(0)? { i64::MIN } else { i64::MAX });
        self.mesh.set_num_threads(k).map_err(err)
    }

    fn num_threads(&self) -> usize {
        self.mesh.num_threads()
    }

    /// Lepp-Bisection of the marked triangles without the GIL. Returns the
    /// statistics as a dict, with `seconds`: the refine's own time in Rust.
    #[pyo3(signature = (max_seconds, max_triangles, max_vertices, progress, progress_interval))]
    fn refine<'py>(
        &mut self,
        py: Python<'py>,
        max_seconds: Option<f64>,
        max_triangles: Option<usize>,
        max_vertices: Option<usize>,
        progress: Option<PyObject>,
        progress_interval: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let limits = Limits { max_seconds, max_triangles, max_vertices, progress_interval };
        let mesh = &mut self.mesh;
        let (s, secs) = run_budgeted(py, "triangles", limits, progress, move |b| mesh.refine_within(b))?;
        let d = PyDict::new(py);
        d.set_item("targets", s.targets)?;
        d.set_item("processed", s.processed)?;
        d.set_item("bisections", s.bisections)?;
        d.set_item("new_vertices", s.new_vertices)?;
        d.set_item("avg_lepp_star", s.avg_lepp_star)?;
        d.set_item("max_lepp_length", s.max_lepp_length)?;
        d.set_item("stop", stop_name(s.stop))?;
        d.set_item("seconds", secs)?;
        Ok(d)
    }

    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (min_angle, max_area, strategy, constrained_first, max_new_vertices, min_edge_fraction,
                        max_seconds, max_triangles, max_vertices, progress, progress_interval))]
    fn refine_quality<'py>(
        &mut self,
        py: Python<'py>,
        min_angle: Option<f64>,
        max_area: Option<f64>,
        strategy: &str,
        constrained_first: bool,
        max_new_vertices: Option<u64>,
        min_edge_fraction: Option<f64>,
        max_seconds: Option<f64>,
        max_triangles: Option<usize>,
        max_vertices: Option<usize>,
        progress: Option<PyObject>,
        progress_interval: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let strategy = match strategy {
            "improved" => Strategy::Improved,
            "original" => Strategy::Original,
            "centroid" => Strategy::Centroid,
            other => {
                return Err(err(format!("strategy {other:?}: expected \"improved\", \"original\" or \"centroid\"")))
            }
        };
        let params = QualityParams {
            min_angle_deg: min_angle,
            max_area,
            strategy,
            constrained_first,
            max_new_vertices,
            min_edge_fraction,
        };
        let limits = Limits { max_seconds, max_triangles, max_vertices, progress_interval };
        let mesh = &mut self.mesh;
        let (s, secs) =
            run_budgeted(py, "triangles", limits, progress, move |b| mesh.refine_quality(&params, Some(b), None))?;
        let s = s.map_err(err)?;
        let d = PyDict::new(py);
        d.set_item("targets", s.targets)?;
        d.set_item("processed", s.processed)?;
        d.set_item("new_vertices", s.new_vertices())?;
        d.set_item("terminal_midpoints", s.terminal_midpoints)?;
        d.set_item("constrained_midpoints", s.constrained_midpoints)?;
        d.set_item("midsize_midpoints", s.midsize_midpoints)?;
        d.set_item("centroids", s.centroids)?;
        d.set_item("flips", s.flips)?;
        d.set_item("newly_constrained_edges", s.newly_constrained_edges)?;
        d.set_item("min_input_angle", s.min_input_angle_deg)?;
        d.set_item("small_input_angles", s.small_input_angles)?;
        d.set_item("min_angle", s.min_angle_deg)?;
        d.set_item("max_angle", s.max_angle_deg)?;
        d.set_item("bad_left", s.bad_left)?;
        d.set_item("bad_at_input_corners", s.bad_at_input_corners)?;
        d.set_item("set_aside_at_floor", s.set_aside_at_floor)?;
        d.set_item("set_aside_other", s.set_aside_other)?;
        d.set_item("stop", stop_name(s.stop))?;
        d.set_item("seconds", secs)?;
        Ok(d)
    }

    fn mark_coarsen(&mut self, indices: PyReadonlyArray1<i64>) -> PyResult<()> {
        let list = self.triangle_list(&indices)?;
        self.mesh.mark_coarsen(&list).map_err(err)
    }

    fn mark_coarsen_all(&mut self) {
        self.mesh.mark_coarsen_all();
    }

    fn clear_coarsen_marks(&mut self) {
        self.mesh.clear_coarsen_marks();
    }

    /// Conforming coarsening of the marked triangles without the GIL (a time
    /// limit or the progress callback can stop it between two merges).
    #[pyo3(signature = (max_seconds, progress, progress_interval))]
    fn coarsen<'py>(
        &mut self,
        py: Python<'py>,
        max_seconds: Option<f64>,
        progress: Option<PyObject>,
        progress_interval: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let limits = Limits { max_seconds, max_triangles: None, max_vertices: None, progress_interval };
        let mesh = &mut self.mesh;
        let (s, secs) = run_budgeted(py, "triangles", limits, progress, move |b| mesh.coarsen_within(b))?;
        let d = PyDict::new(py);
        d.set_item("marked", s.marked)?;
        d.set_item("vertices_removed", s.vertices_removed)?;
        d.set_item("triangles_before", s.triangles_before)?;
        d.set_item("triangles_after", s.triangles_after)?;
        d.set_item("levels", s.levels)?;
        d.set_item("stop", stop_name(s.stop))?;
        d.set_item("seconds", secs)?;
        Ok(d)
    }

    fn vertex_origins<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        let m = &self.mesh;
        Array1::from_iter((0..m.num_vertices() as u32).map(|v| index(m.vertex_origin(v)))).into_pyarray(py)
    }

    fn triangle_targets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        let maps = self.mesh.coarsen_maps();
        let n = maps.previous_num_triangles() as u32;
        Array1::from_iter((0..n).map(|t| index(maps.triangle_target(t)))).into_pyarray(py)
    }

    /// P1 restriction over the last coarsen call, one column at a time.
    fn restrict<'py>(&self, py: Python<'py>, values: PyReadonlyArray2<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = values.as_array();
        let k = v.ncols();
        let columns: Vec<Vec<f64>> =
            (0..k).map(|c| self.mesh.restrict_p1(&v.column(c).to_vec())).collect::<Result<_, _>>().map_err(err)?;
        let n = columns.first().map_or(self.mesh.num_vertices(), Vec::len);
        let flat = (0..n).flat_map(|i| columns.iter().map(move |col| col[i])).collect();
        Ok(Array2::from_shape_vec((n, k), flat).expect("n * k values").into_pyarray(py))
    }

    fn previous_num_vertices(&self) -> usize {
        self.mesh.previous_num_vertices()
    }

    fn previous_num_triangles(&self) -> usize {
        self.mesh.previous_num_triangles()
    }

    fn triangle_parents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        let m = &self.mesh;
        Array1::from_iter((0..m.num_triangles() as u32).map(|t| index(m.triangle_parent(t)))).into_pyarray(py)
    }

    fn vertex_parents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        let v = (0..m.num_vertices() as u32).flat_map(|v| m.vertex_parents(v)).map(index).collect();
        matrix(py, m.num_vertices(), 2, v)
    }

    fn interpolate<'py>(&self, py: Python<'py>, values: PyReadonlyArray2<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let a = values.as_array();
        let k = a.ncols();
        let flat: Vec<f64> = a.iter().copied().collect(); // row-major whatever the layout
        if a.nrows() != self.mesh.previous_num_vertices() {
            return Err(err(format!(
                "values: expected {} rows (the vertices before the last refine), got {}",
                self.mesh.previous_num_vertices(),
                a.nrows()
            )));
        }
        let out = self.mesh.interpolate(&flat, k).map_err(err)?;
        Ok(matrix(py, self.mesh.num_vertices(), k, out))
    }

    /// The eight quality measures of every triangle, as arrays by name.
    fn quality<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.mesh;
        let q: Vec<_> = (0..m.num_triangles() as u32).map(|t| triangle_quality(&m.points(t))).collect();
        let d = PyDict::new(py);
        type Measure = fn(&lepp::quality::TriangleQuality) -> f64;
        let measures: [(&str, Measure); 8] = [
            ("min_angle", |x| x.min_angle),
            ("max_angle", |x| x.max_angle),
            ("aspect_ratio", |x| x.aspect_ratio),
            ("radius_ratio", |x| x.radius_ratio),
            ("edge_ratio", |x| x.edge_ratio),
            ("shape", |x| x.shape),
            ("scaled_jacobian", |x| x.scaled_jacobian),
            ("area", |x| x.area),
        ];
        for (name, f) in measures {
            d.set_item(name, Array1::from_iter(q.iter().map(f)).into_pyarray(py))?;
        }
        Ok(d)
    }

    fn verify(&self) -> PyResult<()> {
        self.mesh.verify().map_err(err)
    }

    /// `msh_version`: "4.1" or "2.2", for a `.msh` path only.
    #[pyo3(signature = (path, msh_version = "4.1"))]
    fn write(&self, path: &str, msh_version: &str) -> PyResult<Vec<String>> {
        let msh_version = match msh_version {
            "4.1" => formats::MshVersion::V41,
            "2.2" => formats::MshVersion::V22,
            v => return Err(err(format!("msh_version {v:?}: expected \"4.1\" or \"2.2\""))),
        };
        if msh_version != formats::MshVersion::V41 && !path.ends_with(".msh") {
            return Err(err(format!("msh_version is for .msh files, not {path}")));
        }
        let options = formats::WriteOptions { colour: SvgColour::MinAngle, msh_version, ..Default::default() };
        match formats::write_file_with(&self.mesh, Path::new(path), &options) {
            Ok(files) => Ok(files.iter().map(|p| p.display().to_string()).collect()),
            Err(e @ WriteError::UnknownFormat { .. }) => Err(err(e)),
            Err(e) => Err(PyOSError::new_err(e.to_string())),
        }
    }

    #[staticmethod]
    fn read(py: Python<'_>, path: &str) -> PyResult<Self> {
        match py.allow_threads(|| formats::read_file(Path::new(path))) {
            Ok(f) => Ok(RawMesh { mesh: f.mesh }),
            Err(e @ formats::ReadError::Io { .. }) => Err(PyOSError::new_err(e.to_string())),
            Err(e) => Err(err(e)),
        }
    }
}

impl RawMesh {
    /// `indices` as triangle numbers; a negative or too large one is named
    /// with its entry, and nothing is marked.
    fn triangle_list(&self, indices: &PyReadonlyArray1<i64>) -> PyResult<Vec<u32>> {
        let m = self.mesh.num_triangles();
        let mut list = Vec::with_capacity(indices.len()?);
        for (position, &index) in indices.as_array().iter().enumerate() {
            if index < 0 || index as u64 >= m as u64 {
                return Err(err(MeshError::TriangleIndexOutOfRange { position, index, num_triangles: m }));
            }
            list.push(index as u32);
        }
        Ok(list)
    }
}

/// The tetrahedral mesh (`lepp.TetMesh` wraps it), with the list of input
/// tetrahedra building reoriented.
#[pyclass(module = "lepp._lepp")]
#[derive(Clone)]
struct RawTetMesh {
    mesh: TetMesh,
    reoriented: Vec<u32>,
}

#[pymethods]
impl RawTetMesh {
    /// Indices go to the core as given (int64), so that every range fault
    /// is the core's message with the index as the caller wrote it.
    #[new]
    fn new(points: PyReadonlyArray2<f64>, tetrahedra: PyReadonlyArray2<i64>) -> PyResult<Self> {
        let p = points.as_array();
        check_cols("points", &p, 3)?;
        let vertices: Vec<[f64; 3]> = p.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let t = tetrahedra.as_array();
        check_cols("tetrahedra", &t, 4)?;
        let corners: Vec<i64> = t.iter().copied().collect(); // row-major whatever the layout
        let (mesh, report) = TetMesh::from_numbered(vertices, &corners, 0).map_err(err)?;
        Ok(RawTetMesh { mesh, reoriented: report.reoriented })
    }

    fn copy(&self) -> Self {
        self.clone()
    }

    fn num_vertices(&self) -> usize {
        self.mesh.num_vertices()
    }

    fn num_tetrahedra(&self) -> usize {
        self.mesh.num_tetrahedra()
    }

    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v = self.mesh.vertices();
        matrix(py, v.len(), 3, v.iter().flatten().copied().collect())
    }

    fn tetrahedra<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        matrix(py, m.num_tetrahedra(), 4, m.tetrahedra().flatten().map(index).collect())
    }

    fn neighbors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        let v = (0..m.num_tetrahedra() as u32).flat_map(|t| m.neighbors(t)).map(index).collect();
        matrix(py, m.num_tetrahedra(), 4, v)
    }

    fn reoriented<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        Array1::from_iter(self.reoriented.iter().map(|&t| index(t))).into_pyarray(py)
    }

    fn regions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        let m = &self.mesh;
        Array1::from_iter((0..m.num_tetrahedra() as u32).map(|t| m.region(t))).into_pyarray(py)
    }

    fn set_regions(&mut self, regions: PyReadonlyArray1<i64>) -> PyResult<()> {
        let v = i32_vec("region markers", &regions, self.mesh.num_tetrahedra())?;
        self.mesh.set_regions(&v).map_err(err)
    }

    fn face_markers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        let v = (0..m.num_tetrahedra() as u32).flat_map(|t| m.face_markers(t)).collect();
        matrix(py, m.num_tetrahedra(), 4, v)
    }

    fn set_face_markers(&mut self, markers: PyReadonlyArray2<i64>) -> PyResult<()> {
        let a = markers.as_array();
        check_cols("face markers", &a, 4)?;
        if a.nrows() != self.mesh.num_tetrahedra() {
            return Err(err(MeshError::WrongLength {
                what: "face markers (rows)",
                expected: self.mesh.num_tetrahedra(),
                got: a.nrows(),
            }));
        }
        let mut rows = Vec::with_capacity(a.nrows());
        for (t, r) in a.rows().into_iter().enumerate() {
            let mut x = [0i32; 4];
            for (i, &v) in r.iter().enumerate() {
                x[i] = i32::try_from(v).map_err(|_| {
                    err(format!("face markers: tetrahedron {t}, face {i}: {v} does not fit a 32-bit marker"))
                })?;
            }
            rows.push(x);
        }
        self.mesh.set_face_markers(&rows).map_err(err)
    }

    fn set_face_markers_by_vertices(
        &mut self,
        faces: PyReadonlyArray2<i64>,
        markers: PyReadonlyArray1<i64>,
    ) -> PyResult<()> {
        let n = self.mesh.num_vertices();
        let triples = index_rows::<3>("faces", &faces, n, |k, _, v| {
            format!("entry {k}: vertex index {v} out of range (mesh has {n} vertices)")
        })?;
        let markers = i32_vec("markers", &markers, triples.len())?;
        let list: Vec<([u32; 3], i32)> = triples.into_iter().zip(markers).collect();
        self.mesh.set_face_markers_by_vertices(&list).map_err(err)
    }

    fn mark(&mut self, indices: PyReadonlyArray1<i64>) -> PyResult<()> {
        let a = indices.as_array();
        self.mesh.mark_numbered(a.len(), 0, |k| a[k]).map_err(err)
    }

    fn mark_mask(&mut self, mask: PyReadonlyArray1<bool>) -> PyResult<()> {
        let a = mask.as_array();
        if a.len() != self.mesh.num_tetrahedra() {
            return Err(err(MeshError::WrongLength {
                what: "mask",
                expected: self.mesh.num_tetrahedra(),
                got: a.len(),
            }));
        }
        let list: Vec<u32> = a.iter().enumerate().filter(|(_, &b)| b).map(|(t, _)| t as u32).collect();
        self.mesh.mark(&list).map_err(err)
    }

    fn mark_all(&mut self) {
        self.mesh.mark_all();
    }

    fn clear_marks(&mut self) {
        self.mesh.clear_marks();
    }

    fn mark_volume_above(&mut self, max_volume: f64) -> PyResult<()> {
        self.mesh.mark_volume_above(max_volume).map_err(err)
    }

    fn mark_min_dihedral_below(&mut self, degrees: f64) -> PyResult<()> {
        self.mesh.mark_min_dihedral_below(degrees).map_err(err)
    }

    /// Quality summaries over the tetrahedra, VTK's definitions:
    /// `{measure: (min, max, mean)}` and the total volume.
    fn quality(&self) -> (Vec<(&'static str, [f64; 3])>, f64) {
        let m = &self.mesh;
        let q = lepp::tet_quality::summarize(m.vertices(), &m.tetrahedra().collect::<Vec<_>>());
        let s = |x: lepp::quality::Summary| [x.min, x.max, x.mean];
        let rows = vec![
            ("min_dihedral", s(q.min_dihedral)),
            ("max_dihedral", s(q.max_dihedral)),
            ("radius_ratio", s(q.radius_ratio)),
            ("aspect_ratio", s(q.aspect_ratio)),
            ("edge_ratio", s(q.edge_ratio)),
            ("scaled_jacobian", s(q.scaled_jacobian)),
            ("volume", s(q.volume)),
        ];
        (rows, q.total_volume)
    }

    fn mark_near(&mut self, point: [f64; 3], radius: f64) -> PyResult<()> {
        self.mesh.mark_near(point, radius).map_err(err)
    }

    fn marked<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        Array1::from_iter(self.mesh.marked().iter().map(|&t| index(t))).into_pyarray(py)
    }

    /// Lepp-Bisection of the marked tetrahedra without the GIL; the
    /// statistics as a dict, with `seconds` measured in Rust.
    #[pyo3(signature = (max_seconds, max_tetrahedra, max_vertices, progress, progress_interval))]
    fn refine<'py>(
        &mut self,
        py: Python<'py>,
        max_seconds: Option<f64>,
        max_tetrahedra: Option<usize>,
        max_vertices: Option<usize>,
        progress: Option<PyObject>,
        progress_interval: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let limits = Limits { max_seconds, max_triangles: max_tetrahedra, max_vertices, progress_interval };
        let mesh = &mut self.mesh;
        let (s, secs) = run_budgeted(py, "tetrahedra", limits, progress, move |b| mesh.refine_within(b))?;
        let d = PyDict::new(py);
        d.set_item("targets", s.targets)?;
        d.set_item("processed", s.processed)?;
        d.set_item("bisections", s.bisections)?;
        d.set_item("new_vertices", s.new_vertices)?;
        d.set_item("max_path_length", s.max_path_length)?;
        d.set_item("stop", stop_name(s.stop))?;
        d.set_item("seconds", secs)?;
        Ok(d)
    }

    fn previous_num_vertices(&self) -> usize {
        self.mesh.previous_num_vertices()
    }

    fn previous_num_tetrahedra(&self) -> usize {
        self.mesh.previous_num_tetrahedra()
    }

    fn tetrahedron_parents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i32>> {
        let m = &self.mesh;
        Array1::from_iter((0..m.num_tetrahedra() as u32).map(|t| index(m.tetrahedron_parent(t)))).into_pyarray(py)
    }

    fn vertex_parents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        let v = (0..m.num_vertices() as u32).flat_map(|v| m.vertex_parents(v)).map(index).collect();
        matrix(py, m.num_vertices(), 2, v)
    }

    fn interpolate<'py>(&self, py: Python<'py>, values: PyReadonlyArray2<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let a = values.as_array();
        let k = a.ncols();
        if a.nrows() != self.mesh.previous_num_vertices() {
            return Err(err(format!(
                "values: expected {} rows (the vertices before the last refine), got {}",
                self.mesh.previous_num_vertices(),
                a.nrows()
            )));
        }
        let flat: Vec<f64> = a.iter().copied().collect(); // row-major whatever the layout
        let out = self.mesh.interpolate(&flat, k).map_err(err)?;
        Ok(matrix(py, self.mesh.num_vertices(), k, out))
    }

    /// The propagating path from `t` (its longest-edge path to a terminal
    /// edge).
    fn lepp<'py>(&self, py: Python<'py>, t: i64) -> PyResult<Bound<'py, PyArray1<i32>>> {
        let t = self.tetrahedron_index(t)?;
        Ok(Array1::from_iter(self.mesh.lepp(t).into_iter().map(index)).into_pyarray(py))
    }

    /// The longest edge of every tetrahedron (lepp's total order), as
    /// vertex pairs.
    fn longest_edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let m = &self.mesh;
        let v = (0..m.num_tetrahedra() as u32).flat_map(|t| m.longest_edge_vertices(t)).map(index).collect();
        matrix(py, m.num_tetrahedra(), 2, v)
    }

    fn verify(&self) -> PyResult<()> {
        self.mesh.verify().map_err(err)
    }

    /// The smallest dihedral angle of each tetrahedron, degrees (the core's
    /// measure, `lepp::tet_quality::min_dihedral_angle`).
    fn min_dihedral_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let m = &self.mesh;
        let a: Vec<f64> =
            (0..m.num_tetrahedra() as u32).map(|t| lepp::tet_quality::min_dihedral_angle(&m.points(t))).collect();
        PyArray1::from_vec(py, a)
    }

    fn write(&self, path: &str) -> PyResult<Vec<String>> {
        match formats::write_tet_mesh(&self.mesh, Path::new(path), &formats::WriteOptions::default()) {
            Ok(files) => Ok(files.iter().map(|p| p.display().to_string()).collect()),
            Err(WriteError::UnknownFormat { path }) => Err(err(format!(
                "{path}: unknown output format; a tetrahedral mesh is written as {}",
                formats::TET_WRITE_FORMATS
            ))),
            Err(e) => Err(PyOSError::new_err(e.to_string())),
        }
    }

    #[staticmethod]
    fn read(py: Python<'_>, path: &str) -> PyResult<Self> {
        match py.allow_threads(|| formats::read_tet_mesh(Path::new(path))) {
            Ok(f) => Ok(RawTetMesh { mesh: f.mesh, reoriented: f.reoriented }),
            Err(e @ formats::ReadError::Io { .. }) => Err(PyOSError::new_err(e.to_string())),
            Err(e) => Err(err(e)),
        }
    }
}

/// Whether the mesh file `path` holds tetrahedra (`lepp.read` then returns
/// a `TetMesh`).
#[pyfunction]
fn holds_tetrahedra(path: &str) -> PyResult<bool> {
    match formats::holds_tetrahedra(Path::new(path)) {
        Ok(b) => Ok(b),
        Err(e @ formats::ReadError::Io { .. }) => Err(PyOSError::new_err(e.to_string())),
        Err(e) => Err(err(e)),
    }
}

impl RawTetMesh {
    fn tetrahedron_index(&self, t: i64) -> PyResult<u32> {
        let m = self.mesh.num_tetrahedra();
        if t < 0 || t as u64 >= m as u64 {
            return Err(err(format!("tetrahedron index {t} out of range (mesh has {m} tetrahedra)")));
        }
        Ok(t as u32)
    }
}

#[pymodule]
fn _lepp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("LeppError", m.py().get_type::<LeppError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_THREADS", MAX_THREADS)?;
    m.add_class::<RawMesh>()?;
    m.add_class::<RawTetMesh>()?;
    m.add_function(wrap_pyfunction!(holds_tetrahedra, m)?)?;
    Ok(())
}
