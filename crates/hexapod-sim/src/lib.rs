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
//! **Articulation: the whole robot one reduced-coordinate multibody.** A multibody
//! (Featherstone) joint is exact: no drift, no compliance, whatever the mass ratio (35 g
//! tibia, 800 g body). The body is the free root (6 DOF) and the 18 servo joints are
//! revolute multibody joints, 24 DOF in all; a foot's position is body · FK(q) to f32
//! rounding (0.1 µm, tested). Rapier's multibody algebra is dense, so the vendored rapier
//! restricts each link's share of it to the link's Jacobian support (the root's 6 dofs and
//! its own leg's, bit-identical), and the simulator reuses the 24×24 mass matrix and its
//! factorisation for [`SimConfig::mass_matrix_refresh`] steps. The layouts measured before:
//! each leg its own 8-DOF multibody hung on an impulse coxa joint (solved iteratively, with
//! a force-based velocity motor for the coxa's damping), 1.3× the CPU and with 17–29 % more
//! stance-foot slip on every scenario (`docs/simulator-speed.md`); all-impulse legs, which
//! sagged 7 mm with 1–2 substeps and at 4 cost as much. The body's rigid-body frame sits at
//! its centre of mass: rapier 0.36.1 integrates a free multibody root's frame origin with its
//! CoM velocity (`world::build::root_offset`).
//!
//! **Torque-driven joints.** The servo model's torque is applied each step as an exact
//! generalised force (the torque pair ±τ·axis on child and parent); rapier's position motor
//! is not used. The back-EMF term of the motor curve, −(τ_stall/ω₀)·ω, is integrated
//! implicitly, as multibody joint damping (on the mass matrix's diagonal). This keeps the
//! 0.24 N·m·s/rad damping stable on light links at 1 kHz. Present Load is then the torque actually applied.
//!
//! **Contacts.** Foot spheres (8 mm, the URDF's) on the ground; Coulomb friction μ = 0.8
//! \[assumption\], no restitution; rapier's soft contact at 60 Hz / ζ = 10 (penetration
//! 0.1–0.4 mm when standing); contact recycling off (it keeps stale contacts over 5 cm of
//! drift); contact points generated within 2 mm ([`config::ContactParams::prediction_distance`],
//! more than a foot moves in one step). The body box collides with the ground and obstacles;
//! the link capsules with obstacles and any non-flat ground, not with flat ground, which
//! they can only reach after the body has (a fall) or with the tibia within 5° of
//! horizontal (`geometry.links_touch_flat_ground` turns them on). Self-collisions are off
//! (collision groups, joint contacts disabled). No CCD: nothing moves more than 1.3 mm per
//! step. Solver: 1 substep and 4 PGS sweeps per 1 ms step (sweeps are cheap; substeps
//! rebuild the mass matrices). With every joint exact, only contacts and joint limits are
//! left to the sweeps: standing creep is 0.03–0.07 mm/s with 1 to 8 of them (the worst foot
//! over the second second); 4 are kept from the impulse-coxa layout, where they held the
//! coxa anchor to 15 µm and the creep under 0.1 mm/s. Friction is solved in the relax pass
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
//! Not modelled: rotor inertia (no source gives it; rapier's multibody armature could carry
//! it as a reflected inertia), gear friction and backlash, supply voltage, temperature, bus timing.
//!
//! ## Speed
//! Measured on the 2-core x86_64 development machine with callgrind instruction counts
//! (load-independent), user CPU on one core (`taskset`) and the root crate's `sim_step`
//! criterion bench. Where the time goes, walking on flat ground (2.67 G instructions for the
//! 10 s run): 86 % in rapier's step, ~2 % in this crate's per-step code (servo model 1 %,
//! drives, joint-state read), ~5 % the MCAP recorder (plus its compression thread), under
//! 1 % the controller, terrain fit, metrics and run loop. Inside rapier: the mass matrix
//! and its factorisation, rebuilt every 8 steps (~22 %), forward kinematics with the body
//! Jacobians (~13 %), the free accelerations (~10 %), the contact constraints' Jacobians and
//! `M⁻¹·J` (~9 %) and their PGS sweeps (~4 %), collision detection (~5 %). On terrain,
//! contacts dominated: with rapier's 20 mm default prediction distance a foot on the 1 cm
//! sine grid met ~80 triangles (450 manifolds, 160 contact constraints per step, each with
//! a Jacobian solve against the multibody), on the 5 mm stairs grid ~280.
//!
//! The settings chosen for speed (each with the tests and scenario metrics unchanged): a 2 mm
//! prediction distance, exact convex ground for ramps, steps and blocks, 2 cm sine cells, 4
//! PGS sweeps, link capsules off flat ground, no CCD, one joint-state read per step, joint
//! limits given a solver row only within 0.05 rad of them (an inactive limit row applies
//! nothing), and (the `fast` profile) a build with fat LTO; the physics rate stays at the
//! AX-12A's 1 kHz and at 1 substep (500 Hz halves the cost but changes foot slip by +60 % and
//! height errors by +20 %). Rapier itself is vendored (`vendor/rapier3d/README.md`): each
//! link's share of the multibody algebra restricted to its Jacobian support (bit-identical),
//! the step's repeated forward kinematics skipped (bit-identical), and the mass matrix and
//! its factorisation reused for [`SimConfig::mass_matrix_refresh`] = 8 steps, with its
//! explicit inverse for the constraint rows (every scenario's metrics stay within the spread
//! that floating-point rounding alone gives them). Flat walk at 36–40× real time on one
//! core (release profile, user CPU, best of interleaved runs; the machine's speed drifts by up
//! to 2× from hour to hour, down to ~20× in its slow phases). The measurements behind each choice, and the alternatives measured and
//! not kept, are in `docs/simulator-speed.md`.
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
