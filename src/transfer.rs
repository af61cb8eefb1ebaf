//! Moving vertex data from the mesh before the last refine call to the
//! current one: P1 (piecewise linear) fields, one or more numbers per vertex.
//!
//! A refine call appends vertices and records, for each new one, the two
//! endpoints of the edge it was born on ([`Mesh::vertex_parents`]); both are
//! older vertices (possibly new ones of the same call). Lepp-Bisection puts a
//! new vertex at the midpoint of that edge, so the average of the parents'
//! values, taken in vertex index order, is the linear interpolant there.

use crate::error::{check_parameter, MeshError};
use crate::mesh::Mesh;
use crate::tetmesh::TetMesh;

impl Mesh {
    /// `values` holds `components` numbers per vertex of the mesh before the
    /// last refine call (vertex-major: vertex 0's components first), i.e.
    /// [`Mesh::previous_num_vertices`] rows. Returns the same for every
    /// vertex of the current mesh: old vertices keep their rows, each new
    /// vertex gets the average of its two vertex parents' rows, computed in
    /// vertex index order. Exact, up to rounding, for fields linear on each
    /// edge that was split (P1 fields under Lepp-Bisection, whose new
    /// vertices are edge midpoints).
    ///
    /// A call that is not Lepp-Bisection (quality refinement, which also
    /// moves edges, and construction) leaves no parents: then the values
    /// come back unchanged for the current vertices.
    ///
    /// ```
    /// use lepp::Mesh;
    /// let points = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// let mut mesh = Mesh::from_triangles(points, &[[0, 1, 2], [0, 2, 3]])?;
    /// // u = x + 2y and its gradient (1, 2): three components per vertex.
    /// let field = |p: &[f64; 2]| [p[0] + 2.0 * p[1], 1.0, 2.0];
    /// let before: Vec<f64> = mesh.vertices().iter().flat_map(field).collect();
    /// mesh.mark_all();
    /// mesh.refine();
    /// let after = mesh.interpolate(&before, 3)?;
    /// let exact: Vec<f64> = mesh.vertices().iter().flat_map(field).collect();
    /// assert_eq!(after, exact);
    /// # Ok::<(), lepp::MeshError>(())
    /// ```
    pub fn interpolate(&self, values: &[f64], components: usize) -> Result<Vec<f64>, MeshError> {
        interpolate(values, components, (self.previous_num_vertices(), self.num_vertices()), |v| self.vertex_parents(v))
    }
}

impl TetMesh {
    /// [`Mesh::interpolate`] for a tetrahedral mesh: `components` numbers
    /// per vertex of the mesh before the last refine call in, the same for
    /// every vertex now out, each new vertex the average of its two vertex
    /// parents' rows (exact for P1 fields: new vertices are edge midpoints).
    pub fn interpolate(&self, values: &[f64], components: usize) -> Result<Vec<f64>, MeshError> {
        interpolate(values, components, (self.previous_num_vertices(), self.num_vertices()), |v| self.vertex_parents(v))
    }
}

/// The rows of `values` for vertices `..before`, extended to `..now` by
/// averaging the rows of each new vertex's parents in index order.
fn interpolate(
    values: &[f64],
    components: usize,
    (before, now): (usize, usize),
    parents: impl Fn(u32) -> [u32; 2],
) -> Result<Vec<f64>, MeshError> {
    check_parameter(components == 0, "components", 0.0, "at least 1")?;
    let expected = before.saturating_mul(components);
    if values.len() != expected {
        return Err(MeshError::WrongLength {
            what: "values (components per vertex of the mesh before the last refine)",
            expected,
            got: values.len(),
        });
    }
    let mut out = Vec::with_capacity(now * components);
    out.extend_from_slice(values);
    for v in before..now {
        let [a, b] = parents(v as u32).map(|p| p as usize * components);
        for c in 0..components {
            out.push(0.5 * (out[a + c] + out[b + c]));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use crate::generate::random_delaunay;
    use crate::MeshError;

    /// A linear field, carried through several refine calls, equals the
    /// field evaluated at the new vertices (to rounding).
    #[test]
    fn linear_fields_are_exact_over_calls() {
        let mut m = random_delaunay(60, 3);
        let f = |p: &[f64; 2]| [3.0 * p[0] - p[1] + 0.5, -2.0 * p[0] + 7.0 * p[1]];
        let mut u: Vec<f64> = m.vertices().iter().flat_map(f).collect();
        for round in 0..4u32 {
            m.mark(&[round, 2 * round + 1, 17]).unwrap();
            m.refine();
            u = m.interpolate(&u, 2).unwrap();
            assert_eq!(u.len(), 2 * m.num_vertices());
            for (v, p) in m.vertices().iter().enumerate() {
                let e = f(p);
                assert!((u[2 * v] - e[0]).abs() < 1e-12 && (u[2 * v + 1] - e[1]).abs() < 1e-12, "vertex {v}");
            }
        }
    }

    #[test]
    fn wrong_length_and_zero_components_are_errors() {
        let mut m = random_delaunay(20, 1);
        let n = m.num_vertices();
        m.mark_all();
        m.refine();
        assert!(matches!(
            m.interpolate(&vec![0.0; n + 1], 1),
            Err(MeshError::WrongLength { expected, got, .. }) if expected == n && got == n + 1
        ));
        assert!(matches!(m.interpolate(&[], 0), Err(MeshError::BadParameter { name: "components", .. })));
        // Before any refinement, the values come back as they are.
        let fresh = random_delaunay(20, 1);
        let u: Vec<f64> = (0..fresh.num_vertices()).map(|v| v as f64).collect();
        assert_eq!(fresh.interpolate(&u, 1).unwrap(), u);
    }
}
