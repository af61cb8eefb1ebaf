//! Building a mesh from caller arrays: every index, orientation, neighbour
//! and manifold fault is found in O(n) (an open-addressing edge table) and
//! reported in the caller's numbering.

use super::history::Coarsening;
use super::parents::Parents;
use super::{Mesh, Tri};
use crate::error::MeshError;
use crate::geometry::EDGE_CORNERS;
use crate::limits::{MAX_ENTITIES, NONE};
use crate::predicates::orient2d;
use crate::threads::Threading;

impl Mesh {
    /// Builds a mesh from vertices and triangles (0-based indices).
    ///
    /// Clockwise triangles are accepted and stored counter-clockwise (corners
    /// 1 and 2 swapped). Unused vertices are allowed. Expected O(n) time.
    pub fn from_triangles(vertices: Vec<[f64; 2]>, triangles: &[[u32; 3]]) -> Result<Mesh, MeshError> {
        Self::build(vertices, triangles.len(), 0, |t, k| i64::from(triangles[t][k]))
    }

    /// A mesh from a file's flat triangle list (three vertex numbers each,
    /// counted from `first_index`, which the reader has checked is 0 or 1);
    /// errors name the index as the file has it.
    pub(crate) fn from_numbered(
        vertices: Vec<[f64; 2]>,
        triangles: &[i32],
        first_index: i64,
    ) -> Result<Mesh, MeshError> {
        debug_assert!(triangles.len() % 3 == 0 && (0..=1).contains(&first_index));
        Self::build(vertices, triangles.len() / 3, first_index, |t, k| i64::from(triangles[3 * t + k]))
    }

    /// `raw(t, k)` is corner `k` of triangle `t` as the caller numbers it
    /// (from `base`); errors report it that way.
    fn build(
        vertices: Vec<[f64; 2]>,
        num_triangles: usize,
        base: i64,
        raw: impl Fn(usize, usize) -> i64,
    ) -> Result<Mesh, MeshError> {
        check_vertices(&vertices)?;
        if num_triangles > MAX_ENTITIES {
            return Err(MeshError::TooLarge { what: "number of triangles", count: num_triangles });
        }
        let mut triangles = Vec::with_capacity(num_triangles);
        for t in 0..num_triangles {
            triangles.push(checked_triangle(&vertices, t, base, [raw(t, 0), raw(t, 1), raw(t, 2)])?);
        }
        let neighbors = link_neighbors(&triangles)?;
        super::overlap::check(&vertices, &triangles, &neighbors)?;
        let tris = triangles.iter().zip(neighbors).map(|(&v, n)| Tri::new(v, n)).collect();
        Ok(Mesh::with_records(vertices, tris))
    }

    /// A mesh from triangles that are counter-clockwise, non-degenerate and
    /// conforming with their neighbours already known (a triangulation's
    /// own adjacency, as spade gives it): no edge hashing, no checks beyond
    /// the index limit. [`Mesh::verify`] checks the result in the tests.
    pub(crate) fn from_linked(
        vertices: Vec<[f64; 2]>,
        triangles: Vec<[u32; 3]>,
        neighbors: Vec<[u32; 3]>,
    ) -> Result<Mesh, MeshError> {
        if triangles.len() > MAX_ENTITIES {
            return Err(MeshError::TooLarge { what: "number of triangles", count: triangles.len() });
        }
        let tris = triangles.into_iter().zip(neighbors).map(|(v, n)| Tri::new(v, n)).collect();
        Ok(Mesh::with_records(vertices, tris))
    }

    /// A mesh of records already linked, as the coarsest mesh of its history.
    pub(super) fn with_records(vertices: Vec<[f64; 2]>, tris: Vec<Tri>) -> Mesh {
        Mesh {
            parents: Parents::none(tris.len(), vertices.len()),
            coarsening: Coarsening::new(vertices.len(), tris.len()),
            vertices,
            tris,
            marks: Vec::new(),
            region_area: Vec::new(),
            threading: Threading::default(),
        }
    }

    /// Sets the edge markers, three per triangle in local edge order. The two
    /// sides of an interior edge must agree, or one of them may be 0 (then the
    /// other side's marker is used for both).
    pub fn set_edge_markers(&mut self, markers: &[[i32; 3]]) -> Result<(), MeshError> {
        expect_len("edge markers", self.tris.len(), markers.len())?;
        let mut merged = markers.to_vec();
        for t in 0..self.tris.len() {
            for i in 0..3 {
                let n = self.tris[t].n[i];
                if n == NONE {
                    continue;
                }
                let j = self.shared_edge(n, t as u32);
                let (mine, theirs) = (markers[t][i], markers[n as usize][j]);
                if mine != 0 && theirs != 0 && mine != theirs {
                    return Err(MeshError::InconsistentEdgeMarker {
                        triangle: t,
                        edge: i,
                        marker: mine,
                        other_triangle: n as usize,
                        other_marker: theirs,
                    });
                }
                merged[t][i] = if mine != 0 { mine } else { theirs };
            }
        }
        for (r, m) in self.tris.iter_mut().zip(merged) {
            r.mk = m;
        }
        Ok(())
    }

