//! The AX-12A control table and every unit conversion between servo raw values and SI: the
//! one definition in [`hexapod_core::servo::ax12`], shared with the simulator's servo model.

pub use hexapod_core::servo::ax12::*;
