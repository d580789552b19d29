//! The Dynamixel AX-12A (ROBOTIS e-Manual, AX-12A,
//! <https://emanual.robotis.com/docs/en/dxl/ax/ax-12a/>): its control table, declared once
//! with each register's address, size, access, range and unit ([`register`]), the
//! conversions between raw values and SI ([`units`]), the Baud Rate table ([`baud`]), the
//! motor's datasheet constants and the servo's torque law ([`compliance`]).
//!
//! Sign convention (a project choice): counter-clockwise (CCW, increasing position ticks) is
//! positive for position, speed and load; bit 10 of Present Speed and Present Load set means
//! clockwise (CW), i.e. negative.

pub mod baud;
pub mod compliance;
pub mod register;
pub mod stiffness;
pub mod units;

pub use baud::{STANDARD_BAUDS, baud_of_register, register_of_baud};
pub use compliance::{ComplianceSide, ServoLaw, compliance_duty};
pub use register::*;
pub use stiffness::*;
pub use units::*;

use core::f64::consts::PI;

/// Stall torque at 12 V (N·m, AX-12A e-Manual); Present Load 1023 is taken to mean this.
pub const STALL_TORQUE: f64 = 1.5;
/// No-load speed at 12 V: 59 rpm = 6.178 rad/s (AX-12A e-Manual).
pub const NO_LOAD_SPEED: f64 = 59.0 * 2.0 * PI / 60.0;
/// The AX-12A's model number (address 0).
pub const AX12A_MODEL_NUMBER: u16 = 12;

#[cfg(test)]
mod tests;