    /// Sets the region id of each triangle.
    pub fn set_triangle_markers(&mut self, markers: &[i32]) -> Result<(), MeshError> {
        expect_len("triangle markers", self.tris.len(), markers.len())?;
        for (r, &m) in self.tris.iter_mut().zip(markers) {
            r.region = m;
        }
        Ok(())
    }
}

fn expect_len(what: &'static str, expected: usize, got: usize) -> Result<(), MeshError> {
    if expected == got {
        Ok(())
    } else {
        Err(MeshError::WrongLength { what, expected, got })
    }
}

/// The caller's points, checked as every mesh kind checks them
/// ([`crate::error::check_points`]).
pub(crate) fn check_vertices(vertices: &[[f64; 2]]) -> Result<(), MeshError> {
    crate::error::check_points(vertices)
}

/// Validates one triangle's indices and returns it counter-clockwise.
fn checked_triangle(vertices: &[[f64; 2]], t: usize, base: i64, raw: [i64; 3]) -> Result<[u32; 3], MeshError> {
    for (corner, &index) in raw.iter().enumerate() {
        if index - base < 0 || (index - base) as u64 >= vertices.len() as u64 {
            return Err(MeshError::VertexIndexOutOfRange { triangle: t, corner, index, num_vertices: vertices.len() });
        }
    }
    let [a, b, c] = raw.map(|i| (i - base) as u32);
    if a == b || a == c {
        return Err(MeshError::RepeatedVertex { triangle: t, vertex: a });
    }
    if b == c {
        return Err(MeshError::RepeatedVertex { triangle: t, vertex: b });
    }
    let o = orient2d(vertices[a as usize], vertices[b as usize], vertices[c as usize]);
    if o == 0.0 {
        return Err(MeshError::ZeroArea { triangle: t });
    }
    Ok(if o > 0.0 { [a, b, c] } else { [a, c, b] })
}

#[inline]
pub(super) fn undirected(a: u32, b: u32) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    (u64::from(lo) << 32) | u64::from(hi)
}

/// Builds neighbour links by hashing undirected edges, with the topological
/// checks: at most two triangles per edge, on opposite sides, not duplicates.
pub(super) fn link_neighbors(triangles: &[[u32; 3]]) -> Result<Vec<[u32; 3]>, MeshError> {
    let mut neighbors = vec![[NONE; 3]; triangles.len()];
    let mut edges = EdgeTable::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for (i, c) in EDGE_CORNERS.iter().enumerate() {
            let (a, b) = (tri[c[0]], tri[c[1]]);
            let Some((s, j)) = edges.insert_or_get(undirected(a, b), t as u32, i as u8) else {
                continue;
            };
            let (s, j) = (s as usize, j as usize);
            if neighbors[s][j] != NONE {
                let third = neighbors[s][j] as usize;
                return Err(MeshError::NonManifoldEdge { edge: [a, b], triangles: sorted3([s, third, t]) });
            }
            let other = triangles[s];
            if other[EDGE_CORNERS[j][0]] == a {
                return Err(same_side_error(triangles, s, t, [a, b]));
            }
            neighbors[s][j] = t as u32;
            neighbors[t][i] = s as u32;
        }
    }
    Ok(neighbors)
}

fn same_side_error(triangles: &[[u32; 3]], s: usize, t: usize, edge: [u32; 2]) -> MeshError {
    let mut x = triangles[s];
    let mut y = triangles[t];
    x.sort_unstable();
    y.sort_unstable();
    if x == y {
        MeshError::DuplicateTriangle { triangles: [s, t] }
    } else {
        MeshError::OverlappingTriangles { edge, triangles: [s, t] }
    }
}

fn sorted3(mut a: [usize; 3]) -> [usize; 3] {
    a.sort_unstable();
    a
}

/// Open-addressing hash table from undirected edge keys to the first
/// (triangle, local edge) seen, with a use count. A tiny purpose-built table
/// beats `std::collections::HashMap`'s SipHash by a wide margin here.
pub(super) struct EdgeTable {
    slots: Vec<(u64, u32, u8, u8)>,
    mask: usize,
}

const EMPTY: u64 = u64::MAX;

impl EdgeTable {
    pub(super) fn with_capacity(n: usize) -> EdgeTable {
        let size = (2 * n).next_power_of_two().max(16);
        EdgeTable { slots: vec![(EMPTY, 0, 0, 0); size], mask: size - 1 }
    }

