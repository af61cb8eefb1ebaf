//! Constrained Delaunay insertion (thesis §3.3.1): a new point on a known
//! edge or inside a known pair of triangles, followed by Lawson flips with
//! the exact incircle test. No point location: the caller always knows where
//! the point goes. Constrained edges are never flipped.
//!
//! An edge is split with the very step Lepp-Bisection uses (the mesh's
//! `split_terminal`), so markers and constrained bits of the halves are kept
//! the same way. A flip of the shared edge `bc` of `t(a, b, c)` and `u(d, c, b)`:
//!
//! ```text
//!        a                a
//!       / \              /|\
//!      / t \            / | \       t becomes (a, b, d), u becomes (d, c, a);
//!     b-----c   ==>    b t|u c      the new edge ad is unconstrained, marker 0;
//!      \ u /            \ | /       outer edges keep their markers and bits.
//!       \ /              \|/
//!        d                d
//! ```

use crate::error::MeshError;
use crate::mesh::{Mesh, MAX_ENTITIES, NONE};
use crate::predicates::{incircle, orient2d};

/// Scratch state of a sequence of insertions.
#[derive(Default)]
pub(crate) struct Inserter {
    stack: Vec<u32>,
    /// Triangles created or changed by the last insertion; after it, all of
    /// them are incident to the new vertex.
    pub(crate) changed: Vec<u32>,
    pub(crate) flips: usize,
}

impl Mesh {
    /// The corners of `t` rotated to start at corner `k` (still counter-clockwise).
    #[inline]
    fn points_from(&self, t: u32, k: usize) -> [[f64; 2]; 3] {
        let v = self.triangle(t);
        [0, 1, 2].map(|s| self.vertex(v[(k + s) % 3]))
    }

    /// Whether the unconstrained edge `i` of `t` fails the Delaunay test: the
    /// neighbour's far vertex lies strictly inside `t`'s circumcircle.
    #[inline]
    fn must_flip(&self, t: u32, i: usize) -> bool {
        self.flippable_by(t, i, |a, b, c, d| incircle(a, b, c, d) > 0.0)
    }

    /// Whether the interior unconstrained edge `i` of `t(a, b, c)` (edge
    /// `bc`, far vertex `d` of the neighbour) is one `illegal(a, b, c, d)`
    /// calls so and the flip can be made. An illegal edge's quadrilateral is
    /// strictly convex in exact arithmetic, but incircle's products can
    /// underflow where orient2d's do not (coordinates of 1e-135 beside
    /// 1e-50, found by fuzzing): the flip's two triangles are checked, so a
    /// wrong sign can cost a flip but never fold the mesh.
    #[inline]
    pub(crate) fn flippable_by(
        &self,
        t: u32,
        i: usize,
        illegal: impl Fn([f64; 2], [f64; 2], [f64; 2], [f64; 2]) -> bool,
    ) -> bool {
        let u = self.neighbor(t, i);
        if u == NONE || self.is_constrained(t, i) {
            return false;
        }
        let d = self.vertex(self.triangle(u)[self.shared_edge(u, t)]);
        let [a, b, c] = self.points_from(t, i);
        illegal(a, b, c, d) && orient2d(a, b, d) > 0.0 && orient2d(d, c, a) > 0.0
    }

    /// Lawson flips around the new vertex `m`, starting from the triangles
    /// on `ins.stack`: an edge opposite `m` that fails the incircle test is
    /// flipped, which makes two new triangles incident to `m` whose far edges
    /// are tested in turn. It cannot spin, whatever the predicates say: each
    /// flip joins `m` to one more vertex and no flip here removes an edge at
    /// `m` (only edges opposite it are tested), so there are fewer flips
    /// than vertices (`a_lying_predicate_reaches_the_flip_bound` checks it).
    fn legalize(&mut self, m: u32, ins: &mut Inserter) {
        self.legalize_by(m, ins, |a, b, c, d| incircle(a, b, c, d) > 0.0);
    }

    /// [`Mesh::legalize`] with the incircle test `illegal`.
    #[inline]
    fn legalize_by(
        &mut self,
        m: u32,
        ins: &mut Inserter,
        illegal: impl Fn([f64; 2], [f64; 2], [f64; 2], [f64; 2]) -> bool,
    ) {
        while let Some(x) = ins.stack.pop() {
            let Some(k) = self.triangle(x).iter().position(|&v| v == m) else { continue };
            if self.flippable_by(x, k, &illegal) {
                let y = self.flip(x, k);
                ins.flips += 1;
                ins.stack.extend([x, y]);
                ins.changed.push(y);
            }
        }
    }

