//! The gait engine (paper §II-A, footnote 1: the paper uses NUKE's): gait tables, their
//! validation, user-defined gaits, the continuous-time gait clock and the swing profile.
//!
//! - [`Gait`] / [`GaitTable`]: a cycle of steps with one swing window per leg, validated
//!   (every leg swings exactly once per cycle; statically stable gaits keep ≥ 3 feet down on
//!   both sides; adjacent legs swing together only where allowed).
//! - [`GaitKind`]: NUKE's ripple, ripple-smooth, amble, amble-smooth and tripod (NUKE's
//!   tables, without its tripod bug) and a wave gait.
//! - `GaitSpec` (`alloc` + `serde`): user gaits drawn as per-leg step patterns; TOML text
//!   with the `toml` feature.
//! - [`GaitEngine`]: the clock, start/stop, safe switching, per-leg [`LegPhase`].
//! - [`lift_profile`], [`travel_profile`]: the swing trajectory.

mod builtin;
mod engine;
mod error;
mod table;
mod trajectory;
#[cfg(all(feature = "alloc", feature = "serde"))]
mod user;

pub use builtin::{GaitKind, NUKE_SMOOTH_TRANSITION, NUKE_STD_TRANSITION, ParseGaitError};
pub use engine::{GaitEngine, GaitMode, LegEvents, LegPhase, Swing};
pub use error::GaitError;
pub use table::{Gait, GaitTable, LegPairs, MAX_STEPS, SwingWindow};
pub use trajectory::{SwingPart, lift_profile, travel_profile};
#[cfg(feature = "toml")]
pub use user::{GaitFileError, NamedGait, gait_from_toml_str};
#[cfg(all(feature = "alloc", feature = "serde"))]
pub use user::{GaitSpec, PatternSpec};

#[cfg(test)]
mod tests;
