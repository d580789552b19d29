//! `hexapod sim <scenario>`: a simulated run, end to end, with metrics, an MCAP log and plots.

use super::common::scenario_error;
use super::{CliError, interrupt, output};
use crate::recorder::DEFAULT_MAX_BYTES;
use crate::runtime::{self, TickView};
use crate::scenario::{BuiltScenario, ControllerMode, Scenario};
use clap::Args;
use hexapod_sim::SimPlatform;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// `sim` arguments.
#[derive(Debug, Args)]
pub struct SimArgs {
    /// Scenario file, or the name of one in `scenarios/` (e.g. `flat_walk`).
    pub scenario: String,
    /// Print the metrics as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Directory for the artifacts (MCAP log, metrics.json, plots); default `out/<name>`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// The controller, overriding the scenario's `controller.mode`: `stock` or
    /// `closed_loop`.
    #[arg(long, value_name = "MODE")]
    pub controller: Option<ControllerMode>,
    /// Log-size budget (bytes): the run stops with a `log` error naming it once the MCAP log
    /// holds this much (the log is finished).
    #[arg(long, value_name = "BYTES", default_value_t = DEFAULT_MAX_BYTES)]
    pub max_log_bytes: u64,
}

/// One simulated run of a built scenario, writing the log to `log` (with the default
/// log-size budget) and observing each tick.
///
/// # Errors
/// A simulator, controller or log failure.
pub fn simulate(
    built: &BuiltScenario,
    log: &Path,
    stop: &AtomicBool,
    observe: impl FnMut(&TickView<'_>),
) -> Result<runtime::RunOutcome<SimPlatform>, CliError> {
    simulate_with_budget(built, log, DEFAULT_MAX_BYTES, stop, observe)
}

/// [`simulate`] with a log-size budget of `max_log_bytes`.
///
/// # Errors
/// A simulator, controller or log failure; a `log` error once the log reaches its budget.
pub fn simulate_with_budget(
    built: &BuiltScenario,
    log: &Path,
    max_log_bytes: u64,
    stop: &AtomicBool,
    observe: impl FnMut(&TickView<'_>),
) -> Result<runtime::RunOutcome<SimPlatform>, CliError> {
    let s = &built.scenario;
    let platform = SimPlatform::new(&built.model, &built.sim, &built.scene)
        .map_err(|e| CliError::new("sim", e.to_string()))?;
    let mut recorder = built
        .recorder(log, &s.text)
        .map_err(|e| CliError::new("log", e.to_string()))?;
    recorder.set_max_bytes(max_log_bytes);
    let parts = built
        .run_parts(platform, Some(recorder))
        .map_err(|e| CliError::new("controller", e.to_string()))?;
    runtime::run(parts, stop, observe).map_err(|e| CliError::new(e.kind(), e.to_string()))
}

/// Runs `hexapod sim`.
///
/// # Errors
/// An unreadable or invalid scenario, or a failing run.
pub fn run(args: SimArgs) -> Result<(), CliError> {
    let mut scenario = Scenario::open(&args.scenario).map_err(scenario_error)?;
    if let Some(mode) = args.controller {
        scenario.controller.mode = mode;
    }
    let built = scenario.build().map_err(scenario_error)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    super::files::create_dir(&out)?;
    let log = out.join(format!("{}.mcap", scenario.name));
    let interrupt = interrupt::install();
    let bar = if args.quiet || args.json {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new((scenario.duration * 1000.0).round() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} {msg} [{bar:40}] {pos}/{len} ms sim time ({elapsed}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(scenario.name.clone());
        b
    };
    let mut series = super::plot::Series::default();
    let outcome = simulate_with_budget(&built, &log, args.max_log_bytes, interrupt.flag(), |v| {
        bar.set_position((v.time * 1000.0).round() as u64);
        series.push(v);
    })?;
    bar.finish_and_clear();
    let plot = out.join("body.svg");
    series
        .plot_body(&plot, &scenario.name)
        .map_err(|e| CliError::new("plot", format!("{}: {e}", plot.display())))?;
    let m = &outcome.metrics;
    let report = json!({
        "scenario": scenario.name,
        "seed": scenario.seed,
        "controller": scenario.controller.mode.name(),
        "metrics": m,
        "log": log.display().to_string(),
        "plot": plot.display().to_string(),
        "interrupted": outcome.interrupted,
    });
    let metrics_file = out.join("metrics.json");
    super::files::write(&metrics_file, format!("{report:#}\n"))?;
    if args.json {
        output::line(report)?;
    } else {
        output::line(format_args!(
            "scenario {} ({}), seed {}, {} controller",
            scenario.name,
            scenario.description,
            scenario.seed,
            scenario.controller.mode.name()
        ))?;
        output::text(m.table())?;
        output::line(format_args!(
            "log: {}\nplot: {}",
            log.display(),
            plot.display()
        ))?;
        if outcome.interrupted {
            output::line("(interrupted)")?;
        }
    }
    // A signal, even one that came after the last tick, ends with its status.
    interrupt.check()
}
