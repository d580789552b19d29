//! The physics-backed servo bus in lock step, driven by `DxlPlatform` over its pty: the
//! simulated joints reach a goal pose sent over the bus, Present Load is the simulated motor
//! torque in AX-12A load units, and each goal SYNC_WRITE is exactly one control period of
//! simulated time. Serialised: pty pairs are not thread-safe. Reply timeouts are wide (see
//! `run_emulator.rs`): a reply that comes is taken at once, and in lock step the first READ
//! after a goal write waits for one period of physics.

use hexapod::physics_bus::{Pacing, PhysicsBus, PhysicsBusOptions};
use hexapod::scenario::Scenario;
use hexapod_core::{JointTargets, Platform};
use hexapod_dxl::ax12;
use hexapod_dxl::{DxlPlatform, RobotConfig};
use serde_json::Value;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::Duration;

static PTY: Mutex<()> = Mutex::new(());

/// Control ticks (goal writes) of the pose test.
const TICKS: u64 = 40;
/// flat_walk's control period (s): 50 Hz.
const PERIOD: f64 = 0.02;

fn serial() -> std::sync::MutexGuard<'static, ()> {
    PTY.lock().unwrap_or_else(|p| p.into_inner())
}

/// A calibrated robot: right legs' servos reversed, every servo offset by a few ticks, so the
/// test sees the bus undo the calibration the driver applies.
fn calibrated(port: &str) -> RobotConfig {
    let mut c = RobotConfig::phantomx(port);
    for (k, j) in c.joints.iter_mut().enumerate() {
        j.direction = if k >= 9 { -1.0 } else { 1.0 };
        j.offset = (k % 3) as f64 * 3.0 * ax12::RAD_PER_TICK;
    }
    c.bus.timeout_margin = Duration::from_secs(10);
    c
}

/// Present Load units (signed) of a torque (N·m) at the AX-12A's full scale.
fn load_units(torque: f64) -> f64 {
    torque / ax12::STALL_TORQUE * f64::from(ax12::MAGNITUDE_MASK)
}

#[test]
fn lock_step_reaches_the_goal_reports_the_motor_torque_and_counts_periods() {
    let _g = serial();
    let mut built = Scenario::open("flat_walk").unwrap().build().unwrap();
    // Noise-free Present Load, so the reported load is the motor torque's conversion alone.
    built.sim.servo.load_noise_std = 0.0;
    let log = std::env::temp_dir().join(format!("hexapod-physbus-{}.mcap", std::process::id()));
    let bus = PhysicsBus::spawn(
        &built,
        PhysicsBusOptions {
            pacing: Pacing::LockStep { period: None },
            robot: calibrated(""),
            log: Some(log.clone()),
            ..PhysicsBusOptions::default()
        },
    )
    .unwrap();
    let config = calibrated(bus.port_name());
    let mut platform = DxlPlatform::open(config).unwrap();
    let start = platform.read().unwrap();
    let spawn = bus.state();
    assert!(start.valid.iter().all(|v| *v));
    for k in 0..18 {
        // The client reads the simulated joints through the inverse calibration.
        assert!(
            (start.position[k] - spawn.joints[k]).abs() <= ax12::RAD_PER_TICK,
            "joint {k}: read {} vs simulated {}",
            start.position[k],
            spawn.joints[k]
        );
    }
    // Lift the body: every femur 0.1 rad further down, every tibia 0.05 rad.
    let mut goal = JointTargets {
        position: start.position,
        speed: [1.0; 18],
        ..JointTargets::default()
    };
    for leg in 0..6 {
        goal.position[3 * leg + 1] += 0.1;
        goal.position[3 * leg + 2] += 0.05;
    }
    let mut fb = start;
    for _ in 0..TICKS {
        platform.write(&goal).unwrap();
        fb = platform.read().unwrap();
    }
    let end = bus.state();
    // (c) N goal writes advanced simulated time by exactly N periods.
    assert_eq!(end.goal_writes, TICKS);
    assert!(
        (end.time - TICKS as f64 * PERIOD).abs() < 1e-9,
        "simulated {} s after {TICKS} goal writes",
        end.time
    );
    // (a) The simulated joints reached the goal.
    for k in 0..18 {
        let err = end.joints[k] - goal.position[k];
        // The compliance sag under the body's weight is 1-7 ticks (0.036 rad at most).
        assert!(err.abs() < 0.05, "joint {k}: {err:+.4} rad from the goal");
    }
    // (b) Present Load is the motor torque in load units, within one unit: in the servo's
    // own direction on the wire, in the model's after the driver's calibration.
    let robot = calibrated("");
    for k in 0..18 {
        let torque = end.truth.motor_torque[k];
        let raw = bus
            .emulator()
            .lock()
            .servo(robot.joints[k].id)
            .unwrap()
            .get(&ax12::PRESENT_LOAD);
        let wire = f64::from(ax12::signed_from_direction(raw));
        let servo_frame = load_units(robot.joints[k].direction * torque);
        assert!(
            (wire - servo_frame).abs() <= 1.0,
            "joint {k}: Present Load {wire} vs simulated {servo_frame:.1} units"
        );
        let (reported, simulated) = (load_units(fb.load[k]), load_units(torque));
        assert!(
            (reported - simulated).abs() <= 1.0,
            "joint {k}: read {reported:.1} vs simulated {simulated:.1} units"
        );
    }
    let femur_load = (0..6)
        .map(|l| load_units(fb.load[3 * l + 1]).abs())
        .fold(0.0, f64::max);
    assert!(femur_load > 20.0, "femur load {femur_load:.1} units");
    // Switching every servo off releases the bus; the metrics cover the simulated time.
    assert!(!bus.released());
    goal.enabled = [false; 18];
    platform.write(&goal).unwrap();
    // A READ is answered after the SYNC_WRITE before it was executed.
    platform.read().unwrap();
    assert!(bus.released());
    let (metrics, written) = bus.finish().unwrap();
    assert!(
        (metrics.duration - TICKS as f64 * PERIOD).abs() < 1e-9,
        "{metrics:?}"
    );
    assert_eq!(metrics.falls, 0);
    assert_eq!(written.as_deref(), Some(log.as_path()));
    assert!(std::fs::metadata(&log).unwrap().len() > 1000);
    let _ = std::fs::remove_file(&log);
}

