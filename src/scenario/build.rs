//! Turning a [`Scenario`] into the parts of a run: the model, the physics scene, the
//! controller's terrain belief, the terrain fit and the command.

use super::conditions::Conditions;
use super::{FitSolverSpec, Scenario, ScenarioError};
use crate::recorder::Recorder;
use crate::runtime::{OdometryDrift, RunParts};
use hexapod_core::terrain::{TerrainDesc, TerrainModel};
use hexapod_core::terrain_fit::{FitConfig, PaperParams, Solver, TerrainFit};
use hexapod_core::{
    BodyPose, Command, Controller, ControllerConfig, ControllerError, HexapodModel, Terrain, Twist,
    Vector2,
};
use hexapod_sim::{Ground, Obstacle, Rect, Scene, SimConfig};
use std::path::Path;
use std::sync::Arc;

/// The built-in robot description, used when a scenario names none.
pub const PHANTOMX_URDF: &str = include_str!("../../robots/phantomx_mk2.urdf");

/// What the controller believes the ground is, as seen by the foot frame: a terrain, shifted
/// by `offset` (the scenario's mismodelling plus the foot-sphere radius), with the obstacles it
/// knows about on top (boxes hidden from the controller are left out).
#[derive(Debug, Clone)]
pub struct ControllerTerrain {
    /// The believed terrain.
    pub base: TerrainModel,
    /// Height offset added to it (m).
    pub offset: f64,
    /// Obstacles the controller knows (world frame).
    pub obstacles: Vec<Obstacle>,
}

impl ControllerTerrain {
    /// The known obstacle whose top covers (x, y), highest first, if any.
    fn top(&self, x: f64, y: f64) -> Option<f64> {
        self.obstacles
            .iter()
            .filter(|o| {
                let (s, c) = o.yaw.sin_cos();
                let (dx, dy) = (x - o.center[0], y - o.center[1]);
                let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
                u.abs() <= 0.5 * o.size[0] && v.abs() <= 0.5 * o.size[1]
            })
            .map(|o| o.center[2] + 0.5 * o.size[2] + self.offset)
            .max_by(f64::total_cmp)
    }
}

impl Terrain for ControllerTerrain {
    fn height(&self, x: f64, y: f64) -> f64 {
        let h = self.base.height(x, y) + self.offset;
        match self.top(x, y) {
            Some(t) if t > h => t,
            _ => h,
        }
    }
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        let h = self.base.height(x, y) + self.offset;
        match self.top(x, y) {
            Some(t) if t > h => Vector2::zeros(),
            _ => self.base.gradient(x, y),
        }
    }
}

/// Everything a simulated run of a scenario needs.
#[derive(Debug)]
pub struct BuiltScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// The robot.
    pub model: HexapodModel,
    /// The robot description text (attached to the log).
    pub urdf: String,
    /// The real terrain.
    pub terrain: TerrainModel,
    /// The physics scene (ground and obstacles).
    pub scene: Scene,
    /// The simulator settings (the scenario's seed applied).
    pub sim: SimConfig,
    /// The controller's terrain belief.
    pub believed: ControllerTerrain,
    /// The controller's terrain fit (Q_ter), mode and solver as configured.
    pub fit: FitConfig,
    /// The walking command (active between `command.start` and `command.stop`).
    pub walk: Command,
    /// The adverse conditions of this run (the scenario's seed drawn).
    pub conditions: Conditions,
    /// The controller's odometry drift (applied to its terrain by the run loop).
    pub drift: OdometryDrift,
}

fn terrain_error(s: &Scenario, field: &'static str, e: impl std::fmt::Display) -> ScenarioError {
    ScenarioError::Terrain {
        path: s.source.clone(),
        field,
        message: e.to_string(),
    }
}

fn build_terrain(
    s: &Scenario,
    field: &'static str,
    desc: &TerrainDesc,
    dir: &Path,
) -> Result<TerrainModel, ScenarioError> {
    desc.build_in(dir).map_err(|e| terrain_error(s, field, e))
}

