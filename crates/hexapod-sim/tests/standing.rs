//! A PhantomX commanded to its neutral stance stands up, settles level at the expected
//! height without slipping, and its feet carry its weight.

mod common;

use common::{run, standing};
use hexapod_core::servo::ax12;
use hexapod_core::{LegId, Platform};
use hexapod_sim::world::GRAVITY;
use hexapod_sim::{Ground, Obstacle, Scene, SimConfig};

#[test]
fn spawn_matches_the_model_kinematics() {
    // Before any step: joints at the neutral angles, feet where eqs (38)-(40) put them.
    let (model, sim) = standing(&SimConfig::default(), &Scene::flat());
    let q = sim.world().joint_positions();
    let q0 = model.neutral_joints().to_array();
    for k in 0..18 {
        assert!(
            (q[k] - q0[k]).abs() < 1e-6,
            "joint {k}: {} vs {}",
            q[k],
            q0[k]
        );
    }
    let body = sim.world().body_pose().isometry;
    let feet = sim.world().feet();
    for leg in LegId::ALL {
        let fk = body * nalgebra::Point3::from(model.leg_fk(leg, &model.neutral_joints()[leg]));
        let d = (feet[leg].position - fk.coords).norm();
        assert!(d < 1e-6, "{leg}: {d}");
        // Spawned 2 mm above the ground.
        assert!((feet[leg].position.z - 0.010).abs() < 1e-6, "{leg}");
    }
}

#[test]
fn neutral_stance_settles_level_at_the_expected_height() {
    let config = SimConfig::default();
    let (model, mut sim) = standing(&config, &Scene::flat());
    let rtf = run(&mut sim, 1.0);
    let feet_at_1s = sim.world().feet();
    let rtf2 = run(&mut sim, 1.0);
    eprintln!("real-time factor (test profile): {rtf:.1}x, {rtf2:.1}x");

    let w = sim.world();
    let pose = w.body_pose();
    // The foot spheres rest on the ground: the coxa plane stands at body_height plus the
    // foot radius, minus the servos' compliance sag (about 1 mm: the femurs hold ~0.3 N·m,
    // 6 ticks behind their goal with slope 32) and a fraction of a millimetre of contact
    // penetration.
    let expected = model.stance().body_height + config.geometry.foot_radius;
    let z = pose.x_b[2];
    eprintln!(
        "settled: z = {z:.5} m (nominal {expected:.3}), roll {:.2e}, pitch {:.2e} rad",
        pose.roll(),
        pose.pitch()
    );
    assert!(
        z < expected && z > expected - 0.002,
        "body height {z} vs {expected}"
    );
    // Level: the CoM sits 4 mm behind the body centre, so a slight nose-down is expected.
    assert!(pose.roll().abs() < 2e-3, "roll {}", pose.roll());
    assert!(pose.pitch().abs() < 3e-3, "pitch {}", pose.pitch());
    assert!(pose.yaw().abs() < 1e-3, "yaw {}", pose.yaw());

    // The simulated chain is the model's: feet at body · FK(q) for the true joint angles.
    // Every joint is exact (reduced coordinates): measured within 0.1 µm, f32 rounding.
    let q = hexapod_core::PerLeg::from_array(&w.joint_positions());
    let feet = w.feet();
    for leg in LegId::ALL {
        let fk = pose.isometry * nalgebra::Point3::from(model.leg_fk(leg, &q[leg]));
        let err = (feet[leg].position - fk.coords).norm();
        assert!(err < 1e-6, "{leg}: {err}");
        assert!(feet[leg].in_contact, "{leg} not in contact");
        // Sphere centre one radius above the ground, up to 0.5 mm of (soft-contact) penetration.
        let pen = config.geometry.foot_radius - feet[leg].position.z;
        assert!((0.0..5e-4).contains(&pen), "{leg} penetration {pen}");
        // No slip over the second second (the solver's creep is ~0.05 mm/s with the default
        // 4 PGS sweeps, 0.02 mm/s with 8, 0.1 mm/s with 3, ~0.2 mm/s with 1).
        let slip = (feet[leg].position.xy() - feet_at_1s[leg].position.xy()).norm();
        assert!(slip < 1e-4, "{leg} slipped {slip} m");
    }
    assert!(!w.body_in_contact());
    assert!(w.link_contacts().0.iter().flatten().all(|c| !c));
    // At rest, up to the servos' dither across a tick boundary (a real AX-12A buzzes too):
    // ~0.01 rad/s of angular jitter means ~1e-4 rad of amplitude at tens of Hz.
    let v = w.body_velocity();
    assert!(v.linear.norm() < 1e-3 && v.angular.norm() < 5e-2, "{v:?}");
}

#[test]
fn foot_forces_carry_the_weight() {
    let (_, mut sim) = standing(&SimConfig::default(), &Scene::flat());
    run(&mut sim, 1.0);
    // Average over 100 physics steps to smooth the solver's step-to-step variation.
    let (mut fz, mut fxy, mut normal) = (0.0, nalgebra::Vector2::zeros(), 0.0);
    let n = 100;
    for _ in 0..n {
        sim.step().unwrap();
        for f in sim.world().feet().0 {
            fz += f.force.z / f64::from(n);
            fxy += f.force.xy() / f64::from(n);
            normal += f.normal_force / f64::from(n);
        }
    }
    let weight = sim.world().total_mass() * GRAVITY;
    eprintln!("Σ Fz = {fz:.4} N, Σ |N| = {normal:.4} N, weight {weight:.4} N, net xy {fxy:?}");
    assert!(
        (fz - weight).abs() < 0.02 * weight,
        "Σ Fz = {fz} N vs weight {weight} N"
    );
    assert!(
        (normal - weight).abs() < 0.02 * weight,
        "Σ |N| = {normal} N"
    );
    assert!(fxy.norm() < 0.02 * weight, "net horizontal force {fxy:?}");
}

