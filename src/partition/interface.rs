//! One part's side of a partitioned refinement: the global ids of its
//! vertices, the edges it shares with neighbour parts, and a step of rounds
//! (refine the pending work, report the interface splits, accept the
//! neighbours' splits as new work).

use super::{midpoint_id, PartitionError};
use crate::bisection::RefineScratch;
use crate::budget::{Budget, BudgetTracker};
use crate::geometry::EDGE_CORNERS;
use crate::mesh::{Mesh, NONE};
use std::collections::{HashMap, HashSet};

/// An edge of a part (its two vertices, local indices) shared with the part
/// of rank `rank`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SharedEdge {
    pub vertices: [u32; 2],
    pub rank: u32,
}

/// A split of a shared edge to tell the neighbour `rank` of: the edge by the
/// global ids of its endpoints, the smaller first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct InterfaceSplit {
    pub rank: u32,
    pub edge: [u64; 2],
}

/// What one part did in one step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PartStats {
    /// Rounds run (calls of [`Interface::refine_round`]).
    pub rounds: usize,
    /// Interface splits reported to neighbours.
    pub splits_sent: usize,
    /// Splits accepted from neighbours that were new work here (an edge
    /// both sides split on their own is not counted on either).
    pub splits_received: usize,
    /// Triangles bisected (the new triangles of the step).
    pub bisections: usize,
    /// Vertices inserted.
    pub new_vertices: usize,
}

/// A part's interface: its rank, a global id per vertex, and its shared
/// edges. It goes with one mesh (the part), which only its step methods may
/// refine; refining or coarsening the mesh alone makes the interface stale
/// ([`PartitionError::MeshChanged`]).
#[derive(Clone, Debug)]
pub struct Interface {
    rank: u32,
    /// Per vertex of the part.
    global: Vec<u64>,
    /// Global id to local vertex, for the vertices of shared edges.
    local: HashMap<u64, u32>,
    /// Per vertex: it is an end of a shared edge (a look-up before the
    /// hash maps, which most vertices of a refinement skip).
    on_interface: Vec<bool>,
    /// Shared edges by their sorted local vertices.
    shared: HashMap<[u32; 2], Shared>,
    step: Option<Step>,
}

#[derive(Clone, Copy, Debug)]
struct Shared {
    rank: u32,
    /// The triangle that has this edge on its boundary.
    holder: u32,
}

/// The state of an open step.
#[derive(Clone, Debug, Default)]
struct Step {
    /// Marks not yet refined (the first round takes them).
    marks: Vec<u32>,
    /// Shared edges a neighbour split, with its rank: to split here, in the
    /// order they came (an edge may end at the midpoint of an earlier one).
    work: Vec<(u32, [u64; 2])>,
    /// The midpoints' ids of the edges in `work`.
    coming: HashSet<u64>,
    /// Edges neighbours reported, by sorted global ids: splitting them here
    /// is not reported back.
    requested: HashSet<[u64; 2]>,
    /// The last round's splits to report, sorted.
    outgoing: Vec<InterfaceSplit>,
    /// Vertices and triangles the interface has taken account of.
    seen: (usize, usize),
    stats: PartStats,
}

fn sorted(a: u32, b: u32) -> [u32; 2] {
    [a.min(b), a.max(b)]
}

impl Interface {
    /// The interface of `mesh` as part `rank`: `global_ids` (one per
    /// vertex, distinct) and the `shared` edges (each a boundary edge of
    /// `mesh`, listed once, with a rank other than `rank`).
    pub fn new(
        mesh: &Mesh,
        rank: u32,
        global_ids: Vec<u64>,
        shared: &[SharedEdge],
    ) -> Result<Interface, PartitionError> {
        let nv = mesh.num_vertices();
        if global_ids.len() != nv {
            return Err(PartitionError::IdCount { ids: global_ids.len(), vertices: nv });
        }
        check_distinct(&global_ids)?;
        let boundary = boundary_holders(mesh);
        let mut edges: HashMap<[u32; 2], (usize, Shared)> = HashMap::with_capacity(shared.len());
        for (position, s) in shared.iter().enumerate() {
            if let Some(&vertex) = s.vertices.iter().find(|&&v| v as usize >= nv) {
                return Err(PartitionError::VertexOutOfRange { position, vertex, num_vertices: nv });
            }
            if s.rank == rank {
                return Err(PartitionError::OwnRank { position, rank });
            }
            let key = sorted(s.vertices[0], s.vertices[1]);
            let Some(&holder) = boundary.get(&key) else {
                return Err(PartitionError::NotBoundaryEdge { position, edge: s.vertices });
            };
            if let Some((first, _)) = edges.insert(key, (position, Shared { rank: s.rank, holder })) {
                return Err(PartitionError::EdgeListedTwice { positions: [first, position], edge: s.vertices });
            }
        }
        let shared: HashMap<[u32; 2], Shared> = edges.into_iter().map(|(k, (_, s))| (k, s)).collect();
        let local = shared.keys().flatten().map(|&v| (global_ids[v as usize], v)).collect();
        let mut on_interface = vec![false; nv];
        for &v in shared.keys().flatten() {
            on_interface[v as usize] = true;
        }
        Ok(Interface { rank, global: global_ids, local, on_interface, shared, step: None })
    }

