//! [`RunPlan`]: what the robot does between its stand-up and sit-down (a walk given by the
//! command line, or a scenario's command, controller and robot) and the run parts it becomes.

use super::HardwareError;
use crate::recorder::{Recorder, RecorderError};
use crate::runtime::{OdometryDrift, RunParts};
use crate::scenario::{BuiltScenario, ControllerMode, ControllerSpec, PHANTOMX_URDF, Scenario};
use hexapod_core::gait::GaitKind;
use hexapod_core::terrain::{Flat, TerrainModel};
use hexapod_core::terrain_fit::{FitConfig, FitMode};
use hexapod_core::{Command, Controller, ControllerConfig, HexapodModel, Twist};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Control ticks a walk stands before walking, so that its first targets show the step from
/// the safe-start pose into the controller's stance ([`super::HardwareReport::first_step`]).
const STAND_TICKS: f64 = 2.0;

/// The control rate of a walk unless told otherwise (Hz).
pub const DEFAULT_CONTROL_RATE: f64 = 50.0;

/// "Until the stop flag": a run length no one reaches (s).
const FOREVER: f64 = 1e9;

/// A walk given setting by setting (`hexapod run` without `--scenario`).
#[derive(Clone, Debug)]
pub struct Walk {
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
    /// The controller: stock, or the closed loop with its default settings.
    pub mode: ControllerMode,
    /// The terrain the controller believes in (the robot starts at the origin on it), as is.
    pub terrain: TerrainModel,
}

impl Walk {
    /// The stock tripod at 50 Hz on flat ground at height 0, no terrain fit: `hexapod run`'s
    /// defaults, walking at `twist` for `duration` (s; `None` = until the stop flag).
    pub fn tripod(twist: Twist, duration: Option<f64>) -> Walk {
        Walk {
            gait: GaitKind::Tripod,
            twist,
            duration,
            control_rate: DEFAULT_CONTROL_RATE,
            fit: FitMode::Off,
            mode: ControllerMode::Stock,
            terrain: TerrainModel::Flat(Flat { height: 0.0 }),
        }
    }
}

/// What a hardware run does.
#[derive(Clone, Debug)]
pub enum RunPlan {
    /// A walk: stand two ticks, walk for the duration, then one gait cycle to set the feet
    /// down.
    Walk(Walk),
    /// A scenario's `[command]` (gait, speeds, start, stop, duration), `[controller]` (mode,
    /// touchdown settings, believed terrain with its offsets, terrain fit and solver, control
    /// rate), robot and `[conditions]` (the odometry drift applied to the controller's map),
    /// exactly as `hexapod sim` runs them ([`BuiltScenario::run_parts`]). Its real terrain,
    /// obstacles and simulator settings only go into the log: the robot meets the real
    /// ground. The believed terrain keeps the simulator's foot-radius offset: the robot's
    /// feet are the simulated ones.
    Scenario(Box<Scenario>),
}

/// A plan made ready: the run parts without platform, the robot and what the log needs.
pub(super) struct Prepared {
    /// The run's parts (the platform and log are added by the session).
    pub parts: RunParts<()>,
    /// The robot.
    pub model: HexapodModel,
    /// Its description text (attached to the log).
    pub urdf: String,
    /// The built scenario, if the plan is one.
    pub built: Option<BuiltScenario>,
    /// The controller mode.
    pub mode: ControllerMode,
    /// The walk's terrain (logged for a walk; a scenario logs its own).
    terrain: Option<TerrainModel>,
}

fn urdf_error(path: &Path, message: impl ToString) -> HardwareError {
    HardwareError::Urdf {
        path: path.to_path_buf(),
        message: message.to_string(),
    }
}

