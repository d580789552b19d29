//! Controller selection and the paper's conditions in scenarios, and the
//! `experiment paper` runner (reduced: two seeds, short runs).

use hexapod::core::Terrain;
use hexapod::experiment::{Experiment, PaperConfig, report, run_paper};
use hexapod::runtime::{DriftedTerrain, run};
use hexapod::scenario::{ControllerMode, Scenario, ScenarioError};
use hexapod_sim::SimPlatform;
use std::path::Path;
use std::sync::atomic::AtomicBool;

const BASE: &str = r#"
name = "t"
duration = 1.0
[command]
vx = 0.05
"#;

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml(text, Path::new("/tmp/t.toml"))
}

fn shipped(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{name}.toml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn controller_mode_and_touchdown_table_parse() {
    let s = parse(BASE).unwrap();
    assert_eq!(s.controller.mode, ControllerMode::Stock);
    assert_eq!(s.controller.touchdown_config(), None);
    let s = parse(&format!(
        "{BASE}[controller]\nmode = \"closed_loop\"\n[controller.touchdown]\nstep = 0.005\nthreshold = 6.0\n"
    ))
    .unwrap();
    assert_eq!(s.controller.mode, ControllerMode::ClosedLoop);
    let t = s.controller.touchdown_config().unwrap();
    assert_eq!((t.step, t.threshold), (0.005, 6.0));
    assert_eq!(
        t.max_depth,
        hexapod::core::touchdown::TouchdownConfig::default().max_depth
    );
    let built = s.build().unwrap();
    assert_eq!(
        built
            .controller()
            .unwrap()
            .config()
            .touchdown
            .map(|t| t.step),
        Some(0.005)
    );
    // Closed loop without a table: the defaults.
    let s = parse(&format!("{BASE}[controller]\nmode = \"closed_loop\"\n")).unwrap();
    assert_eq!(
        s.controller.touchdown_config(),
        Some(hexapod::core::touchdown::TouchdownConfig::default())
    );
    // The stock controller ignores a touchdown table (so --controller stock can override).
    let s = parse(&format!("{BASE}[controller.touchdown]\nstep = 0.005\n")).unwrap();
    assert_eq!(
        s.build().unwrap().controller().unwrap().config().touchdown,
        None
    );
}

#[test]
fn bad_controller_and_condition_fields_are_named() {
    let e = parse(&format!("{BASE}[controller]\nmode = \"nuke\"\n")).unwrap_err();
    assert!(
        e.to_string().contains("nuke") && e.to_string().contains("mode"),
        "{e}"
    );
    let e = parse(&format!("{BASE}[controller.touchdown]\nenter = 1.0\n")).unwrap_err();
    assert!(e.to_string().contains("enter"), "{e}");
    let e = parse(&format!("{BASE}[conditions]\ndrift = 1.0\n")).unwrap_err();
    assert!(e.to_string().contains("drift"), "{e}");
    let cases = [
        (
            format!("{BASE}[controller.touchdown]\nload_noise = -0.1\n"),
            "controller.touchdown.load_noise",
        ),
        (
            format!("{BASE}[conditions.random]\nobstacle_shift_x = [0.02, -0.02]\n"),
            "conditions.random.obstacle_shift_x",
        ),
        (
            format!("{BASE}[conditions]\ndrift_velocity = [0.0, nan]\n"),
            "conditions.drift_velocity",
        ),
    ];
    for (text, field) in cases {
        match parse(&text) {
            Err(ScenarioError::Invalid { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: expected Invalid, got {other:?}"),
        }
    }
    // Ramp errors on flat ground: named at build.
    let s = parse(&format!("{BASE}[conditions]\nramp_start_error = 0.02\n")).unwrap();
    match s.build() {
        Err(ScenarioError::Invalid { field, .. }) => {
            assert_eq!(field, "conditions.ramp_start_error")
        }
        other => panic!("expected Invalid, got {other:?}"),
    }
}

#[test]
fn conditions_move_the_believed_ramp_and_the_obstacles_exactly() {
    let text = format!(
        "{BASE}[terrain]\ntype = \"ramp\"\nangle = 0.2\nstart = [0.4, 0.0]\ndirection = 0.0\n\
         [[obstacles]]\ncenter = [0.2, 0.1, 0.01]\nsize = [0.05, 0.05, 0.02]\n\
         [conditions]\nramp_start_error = -0.03\ndrift_velocity = [0.004, -0.002]\n\
         [conditions.random]\nobstacle_shift_x = [0.01, 0.01]\nobstacle_shift_y = [-0.02, -0.02]\n"
    );
    let built = parse(&text).unwrap().build().unwrap();
    let r = built.sim.geometry.foot_radius;
    let tan = 0.2f64.tan();
    // The real ramp starts at 0.4 m; the believed one 30 mm earlier.
    assert!((built.terrain.height(0.45, -0.3) - tan * 0.05).abs() < 1e-12);
    assert!((built.believed.height(0.45, -0.3) - (tan * 0.08 + r)).abs() < 1e-12);
    // The obstacle moved by the (degenerate) draw, in the physics and in the belief.
    let c = built.scene.obstacles[0].center;
    assert!((c[0] - 0.21).abs() < 1e-15 && (c[1] - 0.08).abs() < 1e-15 && c[2] == 0.01);
    assert!((built.believed.height(0.21, 0.08) - (0.02 + r)).abs() < 1e-12);
    assert!((built.believed.height(0.2, 0.1 + 0.03) - r).abs() < 1e-12);
    // Drift: from the walk start (1 s by default) at 4 mm/s forward, 2 mm/s right.
    assert_eq!(built.drift.velocity, [0.004, -0.002]);
    assert_eq!(built.drift.since, 1.0);
    let at = |t| DriftedTerrain::at(&built.believed, &built.drift, t);
    let p = (0.5, -0.3);
    assert_eq!(at(0.5).height(p.0, p.1), built.believed.height(p.0, p.1));
    // 5 s later the estimate is 20 mm ahead and 10 mm right: the map is looked up there.
    let h = at(6.0).height(p.0, p.1);
    assert!((h - built.believed.height(p.0 + 0.02, p.1 - 0.01)).abs() < 1e-12);
    assert!((h - (tan * (0.5 + 0.02 - 0.37) + r)).abs() < 1e-12);
}

#[test]
fn the_seed_draws_the_paper_conditions_within_their_ranges() {
    let s = shipped("paper_obstacle");
    let mut shifts = Vec::new();
    for seed in 1..=10 {
        let mut s = s.clone();
        s.seed = seed;
        let b = s.build().unwrap();
        let c = b.conditions;
        assert!(c.obstacle_shift[0].abs() <= 0.03 && c.obstacle_shift[1].abs() <= 0.04);
        assert_eq!((c.drift_velocity, c.drift_yaw_rate), ([0.0, 0.0], 0.0));
        assert!((b.scene.obstacles[0].center[0] - 0.41 - c.obstacle_shift[0]).abs() < 1e-12);
        shifts.push(c.obstacle_shift);
    }
    shifts.dedup();
    assert_eq!(shifts.len(), 10, "ten seeds, ten obstacle positions");
    let r = shipped("paper_ramp");
    for seed in 1..=10 {
        let mut r = r.clone();
        r.seed = seed;
        let c = r.build().unwrap().conditions;
        let v = c.drift_velocity;
        // Forward drift, 3-6 mm/s within ±30°: the controller is ahead of the truth.
        assert!((0.003 - 1e-12..=0.006 + 1e-12).contains(&v[0].hypot(v[1])));
        assert!(v[1].atan2(v[0]).abs() <= 30f64.to_radians() + 1e-12);
        assert!((-0.03..=0.0).contains(&c.ramp_start_error));
    }
}

fn reduced_config(threads: usize) -> PaperConfig {
    PaperConfig {
        experiments: vec![
            Experiment {
                name: "obstacle".to_owned(),
                title: "Obstacle".to_owned(),
                scenario: shipped("paper_obstacle"),
                goal_x: Some(0.8),
                time_limit: Some(40.0),
            },
            Experiment {
                name: "ramp".to_owned(),
                title: "Ramp".to_owned(),
                scenario: shipped("paper_ramp"),
                goal_x: Some(0.9),
                time_limit: Some(40.0),
            },
        ],
        walk: shipped("flat_walk"),
        seeds: vec![1, 2],
        threads,
        duration: Some(2.0),
        over_bus: false,
    }
}

/// The closed loop over the physics-backed servo bus (lock step, through a pty) against the
/// pure simulation, seed 1, 3 s of each experiment: the same conditions, no fall, the tilt
/// within 0.5° of the pure simulation's, and the driver's traffic per tick.
#[test]
fn a_short_run_over_the_servo_bus_matches_the_pure_simulation() {
    let config = PaperConfig {
        seeds: vec![1],
        duration: Some(3.0),
        over_bus: true,
        ..reduced_config(2)
    };
    let r = run_paper(&config).unwrap();
    assert_eq!(r.over_bus.len(), 2);
    for bus in &r.over_bus {
        let sim = r
            .runs
            .iter()
            .find(|s| s.experiment == bus.experiment && s.seed == bus.seed && s.mode == bus.mode)
            .unwrap();
        let (b, s) = (&bus.metrics, &sim.metrics);
        assert_eq!(bus.conditions, sim.conditions);
        assert_eq!((b.falls, s.falls), (0, 0));
        assert!(
            (b.duration - s.duration).abs() < 1e-9,
            "{} vs {}",
            b.duration,
            s.duration
        );
        // The simulator's servo readings are already in AX-12A register resolution, so the
        // bus is transparent: the same run, tick for tick.
        assert_eq!(
            b.tilt_max.to_bits(),
            s.tilt_max.to_bits(),
            "tilt {} vs {}",
            b.tilt_max,
            s.tilt_max
        );
        assert_eq!(
            (b.hanging_legs, b.oversteps, b.touchdowns),
            (s.hanging_legs, s.oversteps, s.touchdowns)
        );
        assert_eq!(b.distance.to_bits(), s.distance.to_bits());
        let wire = bus.wire.expect("a run over the bus reports its wire");
        assert_eq!((wire.ticks, wire.retries), (150, 0));
        // Each tick: the goal SYNC_WRITE and 18 reads, 458 bytes; once: the torque-on
        // SYNC_WRITE (7 + 2 × 18 + 1 = 44 bytes).
        let bytes = (wire.bytes_per_tick * wire.ticks as f64).round() as u64;
        assert_eq!(bytes, 458 * wire.ticks + 44);
        assert!(wire.achieved_rate > 0.0);
    }
    assert!(r.runs.iter().all(|s| s.wire.is_none()));
}

#[test]
fn reduced_experiment_writes_finite_tables_and_plots_deterministically() {
    let config = reduced_config(2);
    let a = run_paper(&config).unwrap();
    assert_eq!(a.runs.len(), 2 * 2 * 2);
    assert_eq!(a.summaries.len(), 4);
    for r in &a.runs {
        let m = &r.metrics;
        assert!((m.duration - 2.0).abs() < 1e-9, "{}", m.duration);
        for v in [m.tilt_max, r.tilt_rms, m.distance, m.commanded_distance] {
            assert!(v.is_finite() && v >= 0.0, "{v}");
        }
        assert!(m.commanded_distance > 0.0, "the walk started at 1 s");
        assert_eq!(r.trace.time.len(), 100);
    }
    let t = &a.torque;
    assert!(t.samples >= 45, "{}", t.samples);
    for j in 0..3 {
        assert!(t.paper.rms_error[j].is_finite() && t.paper.rms_error[j] > 0.0);
        assert!(t.compliant.rms_error[j].is_finite() && t.compliant.rms_error[j] > 0.0);
        assert!(t.deflection.rms_error[j].is_finite() && t.deflection.rms_error[j] > 0.0);
        assert!(t.sim_rms[j].is_finite() && t.sim_rms[j] > 0.0);
    }
    let dir = std::env::temp_dir().join(format!("hexapod-experiment-{}", std::process::id()));
    let files = report::write(&a, &config, &dir).unwrap();
    let md = std::fs::read_to_string(&files.markdown).unwrap();
    for needle in [
        "| falls |",
        "| tilt max (deg) |",
        "| hanging legs |",
        "| oversteps |",
        "| distance travelled (mm) |",
        "| RF femur |",
        "## Touchdown detection against the simulator's truth",
        "| obstacle | closed_loop |",
        "RMS error compliant",
        "RMS error deflection",
        "closed_loop",
        "results/fig16_femur.svg",
    ] {
        assert!(md.contains(needle), "missing {needle}");
    }
    assert!(!md.contains("NaN") && !md.contains("inf"), "{md}");
    assert_eq!(files.figures.len(), 3);
    for f in &files.figures {
        let svg = std::fs::read_to_string(f).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("<polyline"),
            "{}",
            f.display()
        );
        assert!(!svg.contains("NaN"), "{}", f.display());
    }
    // One thread, same numbers and the same report.
    let one = reduced_config(1);
    let b = run_paper(&one).unwrap();
    let strip = |r: &hexapod::experiment::PaperResults| {
        r.runs
            .iter()
            .map(|x| {
                let mut m = x.metrics.clone();
                m.real_time_factor = 0.0;
                (m, x.trace.clone(), x.conditions)
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&a), strip(&b));
    assert_eq!(report::markdown(&a, &config), report::markdown(&b, &one));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn stock_controller_oversteps_onto_the_unmodelled_block() {
    // Seed 1 of the paper's obstacle course, until the front feet have met the block.
    let mut s = shipped("paper_obstacle");
    s.duration = 7.0;
    let built = s.build().unwrap();
    let platform = SimPlatform::new(&built.model, &built.sim, &built.scene).unwrap();
    let stop = AtomicBool::new(false);
    let out = run(built.run_parts(platform, None).unwrap(), &stop, |_| {}).unwrap();
    assert!(
        out.metrics.oversteps >= 1,
        "stock controller stepped onto the block without overstepping: {:?}",
        out.metrics
    );
}

fn hexapod(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cli_rejects_zero_seeds_and_unknown_controllers() {
    let (ok, out, _) = hexapod(&[
        "experiment",
        "paper",
        "--seeds",
        "0",
        "--out",
        "/nonexistent",
    ]);
    assert!(!ok);
    assert!(
        out.contains("invalid_input") && out.contains("--seeds"),
        "{out}"
    );
    let (ok, _, err) = hexapod(&["sim", "flat_walk", "--controller", "nuke"]);
    assert!(!ok);
    assert!(err.contains("nuke") && err.contains("closed_loop"), "{err}");
}

#[test]
fn the_run_loop_plans_on_the_drifted_terrain() {
    // Standing still on flat ground, the controller believes a ramp starting 0.3 m ahead.
    // With the estimate drifting forward at 0.2 m/s it believes itself on the ramp after
    // 1.5 s, and the height-only fit (58) raises the planned body accordingly.
    let text = |drift: f64| {
        format!(
            "name = \"t\"\nduration = 2.0\n[command]\nstart = 0.0\n\
             [controller]\nterrain_fit = \"height_only\"\n\
             terrain = {{ type = \"ramp\", angle = 0.2, start = [0.3, 0.0], direction = 0.0 }}\n\
             [conditions]\ndrift_velocity = [{drift}, 0.0]\n"
        )
    };
    let planned_height = |drift: f64| {
        let built = parse(&text(drift)).unwrap().build().unwrap();
        let platform = SimPlatform::new(&built.model, &built.sim, &built.scene).unwrap();
        let stop = AtomicBool::new(false);
        let out = run(built.run_parts(platform, None).unwrap(), &stop, |_| {}).unwrap();
        out.data.locomotion().t_gb().translation.vector.z
    };
    let still = planned_height(0.0);
    let drifted = planned_height(0.2);
    // The last tick plans at t = 1.98 s: the estimate is 0.396 m ahead, the body centre
    // 0.096 m up the believed ramp (19.5 mm high there). The height-only fit (58) puts SP_z
    // over the terrain under the feet, which span the start line: the rise is that height
    // within the spread of the feet (rear ones before the line, front ones 44 mm up).
    let rise = drifted - still;
    let centre = 0.2f64.tan() * 0.096;
    assert!(
        (still - 0.108).abs() < 1e-9,
        "without drift the believed ground under the robot is flat: {still}"
    );
    assert!(
        (0.8 * centre..1.3 * centre).contains(&rise),
        "planned body rose {rise} m"
    );
}

#[test]
fn runs_end_when_the_body_passes_the_goal() {
    // Spawned at x = 0, walking from 1 s at 50 mm/s: the body passes 20 mm within 2.5 s.
    let config = PaperConfig {
        experiments: vec![Experiment {
            name: "obstacle".to_owned(),
            title: "Obstacle".to_owned(),
            scenario: shipped("paper_obstacle"),
            goal_x: Some(0.02),
            time_limit: Some(3.0),
        }],
        walk: shipped("flat_walk"),
        seeds: vec![1],
        threads: 2,
        duration: None,
        over_bus: false,
    };
    let mut walk = config.walk.clone();
    walk.duration = 2.0;
    let r = run_paper(&PaperConfig { walk, ..config }).unwrap();
    assert_eq!(r.runs.len(), 2);
    for run in &r.runs {
        let t = run.time_to_goal.expect("the goal is reached");
        assert!((1.2..2.5).contains(&t), "{t}");
        assert!(
            (run.metrics.duration - t).abs() < 1e-9,
            "the run ends at the goal"
        );
        // The last tick is the first past the goal.
        let [.., before, last] = run.trace.body_x[..] else {
            panic!("{} samples", run.trace.body_x.len());
        };
        assert!(before < 0.02 && last >= 0.02, "{before} → {last}");
    }
    assert!(r.summaries.iter().all(|s| s.completed == 1));
}
