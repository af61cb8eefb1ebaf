//! Which triangles are bad: angle, area (global and per region) and a
//! caller's own criterion, and the feature scale the edge floor is
//! relative to.

use super::QualityParams;
use crate::geometry::{dist2, pow2, scale_of, shape_lengths2, signed_area, EDGE_CORNERS, SQUARES_MAX, SQUARES_MIN};
use crate::mesh::Mesh;

/// Angles within this many degrees below θ count as θ: a triangle at exactly
/// θ (30-60-90 at θ = 30) must not be refined forever by rounding.
const ANGLE_SLACK_DEG: f64 = 1e-9;

/// A caller's own refinement criterion: called with a triangle's corners
/// (counter-clockwise) and its region marker, true means "refine it". It
/// acts like an area bound (a size function, say): no edge floor applies.
pub type Criterion<'u> = &'u dyn Fn(&[[f64; 2]; 3], i32) -> bool;

/// The badness tests.
pub(super) struct Criteria<'u> {
    /// cos θ (slack included), or 2 when there is no angle criterion.
    cos_theta: f64,
    pub(super) max_area: f64,
    regions: Vec<(i32, f64)>,
    pub(super) user: Option<Criterion<'u>>,
    /// No area bound anywhere and no caller's criterion: `area_bad` is false
    /// without measuring (the common case, on every triangle an insertion touches).
    no_size: bool,
}

impl<'u> Criteria<'u> {
    pub(super) fn new(p: &QualityParams, mesh: &Mesh, user: Option<Criterion<'u>>) -> Self {
        let theta = p.theta_deg();
        let cos_theta = if theta > 0.0 { (theta - ANGLE_SLACK_DEG).to_radians().cos() } else { 2.0 };
        let max_area = p.max_area.unwrap_or(f64::INFINITY);
        let regions = mesh.region_areas().to_vec();
        // Region bounds are only ever stored when positive (set_region_max_area).
        let no_size = max_area == f64::INFINITY && regions.is_empty() && user.is_none();
        Criteria { cos_theta, max_area, regions, user, no_size }
    }

    pub(super) fn area_bound(&self, region: i32) -> f64 {
        match self.regions.binary_search_by_key(&region, |r| r.0) {
            Ok(k) => self.regions[k].1.min(self.max_area),
            Err(_) => self.max_area,
        }
    }

    /// Smallest angle below θ, by the law of cosines at the corner opposite
    /// the shortest edge (a measurement; no atan needed).
    #[inline]
    pub(super) fn angle_bad(&self, p: &[[f64; 2]; 3]) -> bool {
        if self.cos_theta > 1.0 {
            return false;
        }
        let (x, y, z) = (dist2(p[1], p[2]), dist2(p[2], p[0]), dist2(p[0], p[1]));
        // The shortest edge a; b and c the other two, in any order (no sort:
        // this runs on every triangle an insertion touches).
        let (a2, b2, c2) = if x <= y && x <= z {
            (x, y, z)
        } else if y <= z {
            (y, x, z)
        } else {
            (z, x, y)
        };
        if b2 < SQUARES_MIN {
            return self.angle_bad_tiny(p);
        }
        // cos_angle(a2, b2, c2) > cos θ, without the division.
        b2 + c2 - a2 > 2.0 * self.cos_theta * (b2.sqrt() * c2.sqrt())
    }

    /// [`Criteria::angle_bad`] of a triangle so small that its squared
    /// lengths lose digits to underflow: on a similar one of size about 1.
    #[cold]
    fn angle_bad_tiny(&self, p: &[[f64; 2]; 3]) -> bool {
        let mut l = shape_lengths2(p);
        l.sort_unstable_by(f64::total_cmp);
        l[1] + l[2] - l[0] > 2.0 * self.cos_theta * (l[1].sqrt() * l[2].sqrt())
    }

    /// Too large: above the area bound, or refused by the caller's criterion.
    #[inline]
    pub(super) fn area_bad(&self, p: &[[f64; 2]; 3], region: i32) -> bool {
        if self.no_size {
            return false;
        }
        signed_area(p) > self.area_bound(region) || self.user.is_some_and(|f| f(p, region))
    }
}

/// The smallest length the input asks for, a stand-in for the smallest local
/// feature size: the shortest edge at the start (two input points) or the
/// shortest distance from a vertex to a constrained edge of its triangle (a
/// point near a segment), or the side of the smallest area bound.
///
/// Squares are compared where they are exact to rounding; a triangle so
/// small (or large) that they are not is measured scaled by a power of two
/// (the result is then the same at every scale).
pub(super) fn feature_scale(mesh: &Mesh, crit: &Criteria) -> f64 {
    let (mut h2, mut h_scaled) = (f64::INFINITY, f64::INFINITY);
    for t in 0..mesh.num_triangles() as u32 {
        let p = mesh.points(t);
        let constrained = [0, 1, 2].map(|i| mesh.is_constrained(t, i));
        match triangle_feature2(&p, constrained) {
            Some(f2) => h2 = h2.min(f2),
            None => h_scaled = h_scaled.min(scaled_feature(&p, constrained)),
        }
    }
    let smallest_bound = crit.regions.iter().map(|r| r.1).fold(crit.max_area, f64::min);
    h2.sqrt().min(h_scaled).min(smallest_bound.sqrt())
}

/// The squared feature size of one triangle (its shortest edge, or a
/// vertex's distance to a constrained edge), or `None` when its squares
/// are not exact to rounding.
#[inline]
fn triangle_feature2(p: &[[f64; 2]; 3], constrained: [bool; 3]) -> Option<f64> {
    let area2 = 2.0 * signed_area(p);
    let mut h2 = f64::INFINITY;
    for (i, c) in EDGE_CORNERS.iter().enumerate() {
        let len2 = dist2(p[c[0]], p[c[1]]);
        if !(SQUARES_MIN..=SQUARES_MAX).contains(&len2) {
            return None;
        }
        h2 = h2.min(len2);
        if constrained[i] {
            let d2 = area2 * area2 / len2;
            if d2.is_nan() || d2 < SQUARES_MIN {
                return None;
            }
            h2 = h2.min(d2);
        }
    }
    Some(h2)
}

/// [`triangle_feature2`]'s size (not squared) for a triangle whose squares
/// underflow or overflow: the same formulas on the triangle scaled by a
/// power of two to size about 1, scaled back.
#[cold]
fn scaled_feature(p: &[[f64; 2]; 3], constrained: [bool; 3]) -> f64 {
    // The very differences the ordinary formulas take, scaled exactly.
    let diff = |a: [f64; 2], b: [f64; 2]| [b[0] - a[0], b[1] - a[1]];
    let (u, v) = (diff(p[0], p[1]), diff(p[0], p[2]));
    let edges = EDGE_CORNERS.map(|c| diff(p[c[0]], p[c[1]]));
    let ([s1, s2], k) = scale_of(edges.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs())));
    let scale = |d: [f64; 2]| d.map(|c| c * s1 * s2);
    let (u, v) = (scale(u), scale(v));
    // 2 * signed_area, with its operations.
    let area2 = 2.0 * (0.5 * (u[0] * v[1] - v[0] * u[1]));
    let mut h2 = f64::INFINITY;
    for (i, e) in edges.into_iter().enumerate() {
        let e = scale(e);
        let len2 = e[0] * e[0] + e[1] * e[1];
        h2 = h2.min(len2);
        if constrained[i] {
            h2 = h2.min(area2 * area2 / len2);
        }
    }
    h2.sqrt() * pow2(k)
}
