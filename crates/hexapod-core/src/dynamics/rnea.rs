//! τ_a and τ_b of (56)-(57) by the recursive Newton-Euler algorithm over the floating body
//! and the six 3-link legs.
//!
//! (56)-(57) are the rows of the unconstrained inverse dynamics
//! [τ_a; τ_b] = M(X) Ẍ + C(X, Ẋ) Ẋ + (∂U/∂X)ᵀ of the 24 coordinates X = [X_a; X_b] (52).
//! Instead of differentiating M, the algorithm runs Featherstone's RNEA (*Rigid Body Dynamics
//! Algorithms*, 2008, §5.3) with the body as a free root: the body twist is ν = Ψ Ẋ_b (48),
//! its spatial acceleration ν̇ = Ψ Ẍ_b + Ψ̇ Ẋ_b, and gravity enters as a fictitious upward
//! acceleration of the root. The root wrench W (body frame, about the body origin) is the
//! generalised force of ν, so the one conjugate to the Euler-angle rates is τ_b = Ψᵀ W.

use super::euler::EulerMap;
use super::model::DynamicsModel;
use super::spatial::{Axis, JointTransform, Twist, Wrench};
use super::state::State;
use crate::leg::LegId;
use nalgebra::{SVector, Vector3, Vector6};

/// The parent-to-child transforms of the coxa, femur and tibia of `leg` at joint angles
/// `q` = [θ, φ, ψ]: T_bodycoxa (38), T_coxafemur (39), T_femurtibia (40).
pub(crate) fn leg_transforms(
    model: &DynamicsModel,
    leg: LegId,
    q: &Vector3<f64>,
) -> [JointTransform; 3] {
    let l = model.leg(leg);
    [
        JointTransform::new(Axis::Z, l.epsilon + q.x, l.mount),
        JointTransform::new(Axis::Y, q.y, Vector3::new(l.coxa_length, 0.0, 0.0)),
        JointTransform::new(Axis::Y, q.z, Vector3::new(l.femur_length, 0.0, 0.0)),
    ]
}

/// Twist ν = Ψ Ẋ_b and spatial acceleration (with gravity as an upward acceleration) of the
/// body, in body coordinates.
fn body_motion(model: &DynamicsModel, state: &State, euler: &EulerMap) -> (Twist, Twist) {
    let b = &state.body;
    let (pd, pdd) = (b.qd.fixed_rows::<3>(0), b.qdd.fixed_rows::<3>(0));
    let eta = b.q.fixed_rows::<3>(3).into_owned();
    let eta_d = b.qd.fixed_rows::<3>(3).into_owned();
    let eta_dd = b.qdd.fixed_rows::<3>(3);
    let rt = euler.rotation.transpose();
    let v = Twist {
        ang: euler.rate_body * eta_d,
        lin: rt * pd,
    };
    let up = Vector3::new(0.0, 0.0, model.gravity());
    // d/dt (Rᵀ ṗ) = Rᵀ p̈ − ω × Rᵀ ṗ: the spatial (not classical) acceleration of the origin.
    let a = Twist {
        ang: euler.rate_body * eta_dd + EulerMap::rate_body_dot_times(&eta, &eta_d),
        lin: rt * (pdd + up) - v.ang.cross(&v.lin),
    };
    (v, a)
}

/// Runs the recursion: returns τ_a (18, N·m, leg-major) and the wrench W the body needs
/// (body coordinates, about the body origin), from which τ_b = Ψᵀ W (eq 57).
pub(crate) fn inverse_dynamics(
    model: &DynamicsModel,
    state: &State,
    euler: &EulerMap,
) -> (SVector<f64, 18>, Wrench) {
    let (v0, a0) = body_motion(model, state, euler);
    let mut body = model.body_inertia().wrench(&v0, &a0);
    let mut tau = SVector::<f64, 18>::zeros();
    for leg in LegId::ALL {
        let i = 3 * leg.index();
        let q = state.joints.q.fixed_rows::<3>(i).into_owned();
        let qd = state.joints.qd.fixed_rows::<3>(i);
        let qdd = state.joints.qdd.fixed_rows::<3>(i);
        let joints = leg_transforms(model, leg, &q);
        let links = model.link_inertias(leg);
        let (mut v, mut a) = (v0, a0);
        let mut f = [Wrench::default(); 3];
        // Outward pass: link twists, accelerations and Newton-Euler wrenches.
        for k in 0..3 {
            let t = &joints[k];
            let s = t.axis();
            let (vp, ap) = (t.motion_to_child(&v), t.motion_to_child(&a));
            v = Twist {
                ang: vp.ang + s * qd[k],
                lin: vp.lin,
            };
            a = Twist {
                ang: ap.ang + s * qdd[k] + v.ang.cross(&s) * qd[k],
                lin: ap.lin + v.lin.cross(&s) * qd[k],
            };
            f[k] = links[k].wrench(&v, &a);
        }
        // Inward pass: joint torques τ = sᵀ f and the wrench each link passes to its parent.
        for k in (0..3).rev() {
            tau[i + k] = joints[k].axis().dot(&f[k].ang);
            let up = joints[k].force_to_parent(&f[k]);
            let parent = if k > 0 { &mut f[k - 1] } else { &mut body };
            parent.ang += up.ang;
            parent.lin += up.lin;
        }
    }
    (tau, body)
}

/// τ_b = Ψᵀ [W_lin; W_ang] (57): the body wrench as generalised forces of
/// X_b = [x, y, z, rot_x, rot_y, rot_z] (N along world x, y, z; N·m conjugate to the Euler
/// rates).
pub(crate) fn body_generalized_force(euler: &EulerMap, w: &Wrench) -> Vector6<f64> {
    let lin = euler.rotation * w.lin;
    let ang = euler.rate_body.transpose() * w.ang;
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}
