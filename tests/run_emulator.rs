//! `hexapod run` against the AX-12A emulator on a pty: it stands up, walks, sits and
//! switches torque off; a servo alarm and a lost servo stop the gait and sit; the MCAP log
//! reads back. Serialised: pty pairs are not thread-safe.
//!
//! Reply timeouts: a reply that comes is taken at once, so a wide margin costs nothing until a
//! servo is really lost, and on a loaded 2-core machine a healthy reply can wait for a CPU:
//! beside two busy loops and a parallel compile the emulator's replies took 0.9 ms median,
//! 9-23 ms at the 99th percentile, 100-190 ms at the 99.9th and up to 1.8 s. With the 10 ms
//! default margin such a wait was a retry, three in one tick a "lost" servo, and the test
//! outcome a race against the scheduler. Runs without a lost servo use [`MARGIN`] (no
//! healthy reply is that late; the CLI run the 1 s a config file allows); runs that lose one
//! on purpose use [`LOST_MARGIN`] and assert
//! only what a healthy servo's single late reply cannot change (the fault policy needs
//! several consecutive misses, every read and readback is retried).

use hexapod::core::gait::GaitKind;
use hexapod::core::terrain::TerrainDesc;
use hexapod::core::{HexapodModel, LegId, Twist};
use hexapod::hardware::{
    HardwareRun, RunPlan, SETTLE_MARGIN, SIT_HEIGHT, Walk, run_hardware, sitting_pose,
};
use hexapod_dxl::ax12;
use hexapod_dxl::config::PHANTOMX_IDS;
use hexapod_dxl::config::joint_name;
use hexapod_dxl::emulator::EmulatedServo;
use hexapod_dxl::protocol1::{ErrorBits, Frame, Instruction};
use hexapod_dxl::{Emulator, EmulatorHandle, EmulatorOptions, FaultPolicy, RobotConfig};
use serde_json::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

#[path = "support/log_events.rs"]
mod log_events;
use log_events::log_messages;

static PTY: Mutex<()> = Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    PTY.lock().unwrap_or_else(|p| p.into_inner())
}

const RATE: f64 = 50.0;

/// Reply-timeout margin of runs where every servo stays (see the module docs).
const MARGIN: Duration = Duration::from_secs(10);
/// Reply-timeout margin of runs that lose a servo on purpose: each of its misses costs it.
/// Also the largest margin a config file takes, for the CLI runs.
const LOST_MARGIN: Duration = Duration::from_secs(1);

/// The stock robot on the emulator's port, with the reply-timeout `margin`.
fn config_with(emu: &EmulatorHandle, margin: Duration) -> RobotConfig {
    let mut c = RobotConfig::phantomx(emu.port_name());
    c.bus.timeout_margin = margin;
    c
}

/// The stock robot on the emulator's port, every servo staying.
fn config(emu: &EmulatorHandle) -> RobotConfig {
    config_with(emu, MARGIN)
}

