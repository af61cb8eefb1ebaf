//! Blocks of a mesh that threads refine at once, and their join back into
//! the mesh.
//!
//! A [`Plan`] gives each triangle to the block of the plane it lies in. A
//! [`Block`] borrows its triangles' records one by one (`&mut`, so no other
//! thread can touch them; a mesh's numbering seldom keeps neighbours near in
//! index, so ranges of indices would not do) and the vertices (shared, read
//! only), and keeps
//! what it creates in arrays of its own, under provisional indices (the top
//! bit set): a block may walk and split only its own triangles, so no block
//! ever needs another's indices. [`Mesh::join_blocks`] then numbers each
//! block's new triangles and vertices after those of the blocks before it,
//! rewrites the provisional indices, and merges the refinement history.
//! Nothing depends on which thread refined which block, so the arrays are the
//! same for every thread count.

use super::history::Birth;
use super::{Mesh, Records, Tri, NONE};

/// The bit that marks an index as a block's own, provisional one.
pub(crate) const LOCAL: u32 = 1 << 31;
const SLOT_BITS: u32 = 24;
const SLOT_MASK: u32 = (1 << SLOT_BITS) - 1;

/// Which block owns each triangle.
pub(crate) struct Plan {
    /// Owner block of triangle `t`.
    owner: Vec<u8>,
    /// Owner (top 8 bits) and position among its owner's triangles (low 24)
    /// of triangle `t`, for blocks on threads ([`Plan::number_slots`]): one
    /// look answers both whose a triangle is and where its record is.
    slot: Vec<u32>,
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
        Plan { owner, slot: Vec::new(), blocks }
    }

    /// Numbers each triangle among its owner's (what blocks on threads
    /// look their records up by; one thread needs no such table). False,
    /// and no table, when a block has 2^24 triangles or more.
    pub(crate) fn number_slots(&mut self) -> bool {
        let mut count = vec![0u32; self.blocks];
        for &b in &self.owner {
            count[b as usize] += 1;
        }
        if count.iter().any(|&k| k > SLOT_MASK) {
            return false;
        }
        count.fill(0);
        self.slot = self
            .owner
            .iter()
            .map(|&b| {
                let k = &mut count[b as usize];
                *k += 1;
                u32::from(b) << SLOT_BITS | (*k - 1)
            })
            .collect();
        self.owner = Vec::new();
        true
    }

    /// The block that owns triangle `t` of the mesh the plan was made for.
    #[inline]
    pub(crate) fn owner(&self, t: u32) -> usize {
        match self.slot.get(t as usize) {
            Some(&s) => (s >> SLOT_BITS) as usize,
            None => self.owner[t as usize] as usize,
        }
    }

    /// Position of triangle `t` among its owner's.
    #[inline]
    fn slot(&self, t: u32) -> usize {
        (self.slot[t as usize] & SLOT_MASK) as usize
    }

    /// Whether block `b` may look at and change triangle `t`: its own new
    /// triangles and those the plan gave it.
    #[inline]
    pub(crate) fn owns(&self, b: usize, t: u32) -> bool {
        t & LOCAL != 0 || self.owner(t) == b
    }

    pub(crate) fn num_blocks(&self) -> usize {
        self.blocks
    }
}

/// One block being refined: its records of the mesh, and what it created.
pub(crate) struct Block<'m> {
    id: usize,
    plan: &'m Plan,
    records: Vec<&'m mut Tri>,
    vertices: &'m [[f64; 2]],
    /// Triangle and vertex counts of the mesh at the call's start, and the
    /// first vertex with a history record.
    bases: (u32, u32),
    history_base: u32,
    out: BlockOutput,
}

/// What a block made, under provisional indices, handed to the join.
#[derive(Default)]
pub(crate) struct BlockOutput {
    tris: Vec<Tri>,
    parents: Vec<u32>,
    points: Vec<[f64; 2]>,
    vertex_parents: Vec<[u32; 2]>,
    /// A triangle with new vertex `i` as a corner (its history record).
    vertex_tris: Vec<u32>,
    /// Triangles of the mesh that hold provisional indices now.
    relinked: Vec<u32>,
    /// Older vertices whose history record moved to another triangle.
    moved: Vec<(u32, u32)>,
}

impl BlockOutput {
    /// New triangles and vertices made.
    #[inline]
    pub(crate) fn counts(&self) -> (usize, usize) {
        (self.tris.len(), self.points.len())
    }
}

impl Mesh {
    /// Splits the mesh into the plan's blocks, `reserve` giving each an
    /// estimate of the triangles it will make. The mesh cannot be used
    /// until the blocks are joined back.
    pub(crate) fn blocks<'m>(&'m mut self, plan: &'m Plan, reserve: impl Fn(usize) -> usize) -> Vec<Block<'m>> {
        let bases = (self.tris.len() as u32, self.vertices.len() as u32);
        let history_base = self.history.base;
        let mut blocks: Vec<Block> = (0..plan.blocks)
            .map(|id| {
                let t = reserve(id);
                let out = BlockOutput {
                    tris: Vec::with_capacity(t),
                    parents: Vec::with_capacity(t),
                    points: Vec::with_capacity(t / 2),
                    vertex_parents: Vec::with_capacity(t / 2),
                    vertex_tris: Vec::with_capacity(t / 2),
                    ..BlockOutput::default()
                };
                Block { id, plan, records: Vec::new(), vertices: &self.vertices, bases, history_base, out }
            })
            .collect();
        debug_assert_eq!(plan.slot.len(), self.tris.len(), "Plan::number_slots first");
        for (r, &s) in self.tris.iter_mut().zip(&plan.slot) {
            blocks[(s >> SLOT_BITS) as usize].records.push(r);
        }
        blocks
    }

