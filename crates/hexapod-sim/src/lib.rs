//! # hexapod-sim
//!
//! Physics simulation of a hexapod on rapier with an AX-12A servo model (paper §III-B
//! validated its model against a physics simulation). It implements the platform trait of
//! `hexapod-core` so that the very controller that drives the robot drives the simulation.
//!
//! This crate is the landing place of the simulator; today it only re-exports the model.

pub use hexapod_core::HexapodModel;
