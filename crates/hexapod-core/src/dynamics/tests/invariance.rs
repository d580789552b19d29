//! The model does not depend on where the robot stands or which way it faces.

use super::*;
use crate::leg::LegId;
use nalgebra::{Rotation3, Vector3};

/// Translating the world and turning it about z (with the world-frame body velocity and
/// acceleration turned alike) leaves τ_a, τ and the Euler rows of τ_b unchanged and turns
/// the force rows of τ_b and the contact forces with the world.
#[test]
fn results_do_not_depend_on_yaw_and_world_position() {
    let model = robot();
    let mut rng = Rng::new(8);
    for case in 0..4 {
        let a = random_state(&model, &mut rng);
        let yaw = 2.0 * rng.unit() + 0.5;
        let shift: Vector3<f64> = rng.vector(3.0);
        let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
        let mut b = a;
        let p = a.body.q.fixed_rows::<3>(0).into_owned();
        b.body.q.fixed_rows_mut::<3>(0).copy_from(&(rz * p + shift));
        b.body.q[5] += yaw;
        for (dst, src) in [(&mut b.body.qd, &a.body.qd), (&mut b.body.qdd, &a.body.qdd)] {
            let v = src.fixed_rows::<3>(0).into_owned();
            dst.fixed_rows_mut::<3>(0).copy_from(&(rz * v));
        }
        let (da, db) = (evaluate(&model, &a), evaluate(&model, &b));
        let tol = 1e-12 * (1.0 + max_abs(da.tau_a()));
        assert!(
            max_abs(&(da.tau_a() - db.tau_a())) < tol,
            "case {case}: τ_a"
        );
        let lin = |t: &Vector6<f64>| t.fixed_rows::<3>(0).into_owned();
        let ang = |t: &Vector6<f64>| t.fixed_rows::<3>(3).into_owned();
        assert!(
            (rz * lin(da.tau_b()) - lin(db.tau_b())).amax() < tol,
            "case {case}: τ_b force"
        );
        assert!(
            (ang(da.tau_b()) - ang(db.tau_b())).amax() < tol,
            "case {case}: τ_b moment"
        );
        for s in [TRIPOD_A, TRIPOD_B, [1; 6]] {
            let (ta, tb) = (
                da.torques(&stance(s)).expect("full rank"),
                db.torques(&stance(s)).expect("full rank"),
            );
            assert!(max_abs(&(ta.tau - tb.tau)) < tol, "case {case} {s:?}: τ");
            for leg in LegId::ALL {
                let (fa, fb) = (ta.contact_forces[leg], tb.contact_forces[leg]);
                assert!((rz * fa - fb).amax() < tol, "case {case} {leg}: force");
            }
        }
    }
}
