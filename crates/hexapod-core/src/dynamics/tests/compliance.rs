//! The compliant stance-force model (`dynamics/compliance.rs`): equilibrium, a hand-solved
//! statically indeterminate case, the limit in which it is (53), optimality of the
//! compliance energy, and the pin deflection.

use super::statics::STANCES;
use super::*;
use crate::dynamics::{
    Compliance, DynamicsError, EulerMap, StanceForces, cartesian_stiffness, compliant_forces,
    foot_wrench,
};
use crate::leg::{JointAngles, LegId};
use crate::servo::ax12::FACTORY_STIFFNESS;
use nalgebra::{Matrix3, Point3, Vector3};

/// A random compliance: stiffness around the AX-12A's, deflections up to 5 mm.
fn random_compliance(rng: &mut Rng) -> Compliance {
    let mut c = Compliance::uniform(FACTORY_STIFFNESS);
    c.stiffness += rng.vector::<3>(3.0);
    for leg in LegId::ALL {
        c.deflection[leg] = rng.vector(0.005);
    }
    c
}

/// Σ Ā_lᵀ f_l (body frame) of world-frame contact forces.
fn total_wrench(data: &DynamicsData, state: &State, forces: &PerLeg<Vector3<f64>>) -> Vector6<f64> {
    let r = EulerMap::new(&state.body.q.fixed_rows::<3>(3).into_owned()).rotation;
    let mut w = Vector6::zeros();
    for (leg, f) in forces.iter() {
        w += foot_wrench(&data.feet()[leg], &(r.transpose() * f));
    }
    w
}

/// Whatever the stiffness and the deflections, the compliant forces carry the body exactly
/// as (53)'s do: the same total force and moment (the body wrench, which balances gravity
/// at rest: `contact_forces_balance_weight_and_moment_at_rest`), on random moving states.
#[test]
fn compliant_forces_carry_the_body_wrench() {
    let model = robot();
    let mut rng = Rng::new(7);
    for case in 0..6 {
        let state = random_state(&model, &mut rng);
        let data = evaluate(&model, &state);
        let compliance = random_compliance(&mut rng);
        for s in STANCES {
            let ip = stance(s);
            let Ok(out) = data.compliant_torques(&ip, &compliance) else {
                continue; // a random leg may be singular
            };
            let w = total_wrench(&data, &state, &out.contact_forces);
            let tol = 1e-9 * (1.0 + data.body_wrench().norm());
            assert!(
                (w - data.body_wrench()).norm() < tol,
                "case {case} {s:?}: {w} vs {}",
                data.body_wrench()
            );
            // Legs out of stance carry nothing, and their torques are τ_a.
            for leg in LegId::ALL.into_iter().filter(|&l| !ip[l]) {
                assert_eq!(out.contact_forces[leg], Vector3::zeros());
                let i = 3 * leg.index();
                assert_eq!(out.tau.fixed_rows::<3>(i), data.tau_a().fixed_rows::<3>(i));
            }
            // It is not (53): the stiffness redistributes the load.
            let paper = data.torques(&ip).expect("full rank");
            assert!(max_abs(&(paper.tau - out.tau)) > 1e-3, "case {case} {s:?}");
        }
    }
}

/// The limit: equal isotropic leg stiffness and no deflection is the minimum norm of (53),
/// exactly, for any stiffness value.
#[test]
fn isotropic_unloaded_springs_are_the_minimum_norm_of_53() {
    let model = robot();
    let mut rng = Rng::new(53);
    for case in 0..4 {
        let state = random_state(&model, &mut rng);
        let data = evaluate(&model, &state);
        let r = EulerMap::new(&state.body.q.fixed_rows::<3>(3).into_owned()).rotation;
        for s in STANCES {
            let ip = stance(s);
            let paper = data.torques(&ip).expect("full rank");
            for c in [1.0, 917.0] {
                let k = PerLeg([Matrix3::identity() * c; 6]);
                let zero = PerLeg([Vector3::zeros(); 6]);
                let f = compliant_forces(&ip, data.feet(), &k, &zero, data.body_wrench())
                    .expect("full rank");
                for leg in LegId::ALL {
                    let expected = r.transpose() * paper.contact_forces[leg];
                    assert!(
                        (f[leg] - expected).norm() < 1e-9 * (1.0 + expected.norm()),
                        "case {case} {s:?} {leg} c = {c}: {} vs {expected}",
                        f[leg]
                    );
                }
            }
        }
    }
}

