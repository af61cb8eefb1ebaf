//! The writes of refinement: an edge split on one or both sides, a split in
//! three, a flip, a pushed vertex, reset parents, marks, constrained bits,
//! markers, regions, a renumbering. The algorithms (`bisection`,
//! `meshing::insertion`, `meshing::lepp_delaunay`, `meshing::cdt`,
//! `marking`) decide what to change and call these, so the invariants of
//! [`Mesh::verify`] are kept in `mesh/`. The other writers of records are
//! `mesh/` too: `history.rs` (coarsening's merge and compaction),
//! `block_copy.rs` (a block's copy and its join), `build.rs` and
//! `submesh.rs` (new meshes). The one Lepp walk (thesis Def. 3.6) lives here
//! too, as a single step all walks share.

use super::flags::{FLAG_MARKED, LONGEST_MASK, LONGEST_SHIFT, ROT_MASK, ROT_SHIFT};
use super::{CoarsenMaps, Mesh, Tri, NONE};
use crate::budget::BudgetTracker;
use crate::geometry::{self, EDGE_CORNERS};

/// One step of the Lepp walk from a triangle `u`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum LeppStep {
    /// `u`'s longest edge `e` is terminal: on the boundary (`pair` is
    /// `None`) or the longest edge `f` of the neighbour `v` too.
    Terminal { e: usize, pair: Option<(u32, usize)> },
    /// The walk goes on to `v`, the neighbour across `u`'s longest edge.
    Next(u32),
}

/// Where a Lepp walk takes longest edges from: the cache (`&mut Mesh`, the
/// refinements, or a block of it, mesh/block_copy.rs) or the geometry alone
/// (`&Mesh`, queries).
pub(crate) trait LongestEdges {
    fn neighbor(&self, t: u32, i: usize) -> u32;
    fn longest(&mut self, t: u32) -> usize;
}

impl LongestEdges for &Mesh {
    #[inline]
    fn neighbor(&self, t: u32, i: usize) -> u32 {
        self.tris[t as usize].n[i]
    }
    #[inline]
    fn longest(&mut self, t: u32) -> usize {
        self.longest_edge(t)
    }
}

impl<R: TriangleStore> LongestEdges for &mut R {
    #[inline]
    fn neighbor(&self, t: u32, i: usize) -> u32 {
        self.tri(t).n[i]
    }
    #[inline(always)]
    fn longest(&mut self, t: u32) -> usize {
        longest_edge_cached(&mut **self, t)
    }
}

/// Triangle storage the splits below read and write: the whole mesh, or one
/// block of it that a thread refines alone (mesh/block_copy.rs). Indices are the
/// storage's own; a block's entities have numbers of its own until it is
/// joined back.
pub(crate) trait TriangleStore {
    fn tri(&self, t: u32) -> &Tri;
    fn tri_mut(&mut self, t: u32) -> &mut Tri;
    /// The index the next [`TriangleStore::append`] returns.
    fn next_triangle(&self) -> u32;
    /// Appends a triangle, a child of the previous mesh's `parent`.
    fn append(&mut self, tri: Tri, parent: u32);
    fn point(&self, v: u32) -> [f64; 2];
    /// Appends vertex `p`, born on the edge `parents`, a corner of `tri`.
    fn append_vertex(&mut self, p: [f64; 2], parents: [u32; 2], tri: u32) -> u32;
    /// Vertex `v` (if it has a history record) left its triangle for `t`.
    fn birth_moved(&mut self, v: u32, t: u32);
    /// A split wrote `t`'s record (a block writes back only such records
    /// at its join).
    #[inline]
    fn relinked(&mut self, _t: u32) {}
    /// The triangle of the previous mesh that contains `t`.
    fn parent(&self, t: u32) -> u32;
    /// Whether `t`, with these corners, is a triangle of the previous mesh
    /// split for the first time now (the thesis's Lepp* count).
    fn in_previous_mesh(&self, t: u32, corners: [u32; 3]) -> bool;
    /// Corners of `t`, counter-clockwise.
    #[inline]
    fn corners_of(&self, t: u32) -> [u32; 3] {
        self.tri(t).v
    }
    /// Neighbour of `t` across its edge `i`, or NONE.
    #[inline]
    fn neighbor_of(&self, t: u32, i: usize) -> u32 {
        self.tri(t).n[i]
    }
    /// Whether `t` is marked for refinement.
    #[inline]
    fn marked(&self, t: u32) -> bool {
        self.tri(t).flags & super::FLAG_MARKED != 0
    }
}