/// A config file for the CLI runs: the emulator's port and the reply-timeout `margin`.
fn config_file(emu: &EmulatorHandle, dir: &Path, margin: Duration) -> PathBuf {
    let path = dir.join("robot.toml");
    std::fs::write(
        &path,
        format!(
            "port = \"{}\"\n[bus]\ntimeout_margin_ms = {}\n",
            emu.port_name(),
            margin.as_millis()
        ),
    )
    .unwrap();
    path
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hexapod-run-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn hardware_run(config: RobotConfig, duration: Option<f64>, log: PathBuf) -> HardwareRun {
    HardwareRun {
        stand_time: 1.0,
        sit_time: 1.0,
        ..HardwareRun::new(
            config,
            RunPlan::Walk(Walk::tripod(Twist::new(0.04, 0.0, 0.0), duration)),
            log,
        )
    }
}

/// The emulated servo of joint `k` (stock IDs): its angle (rad, model = servo convention of
/// the uncalibrated config) and torque state.
fn servo_state(emu: &EmulatorHandle, id: u8) -> (f64, bool) {
    let e = emu.lock();
    let s = e.servo(id).expect("servo present");
    (
        (s.position() - f64::from(ax12::CENTRE_TICKS)) * ax12::RAD_PER_TICK,
        s.torque_on(),
    )
}

/// Direction reversals of a sampled signal, ignoring wiggles below `band`.
fn reversals(x: &[f64], band: f64) -> usize {
    let mut n = 0;
    let mut dir = 0i8;
    let mut anchor = x[0];
    for &v in x {
        let d = v - anchor;
        if d.abs() < band {
            continue;
        }
        let s = if d > 0.0 { 1 } else { -1 };
        if dir != 0 && s != dir {
            n += 1;
        }
        dir = s;
        anchor = v;
    }
    n
}

#[test]
fn stands_walks_sits_and_logs_on_the_emulator() {
    let _g = serial();
    let emu = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    let model = HexapodModel::phantomx();
    let neutral = model.neutral_joints().to_array();
    let sit = sitting_pose(&model, SIT_HEIGHT).unwrap();
    let log = out_dir("walk").join("run.mcap");
    let walk = 2.5;
    let run = hardware_run(config(&emu), Some(walk), log.clone());
    let stop = AtomicBool::new(false);
    let mut first: Option<[f64; 18]> = None;
    let mut coxa: Vec<f64> = Vec::new();
    let mut torque_on_while_walking = true;
    let mut stats = Vec::new();
    let report = run_hardware(&run, &stop, |v| {
        first.get_or_insert(v.feedback.position);
        stats.push(emu.stats());
        coxa.push(servo_state(&emu, PHANTOMX_IDS[0]).0);
        torque_on_while_walking &= PHANTOMX_IDS.iter().all(|&id| servo_state(&emu, id).1);
    })
    .expect("run");

    // Stood up: the emulated servos reached the neutral stance.
    let first = first.unwrap();
    for k in 0..18 {
        assert!(
            (first[k] - neutral[k]).abs() < 0.03,
            "joint {k}: {} vs neutral {}",
            first[k],
            neutral[k]
        );
    }
    assert!(report.stand_error < 0.03, "{}", report.stand_error);
    // The controller's first (standing) target is the safe-start pose.
    assert!(report.first_step < 1e-9, "{}", report.first_step);
    assert!(torque_on_while_walking);

    // Walked: the loop ran walk + one tripod cycle; the LF coxa swung back and forth once
    // per cycle (0.392 s): ≥ 2 reversals per cycle over the 2.5 s walk, tens of mrad apart.
    let cycle = GaitKind::Tripod.gait().cycle_time();
    // Walk + one tripod cycle + the ticks that the stop still needed to set the last feet
    // down (the extra cycle ends on a gait-table step, not on a tick).
    assert!(report.settle.standing, "{:?}", report.settle);
    assert!(report.settle.ticks <= 3, "{:?}", report.settle);
    assert_eq!(
        report.ticks,
        ((walk + cycle) * RATE).round() as u64 + 2 + report.settle.ticks
    );
    assert_eq!(report.stopped_by, "duration");
    assert!(report.fault.is_none());
    let range = coxa.iter().cloned().fold(f64::MIN, f64::max)
        - coxa.iter().cloned().fold(f64::MAX, f64::min);
    assert!(range > 0.05, "LF coxa range {range} rad");
    let cycles = walk / cycle;
    let rev = reversals(&coxa, 0.01);
    assert!(
        rev as f64 >= 2.0 * cycles.floor() - 2.0,
        "{rev} reversals in {cycles:.1} cycles"
    );
    assert!(report.clamps.is_empty(), "{:?}", report.clamps);
    assert_eq!(report.ik_failures, 0);

    // One tick on the wire: 98-byte SYNC_WRITE + 18 × (8 + 12)-byte READs = 458 bytes,
    // 4.58 ms at 1 Mbps (10 bits per byte), no retries.
    let t = report.traffic;
    assert_eq!(t.ticks, report.ticks);
    assert_eq!(
        t.retries, 0,
        "with a {MARGIN:?} margin every reply comes in time"
    );
    assert_eq!((t.min_bytes, t.max_bytes), (458, 458));
    assert_eq!(t.mean_packets, 19.0);
    assert!((t.wire_time - 4.58e-3).abs() < 1e-9);
    // The emulator's model of the same ticks: 458 bytes = 4.58 ms of wire time, and 18
    // replies each 22 µs firmware + 500 µs Return Delay Time (factory RDT 250) late. Replies
    // are synchronous, so their counts between two observer calls are exact; the tick's
    // SYNC_WRITE may still be in the pty when the observer runs after an overrun, so the
    // instruction bytes are exact to one 98-byte packet.
    let (a, b) = (stats[0], stats[stats.len() - 1]);
    let n = (stats.len() - 1) as u64;
    let latency = (b.reply_latency - a.reply_latency).as_secs_f64() / n as f64;
    let rx = (b.rx_bytes - a.rx_bytes) as i64;
    assert!((latency - 18.0 * 522e-6).abs() < 1e-6, "{latency}");
    assert_eq!(b.tx_bytes - a.tx_bytes, n * 18 * 12);
    assert!((rx - (n * (98 + 18 * 8)) as i64).abs() <= 98, "{rx}");
    let bytes = rx as u64 + (b.tx_bytes - a.tx_bytes);
    let wire = (b.wire_time - a.wire_time).as_secs_f64();
    assert!(
        (wire - bytes as f64 * 10e-6).abs() < 1e-6,
        "modelled wire time {wire}"
    );
    let wire = wire / n as f64;
    eprintln!("walk report: {report:?}\nmodelled per tick: wire {wire} s, replies {latency} s");

    // Sat down and went limp: torque off read back from all 18, the servos at the sitting pose.
    assert_eq!(report.torque_off, 18);
    assert!(report.torque_unconfirmed.is_empty());
    for (k, &id) in PHANTOMX_IDS.iter().enumerate() {
        let (q, on) = servo_state(&emu, id);
        assert!(!on, "servo {id} still has torque");
        assert!(
            (q - sit[k]).abs() < 0.03,
            "joint {k}: {q} vs sit {}",
            sit[k]
        );
    }

    // The log: one /joint_states and /tf per tick, the URDF attached.
    let bytes = std::fs::read(&report.log).expect("log");
    let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
    assert_eq!(summary.attachment_indexes[0].name, "robot.urdf");
    let mut counts: HashMap<String, u64> = HashMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        *counts.entry(m.unwrap().channel.topic.clone()).or_default() += 1;
    }
    assert_eq!(counts["/joint_states"], report.ticks);
    assert_eq!(counts["/tf"], report.ticks);
    assert_eq!(counts["/terrain"], 1);
}

