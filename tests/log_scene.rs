//! What a viewer draws from a run's MCAP log agrees with the run: read back and decoded, every
//! `/tf` frame chain and `/markers` entity is compared with the simulator's truth (sim), with
//! the controller's state and the physics world behind the bus (hardware session over the
//! physics-backed servo bus). Foot spheres sit on the `/tf` foot frames to 1 mm, the support
//! polygon is the stance feet, the stance feet are on the ground.

mod support;

use hexapod::cli::sim::simulate;
use hexapod::core::gait::LegPhase;
use hexapod::core::{Isometry3, LegId, Terrain, Vector3};
use hexapod::hardware::{HardwareRun, RunPlan, run_hardware};
use hexapod::physics_bus::{Pacing, PhysicsBus, PhysicsBusOptions};
use hexapod::runtime::Truth;
use hexapod::scenario::{ControllerMode, Scenario};
use hexapod_dxl::{Pacing as BusPacing, RobotConfig};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Duration;
use support::scene_log::{self, LoggedRun, LoggedTick, check_markers_on_frames, pose_error};

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hexapod-log-scene-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The obstacle course, shortened: 1 s standing, 1.5 s walking towards the hidden block.
fn obstacle_course() -> Scenario {
    let mut s = Scenario::open("obstacle_course").unwrap();
    s.duration = 2.5;
    s
}

/// The cubes are the scenario's obstacles: centre, size, red when hidden from the controller.
fn check_obstacles(tick: &LoggedTick, s: &Scenario) {
    assert_eq!(tick.obstacles.len(), s.obstacles.len());
    for ((pose, size, red), o) in tick.obstacles.iter().zip(&s.obstacles) {
        assert!((pose.translation.vector - Vector3::from(o.center)).norm() < 1e-9);
        assert!((pose.rotation.angle() - o.yaw.abs()).abs() < 1e-9);
        assert!((size - Vector3::from(o.size)).norm() < 1e-9);
        assert_eq!(*red, o.hidden_from_controller);
    }
}

/// Every cell of the `/terrain` grid is h(x, y) of the real terrain at the cell centre.
fn check_terrain(log: &LoggedRun, terrain: &dyn Terrain) {
    let g = &log.terrain;
    let origin = g.pose.expect("grid pose").position.expect("grid origin");
    let cell = g.cell_size.expect("cell size");
    let cols = g.column_count as usize;
    let rows = g.data.len() / g.row_stride as usize;
    assert!(cols > 10 && rows > 10, "{cols} x {rows} grid");
    for r in (0..rows).step_by(7) {
        for c in (0..cols).step_by(7) {
            let at = r * g.row_stride as usize + c * g.cell_stride as usize;
            let h = f32::from_le_bytes(g.data[at..at + 4].try_into().unwrap());
            let x = origin.x + (c as f64 + 0.5) * cell.x;
            let y = origin.y + (r as f64 + 0.5) * cell.y;
            let want = terrain.height(x, y);
            assert!(
                (f64::from(h) - want).abs() < 1e-6,
                "cell ({x}, {y}): {h} vs {want}"
            );
        }
    }
}

/// Feet in contact (sensed, simulated or believed) stand on the ground: their sphere centres
/// are one foot radius above h(x, y), within `tolerance` (servo sag, contact penetration,
/// the controller's estimate).
fn check_stance_on_ground(tick: &LoggedTick, terrain: &dyn Terrain, radius: f64, tolerance: f64) {
    for (i, p) in tick.feet.iter().enumerate() {
        if tick.feet_in_contact[i] {
            let above = p.z - terrain.height(p.x, p.y) - radius;
            assert!(
                above.abs() < tolerance,
                "t = {} s: {:?} in contact {above} m off the ground",
                tick.time as f64 * 1e-9,
                LegId::ALL[i]
            );
        }
    }
}

/// Simulation: tick by tick, `world → base_link` is the simulator's true body pose, each foot
/// frame is the true foot to 1 mm (0.1 mm measured), the spheres sit on the foot frames,
/// green exactly where the simulated foot touches, and the polygon joins those feet, which
/// stand on the ground.
#[test]
fn sim_log_draws_the_simulated_robot() {
    let s = obstacle_course();
    let built = s.build().unwrap();
    let path = out_dir("sim").join("run.mcap");
    let stop = AtomicBool::new(false);
    let mut truths: Vec<(u64, Truth)> = Vec::new();
    simulate(&built, &path, &stop, |v| {
        let t = (v.time * 1e9).round() as u64;
        truths.push((t, *v.truth.expect("the simulator knows its truth")));
    })
    .unwrap();
    let log = scene_log::read(&path);
    assert_eq!(log.ticks.len(), truths.len());
    assert_eq!(log.ticks.len(), 125);
    check_terrain(&log, &built.terrain);
    let mut worst_foot: f64 = 0.0;
    let mut walked = 0.0;
    for (tick, (t, truth)) in log.ticks.iter().zip(&truths) {
        assert_eq!(tick.time, *t);
        let (dp, da) = pose_error(tick.frame("base_link"), &truth.body);
        assert!(
            dp < 1e-9 && da < 1e-9,
            "t = {t} ns: body {dp} m, {da} rad from the truth"
        );
        check_markers_on_frames(tick, &truth.contact);
        check_obstacles(tick, &built.scenario);
        check_stance_on_ground(tick, &built.terrain, built.sim.geometry.foot_radius, 2e-3);
        for leg in LegId::ALL {
            let off = (tick.foot_frame(leg) - truth.feet[leg.index()]).norm();
            worst_foot = worst_foot.max(off);
        }
        walked = truth.body.translation.x;
    }
    assert!(
        worst_foot < 1e-3,
        "a foot frame was {worst_foot} m from the true foot"
    );
    // The body moved, so a marker placed without its translation would be off.
    assert!(walked > 0.03, "walked {walked} m");
    assert!(log.ticks.iter().any(|t| t.polygon.len() == 3) && log.ticks[0].polygon.len() == 6);
    let _ = std::fs::remove_file(&path);
}

