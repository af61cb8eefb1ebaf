//! The refinement history that coarsening undoes, and the merge that undoes
//! one step of it.
//!
//! Lepp-Bisection (thesis §3.2.2, Algorithm 3.3) inserts every vertex `m` at
//! the midpoint of a terminal edge `ab` and splits the terminal pair
//! `(c, a, b)`, `(d, b, a)` (or the single boundary triangle) into the four
//! (two) birth children around it:
//!
//! ```text
//!            c                         c
//!           / \                       /|\
//!          /   \        kept [c,a,m] / | \ appended [c,m,b]
//!         a-----b         ---->     a--m--b
//!          \   /        appended    \  |  / kept [d,b,m]
//!           \ /          [d,m,a]     \ | /
//!            d                         d
//! ```
//!
//! The split writes each child record in a fixed rotation (the kept child,
//! which keeps the parent's index, has `m` at corner 2; the appended one has
//! it at corner 1), so the records say which child is which. What a merge
//! needs beyond the children is kept in spare bits of their `flags` and one
//! 8-byte [`Birth`] per refined vertex:
//!
//! - bits 4-5 of the kept child: the parent's rotation (the local index of
//!   its corner `c`), so the parent comes back with its corners in the order
//!   they had;
//! - bits 4-5 of the appended child: the same bits of the parent itself, so
//!   that a parent restored by a merge can be merged in turn;
//! - [`Birth::stamp`]: a birth clock. Every vertex that appears around `m`
//!   after its birth (a later split of a child, on an edge through `m` or
//!   opposite it) is younger than `m`, and a birth vertex of `m` cannot go
//!   while `m` is there (`m` is younger than it and lies in its star). So
//!   the star of `m` is its birth star exactly when it has four (two)
//!   triangles and every vertex of its link is older than `m`.
//! - [`Birth::tri`]: a triangle containing the vertex, kept valid by every
//!   split and merge, so that coarsening can renumber a vertex (visit its
//!   star) without a search.
//!
//! Vertices below [`History::base`] (the input of the first refinement, or
//! the mesh the last Lepp-Delaunay call left) have no history: they are
//! never removed.

use super::flags::{FLAG_COARSEN, LONGEST_SHIFT, ROT_MASK, ROT_SHIFT};
use super::{Mesh, Tri, NONE};

/// One refined vertex's record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Birth {
    /// Birth clock: larger is younger. Vertices without history count as 0.
    pub(in crate::mesh) stamp: u32,
    /// A triangle with this vertex as a corner.
    pub(in crate::mesh) tri: u32,
}

/// What coarsening works with, a part of the mesh's state: the history,
/// the pending coarsening marks (each triangle once, with its
/// `FLAG_COARSEN` bit) and the maps of the last coarsen call (identity
/// before any).
#[derive(Clone, Debug)]
pub(crate) struct Coarsening {
    pub(in crate::mesh) history: History,
    pub(in crate::mesh) marks: Vec<u32>,
    pub(in crate::mesh) maps: CoarsenMaps,
}

impl Coarsening {
    /// A mesh of `vertices` and `triangles` as the coarsest of its history.
    pub(in crate::mesh) fn new(vertices: usize, triangles: usize) -> Coarsening {
        Coarsening { history: History::new(vertices), marks: Vec::new(), maps: CoarsenMaps::sized(vertices, triangles) }
    }
}

/// The history of the refined vertices: vertex `base + i` has `births[i]`.
#[derive(Clone, Debug, Default)]
pub(crate) struct History {
    pub(in crate::mesh) base: u32,
    pub(in crate::mesh) births: Vec<Birth>,
    pub(in crate::mesh) clock: u32,
    /// A flip or a split in three (Lepp-Delaunay's insertions) happened
    /// since: the records no longer describe the mesh. Lepp-Delaunay resets
    /// the history when it ends; coarsening resets a stale one first.
    pub(in crate::mesh) stale: bool,
}

