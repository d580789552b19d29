//! Independent jobs spread over worker threads, results kept in job order.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The worker count for `threads` (0: one per core), at most one per job and at least one.
pub fn worker_count(threads: usize, jobs: usize) -> usize {
    if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    }
    .min(jobs)
    .max(1)
}

/// Runs `jobs` on `threads` workers (0: one per core); result k belongs to job k whatever
/// the scheduling. `done(finished, total)` is called as each job finishes.
pub fn run_parallel<J: Sync, R: Send>(
    jobs: &[J],
    threads: usize,
    f: impl Fn(&J) -> R + Sync,
    done: &(dyn Fn(usize, usize) + Sync),
) -> Vec<R> {
    let threads = worker_count(threads, jobs.len());
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<R>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(k) else { break };
                    let r = f(job);
                    if let Ok(mut s) = slots.lock() {
                        s[k] = Some(r);
                    }
                    done(finished.fetch_add(1, Ordering::Relaxed) + 1, jobs.len());
                }
            });
        }
    });
    slots
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .into_iter()
        .flatten()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::run_parallel;

    #[test]
    fn parallel_results_keep_job_order_for_any_thread_count() {
        let jobs: Vec<u64> = (0..37).collect();
        let f = |j: &u64| j * j + 1;
        let none = |_: usize, _: usize| {};
        let one = run_parallel(&jobs, 1, f, &none);
        for threads in [2, 3, 8, 64] {
            assert_eq!(run_parallel(&jobs, threads, f, &none), one);
        }
        assert_eq!(one[36], 36 * 36 + 1);
        assert_eq!(one.len(), 37);
    }
}
