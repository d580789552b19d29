//! The simulator as a [`Platform`]: 18 AX-12A models driving the rapier world.

use crate::config::SimConfig;
use crate::error::SimError;
use crate::ground::Scene;
use crate::rng::SplitMix64;
use crate::servo::{Ax12, Drive};
use crate::world::SimWorld;
use hexapod_core::servo::ax12;
use hexapod_core::{Feedback, HexapodModel, JointTargets, Platform};

/// The simulated robot behind the platform trait.
///
/// - [`Platform::read`] returns what the servos report: Present Position (quantised to
///   0.29°), Present Speed (0.111 rpm units), Present Load converted to N·m
///   (fraction × stall torque, with seeded noise), all `valid`.
/// - [`Platform::write`] sets Goal Position, Moving Speed and Torque Enable of each servo.
/// - [`Platform::advance`] runs as many physics steps (each with a servo update) as fit in the
///   elapsed time: the control rate is whatever the caller's dt is, independent of the
///   physics rate. Time is kept as a step count, so it never drifts.
pub struct SimPlatform {
    world: SimWorld,
    servos: Vec<Ax12>,
    rng: SplitMix64,
    /// Platform time the caller has advanced to (s).
    target_time: f64,
    drives: [Drive; 18],
    /// Joint positions (rad) and velocities (rad/s) of the world's current state: what the
    /// servos observed after the last step is what they sense before the next one, so each
    /// step reads the joint state from rapier once.
    joint_state: ([f64; 18], [f64; 18]),
}

impl SimPlatform {
    /// A robot built from `model`, standing per `config.spawn` in `scene`, its servos
    /// holding the neutral stance.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] if `config` or the scene does not validate.
    pub fn new(model: &HexapodModel, config: &SimConfig, scene: &Scene) -> Result<Self, SimError> {
        let world = SimWorld::new(model, config, scene)?;
        let q = world.joint_positions();
        let joint_state = (q, world.joint_velocities());
        let servos = q
            .iter()
            .map(|&a| Ax12::new(config.servo, a))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SimPlatform {
            world,
            servos,
            rng: SplitMix64::new(config.seed),
            target_time: 0.0,
            drives: [Drive::default(); 18],
            joint_state,
        })
    }

    /// The physics world, for ground truth (body pose, feet, contacts, link poses).
    pub fn world(&self) -> &SimWorld {
        &self.world
    }

    /// Servo `joint` (0..17, leg-major).
    pub fn servo(&self, joint: usize) -> Option<&Ax12> {
        self.servos.get(joint)
    }

    /// Mutable servo `joint`, for register writes the platform trait has no word for (e.g.
    /// Torque Limit after an overload shutdown).
    pub fn servo_mut(&mut self, joint: usize) -> Option<&mut Ax12> {
        self.servos.get_mut(joint)
    }

    /// The output torque of every servo in the last step (N·m, noise-free truth of the load).
    pub fn motor_torques(&self) -> [f64; 18] {
        core::array::from_fn(|k| self.servos[k].output_torque())
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.world.time()
    }

    /// One physics step: servos sense and drive, the world integrates, servos observe.
    ///
    /// # Errors
    /// [`SimError::Diverged`] if the physics becomes non-finite.
    pub fn step(&mut self) -> Result<(), SimError> {
        let dt = self.world.physics_dt();
        let (q, v) = &self.joint_state;
        for k in 0..18 {
            self.drives[k] = self.servos[k].control(dt, q[k], v[k]);
        }
        self.world.step(&self.drives)?;
        self.joint_state = (self.world.joint_positions(), self.world.joint_velocities());
        let (q, v) = &self.joint_state;
        for k in 0..18 {
            self.servos[k].observe(dt, q[k], v[k]);
        }
        Ok(())
    }
}

impl Platform for SimPlatform {
    type Error = SimError;

    fn read(&mut self) -> Result<Feedback, SimError> {
        let mut fb = Feedback {
            time: self.world.time(),
            valid: [true; 18],
            ..Feedback::default()
        };
        for (k, s) in self.servos.iter().enumerate() {
            fb.position[k] = ax12::ticks_to_rad(s.present_position());
            fb.velocity[k] = ax12::present_speed_to_rad_s(s.present_speed());
            fb.load[k] =
                ax12::load_fraction(s.present_load(&mut self.rng)) * s.params().stall_torque;
        }
        Ok(fb)
    }

    /// Checks all 18 goals before writing any, so a bad target changes nothing.
    fn write(&mut self, targets: &JointTargets) -> Result<(), SimError> {
        let mut goals = [0u16; 18];
        let mut speeds = [0u16; 18];
        for k in 0..18 {
            goals[k] =
                ax12::rad_to_ticks(targets.position[k]).map_err(|_| SimError::GoalOutOfRange {
                    joint: k,
                    value: targets.position[k],
                    limit: ax12::GOAL_POSITION.si_range().1,
                })?;
            speeds[k] = ax12::rad_s_to_moving_speed(targets.speed[k]).map_err(|_| {
                SimError::SpeedOutOfRange {
                    joint: k,
                    value: targets.speed[k],
                    limit: ax12::MOVING_SPEED.si_range().1,
                }
            })?;
        }
        for (k, s) in self.servos.iter_mut().enumerate() {
            s.set_torque_enabled(targets.enabled[k]);
            s.set_goal_position(goals[k]);
            s.set_moving_speed(speeds[k]);
        }
        Ok(())
    }

    fn advance(&mut self, dt: f64) -> Result<(), SimError> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(SimError::InvalidTimeStep(dt));
        }
        self.target_time += dt;
        let h = self.world.physics_dt();
        // Steps due: floor(target / h), tolerant to the rounding of accumulated sums.
        let due = (self.target_time / h + 1e-6).floor() as u64;
        while self.world.steps() < due {
            self.step()?;
        }
        Ok(())
    }
}
