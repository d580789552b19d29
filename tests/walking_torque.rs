//! Acceptance (§III-B, Fig. 12): on the flat walk the servo-deflection model follows the
//! simulated servo torques of the right-front leg through stance, lift-off, swing and
//! landing, where (53) and the compliant model, which know only the stance set, do not
//! correlate. Thresholds: RMS error femur ≤ 0.11 N·m, tibia ≤ 0.125 N·m, correlation ≥ 0.8.

use hexapod::experiment::{TorqueComparison, TraceRecorder};
use hexapod::runtime::run;
use hexapod::scenario::Scenario;
use hexapod_sim::SimPlatform;
use std::sync::atomic::AtomicBool;

#[test]
fn deflection_model_follows_the_walking_servos() {
    // 1 s of standing and 4 s of walking (ten tripod cycles).
    let mut s = Scenario::open("flat_walk").expect("flat_walk");
    s.duration = 5.0;
    let built = s.build().expect("builds");
    let platform = SimPlatform::new(&built.model, &built.sim, &built.scene).expect("sim");
    let mut rec = TraceRecorder::default();
    let stop = AtomicBool::new(false);
    run(
        built.run_parts(platform, None).expect("controller"),
        &stop,
        |v| rec.push(v),
    )
    .expect("run");
    let c = TorqueComparison::from_trace(&rec.finish(), built.scenario.command.start)
        .expect("model torques");
    assert!(c.samples >= 190, "{}", c.samples);
    let (femur, tibia) = (1, 2);
    let d = &c.deflection;
    eprintln!(
        "deflection {d:?}\ncompliant {:?}\n(53) {:?}",
        c.compliant, c.paper
    );
    assert!(d.rms_error[femur] <= 0.11, "femur {}", d.rms_error[femur]);
    assert!(d.rms_error[tibia] <= 0.125, "tibia {}", d.rms_error[tibia]);
    assert!(
        d.correlation[femur] >= 0.8,
        "femur {}",
        d.correlation[femur]
    );
    assert!(
        d.correlation[tibia] >= 0.8,
        "tibia {}",
        d.correlation[tibia]
    );
    // The stance-set models miss lift-off, swing and landing (10 s walk: correlation 0.74, 0.75).
    assert!(c.compliant.correlation[femur] < 0.8 && c.compliant.correlation[tibia] < 0.8);
}
