//! The boundary between the controller and whatever executes its commands: the simulator
//! (`hexapod-sim`), the Dynamixel bus (`hexapod-dxl`) or its emulator.
//!
//! The run loop in the root crate calls, every control tick: [`Platform::read`] ->
//! controller tick -> [`Platform::write`] -> [`Platform::advance`]. The controller never
//! knows which platform it drives.

/// Joint commands for one control tick, 18-vectors leg-major (LF, LM, LR, RF, RM, RR ×
/// coxa, femur, tibia) in the model's joint convention (paper FK (38)-(40)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTargets {
    /// Goal positions (rad).
    pub position: [f64; 18],
    /// Goal speed magnitudes (rad/s) the servos should move at; 0 means "as fast as
    /// possible" (the AX-12A Moving Speed convention).
    pub speed: [f64; 18],
    /// Whether each joint is powered (torque enabled).
    pub enabled: [bool; 18],
}

impl Default for JointTargets {
    fn default() -> Self {
        JointTargets {
            position: [0.0; 18],
            speed: [0.0; 18],
            enabled: [true; 18],
        }
    }
}

/// What the platform measured at the start of a control tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feedback {
    /// Platform time of the measurement (s), monotonic.
    pub time: f64,
    /// Measured joint positions (rad), leg-major.
    pub position: [f64; 18],
    /// Measured joint velocities (rad/s), leg-major.
    pub velocity: [f64; 18],
    /// Sensed joint torques (N·m), leg-major, signed in the joint's positive direction (the
    /// AX-12A Present Load converted by the platform).
    pub load: [f64; 18],
    /// Whether each joint's reading in this tick is fresh (false: lost or timed-out servo).
    pub valid: [bool; 18],
}

impl Default for Feedback {
    fn default() -> Self {
        Feedback {
            time: 0.0,
            position: [0.0; 18],
            velocity: [0.0; 18],
            load: [0.0; 18],
            valid: [false; 18],
        }
    }
}

/// A robot, real or simulated, that takes joint targets and reports joint feedback.
pub trait Platform {
    /// The platform's error (bus errors, simulation failures).
    type Error;

    /// Reads the current joint feedback.
    ///
    /// # Errors
    /// When the platform cannot produce a reading (e.g. bus failure).
    fn read(&mut self) -> Result<Feedback, Self::Error>;

    /// Sends joint targets; they take effect until the next write.
    ///
    /// # Errors
    /// When the platform cannot accept them.
    fn write(&mut self, targets: &JointTargets) -> Result<(), Self::Error>;

    /// Lets `dt` seconds pass: the simulator integrates its physics, hardware waits for the
    /// next tick deadline.
    ///
    /// # Errors
    /// When the platform fails while time passes.
    fn advance(&mut self, dt: f64) -> Result<(), Self::Error>;
}