#[test]
fn an_overheating_servo_stops_the_gait_and_sits() {
    let _g = serial();
    let emu = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    let sit = sitting_pose(&HexapodModel::phantomx(), SIT_HEIGHT).unwrap();
    let run = hardware_run(config(&emu), None, out_dir("alarm").join("run.mcap"));
    let stop = AtomicBool::new(false);
    let rm_femur = PHANTOMX_IDS[13];
    let mut injected_at = None;
    let report = run_hardware(&run, &stop, |v| {
        if v.time >= 1.0 && injected_at.is_none() {
            injected_at = Some(v.time);
            let mut e = emu.lock();
            e.servo_mut(rm_femur)
                .unwrap()
                .inject_alarm(ErrorBits(ErrorBits::OVERHEATING));
        }
        if v.time > 5.0 {
            stop.store(true, Ordering::Relaxed); // a guard: the fault must end the run first
        }
    })
    .expect("run");
    assert_eq!(report.stopped_by, "fault");
    let fault = report.fault.as_deref().unwrap();
    assert!(fault.contains("rm.femur"), "{fault}");
    assert!(fault.to_lowercase().contains("overheat"), "{fault}");
    // The fault is seen by the next read: one tick after the injection. The RM leg was in
    // stance then, so the other legs still set their feet down before the sit.
    assert_eq!(report.settle.skipped, None);
    assert!(
        report.settle.standing && report.settle.ticks > 0,
        "{:?}",
        report.settle
    );
    assert_eq!(
        report.ticks,
        (injected_at.unwrap() * RATE).round() as u64 + report.settle.ticks
    );
    assert_eq!(report.torque_off, 18);
    for (k, &id) in PHANTOMX_IDS.iter().enumerate() {
        let (q, on) = servo_state(&emu, id);
        assert!(!on, "servo {id} still has torque");
        if id != rm_femur {
            assert!(
                (q - sit[k]).abs() < 0.03,
                "joint {k}: {q} vs sit {}",
                sit[k]
            );
        }
    }
    assert!(report.reset_servo.is_none());
    // The log says why the run stopped, then how the stop began.
    let logs = log_messages(&report.log);
    assert_eq!(logs.len(), 2, "{logs:?}");
    assert!(
        logs[0].contains("platform fault: servo 16 (rm.femur): alarm overheating"),
        "{logs:?}"
    );
    let settled = format!(
        "stop: every leg in stance after {} ticks",
        report.settle.ticks
    );
    assert!(logs[1].contains(&settled), "{logs:?}");
}

