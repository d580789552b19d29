//! `hexapod run --port PORT [--config robot.toml] [--scenario NAME|FILE]`: a session on the
//! robot ([`crate::hardware::run_hardware`]: stand up, walk, set the feet down, sit down)
//! with a progress spinner, its report printed as JSON and written to `report.json`. A run
//! ended by a servo fault exits non-zero naming the servo's ID and joint.

use super::CliError;
use super::common::scenario_error;
use super::dxl::{config_error, platform_error};
use super::live::{LiveArgs, LiveSession};
use crate::hardware::{
    DEFAULT_CONTROL_RATE, HardwareError, HardwareRun, POSE_TIME, RunPlan, SIT_HEIGHT, Walk,
    run_hardware_with,
};
use crate::scenario::{ControllerMode, Scenario};
use clap::Args;
use hexapod_core::gait::GaitKind;
use hexapod_core::terrain::{Flat, TerrainDesc, TerrainModel};
use hexapod_core::terrain_fit::FitMode;
use hexapod_core::{Command, ControllerConfig, Twist};
use hexapod_dxl::{Pacing, RobotConfig};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// `run` arguments.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Serial port (e.g. /dev/ttyUSB0, or the pty of `hexapod dxl emulate`); overrides the
    /// config's port.
    #[arg(long)]
    pub port: Option<String>,
    /// Robot configuration (TOML, `hexapod calibrate` writes one); default: the stock
    /// PhantomX (uncalibrated) at 1 Mbps on --port.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Run a scenario file, or a shipped one by name (e.g. `flat_walk`), as `hexapod sim`
    /// does: its command, controller (mode, touchdown, believed terrain, terrain fit,
    /// control rate), robot and odometry drift; its real terrain only goes into the log.
    /// Replaces --gait, --vx, --vy, --yaw-rate, --control-rate, --terrain-fit, --terrain.
    #[arg(long, value_name = "NAME|FILE")]
    pub scenario: Option<String>,
    /// The controller, `stock` or `closed_loop` (with its default settings, or the
    /// scenario's `[controller.touchdown]`); overrides the scenario's `controller.mode`.
    #[arg(long, value_name = "MODE")]
    pub controller: Option<ControllerMode>,
    /// Robot description (URDF); default the built-in PhantomX Mark II (or the scenario's
    /// `urdf`, which this replaces).
    #[arg(long, value_name = "FILE")]
    pub urdf: Option<PathBuf>,
    /// Gait: ripple, ripple-smooth, amble, amble-smooth, tripod or wave.
    #[arg(long, default_value = "tripod", conflicts_with = "scenario")]
    pub gait: String,
    /// Forward speed (m/s).
    #[arg(
        long,
        default_value_t = 0.04,
        allow_hyphen_values = true,
        conflicts_with = "scenario"
    )]
    pub vx: f64,
    /// Leftward speed (m/s).
    #[arg(
        long,
        default_value_t = 0.0,
        allow_hyphen_values = true,
        conflicts_with = "scenario"
    )]
    pub vy: f64,
    /// Yaw rate, counter-clockwise (rad/s).
    #[arg(
        long,
        default_value_t = 0.0,
        allow_hyphen_values = true,
        conflicts_with = "scenario"
    )]
    pub yaw_rate: f64,
    /// Walking time (s); 0 (the default) = until Ctrl-C. With --scenario: the run length
    /// (> 0 s, standing start included), replacing the scenario's `duration`.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Control rate (Hz).
    #[arg(long, default_value_t = DEFAULT_CONTROL_RATE, conflicts_with = "scenario")]
    pub control_rate: f64,
    /// Terrain compensation Q_ter: full, height_only or off.
    #[arg(long, default_value = "off", conflicts_with = "scenario")]
    pub terrain_fit: String,
    /// The terrain the controller believes it walks on: a TOML terrain description
    /// (`type = "ramp"`, `angle = 0.2`, ...; hexapod_core::terrain::TerrainDesc); default flat
    /// ground at height 0.
    #[arg(long, value_name = "FILE", conflicts_with = "scenario")]
    pub terrain: Option<PathBuf>,
    /// Do not pace the ticks by the wall clock: each tick starts when the last one ends.
    /// Only for lock-step emulators (simulated time advances one control period per goal
    /// SYNC_WRITE); never on a robot.
    #[arg(long)]
    pub no_pacing: bool,
    /// Time to stand up from the present pose (s).
    #[arg(long, default_value_t = POSE_TIME)]
    pub stand_time: f64,
    /// Time to sit down at the end (s).
    #[arg(long, default_value_t = POSE_TIME)]
    pub sit_time: f64,
    /// Body height of the sitting pose (m).
    #[arg(long, default_value_t = SIT_HEIGHT)]
    pub sit_height: f64,
    /// Directory for the MCAP log and report.json.
    #[arg(long, value_name = "DIR", default_value = "out/run")]
    pub out: PathBuf,
    /// Print only the JSON report (no progress).
    #[arg(long)]
    pub json: bool,
    /// No progress spinner.
    #[arg(long)]
    pub quiet: bool,
    /// The live view and teleop (on the robot, teleop runs within --duration; default
    /// until Ctrl-C).
    #[command(flatten)]
    pub live: LiveArgs,
}

