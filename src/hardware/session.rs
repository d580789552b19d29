//! [`run_hardware`]: stand up, walk, set the feet down, sit down, report.

use super::metered::Metered;
use super::plan::RunPlan;
use super::settle::{SETTLE_MARGIN, set_feet_down};
use super::{FaultyServo, HardwareError, HardwareReport, ResetServoReport};
use crate::recorder::Recorder;
use crate::runtime::teleop::Teleop;
use crate::runtime::{Run, RunParts, TickView};
use hexapod_core::{Command, CommandLimits, ControllerError, HexapodModel, Stance};
use hexapod_dxl::config::joint_name;
use hexapod_dxl::{DxlPlatform, Pacing, PlatformError, RobotConfig};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// Body height SP_z of the sitting pose (m) [assumption: the coxa plane 35 mm over the
/// ground puts the PhantomX body plates on the floor, feet at the stance radius].
pub const SIT_HEIGHT: f64 = 0.035;

/// Safe-start and safe-stop interpolation time unless told otherwise (s).
pub const POSE_TIME: f64 = 2.0;

/// The fastest control rate (Hz): one bus exchange of all 18 servos per tick.
pub const MAX_CONTROL_RATE: f64 = 1000.0;

/// The longest safe start or safe stop (s): the sit-down after Ctrl-C takes this long.
pub const MAX_POSE_TIME: f64 = 60.0;

/// Everything a hardware run needs.
#[derive(Clone, Debug)]
pub struct HardwareRun {
    /// The robot on its bus.
    pub config: RobotConfig,
    /// What the robot does: a walk or a scenario.
    pub plan: RunPlan,
    /// The robot description (URDF file), replacing the plan's (default: the built-in
    /// PhantomX Mark II, or the scenario's `urdf`).
    pub urdf: Option<PathBuf>,
    /// Safe-start interpolation time (s).
    pub stand_time: f64,
    /// Safe-stop interpolation time (s).
    pub sit_time: f64,
    /// Body height of the sitting pose (m).
    pub sit_height: f64,
    /// How ticks keep time: the wall clock, or unpaced for lock-step emulators.
    pub pacing: Pacing,
    /// MCAP log path.
    pub log: PathBuf,
}

impl HardwareRun {
    /// `plan` on the robot of `config`, logged to `log`, with the defaults of `hexapod run`:
    /// the plan's robot description, [`POSE_TIME`] to stand up and to sit down to
    /// [`SIT_HEIGHT`], ticks paced by the wall clock.
    pub fn new(config: RobotConfig, plan: RunPlan, log: PathBuf) -> HardwareRun {
        HardwareRun {
            config,
            plan,
            urdf: None,
            stand_time: POSE_TIME,
            sit_time: POSE_TIME,
            sit_height: SIT_HEIGHT,
            pacing: Pacing::RealTime,
            log,
        }
    }
}

fn setting(field: &'static str, value: f64, expected: impl Into<String>) -> HardwareError {
    HardwareError::Setting {
        field,
        value,
        expected: expected.into(),
    }
}

/// Checks the settings that need no bus (a scenario's own are checked when it is loaded).
fn check(run: &HardwareRun) -> Result<(), HardwareError> {
    let rate = run.plan.control_rate();
    if !(rate.is_finite() && rate > 0.0) {
        return Err(setting("control_rate", rate, "a finite rate > 0 Hz"));
    }
    if rate > MAX_CONTROL_RATE {
        return Err(setting(
            "control_rate",
            rate,
            format!("at most {MAX_CONTROL_RATE} Hz"),
        ));
    }
    // A longer stand or sit would outlast Ctrl-C.
    for (field, t) in [("stand_time", run.stand_time), ("sit_time", run.sit_time)] {
        if !(t.is_finite() && t > 0.0 && t <= MAX_POSE_TIME) {
            return Err(setting(
                field,
                t,
                format!("a finite time > 0 s and at most {MAX_POSE_TIME} s"),
            ));
        }
    }
    if let RunPlan::Walk(w) = &run.plan
        && let Some(d) = w.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(setting(
            "duration",
            d,
            "a finite time > 0 s (0 = until Ctrl-C)",
        ));
    }
    Ok(())
}

/// The sitting pose: the neutral feet radius at body height `height` (rad, leg-major).
///
/// # Errors
/// [`HardwareError::SitHeight`] if the pose is not reachable within the joint limits.
pub fn sitting_pose(model: &HexapodModel, height: f64) -> Result<[f64; 18], HardwareError> {
    let stance = Stance {
        body_height: height,
        ..*model.stance()
    };
    let sit = model
        .with_stance(stance)
        .map_err(|source| HardwareError::SitHeight { height, source })?;
    Ok(sit.neutral_joints().to_array())
}