#[test]
fn the_stop_flag_ends_the_walk_and_sits() {
    let _g = serial();
    let emu = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    let run = hardware_run(config(&emu), None, out_dir("stop").join("run.mcap"));
    let stop = AtomicBool::new(false);
    let mut swinging_at_stop = 0;
    let mut last_swinging = usize::MAX;
    let report = run_hardware(&run, &stop, |v| {
        let swinging = LegId::ALL
            .into_iter()
            .filter(|&l| v.data.leg_phase(l).is_swing())
            .count();
        if v.time >= 1.0 && !stop.load(Ordering::Relaxed) {
            stop.store(true, Ordering::Relaxed); // what the Ctrl-C handler does
            swinging_at_stop = swinging;
        }
        last_swinging = swinging;
    })
    .expect("run");
    assert_eq!(report.stopped_by, "interrupt");
    // Stopped mid-stride at 1 s (tick 50, a tripod has three feet up), then the feet were
    // set down within one cycle and the margin before the sit: the last tick had none up.
    assert_eq!(swinging_at_stop, 3);
    assert!(report.settle.standing, "{:?}", report.settle);
    assert_eq!(last_swinging, 0);
    let bound = ((GaitKind::Tripod.gait().cycle_time() + SETTLE_MARGIN) * RATE).ceil() as u64;
    assert!(
        report.settle.ticks > 0 && report.settle.ticks <= bound,
        "{:?}",
        report.settle
    );
    assert_eq!(report.ticks, 50 + report.settle.ticks);
    assert_eq!(report.torque_off, 18);
    for &id in &PHANTOMX_IDS {
        assert!(!servo_state(&emu, id).1, "servo {id} still has torque");
    }
    let logs = log_messages(&report.log);
    assert!(
        logs.iter().any(|m| m.contains(&format!(
            "stop: every leg in stance after {} ticks; sitting down",
            report.settle.ticks
        ))),
        "{logs:?}"
    );
}

/// The `run` metadata of the log at `path`.
fn run_metadata(path: &Path) -> std::collections::BTreeMap<String, String> {
    let bytes = std::fs::read(path).expect("log");
    let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
    let index = summary
        .metadata_indexes
        .iter()
        .find(|m| m.name == "run")
        .expect("run metadata");
    mcap::read::metadata(&bytes, index).unwrap().metadata
}

/// The safe start stands the robot on the believed terrain: on a 0.2 rad ramp starting under the body the servos
/// reach the controller's initial stance (not the flat one), so the first tick asks for no
/// step.
#[test]
fn the_safe_start_stands_on_the_believed_terrain() {
    let _g = serial();
    let emu = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    let mut run = hardware_run(config(&emu), Some(0.2), out_dir("ramp").join("run.mcap"));
    let ramp: TerrainDesc =
        toml::from_str("type = \"ramp\"\nangle = 0.2\nstart = [0.0, 0.0]\ndirection = 0.0\n")
            .unwrap();
    let RunPlan::Walk(w) = &mut run.plan else {
        unreachable!()
    };
    w.terrain = ramp.build_in(Path::new(".")).unwrap();
    w.twist = Twist::default();
    let parts = run.plan.clone();
    let stop = AtomicBool::new(false);
    let mut first: Option<[f64; 18]> = None;
    let report = run_hardware(&run, &stop, |v| {
        first.get_or_insert(v.feedback.position);
    })
    .expect("run");
    // The controller's own initial stance on the ramp, from the library function.
    let target = hexapod::hardware::stand_up_target(&parts.run_parts(None).unwrap()).unwrap();
    let neutral = HexapodModel::phantomx().neutral_joints().to_array();
    let offset = (0..18)
        .map(|k| (target[k] - neutral[k]).abs())
        .fold(0.0, f64::max);
    assert!(offset > 0.05, "the ramp moves the stance by {offset} rad");
    assert!((report.stand_offset - offset).abs() < 1e-12);
    let first = first.unwrap();
    for k in 0..18 {
        assert!(
            (first[k] - target[k]).abs() < 0.03,
            "joint {k}: {} vs the controller's {}",
            first[k],
            target[k]
        );
    }
    assert!(report.stand_error < 0.03, "{}", report.stand_error);
    assert!(report.first_step < 1e-9, "{}", report.first_step);
}

