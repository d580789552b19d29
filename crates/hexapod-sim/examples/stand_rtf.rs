//! Steps the standing PhantomX and prints the real-time factor at 1 kHz physics.
//!
//! `cargo run --release -p hexapod-sim --example stand_rtf [seconds] [pgs_iterations]`
//!
//! Prints the wall-clock factor and, on Linux, the factor over the thread's own CPU time
//! (`/proc/thread-self/schedstat`), which is what one dedicated core would give on a loaded
//! machine.

use hexapod_core::{HexapodModel, JointTargets, Platform};
use hexapod_sim::world::GRAVITY;
use hexapod_sim::{Scene, SimConfig, SimPlatform};
use std::time::Instant;

/// CPU time of this thread (s), if the kernel reports it.
fn thread_cpu_time() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn main() -> Result<(), hexapod_sim::SimError> {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(2.0);
    let mut config = SimConfig::default();
    if let Some(p) = args.next().and_then(|a| a.parse().ok()) {
        config.pgs_iterations = p;
    }
    let model = HexapodModel::phantomx();
    let mut sim = SimPlatform::new(&model, &config, &Scene::flat())?;
    sim.write(&JointTargets {
        position: model.neutral_joints().to_array(),
        ..JointTargets::default()
    })?;
    let control_dt = 0.02;
    let (wall0, cpu0) = (Instant::now(), thread_cpu_time());
    for _ in 0..(seconds / control_dt).round() as usize {
        let _ = sim.read()?;
        sim.advance(control_dt)?;
    }
    let wall = wall0.elapsed().as_secs_f64();
    println!(
        "{seconds} s simulated at {} Hz physics ({} PGS sweeps): wall {wall:.3} s, \
         real-time factor {:.1}x",
        config.physics_rate,
        config.pgs_iterations,
        seconds / wall
    );
    if let (Some(a), Some(b)) = (cpu0, thread_cpu_time()) {
        println!(
            "thread CPU {:.3} s: one-core real-time factor {:.1}x",
            b - a,
            seconds / (b - a)
        );
    }
    let pose = sim.world().body_pose();
    let fz: f64 = sim.world().feet().0.iter().map(|f| f.force.z).sum();
    println!(
        "body height {:.4} m, roll {:.1e} rad, pitch {:.1e} rad; Σ foot Fz {:.2} N vs weight {:.2} N",
        pose.x_b[2],
        pose.roll(),
        pose.pitch(),
        fz,
        sim.world().total_mass() * GRAVITY
    );
    Ok(())
}
