//! Algorithm 1, line 1, for both controllers: the dynamic model's state estimated from the
//! feedback and the model torques (53) for the stance set the controller believes in.

use super::ControllerData;
use crate::dynamics::{DynamicsModel, State};
use crate::leg::{LegId, PerLeg};
use crate::math;
use crate::model::HexapodModel;
use crate::platform::Feedback;
use nalgebra::{Isometry3, Point3, Vector6};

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
/// (`model_torques` becomes `None`). Also the compliant model's inputs: each leg of ip is
/// pinned where its goal put the foot as it entered ip, and deflected by how its goal moved
/// since.
/// Returns ip.
pub(super) fn estimate(
    model: &HexapodModel,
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
    data.stance = ip;
    if !feedback.valid.iter().all(|&v| v) {
        data.model_torques = None;
        data.pins = PerLeg::default();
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
    for leg in LegId::ALL {
        data.pins[leg] = match (ip[leg], data.pins[leg]) {
            (false, _) => None,
            (true, Some(p)) => Some(p),
            (true, None) => {
                // Where the leg's goal put the foot as it entered stance (a point: Isometry3
                // * Vector3 would only rotate it). The measured foot lags its goal while it
                // lands; the ground stops it near the goal.
                let foot = model.leg_fk(leg, &data.joints[leg]);
                Some((data.chain.t_gb() * Point3::from(foot)).coords)
            }
        };
    }
    data.compliance = data.dynamics.pinned_compliance(
        dynamics,
        data.compliance.stiffness,
        Some(&data.joints),
        &data.pins,
    );
    ip
}
