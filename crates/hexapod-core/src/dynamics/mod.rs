//! The constrained dynamic model of the hexapod and its torque estimate (paper §III-A,
//! eqs 35-57).
//!
//! The robot is an unconstrained tree, a floating body with six 3-link legs, whose grounded
//! feet are kinematic constraints adjoined to the Lagrange equations. With the full state
//! X = [X_a; X_b] (52), X_a the 18 joint angles (37) and X_b = [x, y, z, rot_x, rot_y, rot_z]
//! (35) with R = Rz·Ry·Rx (8):
//!
//! - τ_a, τ_b (56)-(57): the unconstrained inverse dynamics M Ẍ + C Ẋ + ∂U/∂X, split into
//!   the joint rows and the body rows, computed by recursive Newton-Euler ([`DynamicsData::update`]).
//! - A_c, B_c (42)-(50): the stance constraints A_c Ẋ_b + B_c Ẋ_a = 0 for stance flags ip
//!   ([`constraint_matrices`]).
//! - τ = τ_a + (−A_c⁺ B_c)ᵀ τ_b (53): the actuator torques with the stance legs carrying the
//!   body, A_c⁺ = (A_cᵀA_c)⁻¹A_cᵀ the left pseudo-inverse ([`DynamicsData::torques`]), and
//!   Algorithm 1's hypothetical touchdown of one more leg ([`DynamicsData::touchdown`]).
//! - Beyond the paper, a second stance-force model ([`StanceForces::Compliant`],
//!   [`DynamicsData::compliant_torques`]): the legs as the springs their position-controlled
//!   servos make, feet pinned where they touched down, forces of least compliance energy
//!   (`dynamics/compliance.rs`), and a third ([`StanceForces::Deflection`],
//!   [`DynamicsData::deflection_torques`]): every servo's own torque law at its measured
//!   deflection, the torque it applies and senses (`dynamics/deflection.rs`). (53) stays the
//!   default ([`StanceForces::Paper`]).
//!
//! # Conventions
//! - τ_b is the generalised force conjugate to the plain time derivatives of X_b: its first
//!   three entries are world-axis forces (N), the last three are conjugate to the Euler-angle
//!   rates (N·m), τ_b = Ψᵀ W with W the body wrench (body frame, about the body origin) and Ψ
//!   of (48). A floating-base library with a free-flyer joint (Pinocchio's `rnea` with body
//!   velocity v = Ψ Ẋ_b and acceleration Ψ Ẍ_b + Ψ̇ Ẋ_b) returns W.
//! - Joint torques act about each joint's +axis of (38)-(40) (coxa +z, femur and tibia +y),
//!   applied by the servo on its child link; link inertias are those of the URDF in the joint
//!   frames; gravity is [`STANDARD_GRAVITY`] along world −z unless changed with
//!   [`DynamicsModel::with_gravity`].
//! - The paper's (56) writes (Xᵀ ⊗ I) ∂M_a/∂X; the Christoffel term it denotes is
//!   (Ẋᵀ ⊗ I) ∂M_a/∂X = Ṁ_a, as the test-only reference (`dynamics/reference.rs`) implements it.
//!
//! # Verification
//! The tests in `dynamics/tests/` check the recursion against the literal Lagrangian of
//! `dynamics/reference.rs` (54)-(57), a test-only module, energy-rate identities, the gradient of (55), statics balance,
//! a textbook fixed-base RNEA per leg, the dense (53), virtual work on admissible motions,
//! and yaw/translation invariance. `dynamics/tests/pinocchio_crosscheck.py` (outside CI)
//! compares the CLI with Pinocchio's free-flyer RNEA and contact Jacobians on random states.
//!
//! # Degenerate cases
//! - Fewer than 3 stance legs, or collinear stance feet: A_c is rank deficient and
//!   [`DynamicsData::torques`] returns [`DynamicsError::TooFewStanceLegs`] or
//!   [`DynamicsError::DegenerateSupport`]. No stance leg at all is a free flight: τ = τ_a.
//! - Gimbal lock (cos rot_y = 0): Ψ and thus A_c lose rank, so the literal (53) is undefined;
//!   the structured solution never inverts Ψ and returns its continuous limit, the
//!   parametrisation-independent contact forces. τ_b stays finite (Ψᵀ W).
//! - A singular stance leg (B_{c,l} singular): (53) never inverts B_c and stays well defined;
//!   only the rate map (46) fails, with [`DynamicsError::SingularLeg`].
//! - NaN or infinite inputs: [`DynamicsError::NonFinite`] naming the entry.

mod compliance;
mod constraint;
mod data;
mod deflection;
mod error;
mod euler;
mod model;
// The literal Lagrangian (53)-(57): the oracle of the tests, too slow for any other use.
#[cfg(test)]
pub mod reference;
mod rnea;
mod spatial;
mod state;
mod support;

#[cfg(test)]
mod tests;

pub use compliance::{
    Compliance, StanceForces, cartesian_stiffness, compliant_forces, foot_wrench,
    weighted_gram_term,
};
pub use constraint::{
    SINGULAR_LEG_TOLERANCE, constrained_joint_rates, constraint_a, constraint_b,
    constraint_matrices, hat,
};
pub use data::{ConstrainedTorques, DynamicsData};
pub use deflection::{closest_foot_force, servo_torques};
pub use error::DynamicsError;
pub use euler::EulerMap;
pub use model::{DynamicsModel, STANDARD_GRAVITY};
pub use state::{Motion, State};
pub use support::PIVOT_TOLERANCE;
