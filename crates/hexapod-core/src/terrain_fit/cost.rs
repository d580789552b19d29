//! The shoulder-point cost of §II-B, eq (24).

use super::pose::{TrFrame, Trig, shoulder_world};
use crate::terrain::Terrain;
use nalgebra::Vector3;

/// ε_j of eq (24): how far shoulder j is from its target clearance,
/// ε_j = z_j,ter − h(x_j,ter, y_j,ter) − (SP_z + z_j) (m).
///
/// The target is the shoulder's height above the ground in the neutral horizontal pose on
/// flat ground, SP_z + z_j, so that Q_ter is the identity on flat ground (paper §II-A). The
/// paper's shoulders lie in the body xy plane (z_j = 0, as on the PhantomX), where this is
/// exactly its SP_z. Expanded with eq (25) and T_tr's height SP_z this is the paper's
/// a − x_j·b + z_j·c·d + y_j·d·e − h − z_j.
#[inline]
pub(crate) fn residual<T: Terrain + ?Sized>(
    terrain: &T,
    frame: &TrFrame,
    t: &Trig,
    p: &Vector3<f64>,
) -> f64 {
    let w = shoulder_world(frame, t, p);
    w.z - terrain.height(w.x, w.y) - (frame.height + p.z)
}

/// The cost f = Σ ε_j² of eq (24) (m²) over the shoulder points `shoulders` (body frame).
#[inline]
pub(crate) fn cost<T: Terrain + ?Sized>(
    terrain: &T,
    frame: &TrFrame,
    t: &Trig,
    shoulders: &[Vector3<f64>; 6],
) -> f64 {
    shoulders
        .iter()
        .map(|p| {
            let e = residual(terrain, frame, t, p);
            e * e
        })
        .sum()
}
