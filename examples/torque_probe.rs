//! Prints, per control tick of a scenario, the right-front leg's torques as CSV: simulated
//! servo output, the three stance-force models, τ_a, and the servo's inputs (goal, measured
//! angle and speed, sensed load). A tool to look inside the Fig. 12 comparison.
//! `cargo run --release --example torque_probe -- scenarios/flat_walk.toml > probe.csv`

use hexapod::cli::sim::simulate;
use hexapod::core::LegId;
use hexapod::scenario::Scenario;
use std::sync::atomic::AtomicBool;

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenarios/flat_walk.toml".to_owned());
    let built = Scenario::load(&path)
        .and_then(|s| s.build())
        .expect("scenario");
    let log = std::env::temp_dir().join("torque_probe.mcap");
    let stop = AtomicBool::new(false);
    let i = 3 * LegId::RF.index();
    let mut last_sim: Option<[f64; 18]> = None;
    let mut last_contact = [false; 6];
    let mut goals_prev: Option<[f64; 18]> = None;
    println!(
        "t,swing,progress,contact,sim0,sim1,sim2,pap0,pap1,pap2,com0,com1,com2,def0,def1,def2,ta0,ta1,ta2,goal0,goal1,goal2,q0,q1,q2,qd0,qd1,qd2,load0,load1,load2"
    );
    simulate(&built, &log, &stop, |v| {
        let Some(t) = v.truth else { return };
        let phase = v.data.leg_phase(LegId::RF);
        let progress = match phase {
            hexapod::core::gait::LegPhase::Swing(s) => s.progress(),
            _ => -1.0,
        };
        let pap = v.data.model_torques().map(|m| m.tau);
        let com = v.data.compliant_torques().map(|m| m.tau);
        let def = v.data.deflection_torques().map(|m| m.tau);
        let ta = v.data.dynamics().tau_a();
        if let (Some(s), Some(p), Some(c), Some(d), Some(g)) = (last_sim, pap, com, def, goals_prev)
        {
            let mut row = vec![
                format!("{:.3}", v.time),
                format!("{}", u8::from(phase.is_swing())),
                format!("{progress:.3}"),
                format!("{}", u8::from(last_contact[LegId::RF.index()])),
            ];
            for arr in [
                &s[..],
                p.as_slice(),
                c.as_slice(),
                d.as_slice(),
                ta.as_slice(),
                &g[..],
            ] {
                for j in 0..3 {
                    row.push(format!("{:.6}", arr[i + j]));
                }
            }
            for arr in [&v.feedback.position, &v.feedback.velocity, &v.feedback.load] {
                for j in 0..3 {
                    row.push(format!("{:.6}", arr[i + j]));
                }
            }
            println!("{}", row.join(","));
        }
        last_sim = Some(t.motor_torque);
        last_contact = t.contact;
        goals_prev = Some(v.data.joints().to_array());
    })
    .expect("run");
}
