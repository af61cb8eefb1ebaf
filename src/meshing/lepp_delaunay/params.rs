//! What a caller asks of a quality refinement: the bound, the point
//! strategy, the edge floor and the vertex budget.

use super::Criteria;
use crate::error::{check_parameter, MeshError};
use crate::geometry::signed_area;
use crate::mesh::{Mesh, MAX_ENTITIES};

/// Input angle (degrees) below which termination is not proven (§5.6.3: two
/// adjoining constrained edges of equal length must meet at ≥ 33.56°).
pub const PROVABLE_INPUT_ANGLE_DEG: f64 = 33.56;

/// Point selection for the terminal edge of a Lepp.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Strategy {
    /// Algorithm 5.1: a constrained midsize edge of a terminal triangle is
    /// split when that triangle is bad or the terminal midpoint lies within
    /// |c|/(2√3) of its midpoint. Non-cycle rule (§3.3.5): when one of the
    /// terminal pair is bad, obtuse and has its smallest angle above 22.24°,
    /// the centroid of the pair is inserted instead of the terminal midpoint
    /// (the thesis's midsize-edge bisection does not stop these cycles above
    /// 30°, see [`Strategy::Original`]). Works above θ = 30°.
    #[default]
    Improved,
    /// Algorithm 3.5: a constrained midsize edge is split when bisecting the
    /// terminal triangle would make an angle below 30°. Non-cycle rule as in
    /// the thesis (§3.3.5, Fig. 3.16): the cycle-prone terminal triangle is
    /// bisected by its midsize edge. Midpoints only; stops on the edge floor
    /// above θ ≈ 32°.
    Original,
    /// Rivara–Calderon: the centroid of the terminal pair (midpoint for a
    /// constrained or boundary terminal edge; constrained midsize edges as in
    /// Algorithm 5.1). The closest to Triangle (off-centres) on random point
    /// sets at 30° (1.28-1.29x its vertices, against 1.40x for
    /// [`Strategy::Improved`]; bench/meshing); on the graded and area-bounded
    /// inputs the improved strategy inserts about as few or fewer. Of the
    /// points tried (area centroid of the quadrilateral, the average of its
    /// four corners, the mean of the two triangles' centroids, the midpoint
    /// when the target is or is not in the terminal pair) the area centroid
    /// inserts the fewest on the random inputs.
    Centroid,
}

/// What [`Mesh::refine_quality`] aims for, and its limits. `None` switches a
/// criterion or limit off (or, for the vertex budget, picks the default).
///
/// ```
/// use lepp::{QualityParams, Strategy};
/// let params = QualityParams { min_angle_deg: Some(30.0), max_area: Some(0.01), ..QualityParams::default() };
/// assert_eq!(params.strategy, Strategy::Improved);
/// assert_eq!(QualityParams::default().min_angle_deg, Some(20.0));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct QualityParams {
    /// θ in degrees, in [0, 60): triangles with a smaller angle are refined.
    /// `None` (or 0): no angle criterion.
    pub min_angle_deg: Option<f64>,
    /// Global area bound, positive and finite; `None`: none. Region bounds of
    /// the mesh apply too.
    pub max_area: Option<f64>,
    pub strategy: Strategy,
    /// Algorithm 5.2: process targets with a constrained edge first.
    pub constrained_first: bool,
    /// Budget of new vertices; `None`: the default of [`QualityParams::budget`].
    pub max_new_vertices: Option<u64>,
    /// Floor on edge length for angle-driven refinement, as a fraction in
    /// [0, 1) of the input's feature scale: the shortest edge at the start, or
    /// the shortest distance from a vertex to a constrained edge of its
    /// triangle, or the side of the smallest area bound, whichever is least.
    /// `None` (or 0): no floor. Theory (Thm 5.30) keeps edges above 1/√3 of
    /// the shortest input distance for θ ≤ 25.66°; the default 1/8 is meant
    /// to stop only the cascades at small input angles.
    pub min_edge_fraction: Option<f64>,
}

impl Default for QualityParams {
    fn default() -> Self {
        QualityParams {
            min_angle_deg: Some(20.0),
            max_area: None,
            strategy: Strategy::Improved,
            constrained_first: true,
            max_new_vertices: None,
            min_edge_fraction: Some(0.125),
        }
    }
}

impl QualityParams {
    pub(super) fn check(&self) -> Result<(), MeshError> {
        let theta = self.theta_deg();
        check_parameter(!(0.0..60.0).contains(&theta), "min_angle_deg", theta, "0 <= value < 60")?;
        if let Some(a) = self.max_area {
            let bad = !(a.is_finite() && a > 0.0);
            check_parameter(bad, "max_area", a, "a positive finite number (None: no bound)")?;
        }
        let fraction = self.edge_fraction();
        check_parameter(!(0.0..1.0).contains(&fraction), "min_edge_fraction", fraction, "0 <= value < 1")
    }

    /// θ in degrees, 0 without an angle criterion.
    pub(super) fn theta_deg(&self) -> f64 {
        self.min_angle_deg.unwrap_or(0.0)
    }

    pub(super) fn edge_fraction(&self) -> f64 {
        self.min_edge_fraction.unwrap_or(0.0)
    }

    /// The vertex budget for `mesh`: `max_new_vertices`, or by default
    /// 1,000,000 + 10 per existing vertex + 4 per unit of Σ area/bound (the
    /// area criteria need about half a vertex per unit), capped by the index
    /// limit.
    pub fn budget(&self, mesh: &Mesh) -> u64 {
        let cap = (MAX_ENTITIES / 2 - mesh.num_vertices().min(MAX_ENTITIES / 2)) as u64;
        if let Some(n) = self.max_new_vertices {
            return n.min(cap);
        }
        let crit = Criteria::new(self, mesh, None);
        let load: f64 = (0..mesh.num_triangles() as u32)
            .map(|t| {
                let b = crit.area_bound(mesh.triangle_marker(t));
                if b.is_finite() {
                    signed_area(&mesh.points(t)) / b
                } else {
                    0.0
                }
            })
            .sum();
        let default = 1_000_000.0 + 10.0 * mesh.num_vertices() as f64 + 4.0 * load;
        (default.min(cap as f64)) as u64
    }
}
