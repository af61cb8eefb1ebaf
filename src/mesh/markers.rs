//! Edge markers by vertex pairs: what a finite-element code keeps (a
//! boundary condition on the edge between two vertices), as opposed to the
//! per-triangle local edges of [`Mesh::edge_markers`]. The markers are stored
//! in the triangle records all the same, so refinement carries them to both
//! halves of a split edge exactly as it does for markers set per triangle.

use super::build::undirected;
use super::Mesh;
use crate::error::MeshError;
use crate::geometry::EDGE_CORNERS;
use std::collections::HashMap;

/// A listed edge: its first position in the list, its last marker and where
/// the mesh has it (a triangle and local edge), once found.
struct Wanted {
    position: usize,
    marker: i32,
    at: Option<(u32, usize)>,
}

impl Mesh {
    /// Sets the marker of each listed edge, given by its two vertices in
    /// either order, on both sides of the edge. An edge listed twice gets
    /// its last marker. Every pair must be an edge of the mesh; if one is
    /// not, the error names its position in `edges` and the pair, and no
    /// marker changes. O(number of triangles + number of edges listed).
    ///
    /// ```
    /// use lepp::Mesh;
    /// let points = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    /// let mut mesh = Mesh::from_triangles(points, &[[0, 1, 2], [0, 2, 3]])?;
    /// mesh.set_edge_markers_by_vertices(&[([1, 0], 7), ([2, 3], 9)])?;
    /// assert_eq!(mesh.boundary_edges(), vec![([1, 2], 0), ([0, 1], 7), ([2, 3], 9), ([3, 0], 0)]);
    /// assert!(mesh.set_edge_markers_by_vertices(&[([0, 1], 1), ([1, 3], 2)]).is_err());
    /// assert_eq!(mesh.boundary_edges()[1], ([0, 1], 7), "a failed call changes nothing");
    /// # Ok::<(), lepp::MeshError>(())
    /// ```
    pub fn set_edge_markers_by_vertices(&mut self, edges: &[([u32; 2], i32)]) -> Result<(), MeshError> {
        // The listed edges by key (the last entry of a key wins), then one
        // pass over the triangles finds where each one is.
        let mut wanted: HashMap<u64, Wanted> = HashMap::with_capacity(edges.len());
        for (position, &([a, b], marker)) in edges.iter().enumerate() {
            if a == b {
                return Err(MeshError::EdgeNotFound { position, edge: [a, b] });
            }
            wanted.entry(undirected(a, b)).and_modify(|w| w.marker = marker).or_insert(Wanted {
                position,
                marker,
                at: None,
            });
        }
        for (t, tri) in self.tris.iter().enumerate() {
            for (i, c) in EDGE_CORNERS.iter().enumerate() {
                if let Some(w) = wanted.get_mut(&undirected(tri.v[c[0]], tri.v[c[1]])) {
                    w.at.get_or_insert((t as u32, i));
                }
            }
        }
        // The first listed pair that is not an edge, by position (each key
        // is written once, so the map's order does not reach the result).
        if let Some(position) = wanted.values().filter(|w| w.at.is_none()).map(|w| w.position).min() {
            return Err(MeshError::EdgeNotFound { position, edge: edges[position].0 });
        }
        for w in wanted.values() {
            if let Some((t, i)) = w.at {
                self.set_edge_marker(t, i, w.marker);
            }
        }
        Ok(())
    }

    /// Every boundary edge once, with its marker: in triangle index order
    /// (then local edge order), each oriented as its triangle runs, so with
    /// the domain on its left (counter-clockwise around the outer boundary,
    /// clockwise around holes).
    pub fn boundary_edges(&self) -> Vec<([u32; 2], i32)> {
        let mut out = Vec::new();
        for tri in &self.tris {
            for (i, c) in EDGE_CORNERS.iter().enumerate() {
                if tri.n[i] == super::NONE {
                    out.push(([tri.v[c[0]], tri.v[c[1]]], tri.mk[i]));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use crate::{Mesh, MeshError};

    fn square() -> Mesh {
        let points = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        Mesh::from_triangles(points, &[[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn interior_edges_get_both_sides_and_errors_name_the_pair() {
        let mut m = square();
        m.set_edge_markers_by_vertices(&[([2, 0], 5), ([3, 0], 1), ([3, 0], 4)]).unwrap();
        assert_eq!(m.edge_markers(0)[1], 5);
        assert_eq!(m.edge_markers(1)[2], 5);
        assert_eq!(m.edge_markers(1)[1], 4, "the last entry for an edge wins");
        m.verify().unwrap();
        let e = m.set_edge_markers_by_vertices(&[([0, 1], 3), ([1, 3], 2), ([9, 0], 1)]).unwrap_err();
        assert_eq!(e, MeshError::EdgeNotFound { position: 1, edge: [1, 3] });
        assert_eq!(e.to_string(), "entry 1: (1, 3) is not an edge of the mesh");
        assert_eq!(m.edge_markers(0)[2], 0, "nothing changes on error");
        let e = m.set_edge_markers_by_vertices(&[([2, 2], 1)]).unwrap_err();
        assert_eq!(e, MeshError::EdgeNotFound { position: 0, edge: [2, 2] });
    }

    /// Markers set by vertex pair survive refinement: every boundary edge of
    /// the refined mesh lies on an input edge and carries its marker.
    #[test]
    fn markers_by_pair_survive_refinement() {
        let mut m = square();
        m.set_edge_markers_by_vertices(&[([0, 1], 1), ([1, 2], 2), ([2, 3], 3), ([3, 0], 4), ([0, 2], 9)]).unwrap();
        for _ in 0..4 {
            m.mark_all();
            m.refine();
        }
        m.mark(&[0, 5]).unwrap();
        m.refine();
        m.verify().unwrap();
        let side = |p: [f64; 2], q: [f64; 2]| match () {
            _ if p[1] == 0.0 && q[1] == 0.0 => 1,
            _ if p[0] == 1.0 && q[0] == 1.0 => 2,
            _ if p[1] == 1.0 && q[1] == 1.0 => 3,
            _ => 4,
        };
        let len = |a: u32, b: u32| {
            let (p, q) = (m.vertices()[a as usize], m.vertices()[b as usize]);
            (p[0] - q[0]).hypot(p[1] - q[1])
        };
        let boundary = m.boundary_edges();
        let perimeter: f64 = boundary.iter().map(|&([a, b], _)| len(a, b)).sum();
        assert!((perimeter - 4.0).abs() < 1e-12, "each boundary edge once: {perimeter}");
        for ([a, b], marker) in boundary {
            let (p, q) = (m.vertices()[a as usize], m.vertices()[b as usize]);
            assert_eq!(marker, side(p, q), "edge ({a}, {b})");
            // Counter-clockwise around the square: the centre is on the left.
            assert!(crate::predicates::orient2d(p, q, [0.5, 0.5]) > 0.0);
        }
        // The diagonal's pieces, each seen from both sides, add up to twice its length.
        let diagonal: f64 = (0..m.num_triangles() as u32)
            .flat_map(|t| (0..3).map(move |i| (t, i)))
            .filter(|&(t, i)| m.edge_markers(t)[i] == 9)
            .map(|(t, i)| {
                let v = m.triangle(t);
                len(v[(i + 1) % 3], v[(i + 2) % 3])
            })
            .sum();
        assert!((diagonal - 2.0 * 2f64.sqrt()).abs() < 1e-12, "{diagonal}");
    }
}
