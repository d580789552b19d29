//! The controller: one entry point, [`Controller::tick`], that turns the operator
//! [`Command`], the platform [`Feedback`] and the believed terrain into 18 joint targets.
//!
//! Model/Data split (as in Pinocchio): [`Controller`] is immutable (the robot model, its
//! dynamics, the settings); every piece of state lives in [`ControllerData`], preallocated
//! by [`Controller::init`] and checked against the controller at every tick. A tick
//! allocates nothing.
//!
//! One tick, in order:
//! 1. command rate limiting ([`CommandState::update`]);
//! 2. the model-torque estimate of Algorithm 1, line 1 (`estimate.rs`, both controllers);
//! 3. with the closed loop, Algorithm 1 itself ([`ClosedLoop`]): touchdown sensing, and the
//!    sensed ground that corrects the believed terrain;
//! 4. the gait engine ([`crate::gait::GaitEngine::advance`]), unless a leg searches for
//!    the ground; with the closed loop at a pace its servos follow, the time it waited made
//!    up by longer strides (`pace.rs`);
//! 5. the terrain fit Q_ter (19)-(34) ([`TerrainFit`]) at this tick's gait frame T_tr, on
//!    the believed terrain as corrected in step 3;
//! 6. the transform chain (8)-(18) ([`Locomotion::step`]);
//! 7. leg IK (2)-(7) for the six legs. A leg whose IK fails keeps its last valid joint
//!    targets and reports the error in [`ControllerData::ik_error`]; the tick still
//!    succeeds.

mod check;
mod data;
mod estimate;
mod pace;

pub use data::ControllerData;

use crate::command::Twist;
use crate::command::{Command, CommandError, CommandLimits, CommandState};
use crate::dynamics::{Compliance, DynamicsData, DynamicsModel};
use crate::gait::{GaitEngine, LegEvents};
use crate::kinematics::IkError;
use crate::leg::LegId;
use crate::leg::PerLeg;
use crate::locomotion::{ChainInput, Locomotion, gait_increment};
use crate::model::HexapodModel;
use crate::platform::{Feedback, JointTargets};
use crate::terrain::Terrain;
use crate::terrain_fit::{FitConfig, FitError, TerrainFit, TrPose};
use crate::touchdown::{ClosedLoop, Tick, TouchdownConfig, TouchdownConfigError};
use nalgebra::Isometry3;

/// Why a tick (or the initialisation) was refused. A refused tick leaves the data unchanged.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// The command is not usable.
    #[error(transparent)]
    Command(#[from] CommandError),
    /// The time step is not finite and positive, or longer than the shortest swing or push
    /// of the active and requested gaits (a lift-off or touchdown could be skipped).
    #[error("time step dt = {dt} s must be finite, positive and at most {max} s")]
    TimeStep {
        /// The time step given (s).
        dt: f64,
        /// The longest accepted (s).
        max: f64,
    },
    /// The terrain fit's Q_ter at the start has a non-finite entry (the terrain's height
    /// or gradient is not finite under the shoulders).
    #[error("terrain transform Q_ter is not finite")]
    TerrainTransform,
    /// A terrain-fit setting is out of range.
    #[error("terrain fit: {0}")]
    TerrainFit(#[from] FitError),
    /// The data was made by another controller (another model or other settings).
    #[error(
        "controller data was made for another controller (fingerprint {found:016x}, this controller's {expected:016x}): build it with this controller's init"
    )]
    DataMismatch {
        /// This controller's fingerprint.
        expected: u64,
        /// The data's.
        found: u64,
    },
    /// The starting position is not finite.
    #[error("start position ({x}, {y}) m is not finite")]
    StartPosition {
        /// SP_x (m).
        x: f64,
        /// SP_y (m).
        y: f64,
    },
    /// A foot of the initial stance is not reachable.
    #[error("initial stance: {0}")]
    InitialStance(IkError),
    /// A closed-loop setting is out of range.
    #[error(transparent)]
    Touchdown(#[from] TouchdownConfigError),
}

/// Immutable controller settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerConfig {
    /// Command bounds and rate limits.
    pub limits: CommandLimits,
    /// Starting position SP_x, SP_y in the world (m), eq (1); SP_z is the stance body
    /// height (terrain elevation is Q_ter's business).
    pub start: [f64; 2],
    /// The terrain fit Q_ter (19)-(34) the controller runs every tick (default: full fit
    /// with the fast solver; identity on flat ground).
    pub terrain_fit: FitConfig,
    /// The closed loop of §IV (Algorithm 1): `Some` senses touchdown from the servos' load;
    /// `None` is the stock open-loop (NUKE-like) controller, whose feet land where planned.
    pub touchdown: Option<TouchdownConfig>,
}