impl History {
    pub(in crate::mesh) fn new(num_vertices: usize) -> History {
        History { base: num_vertices as u32, births: Vec::new(), clock: 0, stale: false }
    }

    /// Heap bytes held (capacity, not length): what the history costs.
    pub(crate) fn bytes(&self) -> usize {
        self.births.capacity() * std::mem::size_of::<Birth>()
    }

    #[inline]
    fn stamp(&self, v: u32) -> u32 {
        match v.checked_sub(self.base) {
            Some(i) => self.births[i as usize].stamp,
            None => 0,
        }
    }

    /// Points the record of `v` (if it has one) at triangle `t`.
    #[inline]
    pub(in crate::mesh) fn set_tri(&mut self, v: u32, t: u32) {
        if let Some(b) = self.births.get_mut(v.wrapping_sub(self.base) as usize) {
            b.tri = t;
        }
    }

    /// A new birth (the clock is renumbered by rank in the rare case it runs out).
    #[inline]
    pub(in crate::mesh) fn push(&mut self, tri: u32) {
        if self.clock == u32::MAX {
            self.renumber_clock();
        }
        self.clock += 1;
        self.births.push(Birth { stamp: self.clock, tri });
    }

    /// Room on the clock for `n` births in a row (renumbering it first if
    /// it would run out): returns the clock before them and moves it past.
    pub(in crate::mesh) fn clock_for(&mut self, n: usize) -> u32 {
        if ((u32::MAX - self.clock) as usize) < n {
            self.renumber_clock();
        }
        let before = self.clock;
        self.clock += n as u32;
        before
    }

    #[cold]
    fn renumber_clock(&mut self) {
        let mut order: Vec<u32> = (0..self.births.len() as u32).collect();
        order.sort_unstable_by_key(|&i| self.births[i as usize].stamp);
        for (rank, &i) in order.iter().enumerate() {
            self.births[i as usize].stamp = rank as u32 + 1;
        }
        self.clock = self.births.len() as u32;
    }
}

/// The birth star of a refined vertex, found by [`Mesh::birth_star`]: per
/// side of its terminal edge, the kept and the appended child.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BirthStar {
    pub(crate) m: u32,
    /// `(kept, appended)`; the second side is `None` on the boundary.
    pub(crate) sides: [Option<(u32, u32)>; 2],
}

impl BirthStar {
    /// The triangles of the star (four or two).
    pub(crate) fn triangles(&self) -> impl Iterator<Item = u32> + '_ {
        self.sides.iter().flatten().flat_map(|&(k, a)| [k, a])
    }
}

/// What a merge changed: the triangles that came back (at the kept
/// indices), the ones that went (the appended indices), and the vertices of
/// the restored triangles (whose stars changed).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Merge {
    pub(crate) restored: [Option<u32>; 2],
    pub(crate) removed: [Option<u32>; 2],
    pub(crate) corners: [u32; 4],
}

impl Mesh {
    /// The vertices without history (never removed by coarsening): the
    /// first `coarse_vertices()` ones.
    #[inline]
    pub(crate) fn coarse_vertices(&self) -> u32 {
        self.coarsening.history.base
    }

    /// Forgets the history: the current mesh becomes the coarsest (after
    /// Lepp-Delaunay, whose flips the history cannot undo).
    pub(crate) fn reset_history(&mut self) {
        self.coarsening.history = History::new(self.vertices.len());
    }

    /// Whether the history no longer describes the mesh (see [`History::stale`]).
    #[inline]
    pub(crate) fn history_is_stale(&self) -> bool {
        self.coarsening.history.stale
    }

    /// Heap bytes of the refinement history.
    pub fn history_bytes(&self) -> usize {
        self.coarsening.history.bytes()
    }

    /// Whether `t` is marked for coarsening (during a coarsen call).
    #[inline]
    pub(crate) fn is_coarsen_flagged(&self, t: u32) -> bool {
        self.tris[t as usize].flags & FLAG_COARSEN != 0
    }

