//! Leg kinematics, eqs (2)-(7) and (38)-(40): round trips over the whole reachable workspace,
//! analytic Jacobians against finite differences, and every error case.

use hexapod_core::kinematics::{REACH_TOLERANCE, leg_ik_unchecked};
use hexapod_core::{HexapodModel, IkError, Joint, JointAngles, LegId, PerLeg, Vector3};
use proptest::prelude::*;

fn model() -> HexapodModel {
    HexapodModel::phantomx()
}

/// Joint angles drawn uniformly inside the limits of `leg`.
fn angles_within_limits(leg: LegId) -> impl Strategy<Value = JointAngles> {
    let m = model();
    let l = *m.leg(leg);
    let r = |j: Joint| l.limit(j).lower..=l.limit(j).upper;
    (r(Joint::Coxa), r(Joint::Femur), r(Joint::Tibia))
        .prop_map(|(t, p, s)| JointAngles::new(t, p, s))
}

fn any_leg() -> impl Strategy<Value = LegId> {
    (0usize..6).prop_map(|i| LegId::ALL[i])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// FK∘IK: every point FK reaches from within the limits is solved by IK (2)-(7) and the
    /// solution puts the foot back on it to 1e-9 m.
    #[test]
    fn fk_of_ik_returns_the_target_everywhere_in_the_workspace(
        (leg, q) in any_leg().prop_flat_map(|l| (Just(l), angles_within_limits(l)))
    ) {
        let m = model();
        let target = m.leg_fk(leg, &q);
        let sol = leg_ik_unchecked(m.leg(leg), &target).expect("reachable target");
        let err = (m.leg_fk(leg, &sol) - target).norm();
        prop_assert!(err < 1e-9, "{leg} q={q:?} err={err:e}");
    }

    /// IK∘FK: on the paper's knee-up branch (ψ > 0) IK recovers the joint angles themselves.
    #[test]
    fn ik_of_fk_recovers_the_angles_on_the_knee_up_branch(
        (leg, q) in any_leg().prop_flat_map(|l| (Just(l), angles_within_limits(l)))
    ) {
        prop_assume!(q.psi > 0.02);
        let m = model();
        let target = m.leg_fk(leg, &q);
        let sol = m.leg_ik(leg, &target).expect("in-limit target");
        for j in Joint::ALL {
            prop_assert!((sol.get(j) - q.get(j)).abs() < 1e-7, "{leg} {j}: {sol:?} vs {q:?}");
        }
    }

    /// The analytic Jacobian equals central finite differences of FK.
    #[test]
    fn jacobian_matches_finite_differences(
        (leg, q) in any_leg().prop_flat_map(|l| (Just(l), angles_within_limits(l)))
    ) {
        let m = model();
        let jac = m.leg_jacobian(leg, &q);
        let h = 1e-6;
        for (col, j) in Joint::ALL.into_iter().enumerate() {
            let mut a = q.to_array();
            let mut b = q.to_array();
            a[col] += h;
            b[col] -= h;
            let fd = (m.leg_fk(leg, &JointAngles::from_array(a))
                - m.leg_fk(leg, &JointAngles::from_array(b))) / (2.0 * h);
            let err = (jac.column(col) - fd).norm();
            prop_assert!(err < 1e-8, "{leg} {j} column err {err:e}");
        }
    }

    /// The composed frames (38)-(40) put the foot where the closed form does.
    #[test]
    fn frame_chain_equals_closed_form(
        (leg, q) in any_leg().prop_flat_map(|l| (Just(l), angles_within_limits(l)))
    ) {
        let m = model();
        let f = m.leg_frames(leg, &q);
        prop_assert!((f.foot - m.leg_fk(leg, &q)).norm() < 1e-15);
        // The femur frame sits l_c from the coxa axis, the tibia frame l_f from the femur.
        let l = m.leg(leg);
        prop_assert!(((f.femur.translation.vector - f.coxa.translation.vector).norm() - l.coxa_length).abs() < 1e-15);
        prop_assert!(((f.tibia.translation.vector - f.femur.translation.vector).norm() - l.femur_length).abs() < 1e-15);
    }
}

