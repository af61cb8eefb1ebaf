//! The invariants of a mesh, checked: [`Mesh::verify`].

use super::build::{undirected, EdgeTable};
use super::{Mesh, FLAG_COARSEN, FLAG_MARKED, LONGEST_MASK, LONGEST_SHIFT, NONE};
use crate::geometry::EDGE_CORNERS;
use crate::predicates::orient2d;

pub use crate::error::VerifyError;

impl Mesh {
    /// Checks every invariant: indices in range, counter-clockwise orientation
    /// (exact), neighbour symmetry across the same edge, each edge shared by at
    /// most two triangles, boundary edges really unshared, markers equal on both
    /// sides, bookkeeping arrays sized consistently.
    pub fn verify(&self) -> Result<(), VerifyError> {
        let n = self.tris.len();
        let fail = |s: String| Err(VerifyError(s));
        let flagged = self.tris.iter().filter(|r| r.flags & FLAG_MARKED != 0).count();
        let listed = self.marks.iter().all(|&t| (t as usize) < n && self.tris[t as usize].flags & FLAG_MARKED != 0);
        if flagged != self.marks.len() || !listed {
            return fail(format!("mark list ({} entries) and mark flags ({flagged}) disagree", self.marks.len()));
        }
        let flagged = self.tris.iter().filter(|r| r.flags & FLAG_COARSEN != 0).count();
        let listed =
            self.coarsening.marks.iter().all(|&t| (t as usize) < n && self.tris[t as usize].flags & FLAG_COARSEN != 0);
        if flagged != self.coarsening.marks.len() || !listed {
            return fail(format!(
                "coarsening mark list ({} entries) and flags ({flagged}) disagree",
                self.coarsening.marks.len()
            ));
        }
        self.verify_history()?;
        if self.parents.triangles.len() + self.parents.triangle_base as usize != n {
            return fail("triangle parent records do not match the triangle count".into());
        }
        if self.parents.vertices.len() + self.parents.vertex_base as usize != self.vertices.len() {
            return fail("vertex parent records do not match the vertex count".into());
        }
        for (t, tri) in self.triangles().enumerate() {
            if tri.iter().any(|&v| v as usize >= self.vertices.len()) {
                return fail(format!("triangle {t}: vertex index out of range {tri:?}"));
            }
            if orient2d(self.vertices[tri[0] as usize], self.vertices[tri[1] as usize], self.vertices[tri[2] as usize])
                <= 0.0
            {
                return fail(format!("triangle {t} {tri:?} is not counter-clockwise"));
            }
            for i in 0..3 {
                self.verify_edge(t, i)?;
            }
            let cached = (self.tris[t].flags & LONGEST_MASK) >> LONGEST_SHIFT;
            let longest = crate::geometry::longest_edge(&self.points(t as u32));
            if cached != 0 && usize::from(cached - 1) != longest {
                return fail(format!("triangle {t}: cached longest edge {} is not edge {longest}", cached - 1));
            }
        }
        // Boundary edges must not be shared by another triangle unnoticed.
        let mut edges = EdgeTable::with_capacity(3 * n);
        for (t, tri) in self.triangles().enumerate() {
            for (i, c) in EDGE_CORNERS.iter().enumerate() {
                let key = undirected(tri[c[0]], tri[c[1]]);
                let count = edges.bump(key, t as u32, i as u8);
                if count > 2 {
                    return fail(format!("edge {key:?} is used by more than two triangles"));
                }
            }
        }
        for (v, p) in self.parents.vertices.iter().enumerate() {
            let v = v + self.parents.vertex_base as usize;
            if p[0] as usize >= v || p[1] as usize >= v {
                return fail(format!("vertex {v}: parents {p:?} are not older vertices"));
            }
        }
        Ok(())
    }

    /// One record per refined vertex, each naming a triangle with that
    /// vertex as a corner; birth stamps distinct and within the clock.
    fn verify_history(&self) -> Result<(), VerifyError> {
        let h = &self.coarsening.history;
        if h.base as usize + h.births.len() != self.vertices.len() {
            return Err(VerifyError(format!(
                "history: {} coarse vertices and {} records, but {} vertices",
                h.base,
                h.births.len(),
                self.vertices.len()
            )));
        }
        if h.stale {
            return Ok(());
        }
        let mut stamps = Vec::with_capacity(h.births.len());
        for (i, b) in h.births.iter().enumerate() {
            let v = h.base + i as u32;
            if !self.tris.get(b.tri as usize).is_some_and(|r| r.v.contains(&v)) {
                return Err(VerifyError(format!("history: vertex {v} names triangle {} without it", b.tri)));
            }
            if b.stamp == 0 || b.stamp > h.clock {
                return Err(VerifyError(format!("history: vertex {v} has stamp {} (clock {})", b.stamp, h.clock)));
            }
            stamps.push(b.stamp);
        }
        stamps.sort_unstable();
        if stamps.windows(2).any(|w| w[0] == w[1]) {
            return Err(VerifyError("history: two vertices share a birth stamp".into()));
        }
        Ok(())
    }

    fn verify_edge(&self, t: usize, i: usize) -> Result<(), VerifyError> {
        let tri = self.tris[t].v;
        let (a, b) = (tri[EDGE_CORNERS[i][0]], tri[EDGE_CORNERS[i][1]]);
        let nb = self.tris[t].n[i];
        if nb == NONE {
            return Ok(());
        }
        let Some(other) = self.tris.get(nb as usize).map(|r| r.v) else {
            return Err(VerifyError(format!("triangle {t}, edge {i}: neighbour {nb} out of range")));
        };
        let back = self.tris[nb as usize].n.iter().position(|&x| x == t as u32);
        let Some(j) = back else {
            return Err(VerifyError(format!("triangle {t}, edge {i}: neighbour {nb} does not point back")));
        };
        let (c, d) = (other[EDGE_CORNERS[j][0]], other[EDGE_CORNERS[j][1]]);
        if (c, d) != (b, a) {
            return Err(VerifyError(format!(
                "triangle {t}, edge {i} ({a}, {b}) and neighbour {nb}, edge {j} ({c}, {d}) are not the same edge in opposite directions"
            )));
        }
        if self.is_constrained(t as u32, i) != self.is_constrained(nb, j) {
            return Err(VerifyError(format!("edge ({a}, {b}): constrained in only one of triangles {t} and {nb}")));
        }
        if self.tris[t].mk[i] != self.tris[nb as usize].mk[j] {
            return Err(VerifyError(format!(
                "edge ({a}, {b}): marker {} in triangle {t} but {} in triangle {nb}",
                self.tris[t].mk[i], self.tris[nb as usize].mk[j]
            )));
        }
        Ok(())
    }

    /// The mesh as a set of triangles given by their corner coordinates,
    /// each rotated to start at its lexicographically smallest corner, sorted.
    /// Two meshes with the same canonical form are the same triangulation,
    /// whatever their vertex and triangle numbering.
    pub fn canonical_form(&self) -> Vec<[[u64; 2]; 3]> {
        let key = |p: [f64; 2]| [p[0].to_bits() ^ (1 << 63), p[1].to_bits() ^ (1 << 63)];
        let mut out: Vec<[[u64; 2]; 3]> = (0..self.tris.len() as u32)
            .map(|t| {
                let p = self.points(t);
                let mut best = 0;
                for i in 1..3 {
                    if (p[i][0], p[i][1]) < (p[best][0], p[best][1]) {
                        best = i;
                    }
                }
                [key(p[best]), key(p[(best + 1) % 3]), key(p[(best + 2) % 3])]
            })
            .collect();
        out.sort_unstable();
        out
    }
}
