//! Conforming coarsening: Lepp-Bisection undone.
//!
//! Lepp-Bisection (thesis §3.2.2, Algorithm 3.3) inserts every new vertex at
//! the midpoint of a terminal edge and splits the terminal pair (or the single
//! boundary triangle) into four (two) children around it. Undoing that step is
//! exact: when a vertex created by refinement is surrounded by exactly the
//! children born with it, none of them refined further, merging them restores
//! the pair as it was (corners in their order, neighbours, markers,
//! constrained bits, regions), and the mesh stays conforming. The history the
//! merges need is recorded by the splits themselves (`mesh/history.rs`).
//!
//! The caller marks triangles ([`Mesh::mark_coarsen`],
//! [`Mesh::mark_coarsen_where`]); [`Mesh::coarsen`] removes every refined
//! vertex whose triangles are all marked and form its birth star, merging them
//! (the merged triangles count as marked), and repeats until nothing more can
//! be removed: a region refined k times goes back k levels in one call.
//!
//! - The coarsest mesh is the input of the first refinement, or the mesh the
//!   last Lepp-Delaunay call left (its flips cannot be undone): its vertices
//!   are never removed, and vertices inserted by quality refinement are not
//!   undone.
//! - The result depends only on the mesh and the set of marks. Removals are
//!   confluent (a removable vertex stays removable whatever else is removed:
//!   the link of a removable vertex holds only older vertices, so two
//!   removable vertices are never adjacent), and they are done in rounds, one
//!   round per level, so the statistics do not depend on the order either.
//! - Numbering: triangles and vertices below the new counts keep their
//!   indices; the survivors above them move, in index order, into the holes,
//!   in index order. So refining and then coarsening everything gives back the
//!   earlier arrays exactly, and a call costs what it removes, not the mesh.
//! - What a call leaves: the maps of [`Mesh::coarsen_maps`] (each vertex's
//!   previous index, each previous triangle's container), the parent records
//!   reset (every triangle and vertex its own parent, as after construction:
//!   the coarsened mesh is "the previous mesh" of the next refine), the
//!   pending refinement marks dropped (their triangles may be gone) and the
//!   coarsening marks consumed. A call its budget stops keeps the coarsening
//!   marks it did not use pending, as a stopped refine keeps its marks: the
//!   marked triangles still there (merged ones included), renumbered with
//!   the mesh, so the next call goes on where it stopped. A refine call
//!   drops pending coarsening marks and resets the maps to the identity.
//! - A vertex is kept when merging would lose something set since its birth:
//!   the two halves of its edge carry different markers or constrained bits,
//!   a new edge carries a marker, or two children on one side have different
//!   regions. Markers and regions survive any refine/coarsen sequence.

use crate::budget::{Budget, BudgetTracker, Progress, Stop};
use crate::error::MeshError;
use crate::mesh::{BirthStar, Mesh};

/// What one coarsen call did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CoarsenStats {
    /// Distinct triangles marked for coarsening at the start of the call.
    pub marked: usize,
    /// Refined vertices removed (each merged four triangles into two, or two
    /// into one on the boundary).
    pub vertices_removed: usize,
    /// Triangles before and after the call.
    pub triangles_before: usize,
    pub triangles_after: usize,
    /// Levels undone: rounds of the fixpoint that removed a vertex (0 when
    /// nothing was removed, also when the budget stopped the call first).
    pub levels: usize,
    /// Why the call ended: [`Stop::Finished`], or the time limit or the
    /// progress callback of the budget (the mesh is conforming either way;
    /// what was not removed stays, and so do the marks not used).
    pub stop: Stop,
}

impl CoarsenStats {
    /// The call ran to the end.
    pub fn is_complete(&self) -> bool {
        self.stop == Stop::Finished
    }
}

impl Mesh {
    /// Marks the listed triangles (0-based) for the next [`Mesh::coarsen`].
    /// Marks accumulate; duplicates are fine. If an index is out of range,
    /// nothing is marked.
    pub fn mark_coarsen(&mut self, triangles: &[u32]) -> Result<(), MeshError> {
        let n = self.num_triangles();
        if let Some(position) = triangles.iter().position(|&t| t as usize >= n) {
            return Err(MeshError::TriangleIndexOutOfRange {
                position,
                index: i64::from(triangles[position]),
                num_triangles: n,
            });
        }
        for &t in triangles {
            self.mark_coarsen_one(t);
        }
        Ok(())
    }

