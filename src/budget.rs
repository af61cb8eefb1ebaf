//! Budgets for the long operations (Lepp-Bisection, Lepp-Delaunay): a size
//! limit, a wall-time limit and a progress callback that may cancel.
//!
//! Both algorithms only ever stop between two insertions, and every insertion
//! leaves a conforming mesh, so a run cut short by its budget still returns a
//! valid (partially refined) mesh; the statistics say why it stopped. The
//! arrays never grow past what the size limit needs, so memory is bounded by
//! the budget too.

use crate::error::{check_parameter, MeshError};
use crate::limits::MAX_ENTITIES;
use std::time::{Duration, Instant};

/// How often (in insertions) the clock is read and the callback asked, by default.
pub const DEFAULT_PROGRESS_INTERVAL: usize = 1024;

/// Limits of one refinement call. [`Budget::default()`] has none (only the
/// 2^31 - 1 index limit).
///
/// ```
/// use lepp::{Budget, Mesh, Stop};
///
/// let points = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
/// let mut mesh = Mesh::from_triangles(points, &[[0, 1, 2], [0, 2, 3]])?;
/// for _ in 0..8 {
///     mesh.mark_all();
///     mesh.refine();
/// }
/// // Refine everything again, but stop at 700 triangles: the mesh stays
/// // conforming and the marks not reached stay pending.
/// mesh.mark_all();
/// let mut budget = Budget { max_triangles: Some(700), ..Budget::default() };
/// let stats = mesh.refine_within(&mut budget);
/// assert_eq!(stats.stop, Stop::SizeLimit);
/// assert!(mesh.num_triangles() <= 700 && mesh.num_marked() > 0);
/// mesh.verify()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Default)]
pub struct Budget<'a> {
    /// Largest number of vertices the mesh may reach.
    pub max_vertices: Option<usize>,
    /// Largest number of triangles the mesh may reach.
    pub max_triangles: Option<usize>,
    /// Wall time the call may take.
    pub time_limit: Option<Duration>,
    /// Called every `progress_interval` insertions; returning `false` cancels
    /// the call (the mesh is left valid, as for the other limits).
    pub progress: Option<&'a mut dyn FnMut(&Progress) -> bool>,
    /// Insertions between two progress calls and clock readings; 0 means
    /// [`DEFAULT_PROGRESS_INTERVAL`].
    pub progress_interval: usize,
}

/// What a progress callback is told.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Progress {
    /// Targets (marked or bad triangles) at the start of the call.
    pub targets: usize,
    /// Targets processed so far (quality refinement also processes the bad
    /// triangles it creates, so this can pass `targets` there).
    pub processed: usize,
    /// Vertices and triangles of the mesh now.
    pub vertices: usize,
    pub triangles: usize,
    /// Time since the call started.
    pub elapsed: Duration,
}

/// Why a refinement call ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Stop {
    /// It ran to the end.
    #[default]
    Finished,
    /// The vertex or triangle limit of the budget (or the quality run's
    /// vertex budget) was reached.
    SizeLimit,
    /// The time limit passed.
    TimeLimit,
    /// The progress callback asked to stop.
    Cancelled,
    /// Another insertion would pass the 2^31 - 1 index limit.
    IndexLimit,
    /// An edge was too short to split in floating point.
    Precision,
}

impl Budget<'_> {
    /// The time limit of a budget given in `seconds`, as the bindings take
    /// it: at least 0, and infinity for none. NaN and negative numbers are
    /// [`MeshError::BadParameter`] (the one check of the C ABI's
    /// `max_seconds` and Python's).
    pub fn time_limit_of(seconds: f64) -> Result<Option<Duration>, MeshError> {
        let bad = seconds.is_nan() || seconds < 0.0;
        check_parameter(bad, "max_seconds", seconds, "a number of seconds >= 0 (infinity: no limit)")?;
        Ok(Duration::try_from_secs_f64(seconds).ok())
    }
}

/// A budget being spent: the limits as counts, the clock, the countdown to
/// the next progress call.
pub(crate) struct BudgetTracker<'b, 'a> {
    budget: &'b mut Budget<'a>,
    start: Instant,
    countdown: usize,
    /// Triangle and vertex counts the mesh may reach.
    pub(crate) max_triangles: usize,
    pub(crate) max_vertices: usize,
}

impl<'b, 'a> BudgetTracker<'b, 'a> {
    pub(crate) fn new(budget: &'b mut Budget<'a>) -> Self {
        let cap = |limit: Option<usize>| limit.map_or(MAX_ENTITIES, |n| n.min(MAX_ENTITIES));
        BudgetTracker {
            max_triangles: cap(budget.max_triangles),
            max_vertices: cap(budget.max_vertices),
            countdown: interval(budget),
            start: Instant::now(),
            budget,
        }
    }