fn invalid(name: &str, value: f64, expected: &str) -> CliError {
    CliError::invalid(format!(
        "--{name} = {value} is invalid: expected {expected}"
    ))
}

/// A failed hardware session as a CLI error: settings named by their flags, bus errors
/// by their kind (missing servos with the reset-to-ID-1 check), the log directory by its path.
fn hardware_error(e: HardwareError) -> CliError {
    match e {
        HardwareError::Setting {
            field,
            value,
            expected,
        } => invalid(&field.replace('_', "-"), value, &expected),
        HardwareError::SitHeight { height, source } => {
            CliError::invalid(format!("--sit-height = {height} m: {source}"))
                .with_details(json!({ "field": "sit_height", "value": height }))
        }
        HardwareError::Controller(e) => CliError::new("controller", e.to_string()),
        HardwareError::Scenario(e) => scenario_error(e),
        e @ HardwareError::Urdf { .. } => CliError::invalid(e.to_string()),
        HardwareError::MissingServos {
            source,
            reset_servo,
        } => {
            let err = platform_error(&source);
            let mut details = err.details.clone();
            details["reset_servo"] = json!(reset_servo);
            err.with_details(details)
        }
        HardwareError::Platform(e) => platform_error(&e),
        HardwareError::LogDir { path, source } => super::files::io_error(&path, &source),
        HardwareError::Log(e) => CliError::new("log", e.to_string()),
        HardwareError::Run(e) => CliError::new(e.kind(), e.to_string()),
        HardwareError::Live(e) => CliError::new("live", e),
    }
}

fn fit_mode(s: &str) -> Result<FitMode, CliError> {
    super::common::by_serde_name("--terrain-fit", s)
}

/// Reads a terrain description (TOML); relative heightmap paths are resolved against the
/// file's directory.
///
/// # Errors
/// An unreadable file, a description that does not parse (naming the field) or build.
pub fn load_terrain(path: &Path) -> Result<TerrainModel, CliError> {
    let name = path.display();
    let text = hexapod_core::input_file::read_text(path)
        .map_err(|e| CliError::new("io", format!("--terrain {name}: {e}")))?;
    let desc: TerrainDesc =
        toml::from_str(&text).map_err(|e| CliError::invalid(format!("--terrain {name}: {e}")))?;
    desc.build_in(path.parent().unwrap_or(Path::new(".")))
        .map_err(|e| CliError::invalid(format!("--terrain {name}: {e}")))
}

/// The [`HardwareRun`] of the command line.
///
/// # Errors
/// A missing port, an unreadable config or scenario, an unknown gait or fit mode, a
/// non-finite speed.
pub fn hardware_run(args: &RunArgs) -> Result<HardwareRun, CliError> {
    let mut config = match &args.config {
        Some(path) => RobotConfig::from_file(path).map_err(|e| config_error(&e))?,
        None => {
            let port = args
                .port
                .as_deref()
                .ok_or_else(|| CliError::invalid("--port is required when no --config is given"))?;
            RobotConfig::phantomx(port)
        }
    };
    if let Some(port) = &args.port {
        config.port.clone_from(port);
    }
    let plan = match &args.scenario {
        Some(name) => RunPlan::Scenario(Box::new(scenario_plan(args, name)?)),
        None => RunPlan::Walk(walk_plan(args)?),
    };
    Ok(HardwareRun {
        config,
        plan,
        urdf: args.urdf.clone(),
        stand_time: args.stand_time,
        sit_time: args.sit_time,
        sit_height: args.sit_height,
        pacing: if args.no_pacing {
            Pacing::Unpaced
        } else {
            Pacing::RealTime
        },
        log: args.out.join("run.mcap"),
    })
}

