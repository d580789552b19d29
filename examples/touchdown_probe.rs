//! Prints, per control tick of a scenario, one leg's closed-loop state (Algorithm 1): swing
//! progress, contact state, evidence, sensed and model torques, and the simulator's contact
//! truth; then the metrics and the closed loop's event counts. A tool to tune
//! `TouchdownConfig`; it starts from the scenario's `[controller.touchdown]` when the scenario's
//! mode is `closed_loop`, else from the defaults.
//! `cargo run --release --example touchdown_probe -- scenarios/flat_walk.toml rf closed`
//! With `TD_ALL` set it prints every leg's state, the body tilt and the sensed ground
//! offset instead; with `TD_HOLDS`, each stance or held foot's body-relative height error
//! (believed minus true, mm), which is what tilts the body; with `TD_FOOT`, the leg's true
//! foot position (mm), its contact and normal force (N) beside its evidence and sensed loads;
//! with `TD_HELD`, every held foot's true position and goal (world, mm): where feet are
//! stopped (on a block's top, its edge or corner); with `TD_DET`, the decision windows
//! (`hexapod::experiment::DetectionScore`) that scored a false or missed contact, tick by
//! tick with the foot's true contact force (`TD_DET=all`: every window).

use hexapod::core::touchdown::{FootContact, TouchdownConfig};
use hexapod::core::{Controller, ControllerConfig, LegId, Vector3};
use hexapod::runtime;
use hexapod::scenario::Scenario;
use hexapod_sim::SimPlatform;
use std::sync::atomic::AtomicBool;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenarios/flat_walk.toml".to_owned());
    let leg: LegId = args
        .next()
        .as_deref()
        .unwrap_or("rf")
        .parse()
        .expect("leg name");
    let closed = args.next().as_deref() != Some("stock");
    let built = Scenario::load(&path)
        .and_then(|s| s.build())
        .expect("scenario");
    let platform = SimPlatform::new(&built.model, &built.sim, &built.scene).expect("sim");
    let mut parts = built.run_parts(platform, None).expect("parts");
    let scenario_touchdown = parts.controller.config().touchdown;
    parts.controller = Controller::new(
        &built.model,
        ControllerConfig {
            touchdown: closed.then(|| {
                // Tuning overrides: TD_THRESHOLD, TD_LOAD_NOISE, TD_SEARCH_SPEED.
                let env = |k: &str, d: f64| {
                    std::env::var(k)
                        .ok()
                        .and_then(|v| v.parse().ok())
                        .unwrap_or(d)
                };
                // The scenario's settings (`[controller.touchdown]`), else the defaults.
                let d = scenario_touchdown.unwrap_or_default();
                TouchdownConfig {
                    threshold: env("TD_THRESHOLD", d.threshold),
                    load_noise: env("TD_LOAD_NOISE", d.load_noise),
                    search_speed: env("TD_SEARCH_SPEED", d.search_speed),
                    ..d
                }
            }),
            ..*parts.controller.config()
        },
    )
    .expect("controller");
    let i = leg.index();
    println!(
        "t progress state llr frac sep | sensed φ ψ | model φ ψ | contact waiting | true − planned body x, z (mm)"
    );
    let det = std::env::var("TD_DET").is_ok();
    let mut recorder = hexapod::experiment::TraceRecorder::default();
    // Per tick after the first (as the recorder's detection samples): time and each leg's
    // state, with the contact force of the measurement the tick decided on.
    let mut ticks: Vec<(f64, [LegSample; 6])> = Vec::new();
    let mut last_force: Option<[Vector3<f64>; 6]> = None;
    let out = runtime::run(parts, &AtomicBool::new(false), |v| {
        let Some(t) = v.truth else { return };
        if det {
            recorder.push(v);
            let cl = v.data.closed_loop().copied().unwrap_or_default();
            if let Some(force) = last_force {
                let legs = std::array::from_fn(|k| {
                    let l = LegId::ALL[k];
                    let td = cl.leg(l);
                    LegSample {
                        tag: contact_tag(td.contact),
                        force: force[k],
                        evidence: td.evidence,
                        progress: match v.data.leg_phase(l) {
                            hexapod::core::gait::LegPhase::Swing(s) => s.progress(),
                            hexapod::core::gait::LegPhase::Stance => -1.0,
                        },
                        foot_z: t.feet[k].z,
                        depth: match td.contact {
                            FootContact::Searching { depth, .. } => Some(depth),
                            _ => None,
                        },
                        goal_z: v.data.locomotion().foot_world(l).z,
                    }
                });
                ticks.push((v.time, legs));
            }
            last_force = Some(t.foot_force);
            return;
        }
        let closed_loop = v.data.closed_loop().copied().unwrap_or_default();
        let td = *closed_loop.leg(leg);
        let progress = match v.data.leg_phase(leg) {
            hexapod::core::gait::LegPhase::Swing(s) => s.progress(),
            hexapod::core::gait::LegPhase::Stance => -1.0,
        };
        let model = v
            .data
            .model_torques()
            .map_or([f64::NAN; 2], |m| [m.tau[3 * i + 1], m.tau[3 * i + 2]]);
        if std::env::var("TD_HOLDS").is_ok() {
            // Body-relative height error of every stance/held foot's believed point (mm):
            // (believed foot − believed body) − (true foot − true body), world z.
            let bb = v.data.locomotion().t_gb().translation.vector.z;
            let tb = t.body.translation.vector.z;
            let errs: Vec<String> = LegId::ALL
                .iter()
                .map(|&l| {
                    let c = closed_loop.leg(l).contact;
                    if !matches!(c, FootContact::Stance | FootContact::Held) {
                        return "   .  ".to_owned();
                    }
                    let tag = contact_tag(c);
                    let e = (v.data.locomotion().foot_world(l).z - bb) - (t.feet[l.index()].z - tb);
                    format!("{tag}{:+5.1}", e * 1e3)
                })
                .collect();
            let (r, p, _) = t.body.rotation.euler_angles();
            println!("{:5.2} r {:+5.2} p {:+5.2} | {}", v.time, r.to_degrees(), p.to_degrees(), errs.join(" "));
            return;
        }
        if std::env::var("TD_FOOT").is_ok() {
            let f = t.feet[i];
            println!(
                "{:5.2} {:?} llr {:7.2} frac {:5.2} | true foot {:6.1} {:6.1} {:6.1} contact {} N {:5.2} | sensed {:6.3} {:6.3} {:6.3}",
                v.time, td.contact, td.evidence.llr, td.evidence.load_fraction,
                f.x * 1e3, f.y * 1e3, f.z * 1e3, u8::from(t.contact[i]), t.normal_force[i],
                v.feedback.load[3 * i], v.feedback.load[3 * i + 1], v.feedback.load[3 * i + 2],
            );
            return;
        }
        if std::env::var("TD_HELD").is_ok() {
            for l in LegId::ALL {
                let c = closed_loop.leg(l).contact;
                if c == FootContact::Held {
                    let f = t.feet[l.index()];
                    let g = v.data.locomotion().foot_world(l);
                    println!("{:5.2} {} held true {:6.1} {:6.1} {:6.1} goal {:6.1} {:6.1} {:6.1}", v.time, l.name(), f.x*1e3, f.y*1e3, f.z*1e3, g.x*1e3, g.y*1e3, g.z*1e3);
                }
            }
            return;
        }
        if std::env::var("TD_ALL").is_ok() {
            let (r, p, _) = t.body.rotation.euler_angles();
            let states: Vec<String> = LegId::ALL
                .iter()
                .map(|&l| {
                    let c = contact_tag(closed_loop.leg(l).contact);
                    let f = t.feet[l.index()];
                    format!("{c}{}{:+5.1}", u8::from(t.contact[l.index()]), (f.z - v.data.locomotion().foot_world(l).z) * 1e3)
                })
                .collect();
            println!(
                "{:5.2} roll {:+5.2} pitch {:+5.2} off {:+5.1} bz {:5.1}/{:5.1} | {}",
                v.time,
                r.to_degrees(),
                p.to_degrees(),
                closed_loop.ground_offset() * 1e3,
                v.data.locomotion().t_gb().translation.vector.z * 1e3,
                t.body.translation.vector.z * 1e3,
                states.join(" ")
            );
            return;
        }
        println!(
            "{:5.2} {:5.2} {:?} {:7.2} {:5.2} {:5.1} | {:6.3} {:6.3} | {:6.3} {:6.3} | {} {:5.2} {} | {:6.1} {:6.1}",
            v.time,
            progress,
            td.contact,
            td.evidence.llr,
            td.evidence.load_fraction,
            td.evidence.separation,
            v.feedback.load[3 * i + 1],
            v.feedback.load[3 * i + 2],
            model[0],
            model[1],
            u8::from(t.contact[i]),
            t.normal_force[i],
            u8::from(v.data.waiting()),
            (t.body.translation.vector.x - v.data.locomotion().t_gb().translation.vector.x) * 1e3,
            (t.body.translation.vector.z - v.data.locomotion().t_gb().translation.vector.z) * 1e3,
        );
    })
    .expect("run");
    if det {
        print_detection_windows(&recorder.finish(), &ticks);
    }
    println!("{}", out.metrics.table());
    println!("{:?}", out.data.closed_loop().map(|c| *c.counts()));
    let planned = out.data.locomotion().t_gb().translation.vector;
    let truth = out.platform.world().body_pose().isometry.translation.vector;
    println!("body planned {planned:?}\nbody true    {truth:?}");
}

