//! Steps the standing PhantomX for 2 s at 1 kHz physics and prints the real-time factor.
//!
//! `cargo run --release -p hexapod-sim --example stand_rtf`

use hexapod_core::{HexapodModel, Platform};
use hexapod_sim::{Scene, SimConfig, SimPlatform};
use std::time::Instant;

fn main() -> Result<(), hexapod_sim::SimError> {
    let model = HexapodModel::phantomx();
    let config = SimConfig::default();
    let mut sim = SimPlatform::new(&model, &config, &Scene::flat())?;
    let seconds = 2.0;
    let control_dt = 0.02;
    let start = Instant::now();
    for _ in 0..(seconds / control_dt) as usize {
        let _ = sim.read()?;
        sim.advance(control_dt)?;
    }
    let wall = start.elapsed().as_secs_f64();
    let pose = sim.world().body_pose();
    println!(
        "simulated {seconds} s at {} Hz physics in {wall:.3} s wall: real-time factor {:.1}x",
        config.physics_rate,
        seconds / wall
    );
    println!(
        "body height {:.4} m, roll {:.3e} rad, pitch {:.3e} rad",
        pose.x_b[2],
        pose.roll(),
        pose.pitch()
    );
    let feet = sim.world().feet();
    let fz: f64 = feet.0.iter().map(|f| f.force.z).sum();
    println!(
        "sum of foot forces z {:.3} N vs weight {:.3} N",
        fz,
        sim.world().total_mass() * 9.81
    );
    for (leg, f) in feet.iter() {
        println!(
            "{leg}: pos {:?} contact {} force {:?}",
            f.position.as_slice(),
            f.in_contact,
            f.force.as_slice()
        );
    }
    Ok(())
}
