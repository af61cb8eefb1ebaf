//! Work on scoped threads: the one way lepp runs anything on a thread.
//!
//! Each job is handed to its thread when the thread starts and its result
//! comes back when the thread is joined (`pthread_create` and
//! `pthread_join`, which Helgrind and ThreadSanitizer understand); no
//! channel, and no lock two threads contend for (each job waits in a slot
//! of its own that only its thread, or the caller when the thread could not
//! start, takes it from). The threads are named `lepp-…` (the C ABI's
//! panic hook stays silent on them, as a panic comes back to the caller at
//! the join) and live for one call.

use crate::limits::{BLOCK_MIN_MARKS, THREADS_MIN_DENSITY};
use std::sync::Mutex;

/// How a mesh's refine calls may use threads: a setting of the mesh that a
/// copy keeps, read by Lepp-Bisection (bisection/blocks.rs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Threading {
    /// Threads a refine call may use ([`crate::Mesh::set_num_threads`]).
    pub(crate) threads: usize,
    /// Marks from which a refine call runs in blocks, and marks per
    /// triangle from which the blocks run on threads (constants but for
    /// tests, which run small meshes in blocks and on threads too).
    pub(crate) block_min_marks: usize,
    pub(crate) threads_min_density: f64,
}

impl Default for Threading {
    fn default() -> Self {
        Threading { threads: 1, block_min_marks: BLOCK_MIN_MARKS, threads_min_density: THREADS_MIN_DENSITY }
    }
}

/// Runs `first` on job 0 on the calling thread and `worker` on each other
/// job on a thread of its own (on the calling thread, after `first`, when a
/// thread cannot start): the results in job order. A panic on a thread is
/// raised again on the caller.
pub(crate) fn on_threads<T: Send, R: Send>(
    jobs: Vec<T>,
    name: &str,
    worker: impl Fn(T) -> R + Sync,
    first: impl FnOnce(T) -> R,
) -> Vec<R> {
    // A job stays in its slot until its thread takes it, so that a thread
    // that cannot start leaves it behind for the caller.
    let slots: Vec<Mutex<Option<T>>> = jobs.into_iter().map(|j| Mutex::new(Some(j))).collect();
    let take = |k: usize| slots[k].lock().unwrap_or_else(|e| e.into_inner()).take();
    let worker = &worker;
    std::thread::scope(|scope| {
        let mut spawned = Vec::new();
        for k in 1..slots.len() {
            let builder = std::thread::Builder::new().name(format!("{name}-{k}"));
            spawned.push(builder.spawn_scoped(scope, move || take(k).map(worker)).ok());
        }
        let mut results = Vec::with_capacity(slots.len());
        results.extend(take(0).map(first));
        let mut late = Vec::new();
        for (k, handle) in (1..slots.len()).zip(spawned) {
            match handle.map(|h| h.join()) {
                Some(Ok(r)) => late.push(r),
                Some(Err(panic)) => std::panic::resume_unwind(panic),
                None => late.push(take(k).map(worker)),
            }
        }
        results.extend(late.into_iter().flatten());
        results
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_job_order() {
        let out = on_threads((0..9).collect(), "lepp-test", |k: i32| k * 10, |k| k - 1);
        assert_eq!(out, vec![-1, 10, 20, 30, 40, 50, 60, 70, 80]);
    }

    #[test]
    #[should_panic(expected = "job 3")]
    fn a_panic_on_a_thread_reaches_the_caller() {
        on_threads(
            (0..5).collect(),
            "lepp-test",
            |k: i32| {
                assert!(k != 3, "job {k}");
                k
            },
            |k| k,
        );
    }
}
