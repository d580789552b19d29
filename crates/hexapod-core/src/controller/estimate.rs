//! Algorithm 1, line 1, for both controllers: the dynamic model's state estimated from the
//! feedback and the model torques (53) for the stance set the controller believes in.

use super::ControllerData;
use crate::dynamics::{DynamicsModel, State};
use crate::leg::PerLeg;
use crate::math;
use crate::platform::Feedback;
use nalgebra::{Isometry3, Vector6};

/// X_b = [x, y, z, rot_x, rot_y, rot_z] of a body pose T_gb (m, rad), with
/// R = Rz(rot_z)·Ry(rot_y)·Rx(rot_x) as in (8).
pub(super) fn body_coordinates(t: &Isometry3<f64>) -> Vector6<f64> {
    let (rx, ry, rz) = t.rotation.euler_angles();
    let p = t.translation.vector;
    Vector6::new(p.x, p.y, p.z, rx, ry, rz)
}

/// τ_a, τ_b of (56)-(57) at the estimated state (X_a from the measured joints, X_b from the
/// controller's body pose T_gb and its finite-difference rate) and the model torques (53)
/// for the stance set ip of (49)-(50) (stance legs, and legs `held` on the ground by the
/// closed loop), stored in `data`. With any joint reading invalid the estimate is skipped
/// (`model_torques` becomes `None`). Returns ip.
pub(super) fn estimate(
    dynamics: &DynamicsModel,
    data: &mut ControllerData,
    feedback: &Feedback,
    held: &PerLeg<bool>,
    dt: f64,
) -> PerLeg<bool> {
    let ip = PerLeg::from_fn(|leg| !data.gait.leg(leg).is_swing() || held[leg]);
    let body = body_coordinates(data.chain.t_gb());
    let mut rate = (body - data.body_prev) / dt;
    for k in 3..6 {
        rate[k] = math::wrap_angle(body[k] - data.body_prev[k]) / dt;
    }
    data.body_prev = body;
    if !feedback.valid.iter().all(|&v| v) {
        data.model_torques = None;
        return ip;
    }
    let mut state = State::default();
    state.body.q = body;
    state.body.qd = rate;
    state.joints.q = feedback.position.into();
    state.joints.qd = feedback.velocity.into();
    data.model_torques = match data.dynamics.update(dynamics, &state) {
        Ok(()) => data.dynamics.torques(&ip).ok(),
        Err(_) => None,
    };
    ip
}