/// The pose the safe start stands the robot up to (rad, leg-major): the controller's initial
/// joint targets for `parts`, standing on the believed terrain, so that the run's first tick
/// starts where the robot stands.
///
/// # Errors
/// [`ControllerError`] if the controller cannot start.
pub fn stand_up_target<P>(parts: &RunParts<P>) -> Result<[f64; 18], ControllerError> {
    Ok(parts.initial_data()?.targets().position)
}

/// A platform error before the loop; missing servos come with the result of the
/// reset-to-ID-1 check.
fn start_error(dxl: &mut DxlPlatform, e: PlatformError) -> HardwareError {
    if !matches!(e, PlatformError::MissingServos { .. }) {
        return e.into();
    }
    let reset_servo = dxl
        .detect_reset_servo()
        .ok()
        .flatten()
        .map(ResetServoReport::from);
    HardwareError::MissingServos {
        source: e,
        reset_servo,
    }
}

fn max_difference(a: &[f64; 18], b: &[f64; 18]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn open(run: &HardwareRun) -> Result<DxlPlatform, PlatformError> {
    Ok(DxlPlatform::open(run.config.clone())?.with_pacing(run.pacing))
}

/// Runs the robot: safe start, the run loop, the feet set down, the stop of the fault
/// policy. `stop` ends the walk (Ctrl-C); `observe` sees each loop tick.
///
/// # Errors
/// An invalid setting, scenario or robot description (before the bus is touched), a port,
/// bus, controller or log failure. After a failure inside the loop the safe stop is still
/// attempted.
pub fn run_hardware(
    run: &HardwareRun,
    stop: &AtomicBool,
    observe: impl FnMut(&TickView<'_>),
) -> Result<HardwareReport, HardwareError> {
    run_hardware_with(run, stop, |_, _, _| Ok(None), observe)
}

/// [`run_hardware`] with a hook on the log before the loop starts: `attach` gets the
/// recorder (to serve it live, [`Recorder::serve`]), the controller's command limits and
/// the walking command, and may return a [`Teleop`] that replaces the command schedule
/// (within the plan's duration). An `attach` error sits the robot down and is returned as
/// [`HardwareError::Live`].
///
/// # Errors
/// As [`run_hardware`]; [`HardwareError::Live`].
pub fn run_hardware_with(
    run: &HardwareRun,
    stop: &AtomicBool,
    attach: impl FnOnce(&mut Recorder, &CommandLimits, &Command) -> Result<Option<Teleop>, String>,
    mut observe: impl FnMut(&TickView<'_>),
) -> Result<HardwareReport, HardwareError> {
    check(run)?;
    let prepared = run.plan.prepare(run.urdf.as_deref())?;
    let rate = prepared.parts.control_rate;
    let standing = stand_up_target(&prepared.parts)?;
    let neutral = prepared.model.neutral_joints().to_array();
    let sit = sitting_pose(&prepared.model, run.sit_height)?;
    // The port is checked (opened, every servo pinged) before anything is created or moves.
    let mut dxl = open(run)?;
    if let Err(e) = dxl.check_servos() {
        return Err(start_error(&mut dxl, e));
    }
    if let Some(parent) = run.log.parent() {
        std::fs::create_dir_all(parent).map_err(|source| HardwareError::LogDir {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    let stood = match dxl.safe_start(&standing, run.stand_time, rate) {
        Ok(f) => f,
        Err(e) => return Err(start_error(&mut dxl, e)),
    };
    let stand_error = max_difference(&stood.position, &standing);
    let pacing = match run.pacing {
        Pacing::RealTime => "real_time",
        Pacing::Unpaced => "unpaced",
    };
    let metadata = BTreeMap::from([
        ("platform".to_owned(), "dynamixel".to_owned()),
        ("port".to_owned(), run.config.port.clone()),
        ("robot_config".to_owned(), run.config.to_toml()),
        ("gait".to_owned(), run.plan.gait().name().to_owned()),
        ("pacing".to_owned(), pacing.to_owned()),
        (
            "hexapod_version".to_owned(),
            env!("CARGO_PKG_VERSION").to_owned(),
        ),
    ]);
    let mut recorder = prepared.recorder(&run.log, metadata)?;
    let p = prepared.parts;
    let teleop = match attach(&mut recorder, &p.controller.config().limits, &p.walk) {
        Ok(t) => t,
        Err(e) => {
            let _ = dxl.safe_stop(&sit, run.sit_time, rate);
            return Err(HardwareError::Live(e));
        }
    };
    let cycle = p.walk.gait.cycle_time();
    let mut loop_run = Run::new(RunParts {
        controller: p.controller,
        believed: p.believed,
        walk: p.walk,
        start: p.start,
        stop: p.stop,
        duration: p.duration,
        control_rate: p.control_rate,
        drift: p.drift,
        platform: Metered::new(dxl),
        recorder: Some(recorder),
    })?;
    if let Some(t) = teleop {
        loop_run.set_teleop(t);
    }
    let mut first_step = None;
    let mut observe = |v: &TickView<'_>| {
        if first_step.is_none() {
            first_step = Some(max_difference(&v.data.targets().position, &standing));
        }
        observe(v);
    };
    let settle_ticks = ((cycle + SETTLE_MARGIN) * rate).ceil() as u64;
    let ran = loop_run
        .drive(stop, &mut observe)
        .and_then(|()| set_feet_down(&mut loop_run, settle_ticks, &mut observe));
    let settle = match ran {
        Ok(s) => s,
        Err(e) => {
            // Sit down on a fresh connection (the loop's bus may be mid-packet).
            drop(loop_run);
            if let Ok(mut p) = open(run) {
                let _ = p.safe_stop(&sit, run.sit_time, rate);
            }
            return Err(e.into());
        }
    };
    let outcome = loop_run.finish()?;
    let mut platform = outcome.platform;
    let end = platform.inner.stop_run(&sit, run.sit_time, rate)?;
    let stopped_by = if outcome.fault.is_some() {
        "fault"
    } else if outcome.interrupted {
        "interrupt"
    } else {
        "duration"
    };
    Ok(HardwareReport {
        ticks: outcome.ticks,
        duration: outcome.ticks as f64 / rate,
        stopped_by,
        scenario: match &run.plan {
            RunPlan::Scenario(s) => Some(s.name.clone()),
            RunPlan::Walk(_) => None,
        },
        controller: prepared.mode.name(),
        pacing,
        settle,
        fault: outcome.fault,
        faulty_servos: end
            .faulty
            .iter()
            .map(|f| FaultyServo {
                id: f.id,
                joint: joint_name(f.joint),
            })
            .collect(),
        stand_error,
        stand_offset: max_difference(&standing, &neutral),
        first_step: first_step.unwrap_or(0.0),
        clamps: platform.clamps(),
        traffic: platform.traffic(),
        overruns: platform.inner.overruns(),
        ik_failures: outcome.metrics.ik_failures,
        torque_off: end.stop.torque_off,
        torque_unconfirmed: end.stop.unconfirmed,
        reset_servo: end.reset_servo.map(ResetServoReport::from),
        log: outcome.log.unwrap_or_else(|| run.log.clone()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hardware::Walk;
    use hexapod_core::Twist;

    fn walk(run: &mut HardwareRun) -> &mut Walk {
        match &mut run.plan {
            RunPlan::Walk(w) => w,
            RunPlan::Scenario(_) => unreachable!("settings() is a walk"),
        }
    }

    fn settings() -> HardwareRun {
        HardwareRun::new(
            RobotConfig::phantomx("/nonexistent/port"),
            RunPlan::Walk(Walk::tripod(Twist::default(), Some(1.0))),
            PathBuf::from("/nonexistent/dir/run.mcap"),
        )
    }

    #[test]
    fn bad_settings_are_typed_errors_naming_the_field_before_the_port_is_opened() {
        let stop = AtomicBool::new(false);
        type Change = fn(&mut HardwareRun);
        let cases: [(Change, &str, &str); 4] = [
            (
                |r| walk(r).control_rate = 2000.0,
                "control_rate",
                "at most 1000 Hz",
            ),
            (|r| r.stand_time = f64::NAN, "stand_time", "at most 60 s"),
            (|r| r.sit_time = 61.0, "sit_time", "at most 60 s"),
            (|r| walk(r).duration = Some(-1.0), "duration", "> 0 s"),
        ];
        for (change, name, needle) in cases {
            let mut run = settings();
            change(&mut run);
            let e = run_hardware(&run, &stop, |_| {}).unwrap_err();
            assert!(
                matches!(e, HardwareError::Setting { field, .. } if field == name),
                "{e:?}"
            );
            assert!(e.to_string().contains(needle), "{e}");
        }
        let mut run = settings();
        run.sit_height = 1.0;
        let e = run_hardware(&run, &stop, |_| {}).unwrap_err();
        assert!(
            matches!(e, HardwareError::SitHeight { height, .. } if height == 1.0),
            "{e:?}"
        );
        // Valid settings reach the port, which names itself.
        let e = run_hardware(&settings(), &stop, |_| {}).unwrap_err();
        assert!(matches!(e, HardwareError::Platform(_)), "{e:?}");
        assert!(e.to_string().contains("/nonexistent/port"), "{e}");
    }
}
