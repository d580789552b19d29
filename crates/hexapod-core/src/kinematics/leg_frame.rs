//! The body-to-leg transform T_bl of eq (2).
//!
//! The paper's leg frame sits at the coxa mount with x along body x, and y and z flipped
//! (z points down). The paper has z_j = 0; here the mount height z_j of the model is kept.

use crate::model::LegModel;
use nalgebra::Vector3;

/// Body-frame point `p` (m) in the leg frame of `leg`: the inverse of T_bl, eq (2).
#[inline]
pub fn body_to_leg(leg: &LegModel, p: &Vector3<f64>) -> Vector3<f64> {
    let d = p - leg.mount;
    Vector3::new(d.x, -d.y, -d.z)
}

/// Leg-frame point `p` (m) in the body frame: T_bl · p, eq (2).
#[inline]
pub fn leg_to_body(leg: &LegModel, p: &Vector3<f64>) -> Vector3<f64> {
    leg.mount + Vector3::new(p.x, -p.y, -p.z)
}