    /// Marks for coarsening every triangle for which `pick(index, corners)`
    /// is true, in index order.
    pub fn mark_coarsen_where(&mut self, mut pick: impl FnMut(u32, &[[f64; 2]; 3]) -> bool) {
        let _ = self.try_mark_coarsen_where(|t, p| Ok::<bool, ()>(pick(t, p)));
    }

    /// Like [`Mesh::mark_coarsen_where`], but `pick` may fail; then nothing
    /// is marked and its error is returned.
    pub fn try_mark_coarsen_where<E>(
        &mut self,
        mut pick: impl FnMut(u32, &[[f64; 2]; 3]) -> Result<bool, E>,
    ) -> Result<(), E> {
        let mut chosen = Vec::new();
        for t in 0..self.num_triangles() as u32 {
            if pick(t, &self.points(t))? {
                chosen.push(t);
            }
        }
        for t in chosen {
            self.mark_coarsen_one(t);
        }
        Ok(())
    }

    /// Marks every triangle for coarsening: the next call undoes every
    /// bisection it can, back to the coarsest mesh.
    pub fn mark_coarsen_all(&mut self) {
        for t in 0..self.num_triangles() as u32 {
            self.mark_coarsen_one(t);
        }
    }

    /// Removes every refined vertex whose triangles are all marked and are
    /// the children born with it, repeatedly (see the module documentation),
    /// and consumes the marks. Cost proportional to the marked and removed
    /// triangles.
    pub fn coarsen(&mut self) -> CoarsenStats {
        self.coarsen_within(&mut Budget::default())
    }