#[test]
fn clamped_targets_are_counted_per_joint_and_never_exceed_the_limit() {
    let _g = serial();
    let emu = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    let mut config = config(&emu);
    // The walking LF coxa swings tens of mrad about 0: a ±20 mrad limit clamps it.
    config.joints[0].min = -0.02;
    config.joints[0].max = 0.02;
    let run = hardware_run(config, Some(1.0), out_dir("clamp").join("run.mcap"));
    let stop = AtomicBool::new(false);
    let mut widest: f64 = 0.0;
    let report = run_hardware(&run, &stop, |_| {
        widest = widest.max(servo_state(&emu, PHANTOMX_IDS[0]).0.abs());
    })
    .expect("run");
    assert_eq!(report.clamps.len(), 1, "{:?}", report.clamps);
    let c = &report.clamps[0];
    assert_eq!(c.joint, "lf.coxa");
    assert!(c.count > 5 && c.count <= report.ticks, "{c:?}");
    assert!(c.worst > 0.01, "{c:?}");
    assert!(
        widest <= 0.02 + ax12::RAD_PER_TICK,
        "LF coxa reached {widest} rad"
    );
    // Logged once per clamping episode: at least one warning naming the joint, at most one
    // per clamped tick.
    let warnings: Vec<String> = log_messages(&report.log)
        .into_iter()
        .filter(|m| m.contains("targets clamped into the joint limits: lf.coxa by"))
        .collect();
    assert!(
        !warnings.is_empty() && warnings.len() as u64 <= c.count,
        "{warnings:?}"
    );
}

/// `hexapod run --scenario flat_walk --controller closed_loop`: the scenario's command and the
/// closed loop drive the robot; the report and the log's metadata name both, and the stop
/// set every foot down before the sit.
#[test]
fn cli_runs_a_scenario_with_the_closed_loop_and_sets_the_feet_down() {
    let _g = serial();
    let args = [
        "--scenario",
        "flat_walk",
        "--controller",
        "closed_loop",
        "--duration",
        "1.7",
    ];
    let (_emu, out, v) = cli_run("scenario", &args);
    assert_eq!(v["scenario"], "flat_walk");
    assert_eq!(v["controller"], "closed_loop");
    assert_eq!(v["pacing"], "real_time");
    assert_eq!(v["stopped_by"], "duration");
    // flat_walk stands 1 s, then walks: 1.7 s at its 50 Hz, ending mid-stride, so the stop
    // had feet to set down.
    let settle = v["settle"]["ticks"].as_u64().unwrap();
    assert_eq!(v["settle"]["standing"], true, "{v}");
    assert!(settle > 0, "{v}");
    assert_eq!(v["ticks"].as_u64().unwrap(), 85 + settle);
    assert_eq!(v["torque_off"], 18);
    let meta = run_metadata(&out.join("run.mcap"));
    assert_eq!(meta["controller"], "closed_loop");
    assert_eq!(meta["scenario"], "flat_walk");
    assert_eq!(meta["platform"], "dynamixel");
    assert!(meta["scenario_toml"].contains("vx = 0.05"));
    let logs = log_messages(&out.join("run.mcap"));
    assert!(
        logs.iter()
            .any(|m| m.contains(&format!("stop: every leg in stance after {settle} ticks"))),
        "{logs:?}"
    );
}

#[test]
fn a_servo_reset_to_id_1_is_found_after_it_is_lost() {
    let _g = serial();
    // The common setup: LF coxa renumbered 1 → 19 (as Phoenix does, to spot a servo reset to ID 1).
    let mut ids = PHANTOMX_IDS;
    ids[0] = 19;
    let servos = ids
        .iter()
        .map(|&id| EmulatedServo::new(id, ax12::CENTRE_TICKS))
        .collect();
    let emu = EmulatorHandle::spawn(Emulator::new(servos, EmulatorOptions::default())).unwrap();
    let mut config = config_with(&emu, LOST_MARGIN);
    config.joints[0].id = 19;
    let run = hardware_run(config, Some(3.0), out_dir("reset").join("run.mcap"));
    let stop = AtomicBool::new(false);
    let mut done = false;
    let report = run_hardware(&run, &stop, |v| {
        if v.time >= 0.5 && !done {
            done = true;
            // A brown-out reset: the servo comes back with the factory ID 1.
            let mut e = emu.lock();
            let old = e.remove_servo(19).unwrap();
            e.add_servo(EmulatedServo::new(1, old.position().round() as u16));
        }
    })
    .expect("run");
    assert_eq!(report.stopped_by, "fault");
    let fault = report.fault.as_deref().unwrap();
    assert!(
        fault.contains("servo 19 (lf.coxa)") && fault.contains("no reply"),
        "{fault}"
    );
    // Lost at 0.5 s (tick 25): counted lost at its third missed read.
    let missed = FaultPolicy::default().missed_reads;
    assert_eq!(report.ticks, 25 + u64::from(missed) - 1);
    let reset = report.reset_servo.expect("reset servo detected");
    assert_eq!(reset.lost, vec!["lf.coxa".to_owned()]);
    assert!(!reset.collision);
    assert_eq!(report.torque_off, 17);
    assert_eq!(report.torque_unconfirmed, vec!["lf.coxa".to_owned()]);
    for &id in &ids[1..] {
        assert!(!servo_state(&emu, id).1, "servo {id} still has torque");
    }
}

