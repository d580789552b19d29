//! Errors of the dynamic model.

use crate::leg::LegId;

/// Why the dynamic model (eqs 35-57) cannot produce torques for a state.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// An input coordinate is NaN or infinite.
    #[error("{field}[{index}] = {value} is not finite")]
    NonFinite {
        /// Which input: `body.q`, `body.qd`, `body.qdd`, `joints.q`, `joints.qd`,
        /// `joints.qdd`, or `gravity`.
        field: &'static str,
        /// Index within that vector.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The inputs are finite but so large that a result overflowed.
    #[error("{field} overflowed to a non-finite value: the state is too large to evaluate")]
    Overflow {
        /// Which result: `tau_a`, `tau_b` or `tau`.
        field: &'static str,
    },
    /// Fewer than three legs are in stance: the stacked constraint matrix A_c of (49) has
    /// rank below 6, so its left pseudo-inverse in (53) does not exist.
    #[error(
        "{count} stance leg(s): A_c (49) needs at least 3 grounded feet to have full column rank 6"
    )]
    TooFewStanceLegs {
        /// Number of legs with ip_i = 1.
        count: usize,
    },
    /// Three or more legs are in stance but their feet are (nearly) collinear, so A_c still
    /// loses rank: the support cannot resist a moment about that line.
    #[error(
        "stance feet are collinear: A_c (49) is rank deficient (relative pivot {pivot:e} of A_c^T A_c below {tolerance:e})"
    )]
    DegenerateSupport {
        /// Smallest pivot of the Cholesky factor of A_c^T A_c divided by its diagonal entry.
        pivot: f64,
        /// The threshold it fell below.
        tolerance: f64,
    },
    /// A leg's constraint Jacobian B_{c,l} (47) is singular (leg stretched straight or foot on
    /// the coxa axis), so its joint rates cannot follow the body by (46).
    #[error("{leg}: B_c,l (47) is singular (|det| = {det:e} m^3), eq (46) has no solution")]
    SingularLeg {
        /// Leg.
        leg: LegId,
        /// Determinant of the leg's foot Jacobian (m³).
        det: f64,
    },
    /// An input of the compliant stance-force model ([`super::Compliance`]) is out of range:
    /// a stiffness not finite and positive, or a deflection not finite.
    #[error(
        "{field}[{index}] = {value}: a stiffness must be finite and > 0 N·m/rad, a deflection finite (m)"
    )]
    InvalidCompliance {
        /// `stiffness` or `deflection.<leg>`.
        field: &'static str,
        /// Component (joint, or axis x, y, z).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A stance-force model needs an input the caller did not give: the servos' goal angles
    /// (`commanded`) for [`super::StanceForces::Deflection`].
    #[error("{field} is required by the stance-force model `{model}`")]
    MissingInput {
        /// The missing input's name.
        field: &'static str,
        /// The model that needs it.
        model: &'static str,
    },
    /// The Euler-angle map Ψ of (48) is singular (rot_y = ±π/2, gimbal lock).
    #[error("rot_y = {rot_y} rad: the Euler-rate map Psi of (48) is singular (cos rot_y = 0)")]
    GimbalLock {
        /// The body pitch angle (rad).
        rot_y: f64,
    },
}

impl DynamicsError {
    /// The failure's snake_case name, the `kind` of the command line's JSON error and of
    /// the Python `DynamicsError`: `non_finite`, `overflow`, `too_few_stance_legs`,
    /// `degenerate_support`, `singular_leg`, `invalid_compliance`, `missing_input`,
    /// `gimbal_lock`.
    pub const fn kind(&self) -> &'static str {
        match self {
            DynamicsError::NonFinite { .. } => "non_finite",
            DynamicsError::Overflow { .. } => "overflow",
            DynamicsError::TooFewStanceLegs { .. } => "too_few_stance_legs",
            DynamicsError::DegenerateSupport { .. } => "degenerate_support",
            DynamicsError::SingularLeg { .. } => "singular_leg",
            DynamicsError::InvalidCompliance { .. } => "invalid_compliance",
            DynamicsError::MissingInput { .. } => "missing_input",
            DynamicsError::GimbalLock { .. } => "gimbal_lock",
        }
    }
}