impl TriangleStore for Mesh {
    #[inline]
    fn tri(&self, t: u32) -> &Tri {
        &self.tris[t as usize]
    }
    #[inline]
    fn tri_mut(&mut self, t: u32) -> &mut Tri {
        &mut self.tris[t as usize]
    }
    #[inline]
    fn next_triangle(&self) -> u32 {
        self.tris.len() as u32
    }
    #[inline]
    fn append(&mut self, tri: Tri, parent: u32) {
        self.tris.push(tri);
        self.parents.triangles.push(parent);
    }
    #[inline]
    fn point(&self, v: u32) -> [f64; 2] {
        self.vertices[v as usize]
    }
    #[inline]
    fn append_vertex(&mut self, p: [f64; 2], parents: [u32; 2], tri: u32) -> u32 {
        self.push_vertex(p, parents, tri)
    }
    #[inline]
    fn birth_moved(&mut self, v: u32, t: u32) {
        self.coarsening.history.set_tri(v, t);
    }
    #[inline]
    fn parent(&self, t: u32) -> u32 {
        self.triangle_parent(t)
    }
    #[inline]
    fn in_previous_mesh(&self, t: u32, corners: [u32; 3]) -> bool {
        // Every split leaves a new vertex in the record that keeps the
        // index, so no flag (and no reset) is needed.
        // One comparison of the largest corner, without branches.
        t < self.parents.triangle_base && corners[0].max(corners[1]).max(corners[2]) < self.parents.vertex_base
    }
}

/// The step of the Lepp walk from `u` (Def. 3.6): terminal when the longest
/// edge is on the boundary or is the neighbour's longest edge too.
#[inline]
pub(crate) fn lepp_step(m: impl LongestEdges, u: u32) -> LeppStep {
    match lepp_step_within(m, u, |_| Ok::<(), std::convert::Infallible>(())) {
        Ok(step) => step,
        Err(never) => match never {},
    }
}

/// [`lepp_step`] that first asks `reach` whether the neighbour across the
/// longest edge may be looked at (a block refined on a thread may look only
/// at its own triangles).
#[inline]
pub(crate) fn lepp_step_within<H>(
    mut m: impl LongestEdges,
    u: u32,
    mut reach: impl FnMut(u32) -> Result<(), H>,
) -> Result<LeppStep, H> {
    let e = m.longest(u);
    let v = m.neighbor(u, e);
    if v == NONE {
        return Ok(LeppStep::Terminal { e, pair: None });
    }
    reach(v)?;
    let f = m.longest(v);
    Ok(if m.neighbor(v, f) == u { LeppStep::Terminal { e, pair: Some((v, f)) } } else { LeppStep::Next(v) })
}

/// What a split of a terminal edge made: the appended halves of `u` and of
/// the pair's other triangle, and how many of the two were triangles of the
/// previous mesh split for the first time (the thesis's Lepp* count).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Split {
    pub(crate) u2: u32,
    pub(crate) v2: Option<u32>,
    pub(crate) first_splits: usize,
}

/// [`Mesh::longest_edge`] through the per-triangle cache.
#[inline]
pub(crate) fn longest_edge_cached<R: TriangleStore + ?Sized>(r: &mut R, t: u32) -> usize {
    let f = r.tri(t).flags;
    let cached = (f & LONGEST_MASK) >> LONGEST_SHIFT;
    if cached != 0 {
        return (cached - 1) as usize;
    }
    let [a, b, c] = r.tri(t).v;
    let e = geometry::longest_edge(&[r.point(a), r.point(b), r.point(c)]);
    r.tri_mut(t).flags = f | (((e + 1) as u8) << LONGEST_SHIFT);
    e
}

/// Local index in `t` of the edge shared with neighbour `n`.
#[inline]
fn shared_edge<R: TriangleStore + ?Sized>(r: &R, t: u32, n: u32) -> usize {
    let nb = &r.tri(t).n;
    if nb[0] == n {
        0
    } else if nb[1] == n {
        1
    } else {
        debug_assert_eq!(nb[2], n, "triangle {t} is not adjacent to {n}");
        2
    }
}

