//! Errors of inverse kinematics.

use crate::leg::{Joint, LegId};

/// Why a foot target has no joint solution.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The target is farther from (or closer to) the femur axis than the femur and tibia
    /// can reach: `distance` is the femur-axis-to-target distance `im` of eq (4).
    #[error(
        "{leg}: foot target out of reach: {distance} m from the femur joint, reachable {min} .. {max} m"
    )]
    OutOfReach {
        /// Leg.
        leg: LegId,
        /// Distance `im` from the femur joint to the target (m), eq (4).
        distance: f64,
        /// Smallest reachable distance |l_f − l_t| (m).
        min: f64,
        /// Largest reachable distance l_f + l_t (m).
        max: f64,
    },
    /// The target lies on the coxa axis, where θ is undefined.
    #[error("{leg}: foot target on the coxa axis ({radius} m from it): coxa angle undefined")]
    Singular {
        /// Leg.
        leg: LegId,
        /// Horizontal distance of the target from the coxa axis (m).
        radius: f64,
    },
    /// The solution exists but a joint would leave its limits.
    #[error("{leg} {joint} joint: {value} rad is outside its limits {lower} .. {upper} rad")]
    JointLimit {
        /// Leg.
        leg: LegId,
        /// Joint.
        joint: Joint,
        /// Angle the solution needs (rad).
        value: f64,
        /// Lower limit (rad).
        lower: f64,
        /// Upper limit (rad).
        upper: f64,
    },
    /// The target has a NaN or infinite coordinate.
    #[error("{leg}: foot target is not finite")]
    NonFinite {
        /// Leg.
        leg: LegId,
    },
}

impl IkError {
    /// The failure's snake_case name, as the command line's JSON `kind` and the Python
    /// exception (`OutOfReachError`, ...) tell it: `out_of_reach`, `joint_limit`, `singular`,
    /// `non_finite`.
    pub const fn kind(&self) -> &'static str {
        match self {
            IkError::OutOfReach { .. } => "out_of_reach",
            IkError::JointLimit { .. } => "joint_limit",
            IkError::Singular { .. } => "singular",
            IkError::NonFinite { .. } => "non_finite",
        }
    }
}
