//! Terrain fit (paper §II-B): one solve per tick of the Fig. 6 walk on the sinusoid
//! terrain, warm-started from the previous tick, for the fast solver and the paper's.
//!
//! Before timing, the whole walk is solved once per solver and its iteration statistics are
//! printed, so the iteration figures and the times come from the same run.

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod::cli::terrain_fit::{Stats, Walk, run_walk};
use hexapod_core::HexapodModel;
use hexapod_core::terrain::{Sine, Terrain};
use hexapod_core::terrain_fit::{FastParams, FitMode, PaperParams, Solver, TerrainFit, TrPose};
use std::hint::black_box;

/// The Fig. 6 walk: 0.05 m/s, 0.02 rad/s, 50 Hz, 60 s.
fn poses() -> Vec<TrPose> {
    Walk {
        pose: TrPose {
            height: 0.1,
            ..TrPose::default()
        },
        speed: 0.05,
        yaw_rate: 0.02,
        dt: 0.02,
    }
    .take(3000)
    .collect()
}

fn bench(c: &mut Criterion) {
    let model = HexapodModel::phantomx();
    let sine = Sine::default();
    let poses = poses();
    let mut group = c.benchmark_group("terrain_fit_sine_walk");
    for solver in [
        Solver::Fast(FastParams::default()),
        Solver::Paper(PaperParams::default()),
    ] {
        let new_fit = || TerrainFit::for_model(&model, FitMode::Full, solver).unwrap();
        let mut fit = new_fit();
        let ticks = run_walk(&mut fit, &sine, poses.iter().copied());
        let s = Stats::of(solver.name(), &ticks);
        eprintln!(
            "{}: {} ticks, converged {:.1}%, iterations median {} mean {:.2} p95 {} max {}, rms shoulder error {:.3} mm",
            s.solver,
            s.ticks,
            100.0 * s.converged as f64 / s.ticks as f64,
            s.quantile(0.5),
            s.mean,
            s.quantile(0.95),
            s.quantile(1.0),
            s.rms_error * 1e3
        );
        // Time one solve per tick, cycling through the walk with the warm start carried over
        // (restarting from the first tick's state at the wrap-around).
        let mut fit = new_fit();
        let first = fit.solve(&sine, &poses[0]).pose;
        let mut i = 1;
        group.bench_function(format!("{}_solve", solver.name()), |b| {
            b.iter(|| {
                let r = fit.solve(black_box(&sine), black_box(&poses[i]));
                i += 1;
                if i == poses.len() {
                    i = 1;
                    fit.reset(first);
                }
                r
            })
        });
    }
    // Calibration for a loaded machine: the terrain work of one linearisation (six
    // height-and-gradient evaluations of the sine).
    let pts: Vec<(f64, f64)> = model
        .shoulders()
        .0
        .iter()
        .map(|p| (p.x + 0.3, p.y - 0.1))
        .collect();
    group.bench_function("sine_height_gradient_x6", |b| {
        b.iter(|| {
            pts.iter()
                .map(|&(x, y)| black_box(&sine).height_gradient(x, y).0)
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