/// The robot of `urdf` (a file), or the built-in PhantomX Mark II.
fn robot(urdf: Option<&Path>) -> Result<(HexapodModel, String), HardwareError> {
    let Some(path) = urdf else {
        return Ok((HexapodModel::phantomx(), PHANTOMX_URDF.to_owned()));
    };
    let text = hexapod_core::input_file::read_text(path).map_err(|e| urdf_error(path, e))?;
    let model = HexapodModel::from_urdf_str(&text).map_err(|e| urdf_error(path, e))?;
    Ok((model, text))
}

impl RunPlan {
    /// The control rate (Hz).
    pub fn control_rate(&self) -> f64 {
        match self {
            RunPlan::Walk(w) => w.control_rate,
            RunPlan::Scenario(s) => s.controller.control_rate,
        }
    }

    /// The gait of the walking command.
    pub fn gait(&self) -> GaitKind {
        match self {
            RunPlan::Walk(w) => w.gait,
            RunPlan::Scenario(s) => s.command.gait,
        }
    }

    /// The run's parts without platform or log (the controller, believed terrain, command
    /// and times); `urdf` replaces the plan's robot.
    ///
    /// # Errors
    /// An unreadable or invalid robot description or scenario, or a controller that cannot
    /// be built.
    pub fn run_parts(&self, urdf: Option<&Path>) -> Result<RunParts<()>, HardwareError> {
        Ok(self.prepare(urdf)?.parts)
    }

    /// Builds the run parts; `urdf` replaces the plan's robot.
    pub(super) fn prepare(&self, urdf: Option<&Path>) -> Result<Prepared, HardwareError> {
        match self {
            RunPlan::Walk(w) => {
                let (model, urdf) = robot(urdf)?;
                let controller = Controller::new(
                    &model,
                    ControllerConfig {
                        terrain_fit: FitConfig {
                            mode: w.fit,
                            ..FitConfig::default()
                        },
                        touchdown: ControllerSpec {
                            mode: w.mode,
                            ..ControllerSpec::default()
                        }
                        .touchdown_config(),
                        ..ControllerConfig::default()
                    },
                )?;
                let walk = Command {
                    twist: w.twist,
                    gait: w.gait.gait(),
                    ..Command::default()
                };
                let settle = walk.gait.cycle_time();
                let stand = STAND_TICKS / w.control_rate;
                let parts = RunParts {
                    controller,
                    believed: Arc::new(w.terrain.clone()),
                    walk,
                    start: stand,
                    stop: w.duration.map(|d| d + stand),
                    duration: w.duration.map_or(FOREVER, |d| stand + d + settle),
                    control_rate: w.control_rate,
                    drift: OdometryDrift::default(),
                    platform: (),
                    recorder: None,
                };
                Ok(Prepared {
                    parts,
                    model,
                    urdf,
                    built: None,
                    mode: w.mode,
                    terrain: Some(w.terrain.clone()),
                })
            }
            RunPlan::Scenario(s) => {
                let mut s = (**s).clone();
                if let Some(path) = urdf {
                    s.urdf = Some(std::path::absolute(path).unwrap_or_else(|_| path.into()));
                }
                let built = s.build()?;
                let parts = built.run_parts((), None)?;
                Ok(Prepared {
                    parts,
                    model: built.model.clone(),
                    urdf: built.urdf.clone(),
                    mode: s.controller.mode,
                    built: Some(built),
                    terrain: None,
                })
            }
        }
    }
}

impl Prepared {
    /// The log at `path` with `metadata` (a scenario's log adds its own: name, file, text,
    /// seed).
    pub fn recorder(
        &self,
        path: &PathBuf,
        mut metadata: BTreeMap<String, String>,
    ) -> Result<Recorder, RecorderError> {
        metadata.insert("controller".to_owned(), self.mode.name().to_owned());
        if let Some(built) = &self.built {
            return built.recorder_with(path, &built.scenario.text, metadata);
        }
        let mut recorder = Recorder::create(path, &self.model, &self.urdf, metadata)?;
        if let Some(t) = &self.terrain {
            recorder.record_terrain(t, [-1.0, -1.0], [1.0, 1.0], 0.02);
        }
        Ok(recorder)
    }
}
