//! # hexapod-sim
//!
//! Physics simulation of the PhantomX on rapier with an AX-12A servo model, behind the
//! `hexapod_core::Platform` trait, so the very controller that drives the robot drives the
//! simulation (the paper validated its model against a physics simulation, §III).
//!
//! ## Layout
//! - [`SimWorld`] (module [`world`]): the rapier world built from a
//!   [`HexapodModel`]: body and 18 links with the model's masses, CoMs and inertias, revolute
//!   joints with the model's limits, foot spheres, the ground and obstacles; ground truth
//!   ([`world::truth`]) for metrics and `/tf`.
//! - [`servo`]: the AX-12A model (compliance margin/slope/punch, speed–torque curve,
//!   Moving Speed, 10-bit quantisation, Present Load with noise, overload shutdown).
//! - [`ground`]: flat ground, heightfields sampled from any `hexapod_core::Terrain`, and box
//!   [`Obstacle`]s that can be hidden from the controller.
//! - [`SimPlatform`]: 18 servos on the world, implementing `Platform`; the control rate is
//!   the caller's, the physics rate [`SimConfig::physics_rate`] (default 1 kHz).
//!
//! ## Choices
//! **f32.** The pinned `rapier3d` 0.36.1 is the f32 build (`rapier3d-f64` is a separate
//! crate). At the robot's scale (< 1 m) f32 resolves 0.1 µm and 1e-7 rad, four orders below
//! the servo's 5 mrad position tick and the contact penetration (0.1–0.5 mm); time and every
//! API value stay f64 (converted at the boundary, `world::convert`), so nothing accumulates
//! in f32 except rapier's own state. f32 is also rapier's fast path.
//!
//! **Articulation: each leg a reduced-coordinate multibody, attached by an impulse joint.**
//! A multibody (Featherstone) joint is exact: no drift, no compliance, whatever the mass
//! ratio (35 g tibia, 800 g body). The whole robot as one 24-DOF multibody costs a dense
//! 24×24 mass matrix per substep (rapier's implementation is dense), which limited it to ~9×
//! real time. So each leg is its own multibody (coxa link as free root, femur and tibia
//! joints exact, 8 DOF), and the coxa joint is an impulse joint between the body and that
//! root (a 4:1 mass ratio, well conditioned for the iterative solver; it holds its anchor to
//! ~0.1 mm under the standing load). All-impulse legs were measured too: with 1–2 substeps
//! the chains sagged 7 mm, and at 4 substeps they cost as much as this layout. The coxa's
//! rigid-body frame sits at its centre of mass: rapier 0.36.1 integrates a free multibody
//! root's frame origin with its CoM velocity, which with the 40 mm CoM offset slid stance
//! feet backwards ~20 mm/s while walking (`world::build::body_offset`).
//!
//! **Torque-driven joints.** The servo model's torque is applied each step as an exact
//! generalised force (the torque pair ±τ·axis on child and parent); rapier's position motor
//! is not used. The back-EMF term of the motor curve, −(τ_stall/ω₀)·ω, is integrated
//! implicitly: multibody joint damping for the femur and tibia, a force-based velocity motor
//! with zero target and that damping for the coxa. This keeps the 0.24 N·m·s/rad damping
//! stable on light links at 1 kHz. Present Load is then the torque actually applied.
//!
//! **Contacts.** Foot spheres (8 mm, the URDF's) on the ground; Coulomb friction μ = 0.8
//! [assumption], no restitution; rapier's soft contact at 60 Hz / ζ = 10 (penetration
//! 0.1–0.4 mm when standing); contact recycling off (it keeps stale contacts over 5 cm of
//! drift). Link capsules and the body box collide with the environment only: self-collisions
//! are off (collision groups, joint contacts disabled). Solver: 1 substep and 8 PGS sweeps
//! per 1 ms step (sweeps are cheap; substeps rebuild the mass matrices): with 1 sweep feet
//! creep ~0.2 mm/s on flat ground and ~5 mm/s on a 5° ramp, with 8 about 0.01–0.02 mm/s.
//! Friction is solved in the relax pass only (rapier's default): solving it in the biased pass
//! too lowers walking creep a little but makes a standing robot creep (see `world`).
//!
//! **Body height.** The paper's kinematics put the foot endpoint on the ground; the foot
//! sphere puts it one radius above, so the body stands at `Stance::body_height` +
//! `foot_radius`, minus the servos' compliance sag (~1 mm) and the contact penetration.
//!
//! **Determinism.** Single-threaded rapier, a seeded SplitMix64 for the load noise and a
//! step-count clock make a run bit-identical for a seed (tested).
//!
//! Not modelled: rotor inertia (no source gives it, and an impulse-jointed coxa cannot carry
//! a reflected inertia), gear friction and backlash, supply voltage, temperature, bus timing.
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