    /// This part's rank.
    pub fn rank(&self) -> u32 {
        self.rank
    }

    /// The global id of each vertex.
    pub fn global_ids(&self) -> &[u64] {
        &self.global
    }

    /// The shared edges as they are now, sorted by rank, then by the global
    /// ids of their endpoints (smaller first; each edge's vertices in that
    /// order too).
    pub fn shared_edges(&self) -> Vec<SharedEdge> {
        let mut edges: Vec<(u32, [u64; 2], SharedEdge)> = self
            .shared
            .iter()
            .map(|(&[a, b], s)| {
                let (ga, gb) = (self.global[a as usize], self.global[b as usize]);
                let vertices = if ga < gb { [a, b] } else { [b, a] };
                (s.rank, [ga.min(gb), ga.max(gb)], SharedEdge { vertices, rank: s.rank })
            })
            .collect();
        edges.sort_unstable_by_key(|e| (e.0, e.1));
        edges.into_iter().map(|e| e.2).collect()
    }

    /// The number of shared edges (without listing them).
    pub fn num_shared_edges(&self) -> usize {
        self.shared.len()
    }

    /// The ranks this part shares edges with, ascending.
    pub fn neighbor_ranks(&self) -> Vec<u32> {
        let mut ranks: Vec<u32> = self.shared.values().map(|s| s.rank).collect();
        ranks.sort_unstable();
        ranks.dedup();
        ranks
    }

    /// Opens a refinement step: the pending marks of `mesh` are its work,
    /// and the parents and vertex parents of `mesh` will be relative to the
    /// mesh as it is now. An unfinished step is abandoned first
    /// ([`Interface::abandon`]).
    pub fn begin(&mut self, mesh: &mut Mesh) -> Result<(), PartitionError> {
        self.check_mesh(mesh)?;
        self.abandon(mesh);
        mesh.start_refinement();
        let marks = mesh.take_sorted_marks();
        let seen = (mesh.num_vertices(), mesh.num_triangles());
        self.step = Some(Step { marks, seen, ..Step::default() });
        Ok(())
    }

    /// Refines the step's pending work: Lepp-Bisection of the marks (the
    /// first round), then each edge a neighbour split, by bisecting the
    /// triangle behind it along its Lepp until that edge is split too.
    /// Interface edges are boundary here, so a Lepp that reaches one splits
    /// it on this side. Returns how many splits there are to report
    /// ([`Interface::outgoing`]).
    pub fn refine_round(&mut self, mesh: &mut Mesh) -> Result<usize, PartitionError> {
        self.check_step(mesh)?;
        let step = self.step.as_mut().ok_or(PartitionError::NoStep)?;
        step.stats.rounds += 1;
        step.outgoing.clear();
        let marks = std::mem::take(&mut step.marks);
        let work = std::mem::take(&mut step.work);
        let mut budget = Budget::default();
        let mut watch = BudgetTracker::new(&mut budget);
        let mut run = RefineScratch::default();
        mesh.reserve_for(marks.len() + work.len(), &watch);
        for &t in &marks {
            if mesh.is_marked(t) {
                mesh.refine_target(t, &mut run, &mut watch).map_err(PartitionError::Stopped)?;
            }
        }
        self.absorb(mesh)?;
        for (position, (from, ids)) in work.into_iter().enumerate() {
            let edge = self.resolve(from, ids).ok_or(PartitionError::NotShared { from, position, edge: ids })?;
            while let Some(t) = edge.and_then(|e| self.shared.get(&e)).map(|s| s.holder) {
                mesh.refine_target(t, &mut run, &mut watch).map_err(PartitionError::Stopped)?;
                self.absorb(mesh)?;
            }
        }
        let step = self.step.as_mut().ok_or(PartitionError::NoStep)?;
        step.coming.clear();
        // By rank, each rank's in the order made (a half after its edge).
        step.outgoing.sort_by_key(|s| s.rank);
        step.stats.splits_sent += step.outgoing.len();
        Ok(step.outgoing.len())
    }