fn hexapod(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .output()
        .expect("hexapod runs")
}

/// `hexapod run --json` with `extra` arguments on a fresh emulator (0.5 s stand and sit,
/// artifacts in `out_dir(name)`), which must succeed: the emulator, the output directory and
/// the JSON report.
fn cli_run(name: &str, extra: &[&str]) -> (EmulatorHandle, PathBuf, Value) {
    let emu = EmulatorHandle::spawn(Emulator::phantomx(EmulatorOptions::default())).unwrap();
    let out = out_dir(name);
    let cfg = config_file(&emu, &out, LOST_MARGIN);
    let (cfg, dir) = (cfg.to_str().unwrap(), out.to_str().unwrap());
    let mut args = vec!["run", "--config", cfg, "--stand-time", "0.5"];
    args.extend(["--sit-time", "0.5", "--json", "--out", dir]);
    args.extend(extra);
    let o = hexapod(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).expect("JSON report");
    (emu, out, v)
}

#[test]
fn cli_runs_on_the_emulator_port_and_reports_json() {
    let _g = serial();
    let (emu, out, v) = cli_run("cli", &["--duration", "1"]);
    assert_eq!(v["stopped_by"], "duration");
    assert_eq!(v["torque_off"], 18);
    assert_eq!(v["traffic"]["min_bytes"], 458);
    assert!(out.join("run.mcap").exists() && out.join("report.json").exists());
    for &id in &PHANTOMX_IDS {
        assert!(!servo_state(&emu, id).1);
    }
}

#[test]
fn cli_fails_with_a_json_error_on_a_missing_port() {
    let o = hexapod(&["run", "--port", "/nonexistent", "--out", "/tmp/unused"]);
    assert!(!o.status.success());
    let v: Value = serde_json::from_slice(&o.stdout).expect("JSON error on stdout");
    assert_eq!(v["error"]["kind"], "io", "{v}");
    let msg = v["error"]["message"].as_str().unwrap();
    assert!(msg.contains("/nonexistent"), "{msg}");
}

#[test]
fn cli_requires_a_port_or_a_config() {
    let o = hexapod(&["run"]);
    assert!(!o.status.success());
    let v: Value = serde_json::from_slice(&o.stdout).expect("JSON error on stdout");
    assert_eq!(v["error"]["kind"], "invalid_input", "{v}");
}

