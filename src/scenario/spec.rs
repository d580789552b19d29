//! The scenario file's fields.

use super::ScenarioError;
use super::conditions::ConditionsSpec;
use hexapod_core::gait::{Gait, GaitError, GaitKind};
use hexapod_core::terrain::{FlatDesc, TerrainDesc};
use hexapod_core::terrain_fit::FitMode;
use hexapod_core::touchdown::TouchdownConfig;
use hexapod_sim::{Obstacle, SimConfig};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A simulated run.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for artifact file names: 1 to [`MAX_NAME_LEN`] characters of
    /// `A-Z a-z 0-9 _ - .`, not starting with `.` (so it cannot leave the output directory or
    /// name a hidden file).
    pub name: String,
    /// One line on what it shows.
    #[serde(default)]
    pub description: String,
    /// Simulated time (s), at most [`MAX_DURATION`].
    pub duration: f64,
    /// Seed of every random process (servo load noise, ...).
    #[serde(default)]
    pub seed: u64,
    /// Robot description (path relative to the scenario, or absolute); built-in PhantomX
    /// Mark II if absent.
    #[serde(default)]
    pub urdf: Option<PathBuf>,
    /// The operator command.
    pub command: CommandSpec,
    /// The real terrain (physics).
    #[serde(default = "flat")]
    pub terrain: TerrainDesc,
    /// Where the physics samples non-flat terrain into a heightfield.
    #[serde(default)]
    pub ground: GroundSpec,
    /// Boxes in the physics.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Controller options.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// Simulator settings (physics rate, contacts, servo parameters, spawn).
    #[serde(default)]
    pub sim: SimConfig,
    /// The paper's adverse conditions: odometry drift and terrain mismodelling, fixed or
    /// drawn per seed (see [`super::conditions`]).
    #[serde(default)]
    pub conditions: ConditionsSpec,
    /// The file this was read from (`shipped:NAME` for a shipped scenario).
    #[serde(skip)]
    pub source: PathBuf,
    /// The TOML text it was parsed from (empty when built from a table).
    #[serde(skip)]
    pub text: String,
}

/// The longest scenario (s): one hour of simulated time, about 4 minutes of computing at the
/// simulator's speed and 230 MB of log at 64 kB per simulated second. Longer runs are split
/// into several scenarios (each run also stops at the recorder's log-size budget).
pub const MAX_DURATION: f64 = 3600.0;

/// The longest scenario name (characters).
pub const MAX_NAME_LEN: usize = 64;

/// Why `name` is not a safe file-name stem, if it is not.
pub fn name_problem(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("must not be empty")
    } else if name.len() > MAX_NAME_LEN {
        Some("must be at most 64 characters")
    } else if name.starts_with('.') {
        Some("must not start with `.` (hidden file, or a path out of the output directory)")
    } else if !name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    {
        Some("may hold only A-Z a-z 0-9 _ - . (it names the run's files)")
    } else {
        None
    }
}

fn flat() -> TerrainDesc {
    TerrainDesc::Flat(FlatDesc::default())
}

/// The command of the run: walking after `start` seconds of standing.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandSpec {
    /// Gait.
    #[serde(default = "tripod")]
    pub gait: GaitKind,
    /// Forward speed, body frame (m/s).
    #[serde(default)]
    pub vx: f64,
    /// Leftward speed, body frame (m/s).
    #[serde(default)]
    pub vy: f64,
    /// Yaw rate (rad/s).
    #[serde(default)]
    pub yaw_rate: f64,
    /// Swing lift height (m).
    #[serde(default = "lift")]
    pub lift_height: f64,
    /// Standing time before the walk command (s).
    #[serde(default = "start")]
    pub start: f64,
    /// Time after which the robot is told to stop (s); walks to the end if absent.
    #[serde(default)]
    pub stop: Option<f64>,
    /// Duration of one gait step (s, NUKE's `tranTime`); the gait's own if absent.
    #[serde(default)]
    pub step_time: Option<f64>,
}

impl CommandSpec {
    /// The gait, with `step_time` if given.
    ///
    /// # Errors
    /// [`GaitError::TransitionTime`] for a `step_time` that is not finite and positive.
    pub fn gait(&self) -> Result<Gait, GaitError> {
        self.gait.gait().with_step_time(self.step_time)
    }
}

fn tripod() -> GaitKind {
    GaitKind::Tripod
}
fn lift() -> f64 {
    0.03
}
fn start() -> f64 {
    1.0
}

/// The largest side of the ground rectangle (m): its terrain is logged on a 20 mm grid.
pub const MAX_GROUND_EXTENT: f64 = 50.0;

