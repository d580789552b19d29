//! Speed of the dynamic model (paper eqs 53, 56-57): one tick's τ_a, τ_b and (53) for a
//! tripod stance, and Algorithm 1's six hypothetical-touchdown variants.

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod::core::dynamics::{DynamicsData, DynamicsModel, Motion, State};
use hexapod::core::{HexapodModel, LegId, PerLeg};
use nalgebra::{SVector, Vector6};
use std::hint::black_box;

/// A walking state: neutral joints with a small offset, body moving and tilted.
fn walking_state(model: &HexapodModel) -> State {
    let q = SVector::<f64, 18>::from(model.neutral_joints().to_array());
    State {
        body: Motion {
            q: Vector6::new(0.02, -0.01, 0.1, 0.05, -0.04, 0.3),
            qd: Vector6::new(0.1, 0.02, 0.0, 0.1, -0.05, 0.2),
            qdd: Vector6::new(0.5, -0.2, 0.1, 0.3, 0.2, -0.4),
        },
        joints: Motion {
            q: q + SVector::from_fn(|i, _| 0.05 * ((i as f64) * 0.7).sin()),
            qd: SVector::from_fn(|i, _| 0.8 * ((i as f64) * 1.3).cos()),
            qdd: SVector::from_fn(|i, _| 3.0 * ((i as f64) * 0.9).sin()),
        },
    }
}

fn dynamics(c: &mut Criterion) {
    let robot = HexapodModel::phantomx();
    let model = DynamicsModel::new(&robot);
    let mut data = DynamicsData::new(&model);
    let state = walking_state(&robot);
    let tripod = PerLeg([true, false, true, false, true, false]);

    c.bench_function("dynamics/update (tau_a, tau_b: 56-57)", |b| {
        b.iter(|| {
            data.update(&model, black_box(&state)).expect("finite");
        })
    });
    c.bench_function("dynamics/tau tripod (update + 53)", |b| {
        b.iter(|| {
            data.update(&model, black_box(&state)).expect("finite");
            black_box(data.torques(black_box(&tripod)).expect("tripod").tau)
        })
    });
    data.update(&model, &state).expect("finite");
    c.bench_function("dynamics/53 only, tripod (cached tau_a, tau_b)", |b| {
        b.iter(|| black_box(data.torques(black_box(&tripod)).expect("tripod").tau))
    });
    c.bench_function("dynamics/six touchdown variants (Algorithm 1)", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for leg in LegId::ALL {
                sum += data.touchdown(black_box(&tripod), leg).expect("stance").tau[0];
            }
            black_box(sum)
        })
    });
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
