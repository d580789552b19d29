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
//! - [`ground`]: flat ground, exact convex pieces for ramps, staircases and blocks
//!   ([`ground::solids`]), heightfields sampled from any `hexapod_core::Terrain`, and box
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
//! drift); contact points generated within 2 mm ([`config::ContactParams::prediction_distance`],
//! more than a foot moves in one step). The body box collides with the ground and obstacles;
//! the link capsules with obstacles and any non-flat ground, not with flat ground, which
//! they can only reach after the body has (a fall) or with the tibia within 5° of
//! horizontal (`geometry.links_touch_flat_ground` turns them on). Self-collisions are off
//! (collision groups, joint contacts disabled). No CCD: nothing moves more than 1.3 mm per
//! step. Solver: 1 substep and 4 PGS sweeps per 1 ms step (sweeps are cheap; substeps
//! rebuild the mass matrices). Standing creep with 1, 3, 4, 8 sweeps: ~0.2, 0.10, 0.045,
//! 0.019 mm/s (coxa anchor error 34, 15, 2.5 µm for 3, 4, 8); walking metrics are the same
//! to 0.1 % from 4 to 8 sweeps; 4 instead of 8 saves 9 % of a step, 2 would save 14 % but
//! let a standing robot creep past the 0.1 mm/s bound. Friction is solved in the relax pass
//! only (rapier's default): solving it in the biased pass too lowers walking creep a little
//! but makes a standing robot creep (see `world`).
//! The walking "creep" of stance feet (3–4.5 mm/s, measured on the foot-sphere centre, the
//! flat-walk test's measure) is rolling, not sliding: the sphere rolls r·Δθ as the tibia
//! pitches through the stance. Integrating the contact material point's velocity
//! ([`world::truth::FootState::slip_velocity`]) over each loaded contact of the flat walk
//! gives 0.10 mm/s of true slip against 4.5 mm/s of centre travel.
//!
//! **Ground.** [`Ground::for_terrain`] builds the collider the terrain calls for: flat ground
//! is a half-space; an ascending ramp the union of two half-spaces; a staircase a half-space
//! and one box per level; blocks on a plane a half-space and boxes ([`ground::solids`]).
//! These are exact (sharp risers and creases). Other terrains (the sinusoid, heightmaps,
//! descending ramps, pits) are heightfields, whose triangles deviate from a terrain of
//! curvature κ by at most κ·(dx² + dy²)/8 ([`HeightGrid::interpolation_bound`]): the
//! sine scenario's 2 cm cells give 0.15 mm.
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
//!
//! ## Speed
//! Measured on the 2-core x86_64 development machine, shared with other builds (load 3–5),
//! with perf, callgrind instruction counts (load-independent) and the root crate's
//! `sim_step` criterion bench. Where the time goes, walking on flat ground: 95 % in rapier's
//! step, ~2 % in this crate's per-step code (servo model 0.4 %, joint-state read 0.5 %,
//! drives), ~2 % the MCAP recorder (plus its compression thread), under 1 % the controller,
//! terrain fit, metrics and run loop. Inside rapier: the legs' multibody mass matrices,
//! their LU factorisation and Jacobians (~45 %), the six coxa impulse joints, which are
//! generic constraints against the multibody roots (~30 %, mostly PGS sweeps), collision
//! detection (~5 %). On terrain, contacts dominated: with rapier's 20 mm default prediction
//! distance a foot on the 1 cm sine grid met ~80 triangles (450 manifolds, 160 contact
//! constraints per step, each with a Jacobian solve against its leg's multibody), on the
//! 5 mm stairs grid ~280.
//!
//! The settings chosen for speed (each with the tests and scenario metrics unchanged): a 2 mm
//! prediction distance, exact convex ground for ramps, steps and blocks, 2 cm sine cells, 4
//! PGS sweeps, link capsules off flat ground, no CCD, one joint-state read per step, joint
//! limits given a solver row only within 0.05 rad of them (an inactive limit row applies
//! nothing), and (the `fast` profile) a build with fat LTO; the physics rate stays at the AX-12A's 1 kHz
//! and at 1 substep (500 Hz halves the cost but changes foot slip by +60 % and height
//! errors by +20 %). Rapier itself is vendored (`vendor/rapier3d/README.md`): its multibody
//! mass matrix summed on the non-zero blocks and columns only (bit-identical, −7.6 %
//! instructions), the step's repeated forward kinematics skipped (bit-identical, −5 %), and each
//! leg's mass matrix and factorisation reused for [`SimConfig::mass_matrix_refresh`] = 8
//! steps, with its explicit inverse for the constraint rows (−35 %; every scenario's metrics
//! stay within the spread that floating-point rounding alone gives them). Flat walk at ~26×
//! real time on one core (release profile). The measurements behind each choice, and the
//! alternatives measured and not kept, are in `docs/simulator-speed.md`.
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