#[test]
fn cli_rejects_a_bad_terrain_file_naming_the_field() {
    let dir = out_dir("terrain");
    let path = dir.join("bad.toml");
    std::fs::write(&path, "type = \"ramp\"\nangel = 0.2\n").unwrap();
    let o = hexapod(&[
        "run",
        "--port",
        "/nonexistent",
        "--terrain",
        path.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let v: Value = serde_json::from_slice(&o.stdout).expect("JSON error on stdout");
    assert_eq!(v["error"]["kind"], "invalid_input", "{v}");
    let msg = v["error"]["message"].as_str().unwrap();
    assert!(msg.contains("angel") && msg.contains("--terrain"), "{msg}");
}

/// The goal SYNC_WRITEs (address 30, goal + moving speed per servo) the emulator received:
/// per packet, (ID, goal ticks, moving speed raw) of each entry.
type GoalPackets = Arc<Mutex<Vec<Vec<(u8, u16, u16)>>>>;

/// An emulator that records every goal SYNC_WRITE and unplugs servo `victim` right after
/// the `after`-th one (a servo dying between two control ticks).
fn dying_servo_emulator(victim: u8, after: usize) -> (EmulatorHandle, GoalPackets) {
    let packets: GoalPackets = Arc::default();
    let log = Arc::clone(&packets);
    let tap = move |f: &Frame, servos: &mut Vec<EmulatedServo>| {
        let p = f.params();
        if f.instruction() != Some(Instruction::SyncWrite) || p[..2] != [30, 4] {
            return;
        }
        let entries = p[2..]
            .chunks_exact(5)
            .map(|e| {
                let goal = u16::from_le_bytes([e[1], e[2]]);
                (e[0], goal, u16::from_le_bytes([e[3], e[4]]))
            })
            .collect();
        let mut log = log.lock().unwrap();
        log.push(entries);
        if log.len() == after {
            servos.retain(|s| s.id() != victim);
        }
    };
    let emu = Emulator::phantomx(EmulatorOptions::default()).with_tap(Box::new(tap));
    (EmulatorHandle::spawn(emu).unwrap(), packets)
}

#[test]
fn a_servo_dying_mid_walk_sits_the_others_slowly_and_exits_naming_it() {
    let _g = serial();
    let rm_femur = 13;
    let victim = PHANTOMX_IDS[rm_femur];
    // Safe start: 1 + 50 waypoints (1 s at 50 Hz); the servo dies after loop tick 49.
    let (stand_writes, died_after) = (51, 50);
    let (emu, packets) = dying_servo_emulator(victim, stand_writes + died_after);
    let out = out_dir("dying");
    let cfg = config_file(&emu, &out, LOST_MARGIN);
    let o = hexapod(&[
        "run",
        "--config",
        cfg.to_str().unwrap(),
        "--duration",
        "3",
        "--stand-time",
        "1",
        "--sit-time",
        "1",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    // The exit: non-zero, a servo_fault error naming the servo's ID and joint.
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8(o.stdout).unwrap();
    let err: Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(err["error"]["kind"], "servo_fault", "{err}");
    let msg = err["error"]["message"].as_str().unwrap();
    assert_eq!(
        msg,
        "servo 16 (rm.femur): 3 consecutive missed reads, last: no reply (lost servo)"
    );
    let report = &err["error"]; // the report, flattened into the error
    assert_eq!(
        report["faulty_servos"],
        serde_json::json!([{"id": 16, "joint": "rm.femur"}])
    );
    // Lost from tick 50 on, counted lost at its third missed read (tick 52), which ends the
    // loop before that tick's write.
    let missed = 3; // the documented FaultPolicy default
    let ticks = died_after as u64 + missed - 1;
    assert_eq!(report["ticks"], ticks);
    assert_eq!(report["stopped_by"], "fault");
    assert_eq!(report["torque_off"], 17);
    assert_eq!(
        report["torque_unconfirmed"],
        serde_json::json!(["rm.femur"])
    );

    // The sit: every goal packet after the loop's last write, for the 17 others.
    let packets = packets.lock().unwrap().clone();
    let last_walk = stand_writes + ticks as usize;
    let sit_packets = &packets[last_walk - 1..];
    let model = HexapodModel::phantomx();
    let sit = sitting_pose(&model, SIT_HEIGHT).unwrap();
    let ticks_of = |q: f64| ax12::rad_to_ticks(q).unwrap();
    let limits = RobotConfig::phantomx("unused")
        .joints
        .map(|j| (j.min, j.max));
    // The documented bound of the fault sit: 1 rad/s per joint, so at most 20 mrad (4 ticks,
    // +1 for rounding) per 50 Hz waypoint.
    let sit_speed = 1.0;
    let max_step = (sit_speed / RATE / ax12::RAD_PER_TICK).ceil() as u16 + 1;
    let max_speed = ax12::rad_s_to_moving_speed(sit_speed).unwrap();
    let index = |id: u8| PHANTOMX_IDS.iter().position(|&x| x == id).unwrap();
    let mut travel: f64 = 0.0;
    for w in sit_packets.windows(2) {
        for (&(id, prev, _), &(id2, goal, speed)) in w[0].iter().zip(&w[1]) {
            assert_eq!(id, id2);
            let k = index(id);
            let (lo, hi) = limits[k];
            assert!(
                (ticks_of(lo)..=ticks_of(hi)).contains(&goal),
                "{} goal {goal} outside the limits",
                joint_name(k)
            );
            assert!(
                prev.abs_diff(goal) <= max_step,
                "{}: goal jumped {prev} -> {goal}",
                joint_name(k)
            );
            // Moving Speed 0 would mean "as fast as possible".
            assert!(
                (1..=max_speed).contains(&speed),
                "{}: speed {speed}",
                joint_name(k)
            );
        }
    }
    // The first sit packet repeats the last walking goals (no jump at the fault), the last
    // one is the sitting pose.
    let goals = |p: &[(u8, u16, u16)]| p.iter().map(|&(id, g, _)| (id, g)).collect::<Vec<_>>();
    assert_eq!(goals(&sit_packets[1]), goals(&sit_packets[0]));
    for &(id, goal, _) in sit_packets.last().unwrap() {
        let k = index(id);
        assert_eq!(goal, ticks_of(sit[k]), "{}", joint_name(k));
        let start = sit_packets[0][k].1;
        travel = travel.max(f64::from(start.abs_diff(goal)) * ax12::RAD_PER_TICK);
    }
    // Its length: 1 s, or longer so that no joint exceeds the sit speed (smoothstep peak
    // 1.5 × travel / time), in 50 Hz waypoints; ±1 for the travel rounded to ticks.
    let sit_time = f64::max(1.0, 1.5 * travel / sit_speed);
    let waypoints = sit_packets.len() as f64 - 2.0;
    assert!(
        (waypoints - (sit_time * RATE).ceil()).abs() <= 1.0,
        "{waypoints} waypoints for a {sit_time:.2} s sit"
    );
    eprintln!(
        "fault after {missed} missed reads; sit {sit_time:.2} s ({waypoints} waypoints), \
         largest travel {travel:.3} rad"
    );

    // The others sat down and went limp; the fault is in the log.
    for (k, &id) in PHANTOMX_IDS
        .iter()
        .enumerate()
        .filter(|&(_, &id)| id != victim)
    {
        let (q, on) = servo_state(&emu, id);
        assert!(!on, "servo {id} still has torque");
        assert!(
            (q - sit[k]).abs() < 0.03,
            "{}: {q} vs sit {}",
            joint_name(k),
            sit[k]
        );
    }
    let logs = log_messages(&out.join("run.mcap"));
    assert_eq!(logs.len(), 2, "{logs:?}");
    assert!(
        logs[0].contains(&format!("platform fault: {msg}")),
        "{}",
        logs[0]
    );
    // A lost servo's leg cannot be trusted to set its foot down: straight to the slow sit.
    let refused = format!(
        "stop: feet not set down before sitting: {} does not answer",
        joint_name(PHANTOMX_IDS.iter().position(|&id| id == victim).unwrap())
    );
    assert!(logs[1].contains(&refused), "{logs:?}");
}

#[test]
fn cli_checks_the_port_before_creating_the_output_directory() {
    let _g = serial();
    let base = out_dir("port-check");
    // Not a serial port at all, and a pty with no servo on it.
    let emu = EmulatorHandle::spawn(Emulator::new(Vec::new(), EmulatorOptions::default())).unwrap();
    for (port, kind) in [("/dev/null", "io"), (emu.port_name(), "missing_servos")] {
        let out = base.join(kind).join("run");
        let o = hexapod(&["run", "--port", port, "--out", out.to_str().unwrap()]);
        assert!(!o.status.success());
        let v: Value = serde_json::from_slice(&o.stdout).expect("JSON error on stdout");
        assert_eq!(v["error"]["kind"], kind, "{v}");
        assert!(!out.exists(), "{} was created", out.display());
        assert!(!base.join(kind).exists(), "its parent was created");
    }
}

#[test]
fn cli_reads_the_urdf_before_the_port_and_names_it() {
    let dir = out_dir("urdf");
    let path = dir.join("broken.urdf");
    std::fs::write(&path, "<robot name=\"x\"></robot>\n").unwrap();
    for scenario in [None, Some("flat_walk")] {
        let mut args = vec![
            "run",
            "--port",
            "/nonexistent",
            "--urdf",
            path.to_str().unwrap(),
        ];
        args.extend(scenario.map(|s| ["--scenario", s]).into_iter().flatten());
        let o = hexapod(&args);
        assert!(!o.status.success());
        let v: Value = serde_json::from_slice(&o.stdout).expect("JSON error on stdout");
        let msg = v["error"]["message"].as_str().unwrap();
        assert!(msg.contains("broken.urdf"), "{scenario:?}: {msg}");
        assert!(!msg.contains("/nonexistent"), "{scenario:?}: {msg}");
    }
}
