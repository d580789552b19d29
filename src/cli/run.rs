//! `hexapod run --port PORT [--config robot.toml]`: the controller and run loop of the
//! simulator ([`crate::runtime::run`]) driving a PhantomX on its Dynamixel bus (or the
//! emulator of `hexapod dxl emulate`).
//!
//! Sequence (the start and stop of NUKE and hexapod_ros: move from the read pose to the
//! stance, sit down and torque off at the end):
//! 1. open the bus and ping every servo ([`DxlPlatform::check_servos`]) before the output
//!    directory is created or anything moves (a port that is not this robot's bus, e.g.
//!    `/dev/null`, fails here; missing servos run the reset-to-ID-1 check and the error
//!    names the lost joints);
//! 2. safe start ([`DxlPlatform::safe_start`]): read the present pose, then move to the
//!    model's neutral stance along a smoothstep;
//! 3. the run loop with the walking command; with `--duration` the robot is told to stop at
//!    that time and the loop runs one more gait cycle so every foot is set down;
//! 4. the loop ends at the duration, on Ctrl-C, or when the fault policy
//!    ([`hexapod_dxl::fault`]) names a servo: an alarm (overload, overheating, input
//!    voltage) at once, a servo that stops answering after
//!    [`FaultPolicy::missed_reads`](hexapod_dxl::FaultPolicy) consecutive missed reads; the
//!    fault is logged (MCAP `/log`) and `hexapod run` exits non-zero naming the servo's ID
//!    and joint;
//! 5. safe stop ([`DxlPlatform::safe_stop`]): sit down, torque off on all 18, read back;
//!    after a fault [`DxlPlatform::fault_stop`], the same at a bounded joint speed.
//!
//! Targets clamped into the joint limits are counted per joint and reported (never silent).
//! The MCAP log is the simulator's, with the controller's body estimate as the body pose
//! (hardware has no ground truth).

use super::CliError;
use super::dxl::{config_error, platform_error};
use crate::recorder::Recorder;
use crate::runtime::{self, Observe, RunParts, TickView, Truth};
use clap::Args;
use hexapod_core::gait::GaitKind;
use hexapod_core::terrain::{Flat, TerrainDesc, TerrainModel};
use hexapod_core::terrain_fit::{FitMode, Solver, TerrainFit};
use hexapod_core::{
    Command, Controller, ControllerConfig, Feedback, HexapodModel, JointTargets, Platform, Stance,
    Twist,
};
use hexapod_dxl::bus::{BusStats, wire_time};
use hexapod_dxl::config::joint_name;
use hexapod_dxl::platform::{ResetServo, StopReport};
use hexapod_dxl::{DxlPlatform, PlatformError, RobotConfig};
use serde::Serialize;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

/// The PhantomX Mark II URDF embedded in the log.
const PHANTOMX_URDF: &str = include_str!("../../robots/phantomx_mk2.urdf");

/// Body height SP_z of the sitting pose (m) [assumption: the coxa plane 35 mm over the
/// ground puts the PhantomX body plates on the floor, feet at the stance radius].
pub const SIT_HEIGHT: f64 = 0.035;

/// Control ticks the loop stands before walking, so that its first targets show the step
/// from the safe-start pose into the controller's stance ([`HardwareReport::first_step`]).
const STAND_TICKS: f64 = 2.0;

/// "Until Ctrl-C": a run length no one reaches (s).
const FOREVER: f64 = 1e9;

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
    /// Gait: ripple, ripple-smooth, amble, amble-smooth, tripod or wave.
    #[arg(long, default_value = "tripod")]
    pub gait: String,
    /// Forward speed (m/s).
    #[arg(long, default_value_t = 0.04, allow_hyphen_values = true)]
    pub vx: f64,
    /// Leftward speed (m/s).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub vy: f64,
    /// Yaw rate, counter-clockwise (rad/s).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub yaw_rate: f64,
    /// Walking time (s); 0 = until Ctrl-C.
    #[arg(long, default_value_t = 0.0)]
    pub duration: f64,
    /// Control rate (Hz).
    #[arg(long, default_value_t = 50.0)]
    pub control_rate: f64,
    /// Terrain compensation Q_ter: full, height_only or off.
    #[arg(long, default_value = "off")]
    pub terrain_fit: String,
    /// The terrain the controller believes it walks on: a TOML terrain description
    /// (`type = "ramp"`, `angle = 0.2`, ...; hexapod_core::terrain::TerrainDesc); default flat
    /// ground at height 0.
    #[arg(long, value_name = "FILE")]
    pub terrain: Option<PathBuf>,
    /// Time to stand up from the present pose (s).
    #[arg(long, default_value_t = 2.0)]
    pub stand_time: f64,
    /// Time to sit down at the end (s).
    #[arg(long, default_value_t = 2.0)]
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
}