    /// Sets or clears the coarsening flag of `t`.
    #[inline]
    pub(crate) fn set_coarsen_flag(&mut self, t: u32, on: bool) {
        let f = &mut self.tris[t as usize].flags;
        *f = if on { *f | FLAG_COARSEN } else { *f & !FLAG_COARSEN };
    }

    /// Local index of corner `m` in `t` (3 if absent).
    #[inline]
    fn corner_of(&self, t: u32, m: u32) -> usize {
        let v = self.tris[t as usize].v;
        if v[0] == m {
            0
        } else if v[1] == m {
            1
        } else if v[2] == m {
            2
        } else {
            3
        }
    }

    /// The star of `m` when it is exactly its birth star, found from `t`
    /// (a triangle with corner `m`); `None` otherwise (more or other
    /// triangles around it, a younger vertex in its link, `m` without
    /// history), or when a merge would lose information a caller set since
    /// the split: the two halves of the split edge differ in marker or
    /// constrained bit, the new edge carries a marker or a constraint, or
    /// two children on one side have different regions.
    pub(crate) fn birth_star(&self, m: u32, t: u32) -> Option<BirthStar> {
        if m < self.coarsening.history.base || m as usize >= self.vertices.len() {
            return None;
        }
        // Counter-clockwise around m from t, at most 5 triangles.
        let mut ring = [NONE; 4];
        let mut len = 0;
        let mut x = t;
        let closed = loop {
            if len == 4 {
                return None;
            }
            let i = self.corner_of(x, m);
            if i == 3 {
                return None;
            }
            ring[len] = x;
            len += 1;
            let next = self.tris[x as usize].n[(i + 1) % 3];
            if next == NONE {
                break false;
            }
            if next == t {
                break true;
            }
            x = next;
        };
        let mut sides = [None, None];
        if closed {
            if len != 4 {
                return None;
            }
            // kept(c) appended(d) kept(d) appended(c), counter-clockwise.
            let s = (0..4).find(|&s| self.tris[ring[s] as usize].v[2] == m)?;
            let at = |k: usize| ring[(s + k) % 4];
            sides[0] = Some((at(0), at(3)));
            sides[1] = Some((at(2), at(1)));
        } else {
            // Open: the ring is [kept] so far; the appended child lies clockwise.
            let i = self.corner_of(t, m);
            let before = self.tris[t as usize].n[(i + 2) % 3];
            if len != 1 || before == NONE {
                // t was the appended child: the kept one is counter-clockwise.
                if len != 2 || before != NONE {
                    return None;
                }
                sides[0] = Some((ring[1], ring[0]));
            } else {
                let j = self.corner_of(before, m);
                if j == 3 || self.tris[before as usize].n[(j + 2) % 3] != NONE {
                    return None;
                }
                sides[0] = Some((t, before));
            }
        }
        let born = self.coarsening.history.stamp(m);
        let mut ends = [NONE; 2];
        for (k, side) in sides.iter().enumerate() {
            let Some((kept, app)) = *side else { continue };
            let (p, q) = (&self.tris[kept as usize], &self.tris[app as usize]);
            // kept [c, a, m], appended [c, m, b].
            if p.v[2] != m || q.v[1] != m || p.v[0] != q.v[0] {
                return None;
            }
            if [p.v[0], p.v[1], q.v[2]].iter().any(|&x| self.coarsening.history.stamp(x) >= born) {
                return None;
            }
            if p.region != q.region || p.mk[0] != q.mk[0] || (p.constrained ^ q.constrained) & 1 != 0 {
                return None;
            }
            if p.mk[1] != 0 || p.constrained & 2 != 0 {
                return None;
            }
            ends[k] = p.v[1];
            if k == 1 && (q.v[2] != ends[0] || p.v[1] != self.tris[sides[0]?.1 as usize].v[2]) {
                return None;
            }
        }
        Some(BirthStar { m, sides })
    }

