//! The steppable run (`runtime::Run`) is the run loop: stepping it tick by tick gives the
//! metrics and final state of `runtime::run`, and the stop flag ends a run before its ticks.

use hexapod::runtime::{Run, RunOutcome, run};
use hexapod::scenario::{BuiltScenario, Scenario};
use hexapod_sim::SimPlatform;
use std::path::Path;
use std::sync::atomic::AtomicBool;

const SCENARIO: &str = r#"
name = "steps"
duration = 1.0
seed = 5

[command]
gait = "tripod"
vx = 0.05
start = 0.3
"#;

fn built() -> BuiltScenario {
    Scenario::from_toml(SCENARIO, Path::new("steps.toml"))
        .expect("scenario")
        .build()
        .expect("builds")
}

fn platform(b: &BuiltScenario) -> SimPlatform {
    SimPlatform::new(&b.model, &b.sim, &b.scene).expect("sim")
}

/// Everything but the wall-clock real-time factor.
fn same_run(a: &RunOutcome<SimPlatform>, b: &RunOutcome<SimPlatform>) {
    let (mut ma, mut mb) = (a.metrics.clone(), b.metrics.clone());
    ma.real_time_factor = 0.0;
    mb.real_time_factor = 0.0;
    assert_eq!(ma, mb);
    assert_eq!(a.ticks, b.ticks);
    assert_eq!(a.data.targets(), b.data.targets());
    assert_eq!(a.platform.motor_torques(), b.platform.motor_torques());
}

#[test]
fn stepping_tick_by_tick_equals_run() {
    let b = built();
    let stop = AtomicBool::new(false);
    let mut seen = Vec::new();
    let looped = run(
        b.run_parts(platform(&b), None).expect("parts"),
        &stop,
        |v| {
            seen.push(v.time);
        },
    )
    .expect("runs");
    let mut stepped = Run::new(b.run_parts(platform(&b), None).expect("parts")).expect("starts");
    assert_eq!(stepped.ticks_total(), 50);
    let mut times = Vec::new();
    while let Some(view) = stepped.step().expect("ticks") {
        times.push(view.time);
        assert!(view.truth.is_some());
    }
    assert!(stepped.is_over() && stepped.ticks_done() == 50);
    assert!(
        stepped.step().expect("over").is_none(),
        "no tick after the end"
    );
    assert_eq!(times, seen);
    let stepped = stepped.finish().expect("finishes");
    assert!(!stepped.interrupted && stepped.fault.is_none());
    same_run(&looped, &stepped);
    assert!(looped.metrics.distance > 0.01 && looped.metrics.touchdowns > 0);
}

#[test]
fn the_stop_flag_interrupts_before_the_next_tick() {
    let b = built();
    let stop = AtomicBool::new(true);
    let out = run(
        b.run_parts(platform(&b), None).expect("parts"),
        &stop,
        |_| panic!("no tick may run once stopped"),
    )
    .expect("runs");
    assert!(out.interrupted && out.ticks == 0);
    let mut r = Run::new(b.run_parts(platform(&b), None).expect("parts")).expect("starts");
    r.step().expect("tick").expect("a tick");
    r.interrupt();
    assert!(r.is_over() && r.step().expect("over").is_none());
    let out = r.finish().expect("finishes");
    assert!(out.interrupted && out.ticks == 1);
}
