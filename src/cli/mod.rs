//! The `hexapod` command line: one module per subcommand, each with a clap `Args` struct and
//! a `run` function. Output is JSON (one object, or one line per input line in batch mode);
//! failures print a JSON error object on stdout, a plain message on stderr, and exit non-zero.

pub mod common;
mod error;
pub mod gait;
pub mod kinematics;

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
    /// Walk the kinematic controller over a terrain and write joint and foot trajectories
    /// (paper eqs 8-18).
    Gait(gait::GaitArgs),
}

/// Runs a parsed command line.
///
/// # Errors
/// The command's [`CliError`].
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Kinematics(cmd) => kinematics::run(cmd),
        Command::Gait(args) => gait::run(args),
    }
}
