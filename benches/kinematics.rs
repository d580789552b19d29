//! Leg kinematics speed: 18-joint IK (eqs 2-7), 18-joint FK (38-40) and one Jacobian.

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod::core::{HexapodModel, LegId, Vector3};
use std::hint::black_box;

fn kinematics(c: &mut Criterion) {
    let model = HexapodModel::phantomx();
    let q = model.neutral_joints();
    // Feet slightly off neutral so the solver does real work.
    let feet = model.fk(&q).map(|p| p + Vector3::new(0.011, -0.007, 0.013));
    let mut out = q;
    c.bench_function("ik_18_joints", |b| {
        b.iter(|| model.ik_into(black_box(&feet), &mut out).unwrap())
    });
    c.bench_function("fk_18_joints", |b| b.iter(|| model.fk(black_box(&q))));
    c.bench_function("leg_jacobian", |b| {
        b.iter(|| model.leg_jacobian(black_box(LegId::LR), black_box(&q[LegId::LR])))
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
