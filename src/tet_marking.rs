//! Choosing the tetrahedra the next refine call bisects. Marks accumulate
//! (duplicates are fine) until [`TetMesh::refine`] consumes them or
//! [`TetMesh::clear_marks`] drops them. A mark call that fails marks
//! nothing.

use crate::error::{check_parameter, MeshError};
use crate::predicates::orient3d;
use crate::tetmesh::{TetMesh, FACE_CORNERS};

impl TetMesh {
    /// Marks the listed tetrahedra (0-based).
    pub fn mark(&mut self, tetrahedra: &[u32]) -> Result<(), MeshError> {
        self.mark_numbered(tetrahedra.len(), 0, |k| i64::from(tetrahedra[k]))
    }

    /// Marks `n` tetrahedra, the k-th numbered `raw(k)` from `base` (as
    /// the C ABI takes them); errors report it as given.
    pub fn mark_numbered(&mut self, n: usize, base: i64, raw: impl Fn(usize) -> i64) -> Result<(), MeshError> {
        let count = self.num_tetrahedra() as i64;
        if let Some(position) = (0..n).find(|&k| !(0..count).contains(&(raw(k) - base))) {
            return Err(MeshError::TetrahedronIndexOutOfRange {
                position,
                index: raw(position),
                num_tetrahedra: count as usize,
            });
        }
        for k in 0..n {
            self.mark_one((raw(k) - base) as u32);
        }
        Ok(())
    }

    /// Marks every tetrahedron for which `pick(index, corners)` is true.
    pub fn mark_where(&mut self, mut pick: impl FnMut(u32, &[[f64; 3]; 4]) -> bool) {
        let _ = self.try_mark_where(|t, p| Ok::<bool, ()>(pick(t, p)));
    }

    /// Like [`TetMesh::mark_where`], but `pick` may fail; then nothing is
    /// marked and its error is returned.
    pub fn try_mark_where<E>(&mut self, mut pick: impl FnMut(u32, &[[f64; 3]; 4]) -> Result<bool, E>) -> Result<(), E> {
        let mut chosen = Vec::new();
        for t in 0..self.num_tetrahedra() as u32 {
            if pick(t, &self.points(t))? {
                chosen.push(t);
            }
        }
        for t in chosen {
            self.mark_one(t);
        }
        Ok(())
    }

    /// Marks every tetrahedron: one round of global refinement.
    pub fn mark_all(&mut self) {
        for t in 0..self.num_tetrahedra() as u32 {
            self.mark_one(t);
        }
    }

    /// Drops the pending marks.
    pub fn clear_marks(&mut self) {
        for t in self.take_sorted_marks() {
            self.unmark(t);
        }
    }

    /// Marks tetrahedra whose volume exceeds `max_volume`;
    /// [`MeshError::BadParameter`] if it is NaN.
    pub fn mark_volume_above(&mut self, max_volume: f64) -> Result<(), MeshError> {
        check_parameter(max_volume.is_nan(), "max_volume", max_volume, "a number")?;
        self.mark_where(|_, p| crate::tet_quality::tet_volume(p) > max_volume);
        Ok(())
    }

    /// Marks tetrahedra whose smallest dihedral angle is below `degrees`;
    /// [`MeshError::BadParameter`] if it is NaN.
    pub fn mark_min_dihedral_below(&mut self, degrees: f64) -> Result<(), MeshError> {
        check_parameter(degrees.is_nan(), "degrees", degrees, "a number")?;
        self.mark_where(|_, p| crate::tet_quality::min_dihedral_angle(p) < degrees);
        Ok(())
    }

    /// Marks tetrahedra within `radius` of `point` (touching counts, so
    /// radius 0 marks those containing it); [`MeshError::BadParameter`]
    /// unless the point is finite and the radius at least 0.
    pub fn mark_near(&mut self, point: [f64; 3], radius: f64) -> Result<(), MeshError> {
        for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
            check_parameter(!point[k].is_finite(), name, point[k], "a finite number")?;
        }
        check_parameter(radius.is_nan() || radius < 0.0, "radius", radius, "a number >= 0")?;
        self.mark_where(|_, p| distance_to_tetrahedron(p, point) <= radius);
        Ok(())
    }
}

/// Euclidean distance from `q` to the closed tetrahedron `p`: 0 inside
/// (exact tests), else to the nearest face.
fn distance_to_tetrahedron(p: &[[f64; 3]; 4], q: [f64; 3]) -> f64 {
    let faces = FACE_CORNERS.map(|f| f.map(|c| p[c]));
    if faces.iter().all(|f| orient3d(f[0], f[1], f[2], q) <= 0.0) {
        return 0.0;
    }
    faces.iter().map(|f| distance_to_triangle3(f, q)).fold(f64::INFINITY, f64::min)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Distance from `q` to a triangle in space: the closest point by its
/// Voronoi regions (Ericson, Real-Time Collision Detection, §5.1.5).
fn distance_to_triangle3(t: &[[f64; 3]; 3], q: [f64; 3]) -> f64 {
    let [a, b, c] = *t;
    let (ab, ac, aq) = (sub(b, a), sub(c, a), sub(q, a));
    let (d1, d2) = (dot(ab, aq), dot(ac, aq));
    let at = |s: f64, u: [f64; 3], w: f64, v: [f64; 3]| {
        let x = [0, 1, 2].map(|k| a[k] + s * u[k] + w * v[k]);
        dot(sub(q, x), sub(q, x)).sqrt()
    };
    if d1 <= 0.0 && d2 <= 0.0 {
        return at(0.0, ab, 0.0, ac);
    }
    let bq = sub(q, b);
    let (d3, d4) = (dot(ab, bq), dot(ac, bq));
    if d3 >= 0.0 && d4 <= d3 {
        return at(1.0, ab, 0.0, ac);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return at(d1 / (d1 - d3), ab, 0.0, ac);
    }
    let cq = sub(q, c);
    let (d5, d6) = (dot(ab, cq), dot(ac, cq));
    if d6 >= 0.0 && d5 <= d6 {
        return at(0.0, ab, 1.0, ac);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return at(0.0, ab, d2 / (d2 - d6), ac);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return at(1.0 - w, ab, w, ac);
    }
    let denom = 1.0 / (va + vb + vc);
    at(vb * denom, ab, vc * denom, ac)
}
