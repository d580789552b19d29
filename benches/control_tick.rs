//! One full control tick: command limiting, gait engine, terrain fit Q_ter (19)-(34),
//! transform chain (8)-(18) and 18-joint IK (2)-(7), walking steadily (tripod, 0.05 m/s forward while turning) at
//! 100 Hz on flat ground and on a sinusoid; and the same with the closed loop of Algorithm 1.

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod::core::terrain::{Flat, Terrain};
use hexapod::core::touchdown::TouchdownConfig;
use hexapod::core::{
    Command, Controller, ControllerConfig, Feedback, GaitKind, HexapodModel, TickInput, Twist,
    Vector2,
};
use std::hint::black_box;

/// h = A (sin(x / L) + cos(y / L)); local until the terrain module's sine is merged.
struct Sine;

impl Terrain for Sine {
    fn height(&self, x: f64, y: f64) -> f64 {
        0.012 * ((x / 0.1).sin() + (y / 0.1).cos())
    }
    fn gradient(&self, x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(0.12 * (x / 0.1).cos(), -0.12 * (y / 0.1).sin())
    }
}

fn bench_tick<T: Terrain>(c: &mut Criterion, name: &str, terrain: &T) {
    let model = HexapodModel::phantomx();
    let controller = Controller::new(&model, ControllerConfig::default()).unwrap();
    let cmd = Command {
        twist: Twist::new(0.05, 0.0, 0.2),
        gait: GaitKind::Tripod.gait(),
        ..Command::default()
    };
    let mut data = controller.init(&cmd, terrain).unwrap();
    let feedback = Feedback::default();
    let input = TickInput {
        command: &cmd,
        feedback: &feedback,
        terrain,
        dt: 0.01,
    };
    // Past the acceleration ramp, into steady walking.
    for _ in 0..200 {
        controller.tick(&mut data, &input).unwrap();
    }
    c.bench_function(name, |b| {
        b.iter(|| controller.tick(&mut data, black_box(&input)).unwrap())
    });
}

/// The closed loop of Algorithm 1 on flat ground: valid feedback that tracks the targets,
/// so each tick also evaluates the dynamic model (56)-(57), (53) for the stance set and the
/// touchdown hypothesis of every lowering leg.
fn bench_closed_loop(c: &mut Criterion) {
    let model = HexapodModel::phantomx();
    let controller = Controller::new(
        &model,
        ControllerConfig {
            touchdown: Some(TouchdownConfig::default()),
            ..ControllerConfig::default()
        },
    )
    .unwrap();
    let cmd = Command {
        twist: Twist::new(0.05, 0.0, 0.2),
        gait: GaitKind::Tripod.gait(),
        ..Command::default()
    };
    let terrain = Flat::default();
    let mut data = controller.init(&cmd, &terrain).unwrap();
    let mut feedback = Feedback {
        valid: [true; 18],
        ..Feedback::default()
    };
    let tick = |data: &mut hexapod::core::ControllerData, feedback: &mut Feedback| {
        feedback.position = data.targets().position;
        if let Some(m) = data.model_torques() {
            feedback.load.copy_from_slice(m.tau.as_slice());
        }
        let input = TickInput {
            command: &cmd,
            feedback,
            terrain: &terrain,
            dt: 0.01,
        };
        controller.tick(data, black_box(&input)).unwrap();
    };
    for _ in 0..200 {
        tick(&mut data, &mut feedback);
    }
    c.bench_function("control_tick_closed_loop_flat", |b| {
        b.iter(|| tick(&mut data, &mut feedback))
    });
}

/// 18-joint IK alone, measured in the same run, so the tick can be read relative to it on
/// a loaded machine.
fn ik_reference(c: &mut Criterion) {
    let model = HexapodModel::phantomx();
    let q = model.neutral_joints();
    let feet = model
        .fk(&q)
        .map(|p| p + hexapod::core::Vector3::new(0.011, -0.007, 0.013));
    let mut out = q;
    c.bench_function("control_tick_ik_18_reference", |b| {
        b.iter(|| model.ik_into(black_box(&feet), &mut out).unwrap())
    });
}

fn control_tick(c: &mut Criterion) {
    bench_tick(c, "control_tick_flat", &Flat::default());
    bench_tick(c, "control_tick_sine", &Sine);
    bench_closed_loop(c);
    ik_reference(c);
}

criterion_group!(benches, control_tick);
criterion_main!(benches);