/// Splits the terminal edge `e` of `u` at the new vertex `m`, on both
/// sides when `pair = (v, f)` shares it, and links the four (two)
/// children. `pts`: the coordinates of `u`'s corners `(c, a, b)` named
/// from `e = ab`, and of `m`; `pd`: the pair's far corner.
#[inline(always)]
pub(crate) fn split_terminal<R: TriangleStore + ?Sized>(
    r: &mut R,
    u: u32,
    e: usize,
    pair: Option<(u32, usize)>,
    m: u32,
    [pc, pa, pb, pm]: [[f64; 2]; 4],
    pd: [f64; 2],
) -> Split {
    // The halves of the split edge, measured once for both sides.
    let [am, mb] = [geometry::dist2(pa, pm), geometry::dist2(pm, pb)];
    let (u1, (u2, first_u)) = (u, split_at(r, u, e, m, [pc, pa, pb, pm], [am, mb]));
    match pair {
        None => {
            r.tri_mut(u1).n[0] = NONE;
            r.tri_mut(u2).n[0] = NONE;
            Split { u2, v2: None, first_splits: first_u }
        }
        Some((v, f)) => {
            // v1 = v holds b, v2 holds a: u1 (holding a) faces v2.
            let (v1, (v2, first_v)) = (v, split_at(r, v, f, m, [pd, pb, pa, pm], [mb, am]));
            r.tri_mut(u1).n[0] = v2;
            r.tri_mut(v2).n[0] = u1;
            r.tri_mut(u2).n[0] = v1;
            r.tri_mut(v1).n[0] = u2;
            Split { u2, v2: Some(v2), first_splits: first_u + first_v }
        }
    }
}

/// Splits triangle `t(c, a, b)` (edge `e` = `ab`) at vertex `m`: `t`
/// becomes `(c, a, m)`, the new triangle `(c, m, b)` is appended; local
/// edge 0 of both children is the half of `ab`, which the caller links.
/// `halves`: the squared lengths of `am` and `mb`. Returns the new index
/// and 1 if `t` was split for the first time.
#[inline]
fn split_at<R: TriangleStore + ?Sized>(
    r: &mut R,
    t: u32,
    e: usize,
    m: u32,
    pts: [[f64; 2]; 4],
    halves: [f64; 2],
) -> (u32, usize) {
    // One copy per edge, so that the corner indices are constants.
    match e {
        0 => split_edge::<R, 0>(r, t, m, pts, halves),
        1 => split_edge::<R, 1>(r, t, m, pts, halves),
        _ => split_edge::<R, 2>(r, t, m, pts, halves),
    }
}

/// [`split_at`] for edge `E`.
#[inline(always)]
fn split_edge<R: TriangleStore + ?Sized, const E: usize>(
    r: &mut R,
    t: u32,
    m: u32,
    [pc, pa, pb, pm]: [[f64; 2]; 4],
    halves: [f64; 2],
) -> (u32, usize) {
    let [ic, ia, ib] = [E, EDGE_CORNERS[E][0], EDGE_CORNERS[E][1]];
    let old = *r.tri(t);
    let (c, a, b) = (old.v[ic], old.v[ia], old.v[ib]);
    let (n_bc, n_ca) = (old.n[ia], old.n[ib]);
    let (m_ab, m_bc, m_ca) = (old.mk[ic], old.mk[ia], old.mk[ib]);
    // Halves of a constrained edge stay constrained; the new edge cm is not.
    let bit = |i: usize| (old.constrained >> i) & 1;
    let (c_ab, c_bc, c_ca) = (bit(ic), bit(ia), bit(ib));
    let t2 = r.next_triangle();
    // An input triangle of this call is bisected for the first time when
    // all its corners are old.
    let first = r.in_previous_mesh(t, [c, a, b]);
    let parent = r.parent(t);
    // The corners are at hand: fill the children's longest-edge cache
    // now rather than fetch the vertices again on a later visit.
    let [l1, l2] =
        geometry::children_longest_edges_with_halves(pc, pa, pb, pm, halves).map(|l| ((l + 1) as u8) << LONGEST_SHIFT);
    // The history of the split (mesh/history.rs): the kept child holds
    // the parent's rotation, the appended one the parent's own such bits.
    *r.tri_mut(t) = Tri {
        v: [c, a, m],
        n: [NONE, t2, n_ca],
        mk: [m_ab, 0, m_ca],
        region: old.region,
        flags: l1 | (E as u8) << ROT_SHIFT,
        constrained: c_ab | c_ca << 2,
    };
    r.append(
        Tri {
            v: [c, m, b],
            n: [NONE, n_bc, t],
            mk: [m_ab, m_bc, 0],
            region: old.region,
            flags: l2 | (old.flags & ROT_MASK),
            constrained: c_ab | c_bc << 1,
        },
        parent,
    );
    // b left t for t2.
    r.birth_moved(b, t2);
    r.relinked(t);
    if n_bc != NONE {
        let j = shared_edge(r, n_bc, t);
        r.tri_mut(n_bc).n[j] = t2;
        r.relinked(n_bc);
    }
    (t2, usize::from(first))
}

