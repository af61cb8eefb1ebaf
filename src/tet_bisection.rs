//! Lepp-Bisection of tetrahedra (thesis §6.2; Rivara and Levin's 3-D
//! longest-edge algorithm): a target is refined by bisecting terminal
//! edges, each the longest edge of every tetrahedron around it, until the
//! target itself is bisected.
//!
//! From the target a path follows longest edges: at a tetrahedron `u` with
//! longest edge `e`, if some tetrahedron around `e` has a longer longest
//! edge, the path moves there; otherwise `e` is terminal and every
//! tetrahedron around it is bisected by its midpoint, which keeps the mesh
//! conforming. Lengths strictly grow along a path, so it ends. Each
//! bisection made is forced (no conforming longest-edge refinement that
//! bisects the target can do without it), so the mesh after a call is the
//! unique smallest conforming longest-edge refinement in which every marked
//! tetrahedron is bisected once: independent of the order of the marks and
//! of the numbering, given lepp's total order on edges (coordinates break
//! ties, never indices). Marks are processed in index order, so the arrays
//! are the same for any order the caller gave them in.

use crate::budget::{Budget, BudgetTracker, Progress, Stop};
use crate::tetmesh::{EdgeStar, TetMesh};

/// What one refine call of a [`TetMesh`] did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TetRefineStats {
    /// Distinct marked tetrahedra at the start of the call.
    pub targets: usize,
    /// Targets still unbisected when their turn came (the others were
    /// bisected on an earlier target's path, and count as refined).
    pub processed: usize,
    /// Tetrahedra bisected; equals the number of new tetrahedra.
    pub bisections: usize,
    /// Vertices inserted (one per terminal edge).
    pub new_vertices: usize,
    /// The longest propagating path seen (tetrahedra on it, the target
    /// included).
    pub max_path_length: usize,
    /// Why the call ended: [`Stop::Finished`], a limit of the budget, the
    /// 2^31 - 1 index limit, or an edge too short to split in floating point.
    pub stop: Stop,
}

impl TetRefineStats {
    /// The call ran to the end. When not, the mesh is conforming all the
    /// same and the marks not reached stay pending.
    pub fn is_complete(&self) -> bool {
        self.stop == Stop::Finished
    }
}

/// Scratch state of one refine call.
#[derive(Default)]
struct Walk {
    /// The path: tetrahedra and their corners when reached (a changed
    /// record is a bisected one).
    path: Vec<(u32, [u32; 4])>,
    star: EdgeStar,
    targets: usize,
    processed: usize,
    max_path: usize,
}

impl TetMesh {
    /// Refines every marked tetrahedron by Lepp-Bisection and consumes the
    /// marks. Cost is proportional to the marked and new tetrahedra.
    /// Parents ([`TetMesh::tetrahedron_parent`],
    /// [`TetMesh::vertex_parents`]) are relative to the mesh before this
    /// call. A call with no marks changes nothing but the parents.
    pub fn refine(&mut self) -> TetRefineStats {
        self.refine_within(&mut Budget::default())
    }

    /// [`TetMesh::refine`] within a budget (`max_triangles` bounds the
    /// tetrahedra). When a limit stops it, the mesh is conforming (it stops
    /// between two terminal edges), the marks not yet refined stay pending,
    /// and `stop` says which limit it was.
    pub fn refine_within(&mut self, budget: &mut Budget) -> TetRefineStats {
        let marks = self.take_sorted_marks();
        let mut watch = BudgetTracker::new(budget);
        self.start_refinement();
        let mut walk = Walk { targets: marks.len(), ..Walk::default() };
        let mut stats = TetRefineStats { targets: marks.len(), ..TetRefineStats::default() };
        for (k, &t) in marks.iter().enumerate() {
            if !self.is_marked(t) {
                continue; // bisected on an earlier path
            }
            walk.processed += 1;
            if let Err(stop) = self.refine_target(t, &mut walk, &mut watch) {
                stats.stop = stop;
                let left = marks[k..].iter().copied().filter(|&u| self.is_marked(u)).collect();
                self.restore_marks(left);
                walk.processed -= 1;
                break;
            }
        }
        stats.processed = walk.processed;
        stats.bisections = self.num_tetrahedra() - self.previous_num_tetrahedra();
        stats.new_vertices = self.num_vertices() - self.previous_num_vertices();
        stats.max_path_length = walk.max_path;
        stats
    }