    /// Inserts `p`, a point of edge `e` of `t` (its midpoint, or a point
    /// exactly on it), splitting `t` and its neighbour, then restores the
    /// constrained Delaunay property. `None` (mesh untouched) when a child
    /// would not be counter-clockwise or the index limit would be passed.
    pub(crate) fn insert_on_edge(&mut self, t: u32, e: usize, p: [f64; 2], ins: &mut Inserter) -> Option<u32> {
        let finite = p[0].is_finite() && p[1].is_finite();
        if !finite || self.num_triangles() + 2 > MAX_ENTITIES || self.num_vertices() + 1 > MAX_ENTITIES {
            return None;
        }
        let v = self.neighbor(t, e);
        let pair = (v != NONE).then(|| (v, self.shared_edge(v, t)));
        if !self.splits_cleanly(t, e, p) || pair.is_some_and(|(v, f)| !self.splits_cleanly(v, f, p)) {
            return None;
        }
        let (c, a, b) = self.corners(t, e);
        let pd = pair.map_or([0.0; 2], |(v, f)| self.vertex(self.triangle(v)[f]));
        let m = self.push_vertex(p, [a, b], t);
        let split = self.split_terminal(t, e, pair, m, [self.vertex(c), self.vertex(a), self.vertex(b), p], pd);
        ins.changed.clear();
        ins.changed.extend([t, split.u2]);
        if let (Some((v1, _)), Some(v2)) = (pair, split.v2) {
            ins.changed.extend([v1, v2]);
        }
        ins.stack.clear();
        ins.stack.extend_from_slice(&ins.changed);
        self.legalize(m, ins);
        if !self.split_is_exact([self.vertex(c), self.vertex(a), self.vertex(b), pd], pair.is_some(), p) {
            let d = pair.map_or(NONE, |(v, f)| self.triangle(v)[f]);
            self.legalize_star(m, [a, b, c, d], ins);
        }
        Some(m)
    }

    /// Whether splitting edge `ab` of `(c, a, b)` and of its neighbour
    /// `(d, b, a)` (when `pair`) at `p` and legalizing the edges opposite
    /// `p` is exact Delaunay insertion. It is when `p` lies on `ab`. A
    /// rounded midpoint an ulp off it lies inside one of the two triangles,
    /// say `(d, b, a)`: exact insertion splits that one in three and then
    /// flips `ab` if `p` is inside the circle of `(c, a, b)`, which gives
    /// the very same four triangles. So the split is exact when `p` is
    /// strictly inside the circle of the triangle across `ab` from it (on a
    /// boundary edge, `p` outside `(c, a, b)` must be inside its circle; `p`
    /// inside it leaves a quadrilateral at `p` that is not convex, so
    /// nothing can flip). Otherwise (a nearly flat triangle)
    /// [`Mesh::legalize_star`] repairs it.
    #[inline]
    fn split_is_exact(&self, [pc, pa, pb, pd]: [[f64; 2]; 4], pair: bool, p: [f64; 2]) -> bool {
        let side = orient2d(pa, pb, p);
        if side == 0.0 {
            true
        } else if side < 0.0 {
            incircle(pc, pa, pb, p) > 0.0
        } else {
            !pair || incircle(pd, pb, pa, p) > 0.0
        }
    }

    /// Lawson's flips from the four edges of the split at `m`, a point
    /// inserted on an edge `ab` it is not exactly on (`m a`, `m b`, `m c`,
    /// `m d`; `d` is NONE on the boundary), when [`Mesh::split_is_exact`]
    /// says the split is not what exact insertion makes: then one of them
    /// can fail the exact incircle test ([`Mesh::legalize`] never tests
    /// edges at `m`; found by the exact-oracle tests). The
    /// edges the flips make at `m` are Delaunay by construction. Flipped
    /// triangles join `ins.changed`. At most n(n-1)/2 flips, like every
    /// Lawson loop.
    fn legalize_star(&mut self, m: u32, split: [u32; 4], ins: &mut Inserter) {
        let mut stack: Vec<(u32, u8)> = Vec::with_capacity(8);
        let mut found = split.map(|x| x == NONE);
        for &x in &ins.changed {
            let v = self.triangle(x);
            let Some(k) = v.iter().position(|&w| w == m) else { continue };
            // The edges at m are local edges k + 1 and k + 2 (to corners
            // k + 2 and k + 1): each split edge once, from either side.
            for j in [(k + 1) % 3, (k + 2) % 3] {
                let other = v[3 - k - j];
                if let Some(s) = split.iter().position(|&w| w == other).filter(|&s| !found[s]) {
                    found[s] = true;
                    stack.push((x, j as u8));
                }
            }
        }
        let bound = self.lawson_bound();
        let mut flips = 0;
        while let Some((t, i)) = stack.pop() {
            if flips < bound && self.must_flip(t, i as usize) {
                let u = self.flip(t, i as usize);
                flips += 1;
                ins.flips += 1;
                stack.extend([(t, 0), (t, 2), (u, 0), (u, 2)]);
                ins.changed.extend([t, u]);
            }
        }
    }

