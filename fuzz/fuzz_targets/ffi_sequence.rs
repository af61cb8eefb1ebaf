//! Sequences of C ABI calls (create from triangles or a PSLG with any flags,
//! clone, mark in every way, refine, coarsen (marks by list with bad indices,
//! all, clear; the stats with bad sizes; the maps and the P1 restriction with
//! wrong capacities and lengths), quality-refine with a small budget, set
//! markers, read every array back with right and wrong capacities, write
//! files in every format and some unknown ones, verify, free) on up to
//! four handles, in any order, with NULL handles and bad arguments mixed in.
//!
//! After every call: the status is a known code and never
//! `LEPP_ERR_INTERNAL`; a failed call leaves a non-empty message (on the
//! handle, or on the thread when it had none), writes no output and changes
//! nothing; every live handle verifies; and each handle's state equals that of
//! a shadow `lepp::Mesh` driven through the Rust API with the same calls.

#![no_main]

// The C ABI as an ordinary dependency: capi/src built as an rlib by
// fuzz/capi/Cargo.toml (capi/ itself builds only liblepp.so and liblepp.a).
use lepp::{Mesh, QualityParams, Strategy, NONE};
use lepp_capi::*;
use lepp_fuzz::{Coord, MeshSpec, PslgSpec, MAX_POINTS, MAX_QUALITY_BUDGET, MAX_REFINED_TRIANGLES, MAX_TRIANGLES};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use std::ffi::{c_int, c_void};
use std::ptr::{null, null_mut};

const MAX_HANDLES: usize = 4;

#[derive(Arbitrary, Debug)]
enum Call {
    FromSpec(MeshSpec, bool),
    FromArrays { points: Vec<Coord>, triangles: Vec<[i8; 3]>, base: i8, null_out: bool },
    FromPslg(PslgSpec, bool, bool, u8),
    Clone(u8, bool),
    Free(u8),
    Mark(u8, Vec<i16>, bool),
    MarkBy(u8, u64, Option<u8>),
    MarkAll(u8),
    MarkAreaAbove(u8, f64),
    MarkMinAngleBelow(u8, f64),
    MarkNear(u8, f64, f64, f64),
    Clear(u8),
    Refine(u8, u8),
    RefineQuality { slot: u8, angle: u8, max_area: f64, strategy: i8, constrained_first: i8, budget: u8, size: u8 },
    SetEdgeMarkers(u8, Vec<[i8; 3]>),
    SetTriangleMarkers(u8, Vec<i8>),
    Get(u8, u8, i8),
    Quality(u8, bool),
    LastError(u8, u8),
    Write(u8, u8),
    MarkCoarsen(u8, Vec<i16>),
    MarkCoarsenAll(u8, bool),
    Coarsen(u8, u8),
    CoarsenMaps(u8, u8, i8),
}

#[derive(Arbitrary, Debug)]
struct Input {
    calls: Vec<Call>,
}

/// What a handle shows through the C ABI, 0-based (NONE for -1).
#[derive(Debug, PartialEq)]
struct State {
    xy: Vec<u64>,
    tri: Vec<u32>,
    nbr: Vec<u32>,
    edge_markers: Vec<i32>,
    triangle_markers: Vec<i32>,
    parents: Vec<u32>,
    vertex_parents: Vec<u32>,
    num_marked: usize,
    num_coarsen_marked: usize,
}

impl State {
    fn of_mesh(m: &Mesh) -> State {
        let nt = m.num_triangles() as u32;
        State {
            xy: m.vertices().iter().flatten().map(|c| c.to_bits()).collect(),
            tri: m.triangles().flatten().collect(),
            nbr: (0..nt).flat_map(|t| m.neighbors(t)).collect(),
            edge_markers: (0..nt).flat_map(|t| m.edge_markers(t)).collect(),
            triangle_markers: (0..nt).map(|t| m.triangle_marker(t)).collect(),
            parents: (0..nt).map(|t| m.triangle_parent(t)).collect(),
            vertex_parents: (0..m.num_vertices() as u32).flat_map(|v| m.vertex_parents(v)).collect(),
            num_marked: m.num_marked(),
            num_coarsen_marked: m.num_coarsen_marked(),
        }
    }

