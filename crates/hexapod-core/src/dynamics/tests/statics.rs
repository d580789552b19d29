//! The constrained torques (53): statics balance, the literal dense formula, and virtual
//! work on admissible motions.

use super::*;
use crate::dynamics::reference;
use crate::dynamics::{EulerMap, STANDARD_GRAVITY, constrained_joint_rates, constraint_matrices};
use crate::kinematics::leg_frames;
use crate::leg::LegId;
use nalgebra::Vector3;

pub(super) const STANCES: [[usize; 6]; 6] = [
    TRIPOD_A,
    TRIPOD_B,
    [1, 1, 1, 1, 1, 1],
    [1, 0, 1, 1, 0, 1],
    [0, 1, 1, 1, 1, 0],
    [1, 1, 0, 1, 1, 1],
];

/// World centre of mass of the whole robot and the world feet.
fn com_and_feet(model: &HexapodModel, state: &State) -> (Vector3<f64>, PerLeg<Vector3<f64>>) {
    let p = state.body.q.fixed_rows::<3>(0).into_owned();
    let r = EulerMap::new(&state.body.q.fixed_rows::<3>(3).into_owned()).rotation;
    let mut moment = model.body().mass * (p + r * model.body().com);
    let mut feet = PerLeg([Vector3::zeros(); 6]);
    for leg in LegId::ALL {
        let f = leg_frames(model.leg(leg), &state.leg_angles(leg));
        for (pose, link) in [f.coxa, f.femur, f.tibia]
            .iter()
            .zip(model.leg(leg).links.iter())
        {
            moment += link.mass * (p + r * pose.transform_point(&link.com.into()).coords);
        }
        feet[leg] = p + r * f.foot;
    }
    (moment / model.total_mass(), feet)
}

/// At rest the contact forces (A_c⁺)ᵀ τ_b carry exactly the weight: Σ f = m g ẑ and their
/// moment about the centre of mass vanishes, for tripods, four, five and six legs and a
/// tilted, displaced body.
#[test]
fn contact_forces_balance_weight_and_moment_at_rest() {
    let model = robot();
    let weight = model.total_mass() * STANDARD_GRAVITY;
    let mut rng = Rng::new(53);
    for case in 0..6 {
        let mut state = random_state(&model, &mut rng);
        state.body.qd = Vector6::zeros();
        state.body.qdd = Vector6::zeros();
        state.joints.qd = SVector::zeros();
        state.joints.qdd = SVector::zeros();
        let data = evaluate(&model, &state);
        let (com, feet) = com_and_feet(&model, &state);
        for s in STANCES {
            let ip = stance(s);
            let out = data.torques(&ip).expect("full-rank stance");
            let mut force = Vector3::zeros();
            let mut moment = Vector3::zeros();
            for (leg, f) in out.contact_forces.iter() {
                if !ip[leg] {
                    assert_eq!(*f, Vector3::zeros());
                }
                force += f;
                moment += (feet[leg] - com).cross(f);
            }
            let tol = 1e-12 * weight;
            assert!(
                (force - Vector3::new(0.0, 0.0, weight)).norm() < tol,
                "case {case} {s:?}: Σf = {force}"
            );
            assert!(moment.norm() < tol, "case {case} {s:?}: moment {moment}");
            // They are literally (A_c⁺)ᵀ τ_b of (53), with A_c of (49): the robot pushes on
            // the ground with −(A_c⁺)ᵀ τ_b, its weight.
            let e = EulerMap::new(&state.body.q.fixed_rows::<3>(3).into_owned());
            let frames = PerLeg::from_fn(|l| leg_frames(model.leg(l), &state.leg_angles(l)));
            let (a_c, _) = constraint_matrices(&e, &frames, &ip);
            let a_pinv =
                (a_c.transpose() * a_c).try_inverse().expect("full rank") * a_c.transpose();
            let lambda = a_pinv.transpose() * data.tau_b();
            for (leg, f) in out.contact_forces.iter() {
                let l = lambda.fixed_rows::<3>(3 * leg.index()).into_owned();
                assert!((l - f).norm() < tol, "case {case} {leg}: {l} vs {f}");
            }
        }
    }
}

/// (53) with the dense A_c (18×6), B_c (18×18) and A_c⁺ = (A_cᵀA_c)⁻¹A_cᵀ equals the
/// structured solution on random moving states.
#[test]
fn structured_solution_equals_the_literal_pseudo_inverse() {
    let model = robot();
    let mut rng = Rng::new(49);
    for case in 0..6 {
        let state = random_state(&model, &mut rng);
        let data = evaluate(&model, &state);
        for s in STANCES {
            let ip = stance(s);
            let fast = data.torques(&ip).expect("full rank").tau;
            let dense = reference::dense_torques(&model, &state, &ip, data.tau_a(), data.tau_b())
                .expect("full rank");
            let err = max_abs(&(fast - dense));
            assert!(
                err < 1e-11 * (1.0 + max_abs(&dense)),
                "case {case} {s:?}: {err:e}"
            );
            // The constraint forces change the stance legs' torques.
            assert!(max_abs(&(fast - data.tau_a())) > 1e-3);
        }
    }
}

/// Constraint forces do no work: on every motion the constraint (51) admits (body rates Ẋ_b
/// arbitrary, stance-leg rates from (46), swing-leg rates arbitrary),
/// τ · Ẋ_a = τ_a · Ẋ_a + τ_b · Ẋ_b.
#[test]
fn torques_do_the_virtual_work_of_the_generalised_forces() {
    let model = robot();
    let mut rng = Rng::new(46);
    for case in 0..6 {
        let state = random_state(&model, &mut rng);
        let data = evaluate(&model, &state);
        let eta = state.body.q.fixed_rows::<3>(3).into_owned();
        for s in STANCES {
            let ip = stance(s);
            let tau = data.torques(&ip).expect("full rank").tau;
            let xb: Vector6<f64> = rng.vector(1.0);
            let mut xa: SVector<f64, 18> = rng.vector(1.0);
            for leg in LegId::ALL.into_iter().filter(|&l| ip[l]) {
                let rates =
                    constrained_joint_rates(model.leg(leg), &state.leg_angles(leg), &eta, &xb)
                        .expect("regular leg");
                xa.fixed_rows_mut::<3>(3 * leg.index()).copy_from(&rates);
            }
            let lhs = tau.dot(&xa);
            let rhs = data.tau_a().dot(&xa) + data.tau_b().dot(&xb);
            assert!(
                (lhs - rhs).abs() < 1e-10 * (1.0 + rhs.abs()),
                "case {case} {s:?}: {lhs} vs {rhs}"
            );
        }
    }
}

/// Algorithm 1: a hypothetical touchdown is (53) with one more flag set, and it turns a
/// two-leg stance (no solution) into a three-leg one.
#[test]
fn touchdown_sets_one_more_stance_flag() {
    let model = robot();
    let state = random_state(&model, &mut Rng::new(1));
    let data = evaluate(&model, &state);
    let ip = stance(TRIPOD_A);
    for leg in LegId::ALL {
        let mut with = ip;
        with[leg] = true;
        assert_eq!(data.touchdown(&ip, leg), data.torques(&with));
    }
    let two = stance([1, 0, 1, 0, 0, 0]);
    assert!(data.torques(&two).is_err());
    let three = data.touchdown(&two, LegId::RM).expect("tripod");
    assert_eq!(three, data.torques(&ip).expect("tripod"));
}