    /// Inserts `p`, a point inside the union of `t` and its neighbour across
    /// edge `e`: located exactly (in `t`, in the neighbour, or on the shared
    /// edge), split, then flips. `None` (mesh untouched) when `p` is not
    /// strictly inside one of them or on the open shared edge.
    pub(crate) fn insert_in_pair(&mut self, t: u32, e: usize, p: [f64; 2], ins: &mut Inserter) -> Option<u32> {
        // A NaN point would pass every "not outside" test below.
        if !(p[0].is_finite() && p[1].is_finite()) {
            return None;
        }
        let u = self.neighbor(t, e);
        let [c, a, b] = self.points_from(t, e);
        let side = orient2d(a, b, p);
        if side == 0.0 {
            let inside = orient2d(c, a, p) > 0.0 && orient2d(b, c, p) > 0.0;
            return if inside { self.insert_on_edge(t, e, p, ins) } else { None };
        }
        let (host, k) = if side > 0.0 { (t, e) } else { (u, self.shared_edge(u, t)) };
        if host == NONE {
            return None;
        }
        let [_, x, y] = self.points_from(host, k);
        let apex = self.vertex(self.triangle(host)[k]);
        if orient2d(y, apex, p) <= 0.0 || orient2d(apex, x, p) <= 0.0 || orient2d(x, y, p) <= 0.0 {
            return None;
        }
        let v = self.triangle(host);
        let parents = [v[(k + 1) % 3], v[(k + 2) % 3]];
        Some(self.split_in_three(host, p, parents, ins))
    }

    /// Splits `t(a, b, c)` at the interior point `p` into `(a, b, p)` (keeps
    /// index `t`), `(b, c, p)` and `(c, a, p)` (appended), then flips.
    fn split_in_three(&mut self, t: u32, p: [f64; 2], parents: [u32; 2], ins: &mut Inserter) -> u32 {
        let m = self.push_vertex(p, parents, t);
        let (t2, t3) = self.split_in_three_at(t, m);
        ins.changed.clear();
        ins.changed.extend([t, t2, t3]);
        ins.stack.clear();
        ins.stack.extend([t, t2, t3]);
        self.legalize(m, ins);
        m
    }

    /// Flips until every unconstrained edge is locally Delaunay (Lawson's
    /// algorithm; terminates with the exact test). Returns the flip count.
    /// A Delaunay mesh costs one incircle test per edge.
    pub(crate) fn make_delaunay(&mut self) -> Result<usize, MeshError> {
        let mut stack: Vec<(u32, u8)> = Vec::new();
        for t in 0..self.num_triangles() as u32 {
            for i in 0..3u8 {
                let n = self.neighbor(t, i as usize);
                if n != NONE && n > t {
                    stack.push((t, i));
                }
            }
        }
        let bound = self.lawson_bound();
        self.flip_from(&mut stack, Mesh::must_flip, bound, "Lawson's flips to a Delaunay mesh")
    }

    /// The most flips Lawson's algorithm can make on this mesh with exact
    /// predicates, n(n-1)/2 for n vertices: lifted to the paraboloid, each
    /// flip lowers the surface, so an edge flipped away never comes back,
    /// and there are at most that many vertex pairs (the same holds for the
    /// perturbed lifting of the canonical form).
    pub(crate) fn lawson_bound(&self) -> usize {
        let n = self.num_vertices();
        n.saturating_mul(n.saturating_sub(1)) / 2
    }

