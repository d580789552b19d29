//! # hexapod-dxl
//!
//! Dynamixel AX-12A support for hexapod: the Protocol 1.0 codec, the AX-12A control table,
//! the serial bus, a servo emulator and calibration (see `shared/reference/dynamixel-ax12a.md`).
//!
//! This crate is the landing place of the hardware path; today it only re-exports the model.

pub use hexapod_core::HexapodModel;
