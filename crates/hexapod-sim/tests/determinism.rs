//! Same seed, bit-identical run; the control rate does not change the physics.

mod common;

use common::standing;
use hexapod_core::{JointTargets, Platform};
use hexapod_sim::{Scene, SimConfig, SimError, SimPlatform};

/// A short scripted run: stand, then swing every coxa 10° at a limited speed; returns all
/// feedback and the final body pose bits.
fn script(seed: u64, control_dt: f64) -> (Vec<u64>, Vec<u64>) {
    script_with(
        SimConfig {
            seed,
            ..SimConfig::default()
        },
        control_dt,
    )
}

fn script_with(config: SimConfig, control_dt: f64) -> (Vec<u64>, Vec<u64>) {
    let (model, mut sim) = standing(&config, &Scene::flat());
    let mut targets = JointTargets {
        position: model.neutral_joints().to_array(),
        ..JointTargets::default()
    };
    let mut feedback = Vec::new();
    let steps = (0.6 / control_dt).round() as usize;
    for i in 0..steps {
        if i == steps / 2 {
            for leg in 0..6 {
                targets.position[3 * leg] += 0.17;
                targets.speed[3 * leg] = 1.0;
            }
            sim.write(&targets).unwrap();
        }
        let fb = sim.read().unwrap();
        feedback.extend(fb.position.iter().chain(&fb.load).map(|x| x.to_bits()));
        sim.advance(control_dt).unwrap();
    }
    let pose = sim.world().body_pose().x_b.map(f64::to_bits).to_vec();
    (feedback, pose)
}

#[test]
fn same_seed_gives_bit_identical_runs() {
    let a = script(7, 0.02);
    let b = script(7, 0.02);
    assert_eq!(a, b);
    // Another seed changes the load noise, not the physics (noise is only in the readings).
    let c = script(8, 0.02);
    assert_ne!(a.0, c.0);
    assert_eq!(a.1, c.1);
}

#[test]
fn reused_mass_matrices_follow_the_exact_physics() {
    let run = |mass_matrix_refresh| {
        let config = SimConfig {
            mass_matrix_refresh,
            ..SimConfig::default()
        };
        let (feedback, pose) = script_with(config, 0.02);
        let f = |bits: &[u64]| bits.iter().map(|b| f64::from_bits(*b)).collect::<Vec<_>>();
        (f(&feedback), f(&pose))
    };
    let exact = run(1);
    for refresh in [8, 32] {
        let reused = run(refresh);
        assert_ne!(
            reused.1, exact.1,
            "refresh {refresh} must change the arithmetic"
        );
        // Body pose after 0.6 s, the coxa swing having yawed the body by 91 mrad: within
        // 0.05 mm and 0.3 mrad (measured: 26 µm and 158 µrad for refresh 8, 32 µm and
        // 136 µrad for 32, so not a drift with the matrix's age).
        for (k, (a, b)) in reused.1.iter().zip(&exact.1).enumerate() {
            let bound = if k < 3 { 5e-5 } else { 3e-4 };
            assert!(
                (a - b).abs() < bound,
                "refresh {refresh}, X_b[{k}]: {a} vs {b}"
            );
        }
        // Sensed angles within one AX-12A tick (5.1 mrad) at every control tick.
        let worst = reused
            .0
            .chunks(36)
            .zip(exact.0.chunks(36))
            .flat_map(|(a, b)| a[..18].iter().zip(&b[..18]).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max);
        assert!(
            worst <= 0.0052,
            "refresh {refresh}: sensed angles {worst} rad apart"
        );
    }
}

#[test]
fn a_servo_released_between_mass_matrix_rebuilds_goes_slack_at_once() {
    // Torque off zeroes the servos' implicit back-EMF damping, part of the mass matrix: the
    // change must rebuild it at once, not at the next scheduled rebuild.
    let slump = |mass_matrix_refresh| {
        let config = SimConfig {
            mass_matrix_refresh,
            ..SimConfig::default()
        };
        let (model, mut sim) = standing(&config, &Scene::flat());
        sim.advance(0.305).unwrap();
        let released = JointTargets {
            position: model.neutral_joints().to_array(),
            enabled: [false; 18],
            ..JointTargets::default()
        };
        sim.write(&released).unwrap();
        let start = sim.world().body_pose().x_b[2];
        sim.advance(0.06).unwrap();
        start - sim.world().body_pose().x_b[2]
    };
    let exact = slump(1);
    let reused = slump(100);
    assert!(exact > 0.01, "the released robot sags: {exact} m");
    // Measured: 17.2 mm exact, 17.4 mm reused (12.7 mm if the stale damping were kept).
    assert!(
        (reused - exact).abs() < 1e-3,
        "sag in 60 ms: {reused} m with reused mass matrices, {exact} m exact"
    );
}

#[test]
fn physics_does_not_depend_on_how_time_is_chunked() {
    let config = SimConfig::default();
    let (_, mut a) = standing(&config, &Scene::flat());
    let (_, mut b) = standing(&config, &Scene::flat());
    a.advance(0.3).unwrap();
    for _ in 0..30 {
        b.advance(0.01).unwrap();
    }
    assert_eq!(a.world().steps(), 300);
    assert_eq!(b.world().steps(), 300);
    assert_eq!(
        a.world().body_pose().x_b.map(f64::to_bits),
        b.world().body_pose().x_b.map(f64::to_bits)
    );
    // 1/60 s control ticks at 1 kHz: steps never drift from round(t / h).
    let (_, mut c) = standing(&config, &Scene::flat());
    for _ in 0..60 {
        c.advance(1.0 / 60.0).unwrap();
    }
    assert_eq!(c.world().steps(), 1000);
}

#[test]
fn bad_commands_are_rejected_without_effect() {
    let model = hexapod_core::HexapodModel::phantomx();
    let mut sim = SimPlatform::new(&model, &SimConfig::default(), &Scene::flat()).unwrap();
    let mut t = JointTargets {
        position: model.neutral_joints().to_array(),
        ..JointTargets::default()
    };
    let before: Vec<u16> = (0..18)
        .map(|k| sim.servo(k).unwrap().goal_position())
        .collect();
    t.position[0] = 0.3;
    t.position[7] = 3.0;
    assert_eq!(
        sim.write(&t),
        Err(SimError::GoalOutOfRange {
            joint: 7,
            value: 3.0,
            limit: hexapod_core::servo::ax12::GOAL_POSITION.si_range().1
        })
    );
    t.position[7] = 0.0;
    t.speed[4] = -1.0;
    assert!(matches!(
        sim.write(&t),
        Err(SimError::SpeedOutOfRange { joint: 4, .. })
    ));
    t.speed[4] = f64::NAN;
    assert!(matches!(
        sim.write(&t),
        Err(SimError::SpeedOutOfRange { joint: 4, .. })
    ));
    let after: Vec<u16> = (0..18)
        .map(|k| sim.servo(k).unwrap().goal_position())
        .collect();
    assert_eq!(before, after);
    assert_eq!(sim.advance(-0.1), Err(SimError::InvalidTimeStep(-0.1)));
    assert!(matches!(
        sim.advance(f64::NAN),
        Err(SimError::InvalidTimeStep(_))
    ));
}