/// Everything a hardware run needs (the library form of [`RunArgs`]).
#[derive(Clone, Debug)]
pub struct HardwareRun {
    /// The robot on its bus.
    pub config: RobotConfig,
    /// The gait.
    pub gait: GaitKind,
    /// The walking velocity.
    pub twist: Twist,
    /// Walking time (s); `None` = until the stop flag.
    pub duration: Option<f64>,
    /// Control rate (Hz).
    pub control_rate: f64,
    /// Terrain compensation mode.
    pub fit: FitMode,
    /// The terrain the controller believes in (the robot starts at the origin on it).
    pub terrain: TerrainModel,
    /// Safe-start interpolation time (s).
    pub stand_time: f64,
    /// Safe-stop interpolation time (s).
    pub sit_time: f64,
    /// Body height of the sitting pose (m).
    pub sit_height: f64,
    /// MCAP log path.
    pub log: PathBuf,
}

/// How often one joint's target was clamped into its limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointClamps {
    /// The joint (`lf.coxa`, ...).
    pub joint: String,
    /// Ticks in which its target was clamped.
    pub count: u64,
    /// Largest |requested − applied| (rad).
    pub worst: f64,
}

/// Bus traffic per control tick (one read + one write), as the host counted it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TickTraffic {
    /// Ticks counted.
    pub ticks: u64,
    /// Mean bytes per tick, both directions.
    pub mean_bytes: f64,
    /// Most bytes in one tick.
    pub max_bytes: u64,
    /// Fewest bytes in one tick.
    pub min_bytes: u64,
    /// Packets per tick (mean, retries included).
    pub mean_packets: f64,
    /// Retried transactions in all ticks.
    pub retries: u64,
    /// Wire time of the mean bytes at the line baud, 10 bits per byte (s).
    pub wire_time: f64,
    /// Mean wall-clock time from the start of a read to the end of the write (s): wire
    /// time plus servo reply delays plus host and adapter latency.
    pub mean_io_time: f64,
    /// Longest such time (s).
    pub max_io_time: f64,
}

/// The outcome of a hardware run.
#[derive(Clone, Debug, Serialize)]
pub struct HardwareReport {
    /// Control ticks run by the loop.
    pub ticks: u64,
    /// Run time of the loop (s).
    pub duration: f64,
    /// Why the loop ended: `duration`, `interrupt` or `fault`.
    pub stopped_by: &'static str,
    /// The platform's fault, if one ended the run.
    pub fault: Option<String>,
    /// The servos whose fault ended the run ([`hexapod_dxl::fault`]); the others then sat
    /// down at a bounded speed ([`DxlPlatform::fault_stop`]).
    pub faulty_servos: Vec<FaultyServo>,
    /// Largest |measured − neutral| joint angle after the safe start (rad).
    pub stand_error: f64,
    /// Largest |first loop target − neutral| joint angle (rad), from a standing tick: the
    /// step from the safe-start pose into the controller's initial stance (zero on flat
    /// ground; on a `--terrain` the controller stands its feet on the terrain, which the
    /// safe start does not).
    pub first_step: f64,
    /// Joints whose targets were clamped (only those clamped at least once).
    pub clamps: Vec<JointClamps>,
    /// Per-tick bus traffic.
    pub traffic: TickTraffic,
    /// Ticks whose deadline had already passed.
    pub overruns: u64,
    /// Ticks in which some leg's IK failed (targets held).
    pub ik_failures: u32,
    /// Joints with torque off read back after the safe stop, and those unconfirmed.
    pub torque_off: usize,
    /// Joints whose torque state could not be read back.
    pub torque_unconfirmed: Vec<String>,
    /// A servo found reset to ID 1 (checked when a servo was lost).
    pub reset_servo: Option<ResetServoReport>,
    /// The MCAP log.
    pub log: PathBuf,
}

/// A servo named by the fault policy.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct FaultyServo {
    /// Its ID.
    pub id: u8,
    /// Its joint (`rm.femur`, ...).
    pub joint: String,
}

/// [`ResetServo`] for the report.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ResetServoReport {
    /// Joints whose configured servo no longer answers.
    pub lost: Vec<String>,
    /// True if ID 1 is also configured and the two now collide.
    pub collision: bool,
}

