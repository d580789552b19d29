//! # hexapod-sim
//!
//! Physics simulation of a hexapod on rapier with an AX-12A servo model.
pub mod config;
pub mod error;
pub mod ground;
mod platform;
pub mod rng;
pub mod servo;
pub mod world;

pub use config::SimConfig;
pub use error::SimError;
pub use ground::{Ground, HeightGrid, Obstacle, Rect, Scene};
pub use hexapod_core::HexapodModel;
pub use platform::SimPlatform;
pub use servo::{Ax12, ServoParams};
pub use world::SimWorld;