    /// A reported edge here: `Some(Some(edge))` to split, `Some(None)` split
    /// already, `None` when it is not an edge shared with `from`: an end is
    /// not an interface vertex here (yet: `accept` allows the midpoint of an
    /// earlier item; in a round it must exist by then), or the edge is
    /// another rank's or no edge.
    fn resolve(&self, from: u32, ids: [u64; 2]) -> Option<Option<[u32; 2]>> {
        let (a, b) = (*self.local.get(&ids[0])?, *self.local.get(&ids[1])?);
        match self.shared.get(&sorted(a, b)) {
            Some(s) if s.rank == from => Some(Some(sorted(a, b))),
            None if self.local.contains_key(&midpoint_id(ids[0], ids[1])) => Some(None),
            _ => None,
        }
    }

    /// The last round's splits of shared edges, by rank, each rank's in the
    /// order they were made (a split of a half after the split of its edge).
    pub fn outgoing(&self) -> &[InterfaceSplit] {
        self.step.as_ref().map_or(&[], |s| &s.outgoing)
    }

    /// Accepts the splits the neighbour `from` reports (edges by global ids,
    /// in either order, in the order it made them): each edge still whole
    /// here becomes work for the next round. An edge may end at the
    /// midpoint of an edge before it (the neighbour split a half again).
    /// All are checked first: an edge not shared with `from` is an error and
    /// nothing is accepted. Returns the number of new work items.
    pub fn accept(&mut self, mesh: &Mesh, from: u32, edges: &[[u64; 2]]) -> Result<usize, PartitionError> {
        self.check_step(mesh)?;
        let step = self.step.as_ref().ok_or(PartitionError::NoStep)?;
        let mut coming: HashSet<u64> = HashSet::new();
        let mut found = Vec::with_capacity(edges.len());
        for (position, &[x, y]) in edges.iter().enumerate() {
            let ids = [x.min(y), x.max(y)];
            let known = |id: &u64| self.local.contains_key(id);
            let new_work = match self.resolve(from, ids) {
                // Whole here, or split already (both sides split it on their own).
                Some(edge) => edge.is_some(),
                // An end not made yet: the midpoint of an edge still to split.
                None if !ids.iter().all(known)
                    && ids.iter().all(|id| known(id) || coming.contains(id) || step.coming.contains(id)) =>
                {
                    true
                }
                None => return Err(PartitionError::NotShared { from, position, edge: ids }),
            };
            if new_work {
                coming.insert(midpoint_id(ids[0], ids[1]));
            }
            found.push((ids, new_work));
        }
        let step = self.step.as_mut().ok_or(PartitionError::NoStep)?;
        let mut new_work = 0;
        for (ids, work) in found {
            // `insert` is true once per edge and step: a repeat is no new work.
            if step.requested.insert(ids) && work {
                step.work.push((from, ids));
                step.coming.insert(midpoint_id(ids[0], ids[1]));
                new_work += 1;
            }
        }
        step.stats.splits_received += new_work;
        Ok(new_work)
    }

    /// Whether the step has work for another round.
    pub fn has_work(&self) -> bool {
        self.step.as_ref().is_some_and(|s| !s.marks.is_empty() || !s.work.is_empty())
    }

    /// Drops an open step: its marks not yet refined are pending marks of
    /// `mesh` again; the splits it made stay (the part is conforming) but
    /// its neighbours may still expect the rest of the step. Nothing to do
    /// without an open step.
    pub fn abandon(&mut self, mesh: &mut Mesh) {
        if let Some(step) = self.step.take() {
            let left: Vec<u32> = step.marks.into_iter().filter(|&t| mesh.is_marked(t)).collect();
            if !left.is_empty() {
                mesh.restore_marks_merged(left);
            }
        }
    }

    /// Closes the step; fails if work is pending.
    pub fn end(&mut self, mesh: &mut Mesh) -> Result<PartStats, PartitionError> {
        self.check_step(mesh)?;
        let step = self.step.as_ref().ok_or(PartitionError::NoStep)?;
        if self.has_work() {
            return Err(PartitionError::WorkPending { marks: step.marks.len(), edges: step.work.len() });
        }
        let mut stats = step.stats;
        stats.bisections = mesh.num_triangles() - mesh.previous_num_triangles();
        stats.new_vertices = mesh.num_vertices() - mesh.previous_num_vertices();
        mesh.reset_coarsen_maps();
        self.step = None;
        Ok(stats)
    }

