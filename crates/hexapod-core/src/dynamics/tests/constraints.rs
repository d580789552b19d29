//! The constraint matrices (45)-(51) and the rate map (46).

use super::*;
use crate::dynamics::rnea::leg_transforms;
use crate::dynamics::{
    DynamicsError, EulerMap, constrained_joint_rates, constraint_a, constraint_b,
    constraint_matrices,
};
use crate::kinematics::{leg_frames, leg_jacobian};
use crate::leg::{JointAngles, LegId};
use nalgebra::{Isometry3, Vector3};

/// World foot position for state `s`.
fn world_foot(model: &HexapodModel, s: &State, leg: LegId) -> Vector3<f64> {
    let e = EulerMap::new(&s.body.q.fixed_rows::<3>(3).into_owned());
    s.body.q.fixed_rows::<3>(0) + e.rotation * leg_frames(model.leg(leg), &s.leg_angles(leg)).foot
}

/// (45), (49)-(51): A_c Ẋ_b + B_c Ẋ_a is the world velocity of the stance feet (so = 0 is
/// the grounded-foot constraint), by central differences along the motion; swing rows are 0.
#[test]
fn constraint_rows_are_world_foot_velocities() {
    let model = robot();
    let mut rng = Rng::new(45);
    for _ in 0..4 {
        let s = random_state(&model, &mut rng);
        let e = EulerMap::new(&s.body.q.fixed_rows::<3>(3).into_owned());
        let frames = PerLeg::from_fn(|leg| leg_frames(model.leg(leg), &s.leg_angles(leg)));
        let ip = stance(TRIPOD_B);
        let (a, b) = constraint_matrices(&e, &frames, &ip);
        let v = a * s.body.qd + b * s.joints.qd;
        let h = 1e-6;
        let shifted = |t: f64| {
            let mut x = s;
            x.body.q += s.body.qd * t;
            x.joints.q += s.joints.qd * t;
            x
        };
        for leg in LegId::ALL {
            let row = v.fixed_rows::<3>(3 * leg.index()).into_owned();
            if ip[leg] {
                let fd = (world_foot(&model, &shifted(h), leg)
                    - world_foot(&model, &shifted(-h), leg))
                    / (2.0 * h);
                assert!((row - fd).amax() < 1e-8, "{leg}: {row} vs {fd}");
            } else {
                assert_eq!(row, Vector3::zeros());
            }
        }
    }
}

/// (47) with the world axes (42)-(44) is the body-frame foot Jacobian turned into the world:
/// B_{c,l} = R J_l; and (48) is R [1 | −r̂] Ψ.
#[test]
fn constraint_blocks_match_the_foot_jacobian() {
    let model = robot();
    let mut rng = Rng::new(47);
    for _ in 0..4 {
        let s = random_state(&model, &mut rng);
        let e = EulerMap::new(&s.body.q.fixed_rows::<3>(3).into_owned());
        for leg in LegId::ALL {
            let (l, q) = (model.leg(leg), s.leg_angles(leg));
            let frames = leg_frames(l, &q);
            let b = constraint_b(&e, &frames);
            assert!((b - e.rotation * leg_jacobian(l, &q)).amax() < 1e-15);
            let a = constraint_a(&e, &frames.foot);
            // A_{c,l} Ẋ_b = ṗ + ω_world × (R r): the velocity of a body-fixed point.
            let w = e.rate_world * s.body.qd.fixed_rows::<3>(3);
            let expect = s.body.qd.fixed_rows::<3>(0) + w.cross(&(e.rotation * frames.foot));
            assert!((a * s.body.qd - expect).amax() < 1e-14);
        }
    }
}

/// (46) keeps the foot still: the joint rates it returns zero the leg's constraint row; a
/// straight leg (ψ = 0) is singular.
#[test]
fn constrained_joint_rates_zero_the_foot_velocity() {
    let model = robot();
    let mut rng = Rng::new(146);
    let s = random_state(&model, &mut rng);
    let eta = s.body.q.fixed_rows::<3>(3).into_owned();
    let e = EulerMap::new(&eta);
    for leg in LegId::ALL {
        let (l, q) = (model.leg(leg), s.leg_angles(leg));
        let rates = constrained_joint_rates(l, &q, &eta, &s.body.qd).expect("regular");
        let frames = leg_frames(l, &q);
        let v = constraint_a(&e, &frames.foot) * s.body.qd + constraint_b(&e, &frames) * rates;
        assert!(v.amax() < 1e-12, "{leg}: {v}");
        let straight = JointAngles::new(q.theta, q.phi, 0.0);
        assert!(matches!(
            constrained_joint_rates(l, &straight, &eta, &s.body.qd),
            Err(DynamicsError::SingularLeg { leg: id, .. }) if id == leg
        ));
    }
}

/// The recursion's joint transforms compose to the frames of (38)-(40).
#[test]
fn recursion_transforms_compose_to_the_leg_frames() {
    let model = robot();
    let dm = DynamicsModel::new(&model);
    let mut rng = Rng::new(38);
    let s = random_state(&model, &mut rng);
    for leg in LegId::ALL {
        let q = s.leg_angles(leg);
        let t = leg_transforms(&dm, leg, &Vector3::new(q.theta, q.phi, q.psi));
        let frames = leg_frames(model.leg(leg), &q);
        let mut pose = Isometry3::identity();
        for (k, expect) in [frames.coxa, frames.femur, frames.tibia].iter().enumerate() {
            let step = Isometry3::from_parts(
                t[k].offset().into(),
                nalgebra::UnitQuaternion::from_matrix(&t[k].rotation()),
            );
            pose *= step;
            assert!((pose.to_homogeneous() - expect.to_homogeneous()).amax() < 1e-15);
        }
    }
}
