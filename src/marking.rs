//! Choosing the targets of the next refine call. Marks accumulate (duplicates
//! are fine) until [`Mesh::refine`] consumes them or [`Mesh::clear_marks`]
//! drops them. A mark call that fails marks nothing.

use crate::error::{check_parameter, MeshError};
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

    /// Marks triangles whose area exceeds `max_area`;
    /// [`MeshError::BadParameter`] if it is NaN (nothing is marked then).
    pub fn mark_area_above(&mut self, max_area: f64) -> Result<(), MeshError> {
        check_parameter(max_area.is_nan(), "max_area", max_area, "a number")?;
        self.mark_where(|_, p| signed_area(p) > max_area);
        Ok(())
    }

    /// Marks triangles whose smallest angle is below `degrees`;
    /// [`MeshError::BadParameter`] if it is NaN.
    pub fn mark_min_angle_below(&mut self, degrees: f64) -> Result<(), MeshError> {
        check_parameter(degrees.is_nan(), "degrees", degrees, "a number")?;
        let limit = degrees.to_radians();
        self.mark_where(|_, p| min_angle(p) < limit);
        Ok(())
    }

    /// Marks triangles within `radius` of `point` (touching it counts, so
    /// radius 0 marks the triangles containing it);
    /// [`MeshError::BadParameter`] unless the point is finite and the
    /// radius at least 0.
    pub fn mark_near(&mut self, point: [f64; 2], radius: f64) -> Result<(), MeshError> {
        check_parameter(!point[0].is_finite(), "x", point[0], "a finite number")?;
        check_parameter(!point[1].is_finite(), "y", point[1], "a finite number")?;
        check_parameter(radius.is_nan() || radius < 0.0, "radius", radius, "a number >= 0")?;
        self.mark_where(|_, p| distance_to_triangle(p, point) <= radius);
        Ok(())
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

    /// The core refuses what the C ABI and Python refuse, with the message
    /// they pass on, and a refused call marks nothing.
    #[test]
    fn bad_parameters_mark_nothing() {
        let v = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let mut m = Mesh::from_triangles(v, &[[0, 1, 2]]).unwrap();
        let e = m.mark_area_above(f64::NAN).unwrap_err();
        assert_eq!(e.to_string(), "parameter max_area = NaN: expected a number");
        assert!(m.mark_min_angle_below(f64::NAN).is_err());
        assert!(m.mark_near([f64::INFINITY, 0.0], 1.0).is_err());
        assert!(m.mark_near([0.0, f64::NAN], 1.0).is_err());
        let e = m.mark_near([0.0, 0.0], -1.0).unwrap_err();
        assert_eq!(e.to_string(), "parameter radius = -1: expected a number >= 0");
        assert_eq!(m.num_marked(), 0);
        m.mark_near([0.2, 0.2], 0.0).unwrap();
        m.mark_area_above(f64::NEG_INFINITY).unwrap();
        assert_eq!(m.num_marked(), 1);
        let e = m.set_num_threads(0).unwrap_err();
        assert_eq!(e.to_string(), "the thread count must be 1 to 256, not 0");
        assert!(m.set_num_threads(257).is_err());
        assert_eq!(m.num_threads(), 1);
        m.set_num_threads(256).unwrap();
        assert_eq!(m.num_threads(), 256);
    }

    #[test]
    fn time_limits_are_checked_once() {
        use crate::Budget;
        use std::time::Duration;
        assert_eq!(Budget::time_limit_of(f64::INFINITY), Ok(None));
        assert_eq!(Budget::time_limit_of(1e300), Ok(None));
        assert_eq!(Budget::time_limit_of(0.5), Ok(Some(Duration::from_millis(500))));
        assert_eq!(Budget::time_limit_of(0.0), Ok(Some(Duration::ZERO)));
        for bad in [-1.0, f64::NAN, f64::NEG_INFINITY] {
            assert!(Budget::time_limit_of(bad).is_err(), "{bad}");
        }
    }
}
