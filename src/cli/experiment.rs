//! `hexapod experiment paper`: the paper's §V experiments (obstacle course, ramp climb) with
//! the stock and the closed-loop controller over N seeds, plus the torque validation of
//! Fig. 12, written to `docs/results.md` with its figures.

use super::{CliError, interrupt, output};
use crate::experiment::{self, Experiment, PaperConfig};
use crate::scenario::Scenario;
use clap::{Args, Subcommand};
use serde_json::json;
use std::path::PathBuf;

/// `experiment` subcommands.
#[derive(Debug, Subcommand)]
pub enum ExperimentCommand {
    /// Obstacle course and ramp climb, stock vs closed loop, over N seeds; writes
    /// `<out>/results.md` and `<out>/results/*.svg`.
    Paper(PaperArgs),
}

/// `experiment paper` arguments.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// Seeds 1..=N of every experiment.
    #[arg(long, default_value_t = 10)]
    pub seeds: u64,
    /// Directory of the report (`--out docs` regenerates the committed docs/results.md).
    #[arg(long, default_value = "out/experiment")]
    pub out: PathBuf,
    /// Worker threads (0: one per core); the results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Longest run of an experiment (s): each ends when the body has passed the obstacle
    /// (x = 0.8 m) or climbed onto the ramp (x = 0.9 m), so both controllers cover the same
    /// path.
    #[arg(long, default_value_t = 40.0)]
    pub time_limit: f64,
    /// Shortens every run to this simulated time (s) (a quick look; not the paper's runs).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Obstacle-course scenario (file or name in `scenarios/`).
    #[arg(long, default_value = "paper_obstacle")]
    pub obstacle: String,
    /// Ramp-climb scenario.
    #[arg(long, default_value = "paper_ramp")]
    pub ramp: String,
    /// Flat-walk scenario of the torque validation.
    #[arg(long, default_value = "flat_walk")]
    pub walk: String,
    /// Also runs each experiment's closed loop over the physics-backed servo bus: the
    /// Dynamixel driver of `hexapod run` through a pty to the emulator moved by the
    /// scenario's world (lock step), seed by seed, beside the pure simulation.
    #[arg(long)]
    pub over_bus: bool,
    /// Print the numbers as JSON.
    #[arg(long)]
    pub json: bool,
}

/// End of the obstacle traversal (true body x, m): the rear feet (about 0.15 m behind the
/// body centre) are then past the block's far edge (at most 0.50 m).
pub const OBSTACLE_GOAL: f64 = 0.8;
/// End of the ramp climb (true body x, m): with the start line at 0.35 m every foot is then
/// on the slope.
pub const RAMP_GOAL: f64 = 0.9;

fn load(arg: &str) -> Result<Scenario, CliError> {
    Scenario::open(arg).map_err(super::common::scenario_error)
}

/// The experiment configuration of `args`.
///
/// # Errors
/// An unreadable scenario or zero seeds.
pub fn config(args: &PaperArgs) -> Result<PaperConfig, CliError> {
    if args.seeds == 0 {
        return Err(CliError::invalid("--seeds 0: at least one seed"));
    }
    Ok(PaperConfig {
        experiments: vec![
            Experiment {
                name: "obstacle".to_owned(),
                title: "Obstacle course with an unmodelled block (§V-A, Fig. 14)".to_owned(),
                scenario: load(&args.obstacle)?,
                goal_x: Some(OBSTACLE_GOAL),
                time_limit: Some(args.time_limit),
            },
            Experiment {
                name: "ramp".to_owned(),
                title: "Ramp climb with the body kept horizontal (§V-B, Fig. 15, eq 58)".to_owned(),
                scenario: load(&args.ramp)?,
                goal_x: Some(RAMP_GOAL),
                time_limit: Some(args.time_limit),
            },
        ],
        walk: load(&args.walk)?,
        seeds: (1..=args.seeds).collect(),
        threads: args.threads,
        duration: args.duration,
        over_bus: args.over_bus,
    })
}

/// Runs `hexapod experiment`.
///
/// # Errors
/// A scenario, run or file error.
pub fn run(cmd: ExperimentCommand) -> Result<(), CliError> {
    let ExperimentCommand::Paper(args) = cmd;
    let config = config(&args)?;
    // A bar on a terminal (stderr), nothing when stderr is redirected or with --json.
    let bar = if args.json {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(0).with_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} experiment runs [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        )
    };
    let interrupt = interrupt::install();
    let outcome = experiment::run_paper_with(&config, interrupt.flag(), &|finished, total| {
        bar.set_length(total as u64);
        bar.set_position(finished as u64);
    });
    bar.finish_and_clear();
    let results = match outcome {
        Ok(r) => r,
        // Partial results would misstate the experiments: none are written.
        Err(experiment::ExperimentError::Interrupted) => return interrupt.check(),
        Err(e) => return Err(CliError::new("experiment", e.to_string())),
    };
    let files = experiment::report::write(&results, &config, &args.out)
        .map_err(|e| CliError::new("io", e))?;
    if args.json {
        let report = json!({
            "results": results,
            "markdown": files.markdown.display().to_string(),
            "figures": files.figures.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        });
        output::line(report)?;
    } else {
        output::text(experiment::report::markdown(&results, &config))?;
        output::line(format_args!("\nwrote {}", files.markdown.display()))?;
    }
    Ok(())
}
