//! # hexapod-core
//!
//! The platform-independent core of `hexapod`: the robot model, leg kinematics and (as they
//! land) the gait engine, terrain compensation, dynamics and the controller of Zangrandi,
//! Arrigoni and Braghin, *Control of a Hexapod Robot Considering Terrain Interaction*
//! (arXiv:2112.10206; "the paper" throughout).
//!
//! Conventions (shared by every crate of the workspace):
//! - SI units: metres, radians, seconds, N·m.
//! - Body frame: x forward, y left, z up; world z up, gravity −9.81 m/s² along z.
//! - Leg order LF, LM, LR, RF, RM, RR ([`LegId`], indices 0..5); joints per leg coxa (θ),
//!   femur (φ), tibia (ψ); 18-vectors are leg-major.
//! - Joint zero and signs as in the paper's FK (38)-(40): femur horizontal and tibia in line
//!   at zero, positive φ and ψ turn the leg down.
//!
//! The crate is `#![no_std]`. Features: `std` (default: URDF loading, std errors), `alloc`
//! (heap-backed types), `libm` (floating-point math without std). Without `std` one of
//! `libm` must be enabled.
#![no_std]
#![cfg_attr(docsrs, feature(doc_cfg))]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("hexapod-core needs floating-point math: enable the `std` or the `libm` feature");

pub mod command;
pub mod controller;
pub mod dynamics;
pub mod gait;
#[cfg(feature = "std")]
pub mod input_file;
pub mod kinematics;
pub mod leg;
pub mod locomotion;
pub mod math;
pub mod model;
pub mod platform;
pub mod servo;
pub mod terrain;
pub mod terrain_fit;
pub mod touchdown;

#[cfg(feature = "serde")]
pub use command::CommandDesc;
pub use command::{BodyPose, Command, CommandLimits, Twist};
pub use controller::{Controller, ControllerConfig, ControllerData, ControllerError, TickInput};
pub use dynamics::{DynamicsData, DynamicsError, DynamicsModel};
pub use gait::{Gait, GaitKind};
pub use kinematics::{IkError, LegFrames};
pub use leg::{Joint, JointAngles, LegId, PerLeg};
#[cfg(feature = "std")]
pub use model::UrdfLimits;
pub use model::{HexapodModel, Inertial, JointLimit, LegModel, ModelError, Stance};
pub use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, UnitQuaternion, Vector2, Vector3};
pub use platform::{Feedback, JointTargets, Platform};
pub use terrain::Terrain;