/// The hardware session's log over the physics-backed servo bus (lock step, closed loop):
/// `world → base_link` is the controller's body estimate and the spheres' colours are its
/// stance set (hardware knows no truth), the spheres sit on the foot frames and the polygon
/// joins the stance feet, which stand on the real ground within the estimate's error. The
/// bus's own log of the world draws the true body, as the simulator left it.
#[test]
fn hardware_log_over_the_physics_bus_draws_the_robot_on_its_ground() {
    let mut s = obstacle_course();
    s.controller.mode = ControllerMode::ClosedLoop;
    s.duration = 1.5;
    let built = s.build().unwrap();
    let dir = out_dir("hw");
    let bus = PhysicsBus::spawn(
        &built,
        PhysicsBusOptions {
            pacing: Pacing::LockStep { period: None },
            log: Some(dir.join("world.mcap")),
            ..PhysicsBusOptions::default()
        },
    )
    .unwrap();
    let mut config = RobotConfig::phantomx(bus.port_name());
    // Lock step answers after a period of physics; a reply that comes is taken at once.
    config.bus.timeout_margin = Duration::from_secs(10);
    let run = HardwareRun {
        stand_time: 1.0,
        sit_time: 1.0,
        pacing: BusPacing::Unpaced,
        ..HardwareRun::new(
            config,
            RunPlan::Scenario(Box::new(s.clone())),
            dir.join("run.mcap"),
        )
    };
    let mut seen: Vec<(u64, Isometry3<f64>, [bool; 6])> = Vec::new();
    let report = run_hardware(&run, &AtomicBool::new(false), |v| {
        assert!(v.truth.is_none());
        let stance = LegId::ALL.map(|l| matches!(v.data.leg_phase(l), LegPhase::Stance));
        let t = (v.time * 1e9).round() as u64;
        seen.push((t, *v.data.locomotion().t_gb(), stance));
    })
    .unwrap();
    let end = bus.state();
    let (world_metrics, world_log) = bus.finish().unwrap();
    // The session sat the robot down on its body: that is not a fall.
    assert_eq!(world_metrics.falls, 0, "{world_metrics:?}");

    let log = scene_log::read(&report.log);
    assert_eq!(log.ticks.len() as u64, report.ticks);
    assert_eq!(log.ticks.len(), seen.len());
    check_terrain(&log, &built.terrain);
    let radius = built.sim.geometry.foot_radius;
    for (tick, (t, body, stance)) in log.ticks.iter().zip(&seen) {
        assert_eq!(tick.time, *t);
        let (dp, da) = pose_error(tick.frame("base_link"), body);
        assert!(
            dp < 1e-9 && da < 1e-9,
            "t = {t} ns: body {dp} m, {da} rad from the estimate"
        );
        check_markers_on_frames(tick, stance);
        check_obstacles(tick, &built.scenario);
        check_stance_on_ground(tick, &built.terrain, radius, 0.01);
    }
    assert!(log.ticks.iter().any(|t| t.polygon.len() == 3));

    let world = scene_log::read(&world_log.expect("the bus logged its world"));
    // Stand-up, walk and sit-down: more periods than the run's ticks.
    assert!(world.ticks.len() > log.ticks.len());
    for tick in &world.ticks {
        let contact: [bool; 6] = tick.feet_in_contact.clone().try_into().unwrap();
        check_markers_on_frames(tick, &contact);
        check_obstacles(tick, &built.scenario);
        check_stance_on_ground(tick, &built.terrain, radius, 3e-3);
    }
    let last = world.ticks.last().unwrap();
    assert_eq!(last.time, (end.time * 1e9).round() as u64);
    let (dp, da) = pose_error(last.frame("base_link"), &end.truth.body);
    assert!(
        dp < 1e-9 && da < 1e-9,
        "final body {dp} m, {da} rad from the truth"
    );
    for leg in LegId::ALL {
        assert_eq!(
            last.feet_in_contact[leg.index()],
            end.truth.contact[leg.index()]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