impl From<ResetServo> for ResetServoReport {
    fn from(r: ResetServo) -> Self {
        ResetServoReport {
            lost: r.lost,
            collision: r.collision,
        }
    }
}

/// [`DxlPlatform`] with per-tick accounting: clamped targets per joint and bus bytes from the
/// start of each read to the end of the following write.
struct Metered {
    inner: DxlPlatform,
    clamps: [(u64, f64); 18],
    mark: BusStats,
    read_start: Instant,
    io_time: f64,
    traffic: TickTraffic,
    bytes: u64,
    packets: u64,
}

impl Metered {
    fn new(inner: DxlPlatform) -> Self {
        Metered {
            inner,
            clamps: [(0, 0.0); 18],
            mark: BusStats::default(),
            read_start: Instant::now(),
            io_time: 0.0,
            traffic: TickTraffic {
                min_bytes: u64::MAX,
                ..TickTraffic::default()
            },
            bytes: 0,
            packets: 0,
        }
    }

    fn traffic(&self) -> TickTraffic {
        let mut t = self.traffic;
        let n = t.ticks.max(1) as f64;
        t.mean_bytes = self.bytes as f64 / n;
        t.mean_packets = self.packets as f64 / n;
        t.mean_io_time = self.io_time / n;
        if t.ticks == 0 {
            t.min_bytes = 0;
        }
        let per_byte = wire_time(1, self.inner.config().baud).as_secs_f64();
        t.wire_time = t.mean_bytes * per_byte;
        t
    }
}

impl Platform for Metered {
    type Error = PlatformError;

    fn read(&mut self) -> Result<Feedback, PlatformError> {
        self.mark = self.inner.bus().stats();
        self.read_start = Instant::now();
        self.inner.read()
    }

    fn write(&mut self, targets: &JointTargets) -> Result<(), PlatformError> {
        self.inner.write(targets)?;
        for c in self.inner.clamps() {
            let (count, worst) = &mut self.clamps[c.joint];
            *count += 1;
            *worst = worst.max((c.requested - c.applied).abs());
        }
        let tick = self.inner.bus().stats().since(&self.mark);
        let io = self.read_start.elapsed().as_secs_f64();
        self.io_time += io;
        let t = &mut self.traffic;
        t.ticks += 1;
        t.max_io_time = t.max_io_time.max(io);
        t.max_bytes = t.max_bytes.max(tick.bytes());
        t.min_bytes = t.min_bytes.min(tick.bytes());
        t.retries += tick.retries;
        self.bytes += tick.bytes();
        self.packets += tick.packets;
        Ok(())
    }

    fn advance(&mut self, dt: f64) -> Result<(), PlatformError> {
        self.inner.advance(dt)
    }
}

impl Observe for Metered {
    fn truth(&self) -> Option<Truth> {
        self.inner.truth()
    }

    fn fault(&self) -> Option<String> {
        self.inner.fault()
    }
}

/// The fastest control rate (Hz): one bus exchange of all 18 servos per tick.
pub const MAX_CONTROL_RATE: f64 = 1000.0;

/// The longest safe start or safe stop (s): the sit-down after Ctrl-C takes this long.
pub const MAX_POSE_TIME: f64 = 60.0;

fn invalid(name: &str, value: f64, expected: &str) -> CliError {
    CliError::invalid(format!(
        "--{name} = {value} is invalid: expected {expected}"
    ))
}

/// The sitting pose: the neutral feet radius at body height `height` (rad, leg-major).
///
/// # Errors
/// The pose is not reachable within the joint limits.
pub fn sitting_pose(model: &HexapodModel, height: f64) -> Result<[f64; 18], CliError> {
    let stance = Stance {
        body_height: height,
        ..*model.stance()
    };
    let sit = model.with_stance(stance).map_err(|e| {
        CliError::invalid(format!("--sit-height = {height} m: {e}"))
            .with_details(json!({ "field": "sit_height", "value": height }))
    })?;
    Ok(sit.neutral_joints().to_array())
}