    /// Checks the interface against its mesh: one id per vertex, all
    /// distinct, every shared edge a boundary edge of the triangle recorded
    /// for it. O(n).
    pub fn verify(&self, mesh: &Mesh) -> Result<(), PartitionError> {
        self.check_mesh(mesh)?;
        check_distinct(&self.global)?;
        let boundary = boundary_holders(mesh);
        for (position, (edge, s)) in self.shared.iter().enumerate() {
            if boundary.get(edge) != Some(&s.holder) {
                return Err(PartitionError::NotBoundaryEdge { position, edge: *edge });
            }
        }
        Ok(())
    }

    /// Takes account of the vertices and triangles made since the last
    /// call: ids for the new vertices, shared edges split (reported unless a
    /// neighbour asked for them), and the triangles that now hold shared
    /// edges. A shared edge's holder is either the triangle that held it
    /// (a bisected triangle keeps its index for one child) or a new one.
    fn absorb(&mut self, mesh: &Mesh) -> Result<(), PartitionError> {
        let Some(step) = self.step.as_mut() else { return Err(PartitionError::NoStep) };
        let (v0, t0) = step.seen;
        for m in v0 as u32..mesh.num_vertices() as u32 {
            let [a, b] = mesh.vertex_parents(m);
            let ids = [self.global[a as usize], self.global[b as usize]];
            let id = midpoint_id(ids[0], ids[1]);
            self.global.push(id);
            let on = self.on_interface[a as usize] && self.on_interface[b as usize];
            self.on_interface.push(on);
            let Some(s) = on.then(|| self.shared.remove(&[a, b])).flatten() else { continue };
            if let Some(other) = self.local.insert(id, m) {
                return Err(PartitionError::IdCollision { id, vertices: [other, m] });
            }
            self.shared.insert(sorted(a, m), s);
            self.shared.insert(sorted(m, b), s);
            let edge = [ids[0].min(ids[1]), ids[0].max(ids[1])];
            if !step.requested.contains(&edge) {
                step.outgoing.push(InterfaceSplit { rank: s.rank, edge });
            }
        }
        for t in t0 as u32..mesh.num_triangles() as u32 {
            let (v, n) = (mesh.triangle(t), mesh.neighbors(t));
            for (i, c) in EDGE_CORNERS.iter().enumerate() {
                let (a, b) = (v[c[0]], v[c[1]]);
                if n[i] == NONE && self.on_interface[a as usize] && self.on_interface[b as usize] {
                    if let Some(s) = self.shared.get_mut(&sorted(a, b)) {
                        s.holder = t;
                    }
                }
            }
        }
        step.seen = (mesh.num_vertices(), mesh.num_triangles());
        Ok(())
    }

    fn check_mesh(&self, mesh: &Mesh) -> Result<(), PartitionError> {
        if mesh.num_vertices() != self.global.len() {
            return Err(PartitionError::MeshChanged { vertices: mesh.num_vertices(), ids: self.global.len() });
        }
        Ok(())
    }

    /// An open step, and the mesh as the step left it.
    fn check_step(&self, mesh: &Mesh) -> Result<(), PartitionError> {
        let step = self.step.as_ref().ok_or(PartitionError::NoStep)?;
        if (mesh.num_vertices(), mesh.num_triangles()) != step.seen {
            return Err(PartitionError::MeshChanged { vertices: mesh.num_vertices(), ids: self.global.len() });
        }
        Ok(())
    }
}

/// Every boundary edge (sorted vertices) with its triangle.
fn boundary_holders(mesh: &Mesh) -> HashMap<[u32; 2], u32> {
    let mut edges = HashMap::new();
    for t in 0..mesh.num_triangles() as u32 {
        let (v, n) = (mesh.triangle(t), mesh.neighbors(t));
        for (i, c) in EDGE_CORNERS.iter().enumerate() {
            if n[i] == NONE {
                edges.insert(sorted(v[c[0]], v[c[1]]), t);
            }
        }
    }
    edges
}

fn check_distinct(ids: &[u64]) -> Result<(), PartitionError> {
    let mut order: Vec<u32> = (0..ids.len() as u32).collect();
    order.sort_unstable_by_key(|&v| (ids[v as usize], v));
    match order.windows(2).find(|w| ids[w[0] as usize] == ids[w[1] as usize]) {
        Some(w) => Err(PartitionError::RepeatedId { id: ids[w[0] as usize], vertices: [w[0], w[1]] }),
        None => Ok(()),
    }
}
