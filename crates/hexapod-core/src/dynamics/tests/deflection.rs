//! The servo-deflection model (`dynamics/deflection.rs`): the AX-12A law hand-solved on one
//! joint, the stance forces it shows reproduce its torques, the touchdown hypothesis gives the
//! touched leg what the other legs leave of the body wrench, the least-squares foot force,
//! and the errors.

use super::statics::STANCES;
use super::*;
use crate::dynamics::{
    Compliance, DynamicsError, EulerMap, StanceForces, closest_foot_force, foot_wrench,
};
use crate::leg::{JointAngles, LegId};
use crate::servo::ax12::{NO_LOAD_SPEED, RAD_PER_TICK, ticks_to_rad};
use nalgebra::{Matrix3, Vector3};

/// Goals within ±30 ticks of the state's joint angles.
fn goals_near(state: &State, rng: &mut Rng) -> PerLeg<JointAngles> {
    let q = state.joints.q + rng.vector::<18>(30.0 * RAD_PER_TICK);
    PerLeg::from_fn(|leg| {
        let i = 3 * leg.index();
        JointAngles::new(q[i], q[i + 1], q[i + 2])
    })
}

fn with_goals(goals: PerLeg<JointAngles>) -> Compliance {
    Compliance {
        commanded: Some(goals),
        ..Compliance::default()
    }
}

fn rotation(state: &State) -> Matrix3<f64> {
    EulerMap::new(&state.body.q.fixed_rows::<3>(3).into_owned()).rotation
}

/// Hand-solved on the right-middle tibia (joint 14): measured on tick 600, goal on tick 611
/// (10 ticks beyond the 1-tick margin), moving at 0.5 rad/s: τ = 1.5 (32/1023 + 10/32) −
/// (1.5/ω₀) 0.5. Every other joint sits on its goal at rest: no torque.
#[test]
fn one_joint_by_hand() {
    let model = robot();
    let mut state = neutral_at_rest(&model, Vector6::new(0.0, 0.0, 0.12, 0.0, 0.0, 0.0));
    for k in 0..18 {
        // On the tick grid, as a servo reads it.
        state.joints.q[k] = ticks_to_rad((512.0 + state.joints.q[k] / RAD_PER_TICK).round() as u16);
    }
    state.joints.q[14] = ticks_to_rad(600);
    state.joints.qd[14] = 0.5;
    let data = evaluate(&model, &state);
    let mut goals = PerLeg::from_fn(|leg| {
        let i = 3 * leg.index();
        JointAngles::new(
            state.joints.q[i],
            state.joints.q[i + 1],
            state.joints.q[i + 2],
        )
    });
    goals[LegId::RM].psi = ticks_to_rad(611);
    let out = data
        .stance_torques(
            &stance([0; 6]),
            StanceForces::Deflection,
            &with_goals(goals),
        )
        .expect("goals given");
    let expected = 1.5 * (32.0 / 1023.0 + 10.0 / 32.0) - 1.5 / NO_LOAD_SPEED * 0.5;
    assert!((out.tau[14] - expected).abs() < 1e-12, "{}", out.tau[14]);
    for k in (0..18).filter(|&k| k != 14) {
        assert_eq!(out.tau[k], 0.0, "joint {k}");
    }
}

/// The forces the stance legs show give back their torques, τ_a,l − J_lᵀ f_l = τ_l, and
/// legs out of stance show none, on random states and goals.
#[test]
fn shown_forces_reproduce_the_servo_torques() {
    let model = robot();
    let mut rng = Rng::new(11);
    for case in 0..6 {
        let state = random_state(&model, &mut rng);
        let data = evaluate(&model, &state);
        let compliance = with_goals(goals_near(&state, &mut rng));
        let r = rotation(&state);
        for s in STANCES {
            let ip = stance(s);
            let Ok(out) = data.deflection_torques(&ip, &compliance) else {
                continue; // a random leg may be singular
            };
            for leg in LegId::ALL {
                let i = 3 * leg.index();
                if !ip[leg] {
                    assert_eq!(out.contact_forces[leg], Vector3::zeros());
                    continue;
                }
                let f = r.transpose() * out.contact_forces[leg];
                let tau = data.tau_a().fixed_rows::<3>(i) - data.jacobians()[leg].transpose() * f;
                let err = (tau - out.tau.fixed_rows::<3>(i)).norm();
                assert!(err < 1e-9, "case {case} {s:?} {leg}: {err}");
            }
        }
    }
}