/// A hand-solvable statically indeterminate case: four feet on a square around the load,
/// one diagonal pair twice as stiff as the other. By symmetry the body sinks without
/// tilting, so each foot carries its share of the stiffness: w/3 on the stiff pair, w/6 on
/// the soft one (minimum norm: w/4 each). A self-equilibrated preload (two feet pulled
/// towards each other) passes through unchanged on top.
#[test]
fn stiffer_legs_carry_more_in_a_hand_solved_square() {
    let (a, h, w) = (0.1, 0.08, 12.0);
    let mut feet = PerLeg([Vector3::zeros(); 6]);
    feet[LegId::LF] = Vector3::new(a, a, -h);
    feet[LegId::RR] = Vector3::new(-a, -a, -h);
    feet[LegId::RF] = Vector3::new(a, -a, -h);
    feet[LegId::LR] = Vector3::new(-a, a, -h);
    let ip = stance([1, 0, 1, 1, 0, 1]);
    let mut k = PerLeg([Matrix3::zeros(); 6]);
    for leg in [LegId::LF, LegId::RR] {
        k[leg] = Matrix3::identity() * 2000.0;
    }
    for leg in [LegId::RF, LegId::LR] {
        k[leg] = Matrix3::identity() * 1000.0;
    }
    let wrench = Vector6::new(0.0, 0.0, w, 0.0, 0.0, 0.0);
    let zero = PerLeg([Vector3::zeros(); 6]);
    let f = compliant_forces(&ip, &feet, &k, &zero, &wrench).expect("square");
    let up = |x: f64| Vector3::new(0.0, 0.0, x);
    for (leg, share) in [
        (LegId::LF, w / 3.0),
        (LegId::RR, w / 3.0),
        (LegId::RF, w / 6.0),
        (LegId::LR, w / 6.0),
    ] {
        assert!((f[leg] - up(share)).norm() < 1e-12, "{leg}: {}", f[leg]);
    }
    // A preload pulling LF and RR towards each other along their diagonal is in
    // equilibrium by itself (no net force, no moment): it stays as it is.
    let mut preload = zero;
    let diagonal = (feet[LegId::RR] - feet[LegId::LF]).normalize() * 1.5;
    preload[LegId::LF] = diagonal;
    preload[LegId::RR] = -diagonal;
    let g = compliant_forces(&ip, &feet, &k, &preload, &wrench).expect("square");
    assert!((g[LegId::LF] - up(w / 3.0) - diagonal).norm() < 1e-12);
    assert!((g[LegId::RR] - up(w / 3.0) + diagonal).norm() < 1e-12);
    assert!((g[LegId::RF] - up(w / 6.0)).norm() < 1e-12);
}

/// The forces minimise the compliance energy Σ (f − f⁰)ᵀ K⁻¹ (f − f⁰) among all that carry
/// the body: along any self-equilibrated change g of the forces (Σ Ā_lᵀ g_l = 0) its
/// derivative vanishes and it grows both ways.
#[test]
fn compliant_forces_minimise_the_compliance_energy() {
    let model = robot();
    let mut rng = Rng::new(11);
    let state = neutral_at_rest(&model, Vector6::new(0.0, 0.0, 0.1, 0.05, -0.03, 0.2));
    let data = evaluate(&model, &state);
    let compliance = random_compliance(&mut rng);
    let ip = stance([1, 1, 0, 1, 1, 1]);
    let k = PerLeg::from_fn(|leg| {
        cartesian_stiffness(leg, &data.jacobians()[leg], &compliance.stiffness)
            .expect("neutral legs are regular")
    });
    let f0 = PerLeg::from_fn(|leg| k[leg] * compliance.deflection[leg]);
    let f = compliant_forces(&ip, data.feet(), &k, &f0, data.body_wrench()).expect("five legs");
    let energy = |f: &PerLeg<Vector3<f64>>| {
        LegId::ALL
            .into_iter()
            .filter(|&l| ip[l])
            .map(|l| {
                let d = f[l] - f0[l];
                d.dot(&(k[l].try_inverse().expect("regular") * d))
            })
            .sum::<f64>()
    };
    for _ in 0..5 {
        // A random change made self-equilibrated by subtracting the minimum-norm forces
        // that carry its wrench.
        let raw = PerLeg::from_fn(|_| rng.vector::<3>(1.0));
        let mut wrench = Vector6::zeros();
        for leg in LegId::ALL.into_iter().filter(|&l| ip[l]) {
            wrench += foot_wrench(&data.feet()[leg], &raw[leg]);
        }
        let unit = PerLeg([Matrix3::identity(); 6]);
        let zero = PerLeg([Vector3::zeros(); 6]);
        let carry = compliant_forces(&ip, data.feet(), &unit, &zero, &wrench).expect("five");
        let g = PerLeg::from_fn(|l| if ip[l] { raw[l] - carry[l] } else { zero[l] });
        let at = |e: f64| energy(&PerLeg::from_fn(|l| f[l] + g[l] * e));
        let (e0, eps) = (at(0.0), 1e-3);
        let slope = (at(eps) - at(-eps)) / (2.0 * eps);
        assert!(slope.abs() < 1e-6 * (1.0 + e0), "slope {slope}");
        assert!(at(eps) > e0 && at(-eps) > e0);
    }
}