    /// Merges the birth star `s` (from [`Mesh::birth_star`] on the mesh as
    /// it is) back into the triangle(s) it was split from, exactly as they
    /// were: corners in their order, neighbours, markers, constrained bits,
    /// region. The restored triangles take the kept children's indices and
    /// keep the coarsening flag; the appended indices and `s.m` become holes
    /// (corners and neighbours NONE) for [`Mesh::compact`] to fill.
    pub(crate) fn merge_star(&mut self, s: &BirthStar) -> Merge {
        let mut restored = [None; 2];
        let mut removed = [None; 2];
        let mut corners = [NONE; 4];
        let mut terminal = [0usize; 2];
        for (k, side) in s.sides.iter().enumerate() {
            let Some((kept, app)) = *side else { continue };
            let (p, q) = (self.tris[kept as usize], self.tris[app as usize]);
            let (c, a, b) = (p.v[0], p.v[1], q.v[2]);
            let e = usize::from((p.flags & ROT_MASK) >> ROT_SHIFT);
            // The parent in the frame (c, a, b); its edge ab is linked below.
            let frame = Tri {
                v: [c, a, b],
                n: [NONE, q.n[1], p.n[2]],
                mk: [p.mk[0], q.mk[1], p.mk[2]],
                region: p.region,
                flags: 0,
                constrained: (p.constrained & 1) | (q.constrained & 2) | (p.constrained & 4),
            };
            let mut parent = frame.rotated((3 - e) % 3);
            debug_assert_eq!(parent.v[e], c);
            // Edge ab, the terminal edge, is the parent's longest: local edge e.
            parent.flags = (((e + 1) as u8) << LONGEST_SHIFT) | (q.flags & ROT_MASK) | FLAG_COARSEN;
            self.tris[kept as usize] = parent;
            self.relink(q.n[1], app, kept);
            self.tris[app as usize] =
                Tri { v: [NONE; 3], n: [NONE; 3], mk: [0; 3], region: 0, flags: 0, constrained: 0 };
            for x in [c, a, b] {
                self.coarsening.history.set_tri(x, kept);
            }
            restored[k] = Some(kept);
            removed[k] = Some(app);
            terminal[k] = e;
            if k == 0 {
                corners[..3].copy_from_slice(&[c, a, b]);
            } else {
                corners[3] = c;
            }
        }
        if let (Some(u), Some(v)) = (restored[0], restored[1]) {
            self.tris[u as usize].n[terminal[0]] = v;
            self.tris[v as usize].n[terminal[1]] = u;
        }
        Merge { restored, removed, corners }
    }
}

/// How the last coarsen call renumbered the mesh, stored sparsely (only
/// what moved), so that a call costs what it removes, not the mesh size.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CoarsenMaps {
    pub(in crate::mesh) prev_vertices: u32,
    pub(in crate::mesh) prev_triangles: u32,
    /// `(new, previous)` for every vertex that changed index, by new index.
    pub(in crate::mesh) vertex_moves: Vec<(u32, u32)>,
    /// `(previous, new)` for every triangle that was merged or changed
    /// index, by previous index.
    pub(in crate::mesh) triangle_moves: Vec<(u32, u32)>,
}

impl CoarsenMaps {
    pub(in crate::mesh) fn sized(vertices: usize, triangles: usize) -> CoarsenMaps {
        CoarsenMaps { prev_vertices: vertices as u32, prev_triangles: triangles as u32, ..CoarsenMaps::default() }
    }

    /// The identity on `mesh` (no coarsening yet, or a refinement since).
    pub(crate) fn identity(mesh: &Mesh) -> CoarsenMaps {
        CoarsenMaps::sized(mesh.vertices.len(), mesh.tris.len())
    }

    /// Number of vertices before the call.
    pub fn previous_num_vertices(&self) -> usize {
        self.prev_vertices as usize
    }

    /// Number of triangles before the call.
    pub fn previous_num_triangles(&self) -> usize {
        self.prev_triangles as usize
    }

    /// The index before the call of vertex `v` of the mesh after it. A P1
    /// field is carried to the coarser mesh by injection: `new[v] =
    /// old[vertex_origin(v)]`.
    pub fn vertex_origin(&self, v: u32) -> u32 {
        match self.vertex_moves.binary_search_by_key(&v, |m| m.0) {
            Ok(k) => self.vertex_moves[k].1,
            Err(_) => v,
        }
    }

