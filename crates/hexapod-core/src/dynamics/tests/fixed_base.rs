//! With no stance legs, each leg's torques are those of a textbook fixed-base recursive
//! Newton-Euler of that leg on the moving body.

use super::*;
use crate::dynamics::{EulerMap, STANDARD_GRAVITY};
use crate::kinematics::leg_frames;
use crate::leg::LegId;
use nalgebra::{Matrix3, Vector3};

/// The base motion a leg sees: world position, rotation, angular velocity and acceleration,
/// and the classical acceleration of the body origin.
struct Base {
    p: Vector3<f64>,
    r: Matrix3<f64>,
    w: Vector3<f64>,
    w_dot: Vector3<f64>,
    a: Vector3<f64>,
}

/// ω = E_w η̇ and ω̇ = E_w η̈ + Ė_w η̇, Ė_w by central differences.
fn base(state: &State) -> Base {
    let b = &state.body;
    let eta = b.q.fixed_rows::<3>(3).into_owned();
    let (ed, edd) = (
        b.qd.fixed_rows::<3>(3).into_owned(),
        b.qdd.fixed_rows::<3>(3),
    );
    let e = EulerMap::new(&eta);
    let h = 1e-6;
    let e_dot = (EulerMap::new(&(eta + ed * h)).rate_world
        - EulerMap::new(&(eta - ed * h)).rate_world)
        / (2.0 * h);
    Base {
        p: b.q.fixed_rows::<3>(0).into_owned(),
        r: e.rotation,
        w: e.rate_world * ed,
        w_dot: e.rate_world * edd + e_dot * ed,
        a: b.qdd.fixed_rows::<3>(0).into_owned(),
    }
}

/// Luh, Walker and Paul's recursive Newton-Euler (Craig, *Introduction to Robotics*, §6.5)
/// for one leg in world coordinates, with centre-of-mass accelerations and moments about
/// each joint origin.
fn textbook_leg_torques(model: &HexapodModel, state: &State, leg: LegId) -> Vector3<f64> {
    let b = base(state);
    let q = state.leg_angles(leg);
    let (qd, qdd) = (
        state.joints.qd.fixed_rows::<3>(3 * leg.index()),
        state.joints.qdd.fixed_rows::<3>(3 * leg.index()),
    );
    let f = leg_frames(model.leg(leg), &q);
    let poses = [f.coxa, f.femur, f.tibia];
    let local_axes = [Vector3::z(), Vector3::y(), Vector3::y()];
    let g = Vector3::new(0.0, 0.0, -STANDARD_GRAVITY);
    let links = &model.leg(leg).links;

    let mut origin = [Vector3::zeros(); 3];
    let mut axis = [Vector3::zeros(); 3];
    let mut com = [Vector3::zeros(); 3];
    let mut force = [Vector3::zeros(); 3];
    let mut torque = [Vector3::zeros(); 3];
    // Outward: ω, ω̇ and the acceleration of each joint origin.
    let (mut w, mut w_dot, mut a_o, mut o_prev) = (b.w, b.w_dot, b.a, b.p);
    for j in 0..3 {
        origin[j] = b.p + b.r * poses[j].translation.vector;
        axis[j] = b.r * (poses[j].rotation * local_axes[j]);
        let d = origin[j] - o_prev;
        a_o += w_dot.cross(&d) + w.cross(&w.cross(&d));
        w_dot += axis[j] * qdd[j] + w.cross(&(axis[j] * qd[j]));
        w += axis[j] * qd[j];
        o_prev = origin[j];
        com[j] = b.p + b.r * poses[j].transform_point(&links[j].com.into()).coords;
        let c = com[j] - origin[j];
        let a_c = a_o + w_dot.cross(&c) + w.cross(&w.cross(&c));
        let rot = b.r * poses[j].rotation.to_rotation_matrix().matrix();
        let inertia = rot * links[j].inertia * rot.transpose();
        force[j] = links[j].mass * (a_c - g);
        torque[j] = inertia * w_dot + w.cross(&(inertia * w));
    }
    // Inward: force f_j and moment n_j about o_j that link j-1 exerts on link j.
    let mut out = Vector3::zeros();
    let (mut f_next, mut n_next) = (Vector3::zeros(), Vector3::zeros());
    for j in (0..3).rev() {
        let o_next = if j < 2 { origin[j + 1] } else { origin[j] };
        let f_j = force[j] + f_next;
        let n_j = torque[j]
            + (com[j] - origin[j]).cross(&force[j])
            + n_next
            + (o_next - origin[j]).cross(&f_next);
        out[j] = axis[j].dot(&n_j);
        f_next = f_j;
        n_next = n_j;
    }
    out
}

/// Free flight (ip = 0): τ = τ_a, and each leg's block equals the textbook fixed-base RNEA
/// driven by the body's motion, both for a moving and a resting body.
#[test]
fn free_flight_torques_equal_a_textbook_rnea_per_leg() {
    let model = robot();
    let mut rng = Rng::new(38);
    for case in 0..6 {
        let mut state = random_state(&model, &mut rng);
        if case % 2 == 1 {
            state.body.qd = Vector6::zeros();
            state.body.qdd = Vector6::zeros();
        }
        let data = evaluate(&model, &state);
        let out = data.torques(&stance([0; 6])).expect("free flight");
        assert_eq!(out.tau, *data.tau_a());
        for leg in LegId::ALL {
            let book = textbook_leg_torques(&model, &state, leg);
            let ours = out.tau.fixed_rows::<3>(3 * leg.index()).into_owned();
            assert!(
                (ours - book).amax() < 1e-12,
                "case {case} {leg}: {ours} vs textbook {book}"
            );
        }
    }
}
