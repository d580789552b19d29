//! Running a sweep's runs: one run to its row ([`run_row`]), and every pending run of a plan
//! on this machine's cores ([`run_local`]), each row appended as its run finishes.

use super::SweepError;
use super::rows::{Row, RowLog};
use super::spec::{SweepPlan, SweepRun};
use crate::runtime::{self, run_parallel};
use hexapod_sim::SimPlatform;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Runs `run` in the simulator (no log); `None` if `stop` was raised before it ended (an
/// unfinished run has no row). A failing run gives a row with its error.
pub fn run_row(run: &SweepRun, stop: &AtomicBool) -> Option<Row> {
    let outcome = (|| {
        let built = run
            .scenario()
            .and_then(|s| s.build())
            .map_err(|e| e.to_string())?;
        let platform =
            SimPlatform::new(&built.model, &built.sim, &built.scene).map_err(|e| e.to_string())?;
        let parts = built.run_parts(platform, None).map_err(|e| e.to_string())?;
        runtime::run(parts, stop, |_| {}).map_err(|e| e.to_string())
    })();
    match outcome {
        Ok(o) if o.interrupted => None,
        Ok(o) => Some(Row::new(run, Ok(&o.metrics))),
        Err(_) if stop.load(Ordering::Relaxed) => None,
        Err(e) => Some(Row::new(run, Err(e))),
    }
}

/// What [`run_local`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LocalOutcome {
    /// Runs in the plan.
    pub runs: usize,
    /// Runs that had a row already (a resumed sweep).
    pub resumed: usize,
    /// Runs made now.
    pub ran: usize,
    /// Whether `interrupt` stopped the sweep before every run was made.
    pub interrupted: bool,
}

/// Makes every run of `plan` without a row in `dir` on `jobs` threads (0: one per core),
/// appending each row to `dir/rows.jsonl` as its run finishes. `progress(done, total)` is
/// called after each run (from the workers), counting the resumed runs as done. Once
/// `interrupt` is raised the runs in progress stop at their next tick and no others start.
///
/// # Errors
/// The rows file cannot be opened or written, or holds rows of another spec.
pub fn run_local(
    plan: &SweepPlan,
    dir: &Path,
    jobs: usize,
    interrupt: &AtomicBool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<LocalOutcome, SweepError> {
    let log = RowLog::open(plan, dir)?;
    let pending = log.pending();
    let resumed = plan.runs.len() - pending.len();
    progress(resumed, plan.runs.len());
    let failure: Mutex<Option<SweepError>> = Mutex::new(None);
    let made = run_parallel(
        &pending,
        jobs,
        |&k| {
            if interrupt.load(Ordering::Relaxed) || failed(&failure) {
                return false;
            }
            let Some(row) = run_row(&plan.runs[k], interrupt) else {
                return false;
            };
            match log.append(&row) {
                Ok(()) => true,
                Err(e) => {
                    // A rows file that cannot be written ends the sweep: no more runs start.
                    lock(&failure).get_or_insert(e);
                    false
                }
            }
        },
        &|finished, _| progress(resumed + finished, plan.runs.len()),
    );
    if let Some(e) = failure
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
    {
        return Err(e);
    }
    let ran = made.iter().filter(|m| **m).count();
    Ok(LocalOutcome {
        runs: plan.runs.len(),
        resumed,
        ran,
        interrupted: ran < pending.len(),
    })
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

fn failed(failure: &Mutex<Option<SweepError>>) -> bool {
    lock(failure).is_some()
}
