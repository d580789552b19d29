//! A `no_std` consumer of `hexapod-core` that defines its own panic handler.
//!
//! Building it fails with a duplicate `panic_impl` lang item if anything in
//! the dependency graph links `std`; it also exercises the kinematics so the
//! `libm` math paths are compiled and linked.
#![no_std]

use core::panic::PanicInfo;
use hexapod_core::{HexapodModel, LegId};

/// Foot position of the left-front leg at the neutral pose, in metres (body frame).
pub fn neutral_lf_foot() -> [f64; 3] {
    let model = HexapodModel::phantomx();
    let q = model.neutral_joints();
    let p = model.leg_fk(LegId::LF, &q[LegId::LF]);
    [p.x, p.y, p.z]
}

/// Solves the left-front leg's inverse kinematics; `None` if unreachable.
pub fn lf_ik(x: f64, y: f64, z: f64) -> Option<[f64; 3]> {
    let model = HexapodModel::phantomx();
    model
        .leg_ik(LegId::LF, &hexapod_core::Vector3::new(x, y, z))
        .ok()
        .map(|q| [q.theta, q.phi, q.psi])
}

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    loop {}
}
