//! The one writer of a tetrahedral mesh's records during refinement: the
//! tetrahedra around an edge, and the bisection of all of them by the
//! edge's midpoint, which keeps the mesh conforming.
//!
//! Bisecting `t = (.., a, .., b, ..)` at the midpoint `m` of `ab`: the
//! child with `b` replaced by `m` keeps the index `t`, the child with `a`
//! replaced by `m` is appended; both keep the corner order, so both are
//! positive. Around the edge every tetrahedron is bisected at once, so the
//! children meet face to face.

use super::{Tet, TetMesh, NONE};
use crate::predicates::{midpoint, orient3d};

/// The tetrahedra around an edge, in turning order from the one it was
/// found from (both ways when the edge is on the boundary).
#[derive(Default)]
pub(crate) struct EdgeStar {
    pub(crate) tets: Vec<u32>,
}

impl TetMesh {
    /// Fills `star` with the tetrahedra that have the edge `(a, b)` of `t`,
    /// turning through face neighbours, `t` first.
    pub(crate) fn edge_star(&self, t: u32, [a, b]: [u32; 2], star: &mut EdgeStar) {
        let s = &mut star.tets;
        s.clear();
        s.push(t);
        let r = &self.tets[t as usize];
        let (ia, ib) = (r.corner_of(a), r.corner_of(b));
        let [p, q] = others(ia, ib);
        // Across the face opposite p (it holds a, b and corner q), then on.
        if self.turn(r.n[p], t, [a, b], r.v[q], s) {
            return;
        }
        self.turn(r.n[q], t, [a, b], r.v[p], s);
    }

    /// Appends the tetrahedra met turning from `next` (entered through the
    /// face holding `a`, `b` and `via`) until the boundary or back at
    /// `start`; true when back (the edge is interior).
    fn turn(&self, mut next: u32, start: u32, [a, b]: [u32; 2], mut via: u32, s: &mut Vec<u32>) -> bool {
        // In a valid mesh the turn ends; the bound only makes sure of it.
        while next != NONE && next != start && s.len() <= self.tets.len() {
            s.push(next);
            let r = &self.tets[next as usize];
            let (ia, ib, iv) = (r.corner_of(a), r.corner_of(b), r.corner_of(via));
            next = r.n[iv];
            via = r.v[6 - ia - ib - iv];
        }
        next == start
    }

    /// Bisects every tetrahedron of `star` (all that have the edge `(a, b)`)
    /// by the edge's midpoint: one new vertex, one appended child each.
    /// Refuses (records untouched, `false`) when the rounded midpoint would
    /// make a child that is not positive: only for edges a few ulps long.
    pub(crate) fn split_edge(&mut self, [a, b]: [u32; 2], star: &EdgeStar) -> bool {
        let (pa, pb) = (self.vertices[a as usize], self.vertices[b as usize]);
        let pm = midpoint(pa, pb);
        if !star.tets.iter().all(|&t| self.clean_split(t, [a, b], pm)) {
            return false;
        }
        let m = self.vertices.len() as u32;
        self.vertices.push(pm);
        self.parents.vertices.push([a.min(b), a.max(b)]);
        let base = self.tets.len() as u32;
        let child = |u: u32| match star.tets.iter().position(|&s| s == u) {
            Some(k) => base + k as u32,
            None => NONE,
        };
        for (k, &t) in star.tets.iter().enumerate() {
            let old = self.tets[t as usize];
            let (ia, ib) = (old.corner_of(a), old.corner_of(b));
            let t2 = base + k as u32;
            let (mut v1, mut v2) = (old.v, old.v);
            v1[ib] = m;
            v2[ia] = m;
            let mut n2 = old.n.map(|u| if u == NONE { NONE } else { child(u) });
            n2[ib] = t;
            n2[ia] = old.n[ia];
            let mut n1 = old.n;
            n1[ia] = t2;
            self.relink(old.n[ia], t, t2);
            self.tets[t as usize] = Tet::new(v1, n1, &self.vertices);
            self.tets.push(Tet::new(v2, n2, &self.vertices));
            self.inherit(t, ia, ib);
        }
        true
    }

    /// Both children of `t` positive with the rounded midpoint `pm`.
    fn clean_split(&self, t: u32, [a, b]: [u32; 2], pm: [f64; 3]) -> bool {
        let r = &self.tets[t as usize];
        let (ia, ib) = (r.corner_of(a), r.corner_of(b));
        let mut p = r.v.map(|v| self.vertices[v as usize]);
        let pb = p[ib];
        p[ib] = pm;
        let first = orient3d(p[0], p[1], p[2], p[3]) > 0.0;
        p[ib] = pb;
        p[ia] = pm;
        first && orient3d(p[0], p[1], p[2], p[3]) > 0.0
    }

    /// The neighbour `u` (if any) now faces `to` where it faced `from`.
    #[inline]
    fn relink(&mut self, u: u32, from: u32, to: u32) {
        if u != NONE {
            let n = &mut self.tets[u as usize].n;
            if let Some(k) = n.iter().position(|&w| w == from) {
                n[k] = to;
            }
        }
    }

    /// The appended child of `t` (the last record) inherits its parent,
    /// region and face markers; the face the children share is interior
    /// and new, marker 0 on both sides.
    fn inherit(&mut self, t: u32, ia: usize, ib: usize) {
        let parent = self.tetrahedron_parent(t);
        self.parents.tets.push(parent);
        if !self.regions.is_empty() {
            self.regions.push(self.regions[t as usize]);
        }
        if !self.face_markers.is_empty() {
            let mut f = self.face_markers[t as usize];
            let mut f2 = f;
            f[ia] = 0;
            f2[ib] = 0;
            self.face_markers[t as usize] = f;
            self.face_markers.push(f2);
        }
    }
}

/// The two local corners other than `i` and `j`.
#[inline]
fn others(i: usize, j: usize) -> [usize; 2] {
    let mut o = [0; 2];
    let mut k = 0;
    for c in 0..4 {
        if c != i && c != j {
            o[k] = c;
            k += 1;
        }
    }
    o
}
