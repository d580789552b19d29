//! Scenario files: every shipped scenario loads and builds; malformed files are rejected with
//! errors that name the file and the field; a fixed seed gives identical runs.

use hexapod::cli::sim::simulate;
use hexapod::scenario::{Scenario, ScenarioError};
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
