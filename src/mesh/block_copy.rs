//! Blocks of a mesh that threads refine at once, and their join back into
//! the mesh.
//!
//! A [`Plan`] gives each triangle to the block of the plane it lies in. A
//! [`Block`] is a copy of its triangles' records in an index space of its
//! own: its triangles first (in the mesh's order), then the ones it makes;
//! a neighbour of another block keeps its mesh index with the top bit set
//! ([`FOREIGN`]), and the block never looks behind it. Its new vertices
//! carry the top bit too ([`LOCAL`]); the mesh's vertices are shared, read
//! only. Copies rather than borrows: a mesh's numbering seldom keeps a
//! block's triangles in index ranges, and one lookup per record visit costs
//! more than the copy (and a block's records, packed, share cache lines).
//! [`Mesh::join_blocks`] then writes back each block's changed records,
//! numbers its new triangles and vertices after those of the blocks before
//! it, and merges the refinement history. Nothing depends on which thread
//! refined which block, so the arrays are the same for every thread count.

use super::history::Birth;
use super::{Mesh, Tri, TriangleStore, NONE};

/// The bit that marks a vertex index as a block's own new vertex.
pub(crate) const LOCAL: u32 = 1 << 31;
/// The bit that marks a triangle index, in a block, as another block's
/// triangle (its mesh index below the bit).
pub(crate) const FOREIGN: u32 = 1 << 31;

/// Which block owns each triangle.
pub(crate) struct Plan {
    /// Owner block of triangle `t`.
    owner: Vec<u8>,
    blocks: usize,
}

impl Plan {
    /// A plan of `blocks` blocks (at most 256): triangle `t` goes to the
    /// block `block_of` gives its first corner.
    pub(crate) fn new(mesh: &Mesh, blocks: usize, block_of: impl Fn([f64; 2]) -> usize) -> Plan {
        debug_assert!(blocks <= 256);
        // One look per vertex, in order, rather than one per triangle.
        let at: Vec<u8> = mesh.vertices.iter().map(|&p| block_of(p) as u8).collect();
        let owner = mesh.tris.iter().map(|r| at[r.v[0] as usize]).collect();
        Plan { owner, blocks }
    }

    /// The block that owns triangle `t` of the mesh the plan was made for.
    #[inline]
    pub(crate) fn owner(&self, t: u32) -> usize {
        self.owner[t as usize] as usize
    }

    pub(crate) fn num_blocks(&self) -> usize {
        self.blocks
    }

    /// Each block's triangles, in index order, and each triangle's position
    /// among its block's.
    pub(crate) fn members(&self) -> Members {
        let mut start = vec![0u32; self.blocks + 1];
        for &b in &self.owner {
            start[b as usize + 1] += 1;
        }
        for b in 0..self.blocks {
            start[b + 1] += start[b];
        }
        let mut next = start.clone();
        let mut list = vec![0u32; self.owner.len()];
        let mut slot = Vec::with_capacity(self.owner.len());
        for (t, &b) in self.owner.iter().enumerate() {
            let k = &mut next[b as usize];
            list[*k as usize] = t as u32;
            slot.push(*k - start[b as usize]);
            *k += 1;
        }
        Members { start, list, slot }
    }
}

/// The triangles of each block (see [`Plan::members`]).
pub(crate) struct Members {
    start: Vec<u32>,
    list: Vec<u32>,
    /// Position of triangle `t` among its block's.
    slot: Vec<u32>,
}

impl Members {
    fn of(&self, b: usize) -> &[u32] {
        &self.list[self.start[b] as usize..self.start[b + 1] as usize]
    }

    /// Mesh triangle `t`'s index in its block's numbering.
    #[inline]
    pub(crate) fn local(&self, t: u32) -> u32 {
        self.slot[t as usize]
    }
}

/// One block being refined: its copy of its triangles and what it made.
pub(crate) struct Block<'m> {
    id: usize,
    vertices: &'m [[f64; 2]],
    /// The first vertex with a history record.
    history_base: u32,
    /// The block's mesh triangles (`globals[i]` is record `i`'s index in
    /// the mesh), then its new ones.
    tris: Vec<Tri>,
    globals: Vec<u32>,
    out: BlockOutput,
}

