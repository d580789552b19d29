//! `hexapod gait`: walk the kinematic controller open loop over a known terrain and write the
//! joint and foot trajectories (CSV or JSON lines) for inspection and plotting. The walk is
//! the run loop of `hexapod sim` ([`crate::runtime::Run`]) on a [`KinematicPlatform`], whose
//! joints follow the targets exactly.
//!
//! One row per control tick (the first is the initial stance at t = 0): time, gait mode and
//! phase, the body pose T_gb (world x, y, z and roll, pitch, yaw with R = Rz·Ry·Rx), and per
//! leg its role (`stance`, `lift`, `lower`), world and body-frame foot positions (m), joint
//! angles (rad) and whether its IK succeeded.

use super::{CliError, common};
use crate::runtime::{KinematicPlatform, OdometryDrift, Run, RunError, RunParts, SharedTerrain};
use clap::{Args, ValueEnum};
use hexapod_core::gait::{GaitKind, LegPhase, SwingPart, gait_from_toml_str};
use hexapod_core::terrain::{Flat, Sine};
use hexapod_core::terrain_fit::{FitConfig, FitMode};
use hexapod_core::{
    Command, Controller, ControllerConfig, ControllerData, Gait, HexapodModel, LegId, Twist,
};
use serde_json::{Value, json};
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

/// Terrain to walk on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TerrainArg {
    /// Flat ground at height 0.
    Flat,
    /// The paper's sinusoid h = A (sin(x / L) + cos(y / L)).
    Sine,
}

/// Terrain compensation (paper §II-B) supplying Q_ter each tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FitArg {
    /// Q_ter = identity.
    Off,
    /// δz, α, β by the terrain fit, eq (19).
    Full,
    /// δz only, body kept horizontal, eq (58).
    #[value(name = "height_only")]
    HeightOnly,
}

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Comma-separated values with a header row.
    Csv,
    /// One JSON object per line.
    Jsonl,
}

/// `gait` arguments.
#[derive(Debug, Args)]
pub struct GaitArgs {
    /// Built-in gait: ripple, ripple-smooth, amble, amble-smooth, tripod or wave.
    #[arg(long, default_value = "tripod", conflicts_with = "gait_file")]
    pub gait: GaitKind,
    /// User gait table (TOML; see `hexapod_core::gait` for the format) instead of --gait.
    #[arg(long, value_name = "PATH")]
    pub gait_file: Option<PathBuf>,
    /// Forward speed v_x (m/s).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub vx: f64,
    /// Leftward speed v_y (m/s).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub vy: f64,
    /// Yaw rate ω_z (rad/s), counter-clockwise positive.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub yaw_rate: f64,
    /// Simulated time (s).
    #[arg(long, default_value_t = 5.0)]
    pub duration: f64,
    /// Command zero motion from this time on (s): the robot stops and re-centres its feet.
    #[arg(long, value_name = "SECONDS")]
    pub stop_at: Option<f64>,
    /// Control rate (Hz).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Swing lift height (m).
    #[arg(long, default_value_t = 0.03)]
    pub lift_height: f64,
    /// Duration of one gait step (s, NUKE's tranTime); the gait's own (or the gait file's)
    /// if absent.
    #[arg(long, value_name = "SECONDS")]
    pub step_time: Option<f64>,
    /// Terrain.
    #[arg(long, value_enum, default_value = "flat")]
    pub terrain: TerrainArg,
    /// Sine amplitude A (m). The paper's Fig. 6 uses 0.05, which needs `--terrain-fit full`;
    /// without terrain compensation the PhantomX reaches about 0.015.
    #[arg(long, default_value_t = 0.012, allow_hyphen_values = true)]
    pub amplitude: f64,
    /// Sine wavelength parameter λ (m), the divisor of x and y (paper: 0.1).
    #[arg(long, default_value_t = 0.1)]
    pub length: f64,
    /// Terrain compensation: Q_ter from the terrain fit (fast solver, warm-started, solved
    /// at the previous tick's gait pose T_tr).
    #[arg(long, value_enum, default_value = "off")]
    pub terrain_fit: FitArg,
    /// Output format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    /// Output file (default: standard output).
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Robot description to use instead of the built-in PhantomX Mark II.
    #[arg(long, value_name = "PATH")]
    pub urdf: Option<PathBuf>,
}

fn positive(name: &str, v: f64) -> Result<f64, CliError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(CliError::invalid(format!(
            "--{name} {v} must be finite and positive"
        )))
    }
}

fn load_gait(args: &GaitArgs) -> Result<(String, Gait), CliError> {
    let (name, gait) = match &args.gait_file {
        None => (args.gait.name().to_owned(), args.gait.gait()),
        Some(path) => {
            let text = super::files::read_text(path)?;
            let g = gait_from_toml_str(&text)
                .map_err(|e| CliError::new("invalid_gait", format!("{}: {e}", path.display())))?;
            (g.name, g.gait)
        }
    };
    let gait = gait.with_step_time(args.step_time).map_err(|_| {
        let t = args.step_time.unwrap_or(f64::NAN);
        CliError::invalid(format!("--step-time {t} s: must be finite and positive"))
    })?;
    Ok((name, gait))
}