impl Default for ControllerConfig {
    /// Default limits, start at the origin, full terrain fit, stock (open-loop) touchdown.
    fn default() -> Self {
        ControllerConfig {
            limits: CommandLimits::default(),
            start: [0.0, 0.0],
            terrain_fit: FitConfig::default(),
            touchdown: None,
        }
    }
}

/// What one tick consumes.
#[derive(Clone, Copy, Debug)]
pub struct TickInput<'a, T: Terrain + ?Sized> {
    /// The operator command.
    pub command: &'a Command,
    /// The platform's measurement at the start of the tick: joint positions and rates build
    /// the dynamic model's state (both controllers, for [`ControllerData::model_torques`]);
    /// the closed loop compares the load with the model (Algorithm 1).
    pub feedback: &'a Feedback,
    /// The terrain the controller believes, h(x, y) (world, m): the terrain fit (19)-(34)
    /// and the swing correction (17) use it, corrected by what the closed loop sensed.
    pub terrain: &'a T,
    /// Time since the previous tick (s).
    pub dt: f64,
}

/// The kinematic controller.
///
/// # Examples
///
/// Model, controller, initial data, then one 50 Hz tick standing still on flat ground with
/// the servos reporting the pose they were sent:
///
/// ```
/// use hexapod_core::terrain::Flat;
/// use hexapod_core::{Command, Controller, ControllerConfig, Feedback, HexapodModel, TickInput};
///
/// let model = HexapodModel::phantomx();
/// let controller = Controller::new(&model, ControllerConfig::default())?;
/// let ground = Flat::default();
/// let command = Command::default(); // stand still
/// let mut data = controller.init(&command, &ground)?;
///
/// // At t = 0 the robot stands in the model's neutral stance.
/// let neutral = model.neutral_joints().to_array();
/// let start = data.joints().to_array();
/// assert!(start.iter().zip(&neutral).all(|(q, n)| (q - n).abs() < 1e-9));
///
/// // One tick of 20 ms; the feedback is what the platform measured (here: that pose).
/// let feedback = Feedback { position: start, ..Feedback::default() };
/// let input = TickInput {
///     command: &command,
///     feedback: &feedback,
///     terrain: &ground,
///     dt: 0.02,
/// };
/// let targets = controller.tick(&mut data, &input)?;
/// assert!(targets.position.iter().all(|q| q.is_finite()));
/// assert!((data.time() - 0.02).abs() < 1e-12);
/// // Flat ground: the terrain fit keeps the body level, Q_ter = identity.
/// assert!(data.fit_report().pose.q_ter().translation.vector.norm() < 1e-12);
/// // Standing still, the goal positions stay on the neutral stance.
/// assert!(targets.position.iter().zip(&neutral).all(|(q, n)| (q - n).abs() < 1e-9));
/// # Ok::<(), hexapod_core::ControllerError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    config: ControllerConfig,
    model: HexapodModel,
    /// The dynamic model of `model`, built once (Algorithm 1, line 1).
    dynamics: DynamicsModel,
    /// The terrain fit as configured, with no warm start yet: each data gets a copy.
    fit: TerrainFit,
    /// Algorithm 1, if configured.
    closed_loop: Option<ClosedLoop>,
    /// The fingerprint of the model and settings, which data must carry.
    fingerprint: u64,
}

impl Controller {
    /// A controller of `model` (copied: the controller owns it) with `config`.
    ///
    /// # Errors
    /// [`ControllerError::Command`] for a bad limit, [`ControllerError::StartPosition`],
    /// [`ControllerError::TerrainFit`] for a bad solver setting,
    /// [`ControllerError::Touchdown`] for a bad closed-loop setting.
    pub fn new(
        model: &HexapodModel,
        config: ControllerConfig,
    ) -> Result<Controller, ControllerError> {
        config.limits.validate()?;
        let [x, y] = config.start;
        if !(x.is_finite() && y.is_finite()) {
            return Err(ControllerError::StartPosition { x, y });
        }
        let fit = TerrainFit::for_model(model, config.terrain_fit.mode, config.terrain_fit.solver)?;
        let closed_loop = config.touchdown.map(ClosedLoop::new).transpose()?;
        Ok(Controller {
            fingerprint: check::fingerprint(&(model, &config)),
            config,
            model: model.clone(),
            dynamics: DynamicsModel::new(model),
            fit,
            closed_loop,
        })
    }