impl Mesh {
    /// Resets the parent records: the current mesh becomes "the previous
    /// mesh". A refinement also drops the pending coarsening marks (their
    /// triangles are about to change) and the maps of the last coarsen call.
    pub(crate) fn start_refinement(&mut self) {
        self.reset_parents();
        self.clear_coarsen_marks();
        self.reset_coarsen_maps();
    }

    /// The maps of the last coarsen call become the identity on the mesh as
    /// it is (a refinement ends with it).
    pub(crate) fn reset_coarsen_maps(&mut self) {
        self.coarsening.maps = CoarsenMaps::identity(self);
    }

    /// Every triangle and vertex is its own parent.
    pub(crate) fn reset_parents(&mut self) {
        self.parents.triangle_base = self.tris.len() as u32;
        self.parents.vertex_base = self.vertices.len() as u32;
        self.parents.triangles.clear();
        self.parents.vertices.clear();
    }

    /// Room for `tris` more triangles and `verts` more vertices (exactly,
    /// with their parent records), when there is less than that.
    pub(crate) fn reserve_exact(&mut self, tris: usize, verts: usize) {
        if self.tris.capacity() - self.tris.len() < tris {
            self.tris.reserve_exact(tris);
            self.parents.triangles.reserve_exact(tris);
        }
        if self.vertices.capacity() - self.vertices.len() < verts {
            self.vertices.reserve_exact(verts);
            self.parents.vertices.reserve_exact(verts);
            self.coarsening.history.births.reserve_exact(verts);
        }
    }

    /// Room for `need` more triangles and vertices, as [`Mesh::reserve_exact`];
    /// when the arrays must grow for it, for at least `least` more.
    pub(crate) fn reserve_amortized(&mut self, need: [usize; 2], least: [usize; 2]) {
        let spare = [self.tris.capacity() - self.tris.len(), self.vertices.capacity() - self.vertices.len()];
        let [tris, verts] = [0, 1].map(|k| if spare[k] < need[k] { need[k].max(least[k]) } else { 0 });
        self.reserve_exact(tris, verts);
    }

    /// The mesh's `(triangles, vertices)` counts, what a budget is measured
    /// against.
    #[inline]
    pub(crate) fn counts(&self) -> (usize, usize) {
        (self.tris.len(), self.vertices.len())
    }

    /// Room in the arrays for `triangles` more triangles and `vertices` more
    /// vertices: grows by doubling, but never past the budget's limits, so
    /// that a budget bounds the memory as well as the counts.
    #[inline]
    pub(crate) fn make_room(&mut self, triangles: usize, vertices: usize, budget: &BudgetTracker) {
        if !self.has_room(triangles, vertices) {
            self.grow(triangles, vertices, budget.headroom(self.counts()));
        }
    }

    /// Whether `tris` more triangles and `verts` more vertices fit without growing.
    #[inline]
    pub(crate) fn has_room(&self, tris: usize, verts: usize) -> bool {
        self.tris.len() + tris <= self.tris.capacity() && self.vertices.len() + verts <= self.vertices.capacity()
    }

    /// Room for `tris` more triangles and `verts` more vertices, by doubling
    /// but never past `(room_t, room_v)` (a budget's headroom), so that a
    /// budget bounds the memory as well as the counts.
    #[cold]
    pub(crate) fn grow(&mut self, tris: usize, verts: usize, (room_t, room_v): (usize, usize)) {
        let more = |len: usize, need: usize, room: usize| len.max(need).min(room).max(need);
        if self.tris.len() + tris > self.tris.capacity() {
            let extra = more(self.tris.len(), tris, room_t);
            self.tris.reserve_exact(extra);
            self.parents.triangles.reserve_exact(extra);
        }
        if self.vertices.len() + verts > self.vertices.capacity() {
            let extra = more(self.vertices.len(), verts, room_v);
            self.vertices.reserve_exact(extra);
            self.parents.vertices.reserve_exact(extra);
            self.coarsening.history.births.reserve_exact(extra);
        }
    }

