//! The paper's experiments (§V) in simulation: each scenario run with the stock open-loop
//! controller and the closed loop of Algorithm 1 over a set of seeds, plus the dynamic
//! model's torque validation of §III-B (Fig. 12).
//!
//! Runs are independent and bit-identical for a seed, so they are spread over worker threads
//! (one per core by default) and collected by job index: the results do not depend on the
//! thread count. [`summary`] aggregates them, [`report`] writes `docs/results.md` and the
//! figures.

mod detection;
mod over_bus;
pub mod report;
pub mod summary;
mod torque;
mod trace;

pub use detection::{DetectionSample, DetectionScore, WINDOW_START};
pub use over_bus::{OverBus, WireReport};
pub use summary::{Aggregate, ExperimentSummary, Stat};
pub use torque::TorqueComparison;
pub use trace::{RunTrace, TraceRecorder};

use crate::runtime::{self, MetricsReport, run_parallel};
use crate::scenario::{Conditions, ControllerMode, Scenario, ScenarioError};
use hexapod_core::touchdown::TouchdownCounts;
use hexapod_sim::SimPlatform;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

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
    /// The interrupt flag was raised (Ctrl-C, SIGTERM): the runs stopped, nothing is reported.
    #[error("interrupted before every run finished")]
    Interrupted,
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
    /// The traversal's end: a run ends when the true body x (m, world) passes it, so both
    /// controllers are compared over the same path (the closed loop waits for its legs and
    /// walks slower); `None` runs the whole duration.
    pub goal_x: Option<f64>,
    /// Longest run when a goal is set (s); the scenario's duration if `None`.
    pub time_limit: Option<f64>,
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
    /// Also runs every experiment's closed loop over the physics-backed servo bus
    /// ([`OverBus`]: the driver of `hexapod run` through a pty, lock step), seed by seed.
    pub over_bus: bool,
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
    /// When the body passed the experiment's goal (s), if it did: the traversal completed.
    pub time_to_goal: Option<f64>,
    /// The closed loop's events.
    pub touchdown: TouchdownTally,
    /// Touchdown detection scored against the simulator's truth ([`DetectionScore`]): the
    /// foot truth.
    pub detection: DetectionScore,
    /// The same against the support truth ([`trace::RunTrace::support_score`]).
    pub support_detection: DetectionScore,
    /// The holds (the decisions the motion follows) against the foot truth
    /// ([`trace::RunTrace::hold_score`]).
    pub hold_detection: DetectionScore,
    /// What the wire carried, for a run over the servo bus; `None` in the pure simulation.
    pub wire: Option<WireReport>,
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
    /// The closed loop's runs over the servo bus ([`PaperConfig::over_bus`]), ordered by
    /// experiment and seed; empty without it.
    pub over_bus: Vec<RunRecord>,
    /// Per experiment and controller: mean and worst of each metric over the seeds.
    pub summaries: Vec<ExperimentSummary>,
    /// Model vs simulated torques of the right-front leg in the flat walk.
    pub torque: TorqueComparison,
}

/// The two controllers, in report order.
pub const MODES: [ControllerMode; 2] = [ControllerMode::Stock, ControllerMode::ClosedLoop];

/// What one run yields.
type RunOut = (
    Conditions,
    MetricsReport,
    TouchdownTally,
    RunTrace,
    Option<f64>,
    Option<WireReport>,
);

/// How long a run may last and where it ends.
#[derive(Debug, Clone, Copy, Default)]
struct Course {
    /// Simulated time (s), replacing the scenario's, if given.
    duration: Option<f64>,
    /// End of the traversal (true body x, m), if any.
    goal_x: Option<f64>,
}

struct Job {
    experiment: usize,
    mode: ControllerMode,
    seed: u64,
    /// Over the servo bus instead of the pure simulation.
    over_bus: bool,
}

/// Runs `scenario` with `mode` and `seed` over `course`, recording the trace, in the pure
/// simulation or with the controller over the servo bus (`over_bus`).
fn run_one(
    scenario: &Scenario,
    mode: ControllerMode,
    seed: u64,
    course: Course,
    over_bus: bool,
    interrupt: &AtomicBool,
) -> Result<RunOut, String> {
    let mut s = scenario.clone();
    s.seed = seed;
    s.controller.mode = mode;
    if let Some(d) = course.duration {
        s.duration = d;
    }
    let built = s.build().map_err(|e| e.to_string())?;
    let stop = AtomicBool::new(false);
    let mut rec = TraceRecorder::default();
    let mut reached = None;
    let mut observe = |v: &runtime::TickView<'_>| {
        rec.push(v);
        if interrupt.load(Ordering::Relaxed) {
            stop.store(true, Ordering::Relaxed);
        }
        if let (Some(goal), Some(t), None) = (course.goal_x, v.truth, reached)
            && t.body.translation.vector.x >= goal
        {
            // The run loop stops before its next tick.
            reached = Some(v.time);
            stop.store(true, Ordering::Relaxed);
        }
    };
    let (metrics, data, wire) = if over_bus {
        let platform = OverBus::open(&built)?;
        let parts = built.run_parts(platform, None).map_err(|e| e.to_string())?;
        let out = runtime::run(parts, &stop, &mut observe).map_err(|e| e.to_string())?;
        (out.metrics, out.data, Some(out.platform.finish()))
    } else {
        let platform =
            SimPlatform::new(&built.model, &built.sim, &built.scene).map_err(|e| e.to_string())?;
        let parts = built.run_parts(platform, None).map_err(|e| e.to_string())?;
        let out = runtime::run(parts, &stop, &mut observe).map_err(|e| e.to_string())?;
        (out.metrics, out.data, None)
    };
    let counts = data.closed_loop().map(|c| *c.counts()).unwrap_or_default();
    let tally = TouchdownTally::from(&counts);
    Ok((
        built.conditions,
        metrics,
        tally,
        rec.finish(),
        reached,
        wire,
    ))
}

