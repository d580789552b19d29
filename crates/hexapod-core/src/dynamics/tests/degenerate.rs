//! Degenerate inputs get errors that name what is wrong, or documented results.

use super::*;
use crate::dynamics::{DynamicsError, PIVOT_TOLERANCE, reference};
use crate::kinematics::leg_ik_unchecked;
use crate::leg::{JointAngles, LegId};
use nalgebra::Vector3;

#[test]
fn non_finite_inputs_are_named() {
    let model = robot();
    let dm = DynamicsModel::new(&model);
    let mut data = DynamicsData::new(&dm);
    let good = neutral_at_rest(&model, Vector6::zeros());
    data.update(&dm, &good).expect("finite");
    let before = data;
    let mut bad = good;
    bad.joints.qd[7] = f64::NAN;
    match data.update(&dm, &bad) {
        Err(DynamicsError::NonFinite {
            field,
            index,
            value,
        }) => {
            assert_eq!((field, index), ("joints.qd", 7));
            assert!(value.is_nan());
        }
        other => panic!("{other:?}"),
    }
    let mut bad = good;
    bad.body.q[4] = f64::INFINITY;
    assert_eq!(
        data.update(&dm, &bad),
        Err(DynamicsError::NonFinite {
            field: "body.q",
            index: 4,
            value: f64::INFINITY
        })
    );
    let mut huge = good;
    huge.joints.qd[0] = 1e200;
    assert_eq!(
        data.update(&dm, &huge),
        Err(DynamicsError::Overflow { field: "tau_a" })
    );
    assert_eq!(data, before, "a failed update keeps the previous results");
}

#[test]
fn fewer_than_three_stance_legs_is_an_error() {
    let model = robot();
    let data = evaluate(&model, &neutral_at_rest(&model, Vector6::zeros()));
    for (s, count) in [([1, 0, 0, 0, 0, 0], 1), ([0, 0, 1, 1, 0, 0], 2)] {
        assert_eq!(
            data.torques(&stance(s)),
            Err(DynamicsError::TooFewStanceLegs { count })
        );
    }
}

/// Three stance feet on one line cannot resist a moment about it: A_c loses rank.
#[test]
fn collinear_stance_feet_are_degenerate() {
    let model = robot();
    let mut q = model.neutral_joints();
    for (leg, x) in [(LegId::LF, 0.15), (LegId::LM, 0.0), (LegId::LR, -0.15)] {
        q[leg] = leg_ik_unchecked(model.leg(leg), &Vector3::new(x, 0.2, -0.1)).expect("reachable");
    }
    let data = evaluate(&model, &State::at_rest(Vector6::zeros(), &q));
    match data.torques(&stance([1, 1, 1, 0, 0, 0])) {
        Err(DynamicsError::DegenerateSupport { pivot, tolerance }) => {
            assert!(pivot < 1e-12 && tolerance == PIVOT_TOLERANCE);
        }
        other => panic!("{other:?}"),
    }
    // One more foot off the line restores full rank.
    assert!(data.torques(&stance([1, 1, 1, 0, 1, 0])).is_ok());
}

/// At gimbal lock (rot_y = π/2) the literal (53) is undefined, the structured solution still
/// returns the weight-carrying contact forces.
#[test]
fn gimbal_lock_keeps_the_physical_solution() {
    let model = robot();
    let body = Vector6::new(0.0, 0.0, 0.3, 0.2, core::f64::consts::FRAC_PI_2, 0.4);
    let state = neutral_at_rest(&model, body);
    let data = evaluate(&model, &state);
    let ip = stance([1; 6]);
    let out = data.torques(&ip).expect("structured solution");
    let total: Vector3<f64> = out.contact_forces.0.iter().sum();
    let weight = model.total_mass() * crate::dynamics::STANDARD_GRAVITY;
    assert!((total - Vector3::new(0.0, 0.0, weight)).norm() < 1e-12 * weight);
    assert!(matches!(
        reference::dense_torques(&model, &state, &ip, data.tau_a(), data.tau_b()),
        Err(DynamicsError::GimbalLock { .. })
    ));
}

/// A straight stance leg (B_{c,l} singular) still gets finite torques from (53), which agree
/// with the literal formula.
#[test]
fn singular_stance_leg_is_well_defined() {
    let model = robot();
    let mut q = model.neutral_joints();
    q[LegId::LM] = JointAngles::new(0.0, 0.6, 0.0);
    let state = State::at_rest(Vector6::zeros(), &q);
    let data = evaluate(&model, &state);
    let ip = stance([1, 1, 1, 1, 1, 1]);
    let tau = data.torques(&ip).expect("finite").tau;
    let dense = reference::dense_torques(&model, &state, &ip, data.tau_a(), data.tau_b())
        .expect("full rank");
    assert!(max_abs(&(tau - dense)) < 1e-12);
}