    /// Whether `triangles` more triangles and `vertices` more vertices fit
    /// beside the mesh's `(triangles, vertices)` counts, and if not, which
    /// limit says no.
    #[inline]
    pub(crate) fn room(&self, (t, v): (usize, usize), triangles: usize, vertices: usize) -> Result<(), Stop> {
        self.fits(t + triangles, v + vertices)
    }

    /// Whether a mesh of `t` triangles and `v` vertices is within the limits.
    #[inline]
    fn fits(&self, t: usize, v: usize) -> Result<(), Stop> {
        if t <= self.max_triangles && v <= self.max_vertices {
            return Ok(());
        }
        if t > MAX_ENTITIES || v > MAX_ENTITIES {
            return Err(Stop::IndexLimit);
        }
        Err(Stop::SizeLimit)
    }

    /// How many more triangles and vertices the limits allow at most beside
    /// the mesh's `(triangles, vertices)` counts. Each
    /// insertion adds one vertex and one or two triangles, so each limit
    /// bounds the other count too.
    pub(crate) fn headroom(&self, (t, v): (usize, usize)) -> (usize, usize) {
        let t = self.max_triangles.saturating_sub(t);
        let v = self.max_vertices.saturating_sub(v);
        (t.min(v.saturating_mul(2)), v.min(t))
    }

    /// When the time limit passes, if there is one.
    pub(crate) fn deadline(&self) -> Option<Instant> {
        self.budget.time_limit.and_then(|limit| self.start.checked_add(limit))
    }

    /// Insertions between two readings of the clock.
    pub(crate) fn interval(&self) -> usize {
        interval(self.budget)
    }

    /// One insertion: every `progress_interval` of them, reads the clock and
    /// asks the callback.
    #[inline]
    pub(crate) fn tick(&mut self, progress: impl FnOnce() -> Progress) -> Result<(), Stop> {
        self.countdown -= 1;
        if self.countdown > 0 {
            return Ok(());
        }
        self.countdown = interval(self.budget);
        self.check(progress())
    }

    #[cold]
    fn check(&mut self, mut p: Progress) -> Result<(), Stop> {
        p.elapsed = self.start.elapsed();
        if self.budget.time_limit.is_some_and(|limit| p.elapsed >= limit) {
            return Err(Stop::TimeLimit);
        }
        if let Some(callback) = self.budget.progress.as_mut() {
            if !callback(&p) {
                return Err(Stop::Cancelled);
            }
        }
        Ok(())
    }
}

fn interval(budget: &Budget) -> usize {
    if budget.progress_interval == 0 {
        DEFAULT_PROGRESS_INTERVAL
    } else {
        budget.progress_interval
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Indices never wrap: the 2^31 - 1 limit holds whatever the budget says
    /// (a mesh that size needs ~100 GB, so the arithmetic is tested alone).
    #[test]
    fn the_index_limit_caps_every_budget() {
        let mut huge =
            Budget { max_triangles: Some(usize::MAX), max_vertices: Some(u32::MAX as usize), ..Budget::default() };
        let w = BudgetTracker::new(&mut huge);
        assert_eq!((w.max_triangles, w.max_vertices), (MAX_ENTITIES, MAX_ENTITIES));
        assert_eq!(w.fits(MAX_ENTITIES, 10), Ok(()));
        assert_eq!(w.fits(MAX_ENTITIES + 1, 10), Err(Stop::IndexLimit));
        assert_eq!(w.fits(10, MAX_ENTITIES + 1), Err(Stop::IndexLimit));
        let mut none = Budget::default();
        let w = BudgetTracker::new(&mut none);
        assert_eq!(w.fits(MAX_ENTITIES + 1, 0), Err(Stop::IndexLimit));
        let mut small = Budget { max_triangles: Some(100), ..Budget::default() };
        let w = BudgetTracker::new(&mut small);
        assert_eq!(w.fits(100, 1 << 30), Ok(()));
        assert_eq!(w.fits(101, 0), Err(Stop::SizeLimit));
    }

    #[test]
    fn headroom_bounds_each_count_by_the_other() {
        let m = (8, 9); // 8 triangles, 9 vertices
        let mut b = Budget { max_vertices: Some(12), ..Budget::default() };
        assert_eq!(BudgetTracker::new(&mut b).headroom(m), (6, 3));
        let mut b = Budget { max_triangles: Some(10), ..Budget::default() };
        assert_eq!(BudgetTracker::new(&mut b).headroom(m), (2, 2));
    }
}