    /// The triangle of the mesh after the call that contains triangle `t`
    /// of the mesh before it (`t < previous_num_triangles()`).
    pub fn triangle_target(&self, t: u32) -> u32 {
        match self.triangle_moves.binary_search_by_key(&t, |m| m.0) {
            Ok(k) => self.triangle_moves[k].1,
            Err(_) => t,
        }
    }

    /// The vertices that changed index, `(new, previous)`, by new index.
    pub fn vertex_moves(&self) -> &[(u32, u32)] {
        &self.vertex_moves
    }

    /// The triangles that were merged or changed index, `(previous, new)`,
    /// by previous index.
    pub fn triangle_moves(&self) -> &[(u32, u32)] {
        &self.triangle_moves
    }
}

impl Mesh {
    /// Lists `t` as marked for coarsening (once).
    #[inline]
    pub(crate) fn mark_coarsen_one(&mut self, t: u32) {
        let f = &mut self.tris[t as usize].flags;
        if *f & FLAG_COARSEN == 0 {
            *f |= FLAG_COARSEN;
            self.coarsening.marks.push(t);
        }
    }

    /// Drops all pending coarsening marks.
    pub fn clear_coarsen_marks(&mut self) {
        for &t in &self.coarsening.marks {
            if let Some(r) = self.tris.get_mut(t as usize) {
                r.flags &= !FLAG_COARSEN;
            }
        }
        self.coarsening.marks.clear();
    }

    /// Number of distinct triangles marked for coarsening.
    #[inline]
    pub fn num_coarsen_marked(&self) -> usize {
        self.coarsening.marks.len()
    }

    /// The triangles marked for coarsening, in the order first marked.
    #[inline]
    pub fn coarsen_marked(&self) -> &[u32] {
        &self.coarsening.marks
    }

    /// Takes the coarsening marks; their flags stay set for the call.
    pub(crate) fn take_coarsen_marks(&mut self) -> Vec<u32> {
        std::mem::take(&mut self.coarsening.marks)
    }

    /// Puts back the coarsening marks a stopped call did not use (flags
    /// still set), as [`Mesh::restore_marks`] does for refinement.
    pub(crate) fn restore_coarsen_marks(&mut self, marks: Vec<u32>) {
        debug_assert!(marks.iter().all(|&t| self.is_coarsen_flagged(t)));
        self.coarsening.marks = marks;
    }

    /// The maps of the last coarsen call.
    #[inline]
    pub fn coarsen_maps(&self) -> &CoarsenMaps {
        &self.coarsening.maps
    }

