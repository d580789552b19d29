//! Scenario files: every shipped scenario loads and builds; malformed and hostile files are
//! rejected with errors that name the file and the field (names that would leave the output
//! directory, durations that would fill the disk, devices); shipped names resolve from
//! anywhere; a fixed seed gives identical runs; a robot off its ground counts as a fall.

use hexapod::cli::sim::simulate;
use hexapod::scenario::{MAX_DURATION, SHIPPED, Scenario, ScenarioError};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

#[test]
fn every_shipped_scenario_loads_and_builds() {
    let mut n = 0;
    for entry in std::fs::read_dir(scenarios_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let s = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                Some(s.name.as_str()),
                path.file_stem().and_then(|s| s.to_str())
            );
            s.build().unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(
        n >= 5,
        "flat walk, obstacle course, ramp climb, sine, stairs: found {n}"
    );
}

const BASE: &str = r#"
name = "t"
duration = 1.0
[command]
vx = 0.05
"#;

fn parse(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml(text, Path::new("/tmp/t.toml"))
}

#[test]
fn minimal_scenario_gets_documented_defaults() {
    let s = parse(BASE).unwrap();
    assert_eq!(s.command.gait.name(), "tripod");
    assert!((s.command.lift_height - 0.03).abs() < 1e-15);
    assert!((s.controller.control_rate - 50.0).abs() < 1e-15);
    assert!((s.sim.physics_rate - 1000.0).abs() < 1e-15);
}

#[test]
fn unknown_field_is_named() {
    let e = parse(&format!("{BASE}speed = 3\n")).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, ScenarioError::Parse { .. }));
    assert!(
        msg.contains("/tmp/t.toml") && msg.contains("speed"),
        "{msg}"
    );
    let e = parse(&BASE.replace("vx = 0.05", "vx = 0.05\nvz = 1.0")).unwrap_err();
    assert!(e.to_string().contains("vz"), "{e}");
}

#[test]
fn wrong_type_and_missing_field_are_named() {
    let e = parse(&BASE.replace("duration = 1.0", "duration = \"long\"")).unwrap_err();
    assert!(e.to_string().contains("duration"), "{e}");
    let e = parse(&BASE.replace("name = \"t\"\n", "")).unwrap_err();
    assert!(e.to_string().contains("name"), "{e}");
    let e = parse(&format!("{BASE}[terrain]\ntype = \"lava\"\n")).unwrap_err();
    assert!(e.to_string().contains("lava"), "{e}");
    let e = parse(&BASE.replace("vx = 0.05", "vx = 0.05\ngait = \"gallop\"")).unwrap_err();
    assert!(e.to_string().contains("gallop"), "{e}");
}

