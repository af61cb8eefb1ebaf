//! A caller's `LeppBudget` as the core's `Budget`, and the `LEPP_STOP_*` code
//! of how a refinement ended; shared by Lepp-Bisection and Lepp-Delaunay.

use crate::errors::{mesh_error, Res};
use crate::types::*;
use crate::versioned::{check_versioned, read_versioned};
use lepp_core::budget::{Budget, Progress, Stop};

/// The `LEPP_STOP_*` code of why a run ended.
pub(crate) fn stop_code(stop: Stop) -> i32 {
    match stop {
        Stop::Finished => LEPP_STOP_FINISHED,
        Stop::SizeLimit => LEPP_STOP_SIZE_LIMIT,
        Stop::TimeLimit => LEPP_STOP_TIME_LIMIT,
        Stop::Cancelled => LEPP_STOP_CANCELLED,
        Stop::IndexLimit => LEPP_STOP_INDEX_LIMIT,
        Stop::Precision => LEPP_STOP_PRECISION,
    }
}

impl Default for LeppBudget {
    fn default() -> Self {
        LeppBudget {
            size: std::mem::size_of::<LeppBudget>(),
            max_vertices: 0,
            max_triangles: 0,
            max_seconds: 0.0,
            progress: None,
            user: std::ptr::null_mut(),
            progress_interval: 0,
        }
    }
}

/// A caller's budget, checked, ready to become the core's [`Budget`].
pub(crate) struct CallerBudget {
    limits: LeppBudget,
    time_limit: Option<std::time::Duration>,
}

/// # Safety
/// `budget` is NULL or points to a `LeppBudget` of at least its `size` bytes.
pub(crate) unsafe fn caller_budget(budget: *const LeppBudget) -> Res<CallerBudget> {
    if budget.is_null() {
        return Ok(CallerBudget { limits: LeppBudget::default(), time_limit: None });
    }
    let size = check_versioned(budget, "budget", "LeppBudget")?;
    let limits = read_versioned(budget, LeppBudget::default(), size);
    // The C sentinel: 0 is no limit.
    let s = limits.max_seconds;
    let time_limit = if s == 0.0 { None } else { Budget::time_limit_of(s).map_err(|e| mesh_error(e, 0))? };
    Ok(CallerBudget { limits, time_limit })
}

impl CallerBudget {
    /// Runs `f` with the core budget, the C callback behind its progress closure.
    pub(crate) fn run<R>(&self, f: impl FnOnce(&mut Budget) -> R) -> R {
        let l = &self.limits;
        let limit = |n: usize| (n > 0).then_some(n);
        let mut ask = |p: &Progress| -> bool {
            let report = LeppProgress {
                size: std::mem::size_of::<LeppProgress>(),
                targets: p.targets,
                processed: p.processed,
                num_vertices: p.vertices,
                num_triangles: p.triangles,
                seconds: p.elapsed.as_secs_f64(),
            };
            // SAFETY: the caller's callback, under the contract of `LeppProgressFn`.
            match l.progress {
                Some(callback) => unsafe { callback(&report, l.user) == 0 },
                None => true,
            }
        };
        let mut budget = Budget {
            max_vertices: limit(l.max_vertices),
            max_triangles: limit(l.max_triangles),
            time_limit: self.time_limit,
            progress: if l.progress.is_some() { Some(&mut ask) } else { None },
            progress_interval: l.progress_interval,
        };
        f(&mut budget)
    }
}