    /// The settings.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The robot model.
    pub fn model(&self) -> &HexapodModel {
        &self.model
    }

    /// Algorithm 1's settings, if the closed loop runs.
    pub fn closed_loop(&self) -> Option<&ClosedLoop> {
        self.closed_loop.as_ref()
    }

    /// The per-tick data at the starting position, standing, with the terrain fit Q_ter,0
    /// of the start on `terrain` (identity on flat ground), feet on the terrain under their
    /// neutral endpoints, with `command`'s gait active.
    ///
    /// # Errors
    /// [`ControllerError::TerrainTransform`] if the fit is not finite there,
    /// [`ControllerError::InitialStance`] if a foot cannot be reached.
    pub fn init<T: Terrain + ?Sized>(
        &self,
        command: &Command,
        terrain: &T,
    ) -> Result<ControllerData, ControllerError> {
        let model = &self.model;
        let [x, y] = self.config.start;
        let mut fit = self.fit;
        let start = Isometry3::translation(x, y, model.stance().body_height);
        let fit_report = fit.solve(
            terrain,
            &TrPose::from_gait_frame(&start, model.stance().body_height),
        );
        let q_ter = fit_report.pose.q_ter();
        if !is_finite(&q_ter) {
            return Err(ControllerError::TerrainTransform);
        }
        let chain = Locomotion::new(model, x, y, &q_ter, terrain);
        let joints = model
            .ik(chain.feet())
            .map_err(ControllerError::InitialStance)?;
        let targets = JointTargets {
            position: joints.to_array(),
            ..JointTargets::default()
        };
        Ok(ControllerData {
            made_for: self.fingerprint,
            dynamics: DynamicsData::new(&self.dynamics),
            model_torques: None,
            stance: PerLeg([true; 6]),
            pins: PerLeg::default(),
            compliance: Compliance::default(),
            body_prev: estimate::body_coordinates(chain.t_gb()),
            behind: 0.0,
            fit,
            fit_report,
            closed_loop: self.closed_loop.as_ref().map(ClosedLoop::init),
            time: 0.0,
            command: CommandState {
                lift_height: command.lift_height,
                ..CommandState::default()
            },
            gait: GaitEngine::new(command.gait),
            chain,
            joints,
            ik_errors: Default::default(),
            targets,
        })
    }

    /// Checks that `data` was made by [`Self::init`] of a controller with this model and
    /// these settings (Pinocchio's `model.check(data)`).
    ///
    /// # Errors
    /// [`ControllerError::DataMismatch`] otherwise.
    pub fn check(&self, data: &ControllerData) -> Result<(), ControllerError> {
        if data.made_for == self.fingerprint {
            Ok(())
        } else {
            Err(ControllerError::DataMismatch {
                expected: self.fingerprint,
                found: data.made_for,
            })
        }
    }

