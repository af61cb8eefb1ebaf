//! Choosing the targets of the next refine call. Marks accumulate (duplicates
//! are fine) until [`Mesh::refine`] consumes them or [`Mesh::clear_marks`]
//! drops them. A mark call that fails marks nothing.

use crate::error::MeshError;
use crate::geometry::{distance_to_triangle, min_angle, signed_area};
use crate::mesh::Mesh;

impl Mesh {
    /// Marks the listed triangles (0-based).
    pub fn mark(&mut self, triangles: &[u32]) -> Result<(), MeshError> {
        self.mark_checked(triangles.len(), 0, |k| i64::from(triangles[k]))
    }

    /// `raw(k)` is the k-th index as the caller numbers it (from `base`);
    /// errors report it that way.
    fn mark_checked(&mut self, n: usize, base: i64, raw: impl Fn(usize) -> i64) -> Result<(), MeshError> {
        let num_triangles = self.num_triangles() as i64;
        if let Some(position) = (0..n).find(|&k| !(0..num_triangles).contains(&(raw(k) - base))) {
            return Err(MeshError::TriangleIndexOutOfRange {
                position,
                index: raw(position),
                num_triangles: num_triangles as usize,
            });
        }
        for k in 0..n {
            self.mark_one((raw(k) - base) as u32);
        }
        Ok(())
    }

    /// Marks every triangle for which `pick(index, corners)` is true, in index order.
    pub fn mark_where(&mut self, mut pick: impl FnMut(u32, &[[f64; 2]; 3]) -> bool) {
        let _ = self.try_mark_where(|t, p| Ok::<bool, ()>(pick(t, p)));
    }

    /// Like [`Mesh::mark_where`], but `pick` may fail; then nothing is marked
    /// and its error is returned.
    pub fn try_mark_where<E>(&mut self, mut pick: impl FnMut(u32, &[[f64; 2]; 3]) -> Result<bool, E>) -> Result<(), E> {
        let mut chosen = Vec::new();
        for t in 0..self.num_triangles() as u32 {
            if pick(t, &self.points(t))? {
                chosen.push(t);
            }
        }
        for t in chosen {
            self.mark_one(t);
        }
        Ok(())
    }

    /// Marks every triangle: one round of global (uniform) refinement.
    pub fn mark_all(&mut self) {
        for t in 0..self.num_triangles() as u32 {
            self.mark_one(t);
        }
    }

    /// Marks triangles whose area exceeds `max_area`.
    pub fn mark_area_above(&mut self, max_area: f64) {
        self.mark_where(|_, p| signed_area(p) > max_area);
    }

    /// Marks triangles whose smallest angle is below `degrees`.
    pub fn mark_min_angle_below(&mut self, degrees: f64) {
        let limit = degrees.to_radians();
        self.mark_where(|_, p| min_angle(p) < limit);
    }

    /// Marks triangles within `radius` of `point` (touching it counts).
    pub fn mark_near(&mut self, point: [f64; 2], radius: f64) {
        self.mark_where(|_, p| distance_to_triangle(p, point) <= radius);
    }
}

#[cfg(test)]
mod tests {
    use crate::Mesh;

    #[test]
    fn bad_index_marks_nothing() {
        let v = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let mut m = Mesh::from_triangles(v, &[[0, 1, 2]]).unwrap();
        assert!(m.mark(&[0, 1]).is_err());
        assert_eq!(m.num_marked(), 0);
        m.mark(&[0, 0]).unwrap();
        assert_eq!(m.num_marked(), 1);
        m.clear_marks();
        assert_eq!(m.num_marked(), 0);
    }
}