    unsafe fn of_handle(h: *mut LeppMesh) -> State {
        let (nv, nt) = (lepp_mesh_num_vertices(h), lepp_mesh_num_triangles(h));
        let base = lepp_mesh_index_base(h);
        let zero = |v: Vec<i32>| -> Vec<u32> {
            v.into_iter().map(|i| if i == -1 { NONE } else { (i - base) as u32 }).collect()
        };
        let mut xy = vec![0.0f64; 2 * nv];
        ok(lepp_mesh_get_vertices(h, xy.as_mut_ptr(), nv), "get_vertices");
        let get = |f: unsafe extern "C" fn(*const LeppMesh, *mut i32, usize) -> LeppStatus, n: usize, per| {
            let mut v = vec![0i32; per * n];
            ok(f(h, v.as_mut_ptr(), n), "a getter");
            v
        };
        State {
            xy: xy.iter().map(|c| c.to_bits()).collect(),
            tri: zero(get(lepp_mesh_get_triangles, nt, 3)),
            nbr: zero(get(lepp_mesh_get_neighbors, nt, 3)),
            edge_markers: get(lepp_mesh_get_edge_markers, nt, 3),
            triangle_markers: get(lepp_mesh_get_triangle_markers, nt, 1),
            parents: zero(get(lepp_mesh_get_triangle_parents, nt, 1)),
            vertex_parents: zero(get(lepp_mesh_get_vertex_parents, nv, 2)),
            num_marked: lepp_mesh_num_marked(h),
            num_coarsen_marked: lepp_mesh_num_coarsen_marked(h),
        }
    }
}

fn ok(s: LeppStatus, what: &str) {
    assert_eq!(s, LeppStatus::LEPP_OK, "{what} failed");
}

/// A live handle, its shadow mesh and its index base.
struct Slot {
    h: *mut LeppMesh,
    shadow: Mesh,
    base: i32,
}