    #[inline]
    fn slot(&mut self, key: u64) -> &mut (u64, u32, u8, u8) {
        let mut h = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as usize & self.mask;
        while self.slots[h].0 != EMPTY && self.slots[h].0 != key {
            h = (h + 1) & self.mask;
        }
        &mut self.slots[h]
    }

    /// Returns the earlier (triangle, edge) of this key, or records this one.
    pub(super) fn insert_or_get(&mut self, key: u64, t: u32, i: u8) -> Option<(u32, u8)> {
        let s = self.slot(key);
        if s.0 == key {
            Some((s.1, s.2))
        } else {
            *s = (key, t, i, 1);
            None
        }
    }

    /// Counts one more use of `key`; returns the count.
    pub(super) fn bump(&mut self, key: u64, t: u32, i: u8) -> u8 {
        let s = self.slot(key);
        if s.0 == key {
            s.3 = s.3.saturating_add(1);
        } else {
            *s = (key, t, i, 1);
        }
        s.3
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        (vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], vec![[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn builds_and_links() {
        let (v, t) = square();
        let m = Mesh::from_triangles(v, &t).unwrap();
        m.verify().unwrap();
        assert_eq!(m.neighbors(0), [NONE, 1, NONE]);
        assert_eq!(m.neighbors(1), [NONE, NONE, 0]);
    }

    #[test]
    fn clockwise_is_stored_counter_clockwise() {
        let (v, _) = square();
        let m = Mesh::from_triangles(v, &[[0, 2, 1], [0, 3, 2]]).unwrap();
        m.verify().unwrap();
        assert_eq!(m.triangle(0), [0, 1, 2]);
    }

    #[test]
    fn each_fault_is_named() {
        let (v, _) = square();
        let err = |t: &[[u32; 3]]| Mesh::from_triangles(v.clone(), t).unwrap_err();
        assert!(matches!(err(&[[0, 1, 9]]), MeshError::VertexIndexOutOfRange { triangle: 0, corner: 2, index: 9, .. }));
        assert!(matches!(err(&[[0, 1, 1]]), MeshError::RepeatedVertex { triangle: 0, vertex: 1 }));
        assert!(matches!(err(&[[0, 1, 2], [0, 2, 1]]), MeshError::DuplicateTriangle { triangles: [0, 1] }));
        assert!(matches!(err(&[[0, 1, 2], [0, 1, 3]]), MeshError::OverlappingTriangles { .. }));
        let mut v5 = v.clone();
        v5.push([2.0, 2.0]);
        assert!(matches!(Mesh::from_triangles(v5.clone(), &[[0, 2, 4]]), Err(MeshError::ZeroArea { triangle: 0 })));
        v5.push([0.5, -1.0]);
        let e = Mesh::from_triangles(v5, &[[0, 1, 2], [1, 0, 5], [0, 1, 3]]).unwrap_err();
        assert!(matches!(e, MeshError::NonManifoldEdge { .. }), "{e}");
        let mut bad = v.clone();
        bad[3][1] = f64::NAN;
        assert!(matches!(
            Mesh::from_triangles(bad, &[[0, 1, 2]]),
            Err(MeshError::NonFiniteCoordinate { vertex: 3, axis: 1, .. })
        ));
        let mut far = v.clone();
        far[2][0] = 1e300;
        assert!(matches!(
            Mesh::from_triangles(far, &[[0, 1, 2]]),
            Err(MeshError::CoordinateOutOfRange { vertex: 2, axis: 0, .. })
        ));
    }

    #[test]
    fn file_numbering_from_one() {
        let v = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let m = Mesh::from_numbered(v.clone(), &[1, 2, 3, 1, 3, 4], 1).unwrap();
        assert_eq!(m.triangle(1), [0, 2, 3]);
        let e = Mesh::from_numbered(v, &[0, 2, 3], 1).unwrap_err();
        assert!(matches!(e, MeshError::VertexIndexOutOfRange { index: 0, .. }), "{e}");
    }

    #[test]
    fn edge_markers_merge_and_conflict() {
        let (v, t) = square();
        let mut m = Mesh::from_triangles(v, &t).unwrap();
        m.set_edge_markers(&[[1, 7, 2], [3, 4, 0]]).unwrap();
        assert_eq!(m.edge_markers(1)[2], 7);
        m.verify().unwrap();
        let e = m.set_edge_markers(&[[1, 7, 2], [3, 4, 5]]).unwrap_err();
        assert!(matches!(e, MeshError::InconsistentEdgeMarker { .. }), "{e}");
        assert_eq!(m.edge_markers(1)[2], 7, "a failed call leaves the mesh unchanged");
    }
}