/// Runs the robot: safe start, the run loop, safe stop. `stop` ends the run (Ctrl-C);
/// `observe` sees each loop tick.
///
/// # Errors
/// A port, bus, controller or log failure, or an invalid setting. After a failure inside the
/// loop the safe stop is still attempted.
pub fn run_hardware(
    run: &HardwareRun,
    stop: &AtomicBool,
    mut observe: impl FnMut(&TickView<'_>),
) -> Result<HardwareReport, CliError> {
    if !(run.control_rate.is_finite() && run.control_rate > 0.0) {
        return Err(invalid(
            "control-rate",
            run.control_rate,
            "a finite rate > 0 Hz",
        ));
    }
    if run.control_rate > MAX_CONTROL_RATE {
        return Err(invalid(
            "control-rate",
            run.control_rate,
            &format!("at most {MAX_CONTROL_RATE} Hz"),
        ));
    }
    // Checked before the bus is touched; a longer stand or sit would outlast Ctrl-C.
    for (name, t) in [("stand-time", run.stand_time), ("sit-time", run.sit_time)] {
        if !(t.is_finite() && t > 0.0 && t <= MAX_POSE_TIME) {
            return Err(invalid(
                name,
                t,
                &format!("a finite time > 0 s and at most {MAX_POSE_TIME} s"),
            ));
        }
    }
    if let Some(d) = run.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(invalid(
            "duration",
            d,
            "a finite time > 0 s (0 = until Ctrl-C)",
        ));
    }
    let model = HexapodModel::phantomx();
    let standing = model.neutral_joints().to_array();
    let sit = sitting_pose(&model, run.sit_height)?;
    let controller = Controller::new(ControllerConfig::default())
        .map_err(|e| CliError::new("controller", e.to_string()))?;
    let fit = TerrainFit::for_model(&model, run.fit, Solver::default())
        .map_err(|e| CliError::new("terrain_fit", e.to_string()))?;
    // The port is checked (opened, every servo pinged) before anything is created or moves.
    let mut dxl = DxlPlatform::open(run.config.clone()).map_err(|e| platform_error(&e))?;
    dxl.check_servos()
        .map_err(|e| missing_servos(&mut dxl, &e))?;
    if let Some(parent) = run.log.parent() {
        super::files::create_dir(parent)?;
    }
    let stood = dxl
        .safe_start(&standing, run.stand_time, run.control_rate)
        .map_err(|e| missing_servos(&mut dxl, &e))?;
    let stand_error = max_difference(&stood.position, &standing);
    let metadata = BTreeMap::from([
        ("platform".to_owned(), "dynamixel".to_owned()),
        ("port".to_owned(), run.config.port.clone()),
        ("robot_config".to_owned(), run.config.to_toml()),
        ("gait".to_owned(), run.gait.name().to_owned()),
        (
            "hexapod_version".to_owned(),
            env!("CARGO_PKG_VERSION").to_owned(),
        ),
    ]);
    let mut recorder = Recorder::create(&run.log, &model, PHANTOMX_URDF, metadata)
        .map_err(|e| CliError::new("log", e.to_string()))?;
    recorder.record_terrain(&run.terrain, [-1.0, -1.0], [1.0, 1.0], 0.02);
    let walk = Command {
        twist: run.twist,
        gait: run.gait.gait(),
        ..Command::default()
    };
    let settle = walk.gait.cycle_time();
    let mut first_step = None;
    let outcome = runtime::run(
        RunParts {
            model: model.clone(),
            controller,
            fit,
            believed: std::sync::Arc::new(run.terrain.clone()),
            walk,
            start: STAND_TICKS / run.control_rate,
            stop: run.duration.map(|d| d + STAND_TICKS / run.control_rate),
            duration: run
                .duration
                .map_or(FOREVER, |d| STAND_TICKS / run.control_rate + d + settle),
            control_rate: run.control_rate,
            drift: runtime::OdometryDrift::default(),
            platform: Metered::new(dxl),
            recorder: Some(recorder),
        },
        stop,
        |v| {
            if first_step.is_none() {
                first_step = Some(max_difference(&v.data.targets().position, &standing));
            }
            observe(v);
        },
    );
    let outcome = match outcome {
        Ok(o) => o,
        Err(e) => {
            // The platform moved into the loop is gone; sit down on a fresh connection.
            if let Ok(mut p) = DxlPlatform::open(run.config.clone()) {
                let _ = p.safe_stop(&sit, run.sit_time, run.control_rate);
            }
            return Err(CliError::new("run", e.to_string()));
        }
    };
    let mut platform = outcome.platform;
    let lost = platform.inner.faults().iter().any(Option::is_some);
    let faulty: Vec<FaultyServo> = platform
        .inner
        .servo_faults()
        .iter()
        .map(|f| FaultyServo {
            id: f.id,
            joint: joint_name(f.joint),
        })
        .collect();
    let stopped: StopReport = if faulty.is_empty() {
        platform
            .inner
            .safe_stop(&sit, run.sit_time, run.control_rate)
    } else {
        platform
            .inner
            .fault_stop(&sit, run.sit_time, run.control_rate)
    }
    .map_err(|e| platform_error(&e))?;
    let reset_servo = if lost {
        platform
            .inner
            .detect_reset_servo()
            .map_err(|e| platform_error(&e))?
            .map(ResetServoReport::from)
    } else {
        None
    };
    let clamps = platform
        .clamps
        .iter()
        .enumerate()
        .filter(|(_, (n, _))| *n > 0)
        .map(|(k, &(count, worst))| JointClamps {
            joint: joint_name(k),
            count,
            worst,
        })
        .collect();
    let stopped_by = if outcome.fault.is_some() {
        "fault"
    } else if outcome.interrupted {
        "interrupt"
    } else {
        "duration"
    };
    Ok(HardwareReport {
        ticks: outcome.ticks,
        duration: outcome.ticks as f64 / run.control_rate,
        stopped_by,
        fault: outcome.fault,
        faulty_servos: faulty,
        stand_error,
        first_step: first_step.unwrap_or(0.0),
        clamps,
        traffic: platform.traffic(),
        overruns: platform.inner.overruns(),
        ik_failures: outcome.metrics.ik_failures,
        torque_off: stopped.torque_off,
        torque_unconfirmed: stopped.unconfirmed,
        reset_servo,
        log: outcome.log.unwrap_or_else(|| run.log.clone()),
    })
}