fn phase_name(p: &LegPhase) -> &'static str {
    match p.swing_part() {
        None => "stance",
        Some(SwingPart::Lifting) => "lift",
        Some(SwingPart::Lowering) => "lower",
    }
}

fn mode_name(d: &ControllerData) -> &'static str {
    match d.gait_mode() {
        hexapod_core::gait::GaitMode::Standing => "standing",
        hexapod_core::gait::GaitMode::Walking => "walking",
        hexapod_core::gait::GaitMode::Stopping => "stopping",
    }
}

fn csv_header() -> String {
    let mut h = String::from("t,mode,phase,body_x,body_y,body_z,body_roll,body_pitch,body_yaw");
    for leg in LegId::ALL {
        for f in [
            "phase", "foot_x", "foot_y", "foot_z", "body_x", "body_y", "body_z", "theta", "phi",
            "psi", "ik_ok",
        ] {
            h.push_str(&format!(",{leg}_{f}"));
        }
    }
    h
}

fn csv_row(d: &ControllerData) -> String {
    let c = d.locomotion();
    let t_gb = c.t_gb();
    let (roll, pitch, yaw) = t_gb.rotation.euler_angles();
    let p = t_gb.translation.vector;
    let mut row = format!(
        "{},{},{},{},{},{},{},{},{}",
        d.time(),
        mode_name(d),
        d.gait().phase(),
        p.x,
        p.y,
        p.z,
        roll,
        pitch,
        yaw
    );
    for leg in LegId::ALL {
        let w = c.foot_world(leg);
        let b = c.feet()[leg];
        let q = d.joints()[leg];
        row.push_str(&format!(
            ",{},{},{},{},{},{},{},{},{},{},{}",
            phase_name(&d.leg_phase(leg)),
            w.x,
            w.y,
            w.z,
            b.x,
            b.y,
            b.z,
            q.theta,
            q.phi,
            q.psi,
            u8::from(d.ik_error(leg).is_none())
        ));
    }
    row
}

fn json_row(d: &ControllerData) -> Value {
    let c = d.locomotion();
    let t_gb = c.t_gb();
    let (roll, pitch, yaw) = t_gb.rotation.euler_angles();
    let p = t_gb.translation.vector;
    let legs: Vec<Value> = LegId::ALL
        .into_iter()
        .map(|leg| {
            let w = c.foot_world(leg);
            let b = c.feet()[leg];
            let phase = d.leg_phase(leg);
            let progress = match phase {
                LegPhase::Swing(s) => json!(s.progress()),
                LegPhase::Stance => Value::Null,
            };
            json!({
                "leg": leg.name(),
                "phase": phase_name(&phase),
                "swing_progress": progress,
                "foot_world": [w.x, w.y, w.z],
                "foot_body": [b.x, b.y, b.z],
                "joints": d.joints()[leg].to_array(),
                "ik_error": d.ik_error(leg).map(|e| e.to_string()),
            })
        })
        .collect();
    json!({
        "t": d.time(),
        "mode": mode_name(d),
        "phase": d.gait().phase(),
        "body": {"position": [p.x, p.y, p.z], "roll": roll, "pitch": pitch, "yaw": yaw},
        "legs": legs,
    })
}

/// `--stop-at` as the run loop's stop time. The gait stops from the first tick that *ends*
/// at or after `--stop-at` (its row is the first with t ≥ `--stop-at`), the run loop from
/// the first tick that *starts* at or after its stop time: that tick's start, found in the
/// loop's own tick times `k · dt` so that no rounding moves it.
fn stop_time(stop_at: f64, dt: f64, ticks: u64) -> f64 {
    let ends_after = |i: u64| i as f64 * dt >= stop_at;
    let mut i = (stop_at / dt).ceil().clamp(1.0, (ticks + 1) as f64) as u64;
    while i > 1 && ends_after(i - 1) {
        i -= 1;
    }
    while i <= ticks && !ends_after(i) {
        i += 1;
    }
    (i - 1) as f64 * dt
}

/// A failure of the playback: a refused start or tick (the kinematic platform never fails).
fn run_error(e: RunError) -> CliError {
    match e {
        RunError::Controller { source, .. } => CliError::new(e.kind(), source.to_string()),
        other => CliError::new(other.kind(), other.to_string()),
    }
}

