//! The simulator's error type.

/// What can go wrong building or running a simulation. Every variant names the offending
/// quantity and carries its value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A configuration or servo parameter is out of its valid range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Dotted path of the parameter (e.g. `servo.cw_compliance_slope`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// A joint goal position cannot be expressed as an AX-12A Goal Position (0..=1023 ticks
    /// over 300°, i.e. about ±150° around the joint zero) or is not finite.
    #[error("goal position of joint {joint} = {value} rad is outside the servo range ±{limit} rad")]
    GoalOutOfRange {
        /// Joint index 0..17 (leg-major).
        joint: usize,
        /// The requested angle (rad).
        value: f64,
        /// Largest representable magnitude (rad).
        limit: f64,
    },
    /// A joint goal speed is negative, not finite or above the Moving Speed range (1023 units,
    /// about 11.9 rad/s).
    #[error("goal speed of joint {joint} = {value} rad/s is outside 0..={limit} rad/s")]
    SpeedOutOfRange {
        /// Joint index 0..17 (leg-major).
        joint: usize,
        /// The requested speed (rad/s).
        value: f64,
        /// Largest representable speed (rad/s).
        limit: f64,
    },
    /// `advance` was given a negative or non-finite duration.
    #[error("invalid time step dt = {0} s: must be finite and >= 0")]
    InvalidTimeStep(f64),
    /// The terrain produced a non-finite height while being sampled.
    #[error("terrain height at ({x}, {y}) is not finite: {value}")]
    NonFiniteTerrain {
        /// World x of the sample (m).
        x: f64,
        /// World y of the sample (m).
        y: f64,
        /// The height returned.
        value: f64,
    },
    /// The physics state became non-finite (an unstable configuration).
    #[error("simulation diverged at t = {time} s: {what} is not finite")]
    Diverged {
        /// Simulation time (s).
        time: f64,
        /// Which quantity went non-finite.
        what: &'static str,
    },
}