    /// Fills the holes [`Mesh::merge_star`] left: `dead_tris` and
    /// `dead_verts` (distinct; sorted here) go, and the survivors at or
    /// above the new counts move, in index order, into the holes below
    /// them, in index order; every other index stays. So removing exactly
    /// the newest triangles and vertices (refine, then coarsen it all)
    /// moves nothing, and the cost is proportional to what was removed.
    /// Then the parent records are reset and the maps recorded:
    /// `merged_into` holds `(appended, kept)` for each merge, in the order
    /// of the merges.
    pub(crate) fn compact(&mut self, dead_tris: &mut [u32], dead_verts: &mut [u32], merged_into: &[(u32, u32)]) {
        dead_tris.sort_unstable();
        dead_verts.sort_unstable();
        let (nt, nv) = (self.tris.len() as u32, self.vertices.len() as u32);
        let mut maps = CoarsenMaps::sized(nv as usize, nt as usize);
        let keep_t = nt - dead_tris.len() as u32;
        let tri_moves = fill_holes(dead_tris, keep_t, nt);
        for &(k, h) in &tri_moves {
            self.move_triangle(k, h);
        }
        self.tris.truncate(keep_t as usize);
        let keep_v = nv - dead_verts.len() as u32;
        let vert_moves = fill_holes(dead_verts, keep_v, nv);
        let mut star = Vec::new();
        for &(k, h) in &vert_moves {
            self.move_vertex(k, h, &mut star);
        }
        self.vertices.truncate(keep_v as usize);
        self.coarsening.history.births.truncate((keep_v - self.coarsening.history.base) as usize);
        let len = self.coarsening.history.births.len();
        if self.coarsening.history.births.capacity() > 2 * len + 64 {
            self.coarsening.history.births.shrink_to(len + len / 4);
        }
        // Where each triangle of the previous mesh went: a merged one into
        // its kept sibling (which may have been merged in turn, later).
        let moved = |t: u32| match tri_moves.binary_search_by_key(&t, |m| m.0) {
            Ok(k) => tri_moves[k].1,
            Err(_) => t,
        };
        let mut into = merged_into.to_vec();
        into.sort_unstable();
        let final_of = |mut t: u32| {
            while let Ok(k) = into.binary_search_by_key(&t, |m| m.0) {
                t = into[k].1;
            }
            moved(t)
        };
        maps.triangle_moves = dead_tris.iter().map(|&t| (t, final_of(t))).collect();
        maps.triangle_moves.extend(tri_moves.iter().copied());
        maps.triangle_moves.sort_unstable();
        maps.vertex_moves = vert_moves.iter().map(|&(k, h)| (h, k)).collect();
        maps.vertex_moves.sort_unstable();
        self.reset_parents();
        self.coarsening.maps = maps;
    }

    /// Moves triangle `k` to the hole `h`, relinking its neighbours.
    fn move_triangle(&mut self, k: u32, h: u32) {
        let r = self.tris[k as usize];
        self.tris[h as usize] = r;
        for x in r.n {
            self.relink(x, k, h);
        }
        for x in r.v {
            if let Some(b) =
                self.coarsening.history.births.get_mut(x.wrapping_sub(self.coarsening.history.base) as usize)
            {
                if b.tri == k {
                    b.tri = h;
                }
            }
        }
    }

    /// Moves vertex `k` to the hole `h`, renaming it in its star.
    fn move_vertex(&mut self, k: u32, h: u32, star: &mut Vec<u32>) {
        let (base, i) = (self.coarsening.history.base, k as usize);
        self.vertices[h as usize] = self.vertices[i];
        let birth = self.coarsening.history.births[i - base as usize];
        self.coarsening.history.births[(h - base) as usize] = birth;
        self.star_of(k, birth.tri, star);
        for &t in star.iter() {
            let c = self.corner_of(t, k);
            self.tris[t as usize].v[c] = h;
        }
    }

    /// The triangles with corner `m`, from `t` (one of them).
    fn star_of(&self, m: u32, t: u32, out: &mut Vec<u32>) {
        out.clear();
        let mut x = t;
        loop {
            out.push(x);
            let i = self.corner_of(x, m);
            debug_assert!(i < 3, "triangle {x} has no corner {m}");
            x = self.tris[x as usize].n[(i + 1) % 3];
            if x == NONE || x == t {
                break;
            }
        }
        if x == NONE {
            let mut x = t;
            loop {
                let i = self.corner_of(x, m);
                x = self.tris[x as usize].n[(i + 2) % 3];
                if x == NONE {
                    break;
                }
                out.push(x);
            }
        }
    }
}

/// The moves `(from, to)` that fill the holes below `keep` (entries of the
/// sorted `dead`) with the survivors in `keep..len`, both in index order.
fn fill_holes(dead: &[u32], keep: u32, len: u32) -> Vec<(u32, u32)> {
    let split = dead.partition_point(|&t| t < keep);
    let (holes, dead_tail) = dead.split_at(split);
    let mut tail = dead_tail.iter().peekable();
    let survivors = (keep..len).filter(move |&t| {
        if tail.peek() == Some(&&t) {
            tail.next();
            false
        } else {
            true
        }
    });
    survivors.zip(holes.iter().copied()).collect()
}