#[test]
fn paper_zero_pose_stretches_the_leg_along_the_mount_direction() {
    let m = model();
    for leg in LegId::ALL {
        let l = m.leg(leg);
        let p = m.leg_fk(leg, &JointAngles::default());
        let reach = l.coxa_length + l.femur_length + l.tibia_length;
        let expected = l.mount + reach * Vector3::new(l.epsilon.cos(), l.epsilon.sin(), 0.0);
        assert!((p - expected).norm() < 1e-15, "{leg}");
    }
    // Positive φ turns the femur down; positive ψ bends the tibia down (Fig. 4, eqs 39-40).
    let down = m.leg_fk(LegId::LF, &JointAngles::new(0.0, 0.3, 0.0));
    assert!(down.z < 0.0);
    let bent = m.leg_fk(LegId::LF, &JointAngles::new(0.0, 0.0, 0.3));
    assert!(bent.z < 0.0 && bent.z > down.z);
}

#[test]
fn golden_vector_lf_neutral_stance() {
    // Hand computation for the default stance: foot 140 mm from the coxa axis, 100 mm below.
    // trueX = 0.088, im = sqrt(0.088² + 0.1²); ψ = π - acos((lf² + lt² - im²)/(2 lf lt)).
    let m = model();
    let q = m.neutral_joints()[LegId::LF];
    let (lf, lt) = (0.066_f64, 0.133_f64);
    let im = (0.088_f64.powi(2) + 0.1_f64.powi(2)).sqrt();
    let psi = std::f64::consts::PI - ((lf * lf + lt * lt - im * im) / (2.0 * lf * lt)).acos();
    let phi = std::f64::consts::FRAC_PI_2
        - 0.088_f64.atan2(0.1)
        - ((lf * lf + im * im - lt * lt) / (2.0 * im * lf)).acos();
    assert!(q.theta.abs() < 1e-15);
    assert!((q.phi - phi).abs() < 1e-12 && (q.psi - psi).abs() < 1e-12);
    assert!(
        (q.phi.to_degrees() + 26.819).abs() < 0.001,
        "{}",
        q.phi.to_degrees()
    );
    assert!(
        (q.psi.to_degrees() - 104.181).abs() < 0.001,
        "{}",
        q.psi.to_degrees()
    );
}

#[test]
fn rear_and_right_legs_use_four_quadrant_coxa_angles() {
    // With the paper's atan(y/x), rear legs (ε = ±135°) would get θ off by π.
    let m = model();
    for leg in [LegId::LR, LegId::RR, LegId::RF, LegId::RM] {
        let q = JointAngles::new(0.4, -0.3, 1.6);
        let p = m.leg_fk(leg, &q);
        let s = m.leg_ik(leg, &p).unwrap();
        assert!((s.theta - 0.4).abs() < 1e-12, "{leg}: {s:?}");
    }
}

#[test]
fn out_of_reach_reports_the_distance() {
    let m = model();
    let l = *m.leg(LegId::RM);
    // 30 cm straight out from the RM coxa: im = 0.3 - l_c.
    let target = l.mount + Vector3::new(0.0, -0.300, 0.0);
    match m.leg_ik(LegId::RM, &target) {
        Err(IkError::OutOfReach {
            leg,
            distance,
            min,
            max,
        }) => {
            assert_eq!(leg, LegId::RM);
            assert!((distance - (0.300 - l.coxa_length)).abs() < 1e-12);
            assert!((max - 0.199).abs() < 1e-12 && (min - 0.067).abs() < 1e-12);
        }
        other => panic!("expected OutOfReach, got {other:?}"),
    }
    // Too close to the femur joint: inside the inner shell |l_f − l_t|.
    let near = l.mount + Vector3::new(0.0, -(l.coxa_length + 0.01), 0.0);
    assert!(
        matches!(m.leg_ik(LegId::RM, &near), Err(IkError::OutOfReach { distance, .. }) if (distance - 0.01).abs() < 1e-12)
    );
}