    /// Appends vertex `p`, born on the edge `parents`, a corner of triangle
    /// `tri` once the caller has split it (its history record).
    #[inline]
    pub(crate) fn push_vertex(&mut self, p: [f64; 2], parents: [u32; 2], tri: u32) -> u32 {
        let m = self.vertices.len() as u32;
        self.vertices.push(p);
        self.coarsening.history.push(tri);
        self.parents.vertices.push([parents[0].min(parents[1]), parents[0].max(parents[1])]);
        m
    }

    /// [`split_terminal`] on the whole mesh.
    #[inline]
    pub(crate) fn split_terminal(
        &mut self,
        u: u32,
        e: usize,
        pair: Option<(u32, usize)>,
        m: u32,
        pts: [[f64; 2]; 4],
        pd: [f64; 2],
    ) -> Split {
        split_terminal(self, u, e, pair, m, pts, pd)
    }

    /// Splits `t(a, b, c)` at its interior vertex `m` into `(a, b, m)` (keeps
    /// index `t`), `(b, c, m)` and `(c, a, m)` (appended, returned).
    pub(crate) fn split_in_three_at(&mut self, t: u32, m: u32) -> (u32, u32) {
        let old = self.tris[t as usize];
        let [a, b, c] = old.v;
        let (t2, t3) = (self.tris.len() as u32, self.tris.len() as u32 + 1);
        self.coarsening.history.stale = true;
        let bit = |k: usize| ((old.constrained >> k) & 1) << 2;
        let child = |v: [u32; 3], n: [u32; 3], k: usize, flags: u8| Tri {
            v,
            n,
            mk: [0, 0, old.mk[k]],
            region: old.region,
            flags,
            constrained: bit(k),
        };
        self.tris[t as usize] = child([a, b, m], [t2, t3, old.n[2]], 2, old.flags & !(LONGEST_MASK | FLAG_MARKED));
        self.tris.push(child([b, c, m], [t3, t, old.n[0]], 0, 0));
        self.tris.push(child([c, a, m], [t, t2, old.n[1]], 1, 0));
        let parent = self.triangle_parent(t);
        self.parents.triangles.extend([parent, parent]);
        self.relink(old.n[0], t, t2);
        self.relink(old.n[1], t, t3);
        (t2, t3)
    }

    /// Flips edge `i` of `t` (unconstrained, interior, its quadrilateral
    /// strictly convex): `t(a, b, c)` and `u(d, c, b)` become `(a, b, d)` and
    /// `(d, c, a)`; the new edge `ad` is unconstrained with marker 0, outer
    /// edges keep their markers and bits. Both keep their indices; returns `u`.
    pub(crate) fn flip(&mut self, t: u32, i: usize) -> u32 {
        let u = self.tris[t as usize].n[i];
        let j = self.shared_edge(u, t);
        let (tt, uu) = (self.tris[t as usize], self.tris[u as usize]);
        self.coarsening.history.stale = true;
        let (i1, i2, j1, j2) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
        let (a, b, c, d) = (tt.v[i], tt.v[i1], tt.v[i2], uu.v[j]);
        debug_assert_eq!((uu.v[j1], uu.v[j2]), (c, b));
        debug_assert_eq!(tt.region, uu.region, "an edge between regions must be constrained");
        let bit = |r: &Tri, k: usize| (r.constrained >> k) & 1;
        // The cached longest edge no longer applies; marks are meaningless now.
        let flags = |f: u8| f & !(LONGEST_MASK | FLAG_MARKED);
        self.tris[t as usize] = Tri {
            v: [a, b, d],
            n: [uu.n[j1], u, tt.n[i2]],
            mk: [uu.mk[j1], 0, tt.mk[i2]],
            region: tt.region,
            flags: flags(tt.flags),
            constrained: bit(&uu, j1) | bit(&tt, i2) << 2,
        };
        self.tris[u as usize] = Tri {
            v: [d, c, a],
            n: [tt.n[i1], t, uu.n[j2]],
            mk: [tt.mk[i1], 0, uu.mk[j2]],
            region: uu.region,
            flags: flags(uu.flags),
            constrained: bit(&tt, i1) | bit(&uu, j2) << 2,
        };
        // Edge bd moved from u to t, edge ca from t to u.
        self.relink(uu.n[j1], u, t);
        self.relink(tt.n[i1], t, u);
        u
    }

    /// Makes `n`'s link to `old` point to `new` (nothing for a boundary).
    #[inline]
    pub(in crate::mesh) fn relink(&mut self, n: u32, old: u32, new: u32) {
        if n != NONE {
            let k = self.shared_edge(n, old);
            self.tris[n as usize].n[k] = new;
        }
    }