/// The scenario of `--scenario`, with `--controller` and `--duration` applied.
fn scenario_plan(args: &RunArgs, name: &str) -> Result<Scenario, CliError> {
    let mut scenario = Scenario::open(name).map_err(scenario_error)?;
    if let Some(mode) = args.controller {
        scenario.controller.mode = mode;
    }
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0 && d <= crate::scenario::MAX_DURATION) {
            let expected = format!(
                "with --scenario, a finite run length > 0 s and at most {} s",
                crate::scenario::MAX_DURATION
            );
            return Err(invalid("duration", d, &expected));
        }
        scenario.duration = d;
    }
    Ok(scenario)
}

/// The walk of the command-line settings.
fn walk_plan(args: &RunArgs) -> Result<Walk, CliError> {
    let gait: GaitKind = args
        .gait
        .parse()
        .map_err(|e| CliError::invalid(format!("--gait `{}`: {e}", args.gait)))?;
    for (name, v) in [
        ("vx", args.vx),
        ("vy", args.vy),
        ("yaw-rate", args.yaw_rate),
    ] {
        if !v.is_finite() {
            return Err(invalid(name, v, "a finite number"));
        }
    }
    let twist = Twist::new(args.vx, args.vy, args.yaw_rate);
    super::common::check_command(
        &Command {
            twist,
            gait: gait.gait(),
            ..Command::default()
        },
        &ControllerConfig::default().limits,
    )?;
    let duration = args.duration.unwrap_or(0.0);
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(invalid(
            "duration",
            duration,
            "a finite time ≥ 0 s (0 = until Ctrl-C)",
        ));
    }
    Ok(Walk {
        gait,
        twist,
        duration: (duration > 0.0).then_some(duration),
        control_rate: args.control_rate,
        fit: fit_mode(&args.terrain_fit)?,
        mode: args.controller.unwrap_or_default(),
        terrain: match &args.terrain {
            Some(path) => load_terrain(path)?,
            None => TerrainModel::Flat(Flat { height: 0.0 }),
        },
    })
}

/// Runs `hexapod run`. A run ended by a servo fault prints its report and exits with a
/// `servo_fault` error carrying the report.
///
/// # Errors
/// As [`hardware_run`] and [`crate::hardware::run_hardware`].
pub fn run(args: RunArgs) -> Result<(), CliError> {
    let hw = hardware_run(&args)?;
    args.live.check()?;
    let interrupt = super::interrupt::install();
    let stop = interrupt.flag();
    let bar = if args.quiet || args.json {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new_spinner();
        b.enable_steady_tick(Duration::from_millis(200));
        b
    };
    let mut session: Option<LiveSession> = None;
    let attach = |rec: &mut crate::recorder::Recorder,
                  limits: &hexapod_core::CommandLimits,
                  walk: &Command| {
        if !args.live.live {
            return Ok(None);
        }
        let (s, teleop) =
            super::live::start(&args.live, rec, *limits, walk).map_err(|e| e.message)?;
        super::live::announce(s.addr);
        session = Some(s);
        Ok(teleop)
    };
    let report = run_hardware_with(&hw, stop, attach, |v| {
        if v.data.any_ik_error() {
            bar.set_message(format!("t = {:.2} s  IK failure (targets held)", v.time));
        } else {
            bar.set_message(format!("t = {:.2} s  (Ctrl-C: sit down and stop)", v.time));
        }
    })
    .map_err(hardware_error)?;
    drop(session);
    bar.finish_and_clear();
    let value = json!(report);
    let path = args.out.join("report.json");
    write_report(&path, &value)?;
    super::output::line(&value)?;
    for c in &report.clamps {
        eprintln!(
            "warning: {} clamped into its limits in {} ticks (worst by {:.4} rad)",
            c.joint, c.count, c.worst
        );
    }
    match &report.fault {
        Some(f) => Err(CliError::new("servo_fault", f.clone()).with_details(value)),
        None => interrupt.check(),
    }
}

fn write_report(path: &Path, value: &serde_json::Value) -> Result<(), CliError> {
    super::files::write(path, format!("{value:#}\n"))
}
