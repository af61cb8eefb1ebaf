//! The point to insert for a target: the terminal-edge midpoint, a
//! constrained or midsize midpoint, or the terminal pair's centroid
//! (thesis Algorithms 3.4, 3.5, 5.1 and §3.3.5's similarity cycles).

use super::{Criteria, QualityParams, Strategy};
use crate::geometry::{
    cos_angle, edges_by_length, length, min_angle, scale_of, shape_lengths2, signed_area, EDGE_CORNERS, SQUARES_MIN,
};
use crate::mesh::{Mesh, NONE};
use crate::predicates::midpoint;

/// Smallest angle (degrees) above which longest-edge bisection of an obtuse
/// terminal triangle can reproduce its shape (Theorem 3.14).
const CYCLE_ANGLE_DEG: f64 = 22.24;

/// The point to insert next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Choice {
    /// Midpoint of edge `e` of triangle `t`, by the rule named.
    Mid { t: u32, e: usize, rule: Rule },
    /// Centroid of `t` and its neighbour across `e`.
    Centroid { t: u32, e: usize },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Rule {
    Terminal,
    Constrained,
    Midsize,
}

impl Mesh {
    /// Theorem 3.14's configuration: one of the terminal pair `ti`, `tj`
    /// (unconstrained terminal edge) is obtuse, below θ, with smallest angle
    /// above 22.24°. Bisecting its longest edge keeps its smallest angle in
    /// a child whose longest edge is the old midsize edge; once that edge is
    /// terminal the next bisection reproduces the triangle at half the size
    /// (§3.3.5; above θ = 30° the same holds for smallest angles in (30°, θ),
    /// the theorem's 30° is only the thesis's θ). Returns the triangle and
    /// its midsize edge. Not used by the centroid strategy (its point is not
    /// a bisection), nor for θ ≤ 22.24°, where the cycle cannot arise.
    pub(super) fn cycle_triangle(
        &self,
        ti: u32,
        ei: usize,
        params: &QualityParams,
        crit: &Criteria,
    ) -> Option<(u32, usize)> {
        if params.strategy == Strategy::Centroid || params.theta_deg() <= CYCLE_ANGLE_DEG {
            return None;
        }
        if self.is_constrained(ti, ei) {
            return None;
        }
        let tj = self.neighbor(ti, ei);
        [ti, tj].into_iter().filter(|&t| t != NONE).find_map(|t| {
            let p = self.points(t);
            if !crit.angle_bad(&p) {
                return None;
            }
            // By the law of cosines on the squared lengths: obtuse, and the
            // smallest angle above 22.24° (no trigonometry on this hot path).
            let [l, mid, short] = edges_by_length(&p);
            let len2 = shape_lengths2(&p);
            let (a2, b2, c2) = (len2[short], len2[mid], len2[l]);
            let obtuse = c2 > a2 + b2;
            let cos_min = cos_angle(a2, b2, c2);
            let risky = obtuse
                && cos_min < CYCLE_ANGLE_DEG.to_radians().cos()
                && self.neighbor(t, mid) != NONE
                && !self.is_constrained(t, mid);
            risky.then_some((t, mid))
        })
    }

    /// Point selection for terminal triangle `ti` with terminal edge `ei`
    /// (Algorithms 3.5 and 5.1; centroid variant).
    pub(super) fn select(&self, ti: u32, ei: usize, params: &QualityParams, crit: &Criteria) -> Choice {
        let terminal = Choice::Mid { t: ti, e: ei, rule: Rule::Terminal };
        let tj = self.neighbor(ti, ei);
        if self.is_constrained(ti, ei) {
            return terminal;
        }
        for tk in [ti, tj] {
            if tk == NONE {
                break;
            }
            let p = self.points(tk);
            let [l, c, _] = edges_by_length(&p);
            if !self.is_constrained(tk, c) {
                continue;
            }
            let split_c = Choice::Mid { t: tk, e: c, rule: Rule::Constrained };
            match params.strategy {
                Strategy::Original => {
                    if bisection_min_angle(&p, l) < 30f64.to_radians() {
                        return split_c;
                    }
                }
                Strategy::Improved | Strategy::Centroid => {
                    let (mc, ml) = (edge_midpoint(&p, c), edge_midpoint(&p, l));
                    let len_c = length(p[EDGE_CORNERS[c][0]], p[EDGE_CORNERS[c][1]]);
                    let near = length(mc, ml) < len_c / (2.0 * 3f64.sqrt());
                    let bad = crit.angle_bad(&p) || crit.area_bad(&p, self.triangle_marker(tk));
                    return if bad || near { split_c } else { self.non_constrained_choice(ti, ei, params) };
                }
            }
        }
        self.non_constrained_choice(ti, ei, params)
    }

    fn non_constrained_choice(&self, ti: u32, ei: usize, params: &QualityParams) -> Choice {
        let tj = self.neighbor(ti, ei);
        if params.strategy == Strategy::Centroid && tj != NONE {
            Choice::Centroid { t: ti, e: ei }
        } else {
            Choice::Mid { t: ti, e: ei, rule: Rule::Terminal }
        }
    }
}

fn edge_midpoint(p: &[[f64; 2]; 3], e: usize) -> [f64; 2] {
    midpoint(p[EDGE_CORNERS[e][0]], p[EDGE_CORNERS[e][1]])
}

/// Smallest angle of the two children of bisecting `p` across edge `l`.
fn bisection_min_angle(p: &[[f64; 2]; 3], l: usize) -> f64 {
    let (c, a, b) = (p[l], p[EDGE_CORNERS[l][0]], p[EDGE_CORNERS[l][1]]);
    let m = midpoint(a, b);
    min_angle(&[c, a, m]).min(min_angle(&[c, m, b]))
}

/// The signed areas of `p` and `q`, with the operations of `signed_area`,
/// on their differences scaled by one power of two to size about 1.
#[cold]
fn scaled_areas(p: &[[f64; 2]; 3], q: &[[f64; 2]; 3]) -> [f64; 2] {
    let diffs = |t: &[[f64; 2]; 3]| [1, 2].map(|i| [t[i][0] - t[0][0], t[i][1] - t[0][1]]);
    let (dp, dq) = (diffs(p), diffs(q));
    let ([s1, s2], _) = scale_of(dp.iter().chain(&dq).flatten().fold(0.0f64, |m, c| m.max(c.abs())));
    [dp, dq].map(|[u, v]| {
        let (u, v) = (u.map(|c| c * s1 * s2), v.map(|c| c * s1 * s2));
        0.5 * (u[0] * v[1] - v[0] * u[1])
    })
}

/// Area centroid of the union of two triangles.
pub(super) fn pair_centroid(p: &[[f64; 2]; 3], q: &[[f64; 2]; 3]) -> [f64; 2] {
    let (mut ap, mut aq) = (signed_area(p), signed_area(q));
    if (ap + aq).is_nan() || ap + aq < SQUARES_MIN {
        // Areas that lose digits to underflow: only their ratio matters,
        // so take them from both triangles scaled by one power of two.
        [ap, aq] = scaled_areas(p, q);
    }
    let c = |t: &[[f64; 2]; 3], k: usize| (t[0][k] + t[1][k] + t[2][k]) / 3.0;
    // Weights first: area times coordinate overflows above about 1e100.
    let (wp, wq) = (ap / (ap + aq), aq / (ap + aq));
    [wp * c(p, 0) + wq * c(q, 0), wp * c(p, 1) + wq * c(q, 1)]
}
