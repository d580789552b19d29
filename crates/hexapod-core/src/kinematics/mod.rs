//! Leg kinematics (paper §II-A): the body-to-leg frame (2), inverse kinematics (3)-(7),
//! forward kinematics through the joint frames (38)-(40), and analytic foot Jacobians.

mod error;
mod jacobian;
mod leg_fk;
mod leg_frame;
mod leg_ik;

pub use error::IkError;
pub use jacobian::leg_jacobian;
pub use leg_fk::{LegFrames, leg_fk, leg_frames};
pub use leg_frame::{body_to_leg, leg_to_body};
pub use leg_ik::{REACH_TOLERANCE, leg_ik, leg_ik_unchecked};
