//! # hexapod-sim
//!
//! Physics simulation of a hexapod on rapier with an AX-12A servo model.
pub mod error;
pub mod rng;
pub mod servo;

pub use error::SimError;
pub use hexapod_core::HexapodModel;
