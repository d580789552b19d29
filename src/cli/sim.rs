//! `hexapod sim <scenario>`: a simulated run, end to end, with metrics, an MCAP log and plots.

use super::common::scenario_error;
use super::live::{self, LiveArgs};
use super::{CliError, interrupt, output};
use crate::recorder::DEFAULT_MAX_BYTES;
use crate::runtime::{self, Pacer, Run, TickView};
use crate::scenario::{BuiltScenario, ControllerMode, Scenario};
use clap::Args;
use hexapod_sim::SimPlatform;
use serde_json::json;
use std::net::SocketAddr;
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
    /// The live view and teleop.
    #[command(flatten)]
    pub live: LiveArgs,
    /// With --live: the pace, a factor of real time (2 = twice as fast).
    #[arg(long, value_name = "FACTOR", default_value_t = 1.0, requires = "live")]
    pub speed: f64,
}

/// A live simulated run: the server, teleop source and pace.
#[derive(Debug, Clone)]
pub struct LiveRun {
    /// Server address and teleop source.
    pub args: LiveArgs,
    /// Pace, a factor of real time.
    pub speed: f64,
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
    simulate_with(built, log, max_log_bytes, None, stop, |_| {}, observe)
}

/// [`simulate_with_budget`], served live if `live` is given: the log's channels on its
/// address, paced at its speed, and with teleop the scenario's command schedule replaced
/// by the teleop command for a run that lasts until `stop` (at most
/// [`crate::scenario::MAX_DURATION`]). `serving` is told the server's address before the
/// first tick.
///
/// # Errors
/// As [`simulate_with_budget`]; a live server or teleop source that cannot start.
pub fn simulate_with(
    built: &BuiltScenario,
    log: &Path,
    max_log_bytes: u64,
    live: Option<&LiveRun>,
    stop: &AtomicBool,
    serving: impl FnOnce(SocketAddr),
    mut observe: impl FnMut(&TickView<'_>),
) -> Result<runtime::RunOutcome<SimPlatform>, CliError> {
    let s = &built.scenario;
    let mut pacer = live
        .map(|l| Pacer::new(l.speed).map_err(CliError::invalid))
        .transpose()?;
    let platform = SimPlatform::new(&built.model, &built.sim, &built.scene)
        .map_err(|e| CliError::new("sim", e.to_string()))?;
    let mut recorder = built
        .recorder(log, &s.text)
        .map_err(|e| CliError::new("log", e.to_string()))?;
    recorder.set_max_bytes(max_log_bytes);
    let mut parts = built
        .run_parts(platform, None)
        .map_err(|e| CliError::new("controller", e.to_string()))?;
    let (session, teleop) = match live {
        Some(l) => {
            let limits = parts.controller.config().limits;
            let (session, teleop) = live::start(&l.args, &mut recorder, limits, &parts.walk)?;
            (Some(session), teleop)
        }
        None => (None, None),
    };
    parts.recorder = Some(recorder);
    if teleop.is_some() {
        parts.duration = crate::scenario::MAX_DURATION;
    }
    let run_error = |e: runtime::RunError| CliError::new(e.kind(), e.to_string());
    let mut run = Run::new(parts).map_err(run_error)?;
    if let Some(t) = teleop {
        run.set_teleop(t);
    }
    if let Some(s) = &session {
        serving(s.addr);
    }
    if let Some(p) = &mut pacer {
        p.restart();
    }
    let result = run.drive(stop, |v| {
        observe(v);
        if let Some(p) = &mut pacer {
            p.wait(v.time);
        }
    });
    let outcome = run.finish().map_err(run_error)?;
    drop(session);
    result.map(|()| outcome).map_err(run_error)
}

/// Runs `hexapod sim`.
///
/// # Errors
/// An unreadable or invalid scenario, or a failing run.
pub fn run(args: SimArgs) -> Result<(), CliError> {
    args.live.check()?;
    let live = if args.live.live {
        Pacer::new(args.speed).map_err(CliError::invalid)?;
        Some(LiveRun {
            args: args.live.clone(),
            speed: args.speed,
        })
    } else {
        None
    };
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
    let outcome = simulate_with(
        &built,
        &log,
        args.max_log_bytes,
        live.as_ref(),
        interrupt.flag(),
        |addr| {
            live::announce(addr);
            if args.live.teleop.is_some() {
                bar.set_length((crate::scenario::MAX_DURATION * 1000.0).round() as u64);
                bar.set_message(format!("{} (teleop; Ctrl-C ends)", scenario.name));
            }
        },
        |v| {
            bar.set_position((v.time * 1000.0).round() as u64);
            series.push(v);
        },
    )?;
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
        "saturated": outcome.saturated.names().collect::<Vec<_>>(),
    });
    if outcome.saturated.any() {
        eprintln!(
            "warning: the controller saturated the scenario's command at its limits ({}); \
             the log's /log says when and by how much",
            outcome.saturated.names().collect::<Vec<_>>().join(", ")
        );
    }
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