/// One leg in one tick, for `TD_DET`.
#[derive(Clone, Copy)]
struct LegSample {
    tag: &'static str,
    /// The contact force on the foot at the tick's measurement (N, world).
    force: Vector3<f64>,
    evidence: hexapod::core::touchdown::Evidence,
    progress: f64,
    /// True foot height (m).
    foot_z: f64,
    /// Search depth (m), while searching.
    depth: Option<f64>,
    /// The endpoint's goal height (m, world).
    goal_z: f64,
}

/// Every decision window with a misclassified sample (`TD_DET=all`: every window), one line
/// per sample: time, FP / FN, state, declared / truth / link, the foot's contact force
/// (magnitude, vertical, horizontal: N), llr, load fraction, progress, true foot height,
/// search depth and goal height (mm), and the horizontal force the sensed loads show
/// (`Evidence::tangential`, N) beside the true one.
fn print_detection_windows(trace: &hexapod::experiment::RunTrace, ticks: &[(f64, [LegSample; 6])]) {
    let all = std::env::var("TD_DET").as_deref() == Ok("all");
    let n = trace.detection.len().min(ticks.len());
    for (k, leg) in LegId::ALL.into_iter().enumerate() {
        let mut window: Vec<usize> = Vec::new();
        for j in 0..n {
            let s = trace.detection[j][k];
            if !s.window {
                window.clear();
                continue;
            }
            window.push(j);
            if !s.landed {
                continue;
            }
            let wrong =
                |i: &usize| trace.detection[*i][k].declared != trace.detection[*i][k].contact;
            let errors = window.iter().filter(|i| wrong(i)).count();
            if errors > 0 || all {
                println!(
                    "EVENT {} {:.2} errors {errors}",
                    leg.name(),
                    ticks[window[0]].0
                );
                for &i in &window {
                    let s = trace.detection[i][k];
                    let (time, legs) = &ticks[i];
                    let c = legs[k];
                    let mark = match (s.declared, s.contact) {
                        (true, false) => "FP",
                        (false, true) => "FN",
                        _ => "  ",
                    };
                    println!(
                        "  {time:5.2} {mark} {} d{} c{} l{} N {:6.3} Fz {:6.3} Fh {:6.3} llr {:7.2} frac {:5.2} p {:5.2} z {:6.1} depth {:4.1} goal {:6.1} est Fh {:6.3}",
                        c.tag,
                        u8::from(s.declared),
                        u8::from(s.contact),
                        u8::from(s.link),
                        c.force.norm(),
                        c.force.z,
                        c.force.xy().norm(),
                        c.evidence.llr,
                        c.evidence.load_fraction,
                        c.progress,
                        c.foot_z * 1e3,
                        c.depth.map_or(f64::NAN, |d| d * 1e3),
                        c.goal_z * 1e3,
                        c.evidence.tangential,
                    );
                }
            }
            window.clear();
        }
    }
}

/// One letter per closed-loop foot state: Stance, sWing, lowering, Held, searching (?).
fn contact_tag(c: FootContact) -> &'static str {
    match c {
        FootContact::Stance => "S",
        FootContact::Swing => "w",
        FootContact::Lowering => "l",
        FootContact::Held => "H",
        FootContact::Searching { .. } => "?",
    }
}
