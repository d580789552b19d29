//! Prints, per control tick of a scenario, one leg's planned and true foot and its joint
//! tracking: a tool to look inside a run.
//! `cargo run --release --example walk_debug -- scenarios/flat_walk.toml lf`

use hexapod::cli::sim::simulate;
use hexapod::core::LegId;
use hexapod::scenario::Scenario;
use std::sync::atomic::AtomicBool;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenarios/flat_walk.toml".to_owned());
    let leg: LegId = args
        .next()
        .as_deref()
        .unwrap_or("lf")
        .parse()
        .expect("leg name");
    let built = Scenario::load(&path)
        .and_then(|s| s.build())
        .expect("scenario");
    let log = std::env::temp_dir().join("walk_debug.mcap");
    let stop = AtomicBool::new(false);
    let i = leg.index();
    println!("t swing contact | planned x y z | true x y z | body x z | q_cmd-q_meas (mrad)");
    simulate(&built, &log, &stop, |v| {
        let Some(t) = v.truth else { return };
        let planned = v.data.locomotion().foot_world(leg);
        let q = v.data.joints()[leg].to_array();
        let e: Vec<String> = (0..3)
            .map(|j| format!("{:6.1}", (q[j] - v.feedback.position[3 * i + j]) * 1e3))
            .collect();
        println!(
            "{:5.2} {} {} | {:7.4} {:7.4} {:7.4} | {:7.4} {:7.4} {:7.4} | {:7.4} {:7.4} | {}",
            v.time,
            u8::from(v.data.leg_phase(leg).is_swing()),
            u8::from(t.contact[i]),
            planned.x,
            planned.y,
            planned.z,
            t.feet[i].x,
            t.feet[i].y,
            t.feet[i].z,
            t.body.translation.vector.x,
            t.body.translation.vector.z,
            e.join(" ")
        );
    })
    .expect("run");
}