    /// One control tick (the steps of the module docs): command → estimate → Algorithm 1 →
    /// gait → terrain fit → transform chain (8)-(18) → 18 joint targets.
    ///
    /// # Errors
    /// [`ControllerError::DataMismatch`], [`ControllerError::TimeStep`],
    /// [`ControllerError::Command`] or [`ControllerError::TerrainTransform`]; `data` is then
    /// unchanged. IK failures are not errors: see [`ControllerData::ik_error`].
    pub fn tick<T: Terrain + ?Sized>(
        &self,
        data: &mut ControllerData,
        input: &TickInput<'_, T>,
    ) -> Result<JointTargets, ControllerError> {
        self.check(data)?;
        let model = &self.model;
        let dt = input.dt;
        // The gait walked: the command's, or with the closed loop at a pace its servos follow.
        let requested = match &self.closed_loop {
            Some(algorithm) => pace::paced_gait(
                &input.command.gait,
                input
                    .command
                    .lift_height
                    .min(self.config.limits.max_lift_height),
                algorithm.config(),
            ),
            None => input.command.gait,
        };
        let max = data
            .gait
            .gait()
            .max_time_step()
            .min(requested.max_time_step());
        if !(dt.is_finite() && dt > 0.0 && dt <= max) {
            return Err(ControllerError::TimeStep { dt, max });
        }
        // The stride budget: pushes of the longest push time, doubled while the gait settles
        // after a start or switch (a foot may then travel a whole stride from neutral).
        let settling = if data.gait.settling() { 2.0 } else { 1.0 };
        let push_time = settling
            * data
                .gait
                .gait()
                .longest_push_time()
                .max(requested.longest_push_time());
        data.command
            .update(input.command, &self.config.limits, push_time, dt)?;
        let twist = data.command.twist;
        let held = data.closed_loop.map_or_else(PerLeg::default, |c| c.held());
        let ip = estimate::estimate(model, &self.dynamics, data, input.feedback, &held, dt);
        let waiting = match (&self.closed_loop, data.closed_loop.as_mut()) {
            (Some(algorithm), Some(state)) => algorithm.step(
                state,
                &mut Tick {
                    model,
                    feedback: input.feedback,
                    dt,
                    gait: &data.gait,
                    chain: &mut data.chain,
                    joints: &data.joints,
                    targets: &data.targets,
                    dynamics: &data.dynamics,
                    have_model: data.model_torques.is_some(),
                    ip: &ip,
                },
                input.terrain,
                &self.config.limits,
            ),
            _ => false,
        };
        // While a leg searches for the ground below its planned touchdown, the gait waits
        // (Algorithm 1: legs "reach ground and stop right on before moving to the push
        // phase"); the body walks on for the first `wait_walk` seconds of a wait, the stance
        // legs pushing on, so that a short wait costs no speed. The time the body stood
        // still is made up by longer strides afterwards (`catch_up`).
        let walking = match (&self.closed_loop, &data.closed_loop) {
            (Some(algorithm), Some(state)) => state.walking(algorithm.config()),
            _ => false,
        };
        let twist = match &self.closed_loop {
            Some(algorithm) => pace::catch_up(
                &mut data.behind,
                &twist,
                waiting && !walking,
                data.gait.gait().cycle_time(),
                self.config.limits.stride_share(&twist, push_time),
                algorithm.config().catch_up,
                dt,
            ),
            None => twist,
        };
        let (events, increment) = if waiting {
            let twist = if walking { twist } else { Twist::default() };
            (LegEvents::default(), gait_increment(&twist, dt))
        } else {
            let events =
                data.gait
                    .advance(dt, !twist.is_zero(), &requested, data.command.lift_height);
            (events, gait_increment(&twist, dt))
        };
        // Q_ter at this tick's gait frame, on the ground the controller believes (with what
        // the closed loop sensed). A fit that fails keeps the last good (finite) pose.
        let terrain = data.believed_ground(input.terrain);
        let t_tr = data.chain.next_t_tr(&increment);
        let height = model.stance().body_height;
        data.fit_report = data
            .fit
            .solve(&terrain, &TrPose::from_gait_frame(&t_tr, height));
        let q_ter = data.fit_report.pose.q_ter();
        data.chain.step(&ChainInput {
            increment,
            twist,
            q_ter: &q_ter,
            pose: &data.command.pose,
            gait: data.gait.gait(),
            legs: data.gait.legs(),
            events: &events,
            terrain: &terrain,
        });
        for leg in LegId::ALL {
            match model.leg_ik(leg, &data.chain.feet()[leg]) {
                Ok(q) => {
                    let i = 3 * leg.index();
                    let (prev, new) = (data.joints[leg].to_array(), q.to_array());
                    for j in 0..3 {
                        data.targets.speed[i + j] =
                            tracking_speed(new[j] - prev[j], dt, model.leg(leg).limits[j].velocity);
                        data.targets.position[i + j] = new[j];
                    }
                    data.joints[leg] = q;
                    data.ik_errors[leg] = None;
                }
                Err(e) => {
                    let i = 3 * leg.index();
                    data.targets.speed[i..i + 3].fill(0.0);
                    data.ik_errors[leg] = Some(e);
                }
            }
        }
        data.time += dt;
        Ok(data.targets)
    }
}

/// The goal speed (rad/s) that reaches a target `delta` rad away in one tick of `dt` s: the
/// servo then arrives as the next target is sent. A joint that cannot move that fast (more
/// than `limit`, the joint's velocity limit) gets 0, which in the `JointTargets` convention
/// (the AX-12A Moving Speed register) means "as fast as the servo can".
fn tracking_speed(delta: f64, dt: f64, limit: f64) -> f64 {
    let speed = delta.abs() / dt;
    if speed > limit { 0.0 } else { speed }
}

/// True if every entry of the transform is finite.
fn is_finite(q: &Isometry3<f64>) -> bool {
    q.translation.vector.iter().all(|v| v.is_finite())
        && q.rotation.coords.iter().all(|v| v.is_finite())
}