/// The rectangle (world x, y in m) and resolution (m) of the physics heightfield for
/// non-flat terrain.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundSpec {
    /// Lower corner (m).
    pub min: [f64; 2],
    /// Upper corner (m).
    pub max: [f64; 2],
    /// Cell size (m).
    pub resolution: f64,
}

impl Default for GroundSpec {
    fn default() -> Self {
        GroundSpec {
            min: [-1.0, -1.0],
            max: [3.0, 1.0],
            resolution: 0.01,
        }
    }
}

/// Which terrain-fit solver the controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FitSolverSpec {
    /// Levenberg-Marquardt with the terrain gradient (the fast solver).
    #[default]
    Fast,
    /// The paper's steepest descent (26)-(34).
    Paper,
}

/// Which controller drives the legs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerMode {
    /// The stock open-loop controller (NUKE-like): feet go to the planned endpoints.
    #[default]
    Stock,
    /// The closed loop of the paper's Algorithm 1: lowering legs stop at sensed touchdown
    /// and keep lowering until they find the ground.
    ClosedLoop,
}

impl ControllerMode {
    /// The name used in scenario files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ControllerMode::Stock => "stock",
            ControllerMode::ClosedLoop => "closed_loop",
        }
    }
}

impl std::str::FromStr for ControllerMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "stock" => Ok(ControllerMode::Stock),
            "closed_loop" => Ok(ControllerMode::ClosedLoop),
            other => Err(format!(
                "unknown controller `{other}`: expected `stock` or `closed_loop`"
            )),
        }
    }
}

/// Controller options.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Which controller: `stock` (open loop, the default) or `closed_loop` (Algorithm 1).
    #[serde(default)]
    pub mode: ControllerMode,
    /// Control rate (Hz).
    #[serde(default = "rate")]
    pub control_rate: f64,
    /// Terrain compensation mode: `full` (19), `height_only` (58) or `off`.
    #[serde(default = "full")]
    pub terrain_fit: FitMode,
    /// Terrain-fit solver.
    #[serde(default)]
    pub solver: FitSolverSpec,
    /// What the controller believes the terrain is; the real terrain (plus the visible
    /// obstacles) if absent.
    #[serde(default)]
    pub terrain: Option<TerrainDesc>,
    /// Offset added to the believed terrain height (m): terrain mismodelling.
    #[serde(default)]
    pub terrain_offset: f64,
    /// Settings of the closed loop (`[controller.touchdown]`, the fields of
    /// [`TouchdownConfig`]); its defaults if absent. Used with `mode = "closed_loop"` only.
    #[serde(default)]
    pub touchdown: Option<TouchdownConfig>,
}

impl ControllerSpec {
    /// The closed-loop settings the mode asks for: `None` for the stock controller.
    pub fn touchdown_config(&self) -> Option<TouchdownConfig> {
        match self.mode {
            ControllerMode::Stock => None,
            ControllerMode::ClosedLoop => Some(self.touchdown.unwrap_or_default()),
        }
    }
}

fn rate() -> f64 {
    50.0
}
fn full() -> FitMode {
    FitMode::Full
}

impl Default for ControllerSpec {
    fn default() -> Self {
        ControllerSpec {
            mode: ControllerMode::default(),
            control_rate: rate(),
            terrain_fit: full(),
            solver: FitSolverSpec::default(),
            terrain: None,
            terrain_offset: 0.0,
            touchdown: None,
        }
    }
}

impl Scenario {
    pub(super) fn invalid(&self, field: &str, value: f64, reason: &str) -> ScenarioError {
        ScenarioError::Invalid {
            path: self.source.clone(),
            field: field.to_owned(),
            value: value.to_string(),
            reason: reason.to_owned(),
        }
    }

