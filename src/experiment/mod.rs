//! The paper's experiments (§V) in simulation: each scenario run with the stock open-loop
//! controller and the closed loop of Algorithm 1 over a set of seeds, plus the dynamic
//! model's torque validation of §III-B (Fig. 12).
//!
//! Runs are independent and bit-identical for a seed, so they are spread over worker threads
//! (one per core by default) and collected by job index: the results do not depend on the
//! thread count. [`summary`] aggregates them, [`report`] writes `docs/results.md` and the
//! figures.

pub mod report;
pub mod summary;
mod torque;
mod trace;

pub use summary::{Aggregate, ExperimentSummary, Stat};
pub use torque::TorqueComparison;
pub use trace::{RunTrace, TraceRecorder};

use crate::runtime::{self, MetricsReport};
use crate::scenario::{Conditions, ControllerMode, Scenario, ScenarioError};
use hexapod_core::touchdown::TouchdownCounts;
use hexapod_sim::SimPlatform;
use serde::Serialize;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A scenario could not be built.
    #[error("{experiment}: {source}")]
    Scenario {
        /// The experiment's name.
        experiment: String,
        /// The scenario error.
        #[source]
        source: ScenarioError,
    },
    /// A run failed (simulator, controller).
    #[error("{experiment}, {mode} controller, seed {seed}: {message}")]
    Run {
        /// The experiment's name.
        experiment: String,
        /// The controller.
        mode: &'static str,
        /// The seed.
        seed: u64,
        /// What failed.
        message: String,
    },
    /// No seeds, or a non-positive duration override.
    #[error("invalid experiment setting `{field}`: {reason}")]
    Invalid {
        /// The setting.
        field: &'static str,
        /// What is expected.
        reason: String,
    },
}

/// One experiment: a scenario to run with both controllers over the seeds.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Short name (`obstacle`, `ramp`), used in file names.
    pub name: String,
    /// Title for the report.
    pub title: String,
    /// The scenario; its seed and controller mode are replaced per run.
    pub scenario: Scenario,
}

/// What to run.
#[derive(Debug, Clone)]
pub struct PaperConfig {
    /// The experiments (the paper's obstacle course and ramp climb).
    pub experiments: Vec<Experiment>,
    /// The flat walk of the torque validation (run once, stock controller, its own seed).
    pub walk: Scenario,
    /// The seeds of every experiment.
    pub seeds: Vec<u64>,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Shortens every run to this simulated time (s), for tests; the scenarios' own if None.
    pub duration: Option<f64>,
}

/// The closed loop's event counts of a run (`hexapod_core::touchdown::TouchdownCounts`), all
/// zero with the stock controller.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct TouchdownTally {
    /// Contacts sensed before the planned touchdown (overstepping averted).
    pub early: u32,
    /// Contacts sensed while lowering below the planned touchdown (hanging averted).
    pub late: u32,
    /// Contacts sensed at the planned touchdown.
    pub on_time: u32,
    /// Lowering steps taken (Algorithm 1, line 14).
    pub steps: u32,
    /// Searches that reached the depth limit without contact.
    pub not_found: u32,
    /// Searches that stalled and were taken as contact.
    pub stalled: u32,
}

impl From<&TouchdownCounts> for TouchdownTally {
    fn from(c: &TouchdownCounts) -> Self {
        TouchdownTally {
            early: c.early,
            late: c.late,
            on_time: c.on_time,
            steps: c.steps,
            not_found: c.not_found,
            stalled: c.stalled,
        }
    }
}

/// One run of one experiment.
#[derive(Debug, Clone, Serialize)]
pub struct RunRecord {
    /// Index of the experiment in [`PaperConfig::experiments`].
    pub experiment: usize,
    /// The controller.
    pub mode: ControllerMode,
    /// The seed.
    pub seed: u64,
    /// The conditions the seed drew.
    pub conditions: Conditions,
    /// The run's metrics.
    pub metrics: MetricsReport,
    /// RMS tilt of the body z axis from vertical over the run (rad).
    pub tilt_rms: f64,
    /// The closed loop's events.
    pub touchdown: TouchdownTally,
    /// The time series for the figures.
    #[serde(skip)]
    pub trace: RunTrace,
}

/// Everything the experiment produced.
#[derive(Debug, Clone, Serialize)]
pub struct PaperResults {
    /// Names and titles of the experiments, in order.
    pub experiments: Vec<(String, String)>,
    /// The seeds.
    pub seeds: Vec<u64>,
    /// Every run, ordered by experiment, controller (stock first), seed.
    pub runs: Vec<RunRecord>,
    /// Per experiment and controller: mean and worst of each metric over the seeds.
    pub summaries: Vec<ExperimentSummary>,
    /// Model vs simulated torques of the right-front leg in the flat walk.
    pub torque: TorqueComparison,
}

/// The two controllers, in report order.
pub const MODES: [ControllerMode; 2] = [ControllerMode::Stock, ControllerMode::ClosedLoop];

/// What one run yields.
type RunOut = (Conditions, MetricsReport, TouchdownTally, RunTrace);

struct Job {
    experiment: usize,
    mode: ControllerMode,
    seed: u64,
}