    /// [`Mesh::coarsen`] within a budget: the time limit and the progress
    /// callback (asked every `progress_interval` removals) can stop it
    /// between two merges; the size limits are met by any coarsening. A
    /// stopped call leaves a conforming mesh, renumbered as a finished one,
    /// and, as a stopped [`Mesh::refine_within`] does, keeps the marks it did
    /// not use pending ([`Mesh::coarsen_marked`]: the marked triangles still
    /// there, merged ones included, in their new numbering), so the next
    /// call goes on and the calls together remove what one call removes.
    pub fn coarsen_within(&mut self, budget: &mut Budget) -> CoarsenStats {
        let mut watch = BudgetTracker::new(budget);
        if self.history_is_stale() {
            self.reset_history();
        }
        self.clear_marks();
        let marks = self.take_coarsen_marks();
        let mut stats =
            CoarsenStats { marked: marks.len(), triangles_before: self.num_triangles(), ..CoarsenStats::default() };
        let base = self.coarse_vertices();
        let mut candidates: Vec<(u32, u32)> = Vec::new();
        for &t in &marks {
            candidates.extend(self.triangle(t).into_iter().filter(|&v| v >= base).map(|v| (v, t)));
        }
        let (mut dead_tris, mut dead_verts, mut merged_into) = (Vec::new(), Vec::new(), Vec::new());
        let mut stars: Vec<BirthStar> = Vec::new();
        'rounds: while !candidates.is_empty() {
            candidates.sort_unstable();
            candidates.dedup_by_key(|c| c.0);
            stars.clear();
            stars.extend(
                candidates
                    .iter()
                    .filter_map(|&(m, t)| self.birth_star(m, t))
                    .filter(|s| s.triangles().all(|x| self.is_coarsen_flagged(x))),
            );
            candidates.clear();
            if stars.is_empty() {
                break;
            }
            // A level is a round that removed a vertex: counted at its first
            // merge, so a call stopped before it does not count the round.
            let removed_before = dead_verts.len();
            for s in &stars {
                let progress = || Progress {
                    targets: marks.len(),
                    processed: dead_verts.len(),
                    vertices: self.num_vertices() - dead_verts.len(),
                    triangles: self.num_triangles() - dead_tris.len(),
                    ..Progress::default()
                };
                if let Err(stop) = watch.tick(progress) {
                    stats.stop = stop;
                    break 'rounds;
                }
                let merge = self.merge_star(s);
                if dead_verts.len() == removed_before {
                    stats.levels += 1;
                }
                dead_verts.push(s.m);
                for (kept, gone) in merge.restored.iter().zip(&merge.removed) {
                    if let (Some(k), Some(g)) = (*kept, *gone) {
                        dead_tris.push(g);
                        merged_into.push((g, k));
                    }
                }
                let [c, a, b, d] = merge.corners;
                let (u, v) = (merge.restored[0], merge.restored[1]);
                for (x, t) in [(c, u), (a, u), (b, u), (d, v)] {
                    if let Some(t) = t.filter(|_| x >= base && x != crate::mesh::NONE) {
                        candidates.push((x, t));
                    }
                }
            }
        }
        // A finished call consumes its marks. A stopped one keeps those it
        // did not use pending, as a stopped refine keeps its marks: the
        // surviving marked triangles (merged ones included: they count as
        // marked), still flagged, renumbered below by the compaction.
        let mut pending = Vec::new();
        for &t in &marks {
            if stats.is_complete() {
                self.set_coarsen_flag(t, false);
            } else if self.is_coarsen_flagged(t) {
                pending.push(t);
            }
        }
        stats.vertices_removed = dead_verts.len();
        self.compact(&mut dead_tris, &mut dead_verts, &merged_into);
        let maps = self.coarsen_maps();
        let pending = pending.into_iter().map(|t| maps.triangle_target(t)).collect();
        self.restore_coarsen_marks(pending);
        stats.triangles_after = self.num_triangles();
        stats
    }

    /// The index in the mesh before the last coarsen call of vertex `v`
    /// (`v` itself before any coarsening or after a refinement).
    #[inline]
    pub fn vertex_origin(&self, v: u32) -> u32 {
        self.coarsen_maps().vertex_origin(v)
    }

    /// The triangle that contains triangle `t` of the mesh before the last
    /// coarsen call (`t` itself before any coarsening or after a refinement).
    #[inline]
    pub fn triangle_target(&self, t: u32) -> u32 {
        self.coarsen_maps().triangle_target(t)
    }

    /// A P1 field of the mesh before the last coarsen call (one value per
    /// vertex) restricted to the mesh after it, by injection: every vertex
    /// of the coarser mesh was a vertex of the finer one.
    pub fn restrict_p1(&self, field: &[f64]) -> Result<Vec<f64>, MeshError> {
        let maps = self.coarsen_maps();
        if field.len() != maps.previous_num_vertices() {
            return Err(MeshError::WrongLength {
                what: "P1 field (one value per vertex of the mesh before the coarsen call)",
                expected: maps.previous_num_vertices(),
                got: field.len(),
            });
        }
        Ok((0..self.num_vertices() as u32).map(|v| field[maps.vertex_origin(v) as usize]).collect())
    }
}

#[cfg(test)]
mod tests {
    use crate::Mesh;

    fn square() -> Mesh {
        let v = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        Mesh::from_triangles(v, &[[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn one_split_undone() {
        let mut m = square();
        let before = m.clone();
        m.mark(&[0]).unwrap();
        m.refine();
        assert_eq!(m.num_triangles(), 4);
        m.mark_coarsen_all();
        let s = m.coarsen();
        m.verify().unwrap();
        assert_eq!((s.vertices_removed, s.levels, s.triangles_after), (1, 1, 2));
        assert_eq!(m.vertices(), before.vertices());
        for t in 0..2 {
            assert_eq!(m.triangle(t), before.triangle(t));
            assert_eq!(m.neighbors(t), before.neighbors(t));
        }
    }

    #[test]
    fn partial_marks_keep_the_vertex() {
        let mut m = square();
        m.mark(&[0]).unwrap();
        m.refine();
        m.mark_coarsen(&[0, 1, 2]).unwrap();
        assert_eq!(m.coarsen().vertices_removed, 0);
        m.verify().unwrap();
        assert!(m.mark_coarsen(&[9]).is_err());
        assert_eq!(m.num_coarsen_marked(), 0);
    }

    #[test]
    fn input_vertices_stay() {
        let mut m = square();
        m.mark_coarsen_all();
        assert_eq!(m.coarsen().vertices_removed, 0);
        assert_eq!(m.num_triangles(), 2);
    }
}