/// With no deflection the AX-12A springs still differ from (53): a sagging leg with a
/// non-diagonal Cartesian stiffness pushes its foot sideways, so the forces of the same
/// standing pose have horizontal components (friction) that the minimum norm lacks.
#[test]
fn joint_springs_predict_friction_in_the_neutral_stance() {
    let model = robot();
    let state = neutral_at_rest(&model, Vector6::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.0));
    let data = evaluate(&model, &state);
    let ip = stance([1; 6]);
    let paper = data.torques(&ip).expect("six legs");
    let springs = data
        .compliant_torques(&ip, &Compliance::default())
        .expect("six legs");
    let paper_horizontal: f64 = paper
        .contact_forces
        .iter()
        .map(|(_, f)| f.xy().norm())
        .sum();
    let spring_horizontal: f64 = springs
        .contact_forces
        .iter()
        .map(|(_, f)| f.xy().norm())
        .sum();
    assert!(paper_horizontal < 1e-9, "{paper_horizontal}");
    assert!(spring_horizontal > 0.1, "{spring_horizontal}");
    // The dispatch by name selects the same models.
    assert_eq!(
        data.stance_torques(&ip, StanceForces::Paper, &Compliance::default()),
        Ok(paper)
    );
    assert_eq!(
        data.stance_torques(&ip, StanceForces::Compliant, &Compliance::default()),
        Ok(springs)
    );
    assert_eq!(
        StanceForces::from_name("compliant"),
        Some(StanceForces::Compliant)
    );
    assert_eq!(StanceForces::from_name("paper"), Some(StanceForces::Paper));
    assert_eq!(StanceForces::from_name("min-norm"), None);
}

/// The pin deflection: a foot pinned where its command puts it is undeflected, and moving
/// the pin by d in the world deflects it by Rᵀ d; deflections load the stance feet
/// through the leg's Cartesian stiffness.
#[test]
fn pin_deflection_is_the_pinned_minus_the_commanded_foot() {
    let model = robot();
    let dm = DynamicsModel::new(&model);
    let body = Vector6::new(0.2, -0.1, 0.1, 0.1, -0.05, 0.7);
    let state = neutral_at_rest(&model, body);
    let data = evaluate(&model, &state);
    let rot = EulerMap::new(&body.fixed_rows::<3>(3).into_owned()).rotation;
    let p = body.fixed_rows::<3>(0).into_owned();
    let commanded = JointAngles::new(0.05, 0.3, 1.1);
    let leg = LegId::RF;
    let goal = model.leg_fk(leg, &commanded);
    let pin = p + rot * goal;
    assert!(data.pin_deflection(&dm, leg, &commanded, &pin).norm() < 1e-12);
    let d = Vector3::new(0.003, -0.001, 0.002);
    let moved = data.pin_deflection(&dm, leg, &commanded, &(pin + d));
    assert!((moved - rot.transpose() * d).norm() < 1e-12);
    let _ = Point3::from(goal);
}

/// Bad stiffness or deflections and singular stance legs are errors naming the input.
#[test]
fn bad_compliance_and_singular_legs_are_errors() {
    let model = robot();
    let state = neutral_at_rest(&model, Vector6::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.0));
    let data = evaluate(&model, &state);
    let ip = stance([1; 6]);
    let mut c = Compliance::default();
    c.stiffness[1] = 0.0;
    assert_eq!(
        data.compliant_torques(&ip, &c),
        Err(DynamicsError::InvalidCompliance {
            field: "stiffness",
            index: 1,
            value: 0.0
        })
    );
    let mut c = Compliance::default();
    c.deflection[LegId::RM].z = f64::NAN;
    match data.compliant_torques(&ip, &c) {
        Err(DynamicsError::InvalidCompliance { field, index, .. }) => {
            assert_eq!((field, index), ("deflection.rm", 2));
        }
        other => panic!("{other:?}"),
    }
    // A stretched leg (femur and tibia in line, horizontal): its stiffness is unbounded.
    let mut joints = model.neutral_joints();
    joints[LegId::LM] = JointAngles::new(0.0, 0.0, 0.0);
    let stretched = State::at_rest(Vector6::new(0.0, 0.0, 0.1, 0.0, 0.0, 0.0), &joints);
    let data = evaluate(&model, &stretched);
    assert!(matches!(
        data.compliant_torques(&ip, &Compliance::default()),
        Err(DynamicsError::SingularLeg { leg: LegId::LM, .. })
    ));
}
