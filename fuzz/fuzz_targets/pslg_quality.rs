//! The PSLG builder (validation + constrained Delaunay triangulation), then
//! Lepp-Delaunay quality refinement with a small vertex budget, then one round
//! of Lepp-Bisection: no panic, every result verifies and keeps the domain's
//! area, bad parameters are refused without changing the mesh, the stats add up.

#![no_main]

use lepp::{Mesh, QualityParams, Strategy};
use lepp_fuzz::{check, check_area, total_area, PslgSpec, Snapshot, MAX_QUALITY_BUDGET, MAX_REFINED_TRIANGLES};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Params {
    /// Mostly 0..=40 degrees in steps of 1/4; raw bits when `raw_angle`.
    angle: u8,
    raw_angle: Option<f64>,
    max_area: Option<f64>,
    strategy: u8,
    constrained_first: bool,
    budget: u8,
    edge_fraction: Option<f64>,
}

impl Params {
    fn build(&self) -> QualityParams {
        QualityParams {
            min_angle_deg: Some(self.raw_angle.unwrap_or(f64::from(self.angle % 161) / 4.0)),
            max_area: self.max_area,
            strategy: [Strategy::Improved, Strategy::Original, Strategy::Centroid][usize::from(self.strategy % 3)],
            constrained_first: self.constrained_first,
            max_new_vertices: Some(1 + u64::from(self.budget) % MAX_QUALITY_BUDGET),
            min_edge_fraction: Some(self.edge_fraction.unwrap_or(0.125)),
        }
    }
}

#[derive(Arbitrary, Debug)]
struct Input {
    pslg: PslgSpec,
    params: Params,
    second: Option<Params>,
    bisect: bool,
}

fn quality(mesh: &mut Mesh, p: &QualityParams) {
    let before = Snapshot::of(mesh);
    let (nv, area) = (mesh.num_vertices(), total_area(mesh));
    match mesh.refine_quality(p, None, None) {
        Err(e) => {
            assert!(!e.to_string().is_empty());
            assert_eq!(Snapshot::of(mesh), before, "a refused refine_quality changed the mesh ({e})");
        }
        Ok(s) => {
            check(mesh, "refine_quality");
            check_area(area, mesh, "refine_quality");
            assert_eq!(mesh.num_vertices() - nv, s.new_vertices(), "new vertices miscounted: {s:?}");
            let budget = p.max_new_vertices.expect("the fuzz target sets a budget");
            assert!(s.new_vertices() as u64 <= budget, "budget {budget} exceeded: {s:?}");
            assert!(s.bad_at_input_corners <= s.bad_left, "{s:?}");
            assert_eq!(mesh.num_marked(), 0);
        }
    }
}

fuzz_target!(|input: Input| {
    let pslg = input.pslg.build();
    let mut mesh = match Mesh::from_pslg(&pslg) {
        Ok(m) => m,
        Err(e) => {
            assert!(!e.to_string().is_empty());
            return;
        }
    };
    check(&mesh, "from_pslg");
    assert_eq!(mesh.num_vertices(), pslg.points.len());
    quality(&mut mesh, &input.params.build());
    if let Some(p) = &input.second {
        quality(&mut mesh, &p.build());
    }
    if input.bisect && mesh.num_triangles() * 4 < MAX_REFINED_TRIANGLES {
        let area = total_area(&mesh);
        mesh.mark_all();
        let s = mesh.refine();
        check(&mesh, "refine after refine_quality");
        check_area(area, &mesh, "refine after refine_quality");
        assert!(s.is_complete() || mesh.num_marked() > 0, "{s:?}");
    }
});