    /// Lawson's loop: pops edges from `stack`, flips each one `illegal`
    /// calls so and pushes its four outer edges (the new diagonal is edge 1
    /// of both triangles and legal). Returns the flip count, or an internal
    /// error (the mesh valid, but not Delaunay) after `bound` flips: only
    /// inconsistent predicates get there, and then they could cycle forever.
    #[inline]
    pub(crate) fn flip_from(
        &mut self,
        stack: &mut Vec<(u32, u8)>,
        illegal: impl Fn(&Mesh, u32, usize) -> bool,
        bound: usize,
        what: &str,
    ) -> Result<usize, MeshError> {
        let mut flips = 0;
        while let Some((t, i)) = stack.pop() {
            if illegal(self, t, i as usize) {
                if flips == bound {
                    return Err(flip_bound(what, bound));
                }
                let u = self.flip(t, i as usize);
                flips += 1;
                stack.extend([(t, 0), (t, 2), (u, 0), (u, 2)]);
            }
        }
        Ok(flips)
    }

    /// Whether every unconstrained interior edge is locally Delaunay (exact).
    pub fn is_constrained_delaunay(&self) -> bool {
        (0..self.num_triangles() as u32).all(|t| (0..3).all(|i| !self.must_flip(t, i)))
    }
}

/// The error of a flip loop that passed its bound.
fn flip_bound(what: &str, bound: usize) -> MeshError {
    MeshError::Internal { what: format!("{what} passed their bound of {bound} flips (the predicates disagree)") }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square split along the "wrong" diagonal of a non-square rhombus.
    fn quad() -> Mesh {
        let v = vec![[0.0, 0.0], [2.0, 0.0], [2.5, 1.0], [0.5, 1.0]];
        Mesh::from_triangles(v, &[[0, 1, 3], [1, 2, 3]]).unwrap()
    }

    #[test]
    fn flip_keeps_links_and_markers() {
        let mut m = quad();
        m.set_edge_markers(&[[0, 0, 5], [7, 0, 0]]).unwrap();
        m.set_constrained(0, 2, true);
        let flips = m.make_delaunay().unwrap();
        m.verify().unwrap();
        assert!(m.is_constrained_delaunay());
        assert!(flips <= 1);
        let mut found = 0;
        for t in 0..2 {
            for i in 0..3 {
                if m.edge_markers(t)[i] == 5 {
                    assert!(m.is_constrained(t, i));
                    found += 1;
                }
                found += usize::from(m.edge_markers(t)[i] == 7);
            }
        }
        assert_eq!(found, 2);
    }

    #[test]
    fn insertions_keep_the_mesh_delaunay() {
        let mut m = crate::generate::random_delaunay(200, 4);
        let mut ins = Inserter::default();
        let mut rng = crate::generate::Rng::new(9);
        for _ in 0..300 {
            let t = rng.below(m.num_triangles()) as u32;
            let e = m.longest_edge(t);
            let p = m.points(t);
            if rng.below(2) == 0 {
                let mid = crate::predicates::midpoint(p[(e + 1) % 3], p[(e + 2) % 3]);
                m.insert_on_edge(t, e, mid, &mut ins);
            } else if m.neighbors(t)[e] != NONE {
                let c = [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0];
                assert!(m.insert_in_pair(t, e, c, &mut ins).is_some());
            }
        }
        m.verify().unwrap();
        assert!(m.is_constrained_delaunay());
    }

    /// A lying incircle (every convex edge illegal) would flip forever: the
    /// loop stops at its bound with an internal error, the mesh still valid.
    #[test]
    fn a_lying_predicate_reaches_the_flip_bound() {
        let mut m = crate::generate::random_delaunay(60, 2);
        let bound = m.lawson_bound();
        let mut stack: Vec<(u32, u8)> = (0..m.num_triangles() as u32).map(|t| (t, 0)).collect();
        let liar = |m: &Mesh, t: u32, i: usize| m.flippable_by(t, i, |_, _, _, _| true);
        let e = m.flip_from(&mut stack, liar, bound, "test flips").unwrap_err();
        assert!(matches!(&e, MeshError::Internal { what } if what.contains(&format!("bound of {bound} flips"))), "{e}");
        m.verify().unwrap();
        // The flips around one vertex end without a bound, even when every
        // edge opposite it is called illegal: fewer flips than vertices.
        let v = m.triangle(0)[0];
        let ring: Vec<u32> = (0..m.num_triangles() as u32).filter(|&t| m.triangle(t).contains(&v)).collect();
        let mut ins = Inserter { stack: ring, ..Inserter::default() };
        m.legalize_by(v, &mut ins, |_, _, _, _| true);
        assert!(ins.flips > 0 && ins.flips < m.num_vertices(), "{}", ins.flips);
        m.verify().unwrap();
    }
}