    /// Appends the blocks' new triangles and vertices, block by block in
    /// block order, and rewrites every provisional index. Birth clocks
    /// follow the same order: within a block they keep the order of its
    /// splits, and no two blocks ever split around the same vertex, so
    /// every "younger than" that coarsening asks is kept. `threads` may
    /// share the rewriting of the mesh's own records.
    pub(crate) fn join_blocks(&mut self, outs: Vec<BlockOutput>, plan: &Plan, threads: usize) {
        let (t0, v0) = (self.tris.len() as u32, self.vertices.len() as u32);
        let mut at = (t0, v0);
        let starts: Vec<(u32, u32)> = outs
            .iter()
            .map(|o| {
                let start = at;
                at.0 += o.tris.len() as u32;
                at.1 += o.points.len() as u32;
                start
            })
            .collect();
        let (tris, verts) = ((at.0 - t0) as usize, (at.1 - v0) as usize);
        self.reserve_exact(tris, verts);
        // The mesh's records that hold provisional indices: looked up one by
        // one when few, else all of them in a pass (in index order, which
        // the memory prefetches, and on the threads).
        let relinked: usize = outs.iter().map(|o| o.relinked.len()).sum();
        if relinked * 8 < self.tris.len() {
            for (o, &start) in outs.iter().zip(&starts) {
                for &t in &o.relinked {
                    rewrite(&mut self.tris[t as usize], start);
                }
            }
        } else {
            rewrite_all(&mut self.tris, &plan.slot, &starts, threads);
        }
        let clock = self.history.clock_for(verts);
        for (o, &(ts, vs)) in outs.into_iter().zip(&starts) {
            self.tris.extend(o.tris.into_iter().map(|mut r| {
                rewrite(&mut r, (ts, vs));
                r
            }));
            self.new_triangle_parents.extend(o.parents);
            self.vertices.extend(o.points);
            let vert = |x: u32| if x & LOCAL != 0 { vs + (x ^ LOCAL) } else { x };
            self.new_vertex_parents.extend(o.vertex_parents.into_iter().map(|p| p.map(vert)));
            let first = clock + (vs - v0);
            let tri = |x: u32| if x & LOCAL != 0 { ts + (x ^ LOCAL) } else { x };
            self.history.births.extend(
                o.vertex_tris.iter().enumerate().map(|(i, &t)| Birth { stamp: first + i as u32 + 1, tri: tri(t) }),
            );
            for (v, t) in o.moved {
                self.history.set_tri(v, tri(t));
            }
        }
    }
}

/// Rewrites the provisional indices of a record of the block whose new
/// triangles and vertices start at `(ts, vs)`.
#[inline]
fn rewrite(r: &mut Tri, (ts, vs): (u32, u32)) {
    r.v = r.v.map(|x| if x & LOCAL != 0 { vs + (x ^ LOCAL) } else { x });
    r.n = r.n.map(|x| if x != NONE && x & LOCAL != 0 { ts + (x ^ LOCAL) } else { x });
}

/// [`rewrite`] of every record holding a provisional index, each with its
/// owner's starts (`slot`: the plan's table), in `threads` contiguous
/// ranges at once.
fn rewrite_all(tris: &mut [Tri], slot: &[u32], starts: &[(u32, u32)], threads: usize) {
    let holds = |r: &Tri| r.v.iter().chain(&r.n).any(|&x| x != NONE && x & LOCAL != 0);
    let pass = |(tris, slot): (&mut [Tri], &[u32])| {
        for (r, &s) in tris.iter_mut().zip(slot) {
            if holds(r) {
                rewrite(r, starts[(s >> SLOT_BITS) as usize]);
            }
        }
    };
    let len = tris.len().div_ceil(threads.max(1)).max(1);
    let ranges: Vec<(&mut [Tri], &[u32])> = tris.chunks_mut(len).zip(slot.chunks(len)).collect();
    crate::threads::on_threads(ranges, "lepp-join", pass, pass);
}

impl Block<'_> {
    /// The block's number in its plan.
    #[inline]
    pub(crate) fn id(&self) -> usize {
        self.id
    }

    /// What the block made, for the join (the borrows of the mesh end).
    pub(crate) fn into_output(self) -> BlockOutput {
        self.out
    }

    /// New triangles and vertices made so far.
    #[inline]
    pub(crate) fn counts(&self) -> (usize, usize) {
        self.out.counts()
    }
}

impl Records for Block<'_> {
    #[inline]
    fn tri(&self, t: u32) -> &Tri {
        if t & LOCAL != 0 {
            &self.out.tris[(t ^ LOCAL) as usize]
        } else {
            debug_assert!(self.plan.owns(self.id, t), "block {} reads triangle {t}", self.id);
            &*self.records[self.plan.slot(t)]
        }
    }
    #[inline]
    fn tri_mut(&mut self, t: u32) -> &mut Tri {
        if t & LOCAL != 0 {
            &mut self.out.tris[(t ^ LOCAL) as usize]
        } else {
            debug_assert!(self.plan.owns(self.id, t), "block {} writes triangle {t}", self.id);
            &mut *self.records[self.plan.slot(t)]
        }
    }
    #[inline]
    fn next_triangle(&self) -> u32 {
        LOCAL | self.out.tris.len() as u32
    }
    #[inline]
    fn append(&mut self, tri: Tri, parent: u32) {
        self.out.tris.push(tri);
        self.out.parents.push(parent);
    }
    #[inline]
    fn relinked(&mut self, t: u32) {
        if t & LOCAL == 0 {
            self.out.relinked.push(t);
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
        if t & LOCAL != 0 {
            self.out.parents[(t ^ LOCAL) as usize]
        } else {
            t
        }
    }
    #[inline]
    fn bases(&self) -> (u32, u32) {
        self.bases
    }
}