/// In real time the world goes on after the client switches every servo off: the unpowered
/// robot slumps onto its body. The metrics cover the client's drive only, so that is not a
/// fall (it was one before, in every `hexapod dxl emulate` run's metrics.json).
#[test]
fn a_released_robot_slumping_onto_its_body_is_not_a_fall() {
    let _g = serial();
    let built = Scenario::open("flat_walk").unwrap().build().unwrap();
    let bus = PhysicsBus::spawn(&built, PhysicsBusOptions::default()).unwrap();
    let mut config = RobotConfig::phantomx(bus.port_name());
    config.bus.timeout_margin = Duration::from_secs(10);
    let mut platform = DxlPlatform::open(config).unwrap();
    let start = platform.read().unwrap();
    let mut hold = JointTargets {
        position: start.position,
        ..JointTargets::default()
    };
    for _ in 0..10 {
        platform.write(&hold).unwrap();
        platform.read().unwrap();
    }
    assert!(!bus.state().truth.body_contact, "held up while driven");
    hold.enabled = [false; 18];
    platform.write(&hold).unwrap();
    platform.read().unwrap();
    assert!(bus.released());
    // Wait (simulated time, however slow the machine) until the body has lain on the ground
    // for a few control periods.
    let released_at = bus.state().time;
    let mut landed = None;
    while landed.is_none_or(|t| bus.state().time < t + 0.1) {
        let now = bus.state();
        assert!(
            now.time < released_at + 5.0,
            "the unpowered robot never slumped"
        );
        if now.truth.body_contact && landed.is_none() {
            landed = Some(now.time);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let (metrics, _) = bus.finish().unwrap();
    assert_eq!(metrics.falls, 0, "{metrics:?}");
    assert!(
        metrics.duration > 0.0 && metrics.duration <= released_at + 1e-9,
        "the metrics end at the release (t = {released_at:.3} s): {metrics:?}"
    );
}

/// `hexapod dxl emulate --scenario flat_walk --lock-step` end to end: it prints its port,
/// serves a client's goal writes, and when the client switches every servo off it writes
/// metrics.json (the simulated time of the writes) and the MCAP log, and exits 0.
/// A child process killed if the test fails before it exits.
struct Reaped(std::process::Child);

impl Drop for Reaped {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// `hexapod dxl emulate --scenario flat_walk --lock-step --out DIR`: the process, its stdout
/// lines after the first, and the first (the port line).
fn emulate(
    out: &std::path::Path,
) -> (
    Reaped,
    std::io::Lines<BufReader<std::process::ChildStdout>>,
    Value,
) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args([
            "dxl",
            "emulate",
            "--scenario",
            "flat_walk",
            "--lock-step",
            "--out",
        ])
        .arg(out)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first: Value = serde_json::from_str(&lines.next().unwrap().unwrap()).unwrap();
    (Reaped(child), lines, first)
}

#[test]
fn cli_emulate_a_scenario_in_lock_step() {
    let _g = serial();
    let dir = std::env::temp_dir().join(format!("hexapod-physbus-cli-{}", std::process::id()));
    let (mut child, mut lines, first) = emulate(&dir);
    let port = first["port"].as_str().unwrap().to_owned();
    assert_eq!(first["lock_step"], Value::Bool(true));
    let mut config = RobotConfig::phantomx(&port);
    config.bus.timeout_margin = Duration::from_secs(10);
    let mut platform = DxlPlatform::open(config).unwrap();
    let fb = platform.read().unwrap();
    let mut targets = JointTargets {
        position: fb.position,
        speed: [1.0; 18],
        ..JointTargets::default()
    };
    for _ in 0..10 {
        platform.write(&targets).unwrap();
        platform.read().unwrap();
    }
    targets.enabled = [false; 18];
    platform.write(&targets).unwrap();
    let report: Value = serde_json::from_str(&lines.next().unwrap().unwrap()).unwrap();
    assert!(child.0.wait().unwrap().success());
    let file: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(file, report);
    assert_eq!(report["goal_writes"], 10);
    let duration = report["metrics"]["duration"].as_f64().unwrap();
    assert!((duration - 10.0 * PERIOD).abs() < 1e-9, "{report}");
    assert!(std::fs::metadata(dir.join("flat_walk.mcap")).unwrap().len() > 1000);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The controller's feedback over the bus is the pure simulation's, bit for bit: positions,
/// speeds and loads (with the seeded load noise, drawn once per reading on both paths) and
/// hence the joint targets, tick by tick (closed loop, 2 s of the obstacle course).
#[test]
fn over_the_bus_the_controller_sees_exactly_what_the_pure_simulation_shows() {
    use hexapod::experiment::OverBus;
    use hexapod::runtime::{self, TickView};
    use hexapod::scenario::ControllerMode;
    use hexapod_sim::SimPlatform;
    use std::sync::atomic::AtomicBool;

    let _g = serial();
    let mut s = Scenario::open("paper_obstacle").unwrap();
    s.seed = 6;
    s.controller.mode = ControllerMode::ClosedLoop;
    s.duration = 2.0;
    let built = s.build().unwrap();
    type Tick = ([f64; 18], [f64; 18], [f64; 18], [f64; 18]);
    fn tick(v: &TickView<'_>) -> Tick {
        let f = v.feedback;
        (f.position, f.velocity, f.load, v.data.targets().position)
    }
    let stop = AtomicBool::new(false);
    let (mut sim, mut bus): (Vec<Tick>, Vec<Tick>) = (Vec::new(), Vec::new());
    let platform = SimPlatform::new(&built.model, &built.sim, &built.scene).unwrap();
    runtime::run(built.run_parts(platform, None).unwrap(), &stop, |v| {
        sim.push(tick(v))
    })
    .unwrap();
    let platform = OverBus::open(&built).unwrap();
    runtime::run(built.run_parts(platform, None).unwrap(), &stop, |v| {
        bus.push(tick(v))
    })
    .unwrap();
    assert_eq!((sim.len(), bus.len()), (100, 100));
    for (k, (a, b)) in sim.iter().zip(&bus).enumerate() {
        for (what, x, y) in [
            ("position", a.0, b.0),
            ("velocity", a.1, b.1),
            ("load", a.2, b.2),
            ("target", a.3, b.3),
        ] {
            for j in 0..18 {
                assert_eq!(
                    x[j].to_bits(),
                    y[j].to_bits(),
                    "tick {k}: {what}[{j}] {} in the simulation, {} over the bus",
                    x[j],
                    y[j]
                );
            }
        }
    }
    // Loads are not all zero: the comparison covers the noise and the stance torques.
    assert!(sim[50].2.iter().any(|l| l.abs() > 0.05));
}

/// `hexapod run` against `hexapod dxl emulate --scenario` in lock step, as on the robot: the
/// closed loop walks a second of flat_walk over the wire, stands, sits, switches off, and both
/// programs exit 0 (the emulator waits for the driver's last reads after the release).
#[test]
fn hexapod_run_walks_the_physics_backed_bus_and_both_exit_cleanly() {
    let _g = serial();
    let dir = std::env::temp_dir().join(format!("hexapod-physbus-run-{}", std::process::id()));
    let (mut emulator, mut lines, first) = emulate(&dir.join("bus"));
    let port = first["port"].as_str().unwrap().to_owned();
    // Wide reply margins (a reply that comes is taken at once; lock step replies after the
    // period's physics).
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("robot.toml");
    std::fs::write(
        &config,
        format!("port = \"{port}\"\n[bus]\ntimeout_margin_ms = 1000\n"),
    )
    .unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args([
            "run",
            "--scenario",
            "flat_walk",
            "--controller",
            "closed_loop",
        ])
        .args(["--duration", "1", "--no-pacing", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(dir.join("run"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let report: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(report["controller"], "closed_loop");
    assert_eq!(report["stopped_by"], "duration");
    assert_eq!(report["traffic"]["max_bytes"], 458);
    let world: Value = serde_json::from_str(&lines.next().unwrap().unwrap()).unwrap();
    assert!(emulator.0.wait().unwrap().success());
    // Every control tick of the run was one goal write, so one period of the world; the
    // stand-up and the sit-down wrote goals too.
    let ticks = report["ticks"].as_u64().unwrap();
    let writes = world["goal_writes"].as_u64().unwrap();
    assert!(writes > ticks, "{writes} goal writes for {ticks} ticks");
    let duration = world["metrics"]["duration"].as_f64().unwrap();
    assert!(
        (duration - writes as f64 * PERIOD).abs() < 1e-9,
        "{duration} s for {writes} writes"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