/// Runs `gait`.
///
/// # Errors
/// Invalid arguments, an unreadable or invalid gait file or URDF, a refused tick, or an
/// output error.
pub fn run(args: GaitArgs) -> Result<(), CliError> {
    let model: HexapodModel = common::load_model(args.urdf.as_deref())?;
    let rate = positive("rate", args.rate)?;
    let duration = positive("duration", args.duration)?;
    // The limits of a scenario: at most an hour, at most 1 kHz (one line per tick).
    if duration > crate::scenario::MAX_DURATION {
        return Err(CliError::invalid(format!(
            "--duration {duration} s: at most {} s",
            crate::scenario::MAX_DURATION
        )));
    }
    if rate > 1000.0 {
        return Err(CliError::invalid(format!(
            "--rate {rate} Hz: at most 1000 Hz"
        )));
    }
    let (name, gait) = load_gait(&args)?;
    let dt = 1.0 / rate;
    if dt > gait.max_time_step() {
        return Err(CliError::invalid(format!(
            "--rate {rate} Hz is too slow for gait `{name}`: at least {} Hz (half its shortest swing or push per tick)",
            1.0 / gait.max_time_step()
        )));
    }
    let believed: SharedTerrain = match args.terrain {
        TerrainArg::Flat => Arc::new(Flat::default()),
        TerrainArg::Sine => Arc::new(
            Sine::new(args.amplitude, args.length)
                .map_err(|e| CliError::invalid(format!("--terrain sine: {e}")))?,
        ),
    };
    let mode = match args.terrain_fit {
        FitArg::Off => FitMode::Off,
        FitArg::Full => FitMode::Full,
        FitArg::HeightOnly => FitMode::HeightOnly,
    };
    let controller = Controller::new(
        &model,
        ControllerConfig {
            terrain_fit: FitConfig {
                mode,
                ..FitConfig::default()
            },
            ..ControllerConfig::default()
        },
    )
    .map_err(|e| CliError::new("controller", e.to_string()))?;
    let walk = Command {
        twist: Twist::new(args.vx, args.vy, args.yaw_rate),
        gait,
        lift_height: args.lift_height,
        ..Command::default()
    };
    common::check_command(&walk, &controller.config().limits)?;
    if let Some(stop) = args.stop_at
        && !stop.is_finite()
    {
        return Err(CliError::invalid(format!(
            "--stop-at {stop} must be a finite time (s)"
        )));
    }
    let ticks = (duration * rate).round() as u64;
    let mut run = Run::new(RunParts {
        controller,
        believed,
        walk,
        start: 0.0,
        stop: args.stop_at.map(|t| stop_time(t, dt, ticks)),
        duration,
        control_rate: rate,
        drift: OdometryDrift::default(),
        platform: KinematicPlatform::default(),
        recorder: None,
    })
    .map_err(run_error)?;
    let mut out: Box<dyn Write> = match &args.out {
        Some(path) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(path).map_err(|e| super::files::io_error(path, &e))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    let emit = |out: &mut dyn Write, d: &ControllerData| -> std::io::Result<()> {
        match args.format {
            Format::Csv => writeln!(out, "{}", csv_row(d)),
            Format::Jsonl => writeln!(out, "{}", json_row(d)),
        }
    };
    // A write error names the output file (stdout's go through the closed-pipe handling).
    let werr = |e: std::io::Error| match &args.out {
        Some(path) => super::files::io_error(path, &e),
        None => super::output::stdout_error(e),
    };
    if args.format == Format::Csv {
        writeln!(out, "{}", csv_header()).map_err(werr)?;
    }
    emit(out.as_mut(), run.data()).map_err(werr)?;
    let interrupt = super::interrupt::install();
    while interrupt.raised().is_none() {
        let Some(view) = run.step().map_err(run_error)? else {
            break;
        };
        emit(out.as_mut(), view.data).map_err(werr)?;
    }
    // Interrupted: the rows written so far are whole.
    out.flush().map_err(werr)?;
    interrupt.check()
}

#[cfg(test)]
mod tests {
    use super::stop_time;

    /// The run loop's tick k stands from `stop_time` on exactly when the gait's tick k + 1
    /// (ending at (k + 1) · dt) is at or after `--stop-at`, in floating point, for stop times
    /// on and between tick boundaries, before the first and after the last.
    #[test]
    fn stop_time_stands_the_same_ticks_as_stop_at_on_tick_ends() {
        for rate in [7.0_f64, 30.0, 50.0, 100.0, 200.0, 333.0, 1000.0] {
            let dt = 1.0 / rate;
            let ticks = (3.0 * rate).round() as u64;
            let mut stops: Vec<f64> = (0..=ticks + 2).map(|i| i as f64 * dt).collect();
            stops.extend((0..=300).map(|i| i as f64 * 0.01));
            stops.extend([-1.0, 1e-9, 0.1 + 0.2, 1e300]);
            for stop_at in stops {
                let s = stop_time(stop_at, dt, ticks);
                for k in 0..ticks {
                    let gait = (k + 1) as f64 * dt >= stop_at;
                    let run = k as f64 * dt >= s;
                    assert_eq!(run, gait, "rate {rate} Hz, --stop-at {stop_at}, tick {k}");
                }
            }
        }
    }
}