/// What a block made, in its own numbering, handed to the join.
#[derive(Default)]
pub(crate) struct BlockOutput {
    /// The block's records: its mesh triangles first, then its new ones.
    tris: Vec<Tri>,
    globals: Vec<u32>,
    /// Parent (a mesh triangle) of each new triangle.
    parents: Vec<u32>,
    points: Vec<[f64; 2]>,
    vertex_parents: Vec<[u32; 2]>,
    /// A triangle with new vertex `i` as a corner (its history record).
    vertex_tris: Vec<u32>,
    /// Mesh triangles of the block that a split wrote (may repeat).
    changed: Vec<u32>,
    /// Older vertices whose history record moved to another triangle.
    moved: Vec<(u32, u32)>,
}

impl Block<'_> {
    /// Block `id` of `plan`: a copy of its records, with room for about
    /// `reserve` new triangles.
    pub(crate) fn gather<'m>(mesh: &'m Mesh, plan: &Plan, members: &Members, id: usize, reserve: usize) -> Block<'m> {
        let mine = members.of(id);
        let local = |n: u32| match n {
            NONE => NONE,
            n if plan.owner(n) == id => members.slot[n as usize],
            n => FOREIGN | n,
        };
        let mut tris = Vec::with_capacity(mine.len() + reserve);
        tris.extend(mine.iter().map(|&t| {
            let mut r = mesh.tris[t as usize];
            r.n = r.n.map(local);
            r
        }));
        let out = BlockOutput {
            parents: Vec::with_capacity(reserve),
            points: Vec::with_capacity(reserve / 2),
            vertex_parents: Vec::with_capacity(reserve / 2),
            vertex_tris: Vec::with_capacity(reserve / 2),
            ..BlockOutput::default()
        };
        Block {
            id,
            vertices: &mesh.vertices,
            history_base: mesh.coarsening.history.base,
            tris,
            globals: mine.to_vec(),
            out,
        }
    }

    /// Whether `t`, an index in the block's numbering, is the block's own.
    #[inline]
    pub(crate) fn owns(t: u32) -> bool {
        t & FOREIGN == 0
    }

    /// What the block made, for the join.
    pub(crate) fn into_output(self) -> BlockOutput {
        BlockOutput { tris: self.tris, globals: self.globals, ..self.out }
    }

    /// New triangles and vertices made so far.
    #[inline]
    pub(crate) fn counts(&self) -> (usize, usize) {
        (self.tris.len() - self.globals.len(), self.out.points.len())
    }
}

impl Mesh {
    /// Writes the blocks' changed records back and appends their new
    /// triangles and vertices, block by block in block order, rewriting
    /// every index of a block's numbering into the mesh's. Birth clocks
    /// follow the same order: within a block they keep the order of its
    /// splits, and no two blocks ever split around the same vertex, so
    /// every "younger than" that coarsening asks is kept.
    pub(crate) fn join_blocks(&mut self, outs: Vec<BlockOutput>) {
        let (t0, v0) = (self.tris.len() as u32, self.vertices.len() as u32);
        let new = |o: &BlockOutput| (o.tris.len() - o.globals.len(), o.points.len());
        let (tris, verts) = outs.iter().map(new).fold((0, 0), |a, c| (a.0 + c.0, a.1 + c.1));
        self.reserve_exact(tris, verts);
        let clock = self.coarsening.history.clock_for(verts);
        let mut at = (t0, v0);
        for o in outs {
            let numbering = Numbering { globals: &o.globals, first_new: at.0, first_vertex: at.1 };
            let (made_t, made_v) = new(&o);
            // Changed mesh records: looked up one by one when few, else all.
            let mut write_back = |i: usize| self.tris[o.globals[i] as usize] = numbering.record(o.tris[i]);
            if o.changed.len() * 4 < o.globals.len() {
                o.changed.iter().for_each(|&i| write_back(i as usize));
            } else {
                (0..o.globals.len()).for_each(write_back);
            }
            self.tris.extend(o.tris[o.globals.len()..].iter().map(|&r| numbering.record(r)));
            self.parents.triangles.extend(o.parents);
            self.vertices.extend(o.points);
            self.parents.vertices.extend(o.vertex_parents.into_iter().map(|p| p.map(|v| numbering.vertex(v))));
            let first = clock + (at.1 - v0);
            self.coarsening.history.births.extend(
                o.vertex_tris
                    .iter()
                    .enumerate()
                    .map(|(i, &t)| Birth { stamp: first + i as u32 + 1, tri: numbering.triangle(t) }),
            );
            for (v, t) in o.moved {
                self.coarsening.history.set_tri(v, numbering.triangle(t));
            }
            at = (at.0 + made_t as u32, at.1 + made_v as u32);
        }
    }
}

