//! Endpoint handling of paper §II-A: the transform chain (1), (8)-(18) that keeps pushing
//! feet fixed on the ground and places swinging feet over the terrain.
//!
//! [`chain`] holds one function per equation; [`Locomotion`] is the state that carries
//! T_tr, T_gb and the endpoints from tick to tick.

pub mod chain;
mod planar;
mod state;

pub use planar::{PlanarDisplacement, gait_increment, swing_displacement};
pub use state::{ChainInput, FootMode, Locomotion};