#[test]
fn reach_tolerance_absorbs_rounding_only() {
    let m = model();
    let l = *m.leg(LegId::LM);
    let stretched = m.leg_fk(LegId::LM, &JointAngles::new(0.0, 0.2, 0.0));
    let s = m
        .leg_ik(LegId::LM, &stretched)
        .expect("full stretch is reachable");
    assert!(s.psi.abs() < 1e-6 && (s.phi - 0.2).abs() < 1e-6);
    // Push the target 10 µm beyond full stretch along the leg: rejected, not clamped.
    let femur_joint = m
        .leg_frames(LegId::LM, &JointAngles::new(0.0, 0.2, 0.0))
        .femur
        .translation
        .vector;
    let dir = (stretched - femur_joint).normalize();
    let beyond = stretched + dir * 1e-5;
    assert!(
        matches!(m.leg_ik(LegId::LM, &beyond), Err(IkError::OutOfReach { distance, .. }) if distance > l.max_reach())
    );
    let within = stretched + dir * (0.5 * REACH_TOLERANCE);
    assert!(m.leg_ik(LegId::LM, &within).is_ok());
}

#[test]
fn joint_limit_names_joint_value_and_limits() {
    let m = model();
    // Coxa turned 100° (limit 81°), otherwise a comfortable pose.
    let q = JointAngles::new(100f64.to_radians(), -0.3, 1.6);
    let p = m.leg_fk(LegId::LF, &q);
    match m.leg_ik(LegId::LF, &p) {
        Err(IkError::JointLimit {
            leg,
            joint,
            value,
            lower,
            upper,
        }) => {
            assert_eq!((leg, joint), (LegId::LF, Joint::Coxa));
            assert!((value - 100f64.to_radians()).abs() < 1e-12);
            assert!((upper - 81f64.to_radians()).abs() < 1e-12 && (lower + upper).abs() < 1e-12);
        }
        other => panic!("expected JointLimit, got {other:?}"),
    }
    // The tibia folded beyond 145°.
    let q = JointAngles::new(0.0, -0.8, 150f64.to_radians());
    let p = m.leg_fk(LegId::RR, &q);
    assert!(matches!(
        m.leg_ik(LegId::RR, &p),
        Err(IkError::JointLimit {
            joint: Joint::Tibia,
            ..
        })
    ));
}

#[test]
fn singular_and_non_finite_targets_are_errors_not_nan() {
    let m = model();
    let l = *m.leg(LegId::LR);
    let on_axis = l.mount + Vector3::new(0.0, 0.0, -0.1);
    assert!(matches!(
        m.leg_ik(LegId::LR, &on_axis),
        Err(IkError::Singular { leg: LegId::LR, .. })
    ));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let t = Vector3::new(0.1, bad, -0.1);
        assert_eq!(
            m.leg_ik(LegId::LR, &t),
            Err(IkError::NonFinite { leg: LegId::LR })
        );
    }
}

#[test]
fn all_legs_at_once_round_trip_and_report_the_first_failure() {
    let m = model();
    let q = m.neutral_joints();
    let feet = m.fk(&q);
    let back = m.ik(&feet).unwrap();
    for leg in LegId::ALL {
        assert!((m.leg_fk(leg, &back[leg]) - feet[leg]).norm() < 1e-12);
        assert!((feet[leg] - m.neutral_foot(leg)).norm() < 1e-12);
    }
    let mut bad: PerLeg<Vector3<f64>> = feet;
    bad[LegId::RF] = Vector3::new(1.0, 0.0, 0.0);
    bad[LegId::RR] = Vector3::new(1.0, 0.0, 0.0);
    assert!(matches!(
        m.ik(&bad),
        Err(IkError::OutOfReach { leg: LegId::RF, .. })
    ));
}

#[test]
fn error_messages_name_leg_joint_and_numbers() {
    let e = IkError::JointLimit {
        leg: LegId::RM,
        joint: Joint::Femur,
        value: 2.0,
        lower: -1.0,
        upper: 1.5,
    };
    let s = e.to_string();
    assert!(
        s.contains("rm femur") && s.contains('2') && s.contains("1.5"),
        "{s}"
    );
}