/// A block's numbering and the mesh's.
struct Numbering<'o> {
    globals: &'o [u32],
    first_new: u32,
    first_vertex: u32,
}

impl Numbering<'_> {
    #[inline]
    fn triangle(&self, t: u32) -> u32 {
        let old = self.globals.len() as u32;
        match t {
            NONE => NONE,
            t if t & FOREIGN != 0 => t ^ FOREIGN,
            t if t < old => self.globals[t as usize],
            t => self.first_new + (t - old),
        }
    }

    #[inline]
    fn vertex(&self, v: u32) -> u32 {
        if v & LOCAL != 0 {
            self.first_vertex + (v ^ LOCAL)
        } else {
            v
        }
    }

    #[inline]
    fn record(&self, mut r: Tri) -> Tri {
        r.v = r.v.map(|v| self.vertex(v));
        r.n = r.n.map(|t| self.triangle(t));
        r
    }
}

impl TriangleStore for Block<'_> {
    #[inline]
    fn tri(&self, t: u32) -> &Tri {
        debug_assert!(Block::owns(t), "block {} reads triangle {}", self.id, t ^ FOREIGN);
        &self.tris[t as usize]
    }
    #[inline]
    fn tri_mut(&mut self, t: u32) -> &mut Tri {
        debug_assert!(Block::owns(t), "block {} writes triangle {}", self.id, t ^ FOREIGN);
        &mut self.tris[t as usize]
    }
    #[inline]
    fn next_triangle(&self) -> u32 {
        self.tris.len() as u32
    }
    #[inline]
    fn append(&mut self, tri: Tri, parent: u32) {
        self.tris.push(tri);
        self.out.parents.push(parent);
    }
    #[inline]
    fn relinked(&mut self, t: u32) {
        if (t as usize) < self.globals.len() {
            self.out.changed.push(t);
        }
    }
    #[inline]
    fn point(&self, v: u32) -> [f64; 2] {
        if v & LOCAL != 0 {
            self.out.points[(v ^ LOCAL) as usize]
        } else {
            self.vertices[v as usize]
        }
    }
    #[inline]
    fn append_vertex(&mut self, p: [f64; 2], parents: [u32; 2], tri: u32) -> u32 {
        let m = LOCAL | self.out.points.len() as u32;
        self.out.points.push(p);
        // Provisional indices sort after the mesh's and among themselves as
        // the final ones will, so the order of the pair holds after the join.
        self.out.vertex_parents.push([parents[0].min(parents[1]), parents[0].max(parents[1])]);
        self.out.vertex_tris.push(tri);
        m
    }
    #[inline]
    fn birth_moved(&mut self, v: u32, t: u32) {
        if v & LOCAL != 0 {
            self.out.vertex_tris[(v ^ LOCAL) as usize] = t;
        } else if v >= self.history_base {
            self.out.moved.push((v, t));
        }
    }
    #[inline]
    fn parent(&self, t: u32) -> u32 {
        let old = self.globals.len();
        if (t as usize) < old {
            self.globals[t as usize]
        } else {
            self.out.parents[t as usize - old]
        }
    }
    #[inline]
    fn in_previous_mesh(&self, t: u32, corners: [u32; 3]) -> bool {
        (t as usize) < self.globals.len() && (corners[0] | corners[1] | corners[2]) & LOCAL == 0
    }
}