    /// Bisects terminal edges on the paths from `t` until `t` is bisected.
    /// The path is kept: after a bisection the walk resumes from the last
    /// tetrahedron on it that is unchanged (all below it are too, so the
    /// path from `t` to it is still a longest-edge path).
    fn refine_target(&mut self, t: u32, walk: &mut Walk, watch: &mut BudgetTracker) -> Result<(), Stop> {
        walk.path.clear();
        walk.path.push((t, self.tetrahedron(t)));
        walk.max_path = walk.max_path.max(1);
        while self.is_marked(t) {
            while let Some(&(u, v)) = walk.path.last() {
                if self.tetrahedron(u) == v {
                    break;
                }
                walk.path.pop();
            }
            let Some(&(u, _)) = walk.path.last() else { break };
            let e = self.longest_edge_vertices(u);
            self.edge_star(u, e, &mut walk.star);
            match walk.star.tets.iter().copied().find(|&s| !same_edge(self.longest_edge_vertices(s), e)) {
                Some(s) => {
                    walk.path.push((s, self.tetrahedron(s)));
                    walk.max_path = walk.max_path.max(walk.path.len());
                }
                None => self.bisect_terminal(e, walk, watch)?,
            }
        }
        Ok(())
    }

    /// Bisects the tetrahedra around the terminal edge `e` (the star in
    /// `walk`), if the budget has room.
    fn bisect_terminal(&mut self, e: [u32; 2], walk: &mut Walk, watch: &mut BudgetTracker) -> Result<(), Stop> {
        watch.room(self.counts(), walk.star.tets.len(), 1)?;
        let (targets, processed) = (walk.targets, walk.processed);
        let (tets, vertices) = self.counts();
        watch.tick(|| Progress {
            targets,
            processed: processed.saturating_sub(1),
            vertices,
            triangles: tets,
            ..Progress::default()
        })?;
        if !self.split_edge(e, &walk.star) {
            return Err(Stop::Precision);
        }
        Ok(())
    }

    /// The propagating path from `t` (Lepp(t) in 3-D): tetrahedra whose
    /// longest edges grow, up to one whose longest edge is terminal
    /// (included). For tests and teaching; refinement walks it itself.
    pub fn lepp(&self, t: u32) -> Vec<u32> {
        let mut path = vec![t];
        let mut star = EdgeStar::default();
        loop {
            let u = path[path.len() - 1];
            let e = self.longest_edge_vertices(u);
            self.edge_star(u, e, &mut star);
            match star.tets.iter().copied().find(|&s| !same_edge(self.longest_edge_vertices(s), e)) {
                Some(s) => path.push(s),
                None => return path,
            }
        }
    }

    /// Whether the longest edge of `t` is terminal: the longest edge of
    /// every tetrahedron around it.
    pub fn is_terminal(&self, t: u32) -> bool {
        self.lepp(t).len() == 1
    }
}

#[inline]
fn same_edge(x: [u32; 2], e: [u32; 2]) -> bool {
    (x[0] == e[0] && x[1] == e[1]) || (x[0] == e[1] && x[1] == e[0])
}

impl TetMesh {
    /// The smallest dihedral angle of the mesh, in degrees (NaN when it is
    /// empty): the statistic refine calls report before and after.
    pub fn min_dihedral_angle(&self) -> f64 {
        (0..self.num_tetrahedra() as u32)
            .map(|t| crate::tet_quality::min_dihedral_angle(&self.points(t)))
            .fold(f64::NAN, f64::min)
    }
}
