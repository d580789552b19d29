//! The `hexapod` command line: one module per subcommand, each with a clap `Args` struct and
//! a `run` function. Output is JSON (one object, or one line per input line in batch mode);
//! failures print a JSON error object on stdout, a plain message on stderr, and exit non-zero.
//! Long runs end on SIGINT, SIGTERM or SIGHUP with their report and status 128 + the signal
//! ([`interrupt`]); a closed stdout ends a command quietly ([`output`]).

pub mod calibrate;
pub mod common;
pub mod dxl;
pub mod dxl_timing;
pub mod dynamics;
mod error;
pub mod experiment;
pub mod files;
pub mod gait;
#[cfg(feature = "gamepad")]
pub mod gamepad;
pub mod interrupt;
#[cfg(feature = "live")]
pub mod keyboard;
pub mod kinematics;
pub mod live;
pub mod log;
pub mod output;
pub mod physics_bus;
pub mod plot;
pub mod run;
pub mod sim;
pub mod sweep;
pub mod terrain_fit;
pub mod usage;

pub use error::CliError;

use clap::{Parser, Subcommand};

/// Terrain-aware control for 18-DOF hexapod robots (Zangrandi, Arrigoni, Braghin).
#[derive(Debug, Parser)]
#[command(name = "hexapod", version, about)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Leg forward and inverse kinematics (paper eqs 2-7, 38-40).
    #[command(subcommand)]
    Kinematics(kinematics::KinematicsCommand),
    /// Run a simulated scenario (TOML) end to end: metrics, MCAP log and plots.
    Sim(sim::SimArgs),
    /// Drive a PhantomX on its Dynamixel bus (or the emulator) with the simulator's
    /// controller: safe start, walk, safe stop; MCAP log.
    Run(run::RunArgs),
    /// Dynamixel AX-12A bus tools and the servo emulator.
    #[command(subcommand)]
    Dxl(dxl::DxlCommand),
    /// NUKE-style calibration (limits, neutral pose, directions) writing a robot config.
    Calibrate(calibrate::CalibrateArgs),
    /// Constrained dynamic model and torque estimation (paper eqs 35-57).
    #[command(subcommand)]
    Dynamics(dynamics::DynamicsCommand),
    /// Terrain compensation (paper §II-B, eqs 19-34): figure reproduction.
    #[command(subcommand)]
    TerrainFit(terrain_fit::TerrainFitCommand),
    /// Walk the kinematic controller over a terrain and write joint and foot trajectories
    /// (paper eqs 8-18).
    Gait(gait::GaitArgs),
    /// The paper's experiments (§V): stock vs closed loop over seeds, docs/results.md.
    #[command(subcommand)]
    Experiment(experiment::ExperimentCommand),
    /// A parameter sweep: a scenario run over a grid, list or random draws of its fields,
    /// on every core, one resumable row per run, with a summary.
    Sweep(sweep::SweepArgs),
    /// MCAP log tools: `recover` turns the remains of a killed run's log into a readable file.
    #[command(subcommand)]
    Log(log::LogCommand),
}

/// Runs a parsed command line.
///
/// # Errors
/// The command's [`CliError`].
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Kinematics(cmd) => kinematics::run(cmd),
        Command::Sim(args) => sim::run(args),
        Command::Run(args) => run::run(args),
        Command::Dxl(cmd) => dxl::run(cmd),
        Command::Calibrate(args) => calibrate::run(args),
        Command::Dynamics(cmd) => dynamics::run(cmd),
        Command::TerrainFit(cmd) => terrain_fit::run(cmd),
        Command::Gait(args) => gait::run(args),
        Command::Experiment(cmd) => experiment::run(cmd),
        Command::Sweep(args) => sweep::run(args),
        Command::Log(cmd) => log::run(cmd),
    }
}