impl Scenario {
    /// Builds the run's parts: loads the URDF and heightmaps, samples the physics ground.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the field whose content is wrong.
    pub fn build(&self) -> Result<BuiltScenario, ScenarioError> {
        let dir = self.source.parent().unwrap_or(Path::new(".")).to_path_buf();
        let (model, urdf) = match &self.urdf {
            None => (HexapodModel::phantomx(), PHANTOMX_URDF.to_owned()),
            Some(p) => {
                let path = if p.is_absolute() {
                    p.clone()
                } else {
                    dir.join(p)
                };
                let text = hexapod_core::input_file::read_text(&path).map_err(|e| {
                    ScenarioError::Invalid {
                        path: self.source.clone(),
                        field: "urdf".to_owned(),
                        value: path.display().to_string(),
                        reason: e.to_string(),
                    }
                })?;
                let model =
                    HexapodModel::from_urdf_str(&text).map_err(|e| ScenarioError::Invalid {
                        path: self.source.clone(),
                        field: "urdf".to_owned(),
                        value: path.display().to_string(),
                        reason: e.to_string(),
                    })?;
                (model, text)
            }
        };
        let conditions = self.conditions.draw(self.seed);
        let terrain = build_terrain(self, "terrain", &self.terrain, &dir)?;
        // Exact convex pieces where the terrain has them, else a heightfield over the
        // `ground` rectangle (Ground::for_terrain).
        let g = &self.ground;
        let rect = Rect::new(g.min[0], g.min[1], g.max[0], g.max[1]);
        let ground = Ground::for_terrain(&terrain, rect, g.resolution)
            .map_err(|e| terrain_error(self, "ground", e))?;
        let believed_base = self.believed_terrain(&terrain, &conditions, &dir)?;
        let [sx, sy] = conditions.obstacle_shift;
        let obstacles: Vec<Obstacle> = self
            .obstacles
            .iter()
            .map(|o| Obstacle {
                center: [o.center[0] + sx, o.center[1] + sy, o.center[2]],
                ..*o
            })
            .collect();
        // The controller plans the foot frame, the centre of the simulated foot sphere, which
        // rests one radius above the ground it touches.
        let believed = ControllerTerrain {
            base: believed_base,
            offset: self.controller.terrain_offset
                + conditions.terrain_offset
                + self.sim.geometry.foot_radius,
            obstacles: obstacles
                .iter()
                .filter(|o| !o.hidden_from_controller)
                .copied()
                .collect(),
        };
        let drift = OdometryDrift {
            velocity: conditions.drift_velocity,
            yaw_rate: conditions.drift_yaw_rate,
            pivot: [self.sim.spawn.x, self.sim.spawn.y],
            since: self.command.start,
        };
        let solver = match self.controller.solver {
            FitSolverSpec::Fast => Solver::default(),
            FitSolverSpec::Paper => Solver::Paper(PaperParams::default()),
        };
        let fit = FitConfig {
            mode: self.controller.terrain_fit,
            solver,
        };
        TerrainFit::for_model(&model, fit.mode, fit.solver).map_err(|e| {
            ScenarioError::Invalid {
                path: self.source.clone(),
                field: "controller.solver".to_owned(),
                value: format!("{:?}", self.controller.solver),
                reason: e.to_string(),
            }
        })?;
        let mut sim = self.sim;
        sim.seed = self.seed;
        let c = &self.command;
        let walk = Command {
            twist: Twist::new(c.vx, c.vy, c.yaw_rate),
            pose: BodyPose::default(),
            gait: c.gait().map_err(|e| {
                self.invalid(
                    "command.step_time",
                    c.step_time.unwrap_or(0.0),
                    &e.to_string(),
                )
            })?,
            lift_height: c.lift_height,
        };
        Ok(BuiltScenario {
            scenario: self.clone(),
            model,
            urdf,
            terrain,
            scene: Scene { ground, obstacles },
            sim,
            believed,
            fit,
            walk,
            conditions,
            drift,
        })
    }

    /// The terrain the controller believes: `controller.terrain` or the real one, with the
    /// ramp errors of `conditions` applied (the believed terrain must then be a ramp).
    fn believed_terrain(
        &self,
        real: &TerrainModel,
        conditions: &Conditions,
        dir: &Path,
    ) -> Result<TerrainModel, ScenarioError> {
        let (desc, field) = match &self.controller.terrain {
            Some(desc) => (desc, "controller.terrain"),
            None => (&self.terrain, "terrain"),
        };
        if !self.conditions.needs_ramp() {
            return match &self.controller.terrain {
                Some(desc) => build_terrain(self, "controller.terrain", desc, dir),
                None => Ok(real.clone()),
            };
        }
        let TerrainDesc::Ramp(ramp) = desc else {
            return Err(ScenarioError::Invalid {
                path: self.source.clone(),
                field: "conditions.ramp_start_error".to_owned(),
                value: format!("{field} = {desc:?}"),
                reason: "ramp errors need a ramp as the believed terrain \
                         (controller.terrain, or terrain when that is absent)"
                    .to_owned(),
            });
        };
        let mut ramp = *ramp;
        let (s, c) = ramp.direction.sin_cos();
        ramp.start[0] += conditions.ramp_start_error * c;
        ramp.start[1] += conditions.ramp_start_error * s;
        ramp.angle += conditions.ramp_angle_error;
        build_terrain(self, "controller.terrain", &TerrainDesc::Ramp(ramp), dir)
    }
}

impl BuiltScenario {
    /// The controller, starting where the simulator spawns the robot.
    ///
    /// # Errors
    /// [`ControllerError`] for an invalid start or limits.
    pub fn controller(&self) -> Result<Controller, ControllerError> {
        Controller::new(
            &self.model,
            ControllerConfig {
                start: [self.sim.spawn.x, self.sim.spawn.y],
                terrain_fit: self.fit,
                touchdown: self.scenario.controller.touchdown_config(),
                ..ControllerConfig::default()
            },
        )
    }

    /// Everything the run loop needs to run this scenario on `platform`, logging to
    /// `recorder` if given (the run gets its own copies of the model and believed terrain).
    ///
    /// # Errors
    /// As [`BuiltScenario::controller`].
    pub fn run_parts<P>(
        &self,
        platform: P,
        recorder: Option<Recorder>,
    ) -> Result<RunParts<P>, ControllerError> {
        let s = &self.scenario;
        Ok(RunParts {
            controller: self.controller()?,
            believed: Arc::new(self.believed.clone()),
            walk: self.walk,
            start: s.command.start,
            stop: s.command.stop,
            duration: s.duration,
            control_rate: s.controller.control_rate,
            drift: self.drift,
            platform,
            recorder,
        })
    }
}
