//! What a quality refinement did, and the measurement of its result's
//! extreme angles.

use crate::budget::Stop;
use crate::geometry::{angles, cos_angle, exact_angles, shape_lengths2};
use crate::mesh::{Mesh, NONE};

/// What one [`Mesh::refine_quality`] call did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct QualityStats {
    /// Bad triangles at the start (after the initial flips).
    pub targets: usize,
    /// Targets (initial or created on the way) still present when their turn came.
    pub processed: usize,
    /// Points inserted at the midpoint of a Lepp's terminal edge.
    pub terminal_midpoints: usize,
    /// Points inserted at the midpoint of a constrained edge instead: a
    /// target's own constrained longest or midsize edge (Alg. 3.4 line 5) or a
    /// terminal triangle's constrained midsize edge (Alg. 3.5 / 5.1).
    pub constrained_midpoints: usize,
    /// Points inserted at the midpoint of an obtuse terminal triangle's
    /// midsize edge to break the similarity cycle of Theorem 3.14 (§3.3.5;
    /// original strategy).
    pub midsize_midpoints: usize,
    /// Centroids of terminal pairs inserted (centroid strategy; the
    /// non-cycle rule of the improved strategy).
    pub centroids: usize,
    /// Edge flips, the initial pass included.
    pub flips: usize,
    /// Edges marked constrained at the start because they are boundary edges,
    /// carry a non-zero marker or separate regions (0 on a PSLG mesh).
    pub newly_constrained_edges: usize,
    /// Smallest input angle between two constrained edges (degrees; 180 if none).
    pub min_input_angle_deg: f64,
    /// Input corners below max(θ, 33.56°), where termination is not proven.
    pub small_input_angles: usize,
    /// Smallest and largest angle of the result (degrees).
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    /// Triangles still failing a criterion at the end.
    pub bad_left: usize,
    /// Of those, triangles left alone because of a small input angle.
    pub bad_at_input_corners: usize,
    /// Targets set aside because the edge to split was below the floor.
    pub set_aside_at_floor: usize,
    /// Targets set aside because the point could not be inserted in floating
    /// point, or after too many steps.
    pub set_aside_other: usize,
    /// Why the run ended: [`Stop::Finished`] when it ran out of targets
    /// (whether or not bad triangles are left), or the limit that stopped it
    /// ([`Stop::SizeLimit`]: the budget of new vertices, or the vertex or
    /// triangle limit of a [`crate::Budget`]).
    pub stop: Stop,
}

impl QualityStats {
    /// No triangle is left bad (whether the run ended by itself or on a limit).
    pub fn is_complete(&self) -> bool {
        self.bad_left == 0
    }

    /// All points inserted.
    pub fn new_vertices(&self) -> usize {
        self.terminal_midpoints + self.constrained_midpoints + self.midsize_midpoints + self.centroids
    }
}

/// The smallest and the largest angle of a mesh, the trigonometry only where
/// it is needed (see `finish_quality`).
pub(super) struct Extremes {
    /// The largest cosine of a smallest angle and its triangle; the
    /// smallest cosine of a largest angle and its triangle (among the
    /// triangles the cosines measure well).
    lo: (f64, u32),
    hi: (f64, u32),
    /// The smallest and largest angles of the triangles measured by atan2
    /// (radians).
    measured: [f64; 2],
}

/// cos 0.81°: smallest angles with a larger cosine (and largest ones with a
/// cosine below its negative) are measured by atan2.
const NEEDLE_COS: f64 = 0.9999;
/// 2^-40: a triangle whose shortest edge squared is below this times its
/// longest squared is measured by atan2 too: the law of cosines subtracts
/// squares and loses the digits its largest angle depends on.
const NEEDLE_RATIO2: f64 = 9.094947017729282e-13;

impl Default for Extremes {
    fn default() -> Self {
        Extremes { lo: (f64::NEG_INFINITY, NONE), hi: (f64::INFINITY, NONE), measured: [f64::INFINITY, 0.0] }
    }
}

impl Extremes {
    #[inline]
    pub(super) fn add(&mut self, t: u32, p: &[[f64; 2]; 3]) {
        let mut l = shape_lengths2(p);
        l.sort_unstable_by(f64::total_cmp);
        let (cos_min, cos_max) = (cos_angle(l[0], l[1], l[2]), cos_angle(l[2], l[0], l[1]));
        // Negated comparisons: a NaN cosine is measured too.
        if !(cos_min < NEEDLE_COS && cos_max > -NEEDLE_COS && l[0] >= NEEDLE_RATIO2 * l[2]) {
            let a = exact_angles(p);
            self.measured[0] = self.measured[0].min(a[0].min(a[1]).min(a[2]));
            self.measured[1] = self.measured[1].max(a[0].max(a[1]).max(a[2]));
            return;
        }
        if cos_min > self.lo.0 {
            self.lo = (cos_min, t);
        }
        if cos_max < self.hi.0 {
            self.hi = (cos_max, t);
        }
    }

    /// The smallest and the largest angle (radians; 0 for an empty mesh).
    pub(super) fn angles(&self, mesh: &Mesh) -> [f64; 2] {
        let of = |t: u32| angles(&mesh.points(t));
        let mut min = self.measured[0];
        let mut max = self.measured[1];
        if self.lo.1 != NONE {
            let a = of(self.lo.1);
            min = min.min(a[0].min(a[1]).min(a[2]));
        }
        if self.hi.1 != NONE {
            let a = of(self.hi.1);
            max = max.max(a[0].max(a[1]).max(a[2]));
        }
        [if min == f64::INFINITY { 0.0 } else { min }, max]
    }
}