#[test]
fn out_of_range_values_are_named() {
    let cases = [
        (
            BASE.replace("duration = 1.0", "duration = -1.0"),
            "duration",
        ),
        (
            BASE.replace("vx = 0.05", "vx = 0.05\nlift_height = 0.0"),
            "command.lift_height",
        ),
        (
            format!("{BASE}[controller]\ncontrol_rate = 33.0\n"),
            "controller.control_rate",
        ),
        (format!("{BASE}[sim]\nphysics_rate = 5.0\n"), "sim"),
        (
            BASE.replace("vx = 0.05", "vx = 0.05\nstep_time = 0.0"),
            "command.step_time",
        ),
        // Tripod steps of 15 ms give 30 ms swings: two ticks need at least 20 ms steps at 50 Hz.
        (
            BASE.replace("vx = 0.05", "vx = 0.05\nstep_time = 0.015"),
            "command.step_time",
        ),
        (
            format!("{BASE}[[obstacles]]\ncenter = [0.3, 0.0, 0.01]\nsize = [0.1, -0.2, 0.02]\n"),
            "obstacles[0]",
        ),
    ];
    for (text, field) in cases {
        match parse(&text) {
            Err(ScenarioError::Invalid { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: expected Invalid, got {other:?}"),
        }
    }
}

#[test]
fn the_step_time_sets_the_walking_gaits_cadence() {
    let built = parse(&BASE.replace("vx = 0.05", "vx = 0.05\nstep_time = 0.02"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(built.walk.gait.transition_time(), 0.02);
    assert!((built.walk.gait.swing_time(hexapod_core::LegId::RF) - 0.04).abs() < 1e-15);
    let own = parse(BASE).unwrap().build().unwrap();
    assert_eq!(own.walk.gait, hexapod_core::gait::GaitKind::Tripod.gait());
    let e = parse(&BASE.replace("vx = 0.05", "vx = 0.05\nstep_time = 0.0199")).unwrap_err();
    assert!(e.to_string().contains("at least 0.0200 s"), "{e}");
}

#[test]
fn bad_terrain_parameters_are_named_at_build() {
    let s = parse(&format!(
        "{BASE}[terrain]\ntype = \"ramp\"\nangle = 2.0\nstart = [0.3, 0.0]\ndirection = 0.0\n"
    ))
    .unwrap();
    let e = s.build().unwrap_err();
    assert!(
        matches!(
            e,
            ScenarioError::Terrain {
                field: "terrain",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("ramp"), "{e}");
}

#[test]
fn a_fixed_seed_gives_identical_metrics() {
    let text = BASE.replace("duration = 1.0", "duration = 1.5\nseed = 7");
    let s = parse(&text).unwrap();
    let built = s.build().unwrap();
    let dir = std::env::temp_dir().join(format!("hexapod-seed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let stop = AtomicBool::new(false);
    let run = |name: &str| {
        let mut feet = Vec::new();
        let out = simulate(&built, &dir.join(name), &stop, |v| {
            if let Some(t) = v.truth {
                feet.push(t.feet);
            }
        })
        .unwrap();
        (out.metrics, feet)
    };
    let (mut a, fa) = run("a.mcap");
    let (mut b, fb) = run("b.mcap");
    a.real_time_factor = 0.0;
    b.real_time_factor = 0.0;
    assert_eq!(a, b);
    assert_eq!(fa, fb, "foot trajectories differ between identical runs");
    assert!(a.commanded_distance > 0.0 && a.distance > 0.0);
}

fn invalid_field(text: &str) -> String {
    match parse(text) {
        Err(ScenarioError::Invalid { field, .. }) => field,
        other => panic!("expected Invalid, got {other:?}"),
    }
}

#[test]
fn names_that_would_leave_the_output_directory_or_hide_are_refused() {
    for name in [
        "../x",
        "",
        ".hidden",
        "a/b",
        "a\\\\b",
        "..",
        "x\\u0000y",
        &"n".repeat(65),
    ] {
        let text = BASE.replace("name = \"t\"", &format!("name = \"{name}\""));
        assert_eq!(invalid_field(&text), "name", "{name:?}");
    }
    for name in ["flat_walk", "run-2.v1", "A9"] {
        let text = BASE.replace("name = \"t\"", &format!("name = \"{name}\""));
        assert_eq!(parse(&text).unwrap().name, name);
    }
}

#[test]
fn durations_beyond_the_limit_are_refused() {
    let at_limit = BASE.replace("duration = 1.0", &format!("duration = {MAX_DURATION:.1}"));
    assert!(parse(&at_limit).is_ok());
    for d in ["1e9", "3600.5", "inf", "nan"] {
        let text = BASE.replace("duration = 1.0", &format!("duration = {d}"));
        let e = parse(&text).unwrap_err();
        assert!(
            matches!(&e, ScenarioError::Invalid { field, .. } if field == "duration"),
            "{e}"
        );
        assert!(e.to_string().contains("3600"), "{e}");
    }
}

#[test]
fn values_are_blamed_on_their_own_field() {
    let ground = |min: &str, max: &str| {
        format!("{BASE}[ground]\nmin = {min}\nmax = {max}\nresolution = 0.01\n")
    };
    assert_eq!(
        invalid_field(&ground("[nan, 0.0]", "[1.0, 1.0]")),
        "ground.min[0]"
    );
    assert_eq!(
        invalid_field(&ground("[0.0, nan]", "[1.0, 1.0]")),
        "ground.min[1]"
    );
    assert_eq!(
        invalid_field(&ground("[0.0, 0.0]", "[inf, 1.0]")),
        "ground.max[0]"
    );
    assert_eq!(
        invalid_field(&ground("[0.0, 0.0]", "[1.0, 0.0]")),
        "ground.max"
    );
    // A control rate above the physics rate names the control rate, not a contact setting
    // whose range derives from the physics rate.
    let text = format!("{BASE}[controller]\ncontrol_rate = 200.0\n[sim]\nphysics_rate = 100.0\n");
    let e = parse(&text).unwrap_err();
    assert!(
        matches!(&e, ScenarioError::Invalid { field, .. } if field == "controller.control_rate"),
        "{e}"
    );
    assert!(e.to_string().contains("sim.physics_rate (100 Hz)"), "{e}");
}

#[test]
fn shipped_names_resolve_wherever_the_program_runs_and_unknown_ones_list_them() {
    // The embedded list is the directory's content.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    on_disk.sort();
    let mut shipped: Vec<String> = SHIPPED.iter().map(|(n, _)| (*n).to_owned()).collect();
    shipped.sort();
    assert_eq!(
        shipped, on_disk,
        "scenario/shipped.rs must list every scenarios/*.toml"
    );
    for (name, text) in SHIPPED {
        assert_eq!(
            *text,
            std::fs::read_to_string(dir.join(format!("{name}.toml"))).unwrap()
        );
    }
    // From a directory with no scenarios/ in it.
    let elsewhere = std::env::temp_dir().join(format!("hexapod-elsewhere-{}", std::process::id()));
    std::fs::create_dir_all(&elsewhere).unwrap();
    std::env::set_current_dir(&elsewhere).unwrap();
    for arg in ["flat_walk", "paper_ramp.toml"] {
        let s = Scenario::open(arg).unwrap_or_else(|e| panic!("{arg}: {e}"));
        assert_eq!(s.name, arg.trim_end_matches(".toml"));
        assert!(
            s.source.display().to_string().starts_with("shipped:"),
            "{:?}",
            s.source
        );
        assert!(!s.text.is_empty());
        s.build().unwrap_or_else(|e| panic!("{arg}: {e}"));
    }
    let e = Scenario::open("flat_wlak").unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, ScenarioError::Unknown { .. }), "{msg}");
    assert!(
        msg.contains("flat_wlak") && msg.contains("flat_walk, obstacle_course"),
        "{msg}"
    );
    assert!(matches!(
        Scenario::open("some/dir/flat_walk"),
        Err(ScenarioError::Unknown { .. })
    ));
}

#[test]
fn a_robot_with_no_ground_under_it_falls_and_is_counted() {
    // Sine terrain sampled only on a patch 5 m away: nothing holds the robot.
    let text = format!(
        "{}[terrain]\ntype = \"sine\"\namplitude = 0.01\nwavelength = 1.0\n\
         [ground]\nmin = [5.0, 5.0]\nmax = [6.0, 6.0]\nresolution = 0.05\n",
        BASE.replace("name = \"t\"", "name = \"off_ground\"")
    );
    let built = parse(&text).unwrap().build().unwrap();
    let dir = std::env::temp_dir().join(format!("hexapod-fall-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut lowest = f64::INFINITY;
    let out = simulate(
        &built,
        &dir.join("fall.mcap"),
        &AtomicBool::new(false),
        |v| {
            if let Some(t) = v.truth {
                lowest = lowest.min(t.body.translation.vector.z);
            }
        },
    )
    .unwrap();
    assert!(
        lowest < -1.0,
        "the body should free-fall: lowest z {lowest}"
    );
    assert_eq!(out.metrics.falls, 1, "{:?}", out.metrics);
}

#[test]
fn devices_directories_and_huge_files_are_errors_not_hangs() {
    for arg in ["/dev/zero", "/tmp"] {
        let e = Scenario::open(arg).unwrap_err();
        assert!(matches!(e, ScenarioError::Io { .. }), "{arg}: {e}");
        assert!(e.to_string().contains(arg), "{e}");
    }
    let e = Scenario::open("/dev/zero").unwrap_err();
    assert!(e.to_string().contains("larger than 1048576 bytes"), "{e}");
    let e = Scenario::open("/dev/null").unwrap_err();
    assert!(matches!(e, ScenarioError::Parse { .. }), "{e}");
}