    /// Marks edge `i` of triangle `t` constrained (or not), on both sides.
    pub(crate) fn set_constrained(&mut self, t: u32, i: usize, on: bool) {
        let n = self.tris[t as usize].n[i];
        let j = if n == NONE { None } else { Some(self.shared_edge(n, t)) };
        let set = |r: &mut Tri, k: usize| {
            r.constrained = if on { r.constrained | (1 << k) } else { r.constrained & !(1 << k) }
        };
        set(&mut self.tris[t as usize], i);
        if let Some(j) = j {
            set(&mut self.tris[n as usize], j);
        }
    }

    /// Sets the marker of edge `i` of `t` on both sides.
    pub(crate) fn set_edge_marker(&mut self, t: u32, i: usize, marker: i32) {
        let n = self.tris[t as usize].n[i];
        self.tris[t as usize].mk[i] = marker;
        if n != NONE {
            let j = self.shared_edge(n, t);
            self.tris[n as usize].mk[j] = marker;
        }
    }

    /// Sets the marker of edge `i` of `t` on this side only (the caller
    /// sets the other side too, or the edge is on the boundary).
    pub(crate) fn set_edge_marker_one_side(&mut self, t: u32, i: usize, marker: i32) {
        self.tris[t as usize].mk[i] = marker;
    }

    /// Sets the region id (triangle marker) of `t`.
    pub(crate) fn set_region(&mut self, t: u32, region: i32) {
        self.tris[t as usize].region = region;
    }

    /// Lists `t` as marked for refinement (once).
    #[inline]
    pub(crate) fn mark_one(&mut self, t: u32) {
        let f = &mut self.tris[t as usize].flags;
        if *f & FLAG_MARKED == 0 {
            *f |= FLAG_MARKED;
            self.marks.push(t);
        }
    }

    /// Drops all pending marks.
    pub fn clear_marks(&mut self) {
        for &t in &self.marks {
            self.tris[t as usize].flags &= !FLAG_MARKED;
        }
        self.marks.clear();
    }

    /// Takes the pending marks (their flags stay set until the triangles are split).
    pub(crate) fn take_marks(&mut self) -> Vec<u32> {
        std::mem::take(&mut self.marks)
    }

    /// Puts back the marks a stopped call did not reach (flags still set).
    pub(crate) fn restore_marks(&mut self, marks: Vec<u32>) {
        debug_assert!(marks.iter().all(|&t| self.is_marked(t)));
        self.marks = marks;
    }

    /// Puts back marks taken earlier (flags still set) after the marks
    /// made since, which could not list them again (their flag was set).
    pub(crate) fn restore_marks_merged(&mut self, marks: Vec<u32>) {
        debug_assert!(marks.iter().all(|&t| self.is_marked(t)));
        self.marks.extend(marks);
    }

    /// Drops the triangles where `keep` is false, renumbering the rest in
    /// order (neighbours across a dropped triangle become boundary).
    pub(crate) fn retain_triangles(&mut self, keep: &[bool]) {
        let mut new_index = vec![NONE; self.tris.len()];
        let mut k = 0u32;
        for (t, &kept) in keep.iter().enumerate() {
            if kept {
                new_index[t] = k;
                k += 1;
            }
        }
        let old = std::mem::take(&mut self.tris);
        self.tris = old
            .into_iter()
            .zip(keep)
            .filter(|(_, &kept)| kept)
            .map(|(mut tri, _)| {
                tri.n = tri.n.map(|n| if n == NONE { NONE } else { new_index[n as usize] });
                tri
            })
            .collect();
        self.parents.triangle_base = self.tris.len() as u32;
    }

    /// Renumbers the triangles: new triangle `k` is old triangle `order[k]`
    /// with its corners rotated to start at corner `rotation[order[k]]`
    /// (edges, markers and constrained bits follow their corners). For a
    /// mesh without parent records (fresh from a constructor).
    pub(crate) fn permute_triangles(&mut self, order: &[u32], rotation: &[u8]) {
        debug_assert!(self.parents.triangles.is_empty());
        let mut new_index = vec![NONE; order.len()];
        for (k, &t) in order.iter().enumerate() {
            new_index[t as usize] = k as u32;
        }
        let old = std::mem::take(&mut self.tris);
        self.tris = order
            .iter()
            .map(|&t| {
                let mut tri = old[t as usize].rotated(rotation[t as usize] as usize);
                tri.n = tri.n.map(|x| if x == NONE { NONE } else { new_index[x as usize] });
                tri
            })
            .collect();
    }
}
