//! Shared helpers of the simulation tests.

#![allow(dead_code)]

use hexapod_core::{HexapodModel, JointTargets, Platform};
use hexapod_sim::{Scene, SimConfig, SimPlatform};
use std::time::Instant;

/// Control period of the tests' run loop (s): 50 Hz, as on the real robot.
pub const CONTROL_DT: f64 = 0.02;

/// A PhantomX commanded to hold its neutral stance.
pub fn standing(config: &SimConfig, scene: &Scene) -> (HexapodModel, SimPlatform) {
    let model = HexapodModel::phantomx();
    let mut sim = SimPlatform::new(&model, config, scene).expect("simulator builds");
    let targets = JointTargets {
        position: model.neutral_joints().to_array(),
        ..JointTargets::default()
    };
    sim.write(&targets).expect("neutral stance is writable");
    (model, sim)
}

/// Runs the read → advance loop for `seconds`, returning the wall-clock real-time factor.
pub fn run(sim: &mut SimPlatform, seconds: f64) -> f64 {
    let start = Instant::now();
    for _ in 0..(seconds / CONTROL_DT).round() as usize {
        sim.read().expect("read");
        sim.advance(CONTROL_DT).expect("advance");
    }
    seconds / start.elapsed().as_secs_f64()
}
