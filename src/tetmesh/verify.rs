//! The invariants of a tetrahedral mesh, checked: [`TetMesh::verify`].

use super::faces::{face_key, FaceTable};
use super::{TetMesh, FLAG_MARKED, LONGEST_MASK, NONE};
use crate::error::VerifyError;
use crate::geometry::tet_longest_edge;
use crate::predicates::orient3d;

impl TetMesh {
    /// Checks every invariant: indices in range, positive orientation
    /// (exact), neighbours symmetric across the same face, every face of at
    /// most two tetrahedra and a boundary face of one, markers equal on both
    /// sides, the cached longest edges, marks and parent tables consistent.
    /// O(n).
    pub fn verify(&self) -> Result<(), VerifyError> {
        let fail = |s: String| Err(VerifyError(s));
        let n = self.tets.len();
        let flagged = self.tets.iter().filter(|r| r.flags & FLAG_MARKED != 0).count();
        let listed = self.marks.iter().all(|&t| (t as usize) < n && self.is_marked(t));
        if flagged != self.marks.len() || !listed {
            return fail(format!("mark list ({} entries) and mark flags ({flagged}) disagree", self.marks.len()));
        }
        self.verify_tables()?;
        let mut faces = FaceTable::with_capacity(4 * n);
        for t in 0..n as u32 {
            let r = &self.tets[t as usize];
            if r.v.iter().any(|&v| v as usize >= self.vertices.len()) {
                return fail(format!("tetrahedron {t}: vertex index out of range {:?}", r.v));
            }
            let p = self.points(t);
            if orient3d(p[0], p[1], p[2], p[3]) <= 0.0 {
                return fail(format!("tetrahedron {t} {:?} is not positively oriented", r.v));
            }
            if (r.flags & LONGEST_MASK) as usize != tet_longest_edge(&p) {
                return fail(format!("tetrahedron {t}: the cached longest edge is stale"));
            }
            for i in 0..4 {
                self.verify_face(t, i)?;
                if let Some((u, _)) = faces.insert_or_get(face_key(&r.v, i), t, i as u8) {
                    if r.n[i] != u {
                        return fail(format!("tetrahedron {t}, face {i}: shared with {u} but not linked to it"));
                    }
                }
            }
        }
        Ok(())
    }

    /// The neighbour across face `i` of `t` links back across the same
    /// three vertices, on the other side, with the same marker.
    fn verify_face(&self, t: u32, i: usize) -> Result<(), VerifyError> {
        let r = &self.tets[t as usize];
        let u = r.n[i];
        if u == NONE {
            return Ok(());
        }
        let fail = |s: String| Err(VerifyError(s));
        let Some(o) = self.tets.get(u as usize) else {
            return fail(format!("tetrahedron {t}, face {i}: neighbour {u} out of range"));
        };
        let Some(j) = o.n.iter().position(|&w| w == t) else {
            return fail(format!("tetrahedron {t}, face {i}: neighbour {u} does not link back"));
        };
        if face_key(&r.v, i) != face_key(&o.v, j) {
            return fail(format!("tetrahedron {t}, face {i}: neighbour {u} links back across another face"));
        }
        let apex = self.vertices[o.v[j] as usize];
        let f = super::faces::FACE_CORNERS[i].map(|c| self.vertices[r.v[c] as usize]);
        if orient3d(f[0], f[1], f[2], apex) <= 0.0 {
            return fail(format!("tetrahedra {t} and {u} lie on the same side of their face"));
        }
        if self.face_markers(t)[i] != self.face_markers(u)[j] {
            return fail(format!("tetrahedron {t}, face {i}: marker differs from neighbour {u}'s"));
        }
        Ok(())
    }

    /// Region, face marker and parent tables sized to the mesh, parents of
    /// new vertices older than them.
    fn verify_tables(&self) -> Result<(), VerifyError> {
        let fail = |s: String| Err(VerifyError(s));
        let n = self.tets.len();
        if !(self.regions.is_empty() || self.regions.len() == n) {
            return fail("region markers do not match the tetrahedron count".into());
        }
        if !(self.face_markers.is_empty() || self.face_markers.len() == n) {
            return fail("face markers do not match the tetrahedron count".into());
        }
        let p = &self.parents;
        if p.tets.len() + p.tet_base as usize != n || p.vertices.len() + p.vertex_base as usize != self.vertices.len() {
            return fail("parent records do not match the counts".into());
        }
        if let Some(t) = p.tets.iter().position(|&q| q >= p.tet_base) {
            return fail(format!(
                "tetrahedron {}: parent {} is not of the previous mesh",
                t + p.tet_base as usize,
                p.tets[t]
            ));
        }
        for (k, e) in p.vertices.iter().enumerate() {
            let v = k as u32 + p.vertex_base;
            if e[0] >= v || e[1] >= v {
                return fail(format!("vertex {v}: parents {e:?} are not older"));
            }
        }
        Ok(())
    }
}