/// Runs every experiment with both controllers over the seeds, and the torque validation.
///
/// # Errors
/// [`ExperimentError`] naming the experiment, controller and seed of the first failure.
pub fn run_paper(config: &PaperConfig) -> Result<PaperResults, ExperimentError> {
    run_paper_with(config, &AtomicBool::new(false), &|_, _| {})
}

/// [`run_paper`], stopped early once `interrupt` is raised (Ctrl-C, SIGTERM: every run ends
/// at its next tick), calling `progress(finished, total)` as each run finishes (from the
/// worker threads).
///
/// # Errors
/// As [`run_paper`]; [`ExperimentError::Interrupted`] if `interrupt` was raised.
pub fn run_paper_with(
    config: &PaperConfig,
    interrupt: &AtomicBool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<PaperResults, ExperimentError> {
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
        for (field, v) in [("goal_x", e.goal_x), ("time_limit", e.time_limit)] {
            if let Some(v) = v
                && !(v.is_finite() && (field == "goal_x" || v > 0.0))
            {
                return Err(ExperimentError::Invalid {
                    field,
                    reason: format!("{}: {v} must be finite (and a time positive)", e.name),
                });
            }
        }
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
                    over_bus: false,
                });
            }
        }
    }
    if config.over_bus {
        for experiment in 0..config.experiments.len() {
            for &seed in &config.seeds {
                jobs.push(Job {
                    experiment,
                    mode: ControllerMode::ClosedLoop,
                    seed,
                    over_bus: true,
                });
            }
        }
    }
    // The torque walk runs alongside the experiments as one more job.
    enum Out {
        Run(Box<Result<RunOut, String>>),
        Walk(Box<Result<TorqueComparison, String>>),
    }
    let walk_job = jobs.len();
    let all: Vec<Option<&Job>> = jobs.iter().map(Some).chain([None]).collect();
    let outs = run_parallel(
        &all,
        config.threads,
        |job| match job {
            Some(j) => {
                let e = &config.experiments[j.experiment];
                let course = Course {
                    duration: config.duration.or(e.goal_x.and(e.time_limit)),
                    goal_x: e.goal_x,
                };
                Out::Run(Box::new(run_one(
                    &e.scenario,
                    j.mode,
                    j.seed,
                    course,
                    j.over_bus,
                    interrupt,
                )))
            }
            None => Out::Walk(Box::new(
                run_one(
                    &config.walk,
                    ControllerMode::Stock,
                    config.walk.seed,
                    Course {
                        duration: config.duration,
                        goal_x: None,
                    },
                    false,
                    interrupt,
                )
                .and_then(|(_, _, _, trace, _, _)| {
                    TorqueComparison::from_trace(&trace, config.walk.command.start)
                }),
            )),
        },
        progress,
    );
    if interrupt.load(Ordering::Relaxed) {
        return Err(ExperimentError::Interrupted);
    }
    let mut runs = Vec::with_capacity(jobs.len());
    let mut over_bus = Vec::new();
    let mut torque = None;
    for (k, out) in outs.into_iter().enumerate() {
        let fail = |message: String| {
            let (experiment, mode, seed) = match jobs.get(k) {
                Some(j) => (
                    format!(
                        "{}{}",
                        config.experiments[j.experiment].name,
                        if j.over_bus {
                            " over the servo bus"
                        } else {
                            ""
                        }
                    ),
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
                let (conditions, metrics, touchdown, trace, time_to_goal, wire) =
                    (*r).map_err(fail)?;
                let j = &jobs[k];
                let record = RunRecord {
                    experiment: j.experiment,
                    mode: j.mode,
                    seed: j.seed,
                    conditions,
                    tilt_rms: trace.tilt_rms(),
                    detection: trace.detection_score(),
                    support_detection: trace.support_score(),
                    hold_detection: trace.hold_score(),
                    time_to_goal,
                    metrics,
                    touchdown,
                    wire,
                    trace,
                };
                if j.over_bus {
                    over_bus.push(record);
                } else {
                    runs.push(record);
                }
            }
            Out::Walk(r) => {
                debug_assert_eq!(k, walk_job);
                torque = Some((*r).map_err(fail)?);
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
        over_bus,
        summaries,
        torque,
    })
}
