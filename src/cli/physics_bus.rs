//! `hexapod dxl emulate --scenario NAME|FILE`: the AX-12A emulator with the scenario's
//! simulated world behind it ([`crate::physics_bus`]). Prints the port, serves until the
//! client switches every servo off (or a signal, or `--seconds`), then writes the world's
//! truth metrics (`DIR/metrics.json`) and its MCAP log (`DIR/<name>.mcap`) and prints the
//! report.

use super::common::scenario_error;
use super::dxl::{EmulateArgs, config_error};
use super::{CliError, files, interrupt};
use crate::physics_bus::{Pacing, PhysicsBus, PhysicsBusOptions};
use crate::scenario::Scenario;
use hexapod_dxl::RobotConfig;
use hexapod_dxl::emulator::EmulatorOptions;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// How long a released bus must hear nothing before the run ends.
const QUIET: Duration = Duration::from_secs(1);

/// How often the command looks at the bus and the signal flag.
const POLL: Duration = Duration::from_millis(20);

/// Runs `dxl emulate` with `--scenario`.
///
/// # Errors
/// An invalid scenario, option or config, a world that failed while serving, or a file that
/// cannot be written.
pub fn emulate(a: EmulateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let name = a.scenario.as_deref().unwrap_or_default();
    let mut scenario = Scenario::open(name).map_err(scenario_error)?;
    if let Some(seed) = a.seed {
        scenario.seed = seed;
    }
    if let Some(s) = a.seconds
        && !(s.is_finite() && s > 0.0)
    {
        return Err(CliError::invalid(format!("--seconds {s} must be > 0")));
    }
    let built = scenario.build().map_err(scenario_error)?;
    let robot = match &a.config {
        Some(path) => RobotConfig::from_file(path).map_err(|e| config_error(&e))?,
        None => RobotConfig::phantomx(""),
    };
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}-bus", scenario.name)));
    files::create_dir(&dir)?;
    let log = dir.join(format!("{}.mcap", scenario.name));
    let pacing = if a.lock_step {
        Pacing::LockStep { period: a.period }
    } else {
        Pacing::RealTime
    };
    let options = PhysicsBusOptions {
        pacing,
        robot,
        emulator: EmulatorOptions {
            baud: a.baud,
            ..EmulatorOptions::default()
        },
        log: Some(log),
    };
    let bus =
        PhysicsBus::spawn(&built, options).map_err(|e| CliError::new("emulator", e.to_string()))?;
    let ids = bus
        .emulator()
        .lock()
        .servos()
        .iter()
        .map(|s| s.id())
        .collect::<Vec<_>>();
    writeln!(
        out,
        "{}",
        json!({"port": bus.port_name(), "baud": a.baud, "ids": ids,
               "scenario": scenario.name, "lock_step": a.lock_step})
    )?;
    out.flush()?;
    let start = Instant::now();
    let interrupt = interrupt::install();
    // Released (every servo switched off) ends the run once the client has gone quiet: a
    // driver still reads after its sit-down (the last pose, the reset check).
    let mut heard = (bus.emulator().stats().instructions, Instant::now());
    while interrupt.raised().is_none()
        && a.seconds.is_none_or(|s| start.elapsed().as_secs_f64() < s)
    {
        let instructions = bus.emulator().stats().instructions;
        if instructions != heard.0 {
            heard = (instructions, Instant::now());
        }
        if bus.released() && heard.1.elapsed() >= QUIET {
            break;
        }
        std::thread::sleep(POLL);
    }
    let state = bus.state();
    let (metrics, log) = bus
        .finish()
        .map_err(|e| CliError::new("sim", e.to_string()))?;
    let report = json!({
        "scenario": scenario.name,
        "seed": scenario.seed,
        "metrics": metrics,
        "log": log.map(|p| p.display().to_string()),
        "interrupted": interrupt.raised().is_some(),
        "goal_writes": state.goal_writes,
    });
    files::write(&dir.join("metrics.json"), format!("{report:#}\n"))?;
    writeln!(out, "{report}")?;
    interrupt.check()
}