/// Algorithm 1's hypothesis: the touched leg's force is the least-squares force of the body
/// wrench minus what every other leg shows (their forces from `deflection_torques`), and its
/// torques are τ_a − Jᵀ f; the other legs keep their servo torques.
#[test]
fn touchdown_leg_carries_what_the_others_leave() {
    let model = robot();
    let mut rng = Rng::new(5);
    let mut checked = 0;
    for _ in 0..6 {
        let state = random_state(&model, &mut rng);
        let data = evaluate(&model, &state);
        let compliance = with_goals(goals_near(&state, &mut rng));
        let r = rotation(&state);
        let ip = stance([1, 0, 1, 0, 1, 0]);
        let (Ok(shown), Ok(hyp)) = (
            data.deflection_torques(&ip, &compliance),
            data.deflection_touchdown(&ip, LegId::RF, &compliance),
        ) else {
            continue;
        };
        let mut residual = *data.body_wrench();
        // The legs in the air show their forces too (all legs in stance for `deflection_torques`).
        let Ok(all) = data.deflection_torques(&stance([1; 6]), &compliance) else {
            continue;
        };
        for leg in [LegId::LF, LegId::LM, LegId::LR, LegId::RM, LegId::RR] {
            let f = r.transpose() * all.contact_forces[leg];
            residual -= foot_wrench(&data.feet()[leg], &f);
        }
        assert_eq!(hyp.contact_forces[LegId::LM], Vector3::zeros());
        for leg in [LegId::LF, LegId::LR, LegId::RM] {
            assert!((hyp.contact_forces[leg] - shown.contact_forces[leg]).norm() < 1e-9);
            let i = 3 * leg.index();
            assert_eq!(
                hyp.tau.fixed_rows::<3>(i),
                shown.tau.fixed_rows::<3>(i),
                "{leg}"
            );
        }
        let f = closest_foot_force(&data.feet()[LegId::RF], &residual);
        assert!((r * f - hyp.contact_forces[LegId::RF]).norm() < 1e-9);
        let i = 3 * LegId::RF.index();
        let tau = data.tau_a().fixed_rows::<3>(i) - data.jacobians()[LegId::RF].transpose() * f;
        assert!((tau - hyp.tau.fixed_rows::<3>(i)).norm() < 1e-9);
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} regular cases");
}

/// The least-squares foot force: an exactly representable wrench gives its force back, and
/// elsewhere the residual ‖Āᵀ f − W‖² is stationary (central differences) and minimal.
#[test]
fn closest_foot_force_is_the_least_squares_force() {
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        let r: Vector3<f64> = rng.vector(0.3);
        let f0: Vector3<f64> = rng.vector(10.0);
        let exact = closest_foot_force(&r, &foot_wrench(&r, &f0));
        assert!(
            (exact - f0).norm() < 1e-10 * (1.0 + f0.norm()),
            "{exact} vs {f0}"
        );
        let w: Vector6<f64> = rng.vector(5.0);
        let f = closest_foot_force(&r, &w);
        let cost = |f: &Vector3<f64>| (foot_wrench(&r, f) - w).norm_squared();
        let h = 1e-5;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let grad = (cost(&(f + e)) - cost(&(f - e))) / (2.0 * h);
            assert!(grad.abs() < 1e-6, "axis {k}: {grad}");
            assert!(cost(&(f + 100.0 * e)) > cost(&f));
        }
    }
}

/// Without goals the model cannot run; non-finite goals are named.
#[test]
fn missing_and_bad_goals_are_errors() {
    let model = robot();
    let state = neutral_at_rest(&model, Vector6::new(0.0, 0.0, 0.12, 0.0, 0.0, 0.0));
    let data = evaluate(&model, &state);
    let ip = stance([1, 0, 1, 0, 1, 0]);
    let e = data
        .stance_torques(&ip, StanceForces::Deflection, &Compliance::default())
        .unwrap_err();
    assert_eq!(
        e,
        DynamicsError::MissingInput {
            field: "commanded",
            model: "deflection"
        }
    );
    assert_eq!(e.kind(), "missing_input");
    assert!(
        data.deflection_touchdown(&ip, LegId::RF, &Compliance::default())
            .is_err()
    );
    let mut goals = PerLeg([JointAngles::new(0.0, 0.0, 0.0); 6]);
    goals[LegId::RR].phi = f64::NAN;
    match data.deflection_torques(&ip, &with_goals(goals)) {
        Err(DynamicsError::InvalidCompliance { field, index, .. }) => {
            assert_eq!((field, index), ("commanded", 16));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        StanceForces::from_name("deflection"),
        Some(StanceForces::Deflection)
    );
}