    /// Checks ranges the types cannot express.
    pub(super) fn validate(&self) -> Result<(), ScenarioError> {
        if let Some(reason) = name_problem(&self.name) {
            return Err(ScenarioError::Invalid {
                path: self.source.clone(),
                field: "name".to_owned(),
                value: format!("{:?}", self.name),
                reason: reason.to_owned(),
            });
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let finite = |v: f64| v.is_finite();
        let g = &self.ground;
        let checks: [(&str, f64, bool, &str); 15] = [
            (
                "duration",
                self.duration,
                positive(self.duration) && self.duration <= MAX_DURATION,
                "must be positive and at most 3600 s (MAX_DURATION)",
            ),
            (
                "command.vx",
                self.command.vx,
                finite(self.command.vx),
                "must be finite (m/s)",
            ),
            (
                "command.vy",
                self.command.vy,
                finite(self.command.vy),
                "must be finite (m/s)",
            ),
            (
                "command.yaw_rate",
                self.command.yaw_rate,
                finite(self.command.yaw_rate),
                "must be finite (rad/s)",
            ),
            (
                "command.lift_height",
                self.command.lift_height,
                positive(self.command.lift_height),
                "must be positive (m)",
            ),
            (
                "command.start",
                self.command.start,
                finite(self.command.start) && self.command.start >= 0.0,
                "must be non-negative (s)",
            ),
            (
                "controller.control_rate",
                self.controller.control_rate,
                (1.0..=1000.0).contains(&self.controller.control_rate),
                "must be 1..=1000 Hz",
            ),
            (
                "controller.terrain_offset",
                self.controller.terrain_offset,
                finite(self.controller.terrain_offset),
                "must be finite (m)",
            ),
            (
                "ground.resolution",
                self.ground.resolution,
                positive(self.ground.resolution),
                "must be positive (m)",
            ),
            (
                "ground.min[0]",
                g.min[0],
                finite(g.min[0]),
                "must be finite (m)",
            ),
            (
                "ground.min[1]",
                g.min[1],
                finite(g.min[1]),
                "must be finite (m)",
            ),
            (
                "ground.max[0]",
                g.max[0],
                finite(g.max[0]),
                "must be finite (m)",
            ),
            (
                "ground.max[1]",
                g.max[1],
                finite(g.max[1]),
                "must be finite (m)",
            ),
            (
                "ground.max",
                g.max[0].min(g.max[1]),
                g.max[0] > g.min[0] && g.max[1] > g.min[1],
                "must exceed ground.min on both axes",
            ),
            (
                "ground.max",
                (g.max[0] - g.min[0]).max(g.max[1] - g.min[1]),
                (g.max[0] - g.min[0]).max(g.max[1] - g.min[1]) <= MAX_GROUND_EXTENT,
                "must be at most 50 m from ground.min on each axis (MAX_GROUND_EXTENT)",
            ),
        ];
        for (field, value, ok, reason) in checks {
            if !ok {
                return Err(self.invalid(field, value, reason));
            }
        }
        if let Some(stop) = self.command.stop
            && !(stop.is_finite() && stop >= self.command.start)
        {
            return Err(self.invalid(
                "command.stop",
                stop,
                "must be at or after command.start (s)",
            ));
        }
        if let Some(t) = self.command.step_time {
            let gait = self.command.gait().map_err(|_| {
                self.invalid("command.step_time", t, "must be finite and positive (s)")
            })?;
            // The controller rejects a tick longer than this; say so before the run.
            let shortest = t / (gait.max_time_step() * self.controller.control_rate);
            if gait.max_time_step() * self.controller.control_rate < 1.0 {
                return Err(self.invalid(
                    "command.step_time",
                    t,
                    &format!(
                        "must be at least {shortest:.4} s at controller.control_rate: every \
                         swing and push of the gait must span two control ticks"
                    ),
                ));
            }
        }
        // Checked before the simulator's own ranges, which derive from the physics rate.
        if hexapod_sim::config::PHYSICS_RATES.contains(&self.sim.physics_rate)
            && self.controller.control_rate > self.sim.physics_rate
        {
            return Err(self.invalid(
                "controller.control_rate",
                self.controller.control_rate,
                &format!(
                    "must not exceed sim.physics_rate ({} Hz)",
                    self.sim.physics_rate
                ),
            ));
        }
        self.sim.validate().map_err(|e| ScenarioError::Invalid {
            path: self.source.clone(),
            field: "sim".to_owned(),
            value: String::new(),
            reason: e.to_string(),
        })?;
        let rate_ratio = self.sim.physics_rate / self.controller.control_rate;
        if (rate_ratio - rate_ratio.round()).abs() > 1e-9 || rate_ratio < 1.0 {
            return Err(self.invalid(
                "controller.control_rate",
                self.controller.control_rate,
                "must divide sim.physics_rate",
            ));
        }
        if let Some(t) = &self.controller.touchdown {
            t.validate().map_err(|e| {
                self.invalid(
                    &format!("controller.touchdown.{}", e.field),
                    e.value,
                    e.expected,
                )
            })?;
        }
        if let Some((field, value, reason)) = self.conditions.check() {
            return Err(self.invalid(&field, value, reason));
        }
        for (k, o) in self.obstacles.iter().enumerate() {
            o.validate().map_err(|e| ScenarioError::Invalid {
                path: self.source.clone(),
                field: format!("obstacles[{k}]"),
                value: format!("{o:?}"),
                reason: e.to_string(),
            })?;
        }
        Ok(())
    }
}