/// Runs `scenario` with `mode` and `seed` (and the duration override), recording the trace.
fn run_one(
    scenario: &Scenario,
    mode: ControllerMode,
    seed: u64,
    duration: Option<f64>,
) -> Result<RunOut, String> {
    let mut s = scenario.clone();
    s.seed = seed;
    s.controller.mode = mode;
    if let Some(d) = duration {
        s.duration = d;
    }
    let built = s.build().map_err(|e| e.to_string())?;
    let platform =
        SimPlatform::new(&built.model, &built.sim, &built.scene).map_err(|e| e.to_string())?;
    let parts = built.run_parts(platform, None).map_err(|e| e.to_string())?;
    let stop = AtomicBool::new(false);
    let mut rec = TraceRecorder::default();
    let out = runtime::run(parts, &stop, |v| rec.push(v)).map_err(|e| e.to_string())?;
    let tally = TouchdownTally::from(out.data.touchdown_counts());
    Ok((built.conditions, out.metrics, tally, rec.finish()))
}

/// Runs `jobs` on `threads` workers; result k belongs to job k whatever the scheduling.
fn run_parallel<J: Sync, R: Send>(
    jobs: &[J],
    threads: usize,
    f: impl Fn(&J) -> R + Sync,
) -> Vec<R> {
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    }
    .min(jobs.len())
    .max(1);
    let next = AtomicUsize::new(0);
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

/// Runs every experiment with both controllers over the seeds, and the torque validation.
///
/// # Errors
/// [`ExperimentError`] naming the experiment, controller and seed of the first failure.
pub fn run_paper(config: &PaperConfig) -> Result<PaperResults, ExperimentError> {
    if config.seeds.is_empty() {
        return Err(ExperimentError::Invalid {
            field: "seeds",
            reason: "at least one seed".to_owned(),
        });
    }
    if let Some(d) = config.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(ExperimentError::Invalid {
            field: "duration",
            reason: format!("{d} s: must be positive"),
        });
    }
    for e in &config.experiments {
        e.scenario
            .build()
            .map_err(|source| ExperimentError::Scenario {
                experiment: e.name.clone(),
                source,
            })?;
    }
    let mut jobs = Vec::new();
    for experiment in 0..config.experiments.len() {
        for mode in MODES {
            for &seed in &config.seeds {
                jobs.push(Job {
                    experiment,
                    mode,
                    seed,
                });
            }
        }
    }
    // The torque walk runs alongside the experiments as one more job.
    enum Out {
        Run(Box<Result<RunOut, String>>),
        Walk(Result<TorqueComparison, String>),
    }
    let walk_job = jobs.len();
    let all: Vec<Option<&Job>> = jobs.iter().map(Some).chain([None]).collect();
    let outs = run_parallel(&all, config.threads, |job| match job {
        Some(j) => Out::Run(Box::new(run_one(
            &config.experiments[j.experiment].scenario,
            j.mode,
            j.seed,
            config.duration,
        ))),
        None => Out::Walk(
            run_one(
                &config.walk,
                ControllerMode::Stock,
                config.walk.seed,
                config.duration,
            )
            .and_then(|(_, _, _, trace)| {
                TorqueComparison::from_trace(&trace, config.walk.command.start)
            }),
        ),
    });
    let mut runs = Vec::with_capacity(jobs.len());
    let mut torque = None;
    for (k, out) in outs.into_iter().enumerate() {
        let fail = |message: String| {
            let (experiment, mode, seed) = match jobs.get(k) {
                Some(j) => (
                    config.experiments[j.experiment].name.clone(),
                    j.mode.name(),
                    j.seed,
                ),
                None => (
                    "torque walk".to_owned(),
                    ControllerMode::Stock.name(),
                    config.walk.seed,
                ),
            };
            ExperimentError::Run {
                experiment,
                mode,
                seed,
                message,
            }
        };
        match out {
            Out::Run(r) => {
                let (conditions, metrics, touchdown, trace) = (*r).map_err(fail)?;
                let j = &jobs[k];
                runs.push(RunRecord {
                    experiment: j.experiment,
                    mode: j.mode,
                    seed: j.seed,
                    conditions,
                    tilt_rms: trace.tilt_rms(),
                    metrics,
                    touchdown,
                    trace,
                });
            }
            Out::Walk(r) => {
                debug_assert_eq!(k, walk_job);
                torque = Some(r.map_err(fail)?);
            }
        }
    }
    let torque = torque.ok_or_else(|| ExperimentError::Invalid {
        field: "walk",
        reason: "the torque walk did not run".to_owned(),
    })?;
    let mut summaries = Vec::new();
    for e in 0..config.experiments.len() {
        for mode in MODES {
            let of: Vec<&RunRecord> = runs
                .iter()
                .filter(|r| r.experiment == e && r.mode == mode)
                .collect();
            summaries.push(ExperimentSummary::of(e, mode, &of));
        }
    }
    Ok(PaperResults {
        experiments: config
            .experiments
            .iter()
            .map(|e| (e.name.clone(), e.title.clone()))
            .collect(),
        seeds: config.seeds.clone(),
        runs,
        summaries,
        torque,
    })
}

#[cfg(test)]
mod tests {
    use super::run_parallel;

    #[test]
    fn parallel_results_keep_job_order_for_any_thread_count() {
        let jobs: Vec<u64> = (0..37).collect();
        let f = |j: &u64| j * j + 1;
        let one = run_parallel(&jobs, 1, f);
        for threads in [2, 3, 8, 64] {
            assert_eq!(run_parallel(&jobs, threads, f), one);
        }
        assert_eq!(one[36], 36 * 36 + 1);
        assert_eq!(one.len(), 37);
    }
}
