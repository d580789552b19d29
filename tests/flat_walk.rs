//! Acceptance: walking on flat ground covers the commanded distance within 10 %, with stance
//! feet that stick (the simulator's friction holds them).

use hexapod::core::Vector3;
use hexapod::runtime::run;
use hexapod::scenario::Scenario;
use hexapod_sim::SimPlatform;
use std::sync::atomic::AtomicBool;

/// The reference flat walk (tripod, 50 mm/s), shortened to 1 s of standing and 4 s of walking.
fn short_flat_walk() -> Scenario {
    let mut s = Scenario::open("flat_walk").expect("flat_walk");
    s.duration = 5.0;
    s
}

#[test]
fn flat_walk_covers_the_commanded_distance_with_sticking_feet() {
    let built = short_flat_walk().build().expect("builds");
    let s = &built.scenario;
    let platform = SimPlatform::new(&built.model, &built.sim, &built.scene).expect("sim");
    // Per leg: the foot position and time 2 ticks into the current contact, and the latest.
    let mut first: [Option<(Vector3<f64>, f64)>; 6] = [None; 6];
    let mut last: [Option<(Vector3<f64>, f64)>; 6] = [None; 6];
    let mut ticks_in_contact = [0u32; 6];
    let (mut slid, mut stance_time, mut worst) = (0.0f64, 0.0f64, 0.0f64);
    let mut close = |f: &mut Option<(Vector3<f64>, f64)>, l: &mut Option<(Vector3<f64>, f64)>| {
        if let (Some((p0, t0)), Some((p1, t1))) = (*f, *l)
            && t1 - t0 > 0.1
        {
            let d = (p1 - p0).xy().norm();
            slid += d;
            stance_time += t1 - t0;
            worst = worst.max(d / (t1 - t0));
        }
        *f = None;
        *l = None;
    };
    let stop = AtomicBool::new(false);
    let out = run(
        built.run_parts(platform, None).expect("controller"),
        &stop,
        |v| {
            let Some(t) = v.truth else { return };
            for i in 0..6 {
                let stance = !v.data.leg_phase(hexapod::core::LegId::ALL[i]).is_swing();
                if stance && t.contact[i] && v.time > s.command.start {
                    ticks_in_contact[i] += 1;
                    // Skip the landing tick: measure from the second tick of the contact.
                    if ticks_in_contact[i] == 2 {
                        first[i] = Some((t.feet[i], v.time));
                    } else if ticks_in_contact[i] > 2 {
                        last[i] = Some((t.feet[i], v.time));
                    }
                } else {
                    ticks_in_contact[i] = 0;
                    close(&mut first[i], &mut last[i]);
                }
            }
        },
    )
    .expect("runs");
    for i in 0..6 {
        close(&mut first[i], &mut last[i]);
    }
    let m = &out.metrics;
    let creep = slid / stance_time;
    eprintln!(
        "distance ratio {:.3}, stance creep mean {:.2} mm/s worst {:.2} mm/s over {:.1} foot-s",
        m.distance_ratio,
        creep * 1e3,
        worst * 1e3,
        stance_time
    );
    assert!(
        stance_time > 6.0,
        "too little stance measured: {stance_time} s"
    );
    // Measured 3.3 mm/s mean, 5.2 mm/s worst (seed 1); before the coxa-CoM fix ~20 mm/s.
    assert!(creep < 4.0e-3, "stance feet creep {:.2} mm/s", creep * 1e3);
    assert!(
        worst < 8.0e-3,
        "a stance foot crept {:.2} mm/s",
        worst * 1e3
    );
    assert!(
        (m.distance_ratio - 1.0).abs() < 0.1,
        "travelled / commanded = {:.3}",
        m.distance_ratio
    );
    assert_eq!(m.falls, 0);
}