#[test]
fn feedback_is_what_the_servos_report() {
    let (_, mut sim) = standing(&SimConfig::default(), &Scene::flat());
    run(&mut sim, 0.5);
    let fb = sim.read().unwrap();
    let q = sim.world().joint_positions();
    assert!((fb.time - 0.5).abs() < 1e-12);
    for (k, &qk) in q.iter().enumerate() {
        assert!(fb.valid[k]);
        // Quantised to whole ticks, within half a tick of the truth.
        let ticks = ax12::rad_to_ticks_f64(fb.position[k]);
        assert!((ticks - ticks.round()).abs() < 1e-9, "joint {k}");
        assert!((fb.position[k] - qk).abs() <= 0.5 * ax12::RAD_PER_TICK + 1e-9);
        // Load: the output torque, within quantisation plus 5σ of the noise.
        let truth = sim.servo(k).unwrap().output_torque();
        let tol = 1.5 * (0.5 + 5.0 * 10.0) / 1023.0;
        assert!(
            (fb.load[k] - truth).abs() <= tol,
            "joint {k}: {} vs {truth}",
            fb.load[k]
        );
    }
    // The femurs hold the body up: positive φ turns the leg down, so the servo pushes
    // the femur down (positive torque) against the ground reaction. (Its size depends on the
    // friction the feet lock in while settling: six feet on the ground are statically
    // indeterminate. Measured 0.017-0.091 N·m, the middle and rear left legs lightest.)
    for leg in LegId::ALL {
        let femur = sim.servo(3 * leg.index() + 1).unwrap().output_torque();
        assert!(femur > 0.01 && femur < 0.5, "{leg} femur torque {femur}");
    }
}

#[test]
fn physics_rate_is_configurable() {
    // The same stance at 2 kHz physics (servo loop still 1 kHz) settles to the same height.
    let fast = SimConfig {
        physics_rate: 2000.0,
        ..SimConfig::default()
    };
    let (_, mut a) = standing(&fast, &Scene::flat());
    let (_, mut b) = standing(&SimConfig::default(), &Scene::flat());
    run(&mut a, 1.0);
    run(&mut b, 1.0);
    assert_eq!(a.world().steps(), 2000);
    let (za, zb) = (a.world().body_pose().x_b[2], b.world().body_pose().x_b[2]);
    assert!((za - zb).abs() < 5e-4, "2 kHz {za} vs 1 kHz {zb}");
}

/// A block under the middle of the right-front thigh (the femur, nearly level in the
/// stance): once the robot settles on it, that link's contact force carries part of the
/// weight, upwards, and the feet and links together carry all of it.
#[test]
fn a_thigh_resting_on_a_block_carries_the_leg_upwards() {
    let config = SimConfig::default();
    let (_, mut sim) = standing(&config, &Scene::flat());
    run(&mut sim, 1.0);
    let poses = sim.world().robot_poses();
    let [_, femur, tibia, _] = poses.legs[LegId::RF];
    let mid = 0.5 * (femur.translation.vector + tibia.translation.vector);
    // The block's top 2 mm into the thigh's capsule, its footprint clear of the shin.
    let top = mid.z - config.geometry.femur_radius + 0.002;
    let block = Obstacle::on_ground(mid.x, mid.y, 0.0, [0.02, 0.02, top]);
    let scene = Scene {
        ground: Ground::flat(0.0),
        obstacles: vec![block],
    };
    let (_, mut sim) = standing(&config, &scene);
    run(&mut sim, 1.0);
    let (mut link, mut total) = (PerLegSum::default(), 0.0);
    let n = 100;
    for _ in 0..n {
        sim.step().unwrap();
        let w = sim.world();
        let links = w.link_forces();
        for leg in LegId::ALL {
            link.0[leg.index()] += links[leg].0 / f64::from(n);
            total += (links[leg].0.z + w.feet()[leg].force.z) / f64::from(n);
        }
    }
    let w = sim.world();
    let touching = w.link_contacts().0.map(|links| links.contains(&true));
    assert_eq!(w.link_forces().0.map(|(_, t)| t), touching);
    assert!(touching[LegId::RF.index()]);
    let rf = link.0[LegId::RF.index()];
    assert!(rf.z > 0.5 && rf.z > rf.xy().norm(), "RF thigh force {rf:?}");
    for leg in LegId::ALL.into_iter().filter(|&l| l != LegId::RF) {
        assert_eq!(link.0[leg.index()], nalgebra::Vector3::zeros(), "{leg}");
    }
    let weight = sim.world().total_mass() * GRAVITY;
    assert!(
        (total - weight).abs() < 0.02 * weight,
        "feet and links carry {total} N of {weight} N"
    );
}

/// Per-leg running sums of [`a_thigh_resting_on_a_block_carries_the_leg_upwards`].
#[derive(Default)]
struct PerLegSum([nalgebra::Vector3<f64>; 6]);
