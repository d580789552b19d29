//! The model's joint limits hold: a servo commanded past one (within the AX-12A's own range)
//! stops its joint at the limit. The simulator gives a limit a solver row only near it, so
//! this checks that the row appears in time.

mod common;

use common::{run, standing};
use hexapod_core::{Joint, JointTargets, LegId, Platform};
use hexapod_sim::{Scene, SimConfig};

#[test]
fn joints_commanded_past_their_limits_stop_at_them() {
    let (model, mut sim) = standing(&SimConfig::default(), &Scene::flat());
    run(&mut sim, 0.5);
    // Left front leg: coxa forward past +81°, femur up past −99°, tibia up past −25.5°.
    let leg = model.leg(LegId::LF);
    let past = [
        leg.limit(Joint::Coxa).upper + 0.6,
        leg.limit(Joint::Femur).lower - 0.5,
        leg.limit(Joint::Tibia).lower - 0.6,
    ];
    let limits = [
        leg.limit(Joint::Coxa).upper,
        leg.limit(Joint::Femur).lower,
        leg.limit(Joint::Tibia).lower,
    ];
    let mut position = model.neutral_joints().to_array();
    position[..3].copy_from_slice(&past);
    sim.write(&JointTargets {
        position,
        ..JointTargets::default()
    })
    .expect("goals within the servo range");
    run(&mut sim, 1.5);
    let q = sim.world().joint_positions();
    for k in 0..3 {
        assert!(
            (q[k] - limits[k]).abs() < 0.02,
            "joint {k}: at {} rad, limit {} rad, commanded {} rad",
            q[k],
            limits[k],
            past[k]
        );
    }
}