/// A platform error before the loop as a CLI error; missing servos come with the result of
/// the reset-to-ID-1 check.
fn missing_servos(dxl: &mut DxlPlatform, e: &PlatformError) -> CliError {
    let err = platform_error(e);
    if !matches!(e, PlatformError::MissingServos { .. }) {
        return err;
    }
    let reset = dxl.detect_reset_servo().ok().flatten();
    let mut details = err.details.clone();
    details["reset_servo"] = json!(reset.map(ResetServoReport::from));
    err.with_details(details)
}

fn max_difference(a: &[f64; 18], b: &[f64; 18]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn fit_mode(s: &str) -> Result<FitMode, CliError> {
    match s {
        "full" => Ok(FitMode::Full),
        "height_only" | "height-only" => Ok(FitMode::HeightOnly),
        "off" => Ok(FitMode::Off),
        _ => Err(CliError::invalid(format!(
            "--terrain-fit `{s}`: expected full, height_only or off"
        ))),
    }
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
/// A missing port, an unreadable config, an unknown gait or fit mode, a non-finite speed.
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
    super::common::check_command(
        &Command {
            twist: Twist::new(args.vx, args.vy, args.yaw_rate),
            gait: gait.gait(),
            ..Command::default()
        },
        &ControllerConfig::default().limits,
    )?;
    if !(args.duration.is_finite() && args.duration >= 0.0) {
        return Err(invalid(
            "duration",
            args.duration,
            "a finite time ≥ 0 s (0 = until Ctrl-C)",
        ));
    }
    Ok(HardwareRun {
        config,
        gait,
        twist: Twist::new(args.vx, args.vy, args.yaw_rate),
        duration: (args.duration > 0.0).then_some(args.duration),
        control_rate: args.control_rate,
        fit: fit_mode(&args.terrain_fit)?,
        terrain: match &args.terrain {
            Some(path) => load_terrain(path)?,
            None => TerrainModel::Flat(Flat { height: 0.0 }),
        },
        stand_time: args.stand_time,
        sit_time: args.sit_time,
        sit_height: args.sit_height,
        log: args.out.join("run.mcap"),
    })
}

/// Runs `hexapod run`. A run ended by a servo fault prints its report and exits with a
/// `servo_fault` error carrying the report.
///
/// # Errors
/// As [`hardware_run`] and [`run_hardware`].
pub fn run(args: RunArgs) -> Result<(), CliError> {
    let hw = hardware_run(&args)?;
    let interrupt = super::interrupt::install();
    let stop = interrupt.flag();
    let bar = if args.quiet || args.json {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new_spinner();
        b.enable_steady_tick(Duration::from_millis(200));
        b
    };
    let report = run_hardware(&hw, stop, |v| {
        if v.data.any_ik_error() {
            bar.set_message(format!("t = {:.2} s  IK failure (targets held)", v.time));
        } else {
            bar.set_message(format!("t = {:.2} s  (Ctrl-C: sit down and stop)", v.time));
        }
    })?;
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
