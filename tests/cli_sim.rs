//! `hexapod sim`: JSON metrics, the artifacts it promises, and clear errors for bad scenarios.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

#[path = "support/log_events.rs"]
mod log_events;

fn hexapod(args: &[&str]) -> (bool, Value, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hexapod"))
        .args(args)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout.lines().last().unwrap_or("null");
    (
        out.status.success(),
        serde_json::from_str(last).unwrap_or(Value::Null),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `hexapod sim --json` of the scenario `toml` in a fresh directory named after `tag`: the
/// directory, the output directory, the report and stderr (the run must succeed).
fn sim_json(tag: &str, toml: &str) -> (PathBuf, PathBuf, Value, String) {
    let dir = std::env::temp_dir().join(format!("hexapod-cli-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, toml).unwrap();
    let out = dir.join("out");
    let (ok, v, err) = hexapod(&[
        "sim",
        scenario.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    (dir, out, v, err)
}

#[test]
fn short_walk_reports_metrics_and_writes_log_plot_and_json() {
    let (dir, out, v, err) = sim_json(
        "sim",
        "name = \"short\"\nduration = 2.0\n[command]\nvx = 0.05\nstart = 0.5\n",
    );
    let m = &v["metrics"];
    assert!((m["duration"].as_f64().unwrap() - 2.0).abs() < 1e-9);
    assert_eq!(m["falls"], 0);
    assert!(m["distance"].as_f64().unwrap() > 0.01, "it walked: {m}");
    assert!(m["commanded_distance"].as_f64().unwrap() > 0.05);
    assert!(m["real_time_factor"].as_f64().unwrap() > 0.0);
    assert_eq!(
        v["saturated"],
        serde_json::json!([]),
        "within the limits: {v}"
    );
    assert!(!err.contains("saturated"), "{err}");
    for f in ["short.mcap", "metrics.json", "body.svg"] {
        let p = out.join(f);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{}",
            p.display()
        );
    }
    let svg = std::fs::read_to_string(out.join("body.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("roll"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A command beyond the gait's limits is executed saturated, and said so: on stderr, in the
/// report and in the log's `/log`, with the commanded and the executed twist.
#[test]
fn a_command_beyond_the_limits_is_reported_as_saturated() {
    let (dir, out, v, err) = sim_json(
        "sat",
        "name = \"fast\"\nduration = 1.5\n[command]\nvx = 0.5\nstart = 0.5\n",
    );
    assert_eq!(v["saturated"], serde_json::json!(["speed"]), "{v}");
    assert!(
        err.contains(
            "warning: the controller saturated the scenario's command at its limits (speed)"
        ),
        "{err}"
    );
    // The executed speed is the limit: 1 s at 0.12 m/s, not 0.5 m/s.
    let commanded = v["metrics"]["commanded_distance"].as_f64().unwrap();
    assert!(commanded < 0.13, "{commanded} m");
    let events = log_events::log_messages(&out.join("fast.mcap"));
    let warnings: Vec<_> = events
        .iter()
        .filter(|e| e.contains("command saturated"))
        .collect();
    assert_eq!(warnings.len(), 1, "once per part: {events:?}");
    assert!(
        warnings[0].contains(
            "command saturated at the controller's limits (speed): commanded vx 0.500 m/s, vy \
             0.000 m/s, yaw rate 0.000 rad/s; executing vx "
        ),
        "{warnings:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_scenarios_fail_with_json_errors_naming_the_problem() {
    let (ok, v, _) = hexapod(&["sim", "/nonexistent/scenario.toml"]);
    assert!(!ok);
    assert_eq!(v["error"]["kind"], "scenario");
    assert!(
        v["error"]["message"]
            .as_str()
            .unwrap()
            .contains("/nonexistent/scenario.toml")
    );
    let dir = std::env::temp_dir().join(format!("hexapod-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"bad\"\nduration = 1.0\n[command]\nvx = 0.05\nwobble = 1\n",
    )
    .unwrap();
    let (ok, v, _) = hexapod(&["sim", bad.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        v["error"]["message"].as_str().unwrap().contains("wobble"),
        "{v}"
    );
}
