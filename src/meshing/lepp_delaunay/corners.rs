//! Input corners: where constrained edges meet at angles too small to
//! refine (thesis §5.6.3), and the guard that leaves their triangles alone.

use crate::geometry::EDGE_CORNERS;
use crate::mesh::{Mesh, NONE};
use std::collections::HashMap;

/// Input corners: where constrained edges meet at small angles.
pub(super) struct Corners {
    /// Vertices present at the start.
    n0: u32,
    /// Per vertex present at the start: smallest angle between consecutive
    /// constrained edges around it (radians; π when none).
    pub(super) angle: Vec<f64>,
    /// Corners below this (radians) get the small-corner rule.
    small: f64,
    /// Per vertex inserted since: the original constrained edge it lies on.
    pub(super) on_edge: Vec<[u32; 2]>,
    /// Input vertex -> small-corner apexes it is joined to by an original constrained edge.
    apex_of: HashMap<u32, Vec<u32>>,
}

impl Corners {
    pub(super) fn new(mesh: &Mesh, theta: f64) -> Corners {
        let n0 = mesh.num_vertices() as u32;
        let mut angle = vec![std::f64::consts::PI; n0 as usize];
        for t in 0..mesh.num_triangles() as u32 {
            for k in 0..3 {
                // A sector starts where the edge (v, next corner) is constrained.
                if mesh.is_constrained(t, (k + 2) % 3) {
                    let v = mesh.triangle(t)[k] as usize;
                    angle[v] = angle[v].min(sector_angle(mesh, t, k));
                }
            }
        }
        let mut c = Corners { n0, angle, small: theta, on_edge: Vec::new(), apex_of: HashMap::new() };
        for t in 0..mesh.num_triangles() as u32 {
            for i in 0..3 {
                let n = mesh.neighbor(t, i);
                if !mesh.is_constrained(t, i) || (n != NONE && n < t) {
                    continue;
                }
                let v = mesh.triangle(t);
                let (a, b) = (v[EDGE_CORNERS[i][0]], v[EDGE_CORNERS[i][1]]);
                for (x, y) in [(a, b), (b, a)] {
                    if c.is_small(x) {
                        c.apex_of.entry(y).or_default().push(x);
                    }
                }
            }
        }
        c
    }

    fn is_small(&self, v: u32) -> bool {
        v < self.n0 && self.angle[v as usize] < self.small
    }

    /// Number of sectors between constrained edges narrower than `bound`.
    pub(super) fn count_below(&self, mesh: &Mesh, bound: f64) -> usize {
        let mut n = 0;
        for t in 0..mesh.num_triangles() as u32 {
            for k in 0..3 {
                if mesh.is_constrained(t, (k + 2) % 3) && sector_angle(mesh, t, k) < bound {
                    n += 1;
                }
            }
        }
        n
    }

    /// The endpoints of the original constrained edge containing edge `ends`.
    pub(super) fn original_edge(&self, ends: [u32; 2]) -> [u32; 2] {
        for &x in &ends {
            if x >= self.n0 {
                return self.on_edge[(x - self.n0) as usize];
            }
        }
        ends
    }

    /// Whether vertex `p` lies on a constrained edge from apex `z` (or is `z`).
    fn attached(&self, p: u32, z: u32) -> bool {
        p == z
            || if p >= self.n0 {
                self.on_edge[(p - self.n0) as usize].contains(&z)
            } else {
                self.apex_of.get(&p).is_some_and(|a| a.contains(&z))
            }
    }

    /// An angle-only target that refinement cannot or must not improve: its
    /// small angle is an input corner (both edges there constrained), or its
    /// shortest (unconstrained) edge joins two segments that meet at a small
    /// input angle.
    pub(super) fn hopeless(&self, mesh: &Mesh, t: u32, [l, mid, short]: [usize; 3]) -> bool {
        if mesh.is_constrained(t, l) && mesh.is_constrained(t, mid) {
            return true;
        }
        if mesh.is_constrained(t, short) {
            return false;
        }
        let v = mesh.triangle(t);
        let (p, q) = (v[EDGE_CORNERS[short][0]], v[EDGE_CORNERS[short][1]]);
        let apexes: Vec<u32> = if p >= self.n0 {
            self.on_edge[(p - self.n0) as usize].to_vec()
        } else {
            self.apex_of.get(&p).cloned().unwrap_or_default()
        };
        apexes.into_iter().any(|z| z != NONE && self.is_small(z) && z != q && self.attached(q, z))
    }
}

/// The angle at corner `k` of `t` swept counter-clockwise from the
/// constrained edge (v, next corner) to the next constrained edge.
fn sector_angle(mesh: &Mesh, t: u32, k: usize) -> f64 {
    let v = mesh.triangle(t)[k];
    let (mut t, mut k) = (t, k);
    let mut total = 0.0;
    for _ in 0..mesh.num_triangles() {
        total += crate::geometry::angles(&mesh.points(t))[k];
        let out = (k + 1) % 3;
        let n = mesh.neighbor(t, out);
        if mesh.is_constrained(t, out) || n == NONE {
            break;
        }
        t = n;
        k = mesh.triangle(t).iter().position(|&x| x == v).unwrap_or(0);
    }
    total
}
