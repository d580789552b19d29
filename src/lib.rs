//! # hexapod
//!
//! The runtime and command line of hexapod: terrain-aware control for 18-DOF hexapod robots
//! after Zangrandi, Arrigoni and Braghin, *Control of a Hexapod Robot Considering Terrain
//! Interaction* (arXiv:2112.10206). The algorithms live in `hexapod-core`; this crate joins
//! a controller, a platform (`hexapod-sim` or `hexapod-dxl`) and a recorder, and provides
//! the `hexapod` CLI (feature `cli`, on by default; the Python wheel builds without it).

#[cfg(feature = "cli")]
pub mod cli;
#[cfg(feature = "cli")]
pub mod experiment;
#[cfg(feature = "cli")]
pub mod fuzz;
pub mod hardware;
pub mod physics_bus;
pub mod recorder;
pub mod runtime;
pub mod scenario;
pub mod sweep;

pub use hexapod_core as core;