/// The message of the last failure on `h` (or on the thread for NULL).
unsafe fn message(h: *const LeppMesh) -> String {
    let mut buf = vec![0u8; 512];
    let n = lepp_mesh_last_error(h, buf.as_mut_ptr().cast(), buf.len());
    let end = buf.iter().position(|&b| b == 0).unwrap();
    assert_eq!(end, n.min(511), "last_error length {n} but {end} bytes copied");
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

/// Checks a status: known, not internal, and after a failure a message.
unsafe fn status(s: LeppStatus, h: *const LeppMesh, call: &str) -> bool {
    let code = s as i32;
    assert!((0..=26).contains(&code), "{call}: unknown status {code}");
    let text = std::ffi::CStr::from_ptr(lepp_status_str(code));
    assert!(!text.to_bytes().is_empty(), "{call}: status {code} has no name");
    if s == LeppStatus::LEPP_OK {
        return true;
    }
    let m = message(h);
    assert!(s != LeppStatus::LEPP_ERR_INTERNAL, "{call}: LEPP_ERR_INTERNAL: {m}");
    assert!(!m.is_empty(), "{call} failed with {code} and left no message");
    false
}

struct MarkPattern {
    bits: u64,
    fail_at: i32,
}

unsafe extern "C" fn pick(_xy: *const f64, t: i32, user: *mut c_void) -> c_int {
    let p = &*(user as *const MarkPattern);
    if t == p.fail_at {
        -1
    } else {
        c_int::from(p.bits >> (t.rem_euclid(64)) & 1 == 1)
    }
}

/// Flat arrays of a mesh, indices from `base`.
fn flat(m: &Mesh, base: i32) -> (Vec<f64>, Vec<i32>) {
    (m.vertices().iter().flatten().copied().collect(), m.triangles().flatten().map(|v| v as i32 + base).collect())
}

fuzz_target!(|input: Input| unsafe {
    let mut slots: Vec<Slot> = Vec::new();
    for call in input.calls.iter().take(24) {
        // `pick(k)`: the slot of `k`, or None for a NULL handle.
        let n = slots.len();
        let which = |k: u8| -> Option<usize> { (usize::from(k) % (n + 1) < n).then(|| usize::from(k) % (n + 1)) };
        let hp = |k: Option<usize>, slots: &Vec<Slot>| k.map_or(null_mut(), |i| slots[i].h);
        let mut before: Option<(usize, State)> = None;
        let mut target: *const LeppMesh = null();
        let s = match call {
            Call::FromSpec(spec, one) => {
                let Some(m) = spec.build() else { continue };
                if n == MAX_HANDLES {
                    continue;
                }
                let base = i32::from(*one);
                let (xy, tri) = flat(&m, base);
                let mut out = null_mut();
                let s =
                    lepp_mesh_from_triangles(xy.as_ptr(), xy.len() / 2, tri.as_ptr(), tri.len() / 3, base, &mut out);
                if status(s, null(), "from_triangles") {
                    slots.push(Slot { h: out, shadow: lepp_fuzz::mesh_from_c(&xy, &tri, base).unwrap(), base });
                } else {
                    panic!("from_triangles refused a mesh that from_flat built: {}", message(null()));
                }
                None
            }
            Call::FromArrays { points, triangles, base, null_out } => {
                let xy: Vec<f64> = points.iter().take(MAX_POINTS).flat_map(|c| c.xy()).collect();
                let tri: Vec<i32> = triangles.iter().take(MAX_TRIANGLES).flat_map(|t| t.map(i32::from)).collect();
                let base = i32::from(*base % 3);
                let mut out = null_mut();
                let outp = if *null_out { null_mut() } else { &mut out as *mut _ };
                let s = lepp_mesh_from_triangles(xy.as_ptr(), xy.len() / 2, tri.as_ptr(), tri.len() / 3, base, outp);
                let rust = lepp_fuzz::mesh_from_c(&xy, &tri, base);
                if status(s, null(), "from_triangles") {
                    assert!(!null_out);
                    let m = rust.expect("the C ABI accepted what from_flat refused");
                    if n == MAX_HANDLES {
                        lepp_mesh_free(out);
                    } else {
                        slots.push(Slot { h: out, shadow: m, base });
                    }
                } else {
                    assert!(out.is_null(), "a failed from_triangles wrote *out");
                    assert!(*null_out || rust.is_err(), "the C ABI refused what from_flat accepted");
                }
                None
            }
            Call::FromPslg(spec, one, markers, flag_byte) => {
                let p = spec.build();
                let base = i32::from(*one);
                let xy: Vec<f64> = p.points.iter().flatten().copied().collect();
                let seg: Vec<i32> = p.segments.iter().flatten().map(|&i| i as i32 + base).collect();
                let holes: Vec<f64> = p.holes.iter().flatten().copied().collect();
                let regions: Vec<f64> =
                    p.regions.iter().flat_map(|r| [r.point[0], r.point[1], f64::from(r.id), r.max_area]).collect();
                let mk = if *markers { p.segment_markers.as_ptr() } else { null() };
                let mut out = null_mut();
                // Mostly 0 or LEPP_PSLG_CONVEX_HULL; now and then another bit
                // (LEPP_PSLG_IGNORE_EXTERIOR_HOLES, or one this library does not know).
                let flags = match flag_byte % 8 {
                    0..=3 => 0,
                    4..=6 => LEPP_PSLG_CONVEX_HULL,
                    _ => 1 << (flag_byte / 8 % 32),
                };
                let s = lepp_mesh_from_pslg_with_flags(
                    xy.as_ptr(),
                    xy.len() / 2,
                    seg.as_ptr(),
                    seg.len() / 2,
                    mk,
                    holes.as_ptr(),
                    holes.len() / 2,
                    regions.as_ptr(),
                    regions.len() / 4,
                    base,
                    flags,
                    &mut out,
                );
                let mut pr = p.clone();
                if !*markers {
                    pr.segment_markers.clear();
                }
                pr.convex_hull = flags & LEPP_PSLG_CONVEX_HULL != 0;
                let known = LEPP_PSLG_CONVEX_HULL | LEPP_PSLG_IGNORE_EXTERIOR_HOLES;
                let rust = if flags & !known != 0 {
                    assert_eq!(s, LeppStatus::LEPP_ERR_INVALID_ARGUMENT, "unknown flag bits {flags:#x} accepted");
                    Err(lepp::PslgError::EmptyDomain) // (any error: the C call must fail)
                } else if flags & LEPP_PSLG_IGNORE_EXTERIOR_HOLES != 0 {
                    Mesh::from_pslg_with_report(&pr).map(|(m, r)| (m, r.exterior_holes.len()))
                } else {
                    Mesh::from_pslg(&pr).map(|m| (m, 0))
                };
                if status(s, null(), "from_pslg") {
                    let (m, ignored) = rust.expect("the C ABI accepted a PSLG that from_pslg refused");
                    assert_eq!(lepp_mesh_num_exterior_holes(out), ignored, "ignored hole points miscounted");
                    if n == MAX_HANDLES {
                        lepp_mesh_free(out);
                    } else {
                        slots.push(Slot { h: out, shadow: m, base });
                    }
                } else {
                    assert!(out.is_null(), "a failed from_pslg wrote *out");
                    assert!(rust.is_err(), "the C ABI refused a PSLG that from_pslg accepted: {}", message(null()));
                }
                None
            }
            Call::Clone(k, null_out) => {
                let i = which(*k);
                let mut out = null_mut();
                let outp = if *null_out { null_mut() } else { &mut out as *mut _ };
                let s = lepp_mesh_clone(hp(i, &slots), outp);
                if status(s, hp(i, &slots), "clone") {
                    let i = i.unwrap();
                    let copy = Slot { h: out, shadow: slots[i].shadow.clone(), base: slots[i].base };
                    if n == MAX_HANDLES {
                        lepp_mesh_free(out);
                    } else {
                        slots.push(copy);
                    }
                } else {
                    assert!(i.is_none() || *null_out);
                }
                None
            }
            Call::Free(k) => {
                match which(*k) {
                    Some(i) => lepp_mesh_free(slots.remove(i).h),
                    None => lepp_mesh_free(null_mut()),
                }
                None
            }
            Call::Mark(k, list, misaligned) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let list: Vec<i32> = list.iter().take(32).map(|&t| i32::from(t)).collect();
                // A copy one byte off its alignment, to be refused.
                let mut bytes = vec![0u8; 4 * list.len() + 1];
                let p = if *misaligned && !list.is_empty() {
                    std::ptr::copy_nonoverlapping(
                        list.as_ptr().cast::<u8>(),
                        bytes.as_mut_ptr().add(1),
                        4 * list.len(),
                    );
                    bytes.as_ptr().add(1).cast::<i32>()
                } else {
                    list.as_ptr()
                };
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_mark(h, p, list.len());
                if s == LeppStatus::LEPP_OK {
                    let sl = &mut slots[i.unwrap()];
                    lepp_fuzz::mark_from_c(&mut sl.shadow, &list, sl.base).expect("the C ABI accepted marks the Rust API refuses");
                    before = None;
                } else if let (Some(i), false) = (i, *misaligned && !list.is_empty()) {
                    let sl = &mut slots[i];
                    assert!(lepp_fuzz::mark_from_c(&mut sl.shadow.clone(), &list, sl.base).is_err(), "valid marks refused");
                }
                Some(s)
            }
            Call::MarkBy(k, bits, fail_at) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let base = i.map_or(0, |i| slots[i].base);
                let nt = lepp_mesh_num_triangles(h) as i32;
                let pattern =
                    MarkPattern { bits: *bits, fail_at: fail_at.map_or(-7, |f| i32::from(f) % (nt + 1) + base) };
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_mark_by(h, Some(pick), &pattern as *const MarkPattern as *mut c_void);
                if s == LeppStatus::LEPP_OK {
                    let sl = &mut slots[i.unwrap()];
                    assert!(pattern.fail_at < base || pattern.fail_at >= nt + base, "a failing callback was ignored");
                    sl.shadow.mark_where(|t, _| bits >> ((t as i32 + base) % 64) & 1 == 1);
                    before = None;
                }
                Some(s)
            }
            Call::MarkAll(k) | Call::Clear(k) | Call::MarkAreaAbove(k, _) | Call::MarkMinAngleBelow(k, _) => {
                let i = which(*k);
                let h = hp(i, &slots);
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = match call {
                    Call::MarkAll(_) => lepp_mesh_mark_all(h),
                    Call::Clear(_) => lepp_mesh_clear_marks(h),
                    Call::MarkAreaAbove(_, a) => lepp_mesh_mark_area_above(h, *a),
                    Call::MarkMinAngleBelow(_, d) => lepp_mesh_mark_min_angle_below(h, *d),
                    _ => unreachable!(),
                };
                if s == LeppStatus::LEPP_OK {
                    let m = &mut slots[i.unwrap()].shadow;
                    match call {
                        Call::MarkAll(_) => m.mark_all(),
                        Call::Clear(_) => m.clear_marks(),
                        Call::MarkAreaAbove(_, a) => m.mark_area_above(*a).expect("lepp accepted it"),
                        Call::MarkMinAngleBelow(_, d) => m.mark_min_angle_below(*d).expect("lepp accepted it"),
                        _ => unreachable!(),
                    }
                    before = None;
                }
                Some(s)
            }
            Call::MarkNear(k, x, y, r) => {
                let i = which(*k);
                let h = hp(i, &slots);
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_mark_near(h, *x, *y, *r);
                if s == LeppStatus::LEPP_OK {
                    assert!(x.is_finite() && y.is_finite() && *r >= 0.0, "mark_near({x}, {y}, {r}) accepted");
                    slots[i.unwrap()].shadow.mark_near([*x, *y], *r).expect("lepp accepted it");
                    before = None;
                }
                Some(s)
            }
            Call::Refine(k, mode) => {
                let i = which(*k);
                let h = hp(i, &slots);
                if lepp_mesh_num_triangles(h) + 4 * lepp_mesh_num_marked(h) > MAX_REFINED_TRIANGLES {
                    ok(lepp_mesh_clear_marks(h), "clear_marks");
                    slots[i.unwrap()].shadow.clear_marks();
                    continue;
                }
                let mut st = LeppRefineStats { size: std::mem::size_of::<LeppRefineStats>(), ..Default::default() };
                if mode % 3 == 2 {
                    st.size = usize::from(*mode) % std::mem::size_of::<LeppRefineStats>();
                }
                let sp = if mode % 3 == 0 { null_mut() } else { &mut st as *mut _ };
                let size_in = st.size;
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_refine(h, sp);
                if s == LeppStatus::LEPP_OK {
                    let r = slots[i.unwrap()].shadow.refine();
                    if mode % 3 == 1 {
                        assert_eq!(st.size, std::mem::size_of::<LeppRefineStats>());
                        assert_eq!(
                            (st.targets, st.bisections, st.new_vertices),
                            (r.targets, r.bisections, r.new_vertices)
                        );
                        assert_eq!(st.complete, i32::from(r.is_complete()));
                    }
                    before = None;
                } else {
                    assert_eq!(st.size, size_in, "a failed refine wrote its stats");
                }
                Some(s)
            }
            Call::RefineQuality { slot, angle, max_area, strategy, constrained_first, budget, size } => {
                let i = which(*slot);
                let h = hp(i, &slots);
                let mut p = LeppQualityParams {
                    size: 0,
                    min_angle_deg: 0.0,
                    max_area: 0.0,
                    strategy: 0,
                    constrained_first: 0,
                    max_new_vertices: 0,
                    min_edge_fraction: 0.0,
                };
                lepp_quality_params_default(&mut p);
                // Mostly 0..=40 degrees; now and then out of range.
                p.min_angle_deg = if *angle == 255 { f64::NAN } else { f64::from(*angle) / 6.0 };
                p.max_area = if max_area.is_finite() && *max_area > 0.0 { max_area.max(1e-3) } else { *max_area };
                p.strategy = i32::from(*strategy % 4);
                p.constrained_first = i32::from(*constrained_first % 3);
                p.max_new_vertices = 1 + u64::from(*budget) % MAX_QUALITY_BUDGET;
                if size % 8 == 7 {
                    p.size -= 1;
                }
                let mut st = LeppQualityStats { size: std::mem::size_of::<LeppQualityStats>(), ..Default::default() };
                let sp = if size % 2 == 0 { null_mut() } else { &mut st as *mut _ };
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_refine_quality(h, &p, sp);
                let rust = QualityParams {
                    min_angle_deg: Some(p.min_angle_deg),
                    // C: <= 0 is no bound (NaN and +inf are refused by both).
                    max_area: if p.max_area <= 0.0 { None } else { Some(p.max_area) },
                    strategy: match p.strategy {
                        0 => Strategy::Improved,
                        1 => Strategy::Original,
                        _ => Strategy::Centroid,
                    },
                    constrained_first: p.constrained_first == 1,
                    max_new_vertices: Some(p.max_new_vertices).filter(|&n| n > 0),
                    min_edge_fraction: Some(p.min_edge_fraction),
                };
                if s == LeppStatus::LEPP_OK {
                    let r = slots[i.unwrap()].shadow.refine_quality(&rust, None, None).expect("the C ABI accepted bad params");
                    if !sp.is_null() {
                        assert_eq!(st.new_vertices, r.new_vertices());
                        assert_eq!(st.complete, i32::from(r.is_complete()));
                    }
                    before = None;
                } else if let Some(i) = i {
                    let valid = (0..3).contains(&p.strategy)
                        && (0..2).contains(&p.constrained_first)
                        && p.size == std::mem::size_of_val(&p);
                    if valid {
                        assert!(slots[i].shadow.clone().refine_quality(&rust, None, None).is_err(), "valid params refused");
                    }
                }
                Some(s)
            }
            Call::SetEdgeMarkers(k, m) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let m: Vec<[i32; 3]> = m.iter().take(MAX_REFINED_TRIANGLES).map(|x| x.map(i32::from)).collect();
                let flat: Vec<i32> = m.iter().flatten().copied().collect();
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_set_edge_markers(h, flat.as_ptr(), m.len());
                if s == LeppStatus::LEPP_OK {
                    slots[i.unwrap()].shadow.set_edge_markers(&m).expect("the C ABI accepted bad edge markers");
                    before = None;
                }
                Some(s)
            }
            Call::SetTriangleMarkers(k, m) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let m: Vec<i32> = m.iter().map(|&x| i32::from(x)).collect();
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_set_triangle_markers(h, m.as_ptr(), m.len());
                if s == LeppStatus::LEPP_OK {
                    slots[i.unwrap()].shadow.set_triangle_markers(&m).expect("the C ABI accepted bad triangle markers");
                    before = None;
                }
                Some(s)
            }
            Call::MarkCoarsen(k, list) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let list: Vec<i32> = list.iter().take(32).map(|&t| i32::from(t)).collect();
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_mark_coarsen(h, list.as_ptr(), list.len());
                if let Some(i) = i {
                    let sl = &mut slots[i];
                    let nt = sl.shadow.num_triangles() as i64;
                    let zero: Option<Vec<u32>> = list
                        .iter()
                        .map(|&t| {
                            let z = i64::from(t) - i64::from(sl.base);
                            (0..nt).contains(&z).then_some(z as u32)
                        })
                        .collect();
                    assert_eq!(s == LeppStatus::LEPP_OK, zero.is_some(), "mark_coarsen of {list:?}: {s:?}");
                    if let Some(z) = zero {
                        sl.shadow.mark_coarsen(&z).expect("the Rust API refuses coarsening marks the C ABI took");
                        before = None;
                    }
                }
                Some(s)
            }
            Call::MarkCoarsenAll(k, clear) => {
                let i = which(*k);
                let h = hp(i, &slots);
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = if *clear { lepp_mesh_clear_coarsen_marks(h) } else { lepp_mesh_mark_coarsen_all(h) };
                if s == LeppStatus::LEPP_OK {
                    let m = &mut slots[i.unwrap()].shadow;
                    if *clear {
                        m.clear_coarsen_marks()
                    } else {
                        m.mark_coarsen_all()
                    }
                    before = None;
                }
                Some(s)
            }
            Call::Coarsen(k, mode) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let mut st = LeppCoarsenStats { size: std::mem::size_of::<LeppCoarsenStats>(), ..Default::default() };
                if mode % 3 == 2 {
                    st.size = usize::from(*mode) % std::mem::size_of::<LeppCoarsenStats>();
                }
                let sp = if mode % 3 == 0 { null_mut() } else { &mut st as *mut _ };
                let size_in = st.size;
                if let Some(i) = i {
                    before = Some((i, State::of_handle(h)));
                }
                target = h;
                let s = lepp_mesh_coarsen(h, sp);
                if s == LeppStatus::LEPP_OK {
                    let r = slots[i.unwrap()].shadow.coarsen();
                    if mode % 3 == 1 {
                        assert_eq!(st.size, std::mem::size_of::<LeppCoarsenStats>());
                        assert_eq!(
                            (st.marked, st.vertices_removed, st.triangles_before, st.triangles_after, st.levels),
                            (r.marked, r.vertices_removed, r.triangles_before, r.triangles_after, r.levels)
                        );
                        assert_eq!(st.complete, 1);
                    }
                    before = None;
                } else {
                    assert_eq!(st.size, size_in, "a failed coarsen wrote its stats");
                }
                Some(s)
            }
            Call::CoarsenMaps(k, what, delta) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let nv = lepp_mesh_num_vertices(h);
                let count = match what % 3 {
                    1 => lepp_mesh_coarsen_previous_num_triangles(h),
                    _ => nv,
                };
                let cap = (count as i64 + i64::from(*delta % 3)).max(0) as usize;
                const SENTINEL: u64 = 0x5a5a_5a5a_5a5a_5a5a;
                let mut buf = vec![SENTINEL; cap.max(1)];
                let s = match what % 3 {
                    0 => lepp_mesh_get_vertex_origins(h, buf.as_mut_ptr().cast(), cap),
                    1 => lepp_mesh_get_triangle_targets(h, buf.as_mut_ptr().cast(), cap),
                    _ => {
                        let n_fine = (lepp_mesh_coarsen_previous_num_vertices(h) as i64 + i64::from(*delta % 2)).max(0);
                        let fine = vec![1.5f64; n_fine as usize];
                        lepp_mesh_restrict_p1(h, fine.as_ptr(), fine.len(), buf.as_mut_ptr().cast(), cap)
                    }
                };
                if status(s, h, "a coarsening map") {
                    assert!(cap >= count, "a map wrote {count} entries into room for {cap}");
                    if let (Some(i), 0) = (i, what % 3) {
                        let sl = &slots[i];
                        let got = std::slice::from_raw_parts(buf.as_ptr().cast::<i32>(), 2 * cap);
                        for v in 0..count {
                            assert_eq!(got[v] - sl.base, sl.shadow.vertex_origin(v as u32) as i32);
                        }
                    }
                } else {
                    assert!(buf.iter().all(|&x| x == SENTINEL), "a failed map getter wrote output");
                }
                None
            }
            Call::Get(k, what, delta) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let (nv, nt) = (lepp_mesh_num_vertices(h), lepp_mesh_num_triangles(h));
                let (count, per) = match what % 7 {
                    0 => (nv, 2),
                    1..=3 => (nt, 3),
                    4 | 5 => (nt, 1),
                    _ => (nv, 2),
                };
                let cap = (count as i64 + i64::from(*delta % 3)).max(0) as usize;
                // u64 storage: aligned for the f64 getter, room for `cap` entities of any kind.
                const SENTINEL: u64 = 0x5a5a_5a5a_5a5a_5a5a;
                let mut buf = vec![SENTINEL; per * cap.max(1)];
                let p = buf.as_mut_ptr().cast::<i32>();
                let s = match what % 7 {
                    0 => lepp_mesh_get_vertices(h, buf.as_mut_ptr().cast(), cap),
                    1 => lepp_mesh_get_triangles(h, p, cap),
                    2 => lepp_mesh_get_neighbors(h, p, cap),
                    3 => lepp_mesh_get_edge_markers(h, p, cap),
                    4 => lepp_mesh_get_triangle_markers(h, p, cap),
                    5 => lepp_mesh_get_triangle_parents(h, p, cap),
                    _ => lepp_mesh_get_vertex_parents(h, p, cap),
                };
                if status(s, h, "a getter") {
                    assert!(cap >= count, "a getter wrote {count} entities into room for {cap}");
                } else {
                    assert!(buf.iter().all(|&x| x == SENTINEL), "a failed getter wrote output");
                    assert!(i.is_none() || cap < count, "a getter refused room for {cap} of {count}");
                }
                None
            }
            Call::Quality(k, short) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let mut q: LeppQuality = std::mem::zeroed();
                q.size = std::mem::size_of::<LeppQuality>() - usize::from(*short);
                let s = lepp_mesh_quality(h, &mut q);
                if status(s, h, "quality") {
                    assert_eq!(q.num_triangles, lepp_mesh_num_triangles(h));
                    // (NaN for an empty mesh, as documented.)
                    if q.num_triangles > 0 {
                        assert!(q.min_angle.min >= 0.0 && q.max_angle.max <= 180.0, "angles out of range: {q:?}");
                    }
                } else {
                    assert!(i.is_none() || *short);
                }
                None
            }
            Call::Write(k, ext) => {
                let i = which(*k);
                let h = hp(i, &slots);
                let exts = ["vtk", "vtu", "msh", "node", "svg", "stl", ""];
                let ext = exts[usize::from(*ext) % exts.len()];
                let path = std::env::temp_dir().join(format!("lepp-fuzz-{}.{ext}", std::process::id()));
                let c_path = std::ffi::CString::new(path.to_str().expect("a UTF-8 temp dir")).unwrap();
                let s = lepp_mesh_write(h, c_path.as_ptr());
                if status(s, h, "write") {
                    assert!(
                        std::fs::metadata(&path).map(|m| m.len() > 0).unwrap_or(false),
                        "nothing written to {path:?}"
                    );
                } else if i.is_some() {
                    assert!(matches!(ext, "stl" | ""), "write .{ext} failed: {}", message(h));
                    assert_eq!(s, LeppStatus::LEPP_ERR_INVALID_ARGUMENT);
                }
                let _ = std::fs::remove_file(&path);
                let _ = std::fs::remove_file(path.with_extension("ele"));
                None
            }
            Call::LastError(k, cap) => {
                let h = hp(which(*k), &slots);
                let mut buf = vec![0x7fu8; usize::from(*cap)];
                let n = lepp_mesh_last_error(h, buf.as_mut_ptr().cast(), buf.len());
                if !buf.is_empty() {
                    let end = buf.iter().position(|&b| b == 0).expect("no NUL written");
                    assert!(end <= n && end < buf.len());
                }
                None
            }
        };
        if let Some(s) = s {
            let ok = status(s, target, "a call");
            if let Some((i, b)) = before {
                assert!(!ok);
                assert!(State::of_handle(slots[i].h) == b, "a failed call changed the handle");
            }
        }
        for (j, sl) in slots.iter().enumerate() {
            assert_eq!(lepp_mesh_verify(sl.h), LeppStatus::LEPP_OK, "handle {j} does not verify: {}", message(sl.h));
            assert!(
                State::of_handle(sl.h) == State::of_mesh(&sl.shadow),
                "handle {j} differs from its shadow after {call:?}"
            );
        }
    }
    for sl in slots {
        lepp_mesh_free(sl.h);
    }
});
